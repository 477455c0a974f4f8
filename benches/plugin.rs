//! The Bevy plugin's overhead over the plain stepping loop (issue 21: at most 5 %).
//!
//! * `plugin/plain/N` — N humanoid3d standing side by side in one world, each
//!   `Stepper::control`, then one `World::step`: 100 engine steps per iteration.
//! * `plugin/app/N` — the same N as `Character` entities (`Controller::Stand`) in a
//!   headless app whose update holds 100 ms of game time: 100 engine steps per `update`,
//!   with the plugin's commands, telemetry, write-back and interpolation.
//!
//! After the benchmarks the overhead is timed interleaved (rounds of one plain batch and
//! one app batch, the median of the per-round ratios) and printed: the ratio app/plain.

use std::time::Duration;

use bevy::prelude::*;
use bevy::time::TimeUpdateStrategy;
use criterion::{BenchmarkId, Criterion, Throughput};
use gaitlab::plugin::{Character, CharacterError, CharacterTelemetry, Controller, GaitPlugin, GaitWorld};
use gaitlab::sim::dim3;
use gaitlab::sim::{DEFAULT_DT, GroundKind};
use gaitlab::stepping::{Humanoid, Stepper, load_humanoid, standing_joints};
use nalgebra::Vector2;

const BATCH: u64 = 100;
const SPACING: f64 = 2.0;
const CROWDS: [usize; 2] = [1, 4];

fn plain(n: usize) -> (dim3::World, Vec<(Humanoid, Stepper)>) {
    let model = load_humanoid(None).unwrap();
    let mut world = dim3::World::new(DEFAULT_DT).unwrap();
    world.add_ground(GroundKind::HalfSpace);
    let humans = (0..n)
        .map(|i| {
            let h = Humanoid::spawn_at(&mut world, &model, standing_joints(), Vector2::new(0.0, SPACING * i as f64)).unwrap();
            let (q, _) = h.state(&world).unwrap();
            let mut s = Stepper::new(&h, &q).unwrap();
            s.params.max_steps = 0;
            (h, s)
        })
        .collect();
    (world, humans)
}

fn app(n: usize) -> App {
    let model = load_humanoid(None).unwrap();
    let mut app = App::new();
    app.add_plugins(MinimalPlugins)
        .add_plugins(TransformPlugin)
        .insert_resource(TimeUpdateStrategy::ManualDuration(Duration::from_millis(BATCH)))
        .add_plugins(GaitPlugin { max_steps_per_update: BATCH as u32, ..Default::default() });
    for i in 0..n {
        // Engine y is Bevy −z.
        app.world_mut()
            .spawn((Character::new(model.clone(), Controller::Stand), Transform::from_xyz(0.0, 0.0, -(SPACING * i as f64) as f32)));
    }
    app.update();
    app
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("plugin");
    g.sample_size(20).measurement_time(Duration::from_secs(8));
    for n in CROWDS {
        g.throughput(Throughput::Elements(BATCH * n as u64));
        let (mut world, mut humans) = plain(n);
        g.bench_with_input(BenchmarkId::new("plain", n), &n, |b, _| {
            b.iter(|| {
                for _ in 0..BATCH {
                    for (h, s) in humans.iter_mut() {
                        s.control(&mut world, h).unwrap();
                    }
                    world.step().unwrap();
                }
            })
        });
        let mut a = app(n);
        g.bench_with_input(BenchmarkId::new("app", n), &n, |b, _| {
            b.iter(|| {
                a.update();
            })
        });
        check(&mut a, n);
    }
    g.finish();
}

/// Every character still standing without error: the app did the plain loop's work.
fn check(a: &mut App, n: usize) {
    let gait = a.world().resource::<GaitWorld>();
    assert!(gait.error.is_none(), "{:?}", gait.error);
    let mut q = a.world_mut().query::<(&CharacterTelemetry, Option<&CharacterError>)>();
    let standing = q.iter(a.world()).filter(|(t, e)| e.is_none() && t.com.y > 0.8).count();
    assert_eq!(standing, n, "characters fell or stopped");
}

/// The overhead timed interleaved: rounds of one plain batch and one app batch, the
/// median of the per-round ratios (machine load changes between rounds cancel).
fn interleaved(n: usize, rounds: usize) -> f64 {
    let (mut world, mut humans) = plain(n);
    let mut a = app(n);
    let mut ratios = Vec::with_capacity(rounds);
    for _ in 0..rounds {
        let t = std::time::Instant::now();
        for _ in 0..BATCH {
            for (h, s) in humans.iter_mut() {
                s.control(&mut world, h).unwrap();
            }
            world.step().unwrap();
        }
        let plain_s = t.elapsed().as_secs_f64();
        let t = std::time::Instant::now();
        a.update();
        ratios.push(t.elapsed().as_secs_f64() / plain_s);
    }
    check(&mut a, n);
    ratios.sort_by(f64::total_cmp);
    ratios[rounds / 2]
}

/// The overhead, app over plain, per crowd, timed interleaved.
fn summary() {
    for n in CROWDS {
        let r = interleaved(n, 41);
        println!("plugin overhead, {n} humanoid(s): app/plain = {r:.3} ({:+.1} %), median of 41 interleaved rounds", 100.0 * (r - 1.0));
    }
}

fn main() {
    let mut c = Criterion::default().configure_from_args();
    bench(&mut c);
    c.final_summary();
    summary();
}
