//! Push recovery inside a Bevy app: a `Push` message from a user system reaches the
//! stepper in the same fixed step, the humanoid recovers (checked on the physical state),
//! and every fixed step sends one `StepTelemetry` equal to a plain `Stepper` loop's.
#![cfg(feature = "bevy")]

use bevy::prelude::*;
use bevy::time::TimeUpdateStrategy;
use gaitlab::plugin::{GaitSet, HumanoidPlugin, HumanoidSim, Push, StepTelemetry};
use gaitlab::sim::GRAVITY;
use gaitlab::stepping::{Stepper, SteppingError, load_humanoid, push, standing_world};
use nalgebra::Vector3;

/// Fixed steps per `app.update()`.
const BATCH: u32 = 100;

#[derive(Resource, Default)]
struct Seen(Vec<StepTelemetry>);

/// The user's push: `push` once, in the fixed step that starts at world step `at`.
#[derive(Resource)]
struct PushAt {
    at: u64,
    push: Push,
}

fn pusher(sim: Res<HumanoidSim>, plan: Res<PushAt>, mut out: MessageWriter<Push>) {
    if sim.world.steps() == plan.at {
        out.write(plan.push);
    }
}

fn collect(mut reader: MessageReader<StepTelemetry>, mut seen: ResMut<Seen>) {
    seen.0.extend(reader.read().cloned());
}

fn app(push_at: u64, push: Push) -> App {
    let mut app = App::new();
    app.add_plugins(MinimalPlugins)
        .add_plugins(HumanoidPlugin)
        .insert_resource(TimeUpdateStrategy::FixedTimesteps(BATCH))
        .insert_resource(HumanoidSim::humanoid3d().unwrap())
        .insert_resource(PushAt { at: push_at, push })
        .init_resource::<Seen>()
        .add_systems(FixedUpdate, pusher.before(GaitSet::Control))
        .add_systems(FixedUpdate, collect.after(GaitSet::WriteBack));
    // The first update has zero delta and runs no fixed step.
    app.update();
    app
}

/// Runs whole batches until the world has taken `steps` fixed steps or stopped.
fn run_to(app: &mut App, steps: u64) {
    loop {
        let sim = app.world().resource::<HumanoidSim>();
        if sim.world.steps() >= steps || sim.error.is_some() {
            break;
        }
        app.update();
    }
}

#[test]
fn sideways_push_message_is_recovered_and_reported_every_step() {
    let (ns, deg) = (15.0, 90.0);
    let (push_step, end) = (1000, 4000);
    let mut app = app(push_step, Push::horizontal(ns, deg));
    run_to(&mut app, push_step);
    let standing_height = {
        let sim = app.world().resource::<HumanoidSim>();
        let (q, _) = sim.humanoid.state(&sim.world).unwrap();
        sim.humanoid.dynamics.center_of_mass(&q).unwrap().z
    };
    run_to(&mut app, end);

    // Recovered, from the physical state of the world.
    let sim = app.world().resource::<HumanoidSim>();
    assert!(sim.error.is_none(), "stopped: {:?}", sim.error);
    assert_eq!(sim.world.steps(), end);
    let h = &sim.humanoid;
    let (q, v) = h.state(&sim.world).unwrap();
    let body = h.dynamics.whole_body(&q, &v).unwrap();
    eprintln!(
        "after {:.1} s: COM speed {:.4} m/s, height {:.4} m (standing {standing_height:.4} m), steps {}",
        sim.world.time(),
        body.com_velocity.norm(),
        body.com.z,
        sim.stepper.steps.len()
    );
    assert!(body.com_velocity.norm() < push::STILL_SPEED, "COM speed {}", body.com_velocity.norm());
    assert!(body.com.z > push::FALLEN_HEIGHT_FRACTION * standing_height, "COM at {}", body.com.z);

    // One message per fixed step, in order; the push in exactly the step it was written.
    let seen = &app.world().resource::<Seen>().0;
    assert_eq!(seen.len(), end as usize, "one StepTelemetry per fixed step");
    let dt = sim.world.dt();
    for (k, m) in seen.iter().enumerate() {
        assert!((m.telemetry.time - k as f64 * dt).abs() < 1e-9, "message {k} at t = {}", m.telemetry.time);
    }
    let pushed: Vec<usize> = seen.iter().enumerate().filter(|(_, m)| m.push.is_some()).map(|(k, _)| k).collect();
    assert_eq!(pushed, vec![push_step as usize]);
    assert_eq!(seen[push_step as usize].push, Some(push::horizontal_impulse(ns, deg)));
    let reported: usize = seen.iter().map(|m| m.new_steps.len()).sum();
    assert_eq!(reported, sim.stepper.steps.len());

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
    let impulse = push::horizontal_impulse(ns, deg);
    for (k, m) in seen.iter().enumerate() {
        if k == push_step as usize {
            h.apply_impulse(&mut world, &impulse).unwrap();
        }
        let (tel, _, _) = stepper.step(&mut world, &h).unwrap();
        assert_eq!(tel.capture_point, m.telemetry.capture_point, "step {k} differs");
        assert_eq!(tel.com_velocity, m.telemetry.com_velocity, "step {k} differs");
    }
}

#[test]
fn non_finite_push_stops_the_humanoid_with_an_error() {
    let mut app = app(200, Push { impulse: Vector3::new(f64::NAN, 0.0, 0.0) });
    run_to(&mut app, 300);
    let sim = app.world().resource::<HumanoidSim>();
    let err = sim.error.as_ref().expect("a NaN push must stop the humanoid");
    assert!(matches!(err, SteppingError::Invalid(_)), "{err:?}");
    assert!(err.to_string().contains("not finite"), "unclear error: {err}");
    // Stepping stopped at the bad push: no step taken, no telemetry sent after it.
    assert_eq!(sim.world.steps(), 200);
    assert_eq!(app.world().resource::<Seen>().0.len(), 200);
    app.update();
    assert_eq!(app.world().resource::<HumanoidSim>().world.steps(), 200);
}
