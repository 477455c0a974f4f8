//! The thesis's Ch. 3 walker (Peasgood et al.'s, Sec. 3.1–3.6, App. A): the 7-segment,
//! 9-dof `peasgood7` model on two-point Hunt–Crossley feet (Eq. 3.1, Table A.2) with
//! Coulomb friction (Eq. 3.2), each joint a PD controller (Table A.3) on a 5-term Fourier
//! trajectory (Eq. 3.3), both legs on the same coefficients half a period apart.
//!
//! Balance is the pitch controller of Sec. 3.4: the legs advance through their
//! trajectories at a rate `ṡ = 1 + Kp e + Ki ∫e dt` that grows when the HAT pitches forward
//! of its set angle (`e`, rad), so the legs walk ahead of a falling torso. The velocity
//! controller leans that set angle forward when the walk is too slow:
//! `θ_set = θ₀ + Kp (v* − v) + Ki ∫(v* − v) dt`. Peasgood's paper \[76\] gives the
//! controllers' exact form, which the thesis does not reproduce: the forms here are ours,
//! with Table A.3's pitch coefficients (Ki read per second). Its velocity coefficients
//! (Kp 0.87827, Ki 0.16389) are there to set, off by default: Table A.3's own note says
//! no velocity gains reduced the velocity error within 20 s, and here they lean the HAT
//! on until the walk runs away.
//!
//! The thesis's nominal trajectories were Winter's recorded human gait \[109\], the ankle
//! altered by hand for clearance. Ours are designed for the model's own legs
//! ([`designed_gait`]: a human's step length and cadence at the speed, a flat foot rolling
//! onto its metatarsals, inverse kinematics), then fitted by Eq. 3.3 (RMS residual at
//! 0.6 m/s: hip 0.026, knee 0.049, ankle 0.009 rad; `gaitlab trajectory-walk --nominal`).
//! `gait_source = "torso-walker"` fits the torso-tracking walker's joint angles instead
//! ([`nominal_from_walker`]). Like the thesis's, the walk cannot start from standing: it
//! begins in motion at `start_phase` of the stride, the base moving at `speed`.
//!
//! The cost is Crowninshield and Brand's muscle-fatigue criterion (thesis ref. \[12\]: the
//! sum of cubed muscle stresses) at the joints: `(1/d) ∫ Σⱼ |τⱼ / τmaxⱼ|³ dt`, each joint's
//! URDF effort limit standing in for its muscles' strength, per metre walked.

use std::path::PathBuf;
use std::time::Instant;

use serde::{Deserialize, Serialize};

use super::fourier::Fourier;
use super::{ControlError, Result};
use crate::dynamics::Dynamics;
use crate::model::pads::PadParams;
use crate::model::{LoadOptions, Model, PadLaw, StartPose, load_file};
use crate::sim::GroundKind;
use crate::sim::dim2::{World, spawn_model};

/// One leg's trajectories (the other leg runs the same half a period later).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LegTrajectory {
    pub hip: Fourier,
    pub knee: Fourier,
    pub ankle: Fourier,
}

/// A PD joint controller: stiffness (N m/rad) and damping (N m s/rad).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Pd {
    pub k: f64,
    pub d: f64,
}

/// Table A.3's joint controllers.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct JointGains {
    pub hip: Pd,
    pub knee: Pd,
    pub ankle: Pd,
}

impl Default for JointGains {
    fn default() -> Self {
        JointGains { hip: Pd { k: 2625.0, d: 19.4 }, knee: Pd { k: 1984.0, d: 12.5 }, ankle: Pd { k: 1996.0, d: 27.5 } }
    }
}

/// A proportional–integral law.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Pi {
    pub kp: f64,
    pub ki: f64,
}

/// The foot contact of the run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FootContact {
    /// The model's own two Hunt–Crossley points per foot (Table A.2).
    #[default]
    HuntCrossley,
    /// Volumetric spheres there instead (Table B.1's heel and forefoot pads), their lowest
    /// points where the points were: what the Ch. 4 foot model changes (Sec. 3.7).
    Volumetric,
}

/// The joint trajectories and where the walk starts on them.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Gait {
    /// Stride period λ of Eq. 3.3 (s).
    pub period_s: f64,
    pub legs: LegTrajectory,
    /// Where in the stride the left leg starts (fraction of λ; 0 is its touchdown).
    pub start_phase: f64,
}

/// Where the nominal trajectories come from, when `gait` is not given.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum GaitSource {
    /// Designed for the model's own legs at `speed` ([`designed_gait`]).
    #[default]
    Designed,
    /// The torso-tracking walker's joint angles on sagittal11 at 0.6 m/s
    /// ([`nominal_from_walker`]): a crouched gait for another model's legs.
    TorsoWalker,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TrajectoryOptions {
    /// The model (none: `urdf/peasgood7.urdf`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub model: Option<PathBuf>,
    pub contact: FootContact,
    /// The trajectories (none: from `gait_source`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub gait: Option<Gait>,
    pub gait_source: GaitSource,
    pub gains: JointGains,
    /// The pitch controller (Table A.3: Ki 3.0012, Kp 0.1592).
    pub pitch: Pi,
    /// The velocity controller (Table A.3: Ki 0.16389, Kp 0.87827).
    pub velocity: Pi,
    /// The walk's target speed (m/s), also its start speed.
    pub speed: f64,
    /// The HAT's set angle, forward lean positive (rad).
    pub pitch_set: f64,
    /// Steps (touchdowns) to walk.
    pub steps: usize,
    /// Give up after this long (s).
    pub max_time_s: f64,
    pub dt: f64,
}

impl Default for TrajectoryOptions {
    fn default() -> Self {
        TrajectoryOptions {
            model: None,
            contact: FootContact::HuntCrossley,
            gait: None,
            gait_source: GaitSource::Designed,
            gains: JointGains::default(),
            pitch: Pi { kp: 0.1592, ki: 3.0012 },
            // Off: with Table A.3's Kp 0.87827, Ki 0.16389 the walk runs away (see the
            // module docs); the thesis found no velocity gains that helped within 20 s.
            velocity: Pi { kp: 0.0, ki: 0.0 },
            speed: 0.6,
            pitch_set: 0.0,
            steps: 10,
            max_time_s: 20.0,
            dt: crate::sim::DEFAULT_DT,
        }
    }
}

impl TrajectoryOptions {
    /// The model's file.
    pub fn model_path(&self) -> PathBuf {
        self.model.clone().unwrap_or_else(|| PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/urdf/peasgood7.urdf")))
    }

    /// These options with `gait` filled in from `gait_source`.
    pub fn resolved(&self) -> Result<TrajectoryOptions> {
        if self.gait.is_some() {
            return Ok(self.clone());
        }
        let n = match self.gait_source {
            GaitSource::Designed => designed_gait(&load(self)?, self.speed)?,
            GaitSource::TorsoWalker => nominal_from_walker()?,
        };
        Ok(TrajectoryOptions { gait: Some(Gait { period_s: n.period_s, legs: n.legs, start_phase: n.start_phase }), ..self.clone() })
    }
}

/// A nominal gait and how well Eq. 3.3 fits it.
#[derive(Clone, Debug, PartialEq)]
pub struct Nominal {
    pub legs: LegTrajectory,
    pub period_s: f64,
    pub speed: f64,
    /// HAT forward pitch over the stride, mean (rad).
    pub pitch: f64,
    pub start_phase: f64,
    /// RMS residual of each joint's fit (rad): hip, knee, ankle.
    pub fit_rms_rad: [f64; 3],
}

/// Human step length at `speed` (m): the walk ratio of step length to cadence is about
/// 0.0065 m per step/min over the walking speeds (Grieve 1968, via Kuo 2001), so
/// `L = √(60 · 0.0065 · v)`: 0.62 m at 1.0 m/s.
pub fn human_step_length(speed: f64) -> f64 {
    (60.0 * 0.0065 * speed).sqrt()
}

/// A gait designed for the model's own legs, fitted by Eq. 3.3: the hip moves at `speed`
/// at a constant height; each foot lands flat, stays flat through most of its stance
/// (double stances a tenth of the stride each), then rolls onto its metatarsal point,
/// the heel rising to 0.4 rad by lift-off, and swings on a minimum-jerk path with 5 cm
/// clearance, flat again by mid-swing. The joint angles follow by inverse kinematics of
/// the hip–knee–ankle chain, the leg at 97 % of its length at touchdown; the step is a
/// human's at that speed ([`human_step_length`]).
pub fn designed_gait(model: &Model, speed: f64) -> Result<Nominal> {
    let d = Dynamics::new(model)?;
    let joint = |name: &str| {
        model
            .bodies
            .iter()
            .position(|b| b.joint.name == name)
            .ok_or_else(|| ControlError::Model(format!("{}: no joint '{name}'", model.source)))
    };
    let (knee, ankle) = (joint("knee_l")?, joint("ankle_l")?);
    let (l1, l2) = (model.bodies[knee].joint.origin.translation.vector.norm(), model.bodies[ankle].joint.origin.translation.vector.norm());
    // The sole in the ankle's frame at zero coordinates (legs hanging): the lowest points
    // of the left pads, heel the hindmost, toe the foremost, turned flat.
    let poses = d.forward_kinematics(&d.neutral_configuration())?;
    let at = poses[ankle].translation.vector;
    let bottoms: Vec<nalgebra::Vector2<f64>> = model
        .bodies
        .iter()
        .zip(&poses)
        .flat_map(|(b, pose)| {
            b.pads.iter().filter(|p| p.name.contains("_l_")).map(move |p| pose * p.center - nalgebra::Vector3::z() * p.radius)
        })
        .map(|p| nalgebra::Vector2::new(p.x - at.x, p.z - at.z))
        .collect();
    let heel = bottoms
        .iter()
        .copied()
        .min_by(|a, b| a.x.total_cmp(&b.x))
        .ok_or_else(|| ControlError::Model(format!("{}: no left pads", model.source)))?;
    let fore = bottoms.iter().copied().max_by(|a, b| a.x.total_cmp(&b.x)).expect("a pad");
    // The ankle angle that puts the sole flat, and the toe from the ankle then.
    let flat = -(fore.y - heel.y).atan2(fore.x - heel.x);
    let turn = nalgebra::Rotation2::new(flat);
    let (heel, toe) = (turn * heel, turn * fore);
    let toe = nalgebra::Vector3::new(toe.x, 0.0, toe.y.min(heel.y));
    let (roll_from, heel_rise) = (0.7, -0.4);
    let step = human_step_length(speed);
    let period = 2.0 * step / speed;
    let double = 0.1;
    let stance = (0.5 + double) * period;
    // The ankle's reach ahead of (and behind) the hip at touchdown (lift-off).
    let reach = 0.5 * speed * stance;
    let extended = 0.97 * (l1 + l2);
    if reach >= extended {
        return Err(ControlError::Model(format!("a {step:.2} m step at {speed} m/s is out of reach of {:.2} m legs", l1 + l2)));
    }
    let height = (extended * extended - reach * reach).sqrt();
    let clearance = 0.05;
    let smooth = |s: f64| {
        let s = s.clamp(0.0, 1.0);
        s * s * s * (10.0 - 15.0 * s + 6.0 * s * s)
    };
    // Hip and knee angles reaching an ankle at (x, z) from the hip (x forward, z up), and
    // the shank's angle; body angles are from hanging, counter-clockwise with x forward.
    let leg = |x: f64, z: f64| {
        let r = (x * x + z * z).sqrt().min(l1 + l2 - 1e-9);
        let inner = ((l1 * l1 + l2 * l2 - r * r) / (2.0 * l1 * l2)).clamp(-1.0, 1.0).acos();
        let beta = ((l1 * l1 + r * r - l2 * l2) / (2.0 * l1 * r)).clamp(-1.0, 1.0).acos();
        let thigh = x.atan2(-z) + beta;
        let knee = inner - std::f64::consts::PI;
        (thigh, knee, thigh + knee)
    };
    // In stance the foot pitches (negative: heel up) about its metatarsal point.
    let in_stance = |t: f64| {
        let pitch = heel_rise * smooth((t / stance - roll_from) / (1.0 - roll_from));
        let (s, c) = pitch.sin_cos();
        let x = reach - speed * t + toe.x - (toe.x * c - toe.z * s);
        let z = -height + toe.z - (toe.x * s + toe.z * c);
        let (thigh, knee, shank) = leg(x, z);
        [thigh, knee, flat + pitch - shank]
    };
    let (lift_off, touchdown) = (in_stance(stance), in_stance(0.0));
    let samples: Vec<(f64, [f64; 3])> = (0..400)
        .map(|i| {
            let t = period * i as f64 / 400.0;
            if t < stance {
                return (t, in_stance(t));
            }
            // In swing the ankle goes from its lift-off angle to its flat landing one.
            let s = (t - stance) / (period - stance);
            let x = reach + 2.0 * step * smooth(s) - speed * t;
            let z = -height + clearance * (std::f64::consts::PI * s).sin().powi(2);
            let (thigh, knee, _) = leg(x, z);
            let ankle = lift_off[2] + (touchdown[2] - lift_off[2]) * smooth(2.0 * s);
            (t, [thigh, knee, ankle])
        })
        .collect();
    let fit = |j: usize| Fourier::fit(&samples.iter().map(|(t, a)| (*t, a[j])).collect::<Vec<_>>(), period);
    let ((hip, e0), (knee, e1), (ankle, e2)) = match (fit(0), fit(1), fit(2)) {
        (Some(h), Some(k), Some(a)) => (h, k, a),
        _ => return Err(ControlError::Model("the designed gait could not be fitted".into())),
    };
    Ok(Nominal {
        legs: LegTrajectory { hip, knee, ankle },
        period_s: period,
        speed,
        pitch: 0.0,
        start_phase: 0.5 * stance / period,
        fit_rms_rad: [e0, e1, e2],
    })
}

/// Walks sagittal11 on the default gait from a start in motion and fits Eq. 3.3 to the
/// joint angles of the leg that touches down at the 6th touchdown, over the stride that
/// follows.
pub fn nominal_from_walker() -> Result<Nominal> {
    use super::gait::GaitSpec;
    use super::walk::{self, WalkOptions};
    let o = WalkOptions::default().walking(GaitSpec::default(), 10)?;
    let mut samples = Vec::new();
    let summary = walk::run_with(&o, |_, s| samples.push((s.t, s.joints, s.loads, s.torso)))?;
    let gait = summary.slip_gait.as_ref().ok_or_else(|| ControlError::Model("the walk reported no gait".into()))?;
    let period = 2.0 * gait.step_period_s;
    let t0 = summary.touchdowns.get(5).ok_or_else(|| ControlError::Model("the walk took fewer than 6 steps".into()))?.time_s;
    // The leg landing at t0 carried nothing just before it.
    let before = samples.iter().rev().find(|s| s.0 < t0 - 0.01).map(|s| s.2).unwrap_or([0.0, 0.0]);
    let leg = if before[0] < before[1] { 0 } else { 1 };
    let stride: Vec<_> = samples.iter().filter(|s| s.0 >= t0 && s.0 < t0 + period).collect();
    // sagittal11's two-segment foot is flat at an ankle angle of its own; peasgood7's
    // one-segment foot at zero: the ankle is taken from flat.
    let (model, d, _) = walk::load_model(&o)?;
    let flat = [0.0, 0.0, walk::flat_foot_angle(&model, &d)?];
    let fit = |j: usize| Fourier::fit(&stride.iter().map(|s| (s.0 - t0, s.1[leg][j] - flat[j])).collect::<Vec<_>>(), period);
    let ((hip, e0), (knee, e1), (ankle, e2)) = match (fit(0), fit(1), fit(2)) {
        (Some(h), Some(k), Some(a)) => (h, k, a),
        _ => return Err(ControlError::Model("too few samples in the stride to fit".into())),
    };
    // The model's torso angle is backward positive: forward pitch is its negative.
    let pitch = -stride.iter().map(|s| s.3).sum::<f64>() / stride.len() as f64;
    Ok(Nominal {
        legs: LegTrajectory { hip, knee, ankle },
        period_s: period,
        speed: GaitSpec::default().speed,
        pitch,
        // Mid single stance of the leg that landed at τ = 0.
        start_phase: (gait.double_stance_s + 0.5 * gait.swing_s) / period,
        fit_rms_rad: [e0, e1, e2],
    })
}

/// What a run measured.
#[derive(Clone, Debug, Serialize)]
pub struct TrajectorySummary {
    pub steps_completed: usize,
    pub fell: bool,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stop_reason: Option<String>,
    /// Crowninshield–Brand fatigue at the joints per metre, `∫ Σ |τ/τmax|³ dt / d` (s/m);
    /// a fall costs nothing reported here: its run is a failure.
    pub cost: f64,
    pub distance_m: f64,
    pub mean_speed_mps: f64,
    pub simulated_s: f64,
    /// Largest HAT pitch from its set angle (rad).
    pub max_pitch_error_rad: f64,
    /// Deepest compression of each pad (mm).
    pub peak_compression_mm: std::collections::BTreeMap<String, f64>,
    /// Largest torque of each joint (N m).
    pub peak_torque_nm: std::collections::BTreeMap<String, f64>,
    pub realtime_factor: f64,
}

const JOINTS: [&str; 3] = ["hip", "knee", "ankle"];
const SIDES: [&str; 2] = ["l", "r"];
/// A foot lands when its load rises through this (N) after being under a tenth of it.
const TOUCHDOWN_N: f64 = 50.0;

/// The model with its pads as `contact` asks.
fn load(o: &TrajectoryOptions) -> Result<Model> {
    let mut model = load_file(o.model_path(), &LoadOptions::default()).map_err(|e| ControlError::Model(e.to_string()))?;
    if o.contact == FootContact::Volumetric {
        for pad in model.bodies.iter_mut().flat_map(|b| b.pads.iter_mut()) {
            if matches!(pad.law, PadLaw::HuntCrossley { .. }) {
                let params = if pad.name.contains("heel") { PadParams::HEEL } else { PadParams::FOREFOOT };
                let radius = if pad.name.contains("heel") {
                    crate::contact::VolumetricPad::HEEL.radius
                } else {
                    crate::contact::VolumetricPad::FOREFOOT.radius
                };
                let mut center = pad.center;
                center.z += radius;
                *pad = params.pad(pad.name.clone(), center, radius);
            }
        }
    }
    Ok(model)
}

/// Joint targets and their rates of leg `side` at stride time `s`.
fn targets(g: &Gait, side: usize, s: f64) -> [(f64, f64); 3] {
    let t = s + side as f64 * 0.5 * g.period_s;
    let f = [g.legs.hip, g.legs.knee, g.legs.ankle];
    f.map(|f| (f.angle(t, g.period_s), f.rate(t, g.period_s)))
}

/// One control step of a run, for an observer.
#[derive(Clone, Debug, PartialEq)]
pub struct TrajectorySample {
    pub t: f64,
    /// Stride time s of the left leg (s) and its rate ṡ.
    pub stride: f64,
    pub rate: f64,
    /// HAT forward pitch and its set angle (rad).
    pub pitch: f64,
    pub pitch_set: f64,
    /// Base position along the ground (m) and speed (m/s).
    pub x: f64,
    pub speed: f64,
    /// Vertical ground force on each foot (N), left then right.
    pub loads: [f64; 2],
    /// `[hip, knee, ankle]` angles and their targets (rad), each leg.
    pub angles: [[f64; 3]; 2],
    pub targets: [[f64; 3]; 2],
}

/// Walks `o.steps` steps (or falls, or runs out of time).
pub fn run(o: &TrajectoryOptions) -> Result<TrajectorySummary> {
    run_with(o, |_, _| {})
}

/// [`run`], showing `observe` the world and each step's sample.
pub fn run_with(o: &TrajectoryOptions, mut observe: impl FnMut(&World, &TrajectorySample)) -> Result<TrajectorySummary> {
    let o = &o.resolved()?;
    let g = o.gait.expect("resolved");
    crate::range::count("steps", o.steps, 1, 10_000)?;
    crate::range::above("gait.period_s", g.period_s, 0.2, 5.0)?;
    crate::range::within("speed (m/s)", o.speed, 0.0, 3.0)?;
    crate::range::within("gait.start_phase", g.start_phase, 0.0, 1.0)?;
    crate::range::above("max time (s)", o.max_time_s, 0.0, 3600.0)?;
    crate::range::within("dt (s)", o.dt, 1e-4, 5e-3)?;
    let model = load(o)?;
    let d = Dynamics::new(&model)?;
    let mut world = World::new(o.dt)?;
    world.add_ground(GroundKind::HalfSpace);
    // The start: joints on their trajectories at the start phase, the HAT at its set
    // angle, the lowest pad on the ground.
    let s0 = g.start_phase * g.period_s;
    let mut joints: Vec<(String, f64, f64)> = Vec::new();
    for (side, tag) in SIDES.iter().enumerate() {
        for (j, (q, rate)) in targets(&g, side, s0).into_iter().enumerate() {
            joints.push((format!("{}_{tag}", JOINTS[j]), q, rate));
        }
    }
    joints.push(("base_pitch".into(), -o.pitch_set, 0.0));
    let mut q = d.neutral_configuration();
    for (name, value, _) in &joints {
        if let Some(slot) = d.layout().joint(name) {
            q[slot.q_offset] = *value;
        }
    }
    let poses = d.forward_kinematics(&q)?;
    let lowest = crate::model::pads::lowest_pad_point(&model, &poses)
        .ok_or_else(|| ControlError::Model(format!("{}: no pads to walk on", model.source)))?;
    let mut start = StartPose::default();
    for (name, value, _) in &joints {
        start.joints.insert(name.clone(), *value);
    }
    start.joints.insert("base_z".into(), -lowest);
    let robot = spawn_model(&mut world, &model, &start)?;
    let mut rates: Vec<(String, f64)> = joints.iter().map(|(n, _, r)| (n.clone(), *r)).collect();
    rates.push(("base_x".into(), o.speed));
    world.set_robot_joint_rates(robot, &rates)?;

    let index = |name: &str| world.joint_index(name).map_err(ControlError::from);
    let mut leg_joints = [[0usize; 3]; 2];
    for (side, tag) in SIDES.iter().enumerate() {
        for (j, joint) in JOINTS.iter().enumerate() {
            leg_joints[side][j] = index(&format!("{joint}_{tag}"))?;
        }
    }
    let (base_x, pitch_joint) = (index("base_x")?, index("base_pitch")?);
    let effort: Vec<[f64; 3]> = leg_joints.iter().map(|l| l.map(|j| world.joints[j].effort.unwrap_or(f64::INFINITY))).collect();
    let gains = [o.gains.hip, o.gains.knee, o.gains.ankle];
    let pads: Vec<(usize, usize)> = world.pads.iter().enumerate().map(|(i, p)| (i, if p.name.contains("_l_") { 0 } else { 1 })).collect();
    let x0 = world.joint_state(&world.joints[base_x]).0;
    let height0 = {
        let (q, _) = world.robot_state(robot)?;
        d.center_of_mass(&q)?.z
    };

    let mut s = TrajectorySummary {
        steps_completed: 0,
        fell: false,
        stop_reason: None,
        cost: 0.0,
        distance_m: 0.0,
        mean_speed_mps: 0.0,
        simulated_s: 0.0,
        max_pitch_error_rad: 0.0,
        peak_compression_mm: world.pads.iter().map(|p| (p.name.clone(), 0.0)).collect(),
        peak_torque_nm: SIDES.iter().flat_map(|t| JOINTS.map(|j| (format!("{j}_{t}"), 0.0))).collect(),
        realtime_factor: 0.0,
    };
    let (mut stride, mut pitch_integral, mut speed_integral, mut mean_speed) = (s0, 0.0, 0.0, o.speed);
    let mut loaded = [true, true];
    let mut last_landed: Option<usize> = None;
    let wall = Instant::now();
    let n = (o.max_time_s / o.dt).round() as usize;
    for _ in 0..n {
        world.contact_pass();
        // Feet: touchdowns, compressions.
        let forces = world.pad_forces().to_vec();
        let mut load = [0.0; 2];
        for &(i, side) in &pads {
            load[side] += forces[i].normal_force.z;
            let mm = forces[i].depth * 1e3;
            let peak = s.peak_compression_mm.get_mut(&world.pads[i].name).expect("every pad");
            *peak = peak.max(mm);
        }
        for side in 0..2 {
            // A step is a landing of the other foot than the last one's: a foot bouncing
            // on its points lands once.
            if !loaded[side] && load[side] > TOUCHDOWN_N && world.time() > 0.05 && last_landed != Some(side) {
                s.steps_completed += 1;
                last_landed = Some(side);
            }
            if load[side] > TOUCHDOWN_N {
                loaded[side] = true;
            } else if load[side] < 0.1 * TOUCHDOWN_N {
                loaded[side] = false;
            }
        }
        if s.steps_completed >= o.steps {
            break;
        }
        // Balance and velocity (Sec. 3.4): forward pitch speeds the legs up.
        let (pitch_q, _) = world.joint_state(&world.joints[pitch_joint]);
        let (x, v) = world.joint_state(&world.joints[base_x]);
        // The walk's speed over about a stride: the base's own rate swings with each step.
        mean_speed += (v - mean_speed) * (o.dt / g.period_s);
        let speed_error = o.speed - mean_speed;
        speed_integral += speed_error * o.dt;
        let set = o.pitch_set + o.velocity.kp * speed_error + o.velocity.ki * speed_integral;
        let e = -pitch_q - set;
        pitch_integral += e * o.dt;
        let rate = (1.0 + o.pitch.kp * e + o.pitch.ki * pitch_integral).max(0.0);
        s.max_pitch_error_rad = s.max_pitch_error_rad.max((-pitch_q - o.pitch_set).abs());
        // PD joints on the trajectories (Table A.3), unsaturated as in the thesis. The
        // thesis's stiff integrators took these gains on a 2 kg foot; at 1 ms an explicit
        // torque does not (D/J dt = 2.75 on the foot), so Rapier solves them implicitly.
        let mut goals = [[(0.0, 0.0); 3]; 2];
        for side in 0..2 {
            let target = targets(&g, side, stride);
            for j in 0..3 {
                goals[side][j] = (target[j].0, target[j].1 * rate);
                world.drive_joint(leg_joints[side][j], goals[side][j].0, goals[side][j].1, gains[j].k, gains[j].d, f64::MAX)?;
            }
        }
        stride += rate * o.dt;
        world.spring_pass();
        world.advance()?;
        // The implicit law's torque: the spring–damper at the end of the step.
        let mut effort_cubed = 0.0;
        let mut angles = [[0.0; 3]; 2];
        for side in 0..2 {
            for j in 0..3 {
                let wj = leg_joints[side][j];
                let (q, qd) = world.joint_state(&world.joints[wj]);
                angles[side][j] = q;
                let tau = gains[j].k * (goals[side][j].0 - q) + gains[j].d * (goals[side][j].1 - qd);
                effort_cubed += (tau / effort[side][j]).abs().powi(3);
                let peak = s.peak_torque_nm.get_mut(&world.joints[wj].name).expect("every joint");
                *peak = peak.max(tau.abs());
            }
        }
        s.cost += effort_cubed * o.dt;
        observe(
            &world,
            &TrajectorySample {
                t: world.time(),
                stride,
                rate,
                pitch: -pitch_q,
                pitch_set: set,
                x,
                speed: v,
                loads: load,
                angles,
                targets: goals.map(|l| l.map(|g| g.0)),
            },
        );
        s.distance_m = x - x0;
        let (q, _) = world.robot_state(robot)?;
        let com = d.center_of_mass(&q)?;
        if com.z < 0.75 * height0 || pitch_q.abs() > 1.0 {
            s.fell = true;
            s.stop_reason = Some(format!("fell at t = {:.3} s (COM z = {:.3} m, HAT {:.3} rad)", world.time(), com.z, -pitch_q));
            break;
        }
    }
    s.simulated_s = world.time();
    if s.steps_completed < o.steps && !s.fell {
        s.stop_reason = Some(format!("{} of {} steps in {:.1} s", s.steps_completed, o.steps, o.max_time_s));
    }
    s.mean_speed_mps = s.distance_m / s.simulated_s.max(1e-9);
    s.cost /= s.distance_m.max(1e-3);
    s.realtime_factor = s.simulated_s / wall.elapsed().as_secs_f64().max(1e-9);
    Ok(s)
}
