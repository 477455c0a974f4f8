//! Rapier glue: the engine world, pads as Rapier colliders with a contact hook,
//! and the per-step force pass that applies the `contact` laws.
//!
//! Planar (rapier2d) and spatial (rapier3d) worlds share one source: the files in
//! `shared/` are compiled once inside [`dim2`] and once inside [`dim3`], each of
//! which supplies its engine and a small `lift` adapter. `lift` maps engine
//! vectors onto the 3D frame of the contact core and of all telemetry: x forward,
//! y left, z up. The planar sagittal plane is (x, z): an engine 2D vector
//! `(x, y)` lifts to `(x, 0, y)`, and a 2D angle about the engine's z axis lifts
//! to a rotation about −y.

pub mod dim2;
pub mod dim3;
pub mod terrain;

use std::fmt;
use std::str::FromStr;

use nalgebra::{Isometry3, Point3, Vector3};

use crate::contact::PadForce;

/// Fixed step of the engine (1 kHz), the rate of the thesis models.
pub const DEFAULT_DT: f64 = 1.0e-3;
/// Standard gravity (m/s²), the value the thesis uses.
pub const GRAVITY: f64 = 9.81;

/// The ground shapes a pad can stand on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum GroundKind {
    HalfSpace,
    Box,
    Heightfield,
    Trimesh,
}

impl GroundKind {
    pub const ALL: [GroundKind; 4] = [GroundKind::HalfSpace, GroundKind::Box, GroundKind::Heightfield, GroundKind::Trimesh];
    pub fn name(&self) -> &'static str {
        match self {
            GroundKind::HalfSpace => "halfspace",
            GroundKind::Box => "box",
            GroundKind::Heightfield => "heightfield",
            GroundKind::Trimesh => "trimesh",
        }
    }
}

impl fmt::Display for GroundKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for GroundKind {
    type Err = SimError;
    fn from_str(s: &str) -> Result<Self, SimError> {
        GroundKind::ALL.into_iter().find(|g| g.name() == s).ok_or_else(|| SimError::UnknownGround(s.to_string()))
    }
}

/// Errors from building or stepping a world.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum SimError {
    #[error("unknown ground '{0}': expected one of halfspace, box, heightfield, trimesh")]
    UnknownGround(String),
    #[error(transparent)]
    Contact(#[from] crate::contact::ContactError),
    #[error("{what} must be positive and finite, got {value}")]
    NotPositive { what: &'static str, value: f64 },
    #[error("{what} must be finite, got {value}")]
    NotFinite { what: &'static str, value: f64 },
    #[error("simulation blew up at step {step} (t = {time:.4} s): body '{body}' has {what}")]
    BlowUp { step: u64, time: f64, body: String, what: String },
    #[error(transparent)]
    Range(#[from] crate::range::OutOfRange),
    #[error("dimension must be 2 or 3, got {0}")]
    Dimension(u8),
    #[error("model: {0}")]
    Model(String),
    #[error("joint '{joint}': commanded effort {value} is not finite")]
    JointEffort { joint: String, value: f64 },
    #[error(
        "{model}: {dofs} degrees of freedom are more than the {limit} one multibody may have (Rapier's mass matrix and each link's Jacobian grow with their square)"
    )]
    TooManyDofs { model: String, dofs: usize, limit: usize },
    #[error("no joint named '{0}'")]
    UnknownJoint(String),
    #[error("no rigid body with handle {0}")]
    NoBody(String),
    /// What went wrong spawning a model, told with its file.
    #[error("{model}: {error}")]
    InModel { model: String, error: Box<SimError> },
}

impl SimError {
    /// This error, naming the model's `source` (its file) unless it already does.
    pub fn in_model(self, source: &str) -> SimError {
        if self.to_string().contains(source) { self } else { SimError::InModel { model: source.to_string(), error: Box::new(self) } }
    }
}

pub(crate) fn positive(what: &'static str, value: f64) -> Result<f64, SimError> {
    if value.is_finite() && value > 0.0 { Ok(value) } else { Err(SimError::NotPositive { what, value }) }
}

pub(crate) fn finite(what: &'static str, value: f64) -> Result<f64, SimError> {
    if value.is_finite() { Ok(value) } else { Err(SimError::NotFinite { what, value }) }
}

/// A body's shape for drawing, in its own frame (lifted to 3D).
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub enum DrawShape {
    Sphere { center: Point3<f64>, radius: f64 },
    Box { center: Point3<f64>, half_extents: [f64; 3] },
}

/// One body in a [`Snapshot`].
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct BodyState {
    pub name: String,
    /// World pose of the body frame (lifted to 3D).
    pub pose: Isometry3<f64>,
    pub com: Point3<f64>,
    pub shapes: Vec<DrawShape>,
}

/// Plain data view of a world at one instant: what Bevy and Rerun consume.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Snapshot {
    pub time: f64,
    pub step: u64,
    pub bodies: Vec<BodyState>,
    /// Pad names, in the order of `pad_forces`.
    pub pad_names: Vec<String>,
    pub pad_radii: Vec<f64>,
    /// Pad sphere centres in the world.
    pub pad_centers: Vec<Point3<f64>>,
    pub pad_forces: Vec<PadForce>,
}

/// What both engine worlds offer to dimension-agnostic layers (Bevy, Rerun, CLI).
pub trait SimWorld: Send + Sync {
    /// Pad contact forces and joint springs at the current pose.
    fn apply_passive_forces(&mut self);
    /// Advances the engine one fixed step (forces applied so far act over it),
    /// clears user forces and checks for blow-up.
    fn advance(&mut self) -> Result<(), SimError>;
    /// One whole fixed step: passive forces, then `advance`.
    fn step(&mut self) -> Result<(), SimError> {
        self.apply_passive_forces();
        self.advance()
    }
    fn time(&self) -> f64;
    /// Fixed steps taken so far.
    fn steps(&self) -> u64;
    fn dt(&self) -> f64;
    fn snapshot(&self) -> Snapshot;
    /// Telemetry of every pad from the last contact pass.
    fn pad_forces(&self) -> &[PadForce];
    /// Kinetic plus gravitational potential energy of all dynamic bodies (J).
    fn mechanical_energy(&self) -> f64;
    /// The centre of mass and its velocity of the body named `name` (lifted 3D).
    fn body_motion(&self, name: &str) -> Option<(Point3<f64>, Vector3<f64>)>;
    /// The largest normal impulse Rapier's own solver applied to any pad in the last step
    /// (N s; 0 for volumetric pads, which Rapier never touches).
    fn max_rigid_pad_impulse(&self) -> f64;
}
