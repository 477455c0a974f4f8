//! Characters as entities: what a game spawns, commands and reads.
//!
//! Spawn an entity with a [`Character`] and a `Transform` (where it stands: the
//! translation, and for a limp body the whole pose). At the next frame the plugin builds
//! it in the engine and gives it a [`CharacterEngine`] (the engine-side state: the
//! humanoid and its stepper, or the planar walker and its world), one child entity per
//! body ([`CharacterLink`], [`LinkShapes`], a `Transform` relative to the character), and
//! a [`CharacterTelemetry`] updated every engine step. The character's own `Transform`
//! then follows its root body.
//!
//! Commands: [`Push`] and [`WalkCommand`] messages name their character; a
//! [`JointDrives`] component applies torques or PD targets every step (on top of the
//! controller, if any). A controller that fails stops its character only: a
//! [`CharacterError`] component, a [`CharacterStopped`] message, an `error!` record. A
//! command that cannot be taken leaves a [`CommandRefused`] and a `warn!` record.

use std::collections::BTreeMap;
use std::sync::Arc;

use bevy::prelude::*;
use nalgebra::{Isometry3, Vector3};

use crate::contact::PadForce;
use crate::control::gait::GaitSpec;
use crate::control::walk::{WalkOptions, WalkSample, Walker};
use crate::dynamics::Dynamics;
use crate::model::{Model, Shape};
use crate::sim::dim2;
use crate::stepping::walk::{Footstep, WalkPhase, Walker3d};
use crate::stepping::{BalanceTelemetry, Humanoid, Side, StepEvent, Stepper};

/// What moves a character.
#[derive(Clone, Debug)]
pub enum Controller {
    /// No control: the body falls as a rag doll (joint damping from the URDF).
    Limp,
    /// Quiet standing on the stance controller; it never steps.
    Stand,
    /// Standing that steps to recover from pushes (Sec. 7.4): at most `steps_per_push`
    /// steps after each push (before the first, the stepper's own budget). The spawn
    /// `Transform` places it by its translation; its heading is the engine's +x.
    PushRecovery { steps_per_push: usize },
    /// The planar torso-tracking walker (Ch. 5.5) on its own sagittal plane, placed in the
    /// scene by the character's `Transform`. Its model is `options.urdf`.
    PlanarWalk(Box<WalkOptions>),
    /// A humanoid that walks where its [`WalkVelocity`] component says (issue 20: steps
    /// placed by the capture point, `stepping::walk`); it stands until the component asks
    /// it to move, and stops when the component goes back to zero. Placed like
    /// `PushRecovery`, heading along the engine's +x.
    Walk,
}

/// A character to spawn: its model and its controller. Needs a `Transform`.
#[derive(Component, Clone, Debug)]
#[require(Transform)]
pub struct Character {
    pub model: Arc<Model>,
    pub controller: Controller,
}

impl Character {
    pub fn new(model: Model, controller: Controller) -> Character {
        Character { model: Arc::new(model), controller }
    }

    /// The planar walker of `options` (its model is `options.urdf`).
    pub fn planar_walker(options: WalkOptions) -> Result<Character, crate::model::ModelError> {
        let model = crate::model::load_file(&options.urdf, &crate::model::LoadOptions::default())?;
        Ok(Character::new(model, Controller::PlanarWalk(Box::new(options))))
    }

    /// `urdf/humanoid3d.urdf` under `controller`.
    pub fn humanoid3d(controller: Controller) -> crate::stepping::Result<Character> {
        Ok(Character::new(crate::stepping::load_humanoid(None)?, controller))
    }
}

/// What a walking character ([`Controller::Walk`]) is asked to do; game code writes it
/// whenever it likes (speed along the heading, turning rate, sideways speed; engine axes,
/// z up, so a positive turn is to the left seen from above). Zero stops it.
#[derive(Component, Clone, Copy, Debug, Default, PartialEq)]
pub struct WalkVelocity(pub crate::stepping::walk::WalkCommand);

/// The engine-side state of a spawned character.
pub enum CharacterEngine {
    /// A multibody in the shared world, its joints by name, its pads by world index.
    Limp { robot: usize, dynamics: Box<Dynamics>, joints: BTreeMap<String, usize>, pads: Vec<usize> },
    /// A humanoid in the shared world under the stepping controller.
    Humanoid {
        humanoid: Box<Humanoid>,
        stepper: Box<Stepper>,
        /// Steps allowed after each push (0: stand).
        steps_per_push: usize,
        joints: BTreeMap<String, usize>,
    },
    /// A humanoid in the shared world under the 3D walker, and the command it walks on.
    Walking { humanoid: Box<Humanoid>, walker: Box<Walker3d>, command: crate::stepping::walk::WalkCommand, joints: BTreeMap<String, usize> },
    /// The planar walker and its own world, placed in the scene by `placement`.
    Planar {
        world: Box<dim2::World>,
        walker: Box<Walker>,
        dynamics: Box<Dynamics>,
        placement: Isometry3<f64>,
        joints: BTreeMap<String, usize>,
    },
}

impl Component for CharacterEngine {
    const STORAGE_TYPE: bevy::ecs::component::StorageType = bevy::ecs::component::StorageType::Table;
    type Mutability = bevy::ecs::component::Mutable;
}

impl CharacterEngine {
    /// The joint of this character called `name`, as an index into its world's joints.
    pub fn joint(&self, name: &str) -> Option<usize> {
        match self {
            CharacterEngine::Limp { joints, .. }
            | CharacterEngine::Humanoid { joints, .. }
            | CharacterEngine::Walking { joints, .. }
            | CharacterEngine::Planar { joints, .. } => joints.get(name).copied(),
        }
    }
}

/// One child entity per body of a character.
#[derive(Component, Debug, Clone, PartialEq, Eq)]
pub struct CharacterLink {
    pub character: Entity,
    /// Index of the body in the character's model.
    pub body: usize,
    pub name: String,
}

/// A body's geometry from its URDF (its `<visual>`s, else its `<collision>`s), in the
/// body's engine frame (place it with [`super::axes::shape_transform`]): what a renderer
/// draws (`plugin::render` does, with the `render` feature).
#[derive(Component, Debug, Clone, PartialEq)]
pub struct LinkShapes(pub Vec<Shape>);

/// The last two engine poses of a body, for interpolation (engine frame, world).
#[derive(Component, Debug, Clone, Copy, PartialEq)]
pub(crate) struct LinkPoses {
    pub previous: Isometry3<f64>,
    pub current: Isometry3<f64>,
}

/// What drives one joint every step, on top of the character's controller.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum JointDrive {
    /// A torque (N m) or force (N), saturated at the URDF effort.
    Torque(f64),
    /// An implicit PD servo to `position` moving at `velocity` (stiffness N m/rad, damping
    /// N m s/rad), solved with the step.
    Target { position: f64, velocity: f64, stiffness: f64, damping: f64 },
}

/// Joint drives of a character by joint name, applied every engine step until changed.
#[derive(Component, Clone, Debug, Default, PartialEq)]
pub struct JointDrives(pub BTreeMap<String, JointDrive>);

/// A push on a character: an impulse (N s, Bevy axes) at its torso (a limp body: its root)
/// over the next engine step. A humanoid that recovers by stepping may take its
/// `steps_per_push` steps from here.
#[derive(Message, Debug, Clone, Copy, PartialEq)]
pub struct Push {
    pub character: Entity,
    pub impulse: Vec3,
}

/// Tells a planar walker to walk on `gait`, changing to it over `steps` steps.
#[derive(Message, Debug, Clone, Copy, PartialEq)]
pub struct WalkCommand {
    pub character: Entity,
    pub gait: GaitSpec,
    pub steps: usize,
}

/// A character's controller failed: it stopped there.
#[derive(Message, Debug, Clone, PartialEq)]
pub struct CharacterStopped {
    pub character: Entity,
    pub message: String,
}

/// Why a character stopped.
#[derive(Component, Debug, Clone, PartialEq)]
pub struct CharacterError {
    pub message: String,
}

/// Why the character's last command was refused (it goes on as before); removed when a
/// command is taken.
#[derive(Component, Debug, Clone, PartialEq)]
pub struct CommandRefused {
    pub message: String,
}

/// One pad of a character after an engine step.
#[derive(Clone, Debug, PartialEq)]
pub struct PadReading {
    pub name: String,
    /// Force on the foot (N) and where it acts, Bevy axes.
    pub force: Vec3,
    pub point: Vec3,
    /// Compression (m).
    pub depth: f64,
}

/// A character after its last engine step; positions and forces in Bevy axes.
#[derive(Component, Clone, Debug, Default, PartialEq)]
pub struct CharacterTelemetry {
    pub time: f64,
    pub com: Vec3,
    pub com_velocity: Vec3,
    /// Sum of the pads' forces (N).
    pub ground_force: Vec3,
    pub pads: Vec<PadReading>,
    /// 3DFPE (Eq. 7.49) and capture point (Eq. 7.50) on the ground; the support polygon.
    /// A walking character's FPE is refreshed every 10 ms (it costs a tenth of its step).
    pub fpe: Option<Vec3>,
    pub capture_point: Option<Vec3>,
    pub support_polygon: Vec<Vec3>,
    /// What the controller is doing ("standing", "swing left", a walker's phase, "limp").
    pub phase: String,
}

/// A stepping humanoid after one engine step (engine axes, as the stepping API gives it).
#[derive(Message, Debug, Clone)]
pub struct StepTelemetry {
    pub character: Entity,
    pub telemetry: BalanceTelemetry,
    /// The impulse (N s, engine axes) applied in this step, if any.
    pub push: Option<Vector3<f64>>,
    /// Steps that touched down in this step.
    pub new_steps: Vec<StepEvent>,
    pub swinging: Option<Side>,
    /// Largest |commanded| and |applied| torque over effort limit.
    pub torque_ratio: f64,
    pub applied_ratio: f64,
}

/// A planar walker after one engine step.
#[derive(Message, Debug, Clone, PartialEq)]
pub struct WalkTelemetry {
    pub character: Entity,
    pub sample: WalkSample,
}

/// A walking humanoid ([`Controller::Walk`]) after one engine step (engine axes).
#[derive(Message, Debug, Clone)]
pub struct Walk3dTelemetry {
    pub character: Entity,
    /// The gait phase, with the swing's target while a foot swings.
    pub phase: WalkPhase,
    /// Capture point, COP, COM of the step.
    pub telemetry: crate::stepping::walk::WalkTelemetry,
    /// The heading walked toward (rad, about z from +x).
    pub heading: f64,
    /// Footsteps that touched down in this step.
    pub new_footsteps: Vec<Footstep>,
}

/// A pad's force in the character's telemetry.
pub(crate) fn pad_reading(name: &str, f: &PadForce, placement: &Isometry3<f64>) -> PadReading {
    PadReading {
        name: name.to_string(),
        force: super::axes::vec_to_bevy(&(placement.rotation * f.force())),
        point: super::axes::point_to_bevy(&(placement * f.point)),
        depth: f.depth,
    }
}
