//! Walking humanoids inside a Bevy app: an entity with `Controller::Walk` walks where its
//! `WalkVelocity` component says, beside a standing one in the same world, sends a
//! `Walk3dTelemetry` per engine step with its footsteps, and stops when the component
//! goes back to zero; a character of another humanoid (humanoid3d-arms) walks and swings
//! its arms.
#![cfg(feature = "bevy")]

use std::time::Duration;

use bevy::prelude::*;
use bevy::time::TimeUpdateStrategy;
use gaitlab::plugin::{
    Character, CharacterEngine, CharacterError, CharacterTelemetry, Controller, GaitPlugin, GaitSet, GaitStep, GaitWorld, Walk3dTelemetry,
    WalkVelocity,
};
use gaitlab::stepping::walk::{Footstep, WalkCommand};

#[derive(Resource, Default)]
struct Seen {
    steps: Vec<(Entity, Footstep)>,
    messages: usize,
}

fn collect(mut reader: MessageReader<Walk3dTelemetry>, mut seen: ResMut<Seen>) {
    for m in reader.read() {
        seen.messages += 1;
        seen.steps.extend(m.new_footsteps.iter().map(|f| (m.character, *f)));
    }
}

fn engine_time(app: &App) -> f64 {
    app.world().resource::<GaitWorld>().world.time()
}

fn com(app: &App, e: Entity) -> [f64; 3] {
    match app.world().get::<CharacterEngine>(e).expect("spawned") {
        CharacterEngine::Walking { walker, .. } => walker.telemetry.com,
        _ => panic!("a walking humanoid"),
    }
}

#[test]
fn a_walk_velocity_component_walks_the_humanoid_and_zero_stops_it() {
    let mut app = App::new();
    app.add_plugins(MinimalPlugins)
        .insert_resource(TimeUpdateStrategy::ManualDuration(Duration::from_millis(100)))
        .add_plugins(GaitPlugin::default())
        .init_resource::<Seen>()
        .add_systems(GaitStep, collect.after(GaitSet::WriteBack));
    let v = 0.8;
    let walking = app
        .world_mut()
        .spawn((
            Character::humanoid3d(Controller::Walk).expect("model"),
            WalkVelocity(WalkCommand { speed: v, ..WalkCommand::default() }),
            Transform::from_xyz(0.0, 0.0, 1.0),
        ))
        .id();
    let standing =
        app.world_mut().spawn((Character::humanoid3d(Controller::Walk).expect("model"), Transform::from_xyz(0.0, 0.0, -1.0))).id();
    app.update();
    let mut fpe_ahead = 0;
    while engine_time(&app) < 12.0 {
        app.update();
        assert!(app.world().get::<CharacterError>(walking).is_none(), "{:?}", app.world().get::<CharacterError>(walking));
        // The 3DFPE of a body walking forward lies ahead of its COM (Bevy: y up).
        let tel = app.world().get::<CharacterTelemetry>(walking).expect("telemetry");
        if let Some(f) = tel.fpe
            && engine_time(&app) > 2.0
        {
            let (d, v) = (f - tel.com, tel.com_velocity);
            assert!(d.x * v.x + d.z * v.z > 0.0, "t = {:.2}: FPE {f} behind the COM {} moving {v}", engine_time(&app), tel.com);
            fpe_ahead += 1;
        }
    }
    assert!(fpe_ahead > 50, "the FPE shown in {fpe_ahead} of the walk's frames");
    let seen = app.world().resource::<Seen>();
    assert!(seen.messages > 11_000, "{} telemetry messages in 12 s", seen.messages);
    let steps: Vec<Footstep> = seen.steps.iter().filter(|(e, _)| *e == walking).map(|(_, f)| *f).collect();
    assert!(seen.steps.iter().all(|(e, _)| *e == walking), "the character without a velocity stood");
    assert!(steps.len() >= 12, "{} steps in 12 s", steps.len());
    // Issue 20: speed within 5 % of the command over the later steps.
    let (a, b) = (steps[4], steps[steps.len() - 1]);
    let speed = (b.com[0] - a.com[0]) / (b.time - a.time);
    assert!((speed / v - 1.0).abs() < 0.05, "walked at {speed} m/s");
    let still = com(&app, standing);
    // Stop: the component back to zero; standing within two steps.
    app.world_mut().entity_mut(walking).insert(WalkVelocity::default());
    let before = steps.len();
    let t0 = engine_time(&app);
    while engine_time(&app) < t0 + 4.0 {
        app.update();
    }
    let all = app.world().resource::<Seen>().steps.iter().filter(|(e, _)| *e == walking).count();
    assert!(all - before <= 2, "{} steps to stop", all - before);
    match app.world().get::<CharacterEngine>(walking).expect("spawned") {
        CharacterEngine::Walking { walker, .. } => assert!(walker.standing(), "{:?}", walker.phase()),
        _ => panic!("a walking humanoid"),
    }
    // The standing one has not moved.
    let now = com(&app, standing);
    assert!((now[0] - still[0]).hypot(now[1] - still[1]) < 0.02, "{still:?} → {now:?}");
}

#[test]
fn a_humanoid_with_swinging_arms_walks_as_a_character() {
    let mut app = App::new();
    app.add_plugins(MinimalPlugins)
        .insert_resource(TimeUpdateStrategy::ManualDuration(Duration::from_millis(100)))
        .add_plugins(GaitPlugin::default());
    let file = concat!(env!("CARGO_MANIFEST_DIR"), "/urdf/humanoid3d-arms.urdf");
    let model = gaitlab::model::load_file(file, &gaitlab::model::LoadOptions::default()).expect("model");
    let walking = app
        .world_mut()
        .spawn((
            Character::new(model, Controller::Walk),
            WalkVelocity(WalkCommand { speed: 1.0, ..WalkCommand::default() }),
            Transform::from_xyz(0.0, 0.0, 0.0),
        ))
        .id();
    app.update();
    let (mut shoulder, mut swing) = (None, 0.0f64);
    while engine_time(&app) < 6.0 {
        app.update();
        assert!(app.world().get::<CharacterError>(walking).is_none(), "{:?}", app.world().get::<CharacterError>(walking));
        let world = &app.world().resource::<GaitWorld>().world;
        if let CharacterEngine::Walking { humanoid, .. } = app.world().get::<CharacterEngine>(walking).expect("spawned") {
            let a = humanoid.actuated.iter().find(|a| a.name == "shoulder_l").expect("an actuated shoulder");
            let q = humanoid.state(world).expect("state").0[a.q_index];
            swing = swing.max((q - *shoulder.get_or_insert(q)).abs());
        }
    }
    // 1.0 m/s for about 5 s of walking after the start, and the arm swung on the way.
    assert!(com(&app, walking)[0] > 3.0, "walked to {:?}", com(&app, walking));
    assert!(swing > 0.1, "the left arm swung {swing} rad");
}
