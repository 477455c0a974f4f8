//! Stiction as an elastic anchor, for explicit time steps.
//!
//! Eq. 3.2 regularises Coulomb friction by velocity: μ(v) rises from 0 at v = 0 to μ_s
//! at v_s = 5 mm/s (Table B.1), a viscous slope of μ_s N / v_s near rest. Stepped
//! explicitly at 1 ms that slope is far too stiff for a light foot: with N = 500 N on a
//! 0.55 kg hindfoot, `dt μ_s N / (v_s m)` ≈ 110 ≫ 2, and the pads' velocity flips sign
//! every step (measured ±0.3 m/s on a loaded humanoid foot) while the foot ratchets
//! across the ground at ~0.1 m/s. The thesis's implicit integrator did not have to care.
//!
//! Here sticking is a tangential spring–damper from the pad to an anchor on the ground
//! (`F = −k s − c v`, with `s` the integrated material slip since the pad stuck), as long
//! as `|F| ≤ μ_s N`; beyond that the pad slips with the Eq. 3.2 coefficient taken at
//! least μ_s below v_s (the Stribeck curve without its regularisation to zero), and the
//! anchor is dragged along so that the spring carries the slip force. The spin couple
//! about the normal works the same way with a torsional spring `k r²`, `c r²` at the
//! pad's spin radius. Stiffnesses are chosen for stability, not as material data: the
//! defaults keep `ω dt` below 1 for a 0.5 kg link on two pads at 1 ms.

use nalgebra::{Unit, Vector3};

use super::friction::Friction;
use super::{ContactError, positive};

/// Anchor spring parameters (per pad).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Stiction {
    /// Tangential stiffness (N/m).
    pub stiffness: f64,
    /// Tangential damping (N s/m).
    pub damping: f64,
}

impl Default for Stiction {
    fn default() -> Self {
        Stiction { stiffness: 2.0e5, damping: 150.0 }
    }
}

impl Stiction {
    pub fn validated(self) -> Result<Self, ContactError> {
        positive("stiction stiffness", self.stiffness)?;
        positive("stiction damping", self.damping)?;
        Ok(self)
    }
}

/// Per-pad stick state: the spring's stretch since the pad stuck.
#[derive(Clone, Copy, Debug, PartialEq, Default, serde::Serialize)]
pub struct StickState {
    /// Tangential stretch (m, world frame).
    pub stretch: Vector3<f64>,
    /// Twist about the normal (rad).
    pub twist: f64,
    /// Whether the pad was sticking (not slipping) in the last evaluation.
    pub sticking: bool,
}

/// Friction force and spin couple of a pad in contact with the anchor model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StickForce {
    pub force: Vector3<f64>,
    /// Couple about the normal (N m, along `normal`).
    pub spin: f64,
    pub state: StickState,
}

/// μ while slipping at speed `v`: μ_s below v_s, then Eq. 3.2's blend to μ_d.
pub fn slip_coefficient(friction: &Friction, v: f64) -> f64 {
    if v <= friction.v_static { friction.mu_static } else { friction.coefficient(v) }
}

/// One step of the anchor model for a pad in contact: normal force magnitude `normal`,
/// material slip velocity `slip` (tangential), spin rate `spin_rate` about `n` and spin
/// radius `spin_radius`, from the previous `state` over a step `dt`.
#[allow(clippy::too_many_arguments)]
pub fn stick(
    params: &Stiction,
    friction: &Friction,
    n: &Unit<Vector3<f64>>,
    normal: f64,
    slip: &Vector3<f64>,
    spin_rate: f64,
    spin_radius: f64,
    state: &StickState,
    dt: f64,
) -> StickForce {
    let n = n.into_inner();
    let tangential = |v: Vector3<f64>| v - n * v.dot(&n);
    let v = tangential(*slip);
    // The stretch follows the tangent plane if the normal turned.
    let stretch = tangential(state.stretch) + v * dt;
    let limit = friction.mu_static * normal;
    let trial = -stretch * params.stiffness - v * params.damping;
    let (force, stretch, sticking) = if trial.norm() <= limit {
        (trial, stretch, true)
    } else {
        let f = trial / trial.norm() * slip_coefficient(friction, v.norm()) * normal;
        // Drag the anchor: the spring alone carries the slip force.
        (f, -f / params.stiffness, false)
    };
    let (k_spin, c_spin) = (params.stiffness * spin_radius * spin_radius, params.damping * spin_radius * spin_radius);
    let twist = state.twist + spin_rate * dt;
    let spin_limit = limit * spin_radius;
    let trial_spin = -k_spin * twist - c_spin * spin_rate;
    let (spin, twist) = if k_spin <= 0.0 {
        (0.0, 0.0)
    } else if trial_spin.abs() <= spin_limit {
        (trial_spin, twist)
    } else {
        let t = trial_spin.signum() * slip_coefficient(friction, spin_rate.abs() * spin_radius) * normal * spin_radius;
        (t, -t / k_spin)
    };
    StickForce { force, spin, state: StickState { stretch, twist, sticking } }
}
