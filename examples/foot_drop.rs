//! A user's own Bevy app: adds `GaitPlugin` with its own engine world (the two-segment
//! foot of Table B.1 dropped on its volumetric pads) and prints the pad loads as it
//! settles.
//!
//! ```text
//! cargo run --release --example foot_drop            # headless, prints loads
//! cargo run --release --example foot_drop -- out.rrd # also records to Rerun
//! ```

use bevy::app::ScheduleRunnerPlugin;
use bevy::prelude::*;
use bevy::time::TimeUpdateStrategy;
use gaitlab::plugin::{GaitPlugin, GaitWorld, PadTelemetry};
use gaitlab::sim::dim3;

/// Simulated seconds to run.
const SECONDS: f64 = 1.0;

fn main() -> AppExit {
    let (world, _) = dim3::foot_drop_scene(0.03, false).expect("the Table B.1 foot is valid");
    let rrd = std::env::args().nth(1);
    let mut app = App::new();
    app.add_plugins(MinimalPlugins.set(ScheduleRunnerPlugin::run_loop(std::time::Duration::ZERO)))
        // Headless: 10 ms of game time per frame, ten engine steps, as fast as the CPU allows.
        .insert_resource(TimeUpdateStrategy::ManualDuration(std::time::Duration::from_millis(10)))
        // The app's own world: inserted before the plugin, it replaces the default one.
        .insert_resource(GaitWorld::from_world(world))
        .add_plugins(GaitPlugin::default())
        .add_systems(Update, report);
    #[cfg(feature = "rerun")]
    if let Some(path) = rrd {
        let rec =
            gaitlab::record::Recorder::to_file("gaitlab foot_drop example", std::path::Path::new(&path)).expect("can create the recording");
        app.insert_resource(Recording(rec)).add_systems(Update, record);
    }
    #[cfg(not(feature = "rerun"))]
    let _ = rrd;
    app.run()
}

fn report(mut telemetry: MessageReader<PadTelemetry>, gait: Res<GaitWorld>, mut exit: MessageWriter<AppExit>) {
    for t in telemetry.read() {
        let step = (t.time * 1000.0).round() as u64;
        if step.is_multiple_of(100) {
            let loads: Vec<String> = t.names.iter().zip(&t.pads).map(|(n, f)| format!("{n} {:6.2} N", f.normal_force.norm())).collect();
            let snapshot = gait.world.snapshot();
            let heights: Vec<String> = snapshot.bodies.iter().map(|b| format!("{} z={:.4}", b.name, b.pose.translation.z)).collect();
            println!("t = {:.2} s  {}  {}", t.time, loads.join("  "), heights.join("  "));
        }
        if t.time >= SECONDS {
            exit.write(AppExit::Success);
        }
    }
}

#[cfg(feature = "rerun")]
#[derive(Resource)]
struct Recording(gaitlab::record::Recorder);

#[cfg(feature = "rerun")]
fn record(gait: Res<GaitWorld>, rec: Res<Recording>) {
    if let Err(e) = rec.0.log_snapshot(&gait.world.snapshot()) {
        eprintln!("recording failed: {e}");
    }
}
