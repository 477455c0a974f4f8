//! `gaitlab drop`: one pad sphere carrying a mass, dropped until it rests.

use std::str::FromStr;

use crate::contact::{ContactLaw, Friction, HuntCrossley, VolumetricPad};
use crate::sim::{GroundKind, SimError, SimWorld};

/// Which contact the pad uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ContactKind {
    /// Gonthier volumetric sphere (Eqs. 4.1–4.2).
    Volumetric,
    /// Hunt–Crossley point contact (Eq. 3.1, Table A.2).
    HuntCrossley,
    /// Rapier's own rigid contact.
    Rigid,
}

impl FromStr for ContactKind {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        crate::range::parse_name(s)
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct DropParams {
    /// 2 (rapier2d, sagittal plane) or 3 (rapier3d).
    pub dim: u8,
    pub ground: GroundKind,
    pub contact: ContactKind,
    pub mass: f64,
    pub radius: f64,
    /// Volumetric stiffness k (N/m³); for Hunt–Crossley, Table A.2's k is used.
    pub stiffness: f64,
    /// Volumetric damping a (s/m).
    pub damping: f64,
    /// Initial gap between the sphere's lowest point and the ground (m).
    pub height: f64,
    pub max_time: f64,
}

impl Default for DropParams {
    /// The Table B.1 heel pad under 10 kg, 2 cm above a half-space.
    fn default() -> Self {
        let heel = VolumetricPad::HEEL;
        DropParams {
            dim: 3,
            ground: GroundKind::HalfSpace,
            contact: ContactKind::Volumetric,
            mass: 10.0,
            radius: heel.radius,
            stiffness: heel.stiffness,
            damping: heel.damping,
            height: 0.02,
            max_time: 60.0,
        }
    }
}

impl DropParams {
    /// Every number within its documented range.
    pub fn validate(&self) -> Result<(), SimError> {
        use crate::range::{above, within};
        above("mass (kg)", self.mass, 0.0, 1e6)?;
        above("radius (m)", self.radius, 0.0, 1.0)?;
        above("stiffness (N/m³)", self.stiffness, 0.0, 1e12)?;
        within("damping (s/m)", self.damping, 0.0, 1e3)?;
        within("height (m)", self.height, 0.0, 10.0)?;
        above("max time (s)", self.max_time, 0.0, 3600.0)?;
        Ok(())
    }

    pub fn law(&self) -> Result<ContactLaw, SimError> {
        Ok(match self.contact {
            ContactKind::HuntCrossley => ContactLaw::HuntCrossley { radius: self.radius, law: HuntCrossley::TABLE_A2.validated()? },
            _ => ContactLaw::Volumetric(
                VolumetricPad { radius: self.radius, stiffness: self.stiffness, damping: self.damping, friction: Friction::TABLE_B1 }
                    .validated()?,
            ),
        })
    }
}

#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct DropSummary {
    pub mass_kg: f64,
    pub radius_m: f64,
    pub stiffness: f64,
    pub gravity: f64,
    /// Depth of the sphere's lowest point below the ground surface at rest.
    pub static_penetration_m: f64,
    /// Last time the pad moved faster than 1 mm/s.
    pub settle_time_s: f64,
    /// Whether it came to rest before `max_time`.
    pub settled: bool,
    /// Largest contact impulse Rapier's solver applied to the pad (N s).
    pub max_rigid_impulse: f64,
    pub simulated_s: f64,
}

/// Runs the drop in the requested dimension.
pub fn run(p: &DropParams) -> Result<DropSummary, SimError> {
    run_observed(p, &mut |_| Ok::<(), SimError>(()))
}

/// Drops the pad until it rests (speed under 1 mm/s for 0.5 s) or `max_time`, showing
/// `observe` the world after every step (for recording).
pub fn run_observed<E: From<SimError>>(p: &DropParams, observe: &mut dyn FnMut(&dyn SimWorld) -> Result<(), E>) -> Result<DropSummary, E> {
    p.validate()?;
    let (law, rigid) = (p.law()?, p.contact == ContactKind::Rigid);
    let mut world: Box<dyn SimWorld> = match p.dim {
        2 => Box::new(crate::sim::dim2::drop_scene(p.ground, p.mass, p.height, law, rigid)?),
        3 => Box::new(crate::sim::dim3::drop_scene(p.ground, p.mass, p.height, law, rigid)?),
        d => return Err(SimError::Dimension(d).into()),
    };
    let motion = |w: &dyn SimWorld| w.body_motion("pad body").expect("the drop scene's body");
    let (mut max_impulse, mut settled_since, mut last_moving) = (0.0f64, None::<f64>, 0.0);
    while world.time() < p.max_time {
        world.step()?;
        observe(&*world)?;
        max_impulse = max_impulse.max(world.max_rigid_pad_impulse());
        if motion(&*world).1.norm() > 1.0e-3 {
            last_moving = world.time();
            settled_since = None;
        } else if settled_since.is_none() {
            settled_since = Some(world.time());
        }
        if settled_since.is_some_and(|t| world.time() - t >= 0.5) {
            break;
        }
    }
    let (center, _) = motion(&*world);
    Ok(DropSummary {
        mass_kg: p.mass,
        radius_m: p.radius,
        stiffness: p.stiffness,
        gravity: crate::sim::GRAVITY,
        static_penetration_m: p.radius - center.z,
        settle_time_s: last_moving,
        settled: settled_since.is_some(),
        max_rigid_impulse: max_impulse,
        simulated_s: world.time(),
    })
}
