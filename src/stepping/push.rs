//! Pushes and the push-recovery runner.
//!
//! A push of impulse `I` (N s) is a force `I / dt` at the torso COM held for one step, so
//! the whole body's linear momentum jumps by `I` (plus `dt` times the pad and gravity
//! forces of that step).
//!
//! [`run`] stands the humanoid for `settle_s`, pushes it, and runs the [`Stepper`] (stance
//! control, and stepping when the FPE and capture point both leave the support polygon)
//! for up to `max_time_s`, reporting the JSON keys of issue 7.

use std::path::PathBuf;

use nalgebra::Vector3;

use super::stance::StanceGains;
use super::swing::{StepEvent, StepParams, Stepper};
use super::telemetry::BalanceTelemetry;
use super::{Humanoid, Result, load_humanoid, standing_world};
use crate::sim::dim3::World;

/// Horizontal impulse of magnitude `ns` (N s) at `direction_deg` from the forward (+x) axis,
/// counter-clockwise seen from above (90° pushes to the left, +y).
pub fn horizontal_impulse(ns: f64, direction_deg: f64) -> Vector3<f64> {
    let a = direction_deg.to_radians();
    Vector3::new(a.cos(), a.sin(), 0.0) * ns
}

/// The one-step force that delivers `impulse` over a step `dt`.
pub fn push_force(impulse: &Vector3<f64>, dt: f64) -> Vector3<f64> {
    impulse / dt
}

/// Options of [`run`].
#[derive(Clone, Debug)]
pub struct PushOptions {
    /// URDF (default `urdf/humanoid3d.urdf`).
    pub model: Option<PathBuf>,
    /// Push impulse (N s) and direction (degrees from forward, about the vertical).
    pub impulse_ns: f64,
    pub direction_deg: f64,
    /// Quiet standing before the push (s).
    pub settle_s: f64,
    /// Longest run after the push (s).
    pub max_time_s: f64,
    /// Step when the 3DFPE and capture point leave the support polygon.
    pub stepping: bool,
    /// Stepping and stance parameters.
    pub step_params: StepParams,
    pub stance_gains: StanceGains,
}

impl Default for PushOptions {
    fn default() -> Self {
        PushOptions {
            model: None,
            impulse_ns: 10.0,
            direction_deg: 0.0,
            settle_s: 1.0,
            max_time_s: 5.0,
            stepping: true,
            step_params: StepParams::default(),
            stance_gains: StanceGains::default(),
        }
    }
}

/// Outcome of a push (the JSON keys of issue 7, plus diagnostics).
#[derive(Clone, Debug, serde::Serialize)]
pub struct PushSummary {
    /// Standing still (COM speed below 0.05 m/s for 0.3 s) within `max_time_s`, not fallen.
    pub recovered: bool,
    pub fell: bool,
    pub steps_taken: usize,
    pub fpe_at_contact_m: Vec<[f64; 2]>,
    pub placed_foot_m: Vec<[f64; 2]>,
    /// Largest Sec. 8.2 instability measure after the push.
    pub max_instability: f64,
    /// COM speed at the end of the run (m/s).
    pub final_speed_mps: f64,
    /// Time after the push when the stepping condition first held, if it did.
    pub step_needed_at_s: Option<f64>,
    /// Time after the push when standing still was reached.
    pub recovery_time_s: Option<f64>,
    /// Largest distance of the capture point outside the support polygon (m, ≤ 0 inside).
    pub max_capture_distance_m: f64,
    /// Largest COM displacement from its pre-push position (m).
    pub max_com_excursion_m: f64,
    /// Largest |commanded torque| / effort limit over all actuated joints.
    pub max_torque_ratio: f64,
    /// Largest |applied torque| / effort limit (≤ 1 by saturation).
    pub max_applied_ratio: f64,
    /// Largest |commanded torque| of each actuated joint after the push (N m, before
    /// saturation), and its effort limit.
    pub peak_joint_torque_nm: std::collections::BTreeMap<String, f64>,
    pub effort_limit_nm: std::collections::BTreeMap<String, f64>,
    /// Why the run stopped early, if it fell (a blown-up simulation is an error instead).
    pub failure: Option<String>,
    /// Every step taken, with its target and timing.
    pub steps: Vec<StepEvent>,
}

/// Speed below which the humanoid counts as standing still (m/s).
pub const STILL_SPEED: f64 = 0.05;
/// How long it must stay that slow (s).
pub const STILL_TIME: f64 = 0.3;

/// Fallen: COM below this fraction of its standing height.
pub const FALLEN_HEIGHT_FRACTION: f64 = 0.7;

impl PushOptions {
    /// Every number within its documented range.
    pub fn validate(&self) -> Result<()> {
        use crate::range::{above, within};
        within("push impulse (N s)", self.impulse_ns, 0.0, 1e4)?;
        within("push direction (degrees)", self.direction_deg, -360.0, 360.0)?;
        within("settle time (s)", self.settle_s, 0.0, 60.0)?;
        above("run time after the push (s)", self.max_time_s, 0.0, 600.0)?;
        Ok(())
    }
}

/// Stand, push, recover (stepping when the estimate says so, if `opts.stepping`).
pub fn run(opts: &PushOptions) -> Result<PushSummary> {
    run_with(opts, |_, _, _, _| {})
}

/// [`run`], calling `observe(world, humanoid, telemetry, steps so far)` after every step
/// (settling included), e.g. to record it.
pub fn run_with(opts: &PushOptions, mut observe: impl FnMut(&World, &Humanoid, &BalanceTelemetry, &[StepEvent])) -> Result<PushSummary> {
    opts.validate()?;
    let model = load_humanoid(opts.model.as_deref())?;
    let (mut world, h) = standing_world(&model)?;
    let (q, _) = h.state(&world)?;
    let mut stepper = Stepper::new(&h, &q)?;
    stepper.params = opts.step_params;
    stepper.stance.gains = opts.stance_gains;
    if !opts.stepping {
        stepper.params.max_steps = 0;
    }
    let settle_steps = (opts.settle_s / world.dt()).round() as usize;
    for _ in 0..settle_steps {
        let (tel, _, _) = stepper.step(&mut world, &h)?;
        observe(&world, &h, &tel, &stepper.steps);
    }
    let (q, _) = h.state(&world)?;
    let c0 = h.dynamics.center_of_mass(&q)?;
    let standing_height = c0.z;
    let impulse = horizontal_impulse(opts.impulse_ns, opts.direction_deg);
    let mut s = PushSummary {
        recovered: false,
        fell: false,
        steps_taken: 0,
        fpe_at_contact_m: Vec::new(),
        placed_foot_m: Vec::new(),
        max_instability: 0.0,
        final_speed_mps: 0.0,
        step_needed_at_s: None,
        recovery_time_s: None,
        max_capture_distance_m: f64::NEG_INFINITY,
        max_com_excursion_m: 0.0,
        max_torque_ratio: 0.0,
        max_applied_ratio: 0.0,
        peak_joint_torque_nm: h.actuated.iter().map(|a| (a.name.clone(), 0.0)).collect(),
        effort_limit_nm: h.actuated.iter().map(|a| (a.name.clone(), a.effort)).collect(),
        failure: None,
        steps: Vec::new(),
    };
    let t_push = world.time();
    let steps = (opts.max_time_s / world.dt()).round() as usize;
    let mut still_since: Option<f64> = None;
    for k in 0..steps {
        if k == 0 {
            h.apply_impulse(&mut world, &impulse)?;
        }
        let (tel, cmd, app) = stepper.step(&mut world, &h)?;
        observe(&world, &h, &tel, &stepper.steps);
        let t = tel.time - t_push;
        s.max_torque_ratio = s.max_torque_ratio.max(cmd);
        s.max_applied_ratio = s.max_applied_ratio.max(app);
        for (a, t) in h.actuated.iter().zip(&stepper.last_torques) {
            if let Some(p) = s.peak_joint_torque_nm.get_mut(&a.name) {
                *p = p.max(t.abs());
            }
        }
        s.max_instability = s.max_instability.max(tel.instability.unwrap_or(0.0));
        if tel.capture_distance.is_finite() {
            s.max_capture_distance_m = s.max_capture_distance_m.max(tel.capture_distance);
        }
        let dc = tel.com - c0.coords;
        s.max_com_excursion_m = s.max_com_excursion_m.max(Vector3::new(dc.x, dc.y, 0.0).norm());
        if k > 0 && tel.step_needed && s.step_needed_at_s.is_none() {
            s.step_needed_at_s = Some(t);
        }
        s.final_speed_mps = tel.com_velocity.norm();
        if tel.com.z < FALLEN_HEIGHT_FRACTION * standing_height {
            s.fell = true;
            s.failure = Some(format!("COM at {:.3} m, below {FALLEN_HEIGHT_FRACTION} of standing", tel.com.z));
            break;
        }
        if t > 0.2 && s.final_speed_mps < STILL_SPEED && stepper.swinging().is_none() {
            let since = *still_since.get_or_insert(t);
            if t - since >= STILL_TIME {
                s.recovered = true;
                s.recovery_time_s = Some(since);
                break;
            }
        } else {
            still_since = None;
        }
    }
    s.steps = stepper.steps.clone();
    s.steps_taken = s.steps.len();
    s.fpe_at_contact_m = s.steps.iter().filter_map(|e| e.fpe_at_contact).collect();
    s.placed_foot_m = s.steps.iter().map(|e| e.placed).collect();
    Ok(s)
}
