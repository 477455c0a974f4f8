//! Speed of the planar walker (issue 6): 1 kHz control steps of `urdf/sagittal11.urdf`
//! with the torso-tracking controller (Eqs. 5.44–5.70), its four volumetric pads and
//! Rapier, walking six steps on the SLIP (`WalkOptions::walk` at the default
//! `GaitSpec`: single stances with a computed-torque swing, touchdowns, double stances).
//!
//! * `walk/six_steps` — `walk::run` of the walk (3.8 s, model load included; the limit
//!   cycle is searched once per process and then reused, `control::gait`).
//! * `walk/setup` — baseline: the same run cut to one control step (model load, dynamics,
//!   gait, world), subtracted so that the summary reports the stepping alone.
//!
//! The summary prints steps per second, the split of a step between `Walker::control` and
//! `World::advance` (Rapier) timed in one loop, and one `walk-summary-json:` line;
//! `scripts/bench_walker_vs_mujoco.py` compares the step rate with MuJoCo's walker2d timed
//! in the same session.

use std::hint::black_box;
use std::time::{Duration, Instant};

use criterion::Criterion;
use gaitlab::control::gait::GaitSpec;
use gaitlab::control::walk::{self, WalkOptions, Walker};

fn main() {
    let full = WalkOptions::walk(GaitSpec::default(), 6).unwrap();
    let setup = WalkOptions { duration_s: full.dt, ..full.clone() };
    let steps = (full.duration_s / full.dt).round();
    let mut c = Criterion::default().sample_size(10).measurement_time(Duration::from_secs(8)).configure_from_args();
    let mut g = c.benchmark_group("walk");
    g.bench_function("six_steps", |b| b.iter(|| walk::run(black_box(&full)).unwrap()));
    g.bench_function("setup", |b| b.iter(|| walk::run(black_box(&setup)).unwrap()));
    g.finish();
    c.final_summary();

    // Interleaved: one full run and one setup per round, median of the per-round rates,
    // so that a change of machine load hits both alike.
    if std::env::args().any(|a| a == "--bench") && !std::env::args().any(|a| a == "--test" || a == "--list") {
        let time = |o: &WalkOptions| {
            let t = Instant::now();
            let s = walk::run(o).unwrap();
            assert!(!s.fell && s.stop_reason.is_none(), "the benchmarked run must not fail: {:?}", s.stop_reason);
            t.elapsed().as_secs_f64()
        };
        let mut rates: Vec<f64> = (0..7).map(|_| (steps - 1.0) / (time(&full) - time(&setup)).max(1e-9)).collect();
        rates.sort_by(f64::total_cmp);
        let rate = rates[rates.len() / 2];
        // The step split: the walker's control step (contact and spring passes, sensing,
        // control model) against the world's advance (Rapier), timed in the same loop.
        let (mut walker, mut world) = Walker::new(&full).unwrap();
        let (mut control, mut advance) = (Duration::ZERO, Duration::ZERO);
        for _ in 0..steps as usize {
            let t = Instant::now();
            let sample = walker.control(&mut world).unwrap();
            control += t.elapsed();
            assert!(sample.is_some(), "the benchmarked run must not fail");
            let t = Instant::now();
            world.advance().unwrap();
            advance += t.elapsed();
            walker.advanced();
        }
        let (c, a) = (control.as_secs_f64() / steps, advance.as_secs_f64() / steps);
        eprintln!(
            "\n== walk summary (this run) ==\nsagittal11 with controller and four pads: {rate:.0} steps/s ({:.1} µs/step), median of {} interleaved rounds",
            1e6 / rate,
            rates.len()
        );
        eprintln!("per step: Walker::control {:.1} µs, World::advance {:.1} µs (control / advance {:.2})", c * 1e6, a * 1e6, c / a);
        println!("walk-summary-json: {}", serde_json::json!({ "steps_per_s": rate, "rounds": rates, "control_s": c, "advance_s": a }));
    }
}
