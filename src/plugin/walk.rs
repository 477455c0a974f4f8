//! The planar walker inside a user's Bevy app (torso-tracking control, thesis Ch. 5.5).
//!
//! [`WalkerPlugin`] adds its systems to the [`GaitSet`] chain in `FixedUpdate`:
//! * `Step`: the [`ChangeGait`] messages sent since the last step ([`Walker::change_gait`]),
//!   then one [`Walker::control`] (contact and spring passes, sensing, phase machine,
//!   control model solve, joint torques) and the world's advance;
//! * `WriteBack`: a [`WalkTelemetry`] message (the step's [`WalkSample`]) and the
//!   `Transform`s of [`SimBody`] entities named after the model's bodies.
//!
//! The systems only call the [`crate::control::walk`] API, so a plain loop over
//! `Walker::control` and `World::advance` computes the same steps.

use bevy::prelude::*;

use super::{GaitPlugin, GaitSet, SimBody, to_transform};
use crate::control::ControlError;
use crate::control::gait::GaitSpec;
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
    /// Why the last [`ChangeGait`] was refused (the walk kept its gait); cleared by one
    /// that is taken.
    pub gait_change_refused: Option<ControlError>,
    last: Option<WalkSample>,
}

impl WalkerSim {
    /// The model of `o.urdf` standing in a new world, controlled for `o.scenario`.
    pub fn new(o: &WalkOptions) -> crate::control::Result<WalkerSim> {
        let (walker, world) = Walker::new(o)?;
        Ok(WalkerSim { world, walker, error: None, gait_change_refused: None, last: None })
    }

    /// The run's summary so far (`realtime_factor` and `engine_realtime_factor` are not measured here).
    pub fn summary(&self) -> WalkSummary {
        self.walker.summary()
    }
}

/// The walker after one fixed step.
#[derive(Message, Debug, Clone, PartialEq)]
pub struct WalkTelemetry(pub WalkSample);

/// Tells the walker to walk on the gait `to`, changing to it over `steps` steps
/// ([`Walker::change_gait`]), e.g. a new speed; taken before the next fixed step.
#[derive(Message, Debug, Clone, Copy, PartialEq)]
pub struct ChangeGait {
    pub to: GaitSpec,
    pub steps: usize,
}

/// Walking systems for a [`WalkerSim`] resource; adds [`GaitPlugin`] (default rate) unless
/// it is already added.
pub struct WalkerPlugin;

impl Plugin for WalkerPlugin {
    fn build(&self, app: &mut App) {
        if !app.is_plugin_added::<GaitPlugin>() {
            app.add_plugins(GaitPlugin::default());
        }
        app.add_message::<WalkTelemetry>().add_message::<ChangeGait>().add_systems(
            FixedUpdate,
            ((change_walker_gait, step_walker).chain().in_set(GaitSet::Step), write_back_walker.in_set(GaitSet::WriteBack))
                .run_if(resource_exists::<WalkerSim>),
        );
    }
}

fn change_walker_gait(mut sim: ResMut<WalkerSim>, mut asked: MessageReader<ChangeGait>) {
    for c in asked.read() {
        let taken = sim.walker.change_gait(c.to, c.steps);
        if let Err(e) = &taken {
            eprintln!("gaitlab: change of gait refused: {e}");
        }
        sim.gait_change_refused = taken.err();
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
