//! The runner's joint read-out (`walk::read_state`) and torque actuation
//! against the dynamics module: one engine step of sagittal11 in the air under
//! known joint torques gives the accelerations of `Dynamics::forward_dynamics`.
use gaitlab::control::walk::{self, WalkOptions};
use gaitlab::sim::dim2::{World, spawn_model};
use nalgebra::DVector;

#[test]
fn engine_matches_dynamics_under_torque() {
    let o = WalkOptions::default();
    let (model, d, map) = walk::load_model(&o).unwrap();
    let mut start = walk::standing_start(&model, &d, 0.06, -0.5).unwrap();
    start.joints.insert("base_z".into(), 1.0);
    let mut world = World::new(1e-3).unwrap();
    spawn_model(&mut world, &model, &start).unwrap();
    let (q0, v0) = walk::read_state(&world, &d).unwrap();
    let names: Vec<String> = d.layout().slots.iter().map(|s| s.name.clone()).collect();
    eprintln!("{names:?}\nq0 {:?}", q0.as_slice());
    let mut tau = DVector::zeros(d.nv());
    for (k, name) in map.actuated.iter().enumerate() {
        let t = [10.0, -7.0, 3.0, -4.0, 6.0, 2.0][k];
        world.apply_joint_torque(name, t).unwrap();
        tau[d.joint_slot(name).unwrap().v_offset] = t;
    }
    world.spring_pass();
    let pass = d.passive_forces(&q0, &v0).unwrap();
    let a = d.forward_dynamics(&q0, &v0, &(tau + pass), &[]).unwrap();
    world.advance().unwrap();
    let (q1, v1) = walk::read_state(&world, &d).unwrap();
    for i in 0..d.nv() {
        eprintln!(
            "{:12} engine a {:10.4}  dyn a {:10.4}   dq/dt {:8.4} v1 {:8.4}",
            names[i],
            (v1[i] - v0[i]) / 1e-3,
            a[i],
            (q1[i] - q0[i]) / 1e-3,
            v1[i]
        );
    }
    for i in 0..d.nv() {
        assert!(((v1[i] - v0[i]) / 1e-3 - a[i]).abs() < 0.05 * a[i].abs().max(1.0), "{}", names[i]);
    }
}
