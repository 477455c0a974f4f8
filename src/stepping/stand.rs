//! Quiet standing: the stance controller alone on the pads for a while, and what it
//! measured (COM sway, the pads' share of body weight, torques against effort limits).

use std::path::PathBuf;

use super::swing::{StepEvent, Stepper};
use super::telemetry::BalanceTelemetry;
use super::{Humanoid, Result, load_humanoid, standing_world};
use crate::sim::GRAVITY;
use crate::sim::dim3::World;

/// Options of [`run`].
#[derive(Clone, Debug)]
pub struct StandOptions {
    /// URDF (default `urdf/humanoid3d.urdf`).
    pub model: Option<PathBuf>,
    /// Simulated time (s).
    pub seconds: f64,
    /// The first this many seconds (landing on the pads) are left out of the sway figures.
    pub settle_s: f64,
}

impl Default for StandOptions {
    fn default() -> Self {
        StandOptions { model: None, seconds: 10.0, settle_s: 1.0 }
    }
}

/// What a quiet-standing run measured.
#[derive(Clone, Debug, serde::Serialize)]
pub struct StandSummary {
    pub seconds: f64,
    pub fell: bool,
    pub failure: Option<String>,
    pub body_weight_n: f64,
    /// Largest horizontal COM distance from its position at `settle_s` (m).
    pub max_com_sway_m: f64,
    /// RMS of the same distance (m).
    pub rms_com_sway_m: f64,
    /// COM speed at the end (m/s).
    pub final_speed_mps: f64,
    /// Mean over the run of the pads' vertical force over body weight.
    pub mean_load_fraction: f64,
    /// Largest |commanded torque| / effort limit.
    pub max_torque_ratio: f64,
    /// Steps taken (quiet standing should take none).
    pub steps_taken: usize,
    /// Simulated seconds per wall-clock second.
    pub realtime_factor: f64,
}

/// Stands the humanoid for `opts.seconds`, calling `observe` after every step.
pub fn run_with(opts: &StandOptions, mut observe: impl FnMut(&World, &Humanoid, &BalanceTelemetry, &[StepEvent])) -> Result<StandSummary> {
    crate::range::above("stand time (s)", opts.seconds, 0.0, 3600.0)?;
    crate::range::within("settle time (s)", opts.settle_s, 0.0, 60.0)?;
    let model = load_humanoid(opts.model.as_deref())?;
    let (mut world, h) = standing_world(&model)?;
    let (q, _) = h.state(&world)?;
    let mut stepper = Stepper::new(&h, &q)?;
    let weight = h.mass() * GRAVITY;
    let n = (opts.seconds / world.dt()).round() as usize;
    let settle = (opts.settle_s / world.dt()).round() as usize;
    let start = std::time::Instant::now();
    let mut s = StandSummary {
        seconds: 0.0,
        fell: false,
        failure: None,
        body_weight_n: weight,
        max_com_sway_m: 0.0,
        rms_com_sway_m: 0.0,
        final_speed_mps: 0.0,
        mean_load_fraction: 0.0,
        max_torque_ratio: 0.0,
        steps_taken: 0,
        realtime_factor: 0.0,
    };
    let mut reference = None;
    let (mut sway2, mut samples, mut load) = (0.0, 0usize, 0.0);
    let mut height = None;
    for k in 0..n {
        let (tel, ratio, _) = stepper.step(&mut world, &h)?;
        observe(&world, &h, &tel, &stepper.steps);
        s.max_torque_ratio = s.max_torque_ratio.max(ratio);
        load += h.total_pad_force(&world).z / weight;
        s.final_speed_mps = tel.com_velocity.norm();
        let standing = *height.get_or_insert(tel.com.z);
        if tel.com.z < super::push::FALLEN_HEIGHT_FRACTION * standing {
            s.fell = true;
            s.failure = Some(format!("COM at {:.3} m, below {} of standing", tel.com.z, super::push::FALLEN_HEIGHT_FRACTION));
            break;
        }
        if k >= settle {
            let c0 = *reference.get_or_insert(tel.com);
            let d = ((tel.com.x - c0.x).powi(2) + (tel.com.y - c0.y).powi(2)).sqrt();
            s.max_com_sway_m = s.max_com_sway_m.max(d);
            sway2 += d * d;
            samples += 1;
        }
        s.seconds = world.time();
    }
    s.rms_com_sway_m = if samples > 0 { (sway2 / samples as f64).sqrt() } else { 0.0 };
    s.mean_load_fraction = load / world.steps().max(1) as f64;
    s.steps_taken = stepper.steps.len();
    s.realtime_factor = s.seconds / start.elapsed().as_secs_f64().max(1e-9);
    Ok(s)
}

/// [`run_with`] without an observer.
pub fn run(opts: &StandOptions) -> Result<StandSummary> {
    run_with(opts, |_, _, _, _| {})
}
