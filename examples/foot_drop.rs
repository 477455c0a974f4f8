//! A user's own Bevy app: adds `GaitPlugin`, drops the two-segment foot of
//! Table B.1 on its volumetric pads, and prints the pad loads as it settles.
//!
//! ```text
//! cargo run --release --example foot_drop            # headless, prints loads
//! cargo run --release --example foot_drop -- out.rrd # also records to Rerun
//! ```

use bevy::app::ScheduleRunnerPlugin;
use bevy::prelude::*;
use bevy::time::TimeUpdateStrategy;
use gaitlab::plugin::{GaitPlugin, GaitSet, PadTelemetry, SimBody, Simulation};
use gaitlab::sim::dim3;

/// Simulated seconds to run.
const SECONDS: f64 = 1.0;

fn main() -> AppExit {
    let (world, _) = dim3::foot_drop_scene(0.03, false).expect("the Table B.1 foot is valid");
    let rrd = std::env::args().nth(1);
    let mut app = App::new();
    app.add_plugins(MinimalPlugins.set(ScheduleRunnerPlugin::run_loop(std::time::Duration::ZERO)))
        .add_plugins(GaitPlugin::default())
        // Headless: advance ten fixed steps per frame, as fast as the CPU allows.
        .insert_resource(TimeUpdateStrategy::FixedTimesteps(10))
        .insert_resource(Simulation::new(world))
        .add_systems(Startup, spawn_links)
        .add_systems(FixedUpdate, report.after(GaitSet::WriteBack));
    #[cfg(feature = "rerun")]
    if let Some(path) = rrd {
        let rec =
            gaitlab::record::Recorder::to_file("gaitlab foot_drop example", std::path::Path::new(&path)).expect("can create the recording");
        app.insert_resource(Recording(rec)).add_systems(FixedUpdate, record.after(GaitSet::WriteBack));
    }
    #[cfg(not(feature = "rerun"))]
    let _ = rrd;
    app.run()
}

/// The user's entities for the foot's two links; the plugin keeps their
/// `Transform`s in step with the engine.
fn spawn_links(mut commands: Commands) {
    commands.spawn((Name::new("hind foot"), SimBody("hind foot".into()), Transform::default()));
    commands.spawn((Name::new("forefoot"), SimBody("forefoot".into()), Transform::default()));
}

fn report(mut telemetry: MessageReader<PadTelemetry>, links: Query<(&Name, &Transform)>, mut exit: MessageWriter<AppExit>) {
    for t in telemetry.read() {
        let step = (t.time * 1000.0).round() as u64;
        if step.is_multiple_of(100) {
            let loads: Vec<String> = t.names.iter().zip(&t.pads).map(|(n, f)| format!("{n} {:6.2} N", f.normal_force.norm())).collect();
            let heights: Vec<String> = links.iter().map(|(n, tr)| format!("{n} z={:.4}", tr.translation.z)).collect();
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
fn record(sim: Res<Simulation>, rec: Res<Recording>) {
    if let Err(e) = rec.0.log_snapshot(&sim.world.snapshot()) {
        eprintln!("recording failed: {e}");
    }
}
