//! URDF load time: atlas_minimal_contact.urdf (30 revolute + 29 fixed joints) against
//! the generated humanoid3d (23 dof) and, as a baseline in the same run, XML parsing alone.
use criterion::{Criterion, criterion_group, criterion_main};
use gaitlab::model::*;
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let atlas = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/atlas_minimal_contact.urdf")).unwrap();
    let humanoid = generate(ModelKind::Humanoid3d, 1.8, 80.0).unwrap();
    let opts = LoadOptions::default();
    c.bench_function("sanitize_only_atlas", |b| b.iter(|| black_box(urdf::sanitize(black_box(&atlas)))));
    c.bench_function("load_atlas_30_joints", |b| b.iter(|| black_box(load_str(black_box(&atlas), &opts).unwrap())));
    c.bench_function("load_humanoid3d", |b| b.iter(|| black_box(load_str(black_box(&humanoid), &opts).unwrap())));
    c.bench_function("generate_humanoid3d", |b| b.iter(|| black_box(generate(ModelKind::Humanoid3d, 1.8, 80.0).unwrap())));
}

criterion_group!(benches, bench);
criterion_main!(benches);
