//! Reduced gait models (thesis Ch. 5.1–5.4): the SLIP (monopod and biped),
//! walking limit cycles of the bipedal SLIP, the bipedal ASLIP with its SLIP
//! embedding in single and double stance, and the articulated-leg LASLIP.
//!
//! All models share one integrator ([`ode`], Dormand–Prince 5(4) with dense
//! output and event location) and one hybrid engine ([`slip::simulate_augmented`]).
//! Every trajectory implements [`Reference`]: the state a tracking controller
//! needs at any time t, read from the dense output (no re-integration).

pub mod aslip;
pub mod human_gait;
pub mod laslip;
pub mod limit_cycle;
pub mod ode;
pub mod run;
pub mod slip;

pub use aslip::{AslipParams, AslipTrajectory, DoubleStanceControls};
pub use laslip::{LaslipGeometry, LaslipParams, LaslipRun, LegState};
pub use limit_cycle::{CycleTarget, LimitCycle, find_limit_cycle, step_map, stride_map};
pub use ode::OdeOptions;
pub use run::{GaitRun, GaitSample, ModelKind, RunOptions, run_gait, run_gait_with};
pub use slip::{LegPlacement, SlipEvent, SlipParams, SlipState, SlipTrajectory, Stop, simulate};

use serde::{Deserialize, Serialize};

/// Errors of the reduced models.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ReducedError {
    #[error("bad parameter {name} = {value}")]
    BadParameter { name: String, value: f64 },
    #[error("non-finite value in {what}")]
    NonFinite { what: String },
    #[error("integration failed at t = {t}: {reason}")]
    Integration { t: f64, reason: String },
    #[error(
        "the mass fell at t = {t:.2} s (its height {y:.3} m): a walking limit cycle of the open-loop SLIP is unstable (its Floquet multipliers), so the rounding of each step grows until it falls"
    )]
    Fell { t: f64, y: f64 },
    #[error(transparent)]
    Range(#[from] crate::range::OutOfRange),
    #[error("not a walking step: events {events}")]
    NotWalking { events: String },
    #[error("no limit cycle found: {reason}")]
    NoLimitCycle { reason: String },
    #[error("singular {what} at t = {t}")]
    Singular { what: String, t: f64 },
    #[error("{what} out of the leg's reach at t = {t} (distance {distance} m)")]
    OutOfReach { what: String, t: f64, distance: f64 },
}

/// Contact configuration of a biped at an instant.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum GaitPhase {
    Flight,
    SingleStance {
        stance: usize,
    },
    /// `leading` is the leg that touched down last.
    DoubleStance {
        leading: usize,
    },
}

/// What a tracking controller reads from a reference model at time t.
/// Torso angle follows the ASLIP convention (Eq. 5.10): the angle of the
/// hip-to-COM axis from +x, so upright is π/2.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct RefSample {
    pub t: f64,
    pub com: [f64; 2],
    pub com_vel: [f64; 2],
    pub com_acc: [f64; 2],
    pub torso: f64,
    pub torso_rate: f64,
    pub torso_acc: f64,
    /// Ground contact point of each leg in stance.
    pub contacts: [Option<[f64; 2]>; 2],
    /// Ground reaction force of each leg (zero in swing).
    pub grf: [[f64; 2]; 2],
    pub phase: GaitPhase,
}

/// A model trajectory that can be sampled at any time in `[t_start, t_end]`
/// (clamped outside). Sampling costs two binary searches and one polynomial
/// evaluation of the dense output.
pub trait Reference {
    fn t_start(&self) -> f64;
    fn t_end(&self) -> f64;
    fn sample(&self, t: f64) -> RefSample;
}

/// Anthropometry of the thesis subject (1.80 m, 80 kg man) from Winter's
/// segment tables (Winter, *Biomechanics and Motor Control of Human
/// Movement*), which the thesis cites as \[110\]:
/// - HAT (head, arms, trunk) mass fraction 0.678 → 54.2 kg (thesis m);
/// - HAT length 0.288 H (greater trochanter to glenohumeral joint), COM at
///   0.626 of it above the hip → `hip_to_com` L = 0.626 · 0.288 · H = 0.3245 m;
/// - HAT radius of gyration 0.496 of its length → J = 3.58 kg m² (thesis 3.6);
/// - the LASLIP legs of Sec. 5.4.4 (L1 = L2 = 0.48 m, AnkleY = 0.068 m).
///
/// The SLIP leg runs from the HAT COM to the ground, so its rest length is
/// matched to the articulated leg (Sec. 5.4.1 asks for this) with the knee at
/// its swing angle β_SW = −12° (Sec. 5.4.4), so that the SLIP foot at
/// touchdown lies in the LASLIP leg's workspace:
/// `r0 = L + sqrt(L1² + L2² + 2 L1 L2 cos β_SW) + AnkleY = 1.3472 m`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Anthropometry {
    pub height: f64,
    pub body_mass: f64,
    pub thigh: f64,
    pub shank: f64,
    pub ankle_height: f64,
    /// Knee angle in swing β_SW (rad).
    pub knee_swing: f64,
}

impl Anthropometry {
    pub fn thesis() -> Self {
        Self { height: 1.80, body_mass: 80.0, thigh: 0.48, shank: 0.48, ankle_height: 0.068, knee_swing: (-12f64).to_radians() }
    }
    pub fn hat_mass(&self) -> f64 {
        0.678 * self.body_mass
    }
    pub fn hat_length(&self) -> f64 {
        0.288 * self.height
    }
    /// Hip joint to HAT COM distance L.
    pub fn hip_to_com(&self) -> f64 {
        0.626 * self.hat_length()
    }
    pub fn hat_inertia(&self) -> f64 {
        self.hat_mass() * (0.496 * self.hat_length()).powi(2)
    }
    /// SLIP leg rest length r0 (COM to ground with a straight leg).
    pub fn slip_rest_length(&self) -> f64 {
        let hip_ankle = (self.thigh.powi(2) + self.shank.powi(2) + 2.0 * self.thigh * self.shank * self.knee_swing.cos()).sqrt();
        self.hip_to_com() + hip_ankle + self.ankle_height
    }
}
