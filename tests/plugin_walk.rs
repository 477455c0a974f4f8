//! The planar walker inside a Bevy app, headless: the plugin takes gait initiation, one
//! step and stop (checked on the world's physical state and the pads' forces), four
//! steps of walking on the SLIP, and a walk begun from standing that stops standing,
//! sends one `WalkTelemetry` per fixed step, and steps exactly what a plain
//! `walk::run_with` steps; a `ChangeGait` message changes the walk's speed.
#![cfg(feature = "bevy")]

use bevy::prelude::*;
use bevy::time::TimeUpdateStrategy;
use gaitlab::control::walk::{self, WalkOptions, WalkSample};
use gaitlab::plugin::{ChangeGait, GaitSet, WalkTelemetry, WalkerPlugin, WalkerSim};

/// Fixed steps per `app.update()`.
const BATCH: u32 = 100;

#[derive(Resource, Default)]
struct Seen(Vec<WalkSample>);

fn collect(mut reader: MessageReader<WalkTelemetry>, mut seen: ResMut<Seen>) {
    seen.0.extend(reader.read().map(|m| m.0.clone()));
}

/// Runs `o` in a headless Bevy app to its end: the sim and the telemetry seen.
fn run_in_app(o: &WalkOptions) -> App {
    let end = (o.duration_s / o.dt).round() as u64;
    let mut app = App::new();
    app.add_plugins(MinimalPlugins)
        .add_plugins(WalkerPlugin)
        .insert_resource(TimeUpdateStrategy::FixedTimesteps(BATCH))
        .insert_resource(WalkerSim::new(o).unwrap())
        .init_resource::<Seen>()
        .add_systems(FixedUpdate, collect.after(GaitSet::WriteBack));
    app.update(); // zero delta: no fixed step
    while app.world().resource::<WalkerSim>().world.steps() < end {
        app.update();
    }
    app
}

/// The app's walker, checked to have run without error or fall and taken `steps` steps.
fn completed(app: &App, steps: usize) -> &WalkerSim {
    let sim = app.world().resource::<WalkerSim>();
    assert!(sim.error.is_none(), "{:?}", sim.error);
    let summary = sim.summary();
    assert!(summary.stop_reason.is_none() && !summary.fell, "{:?}", summary.stop_reason);
    assert_eq!(summary.steps_completed, steps);
    sim
}

/// The app stepped exactly what a plain `walk::run_with` steps, one telemetry per step.
fn equals_plain_runner(app: &App, o: &WalkOptions) {
    let end = (o.duration_s / o.dt).round() as u64;
    let seen = &app.world().resource::<Seen>().0;
    assert_eq!(seen.len() as u64, end, "one WalkTelemetry per fixed step");
    let mut plain = Vec::new();
    walk::run_with(o, |_, s| plain.push(s.clone())).unwrap();
    assert_eq!(plain.len(), seen.len());
    for (k, (a, b)) in plain.iter().zip(seen).enumerate() {
        assert_eq!(a, b, "step {k} differs");
    }
}

#[test]
fn one_step_in_a_bevy_app_equals_the_plain_runner() {
    let o = WalkOptions::one_step();
    let app = run_in_app(&o);
    let sim = completed(&app, 1);
    // Standing still on both feet at the end: the pads carry the body weight.
    let weight = sim.summary().body_weight_n;
    let carried: f64 = sim.world.pad_forces().iter().map(|f| f.force().z).sum();
    assert!((carried - weight).abs() < 0.02 * weight, "pads carry {carried} N of {weight} N");
    equals_plain_runner(&app, &o);
}

#[test]
fn walking_on_the_slip_in_a_bevy_app_equals_the_plain_runner() {
    let mut o = WalkOptions::walk(gaitlab::control::gait::GaitSpec::default(), 4).unwrap();
    // A whole number of the app's batches of fixed steps.
    o.duration_s = (o.duration_s / (BATCH as f64 * o.dt)).ceil() * BATCH as f64 * o.dt;
    let app = run_in_app(&o);
    completed(&app, 4);
    equals_plain_runner(&app, &o);
}

#[test]
fn starting_from_standing_walking_and_stopping_in_a_bevy_app() {
    // Quiet standing, the start, three steps, the stop, standing again: in the plugin's
    // fixed-step systems, step for step as the plain runner.
    let mut o = WalkOptions::walk_and_stop(gaitlab::control::gait::GaitSpec::default(), 3).unwrap().starting_from_standing().unwrap();
    o.duration_s = (o.duration_s / (BATCH as f64 * o.dt)).ceil() * BATCH as f64 * o.dt;
    let app = run_in_app(&o);
    let sim = completed(&app, 3);
    assert!(sim.summary().stop.is_some_and(|s| s.standing), "{:?}", sim.summary().stop);
    equals_plain_runner(&app, &o);
}

#[test]
fn a_change_gait_message_changes_the_walks_speed() {
    use gaitlab::control::gait::GaitSpec;
    let fast = GaitSpec { speed: 0.8, leg_angle: 0.35, ..GaitSpec::default() };
    let mut o = WalkOptions::walk(GaitSpec::default(), 12).unwrap();
    o.duration_s = (o.duration_s / (BATCH as f64 * o.dt)).ceil() * BATCH as f64 * o.dt;
    let end = (o.duration_s / o.dt).round() as u64;
    let mut app = App::new();
    app.add_plugins(MinimalPlugins)
        .add_plugins(WalkerPlugin)
        .insert_resource(TimeUpdateStrategy::FixedTimesteps(BATCH))
        .insert_resource(WalkerSim::new(&o).unwrap())
        .init_resource::<Seen>()
        .add_systems(FixedUpdate, collect.after(GaitSet::WriteBack));
    app.update();
    // A refused change (no steps) says why and leaves the gait; then 0.8 m/s over 4 steps.
    while app.world().resource::<WalkerSim>().world.steps() < 2000 {
        app.update();
    }
    app.world_mut().write_message(ChangeGait { to: fast, steps: 0 });
    app.update();
    assert!(app.world().resource::<WalkerSim>().gait_change_refused.is_some());
    app.world_mut().write_message(ChangeGait { to: fast, steps: 4 });
    while app.world().resource::<WalkerSim>().world.steps() < end {
        app.update();
    }
    let sim = app.world().resource::<WalkerSim>();
    assert!(sim.error.is_none() && sim.gait_change_refused.is_none(), "{:?} {:?}", sim.error, sim.gait_change_refused);
    let s = sim.summary();
    assert!(!s.fell && s.stop_reason.is_none(), "{:?}", s.stop_reason);
    let gait = s.slip_gait.unwrap();
    assert!((gait.step_length_m / gait.step_period_s - 0.8).abs() < 1e-6, "{gait:?}");
    // The HAT's mean speed over the last second: the new gait's.
    let seen = &app.world().resource::<Seen>().0;
    let (a, b) = (&seen[seen.len() - 1001], &seen[seen.len() - 1]);
    let speed = (b.com[0] - a.com[0]) / (b.t - a.t);
    assert!((speed - 0.8).abs() < 0.05, "{speed} m/s over the last second");
}
