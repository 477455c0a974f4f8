//! The model and its poses: state and pad telemetry read from the world, the standing
//! and walking start poses on the SLIP gait, the foot geometry, and the gait plan that
//! maps SLIP foot points onto the model's feet; the heel-strike posture of a single step.

use nalgebra::{DVector, Point3};

use super::*;
use crate::contact::PadForce;
use crate::control::feedback::{self, ModelMap};
use crate::control::gait::{GaitSample, GaitSpec, SlipGait};
use crate::control::start::{GaitStart, StartParams};
use crate::control::stop::MassState;
use crate::control::swing::{self, FootSwing};
use crate::control::{ControlError, Result};
use crate::dynamics::Dynamics;
use crate::model::{LoadOptions, Model, StartPose, load_file};
use crate::sim::dim2::{Pad, World};

/// `(q, v)` in the dynamics layout, read joint by joint (every joint of
/// sagittal11 is one-dof, its base chain included).
pub fn read_state(world: &World, d: &Dynamics) -> Result<(DVector<f64>, DVector<f64>)> {
    let mut q = d.neutral_configuration();
    let mut v = DVector::zeros(d.nv());
    for s in &d.layout().slots {
        match s.nv {
            0 => {}
            1 => {
                let (x, rate) = world.joint_position_velocity(&s.name)?;
                q[s.q_offset] = x;
                v[s.v_offset] = rate;
            }
            _ => return Err(ControlError::Model(format!("joint '{}' is not one-dof", s.name))),
        }
    }
    Ok((q, v))
}

/// Pad telemetry per foot.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FootLoads {
    /// Vertical load of each foot (N).
    pub load: [f64; 2],
    /// Centre of pressure (world x) of each loaded foot.
    pub cop: [Option<f64>; 2],
    /// Horizontal (+x) ground force on each foot (N).
    pub horizontal: [f64; 2],
    /// `[heel, forefoot]` vertical load of each foot (N).
    pub pads: [[f64; 2]; 2],
}

/// Per-foot vertical load (N) and centre of pressure (world x) from pad telemetry.
pub fn foot_loads(world: &World) -> FootLoads {
    loads_of(world.pads.iter().chain(&world.rigid_pads).zip(world.pad_forces()))
}

/// [`foot_loads`] of these pads and their forces (a pad's foot is `_l_` or `_r_` in its
/// name, its heel pads `heel`).
pub(super) fn loads_of<'a>(pads_and_forces: impl Iterator<Item = (&'a Pad, &'a PadForce)>) -> FootLoads {
    let mut load = [0.0; 2];
    let mut horizontal = [0.0; 2];
    let mut moment = [0.0; 2];
    let mut pads = [[0.0; 2]; 2];
    for (pad, f) in pads_and_forces {
        let leg = if pad.name.contains("_l_") {
            0
        } else if pad.name.contains("_r_") {
            1
        } else {
            continue;
        };
        let fz = f.force().z.max(0.0);
        load[leg] += fz;
        horizontal[leg] += f.force().x;
        moment[leg] += fz * f.point.x;
        pads[leg][if pad.name.contains("heel") { 0 } else { 1 }] += fz;
    }
    let cop = [0, 1].map(|k| (load[k] > 1.0).then(|| moment[k] / load[k]));
    FootLoads { load, horizontal, cop, pads }
}

/// Toe-up foot angle at heel strike (rad), relative to flat.
pub(super) const HEEL_STRIKE_TOE_UP: f64 = 0.15;

/// Pad load (N) above which a pad counts as loaded for the flat-foot model.
pub(super) const PAD_LOADED_N: f64 = 5.0;

/// Loads the model and builds its dynamics.
pub fn load_model(o: &WalkOptions) -> Result<(Model, Dynamics, ModelMap)> {
    let mut model = load_file(&o.urdf, &LoadOptions::default()).map_err(|e| ControlError::Model(e.to_string()))?;
    if let Some(params) = o.pads {
        for pad in model.bodies.iter_mut().flat_map(|b| b.pads.iter_mut()) {
            *pad = params.pad(pad.name.clone(), pad.center, pad.radius);
        }
    }
    let named = |e: ControlError| {
        ControlError::Model(format!("{}: {e} (the walker needs a sagittal11-like planar model, see urdf/README.md)", model.source))
    };
    let d = Dynamics::new(&model).map_err(|e| named(e.into()))?;
    let map = ModelMap::new(&model, &d).map_err(named)?;
    Ok((model, d, map))
}

/// Thigh and shank lengths (hip → knee → ankle joint origins) of the left leg.
pub fn leg_lengths(model: &Model, d: &Dynamics) -> Result<(f64, f64)> {
    let _ = model;
    let (k, a) = (d.body_index("shank_l")?, d.body_index("hindfoot_l")?);
    let q = d.neutral_configuration();
    let poses = d.forward_kinematics(&q)?;
    let hip = poses[d.body_index("thigh_l")?].translation.vector;
    let knee = poses[k].translation.vector;
    let ankle = poses[a].translation.vector;
    Ok(((knee - hip).norm(), (ankle - knee).norm()))
}

/// The start pose: knee flexed by `knee` (negative), ankle `ankle_back`
/// behind the hip so the COM stands over the middle of the foot, feet flat,
/// torso upright, the pads sunk to the static compression that carries the
/// body weight.
pub fn standing_start(model: &Model, d: &Dynamics, ankle_back: f64, knee: f64) -> Result<StartPose> {
    let mut start = StartPose::default();
    let flat = flat_foot_angle(model, d)?;
    let (l1, l2) = leg_lengths(model, d)?;
    let reach = (l1 * l1 + l2 * l2 + 2.0 * l1 * l2 * knee.cos()).sqrt();
    let dz = -(reach * reach - ankle_back * ankle_back).sqrt();
    let [h, k, a] = swing::leg_ik(-ankle_back, dz, 0.0, flat, l1, l2)
        .ok_or_else(|| ControlError::Model(format!("standing pose out of reach (knee {knee})")))?;
    for side in ["l", "r"] {
        start.joints.insert(format!("hip_{side}"), h);
        start.joints.insert(format!("knee_{side}"), k);
        start.joints.insert(format!("ankle_{side}"), a);
    }
    let mut q = d.neutral_configuration();
    for s in &d.layout().slots {
        if let Some(x) = start.joints.get(&s.name) {
            q[s.q_offset] = *x;
        }
    }
    let poses = d.forward_kinematics(&q)?;
    let lowest = crate::model::pads::lowest_pad_point(model, &poses)
        .ok_or_else(|| ControlError::Model(format!("{}: no pads to stand on", model.source)))?;
    // Sink the feet to the static pad compression that carries the body
    // weight (Eq. 4.1 at rest, f = k V, all four pads at one depth since the
    // feet are flat), so the controller starts from loaded feet.
    let weight = model.total_mass() * crate::sim::GRAVITY;
    let pads: Vec<(f64, f64)> = model.bodies.iter().flat_map(|b| b.pads.iter().map(|p| (p.stiffness, p.radius))).collect();
    let load = |depth: f64| -> f64 { pads.iter().map(|(k, r)| k * std::f64::consts::PI * depth * depth * (3.0 * r - depth) / 3.0).sum() };
    let (mut lo, mut hi) = (0.0, 0.02);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if load(mid) < weight { lo = mid } else { hi = mid }
    }
    start.joints.insert("base_z".into(), -lowest - lo);
    Ok(start)
}

/// Absolute foot angle (counter-clockwise, rad) at which the heel and forefoot
/// pads of the left foot touch a level ground together, with the midfoot at
/// rest. The heel pad of Table B.1 is larger than the forefoot pad, so this is
/// a toe-down angle of about 6.7°.
pub fn flat_foot_angle(model: &Model, d: &Dynamics) -> Result<f64> {
    let q = d.neutral_configuration();
    let poses = d.forward_kinematics(&q)?;
    let mut bottoms = Vec::new();
    for name in ["hindfoot_l", "forefoot_l"] {
        let b = d.body_index(name)?;
        for pad in &model.bodies[b].pads {
            let c = poses[b] * pad.center;
            bottoms.push((c.x, c.z - pad.radius));
        }
    }
    if bottoms.len() != 2 {
        return Err(ControlError::Model(format!("expected two pads on the left foot, found {}", bottoms.len())));
    }
    let (heel, fore) = if bottoms[0].0 < bottoms[1].0 { (bottoms[0], bottoms[1]) } else { (bottoms[1], bottoms[0]) };
    Ok(-(fore.1 - heel.1).atan2(fore.0 - heel.0))
}

/// Walking on a SLIP gait: the gait, where it started, the model geometry that maps the
/// SLIP onto the legs, and the current foot swing.
#[derive(Clone, Debug)]
pub(super) struct GaitPlan {
    /// The gait of step 0 and of each step of a change after it; the last goes on.
    pub(super) specs: Vec<GaitSpec>,
    pub(super) gait: SlipGait,
    /// Gait time at simulated time zero.
    pub(super) t0: f64,
    pub(super) geometry: FootGeometry,
    pub(super) legs: (f64, f64),
    pub(super) swing: Option<(usize, FootSwing)>,
}

/// Where the SLIP's points sit on the model, measured on the flat-footed standing pose.
#[derive(Clone, Copy, Debug)]
pub(super) struct FootGeometry {
    /// Hip joint relative to the HAT COM with the torso upright (x, z).
    pub(super) hip_offset: [f64; 2],
    /// Ankle joint above the pad bottoms, flat foot.
    pub(super) ankle_height: f64,
    /// Static pad compression when standing on both feet.
    pub(super) depth: f64,
    /// The middle of a flat foot's two pad bottoms ahead of the ankle, and half the
    /// distance between them (m): where the double-stance sharing puts a foot's centre, and
    /// how far its COP can move from it.
    pub(super) centre_ahead_of_ankle: f64,
    pub(super) half_span: f64,
}

impl GaitPlan {
    /// The gait of step `n`.
    pub(super) fn spec(&self, n: i64) -> &GaitSpec {
        &self.specs[(n.max(0) as usize).min(self.specs.len() - 1)]
    }

    /// The torso angle the walk holds (counter-clockwise, rad).
    pub(super) fn theta0(&self) -> f64 {
        -self.specs[0].torso_lean
    }

    /// The swing foot's angle at its landing (counter-clockwise, rad): flat, pitched
    /// [`GaitSpec::landing_toe_down`] toe-down.
    pub(super) fn landing_angle(&self, flat_angle: f64) -> f64 {
        flat_angle - self.specs[0].landing_toe_down
    }

    /// The hip joint with the HAT COM at `com` and the torso at [`GaitPlan::theta0`].
    pub(super) fn hip(&self, com: [f64; 2]) -> [f64; 2] {
        let ([x, z], (s, c)) = (self.geometry.hip_offset, self.theta0().sin_cos());
        [com[0] + c * x - s * z, com[1] + s * x + c * z]
    }

    /// The swing leg's joint reference at `t`: inverse kinematics from the hip's
    /// reference (the SLIP mass carried to the hip, the torso at its set point) to the foot swing,
    /// differentiated by central differences over `h`. `None` if out of
    /// reach or not swinging.
    pub(super) fn swing_reference(&self, t: f64, h: f64) -> Option<swing::JointReference> {
        let (_, fs) = self.swing?;
        let at = |tt: f64| {
            let hip = self.hip(self.gait.sample(tt + self.t0).com);
            let [x, z, angle] = fs.pose(tt);
            // A foot just out of reach (the trailing foot at lift-off, a few mm beyond
            // the reference hip's reach) is aimed at the nearest point the leg reaches.
            let (dx, dz) = (x - hip[0], z - hip[1]);
            let scale = (0.999 * (self.legs.0 + self.legs.1) / dx.hypot(dz)).min(1.0);
            swing::leg_ik(dx * scale, dz * scale, self.theta0(), angle, self.legs.0, self.legs.1)
        };
        let (a, b, c) = (at(t - h)?, at(t)?, at(t + h)?);
        Some(swing::JointReference {
            q: b,
            qd: [0, 1, 2].map(|j| (c[j] - a[j]) / (2.0 * h)),
            qdd: [0, 1, 2].map(|j| (c[j] - 2.0 * b[j] + a[j]) / (h * h)),
        })
    }
}

/// The swing foot aims its pads this far below the ground, so contact is made just
/// before the swing ends, at low speed (m).
pub(super) const SWING_LANDING_DEPTH: f64 = 0.003;
/// Extra ankle height at mid-swing (m).
pub(super) const SWING_CLEARANCE: f64 = 0.05;
/// Shortest swing planned (s).
pub(super) const MIN_SWING_S: f64 = 0.15;

/// The part of a foot's half span its COP may use in a stop (the rest is margin).
pub(super) const STOP_FOOT_MARGIN: f64 = 0.8;
/// Standing after a stop's shift, in [`WalkOptions::walk_and_stop`] (s).
pub(super) const STANDING_AFTER_STOP_S: f64 = 1.0;
/// Standing still before a start from standing (s).
pub(super) const STANDING_BEFORE_START_S: f64 = 0.5;
/// Where a start from standing holds its COP on the trailing foot, behind that foot's SLIP
/// foot point (m; the heel pad's bottom is about 0.1 m behind it): the first of these from
/// which the pendulum reaches the gait. Further back gathers more speed (0.75 m/s gaits
/// need 0.08 m) but puts the COP nearer the heel pad's edge: held at 0.06 m, 3 of 5
/// 0.6 m/s gaits started, walked and stopped standing after each of 3, 6 and 10 steps;
/// held at 0.08 m, 2 of 5.
pub(super) const START_COP_BEHIND_FOOT_POINT: [f64; 3] = [0.06, 0.07, 0.08];

/// The start from standing into `gait` (SLIP step 0, model leg `gait.first` trailing): the
/// pendulum reference from rest to the SLIP at the trailing leg's lift-off, and the SLIP
/// there.
pub(super) fn plan_start(gait: &SlipGait, params: StartParams) -> Result<(GaitStart, GaitSample)> {
    let end = gait.sample(gait.base.liftoff_s - 1e-9);
    let trail = end.foot[gait.first].ok_or_else(|| ControlError::Model("start: the trailing foot is not in stance at lift-off".into()))?;
    let state = MassState { pos: end.com, vel: end.vel, acc: end.acc };
    let mut planned = Err(ControlError::Model("start: no COP to hold".into()));
    for behind in START_COP_BEHIND_FOOT_POINT {
        planned = GaitStart::plan(state, trail - behind, params);
        if planned.is_ok() {
            break;
        }
    }
    Ok((planned?, end))
}

pub(super) fn foot_geometry(model: &Model, d: &Dynamics, map: &ModelMap, start: &StartPose) -> Result<FootGeometry> {
    let mut q = d.neutral_configuration();
    for s in &d.layout().slots {
        if let Some(x) = start.joints.get(&s.name) {
            q[s.q_offset] = *x;
        }
    }
    let lm = &map.legs[0];
    let com = d.point_position(&q, map.hat, &map.hat_com)?;
    let hip = d.point_position(&q, lm.bodies[0], &Point3::origin())?;
    let ankle = d.point_position(&q, lm.hindfoot, &Point3::origin())?;
    let mut low = f64::INFINITY;
    let mut xs = Vec::new();
    for b in [lm.hindfoot, lm.forefoot] {
        for pad in &model.bodies[b].pads {
            let c = d.point_position(&q, b, &pad.center)?;
            low = low.min(c.z - pad.radius);
            xs.push(c.x);
        }
    }
    let (lo, hi) = xs.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| (a.min(x), b.max(x)));
    Ok(FootGeometry {
        hip_offset: [hip.x - com.x, hip.z - com.z],
        ankle_height: ankle.z - low,
        depth: -low,
        centre_ahead_of_ankle: 0.5 * (lo + hi) - ankle.x,
        half_span: 0.5 * (hi - lo),
    })
}

/// Hip, knee and ankle angles that put a leg's ankle at `ankle` with the hip at `hip`,
/// the torso at `torso` and the foot flat; `legs` is (thigh, shank).
pub(super) fn flat_leg(legs: (f64, f64), flat_angle: f64, torso: f64, hip: [f64; 2], ankle: [f64; 2]) -> Option<[f64; 3]> {
    swing::leg_ik(ankle[0] - hip[0], ankle[1] - hip[1], torso, flat_angle, legs.0, legs.1)
}

/// The start pose's base: the torso at `torso` and its HAT COM at `com`. Returns the
/// configuration (legs at zero) and sets `base_*` in `start`.
pub(super) fn place_torso(d: &Dynamics, map: &ModelMap, start: &mut StartPose, com: [f64; 2], torso: f64) -> Result<DVector<f64>> {
    let mut q = d.neutral_configuration();
    q[d.joint_slot("base_pitch")?.q_offset] = torso;
    let at = d.point_position(&q, map.hat, &map.hat_com)?;
    start.joints.insert("base_x".into(), com[0] - at.x);
    start.joints.insert("base_z".into(), com[1] - at.z);
    start.joints.insert("base_pitch".into(), torso);
    Ok(q)
}

/// The start of a walk at gait time `plan.t0`: the HAT COM at the SLIP mass with its
/// velocity, the torso still at its set point; a stance foot flat on its foot point, at
/// rest, its pads at their static compression; a swinging leg on the path from its last
/// foot point to its next one, with that path's joint rates. Returns the pose, the joint rates and
/// the swing under way.
pub(super) fn walking_start(plan: &GaitPlan, d: &Dynamics, map: &ModelMap, flat_angle: f64) -> Result<WalkingStart> {
    let (gait, t0) = (&plan.gait, plan.t0);
    let g = gait.sample(t0);
    let geo = plan.geometry;
    let mut start = StartPose::default();
    let mut q = place_torso(d, map, &mut start, g.com, plan.theta0())?;
    let mut rates = vec![("base_x".to_string(), g.vel[0]), ("base_z".to_string(), g.vel[1])];
    // One foot carries the weight in single stance: about √2 the two-foot compression
    // (a sphere cap's volume grows as the depth squared).
    let stance_depth = if g.foot.iter().all(Option::is_some) { geo.depth } else { geo.depth * std::f64::consts::SQRT_2 };
    let mut swing = None;
    for k in 0..2 {
        let (now, rate) = match g.foot[k] {
            Some(foot) => {
                let ankle = [foot - plan.spec(0).foot_point, geo.ankle_height - stance_depth];
                let at = |dt: f64| {
                    let c = [g.com[0] + g.vel[0] * dt, g.com[1] + g.vel[1] * dt];
                    flat_leg(plan.legs, flat_angle, plan.theta0(), plan.hip(c), ankle).ok_or_else(|| {
                        ControlError::Model(format!("walking start: leg {k} cannot reach its foot point at x = {foot:.3} m"))
                    })
                };
                let (now, before, after) = (at(0.0)?, at(-1e-4)?, at(1e-4)?);
                (now, [0, 1, 2].map(|j| (after[j] - before[j]) / 2e-4))
            }
            None => {
                // Mid-swing: on the path from its last foot point to its next one.
                let (t_td, x_td) = gait.next_touchdown(t0, k);
                let mut t_lo = gait.next_liftoff(t0 - 2.0 * gait.period(), k);
                while gait.next_liftoff(t_lo, k) < t0 {
                    t_lo = gait.next_liftoff(t_lo, k);
                }
                let x_lo = x_td - 2.0 * gait.length();
                let fp = plan.spec(0).foot_point;
                let fs = FootSwing::new(
                    t_lo - t0,
                    t_td - t_lo,
                    [x_lo - fp, geo.ankle_height - geo.depth, flat_angle],
                    [x_td - plan.spec(1).foot_point, geo.ankle_height - SWING_LANDING_DEPTH, plan.landing_angle(flat_angle)],
                    SWING_CLEARANCE,
                );
                swing = Some((k, fs));
                let with = GaitPlan { swing, ..plan.clone() };
                let r = with
                    .swing_reference(0.0, 1e-4)
                    .ok_or_else(|| ControlError::Model(format!("walking start: swing leg {k} out of reach")))?;
                (r.q, r.qd)
            }
        };
        for j in 0..3 {
            let name = feedback::LEG_JOINTS[k][j];
            start.joints.insert(name.to_string(), now[j]);
            rates.push((name.to_string(), rate[j]));
        }
    }
    // Check that the pose puts the HAT COM where the gait is (the legs do not move it).
    for s in &d.layout().slots {
        if let Some(x) = start.joints.get(&s.name) {
            q[s.q_offset] = *x;
        }
    }
    let placed = d.point_position(&q, map.hat, &map.hat_com)?;
    if (placed.x - g.com[0]).abs() > 1e-9 || (placed.z - g.com[1]).abs() > 1e-9 {
        return Err(ControlError::Model(format!(
            "walking start: HAT COM placed at ({:.4}, {:.4}), gait at ({:.4}, {:.4})",
            placed.x, placed.z, g.com[0], g.com[1]
        )));
    }
    Ok(WalkingStart { pose: start, rates, swing })
}

/// A start from standing under way (see [`Walker`]'s `starting`).
#[derive(Clone, Debug)]
pub(super) struct Starting {
    pub(super) set_off: f64,
    pub(super) reference: GaitStart,
    /// Centres of the trailing and leading feet (world x).
    pub(super) centres: [f64; 2],
    pub(super) lead: usize,
    /// The HAT COM height from rest to the SLIP's height, vertical speed and acceleration at
    /// the lift-off, over the start's last `START_HEIGHT_S`.
    pub(super) height: swing::Quintic,
}

/// The last part of a start from standing in which the height joins the SLIP's (s).
pub(super) const START_HEIGHT_S: f64 = 0.3;

impl Starting {
    /// Height, vertical speed and acceleration `t` s after setting off.
    pub(super) fn height(&self, t: f64) -> (f64, f64, f64) {
        let d = START_HEIGHT_S.min(self.reference.duration());
        let r = (t - (self.reference.duration() - d)) / d;
        let (z, dz, ddz) = self.height.eval(r.clamp(0.0, 1.0));
        (z, dz / d, ddz / (d * d))
    }
}

/// The pose of a start from standing: both feet flat on their SLIP foot points of the
/// first double stance (`g`, the SLIP at the trailing leg's lift-off; pads at the two-foot
/// static compression), the HAT COM at rest at `(x0, height)`, the torso at its set
/// point. Returns the pose and the two feet's centres (trailing, leading).
pub(super) fn standing_walk_start(
    plan: &GaitPlan,
    g: &GaitSample,
    d: &Dynamics,
    map: &ModelMap,
    flat_angle: f64,
    x0: f64,
    height: f64,
) -> Result<(StartPose, [f64; 2])> {
    let geo = plan.geometry;
    let trail = plan.gait.first;
    let mut start = StartPose::default();
    place_torso(d, map, &mut start, [x0, height], plan.theta0())?;
    let hip = plan.hip([x0, height]);
    let mut centres = [0.0; 2];
    for k in 0..2 {
        let foot = g.foot[k].ok_or_else(|| ControlError::Model(format!("start: leg {k} not in stance in the first double stance")))?;
        let ankle = [foot - plan.spec(0).foot_point, geo.ankle_height - geo.depth];
        let angles = flat_leg(plan.legs, flat_angle, plan.theta0(), hip, ankle).ok_or_else(|| {
            ControlError::Model(format!(
                "start from standing: leg {k} cannot reach its foot point at x = {foot:.3} m from the hip at ({:.3}, {:.3})",
                hip[0], hip[1]
            ))
        })?;
        for j in 0..3 {
            start.joints.insert(feedback::LEG_JOINTS[k][j].to_string(), angles[j]);
        }
        centres[if k == trail { 0 } else { 1 }] = ankle[0] + geo.centre_ahead_of_ankle;
    }
    Ok((start, centres))
}

/// Where and how a walk starts: the pose, the joint rates, and the swing under way.
pub(super) struct WalkingStart {
    pub(super) pose: StartPose,
    pub(super) rates: Vec<(String, f64)>,
    pub(super) swing: Option<(usize, FootSwing)>,
}

/// Hip, knee and ankle angles of leg `leg` at heel strike: ankle `step` ahead
/// of the other (stance) leg's ankle, foot turned 0.15 rad toe-up from flat,
/// heel pad bottom 3 mm below the ground (so contact is made just before the
/// swing ends, at low speed), with the torso and hip where they are now.
pub(super) fn heel_strike_posture(
    model: &Model,
    d: &Dynamics,
    map: &ModelMap,
    q: &DVector<f64>,
    leg: usize,
    step: f64,
) -> Result<[f64; 3]> {
    let (l1, l2) = leg_lengths(model, d)?;
    let lm = &map.legs[leg];
    let hip = d.point_position(q, lm.bodies[0], &Point3::origin())?;
    let stance_ankle = d.point_position(q, map.legs[1 - leg].hindfoot, &Point3::origin())?;
    let torso = -d.body_pose(q, map.hat)?.rotation.scaled_axis().y;
    let foot = flat_foot_angle(model, d)? + HEEL_STRIKE_TOE_UP;
    let (c, r) = lm.heel_pad;
    let dx = stance_ankle.x + step - hip.x;
    let mut dz = stance_ankle.z - hip.z;
    let mut goal = [0.0; 3];
    for _ in 0..3 {
        goal = swing::leg_ik(dx, dz, torso, foot, l1, l2).ok_or_else(|| ControlError::Model(format!("step {step} m out of reach")))?;
        let mut qt = q.clone();
        for j in 0..3 {
            qt[lm.q[j]] = goal[j];
        }
        let bottom = d.point_position(&qt, lm.hindfoot, &c)?.z - r;
        dz -= bottom + 0.003;
    }
    Ok(goal)
}

/// World x of the midpoint of a foot's two pad centres (the COP fallback for
/// an unloaded stance foot).
pub(super) fn foot_mid_x(d: &Dynamics, map: &ModelMap, model: &Model, q: &DVector<f64>, k: usize) -> f64 {
    let lm = &map.legs[k];
    let mut xs = Vec::new();
    for b in [lm.hindfoot, lm.forefoot] {
        for pad in &model.bodies[b].pads {
            if let Ok(p) = d.point_position(q, b, &pad.center) {
                xs.push(p.x);
            }
        }
    }
    if xs.is_empty() {
        d.point_position(q, lm.hindfoot, &Point3::origin()).map(|p| p.x).unwrap_or(0.0)
    } else {
        xs.iter().sum::<f64>() / xs.len() as f64
    }
}
