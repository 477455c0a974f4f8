//! The planar walker inside a user's Bevy app (torso-tracking control, thesis Ch. 5.5).
//!
//! [`WalkerPlugin`] adds two systems to the [`GaitSet`] chain in `FixedUpdate`:
//! * `Step`: one [`Walker::control`] (contact and spring passes, sensing, phase machine,
//!   control model solve, joint torques) and the world's advance;
//! * `WriteBack`: a [`WalkTelemetry`] message (the step's [`WalkSample`]) and the
//!   `Transform`s of [`SimBody`] entities named after the model's bodies.
//!
//! The systems only call the [`crate::control::walk`] API, so a plain loop over
//! `Walker::control` and `World::advance` computes the same steps.

use bevy::prelude::*;

use super::{GaitPlugin, GaitSet, SimBody, to_transform};
use crate::control::ControlError;
use crate::control::walk::{WalkOptions, WalkSample, WalkSummary, Walker};
use crate::sim::dim2::World;

/// The walker and the planar world it drives, stepped by [`WalkerPlugin`]; independent of
/// `GaitPlugin`'s own `Simulation`.
#[derive(Resource)]
pub struct WalkerSim {
    pub world: World,
    pub walker: Walker,
    /// Set when a step failed (blow-up or controller error); stepping stops there.
    pub error: Option<ControlError>,
    last: Option<WalkSample>,
}

impl WalkerSim {
    /// The model of `o.urdf` standing in a new world, controlled for `o.scenario`.
    pub fn new(o: &WalkOptions) -> crate::control::Result<WalkerSim> {
        let (walker, world) = Walker::new(o)?;
        Ok(WalkerSim { world, walker, error: None, last: None })
    }

    /// The run's summary so far (`realtime_factor` is not measured here).
    pub fn summary(&self) -> WalkSummary {
        self.walker.summary()
    }
}

/// The walker after one fixed step.
#[derive(Message, Debug, Clone, PartialEq)]
pub struct WalkTelemetry(pub WalkSample);

/// Walking systems for a [`WalkerSim`] resource; adds [`GaitPlugin`] (default rate) unless
/// it is already added.
pub struct WalkerPlugin;

impl Plugin for WalkerPlugin {
    fn build(&self, app: &mut App) {
        if !app.is_plugin_added::<GaitPlugin>() {
            app.add_plugins(GaitPlugin::default());
        }
        app.add_message::<WalkTelemetry>().add_systems(
            FixedUpdate,
            (step_walker.in_set(GaitSet::Step), write_back_walker.in_set(GaitSet::WriteBack)).run_if(resource_exists::<WalkerSim>),
        );
    }
}

fn step_walker(mut sim: ResMut<WalkerSim>) {
    if sim.error.is_some() {
        return;
    }
    let WalkerSim { world, walker, .. } = &mut *sim;
    let out = walker.control(world).and_then(|sample| {
        if sample.is_some() {
            world.advance()?;
            walker.advanced();
        }
        Ok(sample)
    });
    match out {
        Ok(sample) => sim.last = sample,
        Err(e) => {
            eprintln!("gaitlab: walker stopped at t = {:.3} s: {e}", sim.world.time());
            sim.error = Some(e);
            sim.last = None;
        }
    }
}

fn write_back_walker(mut sim: ResMut<WalkerSim>, mut bodies: Query<(&SimBody, &mut Transform)>, mut out: MessageWriter<WalkTelemetry>) {
    let Some(sample) = sim.last.take() else { return };
    if !bodies.is_empty() {
        let snapshot = sim.world.snapshot();
        for (body, mut transform) in &mut bodies {
            if let Some(b) = snapshot.bodies.iter().find(|b| b.name == body.0) {
                *transform = to_transform(&b.pose);
            }
        }
    }
    out.write(WalkTelemetry(sample));
}
