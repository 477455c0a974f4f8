//! A 3D walk's recording (`record::stepping::log_walk`) read back with Rerun's chunk store:
//! the swing's target as it is re-placed ends where the footstep lands, the 3DFPE of a
//! body walking forward lies ahead of its COM, and swinging arms' torques are plotted.
#![cfg(feature = "rerun")]

use gaitlab::record::Recorder;
use gaitlab::record::stepping::log_walk;
use gaitlab::stepping::walk::WalkCommand;
use gaitlab::stepping::walk::run::{Walk3dOptions, run_with};

mod common {
    pub mod rrd;
}

/// (time, position) of one points entity; `None` where it was cleared.
fn read_points(path: &std::path::Path, entity: &str) -> Vec<(f64, Option<[f32; 3]>)> {
    let component = rerun::Points3D::descriptor_positions().component;
    let mut out = Vec::new();
    common::rrd::for_each_chunk(path, entity, |chunk, times| {
        let values: Vec<Vec<[f32; 3]>> =
            chunk.iter_component::<rerun::components::Position3D>(component).map(|v| v.iter().map(|p| p.0.0).collect()).collect();
        let cleared = values.is_empty();
        for (i, t) in times.into_iter().enumerate() {
            let p = if cleared { None } else { values.get(i).and_then(|v| v.first().copied()) };
            out.push((t, p));
        }
    });
    out.sort_by(|a, b| a.0.total_cmp(&b.0));
    out
}

#[test]
fn a_recorded_walk_shows_where_each_swing_goes_and_the_fpe_ahead() {
    let dir = std::env::temp_dir().join(format!("gaitlab-record-walk3d-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("walk3d.rrd");
    let rec = Recorder::to_file("gaitlab test", &path).unwrap();
    let opts = Walk3dOptions { command: WalkCommand { speed: 0.8, ..WalkCommand::default() }, steps: 6, ..Walk3dOptions::default() };
    let summary = run_with(&opts, |world, h, w| log_walk(&rec, world, h, w).unwrap()).unwrap();
    rec.finish().unwrap();
    assert!(!summary.fell && summary.footsteps.len() >= 6);

    // The last target shown before each touchdown is the footstep's own target.
    let next = read_points(&path, "/world/steps/next");
    for f in &summary.footsteps {
        let before = next.iter().rev().find(|(t, p)| *t < f.time && p.is_some()).expect("a swing target before the touchdown");
        let p = before.1.unwrap();
        let d = ((f64::from(p[0]) - f.target[0]).powi(2) + (f64::from(p[1]) - f.target[1]).powi(2)).sqrt();
        assert!(d < 0.01, "touchdown at {:.3} s: target {:?}, last shown {:?}", f.time, f.target, p);
    }
    assert!(next.iter().any(|(_, p)| p.is_none()), "cleared outside the swings");

    // Walking forward along +x, the point to step to so as to stop lies ahead of the COM.
    let (fpe, com) = (read_points(&path, "/world/balance/fpe"), read_points(&path, "/world/balance/com_ground"));
    let at = |t: f64| com.iter().find(|(tc, _)| (tc - t).abs() < 1e-9).and_then(|(_, p)| *p);
    let walking = fpe.iter().filter(|(t, p)| *t > 2.0 && *t < summary.footsteps.last().unwrap().time && p.is_some());
    let mut n = 0;
    for (t, p) in walking {
        let (p, c) = (p.unwrap(), at(*t).expect("the COM logged with the FPE"));
        assert!(p[0] > c[0], "t = {t:.3}: FPE x {} behind the COM x {}", p[0], c[0]);
        n += 1;
    }
    assert!(n > 100, "the FPE was shown in {n} control steps of the walk");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_recorded_walk_with_swinging_arms_plots_their_shoulder_torques() {
    let dir = std::env::temp_dir().join(format!("gaitlab-record-walk3d-arms-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("walk3d-arms.rrd");
    let rec = Recorder::to_file("gaitlab test", &path).unwrap();
    let model = std::path::PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/urdf/humanoid3d-arms.urdf"));
    let opts = Walk3dOptions {
        model: Some(model),
        command: WalkCommand { speed: 0.8, ..WalkCommand::default() },
        steps: 3,
        ..Walk3dOptions::default()
    };
    let mut applied = Vec::new();
    run_with(&opts, |world, h, w| {
        log_walk(&rec, world, h, w).unwrap();
        let j = h.actuated.iter().position(|a| a.name == "shoulder_l").expect("a left shoulder");
        applied.push((world.time(), w.last_torques[j]));
    })
    .unwrap();
    rec.finish().unwrap();
    let series = common::rrd::read_series(&path, "/walk/torque/shoulder_l");
    assert_eq!(series.len(), applied.len(), "one sample per control step");
    for ((t, v), (ts, vs)) in series.iter().zip(&applied) {
        assert!((t - ts).abs() < 1e-6 && (v - vs).abs() <= 1e-6 * vs.abs().max(1.0), "{t}: {v} vs {ts}: {vs}");
    }
    assert!(applied.iter().any(|(_, v)| v.abs() > 1.0), "the shoulder works as the arm swings");
    std::fs::remove_dir_all(&dir).ok();
}
