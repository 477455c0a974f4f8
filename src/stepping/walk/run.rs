//! The 3D walk runner: stand, walk `steps` steps on a command, stop if asked, and report
//! what a gait lab measures (speed, step length, cadence, heading) beside the run's
//! outcome, the JSON of `gaitlab walk --dim 3`.

use std::collections::BTreeMap;
use std::path::PathBuf;

use nalgebra::Vector2;

use super::sample::GaitLab;
use super::{Footstep, WalkCommand, WalkParams, Walker3d};
use crate::experiments::reference_grf::{GrfComparison, StanceShape, read_sto};
use crate::sim::dim3::World;
use crate::sim::terrain::Terrain;
use crate::stepping::{Humanoid, Result, SteppingError, load_humanoid};

/// A push while walking: `impulse_ns` spread over `duration_s` at the pelvis, from
/// `direction_deg` off the walking direction (counter-clockwise seen from above: 0° pushes
/// forward, 90° to the left), beginning `at_s` after the command.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct WalkPush {
    pub impulse_ns: f64,
    pub direction_deg: f64,
    pub at_s: f64,
    pub duration_s: f64,
}

impl WalkPush {
    /// The push: 0.1 s long.
    pub const DURATION_S: f64 = 0.1;

    pub fn validate(&self) -> Result<()> {
        crate::range::within("push impulse (N s)", self.impulse_ns, 0.0, 1e3)?;
        crate::range::within("push direction (degrees)", self.direction_deg, -360.0, 360.0)?;
        crate::range::within("push time (s)", self.at_s, 0.0, 1e5)?;
        crate::range::above("push duration (s)", self.duration_s, 0.0, 5.0)?;
        Ok(())
    }
}

/// What became of a push: recovered when the walker took [`RECOVERY_STEPS`] steps after it
/// ended without falling.
#[derive(Clone, Copy, Debug, serde::Serialize)]
pub struct PushOutcome {
    #[serde(flatten)]
    pub push: WalkPush,
    /// World time the push began (s) and the world direction it pushed (degrees); `None`
    /// when the walk ended before it.
    pub time_s: Option<f64>,
    pub world_direction_deg: Option<f64>,
    pub recovered: bool,
}

/// A new command once the walk has taken `after_steps` steps (the command may change at any
/// time; a zero one stops the walk).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct CommandChange {
    pub after_steps: usize,
    pub command: WalkCommand,
}

/// Steps after a push that count it recovered.
pub const RECOVERY_STEPS: usize = 3;

/// Options of [`run`].
#[derive(Clone, Debug)]
pub struct Walk3dOptions {
    /// URDF (default `urdf/humanoid3d.urdf`).
    pub model: Option<PathBuf>,
    pub command: WalkCommand,
    /// Steps to walk (touchdowns), 1–100,000.
    pub steps: usize,
    /// Stop after the last step and stand.
    pub stop: bool,
    /// Quiet standing before the command (s).
    pub settle_s: f64,
    pub params: WalkParams,
    /// Pushes while walking.
    pub pushes: Vec<WalkPush>,
    /// Commands that replace `command` as the walk goes on.
    pub changes: Vec<CommandChange>,
    /// The ground walked on.
    pub ground: Terrain,
    /// A measured human stance (OpenSim `.sto`) to set the walk's stances against.
    pub reference_grf: Option<PathBuf>,
    /// The world's time step (s), 0.5–5 ms; the controller runs every step.
    pub dt: f64,
}

impl Default for Walk3dOptions {
    fn default() -> Self {
        Walk3dOptions {
            model: None,
            command: WalkCommand { speed: 0.5, ..WalkCommand::default() },
            steps: 10,
            stop: false,
            settle_s: 0.3,
            params: WalkParams::default(),
            pushes: Vec::new(),
            changes: Vec::new(),
            ground: Terrain::Flat,
            reference_grf: None,
            dt: crate::sim::DEFAULT_DT,
        }
    }
}

/// What a 3D walk measured.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Walk3dSummary {
    pub steps_completed: usize,
    pub fell: bool,
    /// Why the run ended: `steps` (all taken), `stopped` (standing after the stop), `fell`
    /// or `time` (the time limit).
    pub stop_reason: String,
    /// Mean COM speed along the heading over the last (up to) 20 steps (m/s).
    pub mean_speed_mps: Option<f64>,
    /// Mean step length along the heading, and cadence, over the same steps.
    pub step_length_m: Option<f64>,
    pub cadence_steps_per_min: Option<f64>,
    /// The commanded heading's change over the walk (degrees), and the largest difference
    /// between the torso's yaw and the commanded heading while walking.
    pub heading_change_deg: f64,
    pub max_heading_error_deg: f64,
    /// The largest difference between the direction the COM travelled over a stride (one
    /// touchdown to the next but one, so that the sideways sway cancels) and the commanded
    /// heading at its middle touchdown, after the first two steps (degrees): how well the
    /// path follows the command.
    pub max_path_heading_error_deg: Option<f64>,
    /// Standing COM height minus the lowest COM height of the walk, over the ground under
    /// the COM (m).
    pub max_com_height_drop_m: f64,
    /// Largest |commanded torque| / effort limit, and the largest |commanded torque| of
    /// each actuated joint (N m) beside its limit.
    pub max_torque_ratio: f64,
    pub peak_joint_torque_nm: BTreeMap<String, f64>,
    pub effort_limit_nm: BTreeMap<String, f64>,
    /// Commanded sagittal torques by joint kind (`hip`, `knee`, `ankle`: the pitch joints of
    /// both legs, every control step while walking): quantiles, per kg, beside human
    /// walking's peaks (the sagittal walker's statistics).
    pub joint_torques: BTreeMap<String, crate::control::torques::TorqueStats>,
    /// Standing on both feet at the end.
    pub standing_at_end: bool,
    pub seconds: f64,
    /// Simulated over wall-clock time.
    pub realtime_factor: f64,
    /// Most separate ground contacts of one foot in one stance (1: no touch-and-go).
    pub contacts_per_stance: usize,
    /// The humps and valley of the mean vertical force of the stances over the last (up
    /// to) 20 steps, in body weights.
    pub stance_grf: Option<StanceShape>,
    /// Those stances against the measured human stance (`reference_grf` of the options).
    pub grf_comparison: Option<GrfComparison>,
    /// Why there is no comparison though a reference was given (no complete stance).
    pub grf_comparison_error: Option<String>,
    pub footsteps: Vec<Footstep>,
    pub pushes: Vec<PushOutcome>,
}

impl Walk3dOptions {
    pub fn validate(&self) -> Result<()> {
        self.command.validate()?;
        for p in &self.pushes {
            p.validate()?;
        }
        for c in &self.changes {
            c.command.validate()?;
            crate::range::count("steps before a command change", c.after_steps, 0, self.steps)?;
        }
        self.ground.validate()?;
        crate::range::count("walk steps", self.steps, 1, 100_000)?;
        crate::range::within("settle time (s)", self.settle_s, 0.0, 60.0)?;
        crate::range::within("time step (s)", self.dt, 5e-4, 5e-3)?;
        Ok(())
    }
}

/// Gait-lab numbers over the last (up to) `last` steps of `steps`: mean COM speed along
/// the heading, step length along it, cadence.
pub fn gait_numbers(steps: &[Footstep], last: usize) -> (Option<f64>, Option<f64>, Option<f64>) {
    if steps.len() < 3 {
        return (None, None, None);
    }
    let window = &steps[steps.len().saturating_sub(last + 1)..];
    let (a, b) = (window[0], window[window.len() - 1]);
    let n = (window.len() - 1) as f64;
    let dt = b.time - a.time;
    let along = |s: &Footstep, p: [f64; 2]| {
        let (sn, cs) = s.heading.sin_cos();
        p[0] * cs + p[1] * sn
    };
    // The COM's path along each step's heading, summed step by step (a turn bends it).
    let travel: f64 = window
        .windows(2)
        .map(|w| {
            let d = Vector2::new(w[1].com[0] - w[0].com[0], w[1].com[1] - w[0].com[1]);
            along(&w[1], [d.x, d.y])
        })
        .sum();
    let length: f64 =
        window.windows(2).map(|w| along(&w[1], [w[1].placed[0] - w[0].placed[0], w[1].placed[1] - w[0].placed[1]])).sum::<f64>() / n;
    (Some(travel / dt), Some(length), Some(60.0 * n / dt))
}

/// The largest difference between each stride's COM travel and the commanded heading at
/// its middle touchdown, after the first two steps (degrees; `None` under five steps).
pub fn path_heading_error(steps: &[Footstep]) -> Option<f64> {
    steps
        .windows(3)
        .skip(2)
        .map(|w| {
            let travel = (w[2].com[1] - w[0].com[1]).atan2(w[2].com[0] - w[0].com[0]);
            let e = travel - w[1].heading;
            e.sin().atan2(e.cos()).abs().to_degrees()
        })
        .reduce(f64::max)
}

/// Stand for `settle_s`, walk on the command until `steps` touchdowns, stop if asked.
pub fn run(opts: &Walk3dOptions) -> Result<Walk3dSummary> {
    run_with(opts, |_, _, _| {})
}

/// [`run`], calling `observe(world, humanoid, walker)` after every step.
pub fn run_with(opts: &Walk3dOptions, mut observe: impl FnMut(&World, &Humanoid, &Walker3d)) -> Result<Walk3dSummary> {
    opts.validate()?;
    let reference = opts
        .reference_grf
        .as_deref()
        .map(read_sto)
        .transpose()
        .map_err(|e| SteppingError::Invalid(format!("reference ground forces: {e}")))?;
    let model = load_humanoid(opts.model.as_deref())?;
    let mut world = World::new(opts.dt)?;
    world.add_terrain(&opts.ground)?;
    let h = Humanoid::spawn(&mut world, &model, crate::stepping::standing_joints())?;
    let (q, _) = h.state(&world)?;
    let mut w = Walker3d::new(&h, &q)?;
    w.params = opts.params;
    let standing = h.dynamics.kinematics(&q, None)?.center_of_mass()?.z;
    let heading0 = w.heading();
    let clock = std::time::Instant::now();
    // The longest step of the commands walked (a slow one takes longer).
    let step_time = std::iter::once(opts.command)
        .chain(opts.changes.iter().map(|c| c.command))
        .map(|c| 60.0 / crate::reduced::human_gait::human_cadence(c.speed.max(w.params.slowest_timing)))
        .fold(0.0, f64::max);
    let limit = opts.settle_s + w.params.shift_time + step_time * (opts.steps as f64 * 1.5 + 4.0) + 3.0;
    let mut lowest = standing;
    let mut peaks: BTreeMap<String, f64> = BTreeMap::new();
    let mut max_ratio = 0.0f64;
    let mut tallies: [crate::control::torques::TorqueTally; 3] = Default::default();
    let kinds: Vec<Option<usize>> =
        h.actuated.iter().map(|a| ["hip_pitch", "knee", "ankle_pitch"].iter().position(|k| a.name.starts_with(k))).collect();
    let mut commanded = false;
    let mut reason = "time";
    let mut heading_error = 0.0f64;
    // Per push: world time it began, its world direction, footsteps by then.
    let mut outcomes: Vec<Option<(f64, f64, usize)>> = vec![None; opts.pushes.len()];
    let mut lab = GaitLab::default();
    let mut changed = vec![false; opts.changes.len()];
    while world.time() < limit {
        if !commanded && world.time() >= opts.settle_s {
            w.command(opts.command)?;
            commanded = true;
        }
        for (c, done) in opts.changes.iter().zip(&mut changed) {
            if commanded && !*done && w.footsteps.len() >= c.after_steps {
                w.command(c.command)?;
                *done = true;
            }
        }
        if w.footsteps.len() >= opts.steps {
            if !opts.stop {
                reason = "steps";
                break;
            }
            w.stop();
            if w.standing() {
                reason = "stopped";
                break;
            }
        }
        // Pushes: a force at the pelvis over their duration, which the walker is not told of.
        let since = world.time() - opts.settle_s;
        for (i, p) in opts.pushes.iter().enumerate() {
            if since >= p.at_s && since < p.at_s + p.duration_s {
                let angle = w.heading() + p.direction_deg.to_radians();
                if outcomes[i].is_none() {
                    outcomes[i] = Some((world.time(), angle.to_degrees(), w.footsteps.len()));
                }
                let f = nalgebra::Vector3::new(angle.cos(), angle.sin(), 0.0) * (p.impulse_ns / p.duration_s);
                world.add_body_force(world.robots[h.robot].bodies[0], f)?;
            }
        }
        w.step(&mut world, &h).map_err(|e| e.in_model(&h.model))?;
        if w.fallen() {
            reason = "fell";
            break;
        }
        let (q, _) = h.state(&world)?;
        let com = h.dynamics.kinematics(&q, None)?.center_of_mass()?;
        lowest = lowest.min(com.z - world.ground_height(com.x, com.y).unwrap_or(0.0));
        for ((a, t), kind) in h.actuated.iter().zip(&w.last_torques).zip(&kinds) {
            let e = peaks.entry(a.name.clone()).or_insert(0.0);
            *e = e.max(t.abs());
            max_ratio = max_ratio.max(t.abs() / a.effort);
            if let (Some(k), false) = (kind, w.standing()) {
                tallies[*k].add(*t, t.abs().min(a.effort));
            }
        }
        lab.add(world.time(), [h.foot_load(&world, 0), h.foot_load(&world, 1)]);
        if !w.standing() {
            let e = w.measured_heading() - w.heading();
            heading_error = heading_error.max(e.sin().atan2(e.cos()).abs());
        }
        observe(&world, &h, &w);
    }
    if !world.time().is_finite() {
        return Err(SteppingError::Invalid("the walk's time is not finite".into()));
    }
    let (speed, length, cadence) = gait_numbers(&w.footsteps, 20);
    let seconds = world.time();
    // The stances of the steps the gait numbers are over.
    let steady_from = w.footsteps.len().checked_sub(21).map_or(opts.settle_s, |i| w.footsteps[i].time);
    let weight = h.mass() * crate::sim::GRAVITY;
    let (grf_comparison, grf_comparison_error) = match reference.map(|r| lab.compare(&r, steady_from, weight)) {
        Some(Ok(c)) => (Some(c), None),
        Some(Err(e)) => (None, Some(e.to_string())),
        None => (None, None),
    };
    Ok(Walk3dSummary {
        steps_completed: w.footsteps.len(),
        fell: w.fallen(),
        stop_reason: reason.into(),
        mean_speed_mps: speed,
        step_length_m: length,
        cadence_steps_per_min: cadence,
        heading_change_deg: (w.heading() - heading0).to_degrees(),
        max_heading_error_deg: heading_error.to_degrees(),
        max_path_heading_error_deg: path_heading_error(&w.footsteps),
        max_com_height_drop_m: standing - lowest,
        max_torque_ratio: max_ratio,
        peak_joint_torque_nm: peaks,
        effort_limit_nm: h.actuated.iter().map(|a| (a.name.clone(), a.effort)).collect(),
        joint_torques: {
            use crate::control::torques::{HUMAN_WALKING_PEAK_NM_PER_KG, JOINT_KINDS};
            (0..3).map(|j| (JOINT_KINDS[j].to_string(), tallies[j].stats(h.mass(), HUMAN_WALKING_PEAK_NM_PER_KG[j]))).collect()
        },
        standing_at_end: w.standing(),
        seconds,
        realtime_factor: seconds / clock.elapsed().as_secs_f64().max(1e-9),
        pushes: opts
            .pushes
            .iter()
            .zip(&outcomes)
            .map(|(p, o)| {
                // Steps landed after the push ended.
                let after = o.map_or(0, |(t, _, before)| w.footsteps.iter().skip(before).filter(|f| f.time > t + p.duration_s).count());
                PushOutcome {
                    push: *p,
                    time_s: o.map(|o| o.0),
                    world_direction_deg: o.map(|o| o.1),
                    recovered: o.is_some() && !w.fallen() && after >= RECOVERY_STEPS,
                }
            })
            .collect(),
        contacts_per_stance: lab.contacts_per_stance(),
        stance_grf: lab.stance_shape(steady_from, weight),
        grf_comparison,
        grf_comparison_error,
        footsteps: w.footsteps.clone(),
    })
}
