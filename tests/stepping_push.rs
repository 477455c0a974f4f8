//! Pushes at the torso COM: the impulse reaches the whole-body momentum, the capture point
//! follows Eq. 7.50 in closed form, and pushes well below the single-step threshold are
//! recovered by the stance controller without the stepping condition ever holding.

use gaitlab::sim::GRAVITY;
use gaitlab::stepping::push::{self, PushOptions, horizontal_impulse};
use gaitlab::stepping::stance::control_step;
use gaitlab::stepping::{StanceController, load_humanoid, standing_world, telemetry};
use nalgebra::{Point3, Vector3};

#[test]
fn impulse_directions_follow_the_vertical_axis_convention() {
    let f = horizontal_impulse(20.0, 0.0);
    assert!((f - Vector3::new(20.0, 0.0, 0.0)).norm() < 1e-12);
    let l = horizontal_impulse(20.0, 90.0);
    assert!((l - Vector3::new(0.0, 20.0, 0.0)).norm() < 1e-12);
    let d = horizontal_impulse(40.0, 225.0);
    assert!((d.norm() - 40.0).abs() < 1e-12 && d.x < 0.0 && d.y < 0.0 && (d.x - d.y).abs() < 1e-12);
    assert!((push::push_force(&f, 1e-3) - f * 1000.0).norm() < 1e-9);
}

/// Momentum balance of the push step: Δp = I + dt (Σ pad forces − m g k), with the momentum
/// from the 6×6 spatial inertias of the dynamics layer (not from the telemetry path).
#[test]
fn push_changes_whole_body_momentum_by_the_impulse() {
    let model = load_humanoid(None).unwrap();
    let (mut world, h) = standing_world(&model).unwrap();
    let (q, _) = h.state(&world).unwrap();
    let ctl = StanceController::new(&h, &q).unwrap();
    for _ in 0..500 {
        control_step(&mut world, &h, &ctl).unwrap();
    }
    let m = h.mass();
    let dt = world.dt();
    for (ns, deg) in [(20.0, 0.0), (20.0, 135.0), (40.0, 270.0)] {
        let impulse = horizontal_impulse(ns, deg);
        let (q0, v0) = h.state(&world).unwrap();
        let p0 = h.dynamics.momentum_about(&q0, &v0, &Point3::origin()).unwrap().0;
        let k0 = h.dynamics.kinematics(&q0, Some(&v0)).unwrap();
        let cmd = ctl.command(&h, &k0, telemetry::feet_in_contact(&world, &h)).unwrap();
        StanceController::apply(&mut world, &h, &cmd).unwrap();
        h.apply_impulse(&mut world, &impulse).unwrap();
        world.step().unwrap();
        let pads = h.total_pad_force(&world);
        let (q1, v1) = h.state(&world).unwrap();
        let p1 = h.dynamics.momentum_about(&q1, &v1, &Point3::origin()).unwrap().0;
        let expected = impulse + (pads - Vector3::z() * m * GRAVITY) * dt;
        let err = (p1 - p0 - expected).norm();
        eprintln!("{ns} N s at {deg}°: momentum balance error {err:.2e} N s");
        assert!(err < 0.01 * ns, "{ns} N s at {deg}°: Δp = {:?}, expected {expected:?} (err {err})", p1 - p0);
        // Undo the push for the next case: equal and opposite, then let it settle.
        h.apply_impulse(&mut world, &(-impulse)).unwrap();
        world.step().unwrap();
        for _ in 0..1000 {
            control_step(&mut world, &h, &ctl).unwrap();
        }
    }
}

/// Just after a push the capture point is the COM ground projection plus
/// `(I/m + v_before) √(h/g)` along the push (Eq. 7.50 with the jump in COM velocity I/m),
/// and the stepping condition holds exactly when that point lies beyond the front edge of
/// the feet (the forefoot pad centres).
#[test]
fn capture_point_after_a_forward_push_is_eq_7_50() {
    let model = load_humanoid(None).unwrap();
    for ns in [5.0, 40.0] {
        let (mut world, h) = standing_world(&model).unwrap();
        let (q, _) = h.state(&world).unwrap();
        let ctl = StanceController::new(&h, &q).unwrap();
        for _ in 0..1000 {
            control_step(&mut world, &h, &ctl).unwrap();
        }
        let (q0, v0) = h.state(&world).unwrap();
        let before = h.dynamics.whole_body(&q0, &v0).unwrap();
        let impulse = horizontal_impulse(ns, 0.0);
        h.apply_impulse(&mut world, &impulse).unwrap();
        control_step(&mut world, &h, &ctl).unwrap();
        let (q1, v1) = h.state(&world).unwrap();
        let k1 = h.dynamics.kinematics(&q1, Some(&v1)).unwrap();
        let tel = telemetry::measure(&world, &h, &k1).unwrap();
        assert!(tel.step_direction.x > 0.99, "step direction {:?} is not forward", tel.step_direction);
        let m = h.mass();
        let c = h.dynamics.center_of_mass(&q1).unwrap();
        let predicted = c.x + (before.com_velocity.x + ns / m) * (c.z / GRAVITY).sqrt();
        assert!(
            (tel.capture_point.x - predicted).abs() < 3e-3,
            "{ns} N s: capture point x {} vs closed form {predicted}",
            tel.capture_point.x
        );
        // Front edge of the feet from the pad geometry.
        let front = (0..2).flat_map(|i| h.pad_centers(&k1, i)).map(|p| p.x).fold(f64::NEG_INFINITY, f64::max);
        assert_eq!(predicted > front, !tel.capture_distance.is_sign_negative(), "{ns} N s: front {front}, cp {predicted}");
        if ns > 20.0 {
            assert!(tel.step_needed, "40 N s forward must call for a step: {tel:?}");
            let fpe = tel.fpe.expect("a 40 N s push has an FPE");
            assert!(fpe.x > front, "FPE {fpe:?} inside the feet");
        } else {
            assert!(tel.balanced && !tel.step_needed, "5 N s forward is balanced in place: {tel:?}");
        }
    }
}

/// 5 N s from eight directions 45° apart: each is recovered (COM speed below 0.05 m/s
/// for 0.3 s, within 5 s), without the stepping condition (FPE and capture point both
/// outside the support polygon) ever holding, and without saturating a joint.
#[test]
fn small_pushes_from_eight_directions_are_recovered_in_place() {
    for k in 0..8 {
        let deg = 45.0 * k as f64;
        let s = push::run(&PushOptions { impulse_ns: 5.0, direction_deg: deg, ..Default::default() }).unwrap();
        assert!(s.recovered && !s.fell, "5 N s at {deg}°: {s:?}");
        assert_eq!(s.steps_taken, 0);
        assert!(s.step_needed_at_s.is_none(), "5 N s at {deg}° called for a step: {s:?}");
        assert!(s.max_capture_distance_m < 0.0, "capture point left the feet at {deg}°: {s:?}");
        assert!(s.max_instability == 0.0, "instability {} at {deg}°", s.max_instability);
        assert!(s.max_torque_ratio < 1.0, "a joint saturated at {deg}°: {s:?}");
        assert!(s.final_speed_mps < push::STILL_SPEED);
        // The COM moved (the push was felt) but by less than the feet's half length.
        assert!(s.max_com_excursion_m > 1e-3 && s.max_com_excursion_m < 0.05, "{deg}°: {s:?}");
    }
}
