//! Balance estimator benchmarks: one planar FPE solve; 3DFPE + capture point from a
//! 30-segment state (equivalent pendulum included); one Fig. 7.5 phase-portrait cell.

use criterion::{Criterion, criterion_group, criterion_main};
use gaitlab::balance::euler::EulerParams;
use gaitlab::balance::fpe::{FpeOptions, PlanarState, solve_planar_fpe};
use gaitlab::balance::fpe3d::{GroundPlane, fpe_3d};
use gaitlab::balance::pendulum::{Segment, equivalent_pendulum};
use gaitlab::balance::portrait::{PortraitSpec, classify_cell};
use gaitlab::balance::{M3, V3};
use std::hint::black_box;

fn segments() -> Vec<Segment> {
    (0..30)
        .map(|i| {
            let f = i as f64;
            Segment {
                mass: 1.0 + (f * 0.37).sin().abs() * 5.0,
                com: V3::new(0.05 * (f * 1.3).sin(), 0.1 * (f * 0.7).cos(), 0.1 + 0.05 * f),
                // Physical (principal moments obeying the triangle inequality, which the
                // estimator checks).
                inertia: M3::from_diagonal(&V3::new(0.05 + 0.01 * f, 0.05 + 0.01 * f, 0.02)),
                velocity: V3::new(0.9 + 0.01 * f, 0.05 * (f * 0.3).sin(), -0.02),
                angular_velocity: V3::new(0.1 * (f * 0.2).cos(), 0.3, -0.05 * f.sin()),
            }
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let opts = FpeOptions::default();
    let planar = PlanarState::from_angular_speed(75.0, 12.0, 1.0, 1.1, -0.1, 0.3, 9.81);
    c.bench_function("fpe_planar_solve", |b| b.iter(|| solve_planar_fpe(black_box(&planar), &opts).unwrap()));
    let segs = segments();
    let ground = GroundPlane::z_up();
    c.bench_function("fpe3d_capture_point_30_segments", |b| {
        b.iter(|| {
            let e = equivalent_pendulum(black_box(&segs)).unwrap();
            fpe_3d(&e.body_state(), &ground, 9.81, &opts).unwrap()
        })
    });
    let p = EulerParams::fig_7_5();
    let sim = PortraitSpec::fig_7_5(0.0).sim;
    // A region-3 cell: rolls over the top, rocks once, settles (the costly kind).
    c.bench_function("portrait_cell_region3", |b| b.iter(|| classify_cell(&p, black_box(0.3), black_box(-0.578), 0.0, 0.0, &sim).unwrap()));
}

criterion_group!(benches, bench);
criterion_main!(benches);
