//! URDF writer for the shipped gait models (`gaitlab model --kind … --height H --mass M`).
//!
//! * `peasgood7`: the 7-segment, 9-dof planar model of Fig. 3.1 with the LifeMod
//!   parameters of Table A.1 (exact at 1.696 m, 64.74 kg; lengths scale with height,
//!   masses with mass, inertias with mass × length²), Hunt–Crossley heel and metatarsal
//!   points (Table A.2).
//! * `sagittal11`: the 11-dof planar model of Fig. 5.7 with Winter's segment values
//!   (Table A.1 formulas), two-segment feet with a flexible midfoot and the heel and
//!   forefoot pads of Table B.1.
//! * `humanoid3d`: 23 dof: floating pelvis, 3-dof lumbar, 3-dof hips, knees, 2-dof
//!   ankles, midfoot; de Leva's male tables; arms and head welded to the torso
//!   (`humanoid3d-arms`: 25 dof, each arm on a shoulder pitch joint); Table B.1
//!   feet with one heel and two forefoot pads each.
//!
//! Planar models are 3D URDFs whose moving joints all rotate about y: the floating base
//! is `world →(prismatic x) base_x →(prismatic z) base_z →(revolute −y) hat`, as in
//! compass_gait.urdf, so one file serves rapier2d and rapier3d. Every rotation axis is
//! (0, −1, 0): angles are counter-clockwise in the sagittal view with x forward and z up
//! (hip flexion, knee extension and ankle dorsiflexion are positive). At zero
//! coordinates the model stands upright and its heel pads touch z = 0.

use std::str::FromStr;

use super::anthropometry::{foot_b1, lifemod};
use super::error::ModelError;
use super::pads::{FOREFOOT_RADIUS, HEEL_RADIUS};

mod humanoid;
mod planar;
mod writer;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ModelKind {
    Peasgood7,
    /// peasgood7's body on the two-segment feet of Table B.1 (volumetric heel and forefoot
    /// pads, the flexible midfoot): what the Ch. 4 foot changes in the Ch. 3 walker.
    Peasgood7TwoSegmentFoot,
    Sagittal11,
    Humanoid3d,
    /// humanoid3d with each upper arm on a shoulder pitch joint (forearm and hand welded to
    /// it): arms a walker swings against the legs.
    Humanoid3dArms,
}

impl ModelKind {
    /// Default person: Table A.1 LifeMod body for `peasgood7`, else 1.80 m, 80 kg (Ch. 5.3).
    pub fn default_size(self) -> (f64, f64) {
        match self {
            ModelKind::Peasgood7 | ModelKind::Peasgood7TwoSegmentFoot => (lifemod::BODY_HEIGHT, lifemod::BODY_MASS),
            _ => (1.80, 80.0),
        }
    }
    pub fn name(self) -> &'static str {
        match self {
            ModelKind::Peasgood7 => "peasgood7",
            ModelKind::Peasgood7TwoSegmentFoot => "peasgood7-two-segment-foot",
            ModelKind::Sagittal11 => "sagittal11",
            ModelKind::Humanoid3d => "humanoid3d",
            ModelKind::Humanoid3dArms => "humanoid3d-arms",
        }
    }
}

impl FromStr for ModelKind {
    type Err = ModelError;
    fn from_str(s: &str) -> Result<Self, ModelError> {
        match s {
            "peasgood7" => Ok(ModelKind::Peasgood7),
            "peasgood7-two-segment-foot" => Ok(ModelKind::Peasgood7TwoSegmentFoot),
            "sagittal11" => Ok(ModelKind::Sagittal11),
            "humanoid3d" => Ok(ModelKind::Humanoid3d),
            "humanoid3d-arms" => Ok(ModelKind::Humanoid3dArms),
            _ => Err(ModelError::BadParameter {
                name: "kind".into(),
                value: s.into(),
                reason: "expected peasgood7, peasgood7-two-segment-foot, sagittal11, humanoid3d or humanoid3d-arms".into(),
            }),
        }
    }
}

/// URDF text of a model for a person of `height_m` and `mass_kg`.
pub fn generate(kind: ModelKind, height_m: f64, mass_kg: f64) -> Result<String, ModelError> {
    check("height_m", height_m, 0.5, 2.5)?;
    check("mass_kg", mass_kg, 10.0, 300.0)?;
    Ok(match kind {
        ModelKind::Peasgood7 => planar::peasgood7(height_m, mass_kg, false),
        ModelKind::Peasgood7TwoSegmentFoot => planar::peasgood7(height_m, mass_kg, true),
        ModelKind::Sagittal11 => planar::sagittal11(height_m, mass_kg),
        ModelKind::Humanoid3d => humanoid::humanoid3d(height_m, mass_kg, false),
        ModelKind::Humanoid3dArms => humanoid::humanoid3d(height_m, mass_kg, true),
    })
}

fn check(name: &str, v: f64, lo: f64, hi: f64) -> Result<(), ModelError> {
    if !v.is_finite() || v < lo || v > hi {
        return Err(ModelError::BadParameter { name: name.into(), value: v.to_string(), reason: format!("must lie in [{lo}, {hi}]") });
    }
    Ok(())
}

const HIP_LIMIT: (f64, f64) = (-0.52, 2.09);
const KNEE_LIMIT: (f64, f64) = (-2.3, 0.0);
const ANKLE_LIMIT: (f64, f64) = (-0.87, 0.52);
const MIDFOOT_LIMIT: (f64, f64) = (-0.35, 0.35);

/// A joint about −y (the sagittal pitch axis every generated leg joint turns about).
#[allow(clippy::too_many_arguments)]
fn pitch_joint(
    u: &mut writer::Urdf,
    name: &str,
    parent: &str,
    child: &str,
    xyz: [f64; 3],
    limit: (f64, f64),
    effort: f64,
    damping: f64,
    spring: f64,
) {
    u.joint(&writer::JointSpec {
        name,
        kind: "revolute",
        parent,
        child,
        xyz,
        axis: writer::NEG_Y,
        limit: Some(limit),
        effort,
        damping,
        spring,
    });
}

/// Table B.1's passive midfoot between a hindfoot and its forefoot, at the tarsal point.
fn midfoot_joint(u: &mut writer::Urdf, name: &str, hindfoot: &str, forefoot: &str, tarsal: [f64; 3]) {
    pitch_joint(u, name, hindfoot, forefoot, tarsal, MIDFOOT_LIMIT, 0.0, foot_b1::MIDFOOT_DAMPING, foot_b1::MIDFOOT_STIFFNESS);
}

fn sides() -> [(&'static str, f64); 2] {
    [("l", 1.0), ("r", -1.0)]
}

/// Table B.1 foot geometry in the hindfoot (ankle) frame, scaled by `s`.
struct FootGeometry {
    /// Tarsal joint, heel pad centre, hindfoot COM: ankle frame.
    tarsal: [f64; 3],
    heel: [f64; 3],
    hind_com: [f64; 3],
    /// Forefoot pad centre and forefoot COM: tarsal frame.
    fore: [f64; 3],
    fore_com: [f64; 3],
    heel_radius: f64,
    fore_radius: f64,
}

fn foot_geometry(s: f64) -> FootGeometry {
    let [ax, az] = foot_b1::ANKLE;
    let [hx, hz] = foot_b1::HEEL;
    let [fx, fz] = foot_b1::FOREFOOT;
    let tarsal = [-ax * s, 0.0, -az * s];
    let heel = [(hx - ax) * s, 0.0, (hz - az) * s];
    // Hindfoot COM at the centroid of ankle, tarsal joint and heel (our choice; Table B.1
    // gives none); forefoot COM at the centre of r_F (Table B.1).
    let hind_com = [(tarsal[0] + heel[0]) / 3.0, 0.0, (tarsal[2] + heel[2]) / 3.0];
    FootGeometry {
        tarsal,
        heel,
        hind_com,
        fore: [fx * s, 0.0, fz * s],
        fore_com: [fx * s / 2.0, 0.0, fz * s / 2.0],
        heel_radius: HEEL_RADIUS * s,
        fore_radius: FOREFOOT_RADIUS * s,
    }
}
