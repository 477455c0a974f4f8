//! Recordings read back equal what the simulation computed, and load in
//! Rerun 0.36's own tools.
#![cfg(feature = "rerun")]

use gaitlab::record::Recorder;
use gaitlab::sim::dim2;

fn record_foot_drop(path: &std::path::Path) -> Vec<(f64, f64)> {
    let (mut world, _) = dim2::foot_drop_scene(0.01, false).unwrap();
    let rec = Recorder::to_file("gaitlab test", path).unwrap();
    let mut heel = Vec::new();
    for _ in 0..300 {
        world.step().unwrap();
        let s = world.snapshot();
        rec.log_snapshot(&s).unwrap();
        heel.push((s.time, s.pad_forces[0].normal_force.norm()));
    }
    rec.stream.flush_blocking().unwrap();
    heel
}

mod common {
    pub mod rrd;
}

use common::rrd::read_series;

#[test]
fn logged_series_equals_the_simulation() {
    let dir = std::env::temp_dir().join(format!("gaitlab-record-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("foot.rrd");
    let computed = record_foot_drop(&path);
    let read = read_series(&path, "/pads/normal_force_n/heel");
    assert_eq!(read.len(), computed.len());
    for ((t0, v0), (t1, v1)) in computed.iter().zip(&read) {
        assert!((t0 - t1).abs() < 1e-9);
        assert_eq!(v0, v1);
    }
    assert!(computed.iter().any(|(_, f)| *f > 0.0), "the heel must have landed");

    // Rerun's own CLI must accept the file (CI installs rerun-sdk==0.36.3).
    match std::process::Command::new("rerun").args(["rrd", "verify"]).arg(&path).output() {
        Ok(out) => assert!(out.status.success(), "rerun rrd verify: {}", String::from_utf8_lossy(&out.stderr)),
        Err(e) if std::env::var_os("GAITLAB_REQUIRE_RERUN_CLI").is_some() => panic!("rerun CLI required but not runnable: {e}"),
        Err(_) => eprintln!("note: `rerun` CLI not installed; skipped `rerun rrd verify`"),
    }
    std::fs::remove_dir_all(&dir).ok();
}
