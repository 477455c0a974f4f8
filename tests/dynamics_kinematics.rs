//! State layout, integration on the configuration manifold, forward kinematics,
//! Jacobians and `J̇ v`, checked against closed forms and finite differences.

#[path = "dynamics_support/mod.rs"]
mod support;

use gaitlab::dynamics::{Dynamics, DynamicsError, JointType, planar_axes};
use nalgebra::{DVector, Point3, UnitQuaternion, Vector3};
use support::*;

#[test]
fn layout_of_every_joint_kind() {
    let d = Dynamics::new(&chain3d(0.0)).unwrap();
    let l = d.layout();
    let expect = [
        ("base_joint", JointType::Floating, 0, 7, 0, 6),
        ("ball_joint", JointType::Spherical, 7, 4, 6, 3),
        ("hinge_joint", JointType::Revolute, 11, 1, 9, 1),
        ("slider_joint", JointType::Prismatic, 12, 1, 10, 1),
        ("plane_joint", JointType::Planar, 13, 3, 11, 3),
        ("tip_joint", JointType::Revolute, 16, 1, 14, 1),
    ];
    for (name, kind, qo, nq, vo, nv) in expect {
        let s = l.joint(name).unwrap();
        assert_eq!((s.kind, s.q_offset, s.nq, s.v_offset, s.nv), (kind, qo, nq, vo, nv), "{name}");
    }
    assert_eq!((d.nq(), d.nv()), (17, 15));
    let q0 = d.neutral_configuration();
    // Identity quaternions stored (x, y, z, w).
    assert_eq!(q0.rows(3, 4).as_slice(), &[0.0, 0.0, 0.0, 1.0]);
    assert_eq!(q0.rows(7, 4).as_slice(), &[0.0, 0.0, 0.0, 1.0]);
}

#[test]
fn planar_axes_follow_the_documented_rule() {
    let (a, b) = planar_axes(&unit(0.0, 1.0, 0.0));
    assert!((a - Vector3::x()).norm() < 1e-15 && (b - Vector3::z()).norm() < 1e-15);
    let (a, b) = planar_axes(&unit(0.0, 0.0, 1.0));
    assert!((a - Vector3::x()).norm() < 1e-15 && (b - Vector3::y()).norm() < 1e-15);
    let (a, b) = planar_axes(&unit(1.0, 0.0, 0.0));
    assert!((a - Vector3::y()).norm() < 1e-15 && (b - Vector3::z()).norm() < 1e-15);
    let n = unit(0.3, -0.5, 0.8);
    let (a, b) = planar_axes(&n);
    assert!(a.dot(&n).abs() < 1e-12 && b.dot(&n).abs() < 1e-12 && a.dot(&b).abs() < 1e-12);
    assert!((a.norm() - 1.0).abs() < 1e-12 && (b.norm() - 1.0).abs() < 1e-12);
}

#[test]
fn integrate_rotates_quaternions_exactly_and_difference_inverts_it() {
    let d = Dynamics::new(&chain3d(0.0)).unwrap();
    let q0 = d.neutral_configuration();
    let mut v = DVector::zeros(d.nv());
    // Floating root: 90° about world z in 1 s, moving 1 m along x.
    v[0] = 1.0;
    v[5] = std::f64::consts::FRAC_PI_2;
    // Spherical: 180° about x.
    v[6] = std::f64::consts::PI;
    let q1 = d.integrate(&q0, &v, 1.0).unwrap();
    let s = std::f64::consts::FRAC_1_SQRT_2;
    let expect_root = [1.0, 0.0, 0.0, 0.0, 0.0, s, s];
    for k in 0..7 {
        assert!((q1[k] - expect_root[k]).abs() < 1e-12, "root q[{k}] = {}", q1[k]);
    }
    assert!((q1[7].abs() - 1.0).abs() < 1e-12 && q1[10].abs() < 1e-12);
    // With the floating origin the body pose is origin · (p, R): check that.
    let m = chain3d(0.0);
    let x = d.body_pose(&q1, 0).unwrap();
    let expect = m.bodies[0].joint.origin
        * nalgebra::Isometry3::from_parts(
            nalgebra::Translation3::new(1.0, 0.0, 0.0),
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f64::consts::FRAC_PI_2),
        );
    assert!((x.to_homogeneous() - expect.to_homogeneous()).amax() < 1e-12);
    // Round trip on a random state.
    let (q, _) = random_state(&d, 3, 1.0);
    let w = Rng::new(9).vec(d.nv(), 0.8);
    let back = d.difference(&q, &d.integrate(&q, &w, 1.0).unwrap()).unwrap();
    assert!((back - w).amax() < 1e-12);
}

#[test]
fn pendulum_forward_kinematics_closed_form() {
    let (l, th) = (0.7, 0.4);
    let d = Dynamics::new(&pendulum(2.0, l, 0.1)).unwrap();
    let q = DVector::from_element(1, th);
    let p = d.point_position(&q, 0, &Point3::new(0.0, 0.0, -l)).unwrap();
    // Rotation about +y carries −z towards −x.
    assert!((p - Point3::new(-l * th.sin(), 0.0, -l * th.cos())).norm() < 1e-14);
    let com = d.body_coms(&q).unwrap()[0];
    assert!((com - p).norm() < 1e-14);
}

#[test]
fn biped_forward_kinematics_closed_form() {
    // Planar root: q = (x, z, pitch) in the x–z plane, then hip and knee about y.
    let d = Dynamics::new(&biped7()).unwrap();
    let mut q = d.neutral_configuration();
    let (x, z, p, hip, knee) = (0.3, -0.05, 0.2, -0.5, 0.8);
    q[0] = x;
    q[1] = z;
    q[2] = p;
    let hip_l = d.layout().joint("thigh_l_joint").unwrap().q_offset;
    q[hip_l] = hip;
    q[hip_l + 1] = knee;
    let knee_pos = d.point_position(&q, d.body_index("shank_l").unwrap(), &Point3::origin()).unwrap();
    let (a1, a2) = (p + hip, p + hip + knee);
    let hip_w = Vector3::new(x, -0.1, 1.0 + z);
    let expect = hip_w + Vector3::new(-0.45 * a1.sin(), 0.0, -0.45 * a1.cos());
    assert!((knee_pos.coords - expect).norm() < 1e-14, "{knee_pos} vs {expect}");
    let ankle = d.point_position(&q, d.body_index("foot_l").unwrap(), &Point3::origin()).unwrap();
    let expect2 = expect + Vector3::new(-0.43 * a2.sin(), 0.0, -0.43 * a2.cos());
    assert!((ankle.coords - expect2).norm() < 1e-14);
}

fn check_jacobians(d: &Dynamics, seeds: &[u64]) {
    for &seed in seeds {
        let (q, v) = random_state(d, seed, 1.5);
        for b in 0..d.num_bodies() {
            let pt = Point3::new(0.1, -0.05, 0.2);
            let j = d.frame_jacobian(&q, b, &pt).unwrap();
            let jfd = fd_frame_jacobian(d, &q, b, &pt);
            let err = (&j - &jfd).amax();
            assert!(err < 1e-7, "{}: body {b} Jacobian error {err}", d.body_name(b).unwrap());
            let jp = d.point_jacobian(&q, b, &pt).unwrap();
            assert!((jp - j.rows(0, 3)).amax() == 0.0);
            // Velocities are J v.
            let fv = d.frame_velocity(&q, &v, b, &pt).unwrap();
            assert!((DVector::from_column_slice(fv.as_slice()) - &j * &v).amax() < 1e-12);
            let jd = d.frame_jacobian_dot_times_v(&q, &v, b, &pt).unwrap();
            let jdfd = fd_jdot_v(d, &q, &v, b, &pt);
            let err = (DVector::from_column_slice(jd.as_slice()) - &jdfd).amax();
            assert!(err < 2e-6 * (1.0 + jdfd.amax()), "{}: body {b} J̇v error {err}", d.body_name(b).unwrap());
        }
    }
}

#[test]
fn jacobians_match_finite_differences_on_a_3d_floating_tree() {
    check_jacobians(&Dynamics::new(&chain3d(0.0)).unwrap(), &[1, 2, 3]);
}

#[test]
fn jacobians_match_finite_differences_on_pendulums_and_biped() {
    check_jacobians(&Dynamics::new(&double_pendulum_3d(0.0)).unwrap(), &[4, 5]);
    check_jacobians(&Dynamics::new(&biped7()).unwrap(), &[6, 7]);
}

#[test]
fn com_jacobian_matches_finite_differences_of_the_com() {
    let d = Dynamics::new(&chain3d(0.0)).unwrap();
    let (q, v) = random_state(&d, 11, 1.0);
    let h = 1e-6;
    let cp = d.center_of_mass(&d.integrate(&q, &v, h).unwrap()).unwrap();
    let cm = d.center_of_mass(&d.integrate(&q, &v, -h).unwrap()).unwrap();
    let vfd = (cp - cm) / (2.0 * h);
    let vj = d.com_jacobian(&q).unwrap() * &v;
    let wb = d.whole_body(&q, &v).unwrap();
    assert!((DVector::from_column_slice(vfd.as_slice()) - &vj).amax() < 1e-8);
    assert!((wb.com_velocity - vfd).amax() < 1e-8);
    assert!((wb.com - d.center_of_mass(&q).unwrap()).norm() < 1e-14);
}

/// `Kinematics` (one forward pass) against the per-call `Dynamics` methods on humanoid3d at
/// a random state, and its one-pass COM Jacobian against the mass-weighted sum of the
/// bodies' COM point Jacobians (Eq. C.34), the definition `com_jacobian` used to evaluate.
#[test]
fn one_pass_kinematics_match_the_per_call_methods_on_humanoid3d() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("urdf/humanoid3d.urdf");
    let model = gaitlab::model::load_file(&path, &gaitlab::model::LoadOptions::default()).unwrap();
    let d = Dynamics::new(&model).unwrap();
    let (q, v) = random_state(&d, 23, 2.0);
    let k = d.kinematics(&q, Some(&v)).unwrap();

    let m = d.total_mass();
    let mut reference = nalgebra::DMatrix::zeros(3, d.nv());
    for (i, b) in model.bodies.iter().enumerate() {
        if b.inertia.mass > 0.0 {
            reference += d.point_jacobian(&q, i, &b.inertia.com).unwrap() * (b.inertia.mass / m);
        }
    }
    let jc = k.com_jacobian().unwrap();
    let err = (&jc - &reference).amax();
    assert!(err < 1e-12, "one-pass COM Jacobian differs from Σ (m_i/m) J_i by {err:e}");
    assert!(d.com_jacobian(&q).unwrap() == jc);

    // Every query of the shared pass gives what the per-call method gives.
    assert_eq!(k.center_of_mass().unwrap(), d.center_of_mass(&q).unwrap());
    assert_eq!(k.poses(), d.forward_kinematics(&q).unwrap().as_slice());
    assert_eq!(k.segment_states(), d.segment_states(&q, &v).unwrap());
    assert_eq!(k.mass_matrix(), d.mass_matrix(&q).unwrap());
    assert_eq!(k.bias_forces().unwrap(), d.bias_forces(&q, &v).unwrap());
    let p = Point3::new(0.03, -0.02, 0.05);
    for body in 0..d.num_bodies() {
        assert_eq!(k.frame_jacobian(body, &p).unwrap(), d.frame_jacobian(&q, body, &p).unwrap());
        assert_eq!(k.frame_velocity(body, &p).unwrap(), d.frame_velocity(&q, &v, body, &p).unwrap());
        assert_eq!(k.frame_jacobian_dot_times_v(body, &p).unwrap(), d.frame_jacobian_dot_times_v(&q, &v, body, &p).unwrap());
    }
    // At rest: zero velocities, and the bias forces are the gravity forces.
    let rest = d.kinematics(&q, None).unwrap();
    assert_eq!(rest.v(), &DVector::zeros(d.nv()));
    assert_eq!(rest.bias_forces().unwrap(), d.gravity_forces(&q).unwrap());
    assert!(matches!(k.frame_jacobian(99, &p), Err(DynamicsError::BodyOutOfRange { index: 99, .. })));

    // The same configuration at another velocity: exactly a fresh pass at (q, v2).
    let (_, v2) = random_state(&d, 24, 2.0);
    let (moved, fresh) = (k.with_velocity(&v2).unwrap(), d.kinematics(&q, Some(&v2)).unwrap());
    assert_eq!(moved.v(), &v2);
    assert_eq!(moved.bias_forces().unwrap(), fresh.bias_forces().unwrap());
    assert_eq!(moved.mass_matrix(), fresh.mass_matrix());
    for body in 0..d.num_bodies() {
        assert_eq!(moved.frame_velocity(body, &p).unwrap(), fresh.frame_velocity(body, &p).unwrap());
        assert_eq!(moved.frame_jacobian_dot_times_v(body, &p).unwrap(), fresh.frame_jacobian_dot_times_v(body, &p).unwrap());
    }
    assert!(moved.frame_velocity(0, &p).unwrap() != k.frame_velocity(0, &p).unwrap());
    assert!(matches!(k.with_velocity(&DVector::zeros(d.nv() + 1)), Err(DynamicsError::DimensionMismatch { .. })));
}

#[test]
fn bad_state_is_an_error_naming_the_value() {
    let d = Dynamics::new(&chain3d(0.0)).unwrap();
    let q = d.neutral_configuration();
    let short = DVector::zeros(3);
    assert!(matches!(d.mass_matrix(&short), Err(DynamicsError::DimensionMismatch { expected: 17, got: 3, .. })));
    let mut qn = q.clone();
    qn[12] = f64::NAN;
    assert!(matches!(d.forward_kinematics(&qn), Err(DynamicsError::NonFinite { index: 12, .. })));
    let mut qb = q.clone();
    qb[6] = 2.0; // root quaternion w = 2
    match d.forward_kinematics(&qb) {
        Err(DynamicsError::BadQuaternion { joint, norm }) => {
            assert_eq!(joint, "base_joint");
            assert!((norm - 2.0).abs() < 1e-12);
        }
        other => panic!("expected BadQuaternion, got {other:?}"),
    }
    assert!(matches!(d.body_pose(&q, 99), Err(DynamicsError::BodyOutOfRange { index: 99, count: 6 })));
    assert!(matches!(d.body_index("nope"), Err(DynamicsError::UnknownBody(_))));
    assert!(matches!(d.joint_slot("nope"), Err(DynamicsError::UnknownJoint(_))));
    assert_eq!(d.joint_slot("tip_joint").unwrap().v_offset, 14);
    let v = DVector::from_element(d.nv(), f64::INFINITY);
    assert!(matches!(d.integrate(&q, &v, 0.1), Err(DynamicsError::NonFinite { .. })));
}
