//! One 1 kHz step of `urdf/humanoid3d.urdf` standing on its six pads (held by
//! joint PD servos) versus the contact pass of the same world alone, reported
//! as a ratio measured within one run.

use std::hint::black_box;
use std::time::Instant;

use criterion::{Criterion, criterion_group, criterion_main};
use gaitlab::model::{LoadOptions, StartPose, load_file, lowest_pad_z};
use gaitlab::sim::{GroundKind, dim3};
use nalgebra::Isometry3;

/// PD gains of the posture servos (N m/rad, N m s/rad), target zero pose.
const KP: f64 = 400.0;
const KD: f64 = 4.0;

/// The humanoid spawned with its lowest pad touching flat ground, after 0.5 s
/// of settling under the servos; also its actuated joint names.
fn standing() -> (dim3::World, Vec<String>) {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/urdf/humanoid3d.urdf");
    let model = load_file(path, &LoadOptions::default()).unwrap();
    let lift = -lowest_pad_z(&model).expect("humanoid3d has pads");
    let start = StartPose { base: Isometry3::translation(0.0, 0.0, lift), ..StartPose::default() };
    let mut world = dim3::World::new(1e-3).unwrap();
    world.add_ground(GroundKind::HalfSpace);
    let robot = dim3::spawn_model(&mut world, &model, &start).unwrap();
    let joints: Vec<String> = world.robots[robot]
        .joints
        .iter()
        .map(|&j| &world.joints[j])
        .filter(|j| j.effort.is_some_and(|e| e > 0.0))
        .map(|j| j.name.clone())
        .collect();
    for _ in 0..500 {
        step(&mut world, &joints);
    }
    let pelvis = world.robot_body_pose(robot, 0).unwrap().translation.z;
    let loaded = world.pad_forces().iter().filter(|f| f.depth > 0.0).count();
    eprintln!("humanoid3d after 0.5 s: pelvis at {pelvis:.3} m (start {lift:.3} m), {loaded} of 6 pads loaded");
    (world, joints)
}

fn step(world: &mut dim3::World, joints: &[String]) {
    for j in joints {
        world.servo_joint(j, 0.0, KP, KD).unwrap();
    }
    world.step().unwrap();
}

fn contact_only(world: &mut dim3::World) {
    world.contact_pass();
    // Forces accumulate until the next step clears them; clear here too.
    for (_, rb) in world.physics.bodies.iter_mut() {
        rb.reset_forces(false);
        rb.reset_torques(false);
    }
}

fn benches(c: &mut Criterion) {
    let (mut world, joints) = standing();
    c.bench_function("humanoid3d, one 1 kHz step with servos", |b| b.iter(|| step(black_box(&mut world), &joints)));
    let (mut world, _) = standing();
    c.bench_function("humanoid3d, contact pass alone", |b| b.iter(|| contact_only(black_box(&mut world))));

    // The ratio, timed back to back on the same state (the steps also advance it).
    let (mut world, joints) = standing();
    let n = 2000;
    let t = Instant::now();
    for _ in 0..n {
        contact_only(&mut world);
    }
    let pass = t.elapsed().as_secs_f64() / n as f64;
    let t = Instant::now();
    for _ in 0..n {
        step(&mut world, &joints);
    }
    let whole = t.elapsed().as_secs_f64() / n as f64;
    eprintln!("humanoid3d: step {:.1} µs, contact pass {:.2} µs, contact pass / step = {:.3}", whole * 1e6, pass * 1e6, pass / whole);
}

criterion_group!(humanoid, benches);
criterion_main!(humanoid);
