//! Push recovery of the 3D humanoid (issue 7): quiet standing on the volumetric pads,
//! pushes at the torso, balance telemetry from the 3DFPE and capture point (thesis
//! Sec. 7.4, Eqs. 7.43–7.51), and a push runner.
//!
//! Layers, each usable without Bevy:
//! * [`Humanoid`] — a model spawned in a [`World`] on a half-space, with the indices the
//!   controllers need (feet, pads, actuated joints, torso) and a standing start pose.
//! * [`stance`] — the stance controller: gravity and Coriolis compensation from
//!   [`crate::dynamics`] (RNEA) with a task-space PD on the whole-body COM and on the trunk
//!   orientation, realised as ground wrenches at the feet through Jacobian transposes; the
//!   centre of pressure is the manipulated variable and is kept inside each foot's pad
//!   polygon (Fig. 7.2 b–c: balance without stepping).
//! * [`telemetry`] — per-step FPE, capture point, projection error, support polygon and the
//!   Sec. 8.2 instability measure from `segment_states` → `balance::equivalent_pendulum` →
//!   `balance::fpe_3d`.
//! * [`swing`] — the stepping state machine ([`Stepper`]): stepping condition, swing foot and
//!   target on the FPE–capture-point segment, swing, touchdown, re-stand, further steps.
//! * [`push`] — a push as a one-step force `impulse / dt` at the upper body's COM, and the runner
//!   [`push::run`].
//! * [`legs`] — the swing leg (path and computed-torque tracking) the stepper and the
//!   walker share.
//! * [`walk`] — walking on a velocity command ([`walk::Walker3d`], issue 20): steps placed
//!   by the capture point, stance by [`stance`] with the COP given; its measured status is in
//!   `docs/experiments/2026-12-24-walk3d.md`.
//!
//! # Status (measured; see `tests/stepping_*.rs`)
//! * Quiet standing: COM sway under 1 mm over 10 s, the pads carry the weight to 1e-6
//!   (`gaitlab stand --seconds 10 --json`), no joint near its effort limit.
//! * Pushes of 5–12 N s from eight directions: recovered, in place except 10–12 N s
//!   straight forward, where the capture point leaves the front of the feet and one step
//!   follows; 15 N s: one step forward and diagonally forward, 2 of 8 not recovered
//!   within 5 s (still oscillating, not fallen).
//! * Issue 7's pushes, 20 N s and 40 N s from eight directions 45° apart: 16 of 16
//!   recovered with one to three steps, each foot within 4.3 cm of its target. Around
//!   them, at sixteen directions 22.5° apart: 20 and 40 N s 31/32 (20 N s at 22.5° still
//!   rocks after 5 s, nothing falls) and 30 N s 16/16; 35 N s 8/8 and 45 N s 6/8 at the
//!   issue's directions (45 N s at 135° and 225° fall). The 48 pushes of 20, 30 and 40 N s
//!   at sixteen directions: 46 recovered, none fell, on humanoid3d and on humanoid3d-arms
//!   (its shoulders held at 5000 N m/rad, up to five steps; `scripts/push_scan.sh`,
//!   `docs/experiments/2026-12-25-walk3d-arms.md`). The boundary is rough: with
//!   `retarget_height` 0.01, 0.015, 0.02 (default), 0.025, 0.03 m the issue's pushes give
//!   13, 13, 16, 16, 16 of 16; `lateral_margin` 0.02 or 0.04 m 13 or 15; `swing_time`
//!   0.26 or 0.30 s 15 or 12.
//! * Backward pushes are the weak side (traced at 40 N s, 180°): the first step lands
//!   0.41 s after the decision instead of 0.28 s, because the swing leg cannot reach the
//!   ground behind the hip (hip pitch at its −0.52 rad extension limit, knee straight)
//!   until the pelvis has moved back over it; the stance knee has straightened to
//!   −0.02 rad in quiet standing, so the COM crouch target barely lowers the hip. While
//!   the foot hovers the capture point grows; with the target frozen at 80 % of the swing
//!   it landed 4 cm inside the estimate, the COM drifted sideways at up to 0.5 m/s, the
//!   next foot (the other side) could not cross to catch it, and the body fell after
//!   three steps. Re-estimating the target until the foot is 2 cm above the ground
//!   (`StepParams::retarget_height`) recovers it. At 157.5° and 202.5° the first step
//!   was taken by the foot away from the fall (the less loaded one), whose target the
//!   self-collision clamp moved 13 cm; the next foot then missed its target by 20 cm and
//!   the body fell. Choosing the first foot by that clamp recovers both. Tried and rejected: a stance-knee
//!   posture PD during swing (issue's pushes 16/16 at one gain, but 19–27 of 32 at
//!   sixteen directions against 28 without it), and damping all pads 15× (11/16).
//! * Commanded torques exceed effort limits during steps (40 N s peaks: hip roll up to
//!   2.8×, lumbar yaw 2.5×, hip pitch 1.4×; `PushSummary::peak_joint_torque_nm`); `World`
//!   saturates them, so applied torques stay within limits.
//! * In quiet standing the knees straighten onto their limit (0 rad) within 2 s: the COM
//!   target is the spawn height, and the legs extend to make up the pads' compression.
//!   The gains were found with the knees there, and lower targets recover far fewer
//!   pushes: 5, 10, 20, 30 mm lower give 14, 10, 6, 10 of the issue's 16, some falling
//!   (the knees then rest at −0.16, −0.26, 0.00 and −0.44 rad). A stance controller with real vertical authority
//!   through bent knees would need its gains found again.
//! * After some steps the stance controller settles into a ~4.5 Hz vertical oscillation
//!   (±250 N on a foot) that decays only slowly.

pub mod legs;
pub mod push;
pub mod stance;
pub mod stand;
pub mod swing;
pub mod telemetry;
pub mod walk;

use std::collections::HashMap;

use nalgebra::{DVector, Isometry3, Point3, Translation3, UnitQuaternion, Vector2, Vector3};
use thiserror::Error;

use crate::dynamics::{Dynamics, DynamicsError, JointType, Kinematics};
use crate::model::{JointKind, Model, ModelError, StartPose};
use crate::sim::dim3::{World, spawn_model};
use crate::sim::{DEFAULT_DT, GroundKind, SimError};

pub use push::{PushOptions, PushSummary};
pub use stance::{StanceController, StanceGains};
pub use swing::{StepEvent, StepParams, Stepper};
pub use telemetry::BalanceTelemetry;

/// Errors of the stepping layer; each wraps the layer that failed.
#[derive(Debug, Error)]
pub enum SteppingError {
    #[error("simulation: {0}")]
    Sim(#[from] SimError),
    #[error("dynamics: {0}")]
    Dynamics(#[from] DynamicsError),
    #[error("balance: {0}")]
    Balance(#[from] crate::balance::BalanceError),
    #[error("model: {0}")]
    Model(#[from] ModelError),
    #[error(transparent)]
    Range(#[from] crate::range::OutOfRange),
    #[error("{0}")]
    Invalid(String),
    /// What went wrong with a model, told with its file.
    #[error("{model}: {error}")]
    InModel { model: String, error: Box<SteppingError> },
}

impl SteppingError {
    /// This error, naming `model`'s file unless it already does.
    pub fn in_model(self, model: &Model) -> SteppingError {
        if self.to_string().contains(&model.source) {
            self
        } else {
            SteppingError::InModel { model: model.source.clone(), error: Box::new(self) }
        }
    }
}

pub type Result<T> = std::result::Result<T, SteppingError>;

/// Left or right.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Side {
    Left,
    Right,
}

/// One pad of a foot.
#[derive(Clone, Debug)]
pub struct FootPad {
    /// Index into `World::pads` (and `World::pad_forces`).
    pub world_pad: usize,
    /// Model body carrying the pad.
    pub body: usize,
    /// Pad centre in that body's frame.
    pub center: Point3<f64>,
    pub radius: f64,
}

/// A foot: the hindfoot body the stance wrench is applied to, and its pads.
#[derive(Clone, Debug)]
pub struct Foot {
    pub side: Side,
    /// The hindfoot body (ankle side of the midfoot joint).
    pub body: usize,
    pub pads: Vec<FootPad>,
}

/// A joint the controllers drive.
#[derive(Clone, Debug)]
pub struct Actuated {
    pub name: String,
    /// Index into `World::joints` (names repeat when several humanoids share a world).
    pub world_joint: usize,
    /// Offsets in `q` and `v` (the dynamics layout).
    pub q_index: usize,
    pub v_index: usize,
    pub effort: f64,
}

/// A humanoid spawned in a world: the indices the controllers and telemetry need.
#[derive(Clone, Debug)]
pub struct Humanoid {
    pub model: Model,
    pub dynamics: Dynamics,
    /// Index into `World::robots`.
    pub robot: usize,
    pub feet: [Foot; 2],
    pub torso: usize,
    pub actuated: Vec<Actuated>,
    /// Lumbar joints (drive the torso relative to the pelvis), indices into `actuated`.
    pub lumbar: Vec<usize>,
    /// The actuated joints on neither a leg nor the lumbar (shoulders): held to targets.
    pub arms: Vec<Arm>,
    /// Each leg's hip pitch: its joint nearest the root that turns the leg forward.
    pub hip_pitch: [Option<Pitch>; 2],
}

/// An actuated joint and how far a unit positive angle of it swings the segment hanging
/// below it forward, in the upright pose: the forward component of `axis × (−z)`, ±1 for
/// a pitch axis, 0 for a roll or yaw one.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pitch {
    /// Index into `Humanoid::actuated`.
    pub actuated: usize,
    pub forward: f64,
}

/// An actuated joint off the legs and the lumbar (a shoulder, an elbow, a neck): the
/// stance controller holds it to a target, which a walker swings against the legs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Arm {
    pub pitch: Pitch,
    /// The side of the body it is on (its lateral position in the start pose).
    pub side: Side,
    /// Whether a walker swings it: the first pitch joint from the trunk out to one side
    /// (a shoulder's; an elbow below it and a neck on the midline are held still).
    pub swings: bool,
}

/// Lateral distance (m) from the root below which a joint is on the body's midline.
const MIDLINE: f64 = 0.02;

/// Vertical gap (m) between the lowest pad and the ground in the start pose.
const START_CLEARANCE: f64 = 0.0005;

/// The standing start joint angles of `humanoid3d`: a slight crouch with the ankles about
/// 6 cm behind the hips (COM over the middle of the feet), the feet pitched toes-down so
/// that heel and forefoot pads touch together under load.
pub fn standing_joints() -> HashMap<String, f64> {
    let mut j = HashMap::new();
    for s in ["l", "r"] {
        j.insert(format!("hip_pitch_{s}"), 0.05);
        j.insert(format!("knee_{s}"), -0.24);
        j.insert(format!("ankle_pitch_{s}"), 0.106);
    }
    j
}

impl Pitch {
    /// The joint of `body` (the `actuated`-th), read in the upright pose.
    fn of(model: &Model, upright: &Kinematics, body: usize, actuated: usize) -> Pitch {
        let (pose, root) = (upright.poses()[body], upright.poses()[0]);
        let forward = match &model.bodies[body].joint.kind {
            JointKind::Revolute { axis } => (root.rotation.inverse() * pose.rotation * axis.into_inner()).cross(&-Vector3::z()).x,
            _ => 0.0,
        };
        Pitch { actuated, forward }
    }
}

impl Humanoid {
    /// Spawns `model` in `world` standing with `joints` (by name), the root upright at the
    /// origin and lowered until its lowest pad is `START_CLEARANCE` above z = 0.
    pub fn spawn(world: &mut World, model: &Model, joints: HashMap<String, f64>) -> Result<Humanoid> {
        Humanoid::spawn_at(world, model, joints, Vector2::zeros())
    }

    /// [`Humanoid::spawn`] with the root moved horizontally by `offset` (world x, y; m), so
    /// that several humanoids can stand in one world.
    pub fn spawn_at(world: &mut World, model: &Model, joints: HashMap<String, f64>, offset: Vector2<f64>) -> Result<Humanoid> {
        Humanoid::build(world, model, joints, offset).map_err(|e| e.in_model(model))
    }

    fn build(world: &mut World, model: &Model, joints: HashMap<String, f64>, offset: Vector2<f64>) -> Result<Humanoid> {
        if !matches!(model.bodies.first().map(|b| &b.joint.kind), Some(JointKind::Floating)) {
            return Err(SteppingError::Invalid(format!(
                "its root '{}' is joined to the world: a standing humanoid needs a free root (no parent joint)",
                model.bodies.first().map_or("", |b| b.name.as_str())
            )));
        }
        let dynamics = Dynamics::new(model)?;
        // Lowest pad in the start pose with the root at the origin.
        let mut q = dynamics.neutral_configuration();
        for slot in &dynamics.layout().slots {
            if let Some(v) = joints.get(&slot.name) {
                q[slot.q_offset] = *v;
            }
        }
        let poses = dynamics.forward_kinematics(&q)?;
        let lowest = model
            .bodies
            .iter()
            .enumerate()
            .flat_map(|(i, b)| b.pads.iter().map(move |p| (i, p)))
            .map(|(i, p)| (poses[i] * p.center).z - p.radius)
            .fold(f64::INFINITY, f64::min);
        if !lowest.is_finite() {
            return Err(SteppingError::Invalid("it has no foot pads (see urdf/README.md for declaring them)".into()));
        }
        let start = StartPose {
            base: Isometry3::from_parts(Translation3::new(offset.x, offset.y, START_CLEARANCE - lowest), UnitQuaternion::identity()),
            joints,
        };
        let robot = spawn_model(world, model, &start)?;
        Humanoid::describe(world, model, dynamics, robot)
    }

    fn describe(world: &World, model: &Model, dynamics: Dynamics, robot: usize) -> Result<Humanoid> {
        let body = |name: &str| model.body_index(name).ok_or_else(|| SteppingError::Invalid(format!("model has no body '{name}'")));
        let torso = body("torso")?;
        let robot_pads = &world.robots[robot].pads;
        let foot = |side: Side| -> Result<Foot> {
            let tag = match side {
                Side::Left => "l",
                Side::Right => "r",
            };
            let hind = body(&format!("hindfoot_{tag}"))?;
            let mut pads = Vec::new();
            for (i, b) in model.bodies.iter().enumerate() {
                // Pads of the hindfoot and of every body below it.
                if !model.chain_to_root(i).any(|k| k == hind) {
                    continue;
                }
                for p in &b.pads {
                    let world_pad = robot_pads
                        .iter()
                        .copied()
                        .find(|&w| world.pads[w].name == p.name)
                        .ok_or_else(|| SteppingError::Invalid(format!("pad '{}' not in the world", p.name)))?;
                    pads.push(FootPad { world_pad, body: i, center: p.center, radius: p.radius });
                }
            }
            if pads.is_empty() {
                return Err(SteppingError::Invalid(format!("foot 'hindfoot_{tag}' has no pads")));
            }
            Ok(Foot { side, body: hind, pads })
        };
        let feet = [foot(Side::Left)?, foot(Side::Right)?];
        let mut actuated = Vec::new();
        let mut lumbar = Vec::new();
        let mut arms = Vec::new();
        // Bodies of the arm joints that swing (a joint below one of them does not).
        let mut swinging = Vec::new();
        let mut pitches = Vec::new();
        let upright = dynamics.kinematics(&dynamics.neutral_configuration(), None)?;
        let on_a_leg = |b: usize| feet.iter().any(|f| model.chain_to_root(f.body).any(|a| a == b));
        for (slot, b) in dynamics.layout().slots.iter().zip(&model.bodies) {
            if slot.kind != JointType::Revolute {
                continue;
            }
            let effort = b.joint.effort.unwrap_or(0.0);
            if effort > 0.0 {
                let world_joint = world.robots[robot].tree[slot.body]
                    .world_joint
                    .ok_or_else(|| SteppingError::Invalid(format!("joint '{}' not in the world", slot.name)))?;
                let pitch = Pitch::of(model, &upright, slot.body, actuated.len());
                pitches.push(pitch);
                if slot.name.starts_with("lumbar") {
                    lumbar.push(actuated.len());
                } else if !on_a_leg(slot.body) {
                    let root = upright.poses()[0];
                    let lateral = (root.inverse() * Point3::from(upright.poses()[slot.body].translation.vector)).y;
                    let side = if lateral >= 0.0 { Side::Left } else { Side::Right };
                    let below_a_swing = model.chain_to_root(slot.body).skip(1).any(|b| swinging.contains(&b));
                    let swings = lateral.abs() > MIDLINE && pitch.forward.abs() > 0.9 && !below_a_swing;
                    if swings {
                        swinging.push(slot.body);
                    }
                    arms.push(Arm { pitch, side, swings });
                }
                actuated.push(Actuated { name: slot.name.clone(), world_joint, q_index: slot.q_offset, v_index: slot.v_offset, effort });
            }
        }
        let mut h = Humanoid { model: model.clone(), dynamics, robot, feet, torso, actuated, lumbar, arms, hip_pitch: [None, None] };
        // A leg's joints run from the root down: its hip pitch is the first about a lateral axis.
        h.hip_pitch = [0, 1].map(|foot| h.leg_joints(foot).into_iter().map(|j| pitches[j]).find(|p| p.forward.abs() > 0.9));
        Ok(h)
    }

    /// The actuated joints on the chain from a foot's hindfoot to the root (indices into
    /// `actuated`): that leg's joints, whatever their names.
    pub fn leg_joints(&self, foot: usize) -> Vec<usize> {
        let slots = &self.dynamics.layout().slots;
        let chain: Vec<usize> = self.model.chain_to_root(self.feet[foot].body).collect();
        self.actuated
            .iter()
            .enumerate()
            .filter(|(_, a)| chain.iter().any(|&b| slots[b].nv > 0 && slots[b].v_offset == a.v_index))
            .map(|(k, _)| k)
            .collect()
    }

    /// An impulse (N s, world frame) at the COM of the upper body (the torso and what it
    /// carries: head, arms), delivered to the torso as a force held over the coming step
    /// (`impulse / dt`): a push. With the arms welded this is the torso's own COM; with
    /// swinging arms the push stays where it was rather than moving up to the torso's.
    /// Call before the world steps.
    pub fn apply_impulse(&self, world: &mut World, impulse: &Vector3<f64>) -> Result<()> {
        if !impulse.iter().all(|x| x.is_finite()) {
            return Err(SteppingError::Invalid(format!("push impulse {impulse:?} is not finite")));
        }
        let f = push::push_force(impulse, world.dt());
        let bodies = &world.robots[self.robot].bodies;
        let missing = || SteppingError::Invalid("torso body missing from the world".into());
        let (mut mass, mut moment) = (0.0, Vector3::<f64>::zeros());
        for (i, handle) in bodies.iter().enumerate() {
            let carried = self.model.chain_to_root(i).any(|b| b == self.torso);
            if let (true, Some(rb)) = (carried, world.physics.bodies.get(*handle)) {
                let c = rb.center_of_mass();
                let m = f64::from(rb.mass());
                mass += m;
                moment += Vector3::new(f64::from(c.x), f64::from(c.y), f64::from(c.z)) * m;
            }
        }
        let point = Point3::from(moment / mass.max(1e-12));
        let rb = world.physics.bodies.get_mut(bodies[self.torso]).ok_or_else(missing)?;
        rb.add_force_at_point(crate::sim::dim3::lift::to_vector(&f), crate::sim::dim3::lift::to_point(&point), true);
        Ok(())
    }

    /// `(q, v)` of the humanoid in the dynamics layout, read from the world.
    pub fn state(&self, world: &World) -> Result<(DVector<f64>, DVector<f64>)> {
        Ok(world.robot_state(self.robot)?)
    }

    /// Total normal force (N) on a foot's pads in the last step.
    pub fn foot_load(&self, world: &World, foot: usize) -> f64 {
        let forces = world.pad_forces();
        self.feet[foot].pads.iter().filter_map(|p| forces.get(p.world_pad)).map(|f| f.normal_force.z).sum()
    }

    /// World centres of a foot's pads in the kinematic state `k` (of `self.dynamics`).
    pub fn pad_centers(&self, k: &Kinematics, foot: usize) -> Vec<Point3<f64>> {
        let poses = k.poses();
        self.feet[foot].pads.iter().map(|p| poses[p.body] * p.center).collect()
    }

    /// Total mass (kg).
    pub fn mass(&self) -> f64 {
        self.dynamics.total_mass()
    }

    /// Sum of every pad force of this humanoid in the last step (world, N).
    pub fn total_pad_force(&self, world: &World) -> Vector3<f64> {
        let forces = world.pad_forces();
        self.feet.iter().flat_map(|f| f.pads.iter()).filter_map(|p| forces.get(p.world_pad)).map(|f| f.force()).sum()
    }
}

/// A 1 kHz world with a half-space ground at z = 0 and `model` standing on it.
pub fn standing_world(model: &Model) -> Result<(World, Humanoid)> {
    let mut world = World::new(DEFAULT_DT)?;
    world.add_ground(GroundKind::HalfSpace);
    let h = Humanoid::spawn(&mut world, model, standing_joints())?;
    Ok((world, h))
}

/// Loads a URDF (default `urdf/humanoid3d.urdf` of this crate).
pub fn load_humanoid(path: Option<&std::path::Path>) -> Result<Model> {
    let default = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("urdf/humanoid3d.urdf");
    let path = path.map(|p| p.to_path_buf()).unwrap_or(default);
    Ok(crate::model::load_file(&path, &crate::model::LoadOptions::default())?)
}
