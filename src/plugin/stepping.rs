//! A balancing, stepping humanoid inside a user's Bevy app (push recovery, thesis Sec. 7.4).
//!
//! [`HumanoidPlugin`] adds three systems to the [`GaitSet`] chain in `FixedUpdate`:
//! * `Control`: every [`Push`] message written so far is collected for this fixed step;
//! * `Step`: one call of [`Stepper::step`] (sense, stance or swing control, the push,
//!   contact, springs and the Rapier step — the stepping layer keeps them together);
//! * `WriteBack`: a [`StepTelemetry`] message (3DFPE, capture point, support polygon,
//!   Eqs. 7.43–7.51, and any new touchdown) and the `Transform`s of [`SimBody`] entities
//!   named after humanoid bodies.
//!
//! User code writes `Push` from any system that runs before `GaitSet::Control` (in
//! `Update`, or in `FixedUpdate` ordered before the set) and reads `StepTelemetry` after
//! `GaitSet::WriteBack`. The systems only call the [`crate::stepping`] API.

use bevy::prelude::*;
use nalgebra::Vector3;

use super::{GaitPlugin, GaitSet, SimBody, to_transform};
use crate::model::Model;
use crate::sim::dim3::World;
use crate::stepping::{self, BalanceTelemetry, Humanoid, Side, StepEvent, Stepper, SteppingError};

/// The humanoid, its world and its controller, stepped by [`HumanoidPlugin`].
///
/// One resource rather than a [`super::Simulation`]: the stepper needs the concrete
/// spatial [`World`] (multibody state, foot wrenches, `World::step`) together with the
/// humanoid's indices, and it runs the contact pass itself, so `GaitPlugin`'s own
/// `Contact`/`Step` systems (which act on a `Simulation` only) must not touch this world.
/// An app may hold both: they are independent worlds.
#[derive(Resource)]
pub struct HumanoidSim {
    pub world: World,
    pub humanoid: Humanoid,
    pub stepper: Stepper,
    /// Steps allowed after each push. The stepper's `max_steps` counts over its whole
    /// life; each push sets it to the steps taken so far plus this (0: never step).
    pub steps_per_push: usize,
    /// Set when a step failed (blow-up, bad push, controller error); stepping stops there.
    pub error: Option<SteppingError>,
    /// Impulse collected in `Control` for this fixed step.
    pending: Option<Vector3<f64>>,
    /// What `Step` produced, for `WriteBack`.
    last: Option<StepOutput>,
    /// Step events already sent in a [`StepTelemetry`].
    reported: usize,
}

struct StepOutput {
    telemetry: BalanceTelemetry,
    push: Option<Vector3<f64>>,
    torque_ratio: f64,
    applied_ratio: f64,
}

impl HumanoidSim {
    /// `model` standing on a half-space at 1 kHz ([`stepping::standing_world`]).
    pub fn new(model: &Model) -> stepping::Result<HumanoidSim> {
        let (world, humanoid) = stepping::standing_world(model)?;
        let (q, _) = humanoid.state(&world)?;
        let stepper = Stepper::new(&humanoid, &q)?;
        Ok(HumanoidSim::from_parts(world, humanoid, stepper))
    }

    /// The crate's `urdf/humanoid3d.urdf`, standing.
    pub fn humanoid3d() -> stepping::Result<HumanoidSim> {
        HumanoidSim::new(&stepping::load_humanoid(None)?)
    }

    /// A world, humanoid and stepper built by the caller (e.g. with other gains).
    pub fn from_parts(world: World, humanoid: Humanoid, stepper: Stepper) -> HumanoidSim {
        let steps_per_push = stepper.params.max_steps;
        HumanoidSim { world, humanoid, stepper, steps_per_push, error: None, pending: None, last: None, reported: 0 }
    }
}

/// A push at the torso COM (impulse in N s, world frame), delivered over the next fixed
/// step. Several pushes in one step add up.
#[derive(Message, Debug, Clone, Copy, PartialEq)]
pub struct Push {
    pub impulse: Vector3<f64>,
}

impl Push {
    /// `ns` N s horizontally at `direction_deg` from forward (+x), counter-clockwise seen
    /// from above (90° pushes to the left, +y).
    pub fn horizontal(ns: f64, direction_deg: f64) -> Push {
        Push { impulse: stepping::push::horizontal_impulse(ns, direction_deg) }
    }
}

/// The humanoid after one fixed step.
#[derive(Message, Debug, Clone)]
pub struct StepTelemetry {
    /// Balance telemetry of the state the controller acted on (start of the step,
    /// `telemetry.time`): 3DFPE, capture point, support polygon, stepping condition.
    pub telemetry: BalanceTelemetry,
    /// The impulse applied in this step, if any.
    pub push: Option<Vector3<f64>>,
    /// Steps that touched down in this step (usually none).
    pub new_steps: Vec<StepEvent>,
    /// The foot swinging after this step.
    pub swinging: Option<Side>,
    /// Largest |commanded| and |applied| torque over effort limit.
    pub torque_ratio: f64,
    pub applied_ratio: f64,
}

/// Push recovery systems for a [`HumanoidSim`] resource; adds [`GaitPlugin`] (default
/// rate) unless it is already added, so add a custom `GaitPlugin` before this one.
pub struct HumanoidPlugin;

impl Plugin for HumanoidPlugin {
    fn build(&self, app: &mut App) {
        if !app.is_plugin_added::<GaitPlugin>() {
            app.add_plugins(GaitPlugin::default());
        }
        app.add_message::<Push>().add_message::<StepTelemetry>().add_systems(
            FixedUpdate,
            (collect_pushes.in_set(GaitSet::Control), step_humanoid.in_set(GaitSet::Step), write_back_humanoid.in_set(GaitSet::WriteBack))
                .run_if(resource_exists::<HumanoidSim>),
        );
    }
}

fn stop(sim: &mut HumanoidSim, e: SteppingError) {
    eprintln!("gaitlab: humanoid stopped at t = {:.3} s: {e}", sim.world.time());
    sim.error = Some(e);
    sim.pending = None;
    sim.last = None;
}

fn collect_pushes(mut sim: ResMut<HumanoidSim>, mut pushes: MessageReader<Push>) {
    let mut total: Option<Vector3<f64>> = None;
    for p in pushes.read() {
        *total.get_or_insert_with(Vector3::zeros) += p.impulse;
    }
    let Some(impulse) = total else { return };
    if sim.error.is_some() {
        return;
    }
    if !impulse.iter().all(|x| x.is_finite()) {
        let e = SteppingError::Invalid(format!("Push message: impulse {:?} N s is not finite", impulse.as_slice()));
        stop(&mut sim, e);
        return;
    }
    sim.stepper.params.max_steps = sim.stepper.steps.len().saturating_add(sim.steps_per_push);
    sim.pending = Some(impulse);
}

fn step_humanoid(mut sim: ResMut<HumanoidSim>) {
    if sim.error.is_some() {
        return;
    }
    let push = sim.pending.take();
    let HumanoidSim { world, humanoid, stepper, .. } = &mut *sim;
    let stepped = match &push {
        Some(impulse) => humanoid.apply_impulse(world, impulse),
        None => Ok(()),
    }
    .and_then(|()| stepper.step(world, humanoid));
    match stepped {
        Ok((telemetry, torque_ratio, applied_ratio)) => {
            sim.last = Some(StepOutput { telemetry, push, torque_ratio, applied_ratio });
        }
        Err(e) => stop(&mut sim, e),
    }
}

fn write_back_humanoid(mut sim: ResMut<HumanoidSim>, mut bodies: Query<(&SimBody, &mut Transform)>, mut out: MessageWriter<StepTelemetry>) {
    let Some(o) = sim.last.take() else { return };
    let new_steps = sim.stepper.steps[sim.reported..].to_vec();
    sim.reported = sim.stepper.steps.len();
    let h = &sim.humanoid;
    for (body, mut transform) in &mut bodies {
        if let Some(i) = h.model.body_index(&body.0)
            && let Ok(pose) = sim.world.robot_body_pose(h.robot, i)
        {
            *transform = to_transform(&pose);
        }
    }
    out.write(StepTelemetry {
        telemetry: o.telemetry,
        push: o.push,
        new_steps,
        swinging: sim.stepper.swinging().map(|f| h.feet[f].side),
        torque_ratio: o.torque_ratio,
        applied_ratio: o.applied_ratio,
    });
}
