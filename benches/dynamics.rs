//! Cost of M(q) (CRBA) and C(q, v) (RNEA) per call versus dof count, on serial chains
//! of 6, 12, 24 and 30 revolute joints; compare each size with the 6-dof chain.

use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use gaitlab::dynamics::Dynamics;
use gaitlab::model::{Body, Joint, JointKind, Model, SpatialInertia};
use nalgebra::{DVector, Isometry3, Matrix3, Point3, Unit, Vector3};

fn chain(n: usize) -> Model {
    let bodies = (0..n)
        .map(|i| {
            // Cycle the axes so the chain is genuinely 3D.
            let axis = [Vector3::z(), Vector3::y(), Vector3::x()][i % 3];
            Body {
                name: format!("link{i}"),
                parent: if i == 0 { None } else { Some(i - 1) },
                joint: Joint::new(
                    format!("j{i}"),
                    JointKind::Revolute { axis: Unit::new_normalize(axis) },
                    Isometry3::translation(0.0, 0.0, if i == 0 { 0.0 } else { 0.3 }),
                ),
                inertia: SpatialInertia {
                    mass: 1.0,
                    com: Point3::new(0.01, 0.0, 0.15),
                    inertia_com: Matrix3::from_diagonal(&Vector3::new(0.01, 0.012, 0.003)),
                },
                shapes: vec![],
                pads: vec![],
                visuals: vec![],
                merged_frames: vec![],
            }
        })
        .collect();
    Model { name: format!("chain{n}"), bodies, warnings: vec![], source: format!("chain{n}") }
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("dynamics");
    for n in [6usize, 12, 24, 30] {
        let d = Dynamics::new(&chain(n)).unwrap();
        let q = DVector::from_fn(n, |i, _| 0.1 * i as f64 - 0.3);
        let v = DVector::from_fn(n, |i, _| 0.5 - 0.05 * i as f64);
        g.bench_with_input(BenchmarkId::new("mass_matrix_crba", n), &n, |b, _| b.iter(|| d.mass_matrix(black_box(&q)).unwrap()));
        g.bench_with_input(BenchmarkId::new("bias_forces_rnea", n), &n, |b, _| {
            b.iter(|| d.bias_forces(black_box(&q), black_box(&v)).unwrap())
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
