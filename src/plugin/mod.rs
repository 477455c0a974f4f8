//! `GaitPlugin`: a gaitlab world stepped inside a user's Bevy app.
//!
//! The plugin owns the engine world as the [`Simulation`] resource and steps it
//! in `FixedUpdate` (1 kHz by default) through ordered [`GaitSet`]s:
//! `Sense → Control → Contact → Step → WriteBack`. Controllers of later stages
//! add their systems to `Sense` and `Control`; the plugin fills `Contact`
//! (pad forces, joint springs), `Step` (the Rapier step) and `WriteBack`
//! (`Transform`s of [`SimBody`] entities, [`PadTelemetry`] messages).
//! It adds no `MinimalPlugins`/`DefaultPlugins`: the app brings its own time.
//! [`stepping`] hosts a balancing, stepping humanoid ([`HumanoidPlugin`]).

pub mod stepping;
pub mod walk;

pub use stepping::{HumanoidPlugin, HumanoidSim, Push, StepTelemetry};
pub use walk::{ChangeGait, WalkTelemetry, WalkerPlugin, WalkerSim};

use bevy::prelude::*;

use crate::contact::PadForce;
use crate::sim::{SimError, SimWorld};

/// The stages of one fixed step, in order.
#[derive(SystemSet, Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum GaitSet {
    /// Read the multibody state into plain data.
    Sense,
    /// Controllers apply joint torques.
    Control,
    /// Pad contact forces and passive joint forces.
    Contact,
    /// The Rapier step.
    Step,
    /// Transforms and telemetry out to the ECS.
    WriteBack,
}

/// The engine world (planar or spatial) the plugin steps.
#[derive(Resource)]
pub struct Simulation {
    pub world: Box<dyn SimWorld>,
    /// Set when a step failed (blow-up); stepping stops there.
    pub error: Option<SimError>,
}

impl Simulation {
    pub fn new(world: impl SimWorld + 'static) -> Simulation {
        Simulation { world: Box::new(world), error: None }
    }
}

/// Marks an entity whose `Transform` follows the engine body of this name.
#[derive(Component, Debug, Clone, PartialEq, Eq)]
pub struct SimBody(pub String);

/// Every pad's telemetry after one fixed step.
#[derive(Message, Debug, Clone, PartialEq)]
pub struct PadTelemetry {
    pub time: f64,
    pub names: Vec<String>,
    pub pads: Vec<PadForce>,
}

/// Adds the fixed-step schedule of a gaitlab world. Insert a [`Simulation`]
/// resource to give it a world to step.
pub struct GaitPlugin {
    /// Fixed-step rate (Hz); the engine world's `dt` should match it.
    pub hz: f64,
}

impl Default for GaitPlugin {
    fn default() -> Self {
        GaitPlugin { hz: 1.0 / crate::sim::DEFAULT_DT }
    }
}

impl Plugin for GaitPlugin {
    fn build(&self, app: &mut App) {
        app.insert_resource(Time::<Fixed>::from_hz(self.hz))
            .add_message::<PadTelemetry>()
            .configure_sets(FixedUpdate, (GaitSet::Sense, GaitSet::Control, GaitSet::Contact, GaitSet::Step, GaitSet::WriteBack).chain())
            .add_systems(
                FixedUpdate,
                (apply_passive_forces.in_set(GaitSet::Contact), advance.in_set(GaitSet::Step), write_back.in_set(GaitSet::WriteBack))
                    .run_if(resource_exists::<Simulation>),
            );
    }
}

fn running(sim: &Simulation) -> bool {
    sim.error.is_none()
}

fn apply_passive_forces(mut sim: ResMut<Simulation>) {
    if running(&sim) {
        sim.world.apply_passive_forces();
    }
}

fn advance(mut sim: ResMut<Simulation>) {
    if running(&sim)
        && let Err(e) = sim.world.advance()
    {
        eprintln!("gaitlab: simulation stopped: {e}");
        sim.error = Some(e);
    }
}

/// Converts an engine pose (lifted 3D, z up) into a Bevy `Transform`.
pub fn to_transform(pose: &nalgebra::Isometry3<f64>) -> Transform {
    let t = pose.translation.vector;
    let q = pose.rotation.quaternion();
    Transform::from_xyz(t.x as f32, t.y as f32, t.z as f32).with_rotation(Quat::from_xyzw(q.i as f32, q.j as f32, q.k as f32, q.w as f32))
}

/// One snapshot per step feeds both the link `Transform`s and the telemetry.
fn write_back(sim: Res<Simulation>, mut bodies: Query<(&SimBody, &mut Transform)>, mut out: MessageWriter<PadTelemetry>) {
    let s = sim.world.snapshot();
    for (body, mut transform) in &mut bodies {
        if let Some(state) = s.bodies.iter().find(|b| b.name == body.0) {
            *transform = to_transform(&state.pose);
        }
    }
    out.write(PadTelemetry { time: s.time, names: s.pad_names, pads: s.pad_forces });
}
