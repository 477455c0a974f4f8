//! Foot-pad parameters, the URDF pad declaration format, and the rules that turn a
//! foot's point spheres or box corners into pads.
//!
//! # Declaring pads in URDF
//!
//! Pads are ordinary sphere `<collision>` elements, so every URDF tool still parses
//! and draws them; an optional extension element in the same `<link>` carries the
//! contact parameters:
//!
//! ```xml
//! <robot name="walker" xmlns:gaitlab="urn:gaitlab:urdf">
//!   <link name="r_hindfoot">
//!     <collision name="pad_r_heel">
//!       <origin xyz="-0.0066 0 -0.0359"/>
//!       <geometry><sphere radius="0.0459"/></geometry>
//!     </collision>
//!     <gaitlab:pad collision="pad_r_heel" k="3.72e7" a="0.0648"
//!                  mu_static="0.6" mu_dynamic="0.5" v_static="0.005" v_dynamic="0.01"/>
//!   </link>
//! </robot>
//! ```
//!
//! * A sphere collision whose `name` starts with `pad_` is a pad, with or without a
//!   `<gaitlab:pad>`; a `<gaitlab:pad collision="NAME">` also makes a sphere collision of
//!   another name a pad. Pad spheres are removed from [`Body::shapes`](super::tree::Body)
//!   (they become volumetric-contact colliders, not rigid ones).
//! * `<gaitlab:pad name="…" xyz="x y z" radius="R" …/>` without `collision` declares a
//!   pad that has no collision element.
//! * Attributes (all optional): `k` (N/m³), `a` (s/m) of Eq. 4.1; `mu_static`,
//!   `mu_dynamic`, `v_static`, `v_dynamic` (m/s) of Eq. 3.2; `preset="heel"` (default)
//!   or `preset="forefoot"` picks the Table B.1 values omitted attributes default to.
//!   `law="hunt_crossley"` makes the pad a Hunt–Crossley point (Eq. 3.1) at the sphere
//!   centre with `k` (N/m^p), `p`, `c_max` (N s/m), `y_max` (m) and Table A.2 defaults.
//! * An undeclared `gaitlab:` prefix is bound to `urn:gaitlab:urdf` automatically.

use super::tree::{PadLaw, PadSpec};
use crate::contact::{Friction, HuntCrossley, VolumetricPad};
use nalgebra::Point3;

/// The XML namespace of the extension elements.
pub const GAITLAB_NS: &str = "urn:gaitlab:urdf";

/// Contact parameters of a pad (everything except its name, centre and radius).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PadParams {
    pub law: PadLaw,
    /// Volumetric stiffness k (N/m³), Eq. 4.1.
    pub stiffness: f64,
    /// Volumetric damping a (s/m), Eq. 4.1.
    pub damping: f64,
    pub mu_static: f64,
    pub mu_dynamic: f64,
    pub v_static: f64,
    pub v_dynamic: f64,
}

impl PadParams {
    /// Table B.1 heel pad: k_H = 3.72e7 N/m³, d_H = 0.0648, μ_s = 0.6, μ_d = 0.5,
    /// v_s = 0.005 m/s, v_d = 0.01 m/s.
    /// The numbers live once, in `contact::VolumetricPad::HEEL`.
    pub const HEEL: PadParams = PadParams {
        law: PadLaw::Volumetric,
        stiffness: VolumetricPad::HEEL.stiffness,
        damping: VolumetricPad::HEEL.damping,
        mu_static: Friction::TABLE_B1.mu_static,
        mu_dynamic: Friction::TABLE_B1.mu_dynamic,
        v_static: Friction::TABLE_B1.v_static,
        v_dynamic: Friction::TABLE_B1.v_dynamic,
    };
    /// Table B.1 forefoot pad: k_F = 4.06e8 N/m³, d_F = 4.12e-3, same friction as the heel.
    pub const FOREFOOT: PadParams =
        PadParams { stiffness: VolumetricPad::FOREFOOT.stiffness, damping: VolumetricPad::FOREFOOT.damping, ..Self::HEEL };
    /// Table A.2 Hunt–Crossley point: k_L = 8e5, p = 2.2, y_1 = 0.01 m, c_max = 1000 N s/m,
    /// μ_s = 0.8, μ_d = 0.2, v_s = 0.05 m/s, v_d = 2 m/s.
    pub const HUNT_CROSSLEY: PadParams = PadParams {
        law: PadLaw::HuntCrossley {
            k: HuntCrossley::TABLE_A2.stiffness,
            p: HuntCrossley::TABLE_A2.exponent,
            c_max: HuntCrossley::TABLE_A2.max_damping,
            y_max: HuntCrossley::TABLE_A2.damping_depth,
        },
        stiffness: 0.0,
        damping: 0.0,
        mu_static: Friction::TABLE_A2.mu_static,
        mu_dynamic: Friction::TABLE_A2.mu_dynamic,
        v_static: Friction::TABLE_A2.v_static,
        v_dynamic: Friction::TABLE_A2.v_dynamic,
    };

    pub fn pad(&self, name: impl Into<String>, center: Point3<f64>, radius: f64) -> PadSpec {
        PadSpec {
            name: name.into(),
            center,
            radius,
            stiffness: self.stiffness,
            damping: self.damping,
            mu_static: self.mu_static,
            mu_dynamic: self.mu_dynamic,
            v_static: self.v_static,
            v_dynamic: self.v_dynamic,
            law: self.law,
        }
    }
}

/// Table B.1 heel sphere radius (diameter 9.18 cm).
pub const HEEL_RADIUS: f64 = VolumetricPad::HEEL.radius;
/// Table B.1 forefoot sphere radius (diameter 3.30 cm).
pub const FOREFOOT_RADIUS: f64 = VolumetricPad::FOREFOOT.radius;

/// Turn point-like sphere collisions (radius ≤ `max_radius`; atlas_minimal_contact.urdf
/// has 8 zero-radius spheres per foot) into pads of radius `radius`. The pad centre is
/// raised by `radius` along the world vertical (+z at zero joint coordinates) so the
/// sphere's lowest point is the original point.
#[derive(Clone, Debug, PartialEq)]
pub struct PointPadRule {
    /// Links to convert; empty means every link.
    pub links: Vec<String>,
    pub max_radius: f64,
    pub radius: f64,
    pub params: PadParams,
}

impl Default for PointPadRule {
    fn default() -> Self {
        PointPadRule { links: Vec::new(), max_radius: 0.0, radius: 0.01, params: PadParams::HEEL }
    }
}

/// Turn the four bottom corners (lowest face at zero joint coordinates) of every box
/// collision on the listed links into pads of radius `radius`, each inset by `radius`
/// from the box's sides and bottom so the pad stays inside the box. The box itself is
/// removed from the shapes.
#[derive(Clone, Debug, PartialEq)]
pub struct BoxPadRule {
    /// Links to convert; empty means every link whose name contains "foot" or "ankle".
    pub links: Vec<String>,
    pub radius: f64,
    pub params: PadParams,
}

impl Default for BoxPadRule {
    fn default() -> Self {
        BoxPadRule { links: Vec::new(), radius: 0.01, params: PadParams::HEEL }
    }
}

impl BoxPadRule {
    pub fn applies_to(&self, link: &str) -> bool {
        if self.links.is_empty() {
            let l = link.to_ascii_lowercase();
            l.contains("foot") || l.contains("ankle")
        } else {
            self.links.iter().any(|n| n == link)
        }
    }
}

impl PointPadRule {
    pub fn applies_to(&self, link: &str) -> bool {
        self.links.is_empty() || self.links.iter().any(|n| n == link)
    }
}

/// The height of the lowest point of any pad (sphere bottom, or Hunt–Crossley point) of
/// `model` with its bodies at `poses` (one per body, world frame): how far a start pose
/// must be lifted to rest on the ground. `None` without pads.
pub fn lowest_pad_point(model: &super::Model, poses: &[nalgebra::Isometry3<f64>]) -> Option<f64> {
    model.bodies.iter().zip(poses).flat_map(|(b, p)| b.pads.iter().map(move |pad| (p * pad.center).z - pad.radius)).min_by(f64::total_cmp)
}
