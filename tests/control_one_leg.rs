//! From quiet standing, unload one leg, lift it on a planned swing and balance
//! on the other foot: single-stance torso control (Eq. 5.52 with the swing
//! leg) and the double → single stance transition, on the anchor stiction (the
//! runner's default) and on Eq. 3.2's regularised friction.

use gaitlab::control::walk::{self, Scenario, WalkOptions};

#[test]
fn stands_on_one_leg() {
    let stiction = WalkOptions::default().stiction;
    assert!(stiction.is_some(), "the runner defaults to the anchor stiction");
    check(stiction);
}

#[test]
fn stands_on_one_leg_on_regularised_friction() {
    check(None);
}

fn check(stiction: Option<gaitlab::contact::Stiction>) {
    let scenario = Scenario::OneLeg { leg: 1, release_s: 0.5, unload_s: 0.5, swing_s: 0.6, lift_hip: 0.5, lift_knee: -0.9 };
    let o = WalkOptions { duration_s: 3.0, scenario, sample_every: 50, stiction, ..WalkOptions::default() };
    let s = walk::run(&o).unwrap();
    for x in &s.samples {
        eprintln!(
            "t {:.2} {:?} com ({:.4}, {:.4}) torso {:.4} loads {:.1} {:.1} tau {:.1?}",
            x.t, x.phase, x.com[0], x.com[1], x.torso, x.loads[0], x.loads[1], x.tau
        );
    }
    eprintln!("{}", serde_json::to_string_pretty(&s).unwrap());
    assert!(s.stop_reason.is_none(), "{:?}", s.stop_reason);
    assert!(!s.fell);
    assert!(s.single_stance_s > 1.0, "single stance {} s", s.single_stance_s);
    assert!(s.max_com_tracking_error_m < 0.003, "COM error {} m", s.max_com_tracking_error_m);
    assert!(s.max_torso_error_rad < 0.005, "torso error {} rad", s.max_torso_error_rad);
    // The released foot carries nothing at lift-off, so the hips see no torque step
    // (a foot pinned at an unloaded pad once gave ±150 N m here).
    for hip in ["hip_l", "hip_r"] {
        assert!(s.peak_joint_torque_nm[hip] < 40.0, "{hip} peak {} N m", s.peak_joint_torque_nm[hip]);
    }
    assert!(s.max_saturation_nm < 1e-9, "saturated by {} N m", s.max_saturation_nm);
    // On one foot the stance pads carry the body weight.
    let rel = (s.final_mean_vertical_force_n - s.body_weight_n).abs() / s.body_weight_n;
    assert!(rel < 0.02, "pads carry {} N of {} N", s.final_mean_vertical_force_n, s.body_weight_n);
}
