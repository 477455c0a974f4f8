//! One step and stop from quiet standing: lift-off, a planned swing to heel
//! strike, touchdown, load transfer in double stance and the COM moved over
//! the new base of support, on the anchor stiction (the runner's default) and
//! on Eq. 3.2's regularised friction.
//!
//! Works at these parameters; neighbouring ones can still fall (see
//! `control::walk`, `Scenario::Step`).

use gaitlab::control::walk::{self, Scenario, WalkOptions};

fn check(stiction: Option<gaitlab::contact::Stiction>) {
    let o = WalkOptions { sample_every: 50, stiction, ..WalkOptions::one_step() };
    assert!(matches!(o.scenario, Scenario::Step { step_length: 0.15, .. }));
    let s = walk::run(&o).unwrap();
    for x in &s.samples {
        eprintln!(
            "t {:.2} {:?} com ({:.4}, {:.4}) ref ({:.4}) torso {:.4} loads {:.1} {:.1} tau {:.1?}",
            x.t, x.phase, x.com[0], x.com[1], x.com_ref[0], x.torso, x.loads[0], x.loads[1], x.tau
        );
    }
    eprintln!("{}", serde_json::to_string_pretty(&s).unwrap());
    assert!(s.stop_reason.is_none(), "{:?}", s.stop_reason);
    assert!(!s.fell);
    assert_eq!(s.steps_completed, 1);
    // The HAT COM follows its reference to the middle of the new base of support.
    assert!(s.max_com_tracking_error_m < 0.01, "COM error {} m", s.max_com_tracking_error_m);
    assert!(s.max_torso_error_rad < 0.02, "torso error {} rad", s.max_torso_error_rad);
    let last = s.samples.last().expect("samples");
    assert!((last.com[0] - last.com_ref[0]).abs() < 0.005 && last.com_ref[0] > 0.05, "COM {:?} ref {:?}", last.com, last.com_ref);
    // Both feet carry the body weight at the end, shared between them.
    let rel = (s.final_mean_vertical_force_n - s.body_weight_n).abs() / s.body_weight_n;
    assert!(rel < 0.02, "pads carry {} N of {} N", s.final_mean_vertical_force_n, s.body_weight_n);
    assert!(last.loads.iter().all(|&f| f > 0.3 * s.body_weight_n), "loads {:?}", last.loads);
}

#[test]
fn one_step_and_stop() {
    check(WalkOptions::default().stiction);
}

#[test]
fn one_step_and_stop_on_regularised_friction() {
    check(None);
}
