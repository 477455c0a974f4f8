//! Euler pendulum (Sec. 7.1–7.3, App. C): independent world-frame Newton–Euler solve, Wight's
//! planar model (7.4–7.5), energy conservation and dissipation (7.15–7.17), rocking impact
//! (7.13, 7.18), stable regions (7.21, 7.27, 7.32) against simulation, and the 3DFPE line.

use gaitlab::balance::V3;
use gaitlab::balance::euler::{
    EulerParams, EulerState, SimOptions, Termination, angular_velocity, dynamics, energy, energy_rate, planar_alpha_dd,
    planar_normal_force, region1_margin, region2_alpha_dot_sq, region3_lower_alpha_dot_sq, rocking_energy_loss, rocking_impact,
    rocking_ratio, simulate, to_body_state, wight_alpha_dd,
};
use gaitlab::balance::fpe::FpeOptions;
use gaitlab::balance::fpe3d::fpe_3d;
use gaitlab::balance::portrait::fpe_line;
use nalgebra::Matrix3;

fn p75() -> EulerParams {
    EulerParams::fig_7_5()
}

fn st(alpha: f64, alpha_dot: f64, theta_dot: f64, beta_dot: f64) -> EulerState {
    EulerState { alpha, alpha_dot, theta_dot, beta_dot, ..EulerState::default() }
}

/// Newton–Euler in an inertial frame aligned with 1̂2̂3̂ at this instant, with the geometric
/// contact point `ρ(n) = c n + a ê(n)` (ê = unit of the downward vertical's part normal to the
/// body axis n) differentiated numerically along `ṅ = ω × n`. No use of C.2–C.13.
fn world_angular_acceleration(p: &EulerParams, s: &EulerState) -> V3 {
    let (sa, ca) = s.alpha.sin_cos();
    let up = V3::new(-ca, 0.0, -sa);
    let w = angular_velocity(s);
    let rho_of = |n: V3| {
        let n = n.normalize();
        let down = -up;
        let e = (down - n * down.dot(&n)).normalize();
        n * p.c + e * p.a
    };
    let n = V3::x();
    let hstep = 1e-6;
    let rho = rho_of(n);
    let rho_dot = (rho_of(n + w.cross(&n) * hstep) - rho_of(n - w.cross(&n) * hstep)) / (2.0 * hstep);
    let j = Matrix3::from_diagonal(&V3::new(p.j1, p.j2, p.j2));
    let m = p.mass;
    let k = j + (Matrix3::identity() * rho.norm_squared() - rho * rho.transpose()) * m;
    let rhs = -w.cross(&(j * w)) + rho.cross(&(-w.cross(&rho_dot) + up * p.gravity)) * m;
    k.lu().solve(&rhs).unwrap()
}

#[test]
fn rolling_equations_match_an_independent_newton_euler_solve() {
    let p = p75().frictionless();
    for s in [st(0.3, 0.5, 1.0, -0.7), st(0.05, -0.2, 4.0, 0.3), st(0.8, 1.2, -2.0, 1.5), st(0.2, 0.0, 5.0, 0.0)] {
        let d = dynamics(&p, &s).unwrap();
        let (sa, ca) = s.alpha.sin_cos();
        let (bd, ad, td) = (s.beta_dot, s.alpha_dot, s.theta_dot);
        // C.11 (checked by hand: derivative of C.9 with C.4–C.6).
        let wdot = V3::new(d.beta_dd, d.alpha_dd - bd * td * sa - td * td * sa * ca, -d.theta_dd * sa - 2.0 * ad * td * ca - bd * ad);
        let wd = world_angular_acceleration(&p, &s);
        assert!((wdot - wd).norm() < 1e-6 * wd.norm().max(1.0), "{s:?}: {wdot} vs {wd}");
    }
}

#[test]
fn planar_projection_equals_wights_model_7_4_7_5() {
    let p = p75().frictionless();
    for k in 0..40 {
        let alpha = 0.01 + 0.03 * k as f64;
        let d = dynamics(&p, &st(alpha, 0.0, 0.0, 0.0)).unwrap();
        assert!((d.alpha_dd - planar_alpha_dd(&p, alpha)).abs() < 1e-12);
        assert!((planar_alpha_dd(&p, alpha) - wight_alpha_dd(&p, alpha)).abs() < 1e-12);
        // α̇ adds no planar α̈ (pure rotation about a fixed contact point) and the contact force
        // matches the planar normal-force expression (Eq. 7.41).
        let d2 = dynamics(&p, &st(alpha, 0.7, 0.0, 0.0)).unwrap();
        assert!((d2.alpha_dd - d.alpha_dd).abs() < 1e-12);
        assert!(d2.beta_dd.abs() < 1e-12 && d2.theta_dd.abs() < 1e-12);
        let fz = planar_normal_force(&p, alpha, 0.7, d2.alpha_dd);
        assert!((d2.normal_force - fz).abs() < 1e-9 * fz.abs());
    }
}

#[test]
fn energy_is_conserved_without_losses_and_never_increases_with_them() {
    let opts = SimOptions { t_max: 2.0, record: true, alpha_fall: 1.3, ..SimOptions::default() };
    // 3D motion: spin, precession and tilt together.
    let s0 = st(0.15, 0.1, 2.0, -1.0);
    let p = p75().frictionless();
    let r = simulate(&p, &s0, &opts).unwrap();
    let u0 = energy(&p, &s0);
    let drift = r.samples.iter().map(|(_, _, u)| (u - u0).abs()).fold(0.0, f64::max);
    assert!(drift < 1e-7 * u0, "drift {drift}");
    assert!(r.samples.len() > 50);
    // With exaggerated rolling resistance and spin friction: U never increases (7.17) and
    // dU/dt along the trajectory equals the torque power τ·ω.
    let lossy = EulerParams { kappa: 0.05, mu_s: 0.2, ..p75() };
    let r = simulate(&lossy, &s0, &opts).unwrap();
    let mut decreased = 0.0;
    for w in r.samples.windows(3) {
        let ((t0, _, u0), (t1, s1, u1), (t2, _, u2)) = (w[0], w[1], w[2]);
        assert!(u1 <= u0 + 1e-9 * u0, "U rose by {}", u1 - u0);
        decreased += u0 - u1;
        // Central difference on a non-uniform grid vs the analytic rate at the middle sample.
        if t2 - t0 < 5e-3 {
            // Second-order central difference on the non-uniform grid.
            let (h0, h1) = (t1 - t0, t2 - t1);
            let fd = ((u2 - u1) / h1 * h0 + (u1 - u0) / h0 * h1) / (h0 + h1);
            let an = energy_rate(&lossy, &s1).unwrap();
            assert!(an <= 0.0);
            assert!((fd - an).abs() < 2e-3 * an.abs().max(1.0) + 1e-6, "t {t1}: fd {fd} an {an}");
        }
    }
    assert!(decreased > 0.1, "{decreased}");
}

#[test]
fn rocking_impact_conserves_momentum_and_loses_exactly_7_18() {
    let p = p75();
    for ad in [-0.05, -0.3, -1.1] {
        let before = st(0.0, ad, 0.0, 0.0);
        let after = rocking_impact(&p, &before).unwrap();
        assert!((after.alpha_dot - (-ad * rocking_ratio(&p))).abs() < 1e-12, "7.13");
        let du = energy(&p, &after) - energy(&p, &before);
        assert!((du - rocking_energy_loss(&p, ad)).abs() < 1e-10 * du.abs(), "{du} vs {}", rocking_energy_loss(&p, ad));
    }
    // And in simulation: a planar cell that rocks once has lost exactly 7.18 (no rolling
    // resistance so the impact is the only loss).
    let pf = p.frictionless();
    let s0 = st(0.05, -0.15, 0.0, 0.0);
    let r = simulate(&pf, &s0, &SimOptions { record: true, ..SimOptions::default() }).unwrap();
    assert_eq!(r.impacts, 1);
    let u_end = r.samples.last().unwrap().2;
    // α̇ just before the impact from energy: ½ I_p α̇² + m g c = U0.
    let ad1 = -((2.0 * (energy(&pf, &s0) - pf.mass * pf.gravity * pf.c)) / pf.pivot_inertia()).sqrt();
    let expected = energy(&pf, &s0) + rocking_energy_loss(&pf, ad1);
    assert!((u_end - expected).abs() < 1e-7 * expected, "{u_end} vs {expected}");
}

#[test]
fn region_1_is_the_energy_below_the_peak() {
    // 7.21 is 2 (m g √(a²+c²) − U) written out.
    let p = p75();
    for s in [st(0.05, 0.1, 0.3, -0.2), st(0.09, -0.3, 2.0, 0.5), st(0.02, 0.0, 5.0, 1.0)] {
        let lhs = 2.0 * (p.peak_potential() - energy(&p, &s));
        assert!((region1_margin(&p, &s) - lhs).abs() < 1e-9);
    }
}

fn classify(p: &EulerParams, alpha: f64, alpha_dot: f64) -> Termination {
    simulate(p, &st(alpha, alpha_dot, 0.0, 0.0), &SimOptions::default()).unwrap().termination
}

#[test]
fn regions_2_and_3_bound_the_simulated_outcomes() {
    // Without rolling resistance the planar bounds 7.27/7.33 and 7.32 are exact.
    let p = p75().frictionless();
    let ap = p.alpha_peak();
    // Region 2 (inside the foot, moving toward the flat position).
    for alpha in [0.02, 0.06, 0.09] {
        let ub = region2_alpha_dot_sq(&p, alpha).sqrt();
        assert_eq!(classify(&p, alpha, -ub * 0.995), Termination::Stable, "alpha {alpha}");
        assert_eq!(classify(&p, alpha, -ub * 1.005), Termination::Fallen, "alpha {alpha}");
    }
    // Region 3 (COM outside the foot): between 7.32 and 7.33.
    for alpha in [0.15, 0.3] {
        assert!(alpha > ap);
        let lb = region3_lower_alpha_dot_sq(&p, alpha).sqrt();
        let ub = region2_alpha_dot_sq(&p, alpha).sqrt();
        assert!(ub > lb);
        let mid = 0.5 * (lb + ub);
        assert_eq!(classify(&p, alpha, -mid), Termination::Stable, "alpha {alpha}");
        assert_eq!(classify(&p, alpha, -(lb - 0.01 * (ub - lb))), Termination::Fallen);
        assert_eq!(classify(&p, alpha, -(ub + 0.01 * (ub - lb))), Termination::Fallen);
    }
}

#[test]
fn fpe_line_is_the_region_3_lower_bound_when_not_turning() {
    // The pendulum already rotates about its contact point, so "the 3DFPE is the contact
    // point" means its energy exactly reaches the top: Eq. 7.32 with equality.
    let p = p75();
    let alphas = [0.15, 0.2, 0.3, 0.4];
    let line = fpe_line(&p, 0.0, 0.0, &alphas, (-1.5, 0.0), 60);
    assert_eq!(line.len(), alphas.len());
    for pt in line {
        let expect = -region3_lower_alpha_dot_sq(&p, pt[0]).sqrt();
        assert!((pt[1] - expect).abs() < 1e-8, "{pt:?} vs {expect}");
    }
}

#[test]
fn fpe_of_the_pendulum_turns_with_its_heading() {
    let p = p75();
    let s = st(0.25, -0.4, 0.8, 0.3);
    let (b0, g0, _) = to_body_state(&p, &s);
    let f0 = fpe_3d(&b0, &g0, p.gravity, &FpeOptions::default()).unwrap();
    let th = 1.1;
    let (b1, g1, _) = to_body_state(&p, &EulerState { theta: th, ..s });
    let f1 = fpe_3d(&b1, &g1, p.gravity, &FpeOptions::default()).unwrap();
    let rot = nalgebra::Rotation3::from_axis_angle(&V3::z_axis(), th);
    assert!((rot * f0.fpe.unwrap() - f1.fpe.unwrap()).norm() < 1e-12);
    assert!((rot * f0.capture_point - f1.capture_point).norm() < 1e-12);
    // The body state has the model's energy.
    let u = b0.energy(&g0, p.gravity);
    assert!((u - energy(&p, &s)).abs() < 1e-9 * u);
}

#[test]
fn bad_parameters_are_named() {
    let bad = EulerParams { a: -0.1, ..p75() };
    let e = simulate(&bad, &st(0.1, 0.0, 0.0, 0.0), &SimOptions::default()).unwrap_err();
    assert!(e.to_string().contains("a must be"), "{e}");
    let e = simulate(&p75(), &st(-0.1, 0.0, 0.0, 0.0), &SimOptions::default()).unwrap_err();
    assert!(e.to_string().contains("alpha"), "{e}");
}
