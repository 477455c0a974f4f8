//! Push recovery inside a Bevy app: a `Push` message to a character entity reaches its
//! stepper in the next engine step, the humanoid recovers (checked on the physical
//! state), and every engine step sends one `StepTelemetry` equal to a plain `Stepper`
//! loop's.
#![cfg(feature = "bevy")]

use std::time::Duration;

use bevy::prelude::*;
use bevy::time::TimeUpdateStrategy;
use gaitlab::plugin::{
    Character, CharacterEngine, CharacterError, Controller, GaitPlugin, GaitSet, GaitStep, GaitWorld, Push, StepTelemetry, vec_to_bevy,
};
use gaitlab::sim::GRAVITY;
use gaitlab::stepping::{Humanoid, Stepper, load_humanoid, push, standing_world};
use nalgebra::Vector3;

/// Engine steps per `app.update()` (ms of virtual time at 1 kHz).
const BATCH: u64 = 100;

#[derive(Resource, Default)]
struct Seen(Vec<StepTelemetry>);

/// The user's push: `impulse` (engine axes) once, in the engine step that starts at world
/// step `at`, written from a system of the engine step itself.
#[derive(Resource)]
struct PushAt {
    at: u64,
    impulse: Vector3<f64>,
    character: Entity,
}

fn pusher(gait: Res<GaitWorld>, plan: Res<PushAt>, mut out: MessageWriter<Push>) {
    if gait.world.steps() == plan.at {
        out.write(Push { character: plan.character, impulse: vec_to_bevy(&plan.impulse) });
    }
}

fn collect(mut reader: MessageReader<StepTelemetry>, mut seen: ResMut<Seen>) {
    seen.0.extend(reader.read().cloned());
}

/// The plain stepper's own step budget, given to the character after each push.
fn steps_per_push() -> usize {
    let (world, h) = standing_world(&load_humanoid(None).unwrap()).unwrap();
    let (q, _) = h.state(&world).unwrap();
    Stepper::new(&h, &q).unwrap().params.max_steps
}

fn app(push_at: u64, impulse: Vector3<f64>) -> (App, Entity) {
    let mut app = App::new();
    app.add_plugins(MinimalPlugins)
        .insert_resource(TimeUpdateStrategy::ManualDuration(Duration::from_millis(BATCH)))
        .add_plugins(GaitPlugin::default())
        .init_resource::<Seen>()
        .add_systems(GaitStep, pusher.before(GaitSet::Command))
        .add_systems(GaitStep, collect.after(GaitSet::WriteBack));
    let character = Character::humanoid3d(Controller::PushRecovery { steps_per_push: steps_per_push() }).unwrap();
    let entity = app.world_mut().spawn((character, Transform::default())).id();
    app.insert_resource(PushAt { at: push_at, impulse, character: entity });
    // The first update has zero delta: the character is spawned, no engine step runs.
    app.update();
    (app, entity)
}

fn world(app: &App) -> &gaitlab::sim::dim3::World {
    &app.world().resource::<GaitWorld>().world
}

fn humanoid(app: &App, e: Entity) -> (&Humanoid, &Stepper) {
    match app.world().get::<CharacterEngine>(e).unwrap() {
        CharacterEngine::Humanoid { humanoid, stepper, .. } => (humanoid, stepper),
        _ => panic!("a humanoid"),
    }
}

/// Runs whole batches until the world has taken `steps` engine steps or the character stopped.
fn run_to(app: &mut App, e: Entity, steps: u64) {
    while world(app).steps() < steps && app.world().get::<CharacterError>(e).is_none() {
        app.update();
    }
}

#[test]
fn sideways_push_message_is_recovered_and_reported_every_step() {
    let (ns, deg) = (15.0, 90.0);
    let (push_step, end) = (1000, 4000);
    let (mut app, e) = app(push_step, push::horizontal_impulse(ns, deg));
    run_to(&mut app, e, push_step);
    let standing_height = {
        let (h, _) = humanoid(&app, e);
        let (q, _) = h.state(world(&app)).unwrap();
        h.dynamics.center_of_mass(&q).unwrap().z
    };
    run_to(&mut app, e, end);

    // Recovered, from the physical state of the world.
    assert!(app.world().get::<CharacterError>(e).is_none(), "stopped: {:?}", app.world().get::<CharacterError>(e));
    assert_eq!(world(&app).steps(), end);
    let (h, stepper) = humanoid(&app, e);
    let (q, v) = h.state(world(&app)).unwrap();
    let body = h.dynamics.whole_body(&q, &v).unwrap();
    eprintln!(
        "after {:.1} s: COM speed {:.4} m/s, height {:.4} m (standing {standing_height:.4} m), steps {}",
        world(&app).time(),
        body.com_velocity.norm(),
        body.com.z,
        stepper.steps.len()
    );
    assert!(body.com_velocity.norm() < push::STILL_SPEED, "COM speed {}", body.com_velocity.norm());
    assert!(body.com.z > push::FALLEN_HEIGHT_FRACTION * standing_height, "COM at {}", body.com.z);

    // One message per fixed step, in order; the push in exactly the step it was written.
    let seen = &app.world().resource::<Seen>().0;
    assert_eq!(seen.len(), end as usize, "one StepTelemetry per fixed step");
    let dt = world(&app).dt();
    for (k, m) in seen.iter().enumerate() {
        assert!((m.telemetry.time - k as f64 * dt).abs() < 1e-9, "message {k} at t = {}", m.telemetry.time);
    }
    let pushed: Vec<usize> = seen.iter().enumerate().filter(|(_, m)| m.push.is_some()).map(|(k, _)| k).collect();
    assert_eq!(pushed, vec![push_step as usize]);
    // Through Bevy's f32 axes and back: the impulse to f32 precision.
    let given = seen[push_step as usize].push.unwrap();
    assert!((given - push::horizontal_impulse(ns, deg)).norm() < 1e-5 * ns, "{given:?}");
    let reported: usize = seen.iter().map(|m| m.new_steps.len()).sum();
    assert_eq!(reported, stepper.steps.len());
    assert!(seen.iter().all(|m| m.character == e));

    // The push shows in the next step's capture point: a jump of I/m √(z/g) toward +y
    // (Eq. 7.50 with the COM velocity jump), the x coordinate unmoved.
    let (before, after) = (&seen[push_step as usize].telemetry, &seen[push_step as usize + 1].telemetry);
    let expected = ns / h.mass() * (before.com.z / GRAVITY).sqrt();
    let jump = after.capture_point - before.capture_point;
    eprintln!("capture point jump {:+.4} m in y (closed form {expected:.4}), {:+.5} m in x", jump.y, jump.x);
    assert!((jump.y - expected).abs() < 0.1 * expected, "capture point moved by {jump:?}, expected {expected} in y");
    assert!(jump.x.abs() < 0.1 * expected);
    let peak = seen[push_step as usize..].iter().map(|m| m.telemetry.capture_point.y).fold(f64::MIN, f64::max);
    assert!(peak > before.capture_point.y + 0.9 * expected);

    // The plugin steps exactly what a plain loop over the stepping API steps.
    let model = load_humanoid(None).unwrap();
    let (mut world, h) = standing_world(&model).unwrap();
    let (q0, _) = h.state(&world).unwrap();
    let mut stepper = Stepper::new(&h, &q0).unwrap();
    for (k, m) in seen.iter().enumerate() {
        let impulse = m.push.unwrap_or_default();
        if m.push.is_some() {
            h.apply_impulse(&mut world, &impulse).unwrap();
        }
        let (tel, _, _) = stepper.step(&mut world, &h).unwrap();
        assert_eq!(tel.capture_point, m.telemetry.capture_point, "step {k} differs");
        assert_eq!(tel.com_velocity, m.telemetry.com_velocity, "step {k} differs");
    }
}

#[test]
fn non_finite_push_stops_the_humanoid_with_an_error() {
    let (mut app, e) = app(200, Vector3::new(f64::NAN, 0.0, 0.0));
    run_to(&mut app, e, 300);
    let err = app.world().get::<CharacterError>(e).expect("a NaN push must stop the humanoid");
    assert!(err.message.contains("not finite"), "unclear error: {err:?}");
    // The character stopped at the bad push: no telemetry after it, while the world goes on.
    assert_eq!(app.world().resource::<Seen>().0.len(), 200);
    let before = world(&app).steps();
    app.update();
    assert_eq!(world(&app).steps(), before + BATCH);
    assert_eq!(app.world().resource::<Seen>().0.len(), 200);
}
