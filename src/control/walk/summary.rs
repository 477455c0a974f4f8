//! What a walk reports: the per-step sample (and its CSV row), the touchdowns and the
//! summary with its gait-lab measures, the stop's outcome and the gait's timing.

use std::collections::BTreeMap;

use crate::control::gait::CycleStep;
use crate::control::gait_metrics::{self, ContactCounter};
use crate::control::phase::Phase;
use crate::control::stop::CaptureCommand;
use crate::control::torques::{LegPhase, RunTorques, TorqueStats};

/// One logged instant.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct WalkSample {
    pub t: f64,
    pub com: [f64; 2],
    pub com_ref: [f64; 2],
    pub torso: f64,
    pub torso_ref: f64,
    /// Vertical and horizontal (+x) ground force on each foot (N), left then right.
    pub loads: [f64; 2],
    pub horizontal: [f64; 2],
    /// `[heel, forefoot]` vertical pad loads of each foot (N).
    pub pads: [[f64; 2]; 2],
    pub tau: [[f64; 3]; 2],
    /// Measured `[hip, knee, ankle]` angles of each leg (rad), like `tau`.
    pub joints: [[f64; 3]; 2],
    /// Measured centre of pressure (world x, m) of each loaded foot.
    pub cop: [Option<f64>; 2],
    pub phase: Phase,
    /// The capture-point loop of a stop under way.
    pub capture: Option<CaptureCommand>,
}

impl WalkSample {
    /// The columns of [`WalkSample::csv_row`].
    pub fn csv_header() -> String {
        let mut cols = vec!["time_s".to_string()];
        for side in ["left", "right"] {
            cols.extend(["vertical_n", "horizontal_n", "cop_x_m"].map(|c| format!("{side}_{c}")));
        }
        for unit in ["rad", "nm"] {
            for side in ["left", "right"] {
                cols.extend(["hip", "knee", "ankle"].map(|j| format!("{side}_{j}_{unit}")));
            }
        }
        cols.join(",")
    }

    /// One CSV row: time, each foot's vertical and horizontal ground force and centre of
    /// pressure (empty while the foot is unloaded), then each leg's hip, knee and ankle
    /// angles and commanded torques.
    pub fn csv_row(&self) -> String {
        let mut out = format!("{:.4}", self.t);
        for k in 0..2 {
            let cop = self.cop[k].map_or(String::new(), |x| format!("{x:.5}"));
            out += &format!(",{:.3},{:.3},{cop}", self.loads[k], self.horizontal[k]);
        }
        for rows in [&self.joints, &self.tau] {
            for leg in rows.iter() {
                for v in leg {
                    out += &format!(",{v:.5}");
                }
            }
        }
        out
    }
}

/// A touchdown of a walk: when (s) and where the HAT COM was (world x, m).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct TouchdownAt {
    pub time_s: f64,
    pub hat_com_x_m: f64,
}

/// Summary; the JSON keys plus what the tests need.
#[derive(Clone, Debug, serde::Serialize)]
pub struct WalkSummary {
    pub steps_completed: usize,
    pub fell: bool,
    /// Why the run stopped early (fall or controller failure), if it did.
    pub stop_reason: Option<String>,
    pub double_stance_phases: usize,
    pub single_stance_s: f64,
    /// HAT COM against the reference COM (the thesis tracks the torso COM).
    pub max_com_tracking_error_m: f64,
    /// The largest COM error of each step: entry 0 from the start to the first touchdown,
    /// entry k from touchdown k to the next; the last is the step under way.
    pub max_com_tracking_error_by_step_m: Vec<f64>,
    /// Each touchdown: its time and the HAT COM's x then, so the speed walked between any
    /// two is plain to see.
    pub touchdowns: Vec<TouchdownAt>,
    pub rms_com_tracking_error_m: f64,
    /// HAT COM speed, step length and cadence over the last [`super::STEADY_STEPS`] steps (all
    /// of them if fewer; none before two touchdowns).
    pub mean_speed_mps: Option<f64>,
    pub step_length_m: Option<f64>,
    pub cadence_steps_per_min: Option<f64>,
    /// Most separate ground contacts of one foot in one stance, read from its load as a
    /// force plate would ([`crate::control::gait_metrics::ContactCounter`]): 1 for clean landings, 2 or
    /// more for touch-and-go.
    pub contacts_per_stance: usize,
    pub max_torso_error_rad: f64,
    pub peak_joint_torque_nm: BTreeMap<String, f64>,
    /// The commanded torques of each joint kind (`hip`, `knee`, `ankle`, both legs) over
    /// every control step, against the effort limits and human walking
    /// ([`crate::control::torques`]).
    pub joint_torques: BTreeMap<String, TorqueStats>,
    /// The same by what the leg was doing (`single_stance`, `swing`,
    /// `double_stance_leading`, `double_stance_trailing`, `standing`: quiet standing, a
    /// start before it sets off, and a stop from its touchdown on; phases the run never
    /// entered are left out), each over both legs' control steps in that phase.
    pub joint_torques_by_phase: BTreeMap<String, BTreeMap<String, TorqueStats>>,
    /// Largest |commanded − applied| torque (saturation), N m.
    pub max_saturation_nm: f64,
    pub realtime_factor: f64,
    /// Simulated time over the wall time of the world's `advance` alone (Rapier's step;
    /// the pad and spring passes run in [`super::Walker::control`] and are not in it): no
    /// controller, however cheap, takes the walk past this rate on this engine.
    pub engine_realtime_factor: f64,
    pub body_weight_n: f64,
    pub simulated_s: f64,
    /// Mean total vertical pad force over the last 0.5 s, N.
    pub final_mean_vertical_force_n: f64,
    /// Deepest compression of each pad over the run (m), by pad name: to compare with the
    /// pad's physical thickness (its sphere radius bounds the model's).
    pub max_pad_compression_m: BTreeMap<String, f64>,
    /// The SLIP gait a walk follows.
    pub slip_gait: Option<GaitInfo>,
    /// How a walk's stop went, once its stopping step has touched down.
    pub stop: Option<StopSummary>,
    #[serde(skip)]
    pub samples: Vec<WalkSample>,
}

impl WalkSummary {
    /// The HAT COM's mean speed (m/s) from touchdown `from` to touchdown `to` (1-based,
    /// as `steps_completed` counts them), if the walk got that far.
    pub fn speed_between_touchdowns(&self, from: usize, to: usize) -> Option<f64> {
        let (a, b) = (self.touchdowns.get(from.checked_sub(1)?)?, self.touchdowns.get(to.checked_sub(1)?)?);
        (b.time_s != a.time_s).then(|| (b.hat_com_x_m - a.hat_com_x_m) / (b.time_s - a.time_s))
    }
}

/// A walk's stop ([`super::WalkOptions::walk_and_stop`]), its final values taken at the last
/// control step.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct StopSummary {
    /// When the stopping step touched down (s).
    pub touchdown_s: f64,
    /// The stopping step's length, between the two feet's centres (m).
    pub step_length_m: f64,
    /// The capture point at that touchdown, ahead of the leading foot's centre (m).
    pub capture_point_ahead_of_lead_centre_m: f64,
    /// HAT COM speed (m/s) at the end of the run.
    pub final_com_speed_mps: f64,
    /// HAT COM x ahead of the middle of the two feet's centres (m) at the end.
    pub final_com_from_feet_middle_m: f64,
    /// Each foot's vertical load (N, left then right) at the end.
    pub final_loads_n: [f64; 2],
    /// Where the stopping step was aimed (a stop on a walk's first touchdown, whose swing
    /// was already under way at the start, is not aimed: then the hand-over capture point of
    /// the state at that touchdown).
    pub aimed: StopStep,
    /// Standing still on both feet at the end: HAT COM slower than 1 cm/s and each foot
    /// carrying a quarter to three quarters of the body weight.
    pub standing: bool,
}

/// Where a stopping step's foot centre was aimed, ahead of the SLIP mass at the SLIP's
/// touchdown: at the FPE if it was asked for and found, else at the capture point.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct StopStep {
    /// The foot placement estimator's point (m), if used and found.
    pub fpe_ahead_of_com_m: Option<f64>,
    /// The capture point after the hand-over (m).
    pub capture_ahead_of_com_m: f64,
}

/// Timing and length of a SLIP walking gait.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct GaitInfo {
    pub step_length_m: f64,
    pub step_period_s: f64,
    pub double_stance_s: f64,
    /// Time a leg has for its swing: one step less one double stance.
    pub swing_s: f64,
}

impl GaitInfo {
    pub fn of(g: &CycleStep) -> GaitInfo {
        let ds = g.liftoff_s - g.touchdown_s;
        GaitInfo { step_length_m: g.length(), step_period_s: g.period(), double_stance_s: ds, swing_s: g.period() - ds }
    }
}

/// What a walk accumulates as it runs, turned into its [`WalkSummary`] by
/// [`RunStats::summary`].
pub(super) struct RunStats {
    pub summary: WalkSummary,
    /// Commanded torques of the hips, knees and ankles.
    pub torques: RunTorques,
    /// Separate ground contacts per stance, from the feet's loads.
    pub contacts: ContactCounter,
    /// Sum and count of the squared COM error.
    pub sq: f64,
    pub nsq: usize,
    /// Sum and count of the total vertical force over the last 0.5 s.
    pub fz_sum: f64,
    pub fz_n: usize,
}

impl RunStats {
    pub fn new(summary: WalkSummary) -> RunStats {
        RunStats { summary, torques: Default::default(), contacts: ContactCounter::default(), sq: 0.0, nsq: 0, fz_sum: 0.0, fz_n: 0 }
    }

    /// One applied joint torque, `commanded` before saturation.
    pub fn torque(&mut self, name: &str, phase: LegPhase, joint: usize, commanded: f64, applied: f64) {
        let s = &mut self.summary;
        self.torques.add(phase, joint, commanded, applied);
        s.max_saturation_nm = s.max_saturation_nm.max((applied - commanded).abs());
        let peak = s.peak_joint_torque_nm.get_mut(name).expect("an actuated joint");
        *peak = peak.max(applied.abs());
    }

    /// The COM's distance from its reference and the torso's from its set point.
    pub fn tracking(&mut self, com_error: f64, torso_error: f64) {
        let s = &mut self.summary;
        s.max_com_tracking_error_m = s.max_com_tracking_error_m.max(com_error);
        if let Some(step) = s.max_com_tracking_error_by_step_m.last_mut() {
            *step = step.max(com_error);
        }
        s.max_torso_error_rad = s.max_torso_error_rad.max(torso_error);
        self.sq += com_error * com_error;
        self.nsq += 1;
    }

    /// A pad's compression this step.
    pub fn pad_depth(&mut self, name: &str, depth: f64) {
        // (The name is cloned only the first time: this runs every control step.)
        match self.summary.max_pad_compression_m.get_mut(name) {
            Some(deepest) => *deepest = deepest.max(depth),
            None => {
                self.summary.max_pad_compression_m.insert(name.to_string(), depth.max(0.0));
            }
        }
    }

    /// The summary after `simulated_s`; `realtime_factor` is left for the caller, who
    /// knows the wall time.
    pub fn summary(&self, simulated_s: f64) -> WalkSummary {
        let mut s = self.summary.clone();
        s.simulated_s = simulated_s;
        s.rms_com_tracking_error_m = if self.nsq > 0 { (self.sq / self.nsq as f64).sqrt() } else { 0.0 };
        s.final_mean_vertical_force_n = if self.fz_n > 0 { self.fz_sum / self.fz_n as f64 } else { 0.0 };
        let body_mass = s.body_weight_n / crate::sim::GRAVITY;
        s.joint_torques = self.torques.stats(body_mass);
        s.joint_torques_by_phase = self.torques.stats_by_phase(body_mass);
        let td: Vec<(f64, f64)> = s.touchdowns.iter().map(|t| (t.time_s, t.hat_com_x_m)).collect();
        let steady = gait_metrics::last_steps(&td, super::STEADY_STEPS);
        s.mean_speed_mps = steady.map(|m| m.mean_speed_mps);
        s.step_length_m = steady.map(|m| m.step_length_m);
        s.cadence_steps_per_min = steady.map(|m| m.cadence_steps_per_min);
        s.contacts_per_stance = self.contacts.max_per_stance();
        s
    }
}
