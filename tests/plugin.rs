//! The Bevy plugin's clock, axes and characters: it keeps its own clock and leaves the
//! host's `Time<Fixed>` alone, steps the same world the library steps without Bevy,
//! draws characters upright where their engine poses say, hosts many of them, and stops
//! one that fails with an error on it rather than a print.
#![cfg(feature = "bevy")]

use std::time::Duration;

use bevy::prelude::*;
use bevy::time::TimeUpdateStrategy;
use gaitlab::plugin::{
    Character, CharacterEngine, CharacterError, CharacterLink, CharacterStopped, CharacterTelemetry, Controller, GaitClock, GaitPlugin,
    GaitWorld, JointDrive, JointDrives, PadTelemetry, to_bevy,
};
use gaitlab::sim::dim3;
use gaitlab::stepping::load_humanoid;

#[derive(Resource, Default)]
struct Seen(Vec<PadTelemetry>);

fn collect(mut reader: MessageReader<PadTelemetry>, mut seen: ResMut<Seen>) {
    seen.0.extend(reader.read().cloned());
}

/// A headless app whose every update advances virtual time by `ms` milliseconds.
fn app(ms: u64, plugin: GaitPlugin) -> App {
    let mut app = App::new();
    app.add_plugins(MinimalPlugins)
        .add_plugins(TransformPlugin)
        .insert_resource(TimeUpdateStrategy::ManualDuration(Duration::from_millis(ms)))
        .add_plugins(plugin);
    app
}

fn steps(app: &App) -> u64 {
    app.world().resource::<GaitWorld>().world.steps()
}

#[derive(Resource, Default)]
struct FixedTicks(u32);

#[test]
fn the_plugin_keeps_its_own_clock_and_leaves_the_hosts_fixed_time() {
    let mut app = app(50, GaitPlugin::default());
    app.init_resource::<FixedTicks>().add_systems(FixedUpdate, |mut t: ResMut<FixedTicks>| t.0 += 1);
    let host_fixed = app.world().resource::<Time<Fixed>>().timestep();
    for _ in 0..=20 {
        app.update();
    }
    // 20 updates of 50 ms (the first has none): 1 s, 1000 engine steps at 1 kHz.
    assert_eq!(steps(&app), 1000);
    assert_eq!(app.world().resource::<Time<Fixed>>().timestep(), host_fixed);
    // The host's FixedUpdate still runs at its own 64 Hz: 1 s holds 64 of its ticks.
    let ticks = app.world().resource::<FixedTicks>().0;
    assert!((63..=64).contains(&ticks), "{ticks} host fixed ticks in 1 s");
    // Paused game time pauses the engine.
    app.world_mut().resource_mut::<Time<Virtual>>().pause();
    app.update();
    assert_eq!(steps(&app), 1000);
    app.world_mut().resource_mut::<Time<Virtual>>().unpause();
    app.update();
    assert_eq!(steps(&app), 1050);
}

#[test]
fn a_slow_frame_runs_at_most_its_maximum_and_drops_the_rest() {
    let mut app = app(200, GaitPlugin { rate_hz: 1000.0, max_steps_per_update: 50 });
    app.update();
    app.update();
    assert_eq!(steps(&app), 50);
    let clock = app.world().resource::<GaitClock>();
    assert_eq!(clock.steps_last_update, 50);
    assert_eq!(clock.dropped, Duration::from_millis(150));
}

#[test]
fn app_steps_equal_the_plain_simulation() {
    let n = 250;
    let (world, _) = dim3::foot_drop_scene(0.02, false).unwrap();
    let mut app = app(1, GaitPlugin::default());
    app.insert_resource(GaitWorld::from_world(world)).init_resource::<Seen>().add_systems(Last, collect);
    // Inserted after the plugin, the app's own world replaces the default one.
    for _ in 0..=n {
        app.update();
    }
    let (mut plain, _) = dim3::foot_drop_scene(0.02, false).unwrap();
    let mut expected = Vec::new();
    for _ in 0..n {
        plain.step().unwrap();
        expected.push(plain.pad_forces().to_vec());
    }
    let seen = &app.world().resource::<Seen>().0;
    assert_eq!(seen.len(), n, "one pad telemetry message per engine step");
    for (i, (msg, pads)) in seen.iter().zip(&expected).enumerate() {
        assert_eq!(&msg.pads, pads, "step {i} differs");
    }
    assert!(expected.iter().flatten().any(|f| f.depth > 0.0), "the foot must have landed");
}

/// Three standing humanoids and a limp one, spawned as entities: each link drawn where
/// its engine pose says (Bevy y-up), the standing ones upright after 1.5 s, each on its
/// own spot, the limp one fallen.
#[test]
fn characters_stand_upright_where_their_engine_poses_say() {
    let model = load_humanoid(None).unwrap();
    let mut app = app(50, GaitPlugin::default());
    // Engine y is Bevy −z: spots 1.5 m apart along Bevy z.
    let standing: Vec<Entity> = (0..3)
        .map(|i| {
            app.world_mut().spawn((Character::new(model.clone(), Controller::Stand), Transform::from_xyz(0.0, 0.0, 1.5 * i as f32))).id()
        })
        .collect();
    let limp = app.world_mut().spawn((Character::new(model.clone(), Controller::Limp), Transform::from_xyz(3.0, 0.95, 0.0))).id();
    for _ in 0..=30 {
        app.update();
    }
    assert_eq!(steps(&app), 1500);
    let gait = app.world().resource::<GaitWorld>();
    assert!(gait.error.is_none(), "{:?}", gait.error);
    for (i, &c) in standing.iter().enumerate() {
        assert!(app.world().get::<CharacterError>(c).is_none(), "{:?}", app.world().get::<CharacterError>(c));
        let tel = app.world().get::<CharacterTelemetry>(c).unwrap();
        // Upright: the COM at standing height above the feet, on its own spot.
        assert!(tel.com.y > 0.8 && (tel.com.z - 1.5 * i as f32).abs() < 0.05 && tel.com.x.abs() < 0.1, "humanoid {i}: COM {}", tel.com);
        // The pads carry the body's weight, upward in Bevy.
        let weight = 9.81 * model.bodies.iter().map(|b| b.inertia.mass).sum::<f64>() as f32;
        assert!((tel.ground_force.y - weight).abs() < 0.05 * weight, "humanoid {i}: ground force {}", tel.ground_force);
        assert!(tel.capture_point.is_some() && tel.support_polygon.len() >= 3, "{tel:?}");
    }
    // Every link's global transform is its engine pose in Bevy axes (at the last engine
    // step: the clock has no time left over with 50 ms frames at 1 kHz).
    let head = model.body_index("head").or(model.body_index("torso")).unwrap();
    let foot = model.body_index("hindfoot_l").unwrap();
    let robots: Vec<usize> = standing
        .iter()
        .map(|&c| match app.world().get::<CharacterEngine>(c).unwrap() {
            CharacterEngine::Humanoid { humanoid, .. } => humanoid.robot,
            _ => panic!("a standing character is a humanoid"),
        })
        .collect();
    let mut heights = std::collections::BTreeMap::new();
    let mut links = app.world_mut().query::<(&CharacterLink, &GlobalTransform)>();
    let mut checked = 0;
    for (link, global) in links.iter(app.world()) {
        let Some(k) = standing.iter().position(|&c| c == link.character) else { continue };
        let gait = app.world().resource::<GaitWorld>();
        let pose = gait.world.robot_body_pose(robots[k], link.body).unwrap();
        let expected = to_bevy(&pose);
        assert!(
            (global.translation() - expected.translation).length() < 1e-4,
            "{}: {} against {}",
            link.name,
            global.translation(),
            expected.translation
        );
        assert!(global.rotation().angle_between(expected.rotation) < 1e-3, "{}", link.name);
        heights.insert((k, link.body), global.translation().y);
        checked += 1;
    }
    assert_eq!(checked, 3 * model.bodies.len());
    for k in 0..3 {
        assert!(heights[&(k, head)] > heights[&(k, foot)] + 1.0, "humanoid {k}: head not above its foot");
    }
    let limp_com = app.world().get::<CharacterTelemetry>(limp).unwrap().com;
    assert!(limp_com.y < 0.5, "the limp body stays up: COM {limp_com}");
}

#[derive(Resource, Default)]
struct Stops(Vec<CharacterStopped>);

/// A drive naming a joint the character lacks stops that character alone, with the
/// joint named on it and in a message; the others go on.
#[test]
fn a_failing_character_stops_alone_with_the_reason_on_it() {
    let model = load_humanoid(None).unwrap();
    let mut app = app(20, GaitPlugin::default());
    app.init_resource::<Stops>()
        .add_systems(Update, |mut r: MessageReader<CharacterStopped>, mut s: ResMut<Stops>| s.0.extend(r.read().cloned()));
    let good = app.world_mut().spawn((Character::new(model.clone(), Controller::Stand), Transform::default())).id();
    let bad = app.world_mut().spawn((Character::new(model.clone(), Controller::Stand), Transform::from_xyz(0.0, 0.0, 2.0))).id();
    app.update();
    app.update();
    app.world_mut().get_mut::<JointDrives>(bad).unwrap().0.insert("elbow_of_nobody".into(), JointDrive::Torque(1.0));
    for _ in 0..10 {
        app.update();
    }
    let err = app.world().get::<CharacterError>(bad).expect("an error on the character");
    assert!(err.message.contains("elbow_of_nobody"), "{err:?}");
    let stops = &app.world().resource::<Stops>().0;
    assert_eq!(stops.len(), 1);
    assert!(stops[0].character == bad && stops[0].message.contains("elbow_of_nobody"));
    assert!(app.world().get::<CharacterError>(good).is_none());
    let t = app.world().get::<CharacterTelemetry>(good).unwrap().time;
    let now = app.world().resource::<GaitWorld>().world.time();
    assert!(t == now && steps(&app) == 220, "the good one went on: t = {t} at {now} s");
    // A model that is not a humanoid cannot stand: refused at spawn, named.
    let pendulum = gaitlab::model::load_str(
        r#"<robot name="p"><link name="a"><inertial><mass value="1"/><inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial></link></robot>"#,
        &Default::default(),
    )
    .unwrap();
    let odd = app.world_mut().spawn((Character::new(pendulum, Controller::Stand), Transform::default())).id();
    app.update();
    let err = app.world().get::<CharacterError>(odd).expect("refused");
    assert!(!err.message.is_empty(), "{err:?}");
}
