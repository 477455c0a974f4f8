//! The planar walker inside a Bevy app, headless: the plugin takes gait initiation, one
//! step and stop (checked on the world's physical state and the pads' forces), four
//! steps of walking on the SLIP, and a walk begun from standing that stops standing,
//! sends one `WalkTelemetry` per fixed step, and steps exactly what a plain
//! `walk::run_with` steps; a `ChangeGait` message changes the walk's speed; a `Push`
//! message pushes a planar walker along its plane.
#![cfg(feature = "bevy")]

use std::time::Duration;

use bevy::prelude::*;
use bevy::time::TimeUpdateStrategy;
use gaitlab::control::walk::{self, WalkOptions, WalkSample, Walker};
use gaitlab::plugin::{
    Character, CharacterEngine, CharacterError, CharacterTelemetry, CommandRefused, Controller, GaitPlugin, GaitSet, GaitStep, Push,
    WalkCommand, WalkTelemetry,
};
use gaitlab::sim::dim2;

/// Engine steps per `app.update()` (ms of virtual time at 1 kHz).
const BATCH: u32 = 100;

#[derive(Resource, Default)]
struct Seen(Vec<WalkSample>);

fn collect(mut reader: MessageReader<WalkTelemetry>, mut seen: ResMut<Seen>) {
    seen.0.extend(reader.read().map(|m| m.sample.clone()));
}

fn app_with(o: &WalkOptions) -> (App, Entity) {
    let mut app = App::new();
    app.add_plugins(MinimalPlugins)
        .insert_resource(TimeUpdateStrategy::ManualDuration(Duration::from_millis(BATCH as u64)))
        .add_plugins(GaitPlugin::default())
        .init_resource::<Seen>()
        .add_systems(GaitStep, collect.after(GaitSet::WriteBack));
    let model = gaitlab::model::load_file(&o.urdf, &Default::default()).unwrap();
    let e = app.world_mut().spawn((Character::new(model, Controller::PlanarWalk(Box::new(o.clone()))), Transform::default())).id();
    app.update(); // zero delta: spawned, no engine step
    (app, e)
}

fn walker(app: &App, e: Entity) -> (&Walker, &dim2::World) {
    match app.world().get::<CharacterEngine>(e) {
        Some(CharacterEngine::Planar { walker, world, .. }) => (walker, world),
        _ => panic!("a planar walker: {:?}", app.world().get::<CharacterError>(e)),
    }
}

/// Runs `o` in a headless Bevy app to its end.
fn run_in_app(o: &WalkOptions) -> (App, Entity) {
    let end = (o.duration_s / o.dt).round() as u64;
    let (mut app, e) = app_with(o);
    while walker(&app, e).1.steps() < end && app.world().get::<CharacterError>(e).is_none() {
        app.update();
    }
    (app, e)
}

/// The app's walker, checked to have run without error or fall and taken `steps` steps.
fn completed(app: &App, e: Entity, steps: usize) -> (&Walker, &dim2::World) {
    assert!(app.world().get::<CharacterError>(e).is_none(), "{:?}", app.world().get::<CharacterError>(e));
    let (w, world) = walker(app, e);
    let summary = w.summary();
    assert!(summary.stop_reason.is_none() && !summary.fell, "{:?}", summary.stop_reason);
    assert_eq!(summary.steps_completed, steps);
    (w, world)
}

/// The app stepped exactly what a plain `walk::run_with` steps, one telemetry per step.
fn equals_plain_runner(app: &App, o: &WalkOptions) {
    let end = (o.duration_s / o.dt).round() as u64;
    let seen = &app.world().resource::<Seen>().0;
    assert_eq!(seen.len() as u64, end, "one WalkTelemetry per engine step");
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
    let (app, e) = run_in_app(&o);
    let (w, world) = completed(&app, e, 1);
    // Standing still on both feet at the end: the pads carry the body weight, upward in
    // Bevy's axes in the character's telemetry.
    let weight = w.summary().body_weight_n;
    let carried: f64 = world.pad_forces().iter().map(|f| f.force().z).sum();
    assert!((carried - weight).abs() < 0.02 * weight, "pads carry {carried} N of {weight} N");
    let tel = app.world().get::<CharacterTelemetry>(e).unwrap();
    assert!((tel.ground_force.y as f64 - carried).abs() < 1e-3 * weight, "{}", tel.ground_force);
    equals_plain_runner(&app, &o);
}

#[test]
fn walking_on_the_slip_in_a_bevy_app_equals_the_plain_runner() {
    let mut o = WalkOptions::walk(gaitlab::control::gait::GaitSpec::default(), 4).unwrap();
    // A whole number of the app's batches of fixed steps.
    o.duration_s = (o.duration_s / (BATCH as f64 * o.dt)).ceil() * BATCH as f64 * o.dt;
    let (app, e) = run_in_app(&o);
    completed(&app, e, 4);
    equals_plain_runner(&app, &o);
}

#[test]
fn starting_from_standing_walking_and_stopping_in_a_bevy_app() {
    // Quiet standing, the start, three steps, the stop, standing again: in the plugin's
    // fixed-step systems, step for step as the plain runner.
    let mut o = WalkOptions::walk_and_stop(gaitlab::control::gait::GaitSpec::default(), 3).unwrap().starting_from_standing().unwrap();
    o.duration_s = (o.duration_s / (BATCH as f64 * o.dt)).ceil() * BATCH as f64 * o.dt;
    let (app, e) = run_in_app(&o);
    let (w, _) = completed(&app, e, 3);
    assert!(w.summary().stop.is_some_and(|s| s.standing), "{:?}", w.summary().stop);
    equals_plain_runner(&app, &o);
}

#[test]
fn a_change_gait_message_changes_the_walks_speed() {
    use gaitlab::control::gait::GaitSpec;
    let fast = GaitSpec { speed: 0.8, leg_angle: 0.35, ..GaitSpec::default() };
    let mut o = WalkOptions::walk(GaitSpec::default(), 12).unwrap();
    o.duration_s = (o.duration_s / (BATCH as f64 * o.dt)).ceil() * BATCH as f64 * o.dt;
    let end = (o.duration_s / o.dt).round() as u64;
    let (mut app, e) = app_with(&o);
    // A refused change (no steps) says why and leaves the gait; then 0.8 m/s over 4 steps.
    while walker(&app, e).1.steps() < 2000 && app.world().get::<CharacterError>(e).is_none() {
        app.update();
    }
    app.world_mut().write_message(WalkCommand { character: e, gait: fast, steps: 0 });
    app.update();
    let refused = app.world().get::<CommandRefused>(e).expect("the refusal on the character");
    assert!(refused.message.contains("change of gait steps"), "{refused:?}");
    assert!(app.world().get::<CharacterError>(e).is_none(), "a refused command does not stop the walk");
    app.world_mut().write_message(WalkCommand { character: e, gait: fast, steps: 4 });
    while walker(&app, e).1.steps() < end && app.world().get::<CharacterError>(e).is_none() {
        app.update();
    }
    assert!(app.world().get::<CharacterError>(e).is_none(), "{:?}", app.world().get::<CharacterError>(e));
    assert!(app.world().get::<CommandRefused>(e).is_none(), "the second command was taken");
    let s = walker(&app, e).0.summary();
    assert!(!s.fell && s.stop_reason.is_none(), "{:?}", s.stop_reason);
    let gait = s.slip_gait.unwrap();
    assert!((gait.step_length_m / gait.step_period_s - 0.8).abs() < 1e-6, "{gait:?}");
    // The HAT's mean speed over the last second: the new gait's.
    let seen = &app.world().resource::<Seen>().0;
    let (a, b) = (&seen[seen.len() - 1001], &seen[seen.len() - 1]);
    let speed = (b.com[0] - a.com[0]) / (b.t - a.t);
    assert!((speed - 0.8).abs() < 0.05, "{speed} m/s over the last second");
}

#[test]
fn a_push_message_pushes_a_planar_walker_along_its_plane() {
    // Two standing walkers, one pushed 8 N s forward (Bevy +x, the plane's x) after 0.5 s.
    // A millisecond later the pushed one's HAT moves forward faster than the other's by
    // between the impulse over the body's mass (8 / 80 = 0.10 m/s, what the whole body
    // gains) and over the HAT's (8 / 54.24 = 0.147 m/s, had the legs not dragged).
    let o = WalkOptions::default();
    let ((mut a, ea), (mut b, eb)) = (app_with(&o), app_with(&o));
    for _ in 0..5 {
        a.update();
        b.update();
    }
    a.world_mut().write_message(Push { character: ea, impulse: Vec3::new(8.0, 0.0, 0.0) });
    a.update();
    b.update();
    // The push went in at the first of the batch's steps.
    let (sa, sb) = (&a.world().resource::<Seen>().0, &b.world().resource::<Seen>().0);
    let speed = |seen: &[WalkSample]| (seen[seen.len() - BATCH as usize + 2].com[0] - seen[seen.len() - BATCH as usize + 1].com[0]) / o.dt;
    let dv = speed(sa) - speed(sb);
    assert!(dv > 8.0 / 80.0 - 0.005 && dv < 8.0 / 54.24, "{dv} m/s");
    assert!(b.world().get::<CharacterError>(eb).is_none());
    assert!(a.world().get::<CharacterError>(ea).is_none());
}
