//! Speed of the 3D walker (issue 20): 1 kHz control steps of `urdf/humanoid3d.urdf`
//! walking at 1.0 m/s (capture-point placement, stance and swing control, pads, Rapier),
//! for 1 and 16 walkers in one world, against baselines timed in the same run:
//!
//! * `walk3d/step/N` — every walker's `Walker3d::control`, then one `World::step`.
//! * `walk3d/world_step/N` — baseline: the same walk, only `World::step` timed (contact
//!   pass, joint springs, Rapier), the controllers run untimed.
//!
//! Each sample walks on from where the last ended (the walkers are in steady walking
//! after 3 s, untimed). The summary, timed interleaved (control and world step of the same
//! steps), prints the controller's cost over Rapier's own step (issue 20's target: at most
//! a third) and the 16 walkers' real-time factor on this core (target ≥ 1).
//!
//! With `GAITLAB_WALK3D_SERVE=1` the binary instead reads `walk<N> <steps>` lines (N = 1 or
//! 16 walkers) from stdin and answers each with the seconds those steps took (control and
//! world step), so that `scripts/bench_humanoid_vs_mujoco.py --walk` can alternate it with
//! MuJoCo in one run.

use std::hint::black_box;
use std::time::{Duration, Instant};

use criterion::{BenchmarkId, Criterion};
use gaitlab::sim::dim3::World;
use gaitlab::sim::{DEFAULT_DT, GroundKind};
use gaitlab::stepping::walk::{WalkCommand, Walker3d};
use gaitlab::stepping::{Humanoid, load_humanoid, standing_joints};
use nalgebra::Vector2;

/// Walkers stand this far apart along y (m).
const SPACING: f64 = 2.0;

struct Walkers {
    world: World,
    walkers: Vec<(Humanoid, Walker3d)>,
}

impl Walkers {
    /// `n` humanoids walking at 1.0 m/s for 3 s.
    fn new(n: usize) -> Walkers {
        let model = load_humanoid(None).unwrap();
        let mut world = World::new(DEFAULT_DT).unwrap();
        world.add_ground(GroundKind::HalfSpace);
        let mut walkers = Vec::new();
        for i in 0..n {
            let h = Humanoid::spawn_at(&mut world, &model, standing_joints(), Vector2::new(0.0, i as f64 * SPACING)).unwrap();
            let (q, _) = h.state(&world).unwrap();
            let mut w = Walker3d::new(&h, &q).unwrap();
            w.command(WalkCommand { speed: 1.0, ..WalkCommand::default() }).unwrap();
            walkers.push((h, w));
        }
        let mut s = Walkers { world, walkers };
        for _ in 0..3000 {
            s.control();
            s.world.step().unwrap();
        }
        s
    }

    fn control(&mut self) {
        for (h, w) in &mut self.walkers {
            w.control(&mut self.world, h).unwrap();
            assert!(!w.fallen(), "a benchmarked walker fell");
        }
    }
}

/// Serve mode: `walk<N> <steps>` → seconds, one walking world per N kept between requests.
fn serve() {
    use std::io::{BufRead, Write};
    let mut worlds: std::collections::BTreeMap<usize, Walkers> = Default::default();
    let mut out = std::io::stdout();
    for line in std::io::stdin().lock().lines() {
        let line = line.unwrap();
        let mut it = line.split_whitespace();
        let parsed =
            (it.next().and_then(|w| w.strip_prefix("walk")?.parse::<usize>().ok()), it.next().and_then(|s| s.parse::<usize>().ok()));
        let (Some(n), Some(steps)) = parsed else {
            writeln!(out, "error: expected 'walk<N> <steps>', got '{line}'").unwrap();
            out.flush().unwrap();
            continue;
        };
        let s = worlds.entry(n).or_insert_with(|| Walkers::new(n));
        let start = Instant::now();
        for _ in 0..steps {
            s.control();
            s.world.step().unwrap();
        }
        writeln!(out, "{:.9}", start.elapsed().as_secs_f64()).unwrap();
        out.flush().unwrap();
    }
}

fn main() {
    if std::env::var_os("GAITLAB_WALK3D_SERVE").is_some() {
        serve();
        return;
    }
    let mut c = Criterion::default().sample_size(10).measurement_time(Duration::from_secs(4)).configure_from_args();
    let mut g = c.benchmark_group("walk3d");
    for n in [1, 16] {
        let mut s = Walkers::new(n);
        g.bench_with_input(BenchmarkId::new("step", n), &n, |b, _| {
            b.iter(|| {
                s.control();
                s.world.step().unwrap();
                black_box(s.world.time())
            })
        });
        let mut s = Walkers::new(n);
        g.bench_with_input(BenchmarkId::new("world_step", n), &n, |b, _| {
            b.iter_custom(|iters| {
                let mut t = Duration::ZERO;
                for _ in 0..iters {
                    s.control();
                    let start = Instant::now();
                    s.world.step().unwrap();
                    t += start.elapsed();
                    black_box(s.world.time());
                }
                t
            })
        });
    }
    g.finish();
    c.final_summary();

    if std::env::args().any(|a| a == "--bench") && !std::env::args().any(|a| a == "--test" || a == "--list") {
        for n in [1, 16] {
            let mut s = Walkers::new(n);
            let (mut control, mut step) = (Duration::ZERO, Duration::ZERO);
            let steps = 2000;
            for _ in 0..steps {
                let a = Instant::now();
                s.control();
                let b = Instant::now();
                s.world.step().unwrap();
                control += b - a;
                step += b.elapsed();
            }
            let per = (control + step).as_secs_f64() / steps as f64;
            println!(
                "walk3d {n} walker(s): {:.1} µs per 1 ms step ({:.2}× real time); controller {:.1} µs, world step {:.1} µs: controller / world step = {:.2}",
                per * 1e6,
                DEFAULT_DT / per,
                control.as_secs_f64() / steps as f64 * 1e6,
                step.as_secs_f64() / steps as f64 * 1e6,
                control.as_secs_f64() / step.as_secs_f64()
            );
        }
    }
}
