//! Planar FPE (Eqs. 6.1–6.9, 6.17–6.20) and 3DFPE / capture point (Sec. 7.4), checked by
//! physics: an independent impact + inverted-pendulum simulation, a closed-form cubic, rotation
//! invariance, a full 3D momentum-conserving impact and finite differences.

use gaitlab::balance::fpe::{
    FpeOptions, FpeOutcome, NoStepReason, Perturbation, PlanarState, eq_6_8, finite_difference_sensitivities, sensitivities,
    solve_planar_fpe, solve_planar_fpe_perturbed,
};
use gaitlab::balance::fpe3d::{BodyState, GroundPlane, capture_point, fpe_3d};
use gaitlab::balance::{BalanceError, M3, V3};
use nalgebra::{Rotation3, Unit};

const G: f64 = 9.81;

fn step(s: &PlanarState) -> gaitlab::balance::PlanarFpe {
    match solve_planar_fpe(s, &FpeOptions::default()).unwrap() {
        FpeOutcome::Step(x) => x,
        FpeOutcome::NoStep(r) => panic!("expected a step, got {r}"),
    }
}

#[derive(Debug, PartialEq)]
enum Fate {
    FellForward,
    FellBack,
    Balanced { angle_from_top: f64, speed: f64 },
}

/// Independent model of Fig. 6.2: a planar rigid body (x forward, y up, counter-clockwise
/// positive) puts a rigid massless leg down at (x_foot, 0); the plastic impact conserves
/// angular momentum about the foot, computed here from the 2-D cross product; afterwards the
/// body is an inverted pendulum about the foot, integrated with RK4.
fn simulate_step(s: &PlanarState, x_foot: f64, t_end: f64) -> Fate {
    let (m, j, h) = (s.mass, s.inertia, s.height);
    let r = (-x_foot, h); // COM relative to the foot
    let omega_ccw = -s.spin / j; // forward pitch is clockwise
    let h_foot = j * omega_ccw + m * (r.0 * s.vz - r.1 * s.vx);
    let l2 = r.0 * r.0 + r.1 * r.1;
    let l = l2.sqrt();
    let io = j + m * l2;
    let mut th = r.1.atan2(r.0); // polar angle of the COM about the foot; upright = pi/2
    let mut thd = h_foot / io;
    let f = |th: f64| -m * s.gravity * l * th.cos() / io;
    let dt = 1e-4;
    let top = std::f64::consts::FRAC_PI_2;
    let mut t = 0.0;
    while t < t_end {
        let (k1a, k1b) = (thd, f(th));
        let (k2a, k2b) = (thd + 0.5 * dt * k1b, f(th + 0.5 * dt * k1a));
        let (k3a, k3b) = (thd + 0.5 * dt * k2b, f(th + 0.5 * dt * k2a));
        let (k4a, k4b) = (thd + dt * k3b, f(th + dt * k3a));
        th += dt / 6.0 * (k1a + 2.0 * k2a + 2.0 * k3a + k4a);
        thd += dt / 6.0 * (k1b + 2.0 * k2b + 2.0 * k3b + k4b);
        t += dt;
        if (th - top) * x_foot.signum() < 0.0 {
            return Fate::FellForward; // passed over the foot
        }
        if thd * x_foot.signum() > 0.0 {
            return Fate::FellBack; // stopped short and turned back
        }
    }
    Fate::Balanced { angle_from_top: (th - top).abs(), speed: thd.abs() }
}

fn states() -> Vec<PlanarState> {
    vec![
        PlanarState::from_angular_speed(75.0, 12.0, 1.0, 0.8, 0.0, 0.0, G),
        PlanarState::from_angular_speed(75.0, 12.0, 1.0, 1.3, -0.15, 0.4, G),
        PlanarState::from_angular_speed(60.0, 8.0, 0.9, 0.5, 0.1, -0.6, G),
        PlanarState::from_angular_speed(80.0, 14.0, 1.05, -0.9, -0.05, -0.2, G), // backward fall
    ]
}

#[test]
fn stepping_on_the_fpe_comes_to_rest_upright_fig_6_2() {
    for s in states() {
        let sol = step(&s);
        assert!(sol.x * s.vx > 0.0, "step is in the direction of motion: {sol:?}");
        match simulate_step(&s, sol.x, 3.0) {
            Fate::Balanced { angle_from_top, speed } => {
                assert!(angle_from_top < 1e-3, "{s:?}: {angle_from_top}");
                assert!(speed < 3e-3, "{s:?}: {speed}");
            }
            other => panic!("{s:?}: stepping on the FPE gave {other:?}"),
        }
        assert_eq!(simulate_step(&s, sol.x * 0.97, 3.0), Fate::FellForward, "{s:?} shorter step");
        assert_eq!(simulate_step(&s, sol.x * 1.03, 3.0), Fate::FellBack, "{s:?} longer step");
    }
}

#[test]
fn solution_is_a_root_of_eq_6_8_as_printed() {
    for s in states() {
        let sol = step(&s);
        let scale = 2.0 * s.mass * G * s.height;
        assert!(eq_6_8(&s, sol.phi).abs() < 1e-11 * scale, "{}", eq_6_8(&s, sol.phi));
        // Post-contact energy equals the peak potential energy m g L (Eq. 6.6–6.7).
        let peak = s.mass * G * sol.leg_length;
        assert!((sol.energy_after - peak).abs() < 1e-10 * peak);
        // θ̇2 of Eq. 6.5 written out.
        let (sp, cp) = sol.phi.sin_cos();
        let (m, h, j) = (s.mass, s.height, s.inertia);
        let th1 = s.spin / j;
        let th2 = (m * h * (s.vx * cp + s.vz * sp) * cp + j * th1 * cp * cp) / (m * h * h + j * cp * cp);
        assert!((th2 - sol.theta_dot_after).abs() < 1e-12 * th2.abs().max(1.0));
    }
}

/// Real root in (0, 1] of A c³ + B c² + C c + D = 0 by Cardano / trigonometric formulas.
fn cubic_root_in_unit(a: f64, b: f64, c: f64, d: f64) -> f64 {
    let (b, c, d) = (b / a, c / a, d / a);
    let p = c - b * b / 3.0;
    let q = 2.0 * b * b * b / 27.0 - b * c / 3.0 + d;
    let disc = q * q / 4.0 + p * p * p / 27.0;
    let roots: Vec<f64> = if disc > 0.0 {
        let sq = disc.sqrt();
        vec![(-q / 2.0 + sq).cbrt() + (-q / 2.0 - sq).cbrt()]
    } else {
        let r = (-p / 3.0).sqrt();
        let ang = (3.0 * q / (2.0 * p) * (-3.0 / p).sqrt()).clamp(-1.0, 1.0).acos() / 3.0;
        (0..3).map(|k| 2.0 * r * (ang - 2.0 * std::f64::consts::PI * k as f64 / 3.0).cos()).collect()
    };
    roots
        .into_iter()
        .map(|t| t - b / 3.0)
        .filter(|x| *x > 0.0 && *x <= 1.0 + 1e-12)
        .fold(f64::NAN, |best, x| if best.is_nan() || x > best { x } else { best })
}

#[test]
fn no_spin_no_vertical_velocity_matches_closed_form_cubic_in_3d() {
    // With H_com = 0 and v_z = 0, Eq. 6.8 becomes the cubic in c = cos φ
    // (m h² v² + 2 g h J) c³ − 2 g h J c² + 2 g h m h² c − 2 g h m h² = 0.
    let rot = Rotation3::from_axis_angle(&Unit::new_normalize(V3::new(0.3, -0.5, 0.8)), 0.7);
    let normal = rot * V3::z();
    let ground = GroundPlane::new(V3::new(0.2, -1.0, 0.4), normal).unwrap();
    for (speed, jdiag) in [(0.7, [11.0, 13.0, 3.0]), (1.6, [9.0, 9.5, 2.0]), (0.2, [12.0, 12.0, 12.0])] {
        let m = 70.0;
        let h = 0.97;
        let j_body = M3::from_diagonal(&V3::new(jdiag[0], jdiag[1], jdiag[2]));
        let j = rot.matrix() * j_body * rot.matrix().transpose();
        let dir = rot * V3::new(0.6, 0.8, 0.0);
        let com = ground.point + rot * V3::new(0.3, -0.2, 0.0) + normal * h;
        let state = BodyState { mass: m, com, com_velocity: dir * speed, inertia_about_com: j, angular_momentum_about_com: V3::zeros() };
        let r = fpe_3d(&state, &ground, G, &FpeOptions::default()).unwrap();
        let jp = r.w.dot(&(j * r.w));
        let c = cubic_root_in_unit(
            m * h * h * speed * speed + 2.0 * G * h * jp,
            -2.0 * G * h * jp,
            2.0 * G * h * m * h * h,
            -2.0 * G * h * m * h * h,
        );
        let x_closed = h * c.acos().tan();
        let gp = com - normal * h;
        let expected = gp + dir * x_closed;
        assert!((r.fpe.unwrap() - expected).norm() < 1e-9, "{:?} vs {expected:?}", r.fpe);
        assert!((r.u - dir).norm() < 1e-12);
        assert!(r.projection_error.abs() < 1e-12);
        // Capture point (7.50): v √(h/g) along the motion.
        assert!((r.capture_point - (gp + dir * speed * (h / G).sqrt())).norm() < 1e-12);
    }
}

fn random_state(seed: u64) -> BodyState {
    let mut x = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
    let mut rnd = move || {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        (x >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    let a = M3::new(rnd(), rnd(), rnd(), rnd(), rnd(), rnd(), rnd(), rnd(), rnd());
    // A physical inertia: tr(S) E − S of a positive definite second moment S (it obeys the
    // triangle inequality the estimator checks).
    let second_moment = a * a.transpose() * 3.0 + M3::identity() * 2.0;
    let j = M3::identity() * second_moment.trace() - second_moment;
    BodyState {
        mass: 70.0 + 10.0 * rnd(),
        com: V3::new(rnd(), rnd(), 1.0 + 0.1 * rnd()),
        com_velocity: V3::new(1.0 + 0.3 * rnd(), 0.4 * rnd(), 0.1 * rnd()),
        inertia_about_com: j,
        angular_momentum_about_com: V3::new(3.0 * rnd(), 3.0 * rnd(), 2.0 * rnd()),
    }
}

fn transform(s: &BodyState, rot: &Rotation3<f64>, pivot: &V3) -> BodyState {
    let r = rot.matrix();
    BodyState {
        mass: s.mass,
        com: pivot + r * (s.com - pivot),
        com_velocity: r * s.com_velocity,
        inertia_about_com: r * s.inertia_about_com * r.transpose(),
        angular_momentum_about_com: r * s.angular_momentum_about_com,
    }
}

#[test]
fn rotating_the_state_rotates_fpe_and_capture_point() {
    let ground = GroundPlane::z_up();
    for seed in 1..20u64 {
        let s = random_state(seed);
        let base = fpe_3d(&s, &ground, G, &FpeOptions::default()).unwrap();
        // About the vertical through an arbitrary pivot.
        for (k, angle) in [0.4, 2.0, -2.9].iter().enumerate() {
            let pivot = V3::new(0.5 * k as f64, -0.3, 0.0);
            let rot = Rotation3::from_axis_angle(&V3::z_axis(), *angle);
            let rs = transform(&s, &rot, &pivot);
            let r = fpe_3d(&rs, &ground, G, &FpeOptions::default()).unwrap();
            let map = |p: V3| pivot + rot * (p - pivot);
            match (base.fpe, r.fpe) {
                (Some(a), Some(b)) => assert!((map(a) - b).norm() < 1e-10, "seed {seed}"),
                (None, None) => {}
                other => panic!("seed {seed}: {other:?}"),
            }
            assert!((map(base.capture_point) - r.capture_point).norm() < 1e-10);
            assert!((rot * base.u - r.u).norm() < 1e-10);
            assert!((base.projection_error - r.projection_error).abs() < 1e-12);
        }
        // Any rigid re-orientation of the world, ground included.
        let rot = Rotation3::from_axis_angle(&Unit::new_normalize(V3::new(1.0, 2.0, -0.5)), 1.1);
        let pivot = V3::new(3.0, -1.0, 2.0);
        let g2 = GroundPlane::new(pivot + rot * (ground.point - pivot), rot * ground.normal).unwrap();
        let r = fpe_3d(&transform(&s, &rot, &pivot), &g2, G, &FpeOptions::default()).unwrap();
        if let (Some(a), Some(b)) = (base.fpe, r.fpe) {
            assert!((pivot + rot * (a - pivot) - b).norm() < 1e-10);
        }
        assert!((pivot + rot * (base.capture_point - pivot) - r.capture_point).norm() < 1e-10);
        assert!((base.height - r.height).abs() < 1e-12);
    }
}

#[test]
fn full_3d_impact_at_the_3dfpe_leaves_exactly_peak_energy() {
    // A 3D rigid body whose state lies in a vertical plane (plane normal a principal axis,
    // H_com along it, velocity in the plane) on tilted ground. Solve the 3D plastic impact
    // [J + m(|r|² I − r rᵀ)] ω₂ = H_p (Eq. 7.37) at the 3DFPE and check T₂ + V₂ = m g L.
    let rot = Rotation3::from_axis_angle(&Unit::new_normalize(V3::new(-0.2, 0.4, 0.9)), 0.5);
    let k = rot * V3::z();
    let ground = GroundPlane::new(V3::new(0.1, 0.2, -0.3), k).unwrap();
    let u = rot * V3::new(0.8, -0.6, 0.0);
    let w = k.cross(&u);
    // Principal axes u, w, k with distinct moments.
    let basis = M3::from_columns(&[u, w, k]);
    let j = basis * M3::from_diagonal(&V3::new(10.0, 13.0, 3.0)) * basis.transpose();
    for (vu, vz, spin) in [(0.9, 0.0, 0.0), (1.2, -0.2, 2.0), (0.6, 0.05, -1.5)] {
        let h = 1.02;
        let s = BodyState {
            mass: 72.0,
            com: ground.point + u * 0.3 + k * h,
            com_velocity: u * vu + k * vz,
            inertia_about_com: j,
            angular_momentum_about_com: w * spin,
        };
        let r = fpe_3d(&s, &ground, G, &FpeOptions::default()).unwrap();
        let p = r.fpe.expect("step");
        let rr = s.com - p;
        let hp = s.angular_momentum_about(&p);
        let kk = j + (M3::identity() * rr.norm_squared() - rr * rr.transpose()) * s.mass;
        let w2 = kk.lu().solve(&hp).unwrap();
        let t2 = 0.5 * w2.dot(&(kk * w2));
        let e2 = t2 + s.mass * G * h;
        let peak = s.mass * G * rr.norm();
        assert!((e2 - peak).abs() < 1e-9 * peak, "{e2} vs {peak}");
        assert!((r.energy_after.unwrap() - e2).abs() < 1e-9 * peak);
        // Post-impact rotation is about w only (the plane stays vertical, Eqs. 7.28–7.29).
        assert!((w2 - w * w2.dot(&w)).norm() < 1e-10 * w2.norm());
        assert!(r.projection_error.abs() < 1e-12);
        assert!(r.projection_error_at_contact.unwrap().abs() < 1e-12);
    }
}

#[test]
fn analytic_sensitivities_match_shrinking_finite_differences() {
    let opts = FpeOptions::default();
    // states()[2] is nearly balanced: a 1 % longer leg (9 mm) already asks for more climb
    // energy than it has, so the δ = 0.01 perturbed problem has no root; it is left out.
    for s in [states()[0], states()[1], states()[3]] {
        let sol = step(&s);
        let an = sensitivities(&s, &sol);
        let mut prev = [f64::INFINITY; 4];
        for delta in [1e-2, 1e-3, 1e-4] {
            let fd = finite_difference_sensitivities(&s, &opts, delta).unwrap();
            let errs = [
                ((fd.angular_momentum - an.angular_momentum) / an.angular_momentum).abs(),
                ((fd.inertia - an.inertia) / an.inertia).abs(),
                ((fd.leg_length - an.leg_length) / an.leg_length).abs(),
                ((fd.energy - an.energy) / an.energy).abs(),
            ];
            for i in 0..4 {
                // Forward differences converge at first order.
                assert!(errs[i] < prev[i] * 0.2 || errs[i] < 1e-7, "{s:?} delta {delta} term {i}: {errs:?} prev {prev:?}");
                prev[i] = errs[i];
            }
            if delta == 1e-4 {
                assert!(errs.iter().all(|e| *e < 1e-3), "{errs:?}");
            }
        }
    }
}

#[test]
fn sensitivity_predicts_the_perturbed_solution() {
    // A second, independent use of the perturbed solver: a small momentum gain ΔH moves the
    // FPE by ≈ ∂X/∂H ΔH; the remainder is second order.
    let s = states()[1];
    let sol = step(&s);
    let an = sensitivities(&s, &sol);
    for dh in [0.5, 0.25, 0.125] {
        let p = Perturbation { d_momentum: dh, ..Default::default() };
        let x = solve_planar_fpe_perturbed(&s, &p, &FpeOptions::default()).unwrap().step().unwrap().x;
        let rem = (x - sol.x - an.angular_momentum * dh).abs();
        assert!(rem < 0.02 * dh * an.angular_momentum.abs() * (dh / 0.5), "{rem}");
    }
}

#[test]
fn no_step_results_and_bad_input() {
    // Rising fast: the leg would have to pull.
    let rising = PlanarState::from_angular_speed(75.0, 12.0, 1.0, 0.5, 3.0, 0.0, G);
    let strict = FpeOptions { require_compressive_impact: true, ..FpeOptions::default() };
    match solve_planar_fpe(&rising, &strict).unwrap() {
        FpeOutcome::NoStep(NoStepReason::TensileContact { phi }) => assert!(phi.abs() > 0.0),
        other => panic!("{other:?}"),
    }
    // By default the FPE is still reported, flagged by a negative leg impulse.
    let lenient = step(&rising);
    assert!(lenient.impulse_along_leg < 0.0);
    // Too fast for the reach limit.
    let fast = PlanarState::from_angular_speed(75.0, 12.0, 1.0, 6.0, 0.0, 0.0, G);
    let opts = FpeOptions { phi_max: 0.5, ..FpeOptions::default() };
    assert_eq!(solve_planar_fpe(&fast, &opts).unwrap(), FpeOutcome::NoStep(NoStepReason::NoRootWithinReach { phi_max: 0.5 }));
    // At rest: step under the COM.
    let rest = PlanarState::from_angular_speed(75.0, 12.0, 1.0, 0.0, 0.0, 0.0, G);
    assert_eq!(step(&rest).phi, 0.0);
    // Errors name the value.
    let bad = PlanarState { mass: f64::NAN, ..rest };
    match solve_planar_fpe(&bad, &FpeOptions::default()) {
        Err(BalanceError::NonPositive { name, .. }) => assert_eq!(name, "mass"),
        other => panic!("{other:?}"),
    }
    let below = BodyState {
        mass: 70.0,
        com: V3::new(0.0, 0.0, -0.1),
        com_velocity: V3::zeros(),
        inertia_about_com: M3::identity(),
        angular_momentum_about_com: V3::zeros(),
    };
    assert!(matches!(fpe_3d(&below, &GroundPlane::z_up(), G, &FpeOptions::default()), Err(BalanceError::ComNotAboveGround { .. })));
    assert!(matches!(
        capture_point(&below, &GroundPlane { point: V3::zeros(), normal: V3::zeros() }, G),
        Err(BalanceError::ZeroVector { .. })
    ));
}

/// Eq. 7.48's plane spin, `(ŵᵀ J ŵ)(ω · ŵ)` with `ω = J⁻¹ H`, computed here from the state
/// (the plane normal from Eq. 7.43 directly), and the COM-momentum form `H · ŵ`.
fn spins_by_hand(s: &BodyState) -> (f64, f64) {
    let k = V3::z();
    let gp = V3::new(s.com.x, s.com.y, 0.0);
    let hgp = s.angular_momentum_about_com + (s.com - gp).cross(&(s.com_velocity * s.mass));
    let hh = hgp - k * hgp.dot(&k);
    let u = hh.cross(&k).normalize();
    let w = k.cross(&u);
    let omega = s.inertia_about_com.try_inverse().unwrap() * s.angular_momentum_about_com;
    (w.dot(&(s.inertia_about_com * w)) * omega.dot(&w), s.angular_momentum_about_com.dot(&w))
}

#[test]
fn the_plane_spin_is_eq_7_48_by_default_and_the_momentum_form_on_request() {
    use gaitlab::balance::PlaneSpin;
    let momentum = FpeOptions { plane_spin: PlaneSpin::ComMomentum, ..FpeOptions::default() };
    let mut differed = 0;
    for seed in 1..20u64 {
        let s = random_state(seed);
        let (eq_7_48, com_momentum) = spins_by_hand(&s);
        let a = fpe_3d(&s, &GroundPlane::z_up(), G, &FpeOptions::default()).unwrap();
        let b = fpe_3d(&s, &GroundPlane::z_up(), G, &momentum).unwrap();
        assert!((a.planar.spin - eq_7_48).abs() < 1e-9 * (1.0 + eq_7_48.abs()), "seed {seed}: {} vs {eq_7_48}", a.planar.spin);
        assert!((b.planar.spin - com_momentum).abs() < 1e-9 * (1.0 + com_momentum.abs()), "seed {seed}");
        // ε = 1 − cos and the out-of-plane fraction sin describe one angle.
        let (cos, sin) = (1.0 - a.projection_error, a.projection_error_sin);
        assert!((cos * cos + sin * sin - 1.0).abs() < 1e-12, "seed {seed}");
        if (eq_7_48 - com_momentum).abs() > 1e-6 {
            differed += 1;
        }
    }
    // With random tensors the plane normal is no principal axis and the forms differ.
    assert!(differed > 10, "{differed}");
}

#[test]
fn both_plane_spins_agree_when_the_plane_normal_is_a_principal_axis() {
    use gaitlab::balance::PlaneSpin;
    // Velocity along x and spin about y: the plane normal is y, a principal axis of J.
    let s = BodyState {
        mass: 75.0,
        com: V3::new(0.0, 0.0, 1.0),
        com_velocity: V3::new(0.7, 0.0, 0.05),
        inertia_about_com: M3::from_diagonal(&V3::new(12.0, 13.0, 3.0)),
        angular_momentum_about_com: V3::new(0.0, 2.6, 0.0),
    };
    let a = fpe_3d(&s, &GroundPlane::z_up(), G, &FpeOptions::default()).unwrap();
    let b = fpe_3d(&s, &GroundPlane::z_up(), G, &FpeOptions { plane_spin: PlaneSpin::ComMomentum, ..FpeOptions::default() }).unwrap();
    assert!((a.w - V3::y()).norm() < 1e-12, "{}", a.w);
    assert!((a.planar.spin - b.planar.spin).abs() < 1e-12 && (a.planar.spin - 2.6).abs() < 1e-12);
    assert_eq!(a.step().unwrap().phi, b.step().unwrap().phi);
}

/// Millard's own implementations (RBDL's balance addon, `addons/balance/tests/
/// testBalanceToolkit.cc`, and mjhmilla/fpe3d's `main_testFpe3d.m`) test the 3DFPE on one
/// sit-to-stand state (Sloot et al. 2020, participant E01, `sts_0002_Chest.c3d`,
/// t = 1.4667 s); their published expected values, fully converged, are the references
/// here. The thesis's Eq. 7.48 reproduces them; the COM-momentum spin misses φ by 4.8e-5,
/// twice RBDL's own 2.4e-5 tolerance.
#[test]
// The published values, digit for digit as printed there.
#[allow(clippy::excessive_precision)]
fn the_3dfpe_matches_millards_published_implementation_on_a_sit_to_stand_state() {
    use gaitlab::balance::PlaneSpin;
    #[rustfmt::skip]
    let jc = M3::new(
        5.165410000000000e+00, 5.842000000000000e-02, 4.450500000000000e-01,
        5.842000000000000e-02, 6.110220000000000e+00, -1.848600000000000e-01,
        4.450500000000000e-01, -1.848600000000000e-01, 2.099090000000000e+00,
    );
    let s = BodyState {
        mass: 100.0,
        com: V3::new(6.003900000000000e-01, 2.167700000000000e-01, 5.957600000000000e-01),
        com_velocity: V3::new(3.020800000000000e-01, 2.088000000000000e-02, 2.757000000000000e-02),
        inertia_about_com: jc,
        angular_momentum_about_com: V3::new(-2.005000000000000e-02, 6.268060000000000e+00, -8.467000000000000e-02),
    };
    let r = fpe_3d(&s, &GroundPlane::z_up(), G, &FpeOptions::default()).unwrap();
    let step = r.step().expect("a step");
    assert!((step.phi - 1.551340426396078e-01).abs() < 1e-10, "phi {}", step.phi);
    let fpe = r.fpe.unwrap();
    assert!((fpe - V3::new(6.934351408607322e-01, 2.216168923704711e-01, 0.0)).norm() < 1e-10, "{fpe}");
    assert!((r.w - V3::new(-5.202130399910231e-02, 9.986459752736367e-01, 0.0)).norm() < 1e-12, "{}", r.w);
    assert!((r.u - V3::new(9.986459752736367e-01, 5.202130399910231e-02, 0.0)).norm() < 1e-12, "{}", r.u);
    assert!((r.planar.inertia - 6.101593200827201e+00).abs() < 1e-12, "{}", r.planar.inertia);
    // Their projection error is the out-of-plane fraction of H_GP (our `sin`).
    assert!((r.projection_error_sin - 3.484674002384912e-03).abs() < 1e-12, "{}", r.projection_error_sin);
    assert!((r.energy_after.unwrap() - 5.915445196560693e+02).abs() < 1e-7, "{:?}", r.energy_after);
    let momentum =
        fpe_3d(&s, &GroundPlane::z_up(), G, &FpeOptions { plane_spin: PlaneSpin::ComMomentum, ..FpeOptions::default() }).unwrap();
    // RBDL's tolerance, (π/4) 2⁻¹⁵: the momentum form falls outside it.
    let miss = (momentum.step().unwrap().phi - 1.551340426396078e-01).abs();
    assert!(miss > std::f64::consts::FRAC_PI_4 / 32768.0, "{miss}");
}
