//! The SLIP walking reference laid onto the ground (`control::gait`), the swing foot's
//! path, a start in motion, and the walk as far as it goes: double stance on the SLIP.

use gaitlab::control::feedback;
use gaitlab::control::gait::{SlipGait, walking_slip};
use gaitlab::control::swing::FootSwing;
use gaitlab::control::walk::{self, Scenario, WalkOptions, WALK_START_AFTER_TOUCHDOWN_S};
use nalgebra::Point3;

fn gait() -> SlipGait {
    SlipGait::new(&walking_slip(54.24, 1.25, 0.3), 1.2, 0, 0.0).unwrap()
}

#[test]
fn reference_acceleration_is_the_derivative_of_its_velocity() {
    let g = gait();
    let h = 1e-5;
    for i in 0..300 {
        let t = 3.0 * g.period() * i as f64 / 300.0 + 1e-3;
        let (a, b, c) = (g.sample(t - h), g.sample(t), g.sample(t + h));
        for j in 0..2 {
            let fd = (c.vel[j] - a.vel[j]) / (2.0 * h);
            assert!((fd - b.acc[j]).abs() < 0.05, "t {t}: axis {j}: acc {} but dv/dt {fd}", b.acc[j]);
            let fx = (c.com[j] - a.com[j]) / (2.0 * h);
            assert!((fx - b.vel[j]).abs() < 1e-4, "t {t}: axis {j}: vel {} but dx/dt {fx}", b.vel[j]);
        }
    }
}

#[test]
fn reference_is_periodic_and_continuous_across_steps() {
    let g = gait();
    let (period, length) = (g.period(), g.length());
    assert!((length / period - 1.2).abs() < 1e-6, "speed {}", length / period);
    for n in 1..4 {
        let t = n as f64 * period;
        let (a, b) = (g.sample(t - 1e-9), g.sample(t + 1e-9));
        for j in 0..2 {
            assert!((a.com[j] - b.com[j]).abs() < 1e-6 && (a.vel[j] - b.vel[j]).abs() < 1e-5, "step {n}: {a:?} / {b:?}");
        }
        // One step later the mass is one step length ahead at the same height and velocity.
        let (p, q) = (g.sample(0.3 * period), g.sample(0.3 * period + t));
        assert!((q.com[0] - p.com[0] - n as f64 * length).abs() < 1e-9 && (q.com[1] - p.com[1]).abs() < 1e-6);
        assert!((q.vel[0] - p.vel[0]).abs() < 1e-6 && (q.vel[1] - p.vel[1]).abs() < 1e-6);
    }
}

#[test]
fn legs_alternate_and_touch_down_and_lift_off_with_unloaded_springs() {
    let g = gait();
    let mut last_touchdown: Option<(usize, f64, f64)> = None;
    let mut t = 0.0;
    for _ in 0..6 {
        // Whichever leg touches down next.
        let (k, (td, x)) = [0, 1].map(|k| (k, g.next_touchdown(t, k))).into_iter().min_by(|a, b| a.1.0.total_cmp(&b.1.0)).unwrap();
        let (before, after) = (g.sample(td - 1e-7), g.sample(td + 1e-7));
        assert!(before.foot[k].is_none(), "leg {k} in stance before its touchdown at {td}");
        assert_eq!(after.foot[k], Some(x));
        // The SLIP leg lands at rest length: no force yet (Eqs. 5.3–5.5).
        assert!(after.load[k].abs() < 0.1, "touchdown load {}", after.load[k]);
        if let Some((k0, td0, x0)) = last_touchdown {
            assert_eq!(k0, 1 - k, "legs must alternate");
            assert!((td - td0 - g.period()).abs() < 1e-9 && (x - x0 - g.length()).abs() < 1e-9);
        }
        let lo = g.next_liftoff(td, k);
        let (on, off) = (g.sample(lo - 1e-7), g.sample(lo + 1e-7));
        assert!(on.foot[k].is_some() && off.foot[k].is_none(), "lift-off of leg {k} at {lo}");
        assert!(on.load[k].abs() < 0.1, "lift-off load {}", on.load[k]);
        // Stance lasts one step plus one double stance.
        assert!((lo - td - (g.period() + g.liftoff_s - g.touchdown_s)).abs() < 1e-9);
        last_touchdown = Some((k, td, x));
        t = td;
    }
}

#[test]
fn foot_swing_starts_and_lands_at_rest_and_clears_the_ground() {
    let f = FootSwing::new(1.0, 0.4, [-0.3, 0.08, 0.2], [0.5, 0.077, -0.1], 0.05);
    assert_eq!(f.pose(1.0), [-0.3, 0.08, 0.2]);
    let end = f.pose(1.4);
    assert!((end[0] - 0.5).abs() < 1e-12 && (end[1] - 0.077).abs() < 1e-12 && (end[2] + 0.1).abs() < 1e-12);
    let held = f.pose(2.0);
    assert!((0..3).all(|j| (held[j] - end[j]).abs() < 1e-12), "held after the end: {held:?}");
    let h = 1e-6;
    for t in [1.0 + h, 1.4 - h] {
        let (a, b) = (f.pose(t - h), f.pose(t + h));
        for j in 0..3 {
            assert!(((b[j] - a[j]) / (2.0 * h)).abs() < 1e-3, "moving at t = {t}");
        }
    }
    let mid = f.pose(1.2);
    assert!((mid[1] - (0.5 * (0.08 + 0.077) + 0.05)).abs() < 1e-12, "mid-swing height {}", mid[1]);
}

fn walk_options(speed: f64, leg_angle: f64, seconds: f64) -> WalkOptions {
    WalkOptions { scenario: Scenario::Walk { speed, rest_length: 1.25, leg_angle }, duration_s: seconds, ..WalkOptions::default() }
}

#[test]
fn a_walk_starts_moving_with_the_slip_with_its_feet_still() {
    let o = walk_options(1.2, 0.3, 1.0);
    let (_walker, world) = walk::Walker::new(&o).unwrap();
    let (model, d, map) = walk::load_model(&o).unwrap();
    let (q, v) = walk::read_state(&world, &d).unwrap();
    let g = walk::walk_gait(&o).unwrap();
    let r = g.sample(g.touchdown_s + WALK_START_AFTER_TOUCHDOWN_S);
    let (pos, vel) = feedback::torso_state(&d, &map, &q, &v).unwrap();
    for j in 0..2 {
        assert!((pos[j] - r.com[j]).abs() < 1e-6, "HAT COM {pos:?}, SLIP {:?}", r.com);
        assert!((vel[j] - r.vel[j]).abs() < 1e-4, "HAT COM velocity {vel:?}, SLIP {:?}", r.vel);
    }
    assert!(pos[2].abs() < 1e-9 && vel[2].abs() < 1e-4, "torso {pos:?} {vel:?}");
    for lm in &map.legs {
        for (body, (c, _)) in [(lm.hindfoot, lm.heel_pad), (lm.forefoot, lm.fore_pad)] {
            let pv = d.point_velocity(&q, &v, body, &c).unwrap();
            assert!(pv.norm() < 1e-3, "pad centre of '{}' moves at {pv:?}", model.bodies[body].name);
        }
        let ankle = d.point_position(&q, lm.hindfoot, &Point3::origin()).unwrap();
        assert!(ankle.z > 0.05 && ankle.z < 0.09, "ankle height {}", ankle.z);
    }
}

#[test]
fn an_unreachable_walking_start_names_the_joint_and_its_limits() {
    let e = walk::Walker::new(&walk_options(1.2, 0.4, 1.0)).err().expect("a 0.4 rad SLIP at 1.2 m/s needs more dorsiflexion than the URDF allows").to_string();
    assert!(e.contains("ankle_l") && e.contains("limits"), "{e}");
}

#[test]
fn double_stance_tracks_the_slip_reference() {
    // Measured: the SLIP's first double stance (0.35 s at 0.7 m/s) is tracked within
    // 1.6 mm; the walk falls in the swing that follows (see `control::walk`).
    let s = walk::run(&walk_options(0.7, 0.3, 0.3)).unwrap();
    assert!(!s.fell && s.stop_reason.is_none(), "{:?}", s.stop_reason);
    assert!(s.max_com_tracking_error_m < 0.002, "COM error {} m", s.max_com_tracking_error_m);
    assert!(s.max_torso_error_rad < 0.005, "torso error {} rad", s.max_torso_error_rad);
    assert!(s.max_saturation_nm == 0.0, "saturated by {} N m", s.max_saturation_nm);
}

#[test]
fn joint_rates_set_on_a_spawned_model_read_back() {
    let o = WalkOptions::default();
    let (_walker, mut world) = walk::Walker::new(&o).unwrap();
    let rates = [("base_x".to_string(), 0.8), ("hip_l".to_string(), -1.5), ("knee_r".to_string(), 2.0)];
    world.set_robot_joint_rates(0, &rates).unwrap();
    for (name, rate) in &rates {
        let (_, read) = world.joint_position_velocity(name).unwrap();
        // Rapier stores velocities in f32.
        assert!((read - rate).abs() < 1e-6, "{name}: set {rate}, read {read}");
    }
    assert!(world.set_robot_joint_rates(0, &[("no_such_joint".into(), 1.0)]).is_err());
    assert!(world.set_robot_joint_rates(0, &[("hip_l".into(), f64::NAN)]).is_err());
}
