//! Contact costs, as ratios within one run: one force-law evaluation, the
//! contact pass of the two-segment foot, and a whole 1 kHz step of the foot
//! with volumetric pads versus the same scene on Rapier's rigid contacts.
//! The foundation's target: the volumetric pass is at most 10 % of a step.

use criterion::{Criterion, criterion_group, criterion_main};
use gaitlab::contact::{ContactLaw, ContactPoint, VolumetricPad, evaluate};
use gaitlab::model::foot::TwoSegmentFoot;
use gaitlab::sim::{GroundKind, dim3};
use nalgebra::{Point3, Vector3};
use std::hint::black_box;

/// The Table B.1 foot resting on flat ground (pad damping raised so it settles
/// in a few seconds; the law's cost does not depend on it).
fn settled_foot(rigid: bool) -> dim3::World {
    let mut foot = TwoSegmentFoot::table_b1();
    foot.heel_pad.damping = 2.0;
    foot.forefoot_pad.damping = 2.0;
    let mut world = dim3::World::new(1e-3).unwrap();
    world.add_ground(GroundKind::HalfSpace);
    let tarsal = Point3::new(0.0, 0.0, 0.002 + foot.heel_pad.radius - foot.heel.z);
    dim3::add_two_segment_foot(&mut world, &foot, tarsal, rigid).unwrap();
    for _ in 0..4000 {
        world.step().unwrap();
    }
    assert!(rigid || world.pad_forces().iter().all(|f| f.depth > 0.0), "both pads must be loaded");
    world
}

fn benches(c: &mut Criterion) {
    let law = ContactLaw::Volumetric(VolumetricPad::HEEL);
    let point = ContactPoint {
        center: Point3::new(0.0, 0.0, 0.04),
        normal: Vector3::z_axis(),
        depth: 0.006,
        velocity: Vector3::new(0.01, 0.0, -0.1),
        angular_velocity: Vector3::new(0.0, 1.0, 0.5),
    };
    c.bench_function("force law, one pad", |b| b.iter(|| evaluate(black_box(&law), black_box(&point))));

    let mut world = settled_foot(false);
    c.bench_function("contact pass, two-segment foot", |b| {
        b.iter(|| {
            world.contact_pass();
            // Forces accumulate until the next step clears them; clear here too.
            for (_, rb) in world.physics.bodies.iter_mut() {
                rb.reset_forces(false);
                rb.reset_torques(false);
            }
        })
    });
    let mut world = settled_foot(false);
    c.bench_function("step, foot on volumetric pads", |b| b.iter(|| world.step().unwrap()));
    let mut world = settled_foot(true);
    c.bench_function("step, foot on rigid contacts", |b| b.iter(|| world.step().unwrap()));
}

criterion_group!(contact, benches);
criterion_main!(contact);
