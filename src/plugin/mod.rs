//! `GaitPlugin`: gaitlab characters inside a user's Bevy app, on the plugin's own clock.
//!
//! The clock: each frame, in `PostUpdate` before transform propagation, the plugin adds
//! the frame's virtual time (`Time<Virtual>`, so pausing or slowing the game's time
//! pauses or slows the characters) to an accumulator and runs its [`GaitStep`] schedule
//! once per engine step that fits (1 kHz by default, at most
//! `max_steps_per_update` a frame; the rest is dropped, so a slow frame does not
//! snowball). It never touches the host's `Time<Fixed>` or `FixedUpdate`. Rendered
//! `Transform`s are interpolated between the last two engine steps by the time left in
//! the accumulator.
//!
//! One engine step is [`GaitStep`], its sets chained: `Command` (messages to the
//! characters: [`Push`], [`WalkCommand`]; a walking humanoid reads its [`WalkVelocity`]
//! component in `Control`), `Control` (each character's controller, then
//! its [`JointDrives`]; user systems that apply their own control go here), `Step` (the
//! shared 3D world's contact, springs and Rapier step; planar walkers' own worlds), and
//! `WriteBack` (poses, [`CharacterTelemetry`], [`StepTelemetry`] / [`WalkTelemetry`] /
//! [`Walk3dTelemetry`]).
//!
//! Characters are entities ([`character`]): an entity with a [`Character`] (a model and a
//! [`Controller`]) and a `Transform` is spawned into the engine at the next frame; it
//! gets one child entity per body with a [`CharacterLink`] and [`LinkShapes`] (the URDF's
//! geometry as plain data, for any renderer; with the `render` feature, `render` draws
//! it and the telemetry), and its own `Transform` follows the root
//! body. 3D characters share one engine world, [`GaitWorld`] (they touch each other);
//! the planar walker keeps its own plane. Axes: engine z-up is converted to Bevy y-up at
//! this edge, both ways ([`axes`]).
//!
//! Failures never print: a character that stops gets a [`CharacterError`] component, a
//! [`CharacterStopped`] message and an `error!` log record (Bevy's `LogPlugin` shows it).

pub mod axes;
pub mod character;
#[cfg(feature = "render")]
pub mod render;
mod systems;

pub use axes::{from_bevy, to_bevy, vec_from_bevy, vec_to_bevy};
pub use character::{
    Character, CharacterEngine, CharacterError, CharacterLink, CharacterStopped, CharacterTelemetry, CommandRefused, Controller,
    JointDrive, JointDrives, LinkShapes, PadReading, Push, StepTelemetry, Walk3dTelemetry, WalkCommand, WalkTelemetry, WalkVelocity,
};

use std::time::Duration;

use bevy::app::PostUpdate;
use bevy::ecs::schedule::ScheduleLabel;
use bevy::prelude::*;

use crate::contact::PadForce;
use crate::sim::dim3;
use crate::sim::{GroundKind, SimError};

/// One engine step: the schedule the plugin runs as often as its clock says.
#[derive(ScheduleLabel, Debug, Clone, PartialEq, Eq, Hash)]
pub struct GaitStep;

/// The stages of one engine step, in order.
#[derive(SystemSet, Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum GaitSet {
    /// Messages to characters are taken.
    Command,
    /// Controllers and joint drives apply their torques.
    Control,
    /// The engine steps.
    Step,
    /// Poses and telemetry out to the ECS.
    WriteBack,
}

/// The plugin's clock.
#[derive(Resource, Debug, Clone)]
pub struct GaitClock {
    /// One engine step.
    pub step: Duration,
    /// At most this many engine steps a frame.
    pub max_steps_per_update: u32,
    /// Engine steps the last frame ran, and the time it dropped (over the maximum).
    pub steps_last_update: u32,
    pub dropped: Duration,
    accumulated: Duration,
}

impl GaitClock {
    /// Adds a frame's time; the engine steps due now.
    fn advance(&mut self, delta: Duration) -> u32 {
        self.accumulated += delta;
        let due = self.accumulated.as_nanos() / self.step.as_nanos().max(1);
        let run = due.min(self.max_steps_per_update as u128) as u32;
        // Steps over the maximum are dropped, so that a slow frame does not snowball.
        let dropped = self.step * (due - run as u128) as u32;
        self.accumulated -= self.step * run + dropped;
        self.dropped += dropped;
        self.steps_last_update = run;
        run
    }

    /// How far past the last engine step the frame is, in steps (0–1).
    pub fn overstep(&self) -> f32 {
        (self.accumulated.as_secs_f64() / self.step.as_secs_f64()).clamp(0.0, 1.0) as f32
    }
}

/// The engine world the 3D characters share, with the ground.
#[derive(Resource)]
pub struct GaitWorld {
    pub world: dim3::World,
    /// Set when a step failed (a blow-up); the world stops there.
    pub error: Option<SimError>,
}

impl GaitWorld {
    /// A world of step `dt` (s) on a half-space ground.
    pub fn new(dt: f64) -> Result<GaitWorld, SimError> {
        let mut world = dim3::World::new(dt)?;
        world.add_ground(GroundKind::HalfSpace);
        Ok(GaitWorld { world, error: None })
    }

    /// A world built by the caller (another ground, a scene of its own).
    pub fn from_world(world: dim3::World) -> GaitWorld {
        GaitWorld { world, error: None }
    }
}

/// Every pad's forces in the shared world after one engine step.
#[derive(Message, Debug, Clone, PartialEq)]
pub struct PadTelemetry {
    pub time: f64,
    pub names: Vec<String>,
    pub pads: Vec<PadForce>,
}

/// The engine clock and schedule; a [`GaitWorld`] on a half-space ground unless the app
/// inserts its own first.
pub struct GaitPlugin {
    /// Engine steps per second of virtual time.
    pub rate_hz: f64,
    /// At most this many engine steps a frame.
    pub max_steps_per_update: u32,
}

impl Default for GaitPlugin {
    fn default() -> Self {
        GaitPlugin { rate_hz: 1.0 / crate::sim::DEFAULT_DT, max_steps_per_update: 250 }
    }
}

impl Plugin for GaitPlugin {
    fn build(&self, app: &mut App) {
        let rate = if self.rate_hz.is_finite() && self.rate_hz > 0.0 { self.rate_hz } else { 1.0 / crate::sim::DEFAULT_DT };
        let step = Duration::from_secs_f64(1.0 / rate);
        app.insert_resource(GaitClock {
            step,
            max_steps_per_update: self.max_steps_per_update.max(1),
            steps_last_update: 0,
            dropped: Duration::ZERO,
            accumulated: Duration::ZERO,
        });
        if !app.world().contains_resource::<GaitWorld>() {
            match GaitWorld::new(step.as_secs_f64()) {
                Ok(w) => {
                    app.insert_resource(w);
                }
                Err(e) => tracing::error!("gaitlab: no engine world: {e}"),
            }
        }
        app.init_schedule(GaitStep)
            .add_message::<PadTelemetry>()
            .add_message::<Push>()
            .add_message::<WalkCommand>()
            .add_message::<StepTelemetry>()
            .add_message::<WalkTelemetry>()
            .add_message::<Walk3dTelemetry>()
            .add_message::<CharacterStopped>()
            .configure_sets(GaitStep, (GaitSet::Command, GaitSet::Control, GaitSet::Step, GaitSet::WriteBack).chain())
            .add_systems(
                GaitStep,
                (
                    systems::take_commands.in_set(GaitSet::Command),
                    (systems::control_characters, systems::apply_joint_drives).chain().in_set(GaitSet::Control),
                    systems::step_worlds.in_set(GaitSet::Step),
                    systems::write_back.in_set(GaitSet::WriteBack),
                ),
            )
            .add_systems(
                PostUpdate,
                (systems::spawn_characters, systems::run_engine, systems::interpolate)
                    .chain()
                    .before(bevy::transform::TransformSystems::Propagate),
            );
    }
}
