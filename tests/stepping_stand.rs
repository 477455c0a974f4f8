//! Quiet standing of `humanoid3d` on its volumetric pads under the stance controller:
//! checked against the model's own masses (weight), the pad geometry (support) and the
//! URDF effort limits, never against recorded outputs.

use gaitlab::sim::GRAVITY;
use gaitlab::stepping::stance::control_step;
use gaitlab::stepping::{StanceController, load_humanoid, standing_world};
use nalgebra::Vector3;

#[test]
fn stands_three_seconds_with_its_weight_on_the_pads() {
    let model = load_humanoid(None).unwrap();
    // Weight from the URDF link masses, summed here independently of the dynamics layer.
    let mg = model.bodies.iter().map(|b| b.inertia.mass).sum::<f64>() * GRAVITY;
    let (mut world, h) = standing_world(&model).unwrap();
    let (q, _) = h.state(&world).unwrap();
    let ctl = StanceController::new(&h, &q).unwrap();

    let mut com_at_1s = None;
    let mut max_drift: f64 = 0.0;
    let mut max_torque_ratio: f64 = 0.0;
    let (mut fz_sum, mut load_l, mut load_r, mut n) = (0.0, 0.0, 0.0, 0usize);
    let mut last = None;
    for k in 0..3000 {
        let (tel, commanded, applied) = control_step(&mut world, &h, &ctl).unwrap();
        assert!(applied <= 1.0 + 1e-12, "applied torque beyond an effort limit at step {k}");
        if k >= 1000 {
            let c0: Vector3<f64> = *com_at_1s.get_or_insert(tel.com);
            let d = tel.com - c0;
            max_drift = max_drift.max(Vector3::new(d.x, d.y, 0.0).norm()).max(d.z.abs());
            max_torque_ratio = max_torque_ratio.max(commanded);
        }
        if k >= 2500 {
            fz_sum += h.total_pad_force(&world).z;
            load_l += h.foot_load(&world, 0);
            load_r += h.foot_load(&world, 1);
            n += 1;
        }
        last = Some(tel);
    }
    let tel = last.unwrap();
    let n = n as f64;
    eprintln!(
        "drift {max_drift:.2e} m, pads/mg {:.4}, loads {:.0}/{:.0} N, torque ratio {max_torque_ratio:.3}",
        fz_sum / n / mg,
        load_l / n,
        load_r / n
    );
    // COM drift over the last two seconds: below 2 mm.
    assert!(max_drift < 2e-3, "COM drifted {max_drift} m between 1 s and 3 s");
    // The pads carry the body weight (time average over the last 0.5 s), within 1 %.
    let ratio = fz_sum / n / mg;
    assert!((ratio - 1.0).abs() < 0.01, "pads carry {ratio} of the body weight");
    // Both feet loaded, neither more than 60 %.
    for (side, load) in [("left", load_l / n), ("right", load_r / n)] {
        assert!(load > 0.4 * mg && load < 0.6 * mg, "{side} foot carries {load} N of {mg} N");
    }
    // No joint needed more than its effort limit: quiet standing never saturates.
    assert!(max_torque_ratio < 1.0, "commanded torque reached {max_torque_ratio} of an effort limit");
    // Balanced in the thesis's sense: FPE and capture point inside the feet's polygon, and
    // the COM ground projection too.
    assert!(tel.balanced, "not balanced at 3 s: {tel:?}");
    let (q, _) = h.state(&world).unwrap();
    let c = h.dynamics.center_of_mass(&q).unwrap();
    let inside = gaitlab::balance::SupportPolygon::new(&tel.support, &gaitlab::balance::GroundPlane::z_up()).unwrap();
    assert!(inside.signed_distance(&c.coords) < -0.02, "COM projection within 2 cm of the polygon edge");
    // Torso and pelvis upright within 1°.
    for body in [0, h.torso] {
        let r = h.dynamics.body_pose(&q, body).unwrap().rotation;
        let up = r * Vector3::z();
        assert!(up.z > (1.0_f64).to_radians().cos(), "body {body} tilted: up = {up:?}");
    }
}
