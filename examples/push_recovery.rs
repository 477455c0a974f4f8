//! A user's own Bevy app: adds `GaitPlugin`, stands `humanoid3d` on its pads as a
//! character entity, pushes it every three seconds from a plain user system (20 N s, the
//! direction turning 135° each time; up to three recovery steps after each) and records
//! the bodies, pads and balance telemetry (3DFPE, capture point, support polygon, steps;
//! thesis Sec. 7.4) to Rerun.
//!
//! ```text
//! cargo run --release --example push_recovery                      # target/push_recovery.rrd
//! cargo run --release --example push_recovery -- --rrd out.rrd
//! rerun out.rrd
//! ```

use bevy::app::ScheduleRunnerPlugin;
use bevy::prelude::*;
use bevy::time::TimeUpdateStrategy;
use gaitlab::plugin::{
    Character, CharacterEngine, CharacterError, Controller, GaitPlugin, GaitSet, GaitStep, GaitWorld, Push, StepTelemetry, vec_to_bevy,
};
use gaitlab::record::Recorder;
use gaitlab::record::stepping::{log_balance, log_skeleton, log_step_event};
use gaitlab::stepping::push::horizontal_impulse;

/// First push, time between pushes, number of pushes (s, s, -).
const FIRST_PUSH: f64 = 1.0;
const PUSH_EVERY: f64 = 3.0;
const PUSHES: usize = 4;
const IMPULSE_NS: f64 = 20.0;
const TURN_DEG: f64 = 135.0;
/// Bodies and pads are recorded every this many engine steps (50 Hz; the telemetry every step).
const SNAPSHOT_EVERY: u64 = 20;

fn main() -> AppExit {
    let args: Vec<String> = std::env::args().collect();
    let rrd = match args.iter().position(|a| a == "--rrd") {
        Some(i) => args.get(i + 1).expect("--rrd needs a file name").into(),
        None => std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("target/push_recovery.rrd"),
    };
    let humanoid = Character::humanoid3d(Controller::PushRecovery { steps_per_push: 3 }).expect("humanoid3d loads");
    let rec = Recorder::to_file("gaitlab push_recovery example", &rrd).expect("can create the recording");
    println!("recording to {}", rrd.display());
    let mut app = App::new();
    app.add_plugins(MinimalPlugins.set(ScheduleRunnerPlugin::run_loop(std::time::Duration::ZERO)))
        // Headless: 10 ms of game time per frame, as fast as the CPU allows.
        .insert_resource(TimeUpdateStrategy::ManualDuration(std::time::Duration::from_millis(10)))
        .add_plugins(GaitPlugin::default())
        .insert_resource(Recording(rec))
        .add_systems(GaitStep, (report, record).after(GaitSet::WriteBack))
        .add_systems(Update, push_now_and_then);
    let entity = app.world_mut().spawn((humanoid, Transform::default())).id();
    app.insert_resource(Subject(entity));
    app.run()
}

#[derive(Resource)]
struct Subject(Entity);

/// Ordinary game code: a push every `PUSH_EVERY` seconds.
fn push_now_and_then(gait: Res<GaitWorld>, who: Res<Subject>, mut pushes: MessageWriter<Push>, mut given: Local<usize>) {
    let due = FIRST_PUSH + PUSH_EVERY * *given as f64;
    if *given < PUSHES && gait.world.time() >= due {
        let deg = (TURN_DEG * *given as f64) % 360.0;
        println!("t = {:5.2} s  push {IMPULSE_NS} N s toward {deg}°", gait.world.time());
        pushes.write(Push { character: who.0, impulse: vec_to_bevy(&horizontal_impulse(IMPULSE_NS, deg)) });
        *given += 1;
    }
}

fn report(
    gait: Res<GaitWorld>,
    who: Res<Subject>,
    characters: Query<(&CharacterEngine, Option<&CharacterError>)>,
    mut telemetry: MessageReader<StepTelemetry>,
    mut exit: MessageWriter<AppExit>,
    mut done: Local<bool>,
) {
    for t in telemetry.read() {
        for e in &t.new_steps {
            println!(
                "t = {:5.2} s  {:?} foot down at ({:+.3}, {:+.3}) m, target ({:+.3}, {:+.3}) m",
                e.touchdown_at, e.foot, e.placed[0], e.placed[1], e.target[0], e.target[1]
            );
        }
    }
    let end = FIRST_PUSH + PUSH_EVERY * PUSHES as f64;
    let Ok((CharacterEngine::Humanoid { humanoid: h, .. }, error)) = characters.get(who.0) else { return };
    if *done {
        return;
    }
    *done = error.is_some() || gait.world.time() >= end;
    if let Some(e) = error {
        println!("stopped: {}", e.message);
        exit.write(AppExit::error());
    } else if gait.world.time() >= end {
        let (q, v) = h.state(&gait.world).expect("state");
        let body = h.dynamics.whole_body(&q, &v).expect("whole body");
        println!("t = {:5.2} s  COM height {:.3} m, speed {:.3} m/s", gait.world.time(), body.com.z, body.com_velocity.norm());
        exit.write(AppExit::Success);
    }
}

#[derive(Resource)]
struct Recording(Recorder);

fn record(
    gait: Res<GaitWorld>,
    who: Res<Subject>,
    characters: Query<&CharacterEngine>,
    rec: Res<Recording>,
    mut telemetry: MessageReader<StepTelemetry>,
) {
    let Ok(CharacterEngine::Humanoid { humanoid, stepper, .. }) = characters.get(who.0) else { return };
    let result = telemetry.read().try_for_each(|t| {
        t.new_steps.iter().try_for_each(|e| log_step_event(&rec.0, e))?;
        log_balance(&rec.0, &t.telemetry, &stepper.steps)
    });
    let result = result.and_then(|_| match gait.world.steps() % SNAPSHOT_EVERY {
        0 => rec.0.log_snapshot(&gait.world.snapshot()).and_then(|_| log_skeleton(&rec.0, &gait.world, humanoid)),
        _ => Ok(()),
    });
    if let Err(e) = result {
        eprintln!("recording failed: {e}");
    }
}
