//! Torso-tracking gait control of the 11-dof sagittal model (thesis Ch. 5.5).
//!
//! Pure functions over plain data first, the engine runner last:
//!
//! - [`feedback`]: input–output feedback linearisation of the torso on the
//!   simplified control models of Fig. 5.8 — each stance foot a rigid link pinned
//!   at its measured centre of pressure (Fig. 5.8E), the swing leg driven by
//!   computed torque — with the PD error terms of Eqs. 5.47–5.49 and the
//!   double-stance load sharing of Eqs. 5.59–5.67. One linear solve gives all six
//!   joint torques (see the module docs for how it maps onto Eqs. 5.50–5.70).
//! - [`swing`]: a phase-indexed, C²-continuous swing trajectory (quintic
//!   boundary interpolation plus a clearance bump) and its computed-torque
//!   feedback (Eqs. 5.76–5.77).
//! - [`gait`]: the SLIP's walking limit cycle laid onto the ground (reference COM with
//!   velocity and acceleration, foot points, leg forces as planned shares).
//! - [`start`] and [`stop`]: gait initiation (a pendulum reference from rest into the
//!   walk) and termination (the capture-point loop that stops a walk in one double stance).
//! - [`gait_metrics`]: speed, step length, cadence and contacts per stance of a walk, as
//!   a gait lab measures them.
//! - [`phase`]: the gait phase state machine with blended leg loads.
//! - [`torques`]: commanded joint torque statistics of a run (quantiles, share over the
//!   effort limits, per kg beside human walking peaks).
//! - [`walk`]: the runner: spawns `urdf/sagittal11.urdf` in a planar Rapier
//!   world on a half-space and steps it at 1 kHz.
//!
//! # Status (measured, see `tests/control_*.rs` and `docs/experiments/2026-12-24-sagittal-walker-diary.md`)
//! - Quiet standing works (10 s, COM within 1 mm, pads carry the weight).
//! - Single stance works (9 s on one foot after a blended lift-off, COM
//!   within 1 mm, torso within 0.0005 rad), with the anchor stiction of
//!   `contact::stiction` (the runner's default) and on Eq. 3.2's friction.
//! - One step and stop (`walk::Scenario::Step`) works at the tested
//!   parameters (COM within 2.8 mm, both feet flat and sharing the load
//!   after the step) but is fragile: some neighbouring parameters fall when
//!   both feet leave flat at once. `gaitlab walk` runs standing and this
//!   step (JSON, GRF CSV, Rerun), and a `plugin::Character` with `Controller::PlanarWalk` runs the same
//!   `walk::Walker` in a Bevy app.
//! - Walking on the SLIP ([`gait`], `walk::Scenario::Walk`): from a start in motion at
//!   mid-stance, 0.6 m/s for 200 steps and more, each step through a double stance, the
//!   HAT COM within 3 mm of the SLIP, most neighbouring gaits at 0.6–0.8 m/s and 1.0 m/s on
//!   a softer SLIP walk too,
//!   with contact-mode damping ([`Gains::walking`]); the commanded hip torques exceed
//!   their limits in 1 % of the steps. At 1.2 m/s it walks on the volumetric pads on a
//!   soft SLIP but only within 2.6 cm of it, the knees saturating in a fifth of the steps
//!   (on Rapier's rigid contact, at a stiffer SLIP, within 1 cm; see the diary).
//! - Stopping ([`stop`]): the walk ends in one double stance on a step placed by the foot
//!   placement estimator, the capture point of a linear inverted pendulum brought to
//!   rest over the leading foot and then to the middle of the feet, and the model stands
//!   (every stop of the default gait tried).
//! - Starting ([`start`]): from quiet standing in the SLIP's double-stance stance, a
//!   pendulum reference carries the body into the walk at the trailing leg's lift-off
//!   (at 0.6–0.75 m/s; at 0.8 m/s the feet cannot gather the speed from rest).
//!
//! Four things were needed to make the torso controller stable on the
//! compliant pads at 1 kHz, each found by measurement: the start pose sinks
//! the pads to their static compression with the COM over mid-foot; a flat
//! foot is pinned at both pads with its arch spring free (a welded or one-pin
//! rigid foot drove the arch into a fast rocking mode); a foot is flat only
//! while *both* its pads are loaded, otherwise it is the one-pin rigid foot of
//! Fig. 5.8E (pinning an unloaded pad lets the model pull on the ground: the
//! foot being unloaded kept 15–56 N on its forefoot through a ground couple,
//! the release jolted the stance leg onto its toe, and the heel landing back on
//! anchored pads drove the arch to its joint limit and the ankle torque to
//! 10⁴ N m); and the measured
//! velocity is projected onto the stance constraints before the solve
//! ([`feedback::project_velocity`]), so the pads' few-hundred-hertz rocking
//! is not fed back through `J̇v`. Double-stance shares are planned, not
//! measured: shares taken from measured loads (as Eqs. 5.65–5.67 are written)
//! feed back on themselves, and quiet standing tipped onto one foot.

pub mod feedback;
pub mod fourier;
pub mod gait;
pub mod gait_metrics;
pub mod phase;
pub mod start;
pub mod stop;
pub mod swing;
pub mod torques;
pub mod trajectory;
pub mod walk;

use thiserror::Error;

/// Errors of the controllers and the runner.
#[derive(Debug, Error)]
pub enum ControlError {
    #[error("model: {0}")]
    Model(String),
    #[error("dynamics: {0}")]
    Dynamics(#[from] crate::dynamics::DynamicsError),
    #[error("simulation: {0}")]
    Sim(#[from] crate::sim::SimError),
    #[error("reference: {0}")]
    Reference(#[from] crate::reduced::ReducedError),
    #[error("control model is singular: {0}")]
    Singular(String),
    /// An option out of its range: `expected` says what the range is.
    #[error("bad option {name} = {value}: expected {expected}")]
    BadOption { name: String, value: f64, expected: &'static str },
    #[error(transparent)]
    Range(#[from] crate::range::OutOfRange),
}

pub type Result<T> = std::result::Result<T, ControlError>;

/// [`ControlError::BadOption`] for the first of `options` (name, value) that is not finite
/// and above zero; `expected` says so in the option's terms.
fn require_positive(options: &[(&str, f64)], expected: &'static str) -> Result<()> {
    match options.iter().find(|(_, value)| !(value.is_finite() && *value > 0.0)) {
        Some(&(name, value)) => Err(ControlError::BadOption { name: name.into(), value, expected }),
        None => Ok(()),
    }
}

/// PD gains of the torso error terms (Eqs. 5.47–5.49) and of the swing
/// feedback (Eq. 5.77). `k*` in s⁻², `d*` in s⁻¹: the error terms ν are
/// accelerations (Eqs. 5.44–5.46 add them to accelerations).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Gains {
    pub kx: f64,
    pub dx: f64,
    pub ky: f64,
    pub dy: f64,
    pub ktheta: f64,
    pub dtheta: f64,
    pub k_swing: f64,
    pub d_swing: f64,
    /// Contact-mode damping (N m s/rad) of hip, knee and ankle: each joint gets
    /// `−D (v − v_c)`, where `v − v_c` is the part of the measured velocity that the
    /// control model's stance constraints project away ([`feedback::project_velocity`]):
    /// the feet rocking and bouncing on their compliant pads, which the rigid pins of the
    /// control model do not have and so cannot damp. Zero wherever the model is exact.
    #[serde(default)]
    pub contact_damping: [f64; 3],
}

impl Gains {
    /// The thesis's values (Sec. 5.5.4): `K = D = 10³` for x and y and `10⁴`
    /// for θ. The thesis integrated with a variable-step method; at a fixed
    /// 1 ms step a velocity gain `D` with `D·dt ≥ 2` makes the sampled loop
    /// unstable (the velocity error is multiplied by `1 − D·dt` each step), so
    /// `dtheta = 10⁴` cannot be used as is at 1 kHz. The swing gains are not
    /// given in the thesis; these are critically damped at 8 Hz, the actuator
    /// bandwidth of Eq. 5.72.
    pub fn thesis() -> Self {
        let w = 8.0 * 2.0 * std::f64::consts::PI;
        Gains { kx: 1e3, dx: 1e3, ky: 1e3, dy: 1e3, ktheta: 1e4, dtheta: 1e4, k_swing: w * w, d_swing: 2.0 * w, contact_damping: [0.0; 3] }
    }

    /// Gains usable at a 1 kHz sample rate on the compliant-foot model:
    /// critically damped second-order error dynamics (ζ = 1) at 10 rad/s for
    /// the COM and 20 rad/s for the torso angle, swing as in [`Gains::thesis`].
    pub fn sampled() -> Self {
        let t = Self::thesis();
        Gains { kx: 100.0, dx: 20.0, ky: 100.0, dy: 20.0, ktheta: 400.0, dtheta: 40.0, ..t }
    }

    /// [`Gains::sampled`] with a stiffer vertical COM loop (20 rad/s, ζ = 1: `ky = 400`,
    /// `dy = 40`) and contact-mode damping of 5, 10 and 5 N m s/rad at hip, knee and ankle.
    /// Walking on the SLIP excites the feet's bounce and rocking on their pads (the
    /// trailing and landing feet bounce on their forefoot pads at ≈ 30 Hz, the body on its
    /// pads at ≈ 14 Hz), which the pinned feet of the control model neither see nor damp
    /// (the pads' own damping, Table B.1, is under 2 % of their elastic force). Without the
    /// contact-mode damping 1 of 59 neighbouring gaits (0.6–1.2 m/s) walked 20 steps; with
    /// it and `ky = 100`, `dy = 40` (ζ = 2) 16 did, and 63 of 77 around 0.8 m/s; with
    /// `ky = 400` 23 and 74 do (see `control::walk`), and the COM's sag while a knee
    /// saturates at 1.2 m/s recovers faster (at rest length 1.26 m, 20 kN/m, 0.5 rad, foot
    /// point 120 mm: COM error 38.9 → 28.7 mm, RMS 24.4 → 8.2 mm). The default gait then
    /// falls at 0.5 and 0.25 ms steps, where with `ky = 100` it walked; the 77 gaits around
    /// 0.8 m/s all walk at both (with `ky = 100`, 55 and 52).
    /// 3/6/3 and 8/15/8 N m s/rad of contact damping walked fewer (10 and 3 of 20 around
    /// 0.8 m/s against 13). At ζ = 1 and `ky = 100` without contact damping the stance
    /// foot's load grew into a 0–2000 N oscillation after 14 steps at 0.6 m/s.
    pub fn walking() -> Self {
        Gains { ky: 400.0, dy: 40.0, contact_damping: [5.0, 10.0, 5.0], ..Self::sampled() }
    }
}
