//! Mass matrix (CRBA), bias forces and inverse dynamics (RNEA), forward dynamics and
//! passive joint forces, against closed forms and independent formulations.

#[path = "dynamics_support/mod.rs"]
mod support;

use gaitlab::dynamics::{Dynamics, DynamicsError, ExternalWrench};
use gaitlab::model::JointKind;
use nalgebra::{DMatrix, DVector, Matrix3, Point3, Vector3};
use support::*;

fn all_models() -> Vec<(&'static str, Dynamics)> {
    vec![
        ("pendulum", Dynamics::new(&pendulum(2.0, 0.7, 0.1)).unwrap()),
        ("double_pendulum", Dynamics::new(&double_pendulum(&DP)).unwrap()),
        ("double_pendulum_3d", Dynamics::new(&double_pendulum_3d(0.0)).unwrap()),
        ("chain3d", Dynamics::new(&chain3d(0.0)).unwrap()),
        ("biped7", Dynamics::new(&biped7()).unwrap()),
    ]
}

#[test]
fn mass_matrix_is_symmetric_positive_definite() {
    for (name, d) in all_models() {
        for seed in 0..4 {
            let (q, _) = random_state(&d, seed, 1.0);
            let m = d.mass_matrix(&q).unwrap();
            let asym = (&m - m.transpose()).amax();
            assert!(asym < 1e-12 * (1.0 + m.amax()), "{name}: asymmetry {asym}");
            let lmin = m.clone().symmetric_eigenvalues().min();
            assert!(lmin > 1e-6, "{name}: smallest eigenvalue {lmin}");
        }
    }
}

#[test]
fn crba_equals_rnea_columns() {
    // M e_i = RNEA(q, v=0, a=e_i) − RNEA(q, 0, 0).
    for (name, d) in all_models() {
        let (q, _) = random_state(&d, 21, 1.0);
        let z = DVector::zeros(d.nv());
        let g = d.inverse_dynamics(&q, &z, &z, &[]).unwrap();
        let m = d.mass_matrix(&q).unwrap();
        for i in 0..d.nv() {
            let col = d.inverse_dynamics(&q, &z, &e(d.nv(), i), &[]).unwrap() - &g;
            let err = (col - m.column(i)).amax();
            assert!(err < 1e-11 * (1.0 + m.amax()), "{name}: column {i} differs by {err}");
        }
    }
}

/// `M = Σ J_cᵀ m J_c + J_ωᵀ I J_ω` and
/// `C = Σ J_cᵀ m (J̇_c v − g) + J_ωᵀ (I J̇_ω v + ω × I ω)` (virtual power, Kane's form)
/// with Jacobians and `J̇ v` from finite differences of forward kinematics: an
/// independent formulation of the equations of motion.
fn kane(d: &Dynamics, q: &DVector<f64>, v: &DVector<f64>) -> (DMatrix<f64>, DVector<f64>) {
    let segs = d.segment_states(q, v).unwrap();
    let poses = d.forward_kinematics(q).unwrap();
    let mut m = DMatrix::zeros(d.nv(), d.nv());
    let mut c = DVector::zeros(d.nv());
    for (b, s) in segs.iter().enumerate() {
        let com_b = poses[b].inverse() * s.com;
        let j = fd_frame_jacobian(d, q, b, &com_b);
        let (jc, jw) = (j.rows(0, 3).into_owned(), j.rows(3, 3).into_owned());
        let ii = DMatrix::from_column_slice(3, 3, s.inertia.as_slice());
        m += jc.transpose() * &jc * s.mass + jw.transpose() * &ii * &jw;
        let jdv = fd_jdot_v(d, q, v, b, &com_b);
        let ac = DVector::from_column_slice(&[jdv[0], jdv[1], jdv[2]]) - DVector::from_column_slice(d.gravity().as_slice());
        let aw = Vector3::new(jdv[3], jdv[4], jdv[5]);
        let w = s.angular_velocity;
        let nw = s.inertia * aw + w.cross(&(s.inertia * w));
        c += jc.transpose() * ac * s.mass + jw.transpose() * DVector::from_column_slice(nw.as_slice());
    }
    (m, c)
}

#[test]
fn crba_and_rnea_agree_with_an_independent_virtual_power_formulation() {
    for (name, d) in all_models() {
        for seed in [31, 32] {
            let (q, v) = random_state(&d, seed, 1.5);
            let (mk, ck) = kane(&d, &q, &v);
            let m = d.mass_matrix(&q).unwrap();
            let c = d.bias_forces(&q, &v).unwrap();
            let em = (&m - &mk).amax();
            let ec = (&c - &ck).amax();
            assert!(em < 1e-6 * (1.0 + m.amax()), "{name}: M error {em}");
            assert!(ec < 1e-5 * (1.0 + c.amax()), "{name}: C error {ec}");
        }
    }
}

#[test]
fn single_pendulum_closed_form() {
    // M = m l² + I_yy, C = m g l sin θ (no velocity terms for one joint).
    let (m, l, iyy) = (2.0, 0.7, 0.1);
    let d = Dynamics::new(&pendulum(m, l, iyy)).unwrap();
    for th in [-2.0, -0.3, 0.0, 0.5, 1.7, 3.0] {
        let q = DVector::from_element(1, th);
        let v = DVector::from_element(1, 1.3 * th + 0.4);
        let mm = d.mass_matrix(&q).unwrap()[(0, 0)];
        assert!((mm - (m * l * l + iyy)).abs() < 1e-14);
        let c = d.bias_forces(&q, &v).unwrap()[0];
        assert!((c - m * G * l * th.sin()).abs() < 1e-12, "θ = {th}: C = {c}");
        // Forward dynamics: θ̈ = −m g l sin θ / (m l² + I) for τ = 0.
        let a = d.forward_dynamics(&q, &v, &DVector::zeros(1), &[]).unwrap()[0];
        assert!((a + m * G * l * th.sin() / (m * l * l + iyy)).abs() < 1e-12);
    }
}

#[test]
fn planar_double_pendulum_closed_form() {
    let p = DP;
    let d = Dynamics::new(&double_pendulum(&p)).unwrap();
    let mut r = Rng::new(5);
    for _ in 0..5 {
        let (t1, t2, w1, w2) = (3.0 * r.next(), 3.0 * r.next(), 2.0 * r.next(), 2.0 * r.next());
        let q = DVector::from_column_slice(&[t1, t2]);
        let v = DVector::from_column_slice(&[w1, w2]);
        let c2 = t2.cos();
        let m11 = p.i1 + p.i2 + p.m1 * p.lc1.powi(2) + p.m2 * (p.l1.powi(2) + p.lc2.powi(2) + 2.0 * p.l1 * p.lc2 * c2);
        let m12 = p.i2 + p.m2 * (p.lc2.powi(2) + p.l1 * p.lc2 * c2);
        let m22 = p.i2 + p.m2 * p.lc2.powi(2);
        let m = d.mass_matrix(&q).unwrap();
        let mc = DMatrix::from_row_slice(2, 2, &[m11, m12, m12, m22]);
        assert!((&m - &mc).amax() < 1e-13, "M {m} vs {mc}");
        let h = p.m2 * p.l1 * p.lc2 * t2.sin();
        let g1 = p.m1 * G * p.lc1 * t1.sin() + p.m2 * G * (p.l1 * t1.sin() + p.lc2 * (t1 + t2).sin());
        let g2 = p.m2 * G * p.lc2 * (t1 + t2).sin();
        let cc = DVector::from_column_slice(&[-h * (2.0 * w1 * w2 + w2 * w2) + g1, h * w1 * w1 + g2]);
        let c = d.bias_forces(&q, &v).unwrap();
        assert!((&c - &cc).amax() < 1e-12, "C {c} vs {cc}");
    }
}

#[test]
fn gravity_forces_are_the_gradient_of_potential_energy() {
    for (name, d) in all_models() {
        let (q, _) = random_state(&d, 41, 1.0);
        let g = d.gravity_forces(&q).unwrap();
        let h = 1e-6;
        for k in 0..d.nv() {
            let vp = d.potential_energy(&d.integrate(&q, &e(d.nv(), k), h).unwrap()).unwrap();
            let vm = d.potential_energy(&d.integrate(&q, &e(d.nv(), k), -h).unwrap()).unwrap();
            let fd = (vp - vm) / (2.0 * h);
            assert!((g[k] - fd).abs() < 1e-6 * (1.0 + fd.abs()), "{name}: G[{k}] = {} vs {fd}", g[k]);
        }
    }
}

#[test]
fn velocity_terms_match_lagrange_equations_where_v_is_qdot() {
    // C − G = Ṁ v − ½ ∂(vᵀ M v)/∂q, by finite differences of M (coordinates with v = q̇).
    for (name, d) in
        [("double_pendulum_3d", Dynamics::new(&double_pendulum_3d(0.0)).unwrap()), ("biped7", Dynamics::new(&biped7()).unwrap())]
    {
        let (q, v) = random_state(&d, 51, 2.0);
        let h = 1e-6;
        let mdot_v = (d.mass_matrix(&(&q + &v * h)).unwrap() - d.mass_matrix(&(&q - &v * h)).unwrap()) * &v / (2.0 * h);
        let grad = DVector::from_fn(d.nv(), |k, _| {
            let tp = (v.transpose() * d.mass_matrix(&(&q + e(d.nv(), k) * h)).unwrap() * &v)[0];
            let tm = (v.transpose() * d.mass_matrix(&(&q - e(d.nv(), k) * h)).unwrap() * &v)[0];
            (tp - tm) / (2.0 * h)
        });
        let lag = mdot_v - grad * 0.5;
        let c = d.bias_forces(&q, &v).unwrap() - d.gravity_forces(&q).unwrap();
        let err = (&c - &lag).amax();
        assert!(err < 1e-6 * (1.0 + c.amax()), "{name}: velocity terms differ by {err}");
    }
}

#[test]
fn forward_and_inverse_dynamics_are_inverse() {
    for (name, d) in all_models() {
        let (q, v) = random_state(&d, 61, 1.0);
        let tau = Rng::new(62).vec(d.nv(), 5.0);
        let w = [ExternalWrench {
            body: d.num_bodies() - 1,
            force: Vector3::new(3.0, -2.0, 8.0),
            torque: Vector3::new(0.2, 0.1, -0.3),
            point: Point3::new(0.3, 0.1, 0.5),
        }];
        let a = d.forward_dynamics(&q, &v, &tau, &w).unwrap();
        let back = d.inverse_dynamics(&q, &v, &a, &w).unwrap();
        assert!((back - &tau).amax() < 1e-9, "{name}");
    }
}

#[test]
fn external_wrench_enters_through_the_jacobian_transpose() {
    let d = Dynamics::new(&chain3d(0.0)).unwrap();
    let (q, v) = random_state(&d, 71, 1.0);
    let a = Rng::new(72).vec(d.nv(), 2.0);
    let body = 3;
    let pw = Point3::new(0.4, -0.2, 0.3);
    let (f, n) = (Vector3::new(10.0, -4.0, 25.0), Vector3::new(1.0, 2.0, -0.5));
    let w = ExternalWrench { body, force: f, torque: n, point: pw };
    let pb = d.body_pose(&q, body).unwrap().inverse() * pw;
    let j = d.frame_jacobian(&q, body, &pb).unwrap();
    let jtw = j.rows(0, 3).transpose() * DVector::from_column_slice(f.as_slice())
        + j.rows(3, 3).transpose() * DVector::from_column_slice(n.as_slice());
    let with = d.inverse_dynamics(&q, &v, &a, &[w]).unwrap();
    let without = d.inverse_dynamics(&q, &v, &a, &[]).unwrap();
    assert!((without - with - jtw).amax() < 1e-11);
}

#[test]
fn passive_forces_are_springs_and_dampers_and_the_spring_energy_gradient() {
    let mut m = chain3d(7.0);
    for b in &mut m.bodies {
        b.joint.damping = 0.3;
    }
    let d = Dynamics::new(&m).unwrap();
    let (q, v) = random_state(&d, 81, 1.0);
    let tau = d.passive_forces(&q, &v).unwrap();
    let tau_spring = d.passive_forces(&q, &DVector::zeros(d.nv())).unwrap();
    // Damping part: −d v on every dof of a damped joint.
    let damp = &tau - &tau_spring;
    let base = d.layout().joint("base_joint").unwrap().nv;
    assert!((damp.rows(base, d.nv() - base) + v.rows(base, d.nv() - base) * 0.3).amax() < 1e-14);
    // Spring part: minus the gradient of the spring energy along each velocity direction.
    let h = 1e-6;
    for k in 0..d.nv() {
        let ep = d.spring_potential_energy(&d.integrate(&q, &e(d.nv(), k), h).unwrap()).unwrap();
        let em = d.spring_potential_energy(&d.integrate(&q, &e(d.nv(), k), -h).unwrap()).unwrap();
        let fd = -(ep - em) / (2.0 * h);
        assert!((tau_spring[k] - fd).abs() < 1e-6, "dof {k}: {} vs {fd}", tau_spring[k]);
    }
    // Revolute closed form: τ = −k θ.
    let s = d.layout().joint("hinge_joint").unwrap();
    assert!((tau_spring[s.v_offset] + 7.0 * q[s.q_offset]).abs() < 1e-14);
}

#[test]
fn bad_models_are_errors_naming_the_value() {
    let mut m = double_pendulum(&DP);
    m.bodies[1].inertia.mass = -1.0;
    match Dynamics::new(&m) {
        Err(DynamicsError::InvalidMass { body, value }) => assert_eq!((body.as_str(), value), ("lower", -1.0)),
        other => panic!("{other:?}"),
    }
    let mut m = double_pendulum(&DP);
    m.bodies[0].inertia.inertia_com = Matrix3::from_diagonal(&Vector3::new(0.1, -0.2, 0.1));
    assert!(matches!(Dynamics::new(&m), Err(DynamicsError::InvalidInertia { ref body, .. }) if body == "upper"));
    let mut m = double_pendulum(&DP);
    m.bodies[1].parent = Some(1);
    assert!(matches!(Dynamics::new(&m), Err(DynamicsError::BadTopology { index: 1, .. })));
    let mut m = double_pendulum(&DP);
    m.bodies[0].joint.kind = JointKind::Revolute { axis: nalgebra::Unit::new_unchecked(Vector3::new(f64::NAN, 0.0, 0.0)) };
    assert!(matches!(Dynamics::new(&m), Err(DynamicsError::InvalidJoint { ref joint, .. }) if joint == "upper_joint"));
    let m = gaitlab::model::Model { name: "empty".into(), bodies: vec![], warnings: vec![], source: "empty".into() };
    assert!(matches!(Dynamics::new(&m), Err(DynamicsError::EmptyModel)));
    // A massless moving leaf makes M singular: forward dynamics reports it.
    let mut m = double_pendulum(&DP);
    m.bodies[1].inertia.mass = 0.0;
    m.bodies[1].inertia.inertia_com = Matrix3::zeros();
    let d = Dynamics::new(&m).unwrap();
    let z = DVector::zeros(2);
    assert!(matches!(d.forward_dynamics(&z, &z, &z, &[]), Err(DynamicsError::MassMatrixNotPositiveDefinite)));
    let d = Dynamics::new(&double_pendulum(&DP)).unwrap();
    let w = ExternalWrench::force_at(5, Vector3::x(), Point3::origin());
    assert!(matches!(d.inverse_dynamics(&z, &z, &z, &[w]), Err(DynamicsError::BodyOutOfRange { index: 5, count: 2 })));
}
