//! Conservation laws under numerical integration (4th-order Runge–Kutta–Munthe-Kaas):
//! energy of passive systems, momentum in free flight, and the power balance.

#[path = "dynamics_support/mod.rs"]
mod support;

use gaitlab::dynamics::Dynamics;
use nalgebra::{DVector, Point3, Vector3};
use support::*;

/// Integrates the passive system (gravity and joint springs) and returns the largest
/// relative energy drift, relative to the energy scale `max |T|, |V|` along the run.
fn passive_energy_drift(d: &Dynamics, q0: DVector<f64>, v0: DVector<f64>, h: f64, steps: usize) -> f64 {
    let acc = |q: &DVector<f64>, v: &DVector<f64>, _t: f64| {
        let tau = d.passive_forces(q, v).unwrap();
        d.forward_dynamics(q, v, &tau, &[]).unwrap()
    };
    let e0 = energy(d, &q0, &v0);
    let (mut q, mut v) = (q0, v0);
    let (mut worst, mut scale) = (0.0f64, d.kinetic_energy(&q, &v).unwrap().abs());
    for k in 0..steps {
        (q, v) = rk4_step(d, &q, &v, k as f64 * h, h, &acc);
        worst = worst.max((energy(d, &q, &v) - e0).abs());
        scale = scale.max(d.kinetic_energy(&q, &v).unwrap());
    }
    worst / scale
}

#[test]
fn passive_double_pendulum_conserves_energy() {
    let d = Dynamics::new(&double_pendulum(&DP)).unwrap();
    let drift = passive_energy_drift(&d, DVector::from_column_slice(&[2.0, -1.0]), DVector::from_column_slice(&[0.5, 3.0]), 1e-3, 3000);
    eprintln!("planar double pendulum, 3 s, h = 1 ms: relative energy drift {drift:.2e}");
    assert!(drift < 1e-7, "drift {drift}");
    // 3D axes, offset inertias and joint springs.
    let d = Dynamics::new(&double_pendulum_3d(4.0)).unwrap();
    let drift = passive_energy_drift(&d, DVector::from_column_slice(&[1.2, -0.8]), DVector::from_column_slice(&[-2.0, 4.0]), 1e-3, 3000);
    eprintln!("3D double pendulum with springs, 3 s: relative energy drift {drift:.2e}");
    assert!(drift < 1e-7, "drift {drift}");
}

#[test]
fn passive_3d_floating_tree_conserves_energy() {
    // Free fall under gravity with joint springs: every joint kind is exercised.
    let d = Dynamics::new(&chain3d(3.0)).unwrap();
    let (q, v) = random_state(&d, 101, 2.0);
    let drift = passive_energy_drift(&d, q, v, 5e-4, 2000);
    eprintln!("3D floating tree with springs, 1 s, h = 0.5 ms: relative energy drift {drift:.2e}");
    assert!(drift < 1e-6, "drift {drift}");
}

/// Internal joint torques (none on the root), smooth in time.
fn internal_torque(d: &Dynamics, t: f64) -> DVector<f64> {
    let root = d.layout().slots[0].nv;
    DVector::from_fn(d.nv(), |k, _| if k < root { 0.0 } else { 0.2 * (3.0 * t + k as f64).sin() })
}

#[test]
fn free_flight_conserves_momentum_with_internal_torques() {
    let d = Dynamics::new(&chain3d(0.0)).unwrap().with_gravity(Vector3::zeros()).unwrap();
    let (mut q, mut v) = random_state(&d, 111, 1.5);
    let acc = |q: &DVector<f64>, v: &DVector<f64>, t: f64| d.forward_dynamics(q, v, &internal_torque(&d, t), &[]).unwrap();
    let o = Point3::new(0.3, -0.4, 1.1);
    let (p0, h0) = d.momentum_about(&q, &v, &o).unwrap();
    let hc0 = d.whole_body(&q, &v).unwrap().angular_momentum_com;
    let h = 5e-4;
    let (mut dp, mut dh, mut dhc, mut moved) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    let c0 = d.center_of_mass(&q).unwrap();
    for k in 0..2000 {
        (q, v) = rk4_step(&d, &q, &v, k as f64 * h, h, &acc);
        let (p, hh) = d.momentum_about(&q, &v, &o).unwrap();
        dp = dp.max((p - p0).norm());
        dh = dh.max((hh - h0).norm());
        dhc = dhc.max((d.whole_body(&q, &v).unwrap().angular_momentum_com - hc0).norm());
        moved = moved.max((d.center_of_mass(&q).unwrap() - c0 - p0 * (k as f64 + 1.0) * h / d.total_mass()).norm());
    }
    eprintln!(
        "free flight 1 s: |ΔP| {dp:.2e} (|P| {:.2}), |ΔH_o| {dh:.2e} (|H| {:.2}), |ΔH_com| {dhc:.2e}, COM off its straight line {moved:.2e} m",
        p0.norm(),
        h0.norm()
    );
    assert!(dp < 1e-9 * (1.0 + p0.norm()));
    assert!(dh < 1e-7 * (1.0 + h0.norm()));
    assert!(dhc < 1e-7 * (1.0 + hc0.norm()));
    assert!(moved < 1e-9);
    // The internal torques really did change the shape (the test is not vacuous).
    let (q_ref, _) = random_state(&d, 111, 1.5);
    assert!((d.difference(&q_ref, &q).unwrap().rows(6, d.nv() - 6)).amax() > 0.1);
}

#[test]
fn gravity_changes_linear_momentum_by_m_g_t() {
    let d = Dynamics::new(&chain3d(0.0)).unwrap();
    let (mut q, mut v) = random_state(&d, 121, 1.0);
    let acc = |q: &DVector<f64>, v: &DVector<f64>, t: f64| d.forward_dynamics(q, v, &internal_torque(&d, t), &[]).unwrap();
    let (p0, _) = d.momentum_about(&q, &v, &Point3::origin()).unwrap();
    let (h, n) = (5e-4, 1000);
    for k in 0..n {
        (q, v) = rk4_step(&d, &q, &v, k as f64 * h, h, &acc);
    }
    let (p1, _) = d.momentum_about(&q, &v, &Point3::origin()).unwrap();
    let expect = p0 + d.gravity() * d.total_mass() * (n as f64 * h);
    assert!((p1 - expect).norm() < 1e-9 * expect.norm(), "{p1} vs {expect}");
}

#[test]
fn planar_biped_in_flight_conserves_in_plane_momentum() {
    let d = Dynamics::new(&biped7()).unwrap().with_gravity(Vector3::zeros()).unwrap();
    let (mut q, mut v) = random_state(&d, 131, 1.5);
    let acc = |q: &DVector<f64>, v: &DVector<f64>, t: f64| d.forward_dynamics(q, v, &internal_torque(&d, t), &[]).unwrap();
    let o = Point3::new(0.2, 0.0, 0.5);
    let (p0, h0) = d.momentum_about(&q, &v, &o).unwrap();
    let h = 5e-4;
    for k in 0..2000 {
        (q, v) = rk4_step(&d, &q, &v, k as f64 * h, h, &acc);
    }
    let (p1, h1) = d.momentum_about(&q, &v, &o).unwrap();
    eprintln!("planar biped flight 1 s: ΔPx {:.1e}, ΔPz {:.1e}, ΔHy {:.1e}", p1.x - p0.x, p1.z - p0.z, h1.y - h0.y);
    assert!((p1.x - p0.x).abs() < 1e-9 && (p1.z - p0.z).abs() < 1e-9 && p1.y.abs() < 1e-12);
    assert!((h1.y - h0.y).abs() < 1e-7 * (1.0 + h0.y.abs()));
}

#[test]
fn power_balance_with_applied_torques() {
    // dE/dt = vᵀ τ along the motion driven by τ (E = kinetic + gravity energy).
    for (name, d) in [("chain3d", Dynamics::new(&chain3d(0.0)).unwrap()), ("biped7", Dynamics::new(&biped7()).unwrap())] {
        let (q, v) = random_state(&d, 141, 1.5);
        let tau = Rng::new(142).vec(d.nv(), 4.0);
        let a = d.forward_dynamics(&q, &v, &tau, &[]).unwrap();
        let h = 1e-5;
        // Second-order accurate trajectory points q(±h), v(±h).
        let state = |s: f64| {
            let qs = d.integrate(&q, &(&v + &a * (s / 2.0)), s).unwrap();
            (qs, &v + &a * s)
        };
        let (qp, vp) = state(h);
        let (qm, vm) = state(-h);
        let de = (energy(&d, &qp, &vp) - energy(&d, &qm, &vm)) / (2.0 * h);
        let power = v.dot(&tau);
        assert!((de - power).abs() < 1e-5 * (1.0 + power.abs()), "{name}: dE/dt {de} vs vᵀτ {power}");
    }
}
