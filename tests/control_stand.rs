//! Quiet standing of sagittal11 under the torso feedback-linearising
//! controller (double stance, Eqs. 5.44–5.49, 5.59–5.67) in the planar Rapier
//! world with volumetric pads.

use gaitlab::control::walk::{self, Scenario, WalkOptions};

#[test]
fn stands_two_seconds_with_com_held() {
    let o = WalkOptions { scenario: Scenario::Stand, duration_s: 2.0, sample_every: 100, ..WalkOptions::default() };
    let s = walk::run(&o).unwrap();
    for x in &s.samples {
        eprintln!(
            "t {:.2} com ({:.4}, {:.4}) torso {:.4} loads {:.1} {:.1} tau {:.1?}",
            x.t, x.com[0], x.com[1], x.torso, x.loads[0], x.loads[1], x.tau
        );
    }
    eprintln!("{}", serde_json::to_string_pretty(&s).unwrap());
    assert!(s.stop_reason.is_none(), "{:?}", s.stop_reason);
    assert!(!s.fell);
    assert!((s.simulated_s - 2.0).abs() < 1e-9);
    // COM held within a few millimetres of where it started.
    assert!(s.max_com_tracking_error_m < 5e-3, "COM error {} m", s.max_com_tracking_error_m);
    assert!(s.max_torso_error_rad < 0.02, "torso error {} rad", s.max_torso_error_rad);
    // Equilibrium: the pads carry the body weight (mean over the last 0.5 s).
    let rel = (s.final_mean_vertical_force_n - s.body_weight_n).abs() / s.body_weight_n;
    assert!(rel < 0.01, "pads carry {} N of {} N", s.final_mean_vertical_force_n, s.body_weight_n);
    // No torque saturated.
    assert!(s.max_saturation_nm < 1e-9, "saturated by {} N m", s.max_saturation_nm);
}
