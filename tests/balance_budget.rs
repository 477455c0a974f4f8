//! Error budget (7.56–7.60), change measures (6.16), orbital energy (7.61–7.62), leg stiffness
//! (7.54–7.55) and the capture-point spring (7.51), each against a simulation or closed form.

use gaitlab::balance::budget::{
    AssumptionChanges, LegSample, change_from_onset, error_budget, leg_stiffness_series, orbital_energy, orbital_energy_change,
    range_change,
};
use gaitlab::balance::fpe::{FpeOptions, Perturbation, PlanarState, sensitivities, solve_planar_fpe, solve_planar_fpe_perturbed};
use gaitlab::balance::fpe3d::{BodyState, GroundPlane, capture_leg_preload, capture_leg_stiffness, fpe_3d};
use gaitlab::balance::{BalanceError, M3, V3};

const G: f64 = 9.81;

#[test]
fn error_budget_predicts_the_resolved_shift() {
    // Each term A_x = ∂X/∂x Δx is the first-order shift of the FPE; re-solving the FPE with
    // all four changes applied moves it by ≈ ΣA_x (small changes, second-order remainder).
    let s = PlanarState::from_angular_speed(75.0, 12.0, 1.0, 1.1, -0.1, 0.3, G);
    let opts = FpeOptions::default();
    let sol = *solve_planar_fpe(&s, &opts).unwrap().step().unwrap();
    let sens = sensitivities(&s, &sol);
    let ch = AssumptionChanges { leg_length: 0.004, inertia: 0.1, energy: 1.5, angular_momentum: 0.8 };
    let b = error_budget(&sens, &ch).unwrap();
    let p = Perturbation { d_momentum: 0.8, d_inertia: 0.1, d_leg_length: 0.004, d_energy: 1.5 };
    let x = solve_planar_fpe_perturbed(&s, &p, &opts).unwrap().step().unwrap().x;
    let sum = b.a_l + b.a_j + b.a_tv + b.a_hp;
    assert!(((x - sol.x) - sum).abs() < 0.03 * sum.abs(), "{} vs {sum}", x - sol.x);
    let mse = (b.a_l.powi(2) + b.a_j.powi(2) + b.a_tv.powi(2) + b.a_hp.powi(2)).sqrt();
    assert!((b.a_mse - mse).abs() < 1e-15);
    // Signs: more momentum / energy → step further; longer leg at the top / more inertia → shorter.
    assert!(b.a_hp > 0.0 && b.a_tv > 0.0 && b.a_l < 0.0 && b.a_j < 0.0);
    let bad = AssumptionChanges { energy: f64::NAN, ..ch };
    assert!(matches!(error_budget(&sens, &bad), Err(BalanceError::NonFinite { name, .. }) if name == "changes.energy"));
}

#[test]
fn change_measures_of_eq_6_16() {
    let xs: Vec<f64> = (0..1001).map(|i| 2.0 + 0.5 * (i as f64 * 0.01).sin()).collect();
    // max − min of 0.5 sin over more than a period is 1.0.
    assert!((range_change(&xs).unwrap() - 1.0).abs() < 1e-4);
    // Largest signed deviation from the contact-onset value 10.0 is 8.5 - 10.0.
    let h = [10.0, 10.5, 11.0, 8.5, 10.2];
    assert_eq!(change_from_onset(&h).unwrap(), -1.5);
    assert!(matches!(range_change(&[]), Err(BalanceError::Empty { .. })));
}

/// LIP about a fixed COP: ẍ = (g/z) x with constant height (Kajita's linear pendulum).
fn lip(x0: V3, v0: V3, z: f64, t_end: f64, dt: f64) -> Vec<(V3, V3)> {
    let w2 = G / z;
    let mut x = x0;
    let mut v = v0;
    let mut out = vec![(x, v)];
    let mut t = 0.0;
    while t < t_end {
        let a = |x: V3| x * w2;
        let (k1x, k1v) = (v, a(x));
        let (k2x, k2v) = (v + k1v * (0.5 * dt), a(x + k1x * (0.5 * dt)));
        let (k3x, k3v) = (v + k2v * (0.5 * dt), a(x + k2x * (0.5 * dt)));
        let (k4x, k4v) = (v + k3v * dt, a(x + k3x * dt));
        x += (k1x + k2x * 2.0 + k3x * 2.0 + k4x) * (dt / 6.0);
        v += (k1v + k2v * 2.0 + k3v * 2.0 + k4v) * (dt / 6.0);
        t += dt;
        out.push((x, v));
    }
    out
}

#[test]
fn orbital_energy_is_conserved_by_the_lip_and_zero_at_the_capture_point() {
    let z = 0.95;
    let up = V3::z();
    let cop = V3::new(0.0, 0.0, 0.0);
    let traj = lip(V3::new(-0.2, 0.05, 0.0), V3::new(0.9, -0.1, 0.0), z, 1.0, 1e-4);
    let e0 = orbital_energy(&(traj[0].0 + up * z), &traj[0].1, &cop, &up, G, None).unwrap();
    for (x, v) in &traj {
        let e = orbital_energy(&(x + up * z), v, &cop, &up, G, None).unwrap();
        assert!((e - e0).abs() < 1e-10 * e0.abs().max(1.0));
    }
    // 3DFPE's capture point (7.50) for the same body: stepping there gives E_orb = 0 and the
    // LIP comes to rest over it.
    let state = BodyState {
        mass: 70.0,
        com: V3::new(0.3, -0.1, z),
        com_velocity: V3::new(0.7, 0.2, 0.0),
        inertia_about_com: M3::identity() * 10.0,
        angular_momentum_about_com: V3::zeros(),
    };
    let r = fpe_3d(&state, &GroundPlane::z_up(), G, &FpeOptions::default()).unwrap();
    let cap = r.capture_point;
    let e = orbital_energy(&state.com, &state.com_velocity, &cap, &up, G, None).unwrap();
    assert!(e.abs() < 1e-12, "{e}");
    let x0 = state.com - cap - up * z;
    let tr = lip(x0, state.com_velocity, z, 3.0, 1e-4);
    let (xe, ve) = tr.last().unwrap();
    assert!(xe.norm() < 2e-3 && ve.norm() < 7e-3, "{xe} {ve}");
    // Eq. 7.62.
    assert!((orbital_energy_change(2.0, 2.5).unwrap() - 0.25).abs() < 1e-15);
    assert!(matches!(orbital_energy_change(0.0, 1.0), Err(BalanceError::ZeroDenominator { .. })));
}

#[test]
fn capture_spring_keeps_the_lip_height() {
    // The leg force that keeps the COM at height h is F = m g l / h along the leg (its vertical
    // part is m g); its slope against compression is k_CAP = −m g / h (Eq. 7.51).
    let (m, h) = (70.0, 0.9);
    let force = |l: f64| m * G * l / h;
    let (l1, l2) = (1.1, 1.0);
    let k_fd = (force(l2) - force(l1)) / (l1 - l2);
    assert!((k_fd - capture_leg_stiffness(m, G, h).unwrap()).abs() < 1e-9);
    let lcap = 0.4;
    assert!((capture_leg_preload(m, G, h, lcap).unwrap() - force((lcap * lcap + h * h).sqrt())).abs() < 1e-9);
    assert!(capture_leg_stiffness(m, G, 0.0).is_err());
}

#[test]
fn leg_stiffness_recovers_a_simulated_spring_leg() {
    // Planar SLIP stance: point mass on a linear spring k, rest length L0, landing at L0.
    let (m, k, l0) = (70.0, 20_000.0, 1.0);
    let ang: f64 = 0.3;
    let mut r = V3::new(-l0 * ang.sin(), 0.0, l0 * ang.cos()); // COM relative to the foot (COP)
    let mut v = V3::new(1.2, 0.0, -0.2);
    let grf = |r: V3| r.normalize() * (k * (l0 - r.norm()));
    let acc = |r: V3| grf(r) / m - V3::z() * G;
    let dt = 1e-5;
    let mut samples = Vec::new();
    let cop = V3::new(0.3, 0.0, 0.0);
    for _ in 0..20_000 {
        samples.push(LegSample { com: cop + r, cop, grf: grf(r) });
        let (k1r, k1v) = (v, acc(r));
        let (k2r, k2v) = (v + k1v * (0.5 * dt), acc(r + k1r * (0.5 * dt)));
        let (k3r, k3v) = (v + k2v * (0.5 * dt), acc(r + k2r * (0.5 * dt)));
        let (k4r, k4v) = (v + k3v * dt, acc(r + k3r * dt));
        r += (k1r + k2r * 2.0 + k3r * 2.0 + k4r) * (dt / 6.0);
        v += (k1v + k2v * 2.0 + k3v * 2.0 + k4v) * (dt / 6.0);
        if r.norm() >= l0 {
            break;
        }
    }
    let est = leg_stiffness_series(&samples).unwrap();
    assert!((est.rest_length - l0).abs() < 1e-12);
    assert!(((est.mean - k) / k).abs() < 1e-6, "{}", est.mean);
    assert!(est.std_dev / k < 1e-5);
    assert!(est.stiffness[0].is_none()); // uncompressed at touchdown
}
