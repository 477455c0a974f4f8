//! Whole-body quantities (Eqs. 6.3, 6.12, 6.14, 6.15, C.32–C.36) against independent
//! formulations: spatial momentum, the mass matrix, rigid-body motion.

#[path = "dynamics_support/mod.rs"]
mod support;

use gaitlab::dynamics::{
    Dynamics, DynamicsError, SegmentState, WholeBody, angular_momentum_about, kinetic_energy, planar_average_angular_speed,
    planar_inertia_about_com, potential_energy,
};
use nalgebra::{DVector, Matrix3, Point3, Vector3};
use support::*;

#[test]
fn segment_sums_agree_with_spatial_momentum_and_mass_matrix() {
    for (name, d) in [("chain3d", Dynamics::new(&chain3d(0.0)).unwrap()), ("biped7", Dynamics::new(&biped7()).unwrap())] {
        let (q, v) = random_state(&d, 201, 1.5);
        let segs = d.segment_states(&q, &v).unwrap();
        assert_eq!(segs.len(), d.num_bodies());
        let r = Point3::new(0.4, -0.3, 0.2);
        // Eq. 6.12 (segment sum) versus Σ I_i V_i with 6×6 spatial inertias.
        let (p, h) = d.momentum_about(&q, &v, &r).unwrap();
        let h612 = angular_momentum_about(&segs, &r).unwrap();
        assert!((h612 - h).norm() < 1e-12 * (1.0 + h.norm()), "{name}: H {h612} vs {h}");
        let wb = WholeBody::from_segments(&segs).unwrap();
        assert!((wb.linear_momentum - p).norm() < 1e-12 * (1.0 + p.norm()));
        // Transfer of angular momentum: H_r = H_com + (r_com − r) × P (Eq. C.36 vs 6.12).
        let ht = wb.angular_momentum_com + (wb.com - r).cross(&wb.linear_momentum);
        assert!((ht - h).norm() < 1e-12 * (1.0 + h.norm()));
        // Eq. 6.15 kinetic energy versus ½ vᵀ M v (CRBA) and the spatial form.
        let m = d.mass_matrix(&q).unwrap();
        let t_m = 0.5 * (v.transpose() * &m * &v)[0];
        let t_s = kinetic_energy(&segs).unwrap();
        assert!((t_s - t_m).abs() < 1e-12 * t_m, "{name}: T {t_s} vs {t_m}");
        assert!((d.kinetic_energy(&q, &v).unwrap() - t_m).abs() < 1e-12 * t_m);
        let v_s = potential_energy(&segs, &d.gravity()).unwrap();
        assert!((v_s - d.potential_energy(&q).unwrap()).abs() < 1e-12 * (1.0 + v_s.abs()));
        // Eq. C.32.
        assert!((wb.mass - d.total_mass()).abs() < 1e-14 && wb.mass > 0.0);
    }
}

#[test]
fn rigid_motion_average_angular_velocity_is_the_body_rate() {
    // Joints locked, floating base moving: the whole body is one rigid body, so
    // ω_cm = [J]⁻¹ H_cm (C.36) must be the base rate, [J] ω = H_cm, and
    // T = ½ m |v_cm|² + ½ ωᵀ [J] ω (König) with [J] from Eq. C.35 (full tensor).
    let d = Dynamics::new(&chain3d(0.0)).unwrap();
    for seed in [211, 212, 213] {
        let (q, _) = random_state(&d, seed, 1.0);
        let mut r = Rng::new(seed + 100);
        let mut v = DVector::zeros(d.nv());
        for k in 0..6 {
            v[k] = 2.0 * r.next();
        }
        // v is in the root joint frame: the world rate is origin.rotation · ω.
        let w = chain3d(0.0).bodies[0].joint.origin.rotation * Vector3::new(v[3], v[4], v[5]);
        let segs = d.segment_states(&q, &v).unwrap();
        for s in &segs {
            assert!((s.angular_velocity - w).norm() < 1e-13);
        }
        let wb = WholeBody::from_segments(&segs).unwrap();
        let wa = wb.average_angular_velocity.unwrap();
        assert!((wa - w).norm() < 1e-11, "ω_cm {wa} vs base ω {w}");
        assert!((wb.inertia_com * w - wb.angular_momentum_com).norm() < 1e-11);
        let t = d.kinetic_energy(&q, &v).unwrap();
        let konig = 0.5 * wb.mass * wb.com_velocity.norm_squared() + 0.5 * w.dot(&(wb.inertia_com * w));
        assert!((t - konig).abs() < 1e-11 * t, "T {t} vs König {konig}");
    }
}

#[test]
fn composite_inertia_matches_the_floating_base_block_of_the_mass_matrix() {
    // With v_root = (ṗ, ω) in world axes at the root origin, M's angular block is the
    // whole-body inertia about the root origin: [J] + m (|d|² 1 − d dᵀ), d = r_cm − p.
    let mut m = chain3d(0.0);
    m.bodies[0].joint.origin = nalgebra::Isometry3::identity();
    let d = Dynamics::new(&m).unwrap();
    let (q, v) = random_state(&d, 221, 1.0);
    let mm = d.mass_matrix(&q).unwrap();
    let wb = d.whole_body(&q, &v).unwrap();
    let dd = wb.com.coords - Vector3::new(q[0], q[1], q[2]);
    let expect = wb.inertia_com + wb.mass * (Matrix3::identity() * dd.norm_squared() - dd * dd.transpose());
    let block = mm.fixed_view::<3, 3>(3, 3).into_owned();
    assert!((block - expect).amax() < 1e-12, "{block} vs {expect}");
    // Linear block: total mass.
    let lin = mm.fixed_view::<3, 3>(0, 0).into_owned();
    assert!((lin - Matrix3::identity() * wb.mass).amax() < 1e-12);
}

#[test]
fn planar_inertia_and_average_speed_of_a_spinning_biped() {
    // Biped spinning about y through its stationary COM with joints locked:
    // T = ½ J_com θ̇² (Eq. 6.14), H_com,y = J_com θ̇, θ̇_avg = θ̇ (Eq. 6.3).
    let d = Dynamics::new(&biped7()).unwrap();
    let (mut q, _) = random_state(&d, 231, 0.0);
    q[0] = 0.0;
    let w = 1.7;
    let mut v = DVector::zeros(d.nv());
    v[2] = w;
    // Choose (ẋ, ż) of the planar root so the COM does not move.
    let jc = d.com_jacobian(&q).unwrap();
    let vc = &jc * &v;
    // Columns 0 and 1 of the planar root translate along x and z.
    let a = nalgebra::Matrix2::new(jc[(0, 0)], jc[(0, 1)], jc[(2, 0)], jc[(2, 1)]);
    let sol = a.try_inverse().unwrap() * nalgebra::Vector2::new(-vc[0], -vc[2]);
    v[0] = sol[0];
    v[1] = sol[1];
    let segs = d.segment_states(&q, &v).unwrap();
    let wb = WholeBody::from_segments(&segs).unwrap();
    assert!(wb.com_velocity.norm() < 1e-12);
    let y = unit(0.0, 1.0, 0.0);
    let jcom = planar_inertia_about_com(&segs, &y).unwrap();
    let t = 0.5 * (v.transpose() * d.mass_matrix(&q).unwrap() * &v)[0];
    assert!((t - 0.5 * jcom * w * w).abs() < 1e-12 * t, "T {t} vs ½ J ω² {}", 0.5 * jcom * w * w);
    assert!((wb.angular_momentum_com.y - jcom * w).abs() < 1e-12 * jcom);
    assert!((planar_average_angular_speed(&segs, &y).unwrap() - w).abs() < 1e-12);
    // The y–y entry of the C.35 tensor is Eq. 6.14 for planar motion.
    assert!((wb.inertia_com[(1, 1)] - jcom).abs() < 1e-12 * jcom);
}

fn seg(mass: f64, com: [f64; 3], j: f64, wy: f64) -> SegmentState {
    SegmentState {
        mass,
        com: Point3::new(com[0], com[1], com[2]),
        inertia: Matrix3::from_diagonal(&Vector3::new(j, j, j)),
        velocity: Vector3::zeros(),
        angular_velocity: Vector3::new(0.0, wy, 0.0),
    }
}

#[test]
fn average_angular_speed_is_the_inertia_weighted_mean() {
    // Eq. 6.3 with J = (1, 3), θ̇ = (1, 5): (1·1 + 3·5) / 4 = 4.
    let segs = [seg(1.0, [0.0, 0.0, 0.0], 1.0, 1.0), seg(2.0, [1.0, 0.0, 0.0], 3.0, 5.0)];
    let y = unit(0.0, 1.0, 0.0);
    assert!((planar_average_angular_speed(&segs, &y).unwrap() - 4.0).abs() < 1e-15);
    // Eq. 6.14: 1 + 3 + 1·(2/3)² + 2·(1/3)² = 4 + 2/3.
    assert!((planar_inertia_about_com(&segs, &y).unwrap() - (4.0 + 2.0 / 3.0)).abs() < 1e-14);
}

#[test]
fn whole_body_bad_input_is_an_error() {
    assert!(matches!(WholeBody::from_segments(&[]), Err(DynamicsError::ZeroTotalMass(_))));
    let mut s = seg(1.0, [0.0, 0.0, 0.0], 1.0, 1.0);
    s.velocity.x = f64::NAN;
    assert!(matches!(WholeBody::from_segments(&[s]), Err(DynamicsError::NonFinite { .. })));
    let s = seg(-2.0, [0.0, 0.0, 0.0], 1.0, 1.0);
    assert!(matches!(kinetic_energy(&[s]), Err(DynamicsError::InvalidParameter { value, .. }) if value == -2.0));
    let s = seg(1.0, [0.0, 0.0, 0.0], 0.0, 1.0);
    assert!(matches!(planar_average_angular_speed(&[s], &unit(0.0, 1.0, 0.0)), Err(DynamicsError::InvalidParameter { .. })));
    // A single point mass has no rotational inertia: no average angular velocity.
    assert_eq!(WholeBody::from_segments(&[s]).unwrap().average_angular_velocity, None);
}
