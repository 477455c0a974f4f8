//! Rigid-body dynamics for control on an immutable [`Model`](crate::model::Model).
//!
//! Everything here is a pure function of the model (wrapped once in [`Dynamics`]),
//! the joint coordinates `q` and the joint velocities `v`; no state is kept between
//! calls. Many queries at one state can share a single forward pass through
//! [`Dynamics::kinematics`]: the returned [`Kinematics`] (poses, velocities, Jacobians,
//! COM, mass matrix, bias forces) gives the same numbers as the methods of `Dynamics`
//! that take `(q, v)`. The algorithms work with spatial vectors expressed in the world
//! frame at the world origin (Featherstone's notation, angular part first internally), so
//! Jacobians and whole-body quantities need no frame bookkeeping.
//!
//! # State layout (`q`: `nq` numbers, `v`: `nv` numbers)
//! Joints are laid out in body order (the model's topological order); each joint's
//! block is found with [`StateLayout::joint`] (by joint name) or
//! [`StateLayout::slot_of_body`]. Per joint kind:
//!
//! | kind | nq | q | nv | v |
//! |---|---|---|---|---|
//! | fixed | 0 | – | 0 | – |
//! | revolute | 1 | angle θ (rad) about `axis` | 1 | θ̇ |
//! | prismatic | 1 | displacement d (m) along `axis` | 1 | ḋ |
//! | spherical | 4 | unit quaternion `(x, y, z, w)` of the child frame in the joint frame | 3 | angular velocity of child relative to parent, **in the joint frame** (parent side) |
//! | planar | 3 | `(x, y, θ)`: translation `x t1 + y t2` then rotation θ about `normal` (see [`planar_axes`]) | 3 | `(ẋ, ẏ, θ̇)` |
//! | floating | 7 | `(px, py, pz, x, y, z, w)`: child origin position and unit quaternion in the joint frame | 6 | `(vx, vy, vz, ωx, ωy, ωz)`: linear velocity of the child **origin** and angular velocity, both **in the joint frame** |
//!
//! A body's world pose is `X_parent · origin · X_J(q)`. For the root, `X_parent` is the
//! identity and `origin` is the base pose at zero coordinates, so for a floating root
//! with an identity origin `q` is the world pose of the root frame and `v` its world
//! linear (origin, not COM) and angular velocity. Quaternions are normalised on read;
//! one whose norm is off by more than [`QUATERNION_TOLERANCE`] is an error.
//!
//! The generalized forces `τ` are dual to `v` (for a floating root: the world force and
//! the world torque about the root origin).
//!
//! `<mimic>` couplings are not applied here (each joint keeps its own coordinate);
//! Coulomb friction is left to the controller (see [`Dynamics::passive_forces`]).

mod kinematics;
mod layout;
mod rigid;
mod spatial;
mod whole_body;

use thiserror::Error;

pub use kinematics::{ExternalWrench, Kinematics};
pub use layout::{JointSlot, JointType, QUATERNION_TOLERANCE, StateLayout, planar_axes};
pub use rigid::Dynamics;
pub use whole_body::{
    SegmentState, WholeBody, angular_momentum_about, kinetic_energy, planar_average_angular_speed, planar_inertia_about_com,
    potential_energy,
};

/// Errors of the dynamics module; each names the offending value.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum DynamicsError {
    #[error("model has no bodies")]
    EmptyModel,
    #[error("body {index} ('{name}'): {reason}")]
    BadTopology { index: usize, name: String, reason: String },
    #[error("body '{body}': mass {value} is not finite and non-negative")]
    InvalidMass { body: String, value: f64 },
    #[error("body '{body}': inertia tensor {reason}")]
    InvalidInertia { body: String, reason: String },
    #[error("joint '{joint}': {reason}")]
    InvalidJoint { joint: String, reason: String },
    #[error("{what}: expected length {expected}, got {got}")]
    DimensionMismatch { what: String, expected: usize, got: usize },
    #[error("{what}[{index}] = {value} is not finite")]
    NonFinite { what: String, index: usize, value: f64 },
    #[error("joint '{joint}': quaternion norm {norm} is not close to 1")]
    BadQuaternion { joint: String, norm: f64 },
    #[error("body index {index} out of range (model has {count} bodies)")]
    BodyOutOfRange { index: usize, count: usize },
    #[error("no body named '{0}'")]
    UnknownBody(String),
    #[error("no joint named '{0}'")]
    UnknownJoint(String),
    #[error("mass matrix is not positive definite (is a moving body massless?)")]
    MassMatrixNotPositiveDefinite,
    #[error("total mass {0} is not positive")]
    ZeroTotalMass(f64),
    #[error("{what} = {value} is invalid")]
    InvalidParameter { what: String, value: f64 },
}

pub type Result<T> = std::result::Result<T, DynamicsError>;

/// Checks that every entry of a slice is finite.
fn check_finite(what: &str, xs: &[f64]) -> Result<()> {
    match xs.iter().position(|x| !x.is_finite()) {
        Some(i) => Err(DynamicsError::NonFinite { what: what.to_string(), index: i, value: xs[i] }),
        None => Ok(()),
    }
}
