//! A user's own Bevy app: adds `HumanoidPlugin`, stands `humanoid3d` on its pads, pushes
//! it every few seconds from a plain user system (15 N s, the direction turning 135° each
//! time; the second of a 20 N s series, from the staggered stance the first step leaves,
//! still falls) and records the bodies, pads and balance telemetry (3DFPE, capture point,
//! support polygon, steps; thesis Sec. 7.4) to Rerun.
//!
//! ```text
//! cargo run --release --example push_recovery                      # target/push_recovery.rrd
//! cargo run --release --example push_recovery -- --rrd out.rrd
//! rerun out.rrd
//! ```

use bevy::app::ScheduleRunnerPlugin;
use bevy::prelude::*;
use bevy::time::TimeUpdateStrategy;
use gaitlab::plugin::{GaitSet, HumanoidPlugin, HumanoidSim, Push, StepTelemetry};
use gaitlab::record::Recorder;
use gaitlab::record::stepping::{log_balance, log_skeleton, log_step_event};

/// First push, time between pushes, number of pushes (s, s, -).
const FIRST_PUSH: f64 = 1.0;
const PUSH_EVERY: f64 = 3.0;
const PUSHES: usize = 4;
const IMPULSE_NS: f64 = 20.0;
const TURN_DEG: f64 = 135.0;
/// Bodies and pads are recorded every this many fixed steps (the telemetry every step).
const SNAPSHOT_EVERY: u64 = 10;

fn main() -> AppExit {
    let args: Vec<String> = std::env::args().collect();
    let rrd = match args.iter().position(|a| a == "--rrd") {
        Some(i) => args.get(i + 1).expect("--rrd needs a file name").into(),
        None => std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("target/push_recovery.rrd"),
    };
    let sim = HumanoidSim::humanoid3d().expect("humanoid3d stands");
    let rec = Recorder::to_file("gaitlab push_recovery example", &rrd).expect("can create the recording");
    println!("recording to {}", rrd.display());
    App::new()
        .add_plugins(MinimalPlugins.set(ScheduleRunnerPlugin::run_loop(std::time::Duration::ZERO)))
        .add_plugins(HumanoidPlugin)
        // Headless: ten fixed steps per frame, as fast as the CPU allows.
        .insert_resource(TimeUpdateStrategy::FixedTimesteps(10))
        .insert_resource(sim)
        .insert_resource(Recording(rec))
        .add_systems(FixedUpdate, push_now_and_then.before(GaitSet::Control))
        .add_systems(FixedUpdate, (report, record).after(GaitSet::WriteBack))
        .run()
}

/// Ordinary game code: a push every `PUSH_EVERY` seconds.
fn push_now_and_then(sim: Res<HumanoidSim>, mut pushes: MessageWriter<Push>, mut given: Local<usize>) {
    let due = FIRST_PUSH + PUSH_EVERY * *given as f64;
    if *given < PUSHES && sim.world.time() >= due {
        let deg = (TURN_DEG * *given as f64) % 360.0;
        println!("t = {:5.2} s  push {IMPULSE_NS} N s toward {deg}°", sim.world.time());
        pushes.write(Push::horizontal(IMPULSE_NS, deg));
        *given += 1;
    }
}

fn report(sim: Res<HumanoidSim>, mut telemetry: MessageReader<StepTelemetry>, mut exit: MessageWriter<AppExit>, mut done: Local<bool>) {
    for t in telemetry.read() {
        for e in &t.new_steps {
            println!(
                "t = {:5.2} s  {:?} foot down at ({:+.3}, {:+.3}) m, target ({:+.3}, {:+.3}) m",
                e.touchdown_at, e.foot, e.placed[0], e.placed[1], e.target[0], e.target[1]
            );
        }
    }
    let end = FIRST_PUSH + PUSH_EVERY * PUSHES as f64;
    if *done {
        return;
    }
    *done = sim.error.is_some() || sim.world.time() >= end;
    if let Some(e) = &sim.error {
        println!("stopped: {e}");
        exit.write(AppExit::error());
    } else if sim.world.time() >= end {
        let h = &sim.humanoid;
        let (q, v) = h.state(&sim.world).expect("state");
        let body = h.dynamics.whole_body(&q, &v).expect("whole body");
        println!("t = {:5.2} s  COM height {:.3} m, speed {:.3} m/s", sim.world.time(), body.com.z, body.com_velocity.norm());
        exit.write(AppExit::Success);
    }
}

#[derive(Resource)]
struct Recording(Recorder);

fn record(sim: Res<HumanoidSim>, rec: Res<Recording>, mut telemetry: MessageReader<StepTelemetry>) {
    let result = telemetry.read().try_for_each(|t| {
        t.new_steps.iter().try_for_each(|e| log_step_event(&rec.0, e))?;
        log_balance(&rec.0, &t.telemetry, &sim.stepper.steps)
    });
    let result = result.and_then(|_| match sim.world.steps() % SNAPSHOT_EVERY {
        0 => rec.0.log_snapshot(&sim.world.snapshot()).and_then(|_| log_skeleton(&rec.0, &sim.world, &sim.humanoid)),
        _ => Ok(()),
    });
    if let Err(e) = result {
        eprintln!("recording failed: {e}");
    }
}
