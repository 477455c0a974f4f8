//! Push recovery by stepping (issue 7). The checks are physical and independent of the
//! controller's own bookkeeping: the placed foot is measured from the pad geometry of the
//! robot's state at touchdown, recovery is the COM speed of the dynamics layer, torques
//! are compared with the URDF effort limits.
//!
//! The acceptance criterion of issue 7: 20 N s and 40 N s at the torso COM from eight
//! directions 45° apart, recovered with at most three steps placed within a few
//! centimetres of their targets. Met for all 16 at the default parameters; the boundary
//! is rough (see `gaitlab::stepping`'s status: neighbouring pushes and parameters fail,
//! backward ones most).

use gaitlab::stepping::push::{self, PushOptions, PushSummary};

fn run(ns: f64, deg: f64) -> PushSummary {
    push::run(&PushOptions { impulse_ns: ns, direction_deg: deg, ..Default::default() }).unwrap()
}

fn check_recovered(ns: f64, deg: f64, s: &PushSummary) {
    assert!(s.recovered && !s.fell, "{ns} N s at {deg}°: {s:?}");
    assert!(s.steps_taken <= 3, "{ns} N s at {deg}°: {} steps", s.steps_taken);
    assert!(s.final_speed_mps < push::STILL_SPEED);
    // Torques that reach the joints never exceed the effort limits (the commanded ones may,
    // and are then saturated: `max_torque_ratio` reports by how much).
    assert!(s.max_applied_ratio <= 1.0 + 1e-12, "{ns} N s at {deg}°: applied ratio {}", s.max_applied_ratio);
    for e in &s.steps {
        let miss = ((e.placed[0] - e.target[0]).powi(2) + (e.placed[1] - e.target[1]).powi(2)).sqrt();
        assert!(miss < 0.05, "{ns} N s at {deg}°: foot placed {miss} m from its target: {e:?}");
        assert!(e.touchdown_at > e.decided_at);
    }
}

/// Issue 7's sixteen pushes (20 N s and 40 N s from eight directions 45° apart). Beyond
/// the single-step threshold the estimate asks for a step and the first step goes along
/// the push.
#[test]
fn twenty_and_forty_newton_seconds_from_eight_directions_are_recovered() {
    let mut failures = Vec::new();
    for ns in [20.0, 40.0] {
        for k in 0..8 {
            let deg = 45.0 * k as f64;
            if let Err(e) = check_push(ns, deg) {
                failures.push(e);
            }
        }
    }
    assert!(failures.is_empty(), "not recovered: {failures:#?}");
}

fn check_push(ns: f64, deg: f64) -> Result<(), String> {
    let s = run(ns, deg);
    eprintln!(
        "{ns} N s at {deg}°: recovered {} in {:?} s, {} steps, max torque ratio {:.2}",
        s.recovered, s.recovery_time_s, s.steps_taken, s.max_torque_ratio
    );
    if !s.recovered {
        return Err(format!("{ns} N s at {deg}°: {:?}", s.failure));
    }
    check_recovered(ns, deg, &s);
    if s.steps_taken > 0 {
        assert!(s.step_needed_at_s.is_some(), "{ns} N s at {deg}°: stepped without the stepping condition");
        let first = &s.steps[0];
        let dir = deg.to_radians();
        let along = first.placed[0] * dir.cos() + first.placed[1] * dir.sin();
        assert!(along > 0.05, "{ns} N s at {deg}°: first step not along the push: {first:?}");
    }
    Ok(())
}

/// Between the directions too: 20, 30 and 40 N s from sixteen directions 22.5°
/// apart, and nothing falls (one of them, 20 N s at 22.5°, still rocks after 5 s).
#[test]
fn no_push_up_to_forty_newton_seconds_from_sixteen_directions_fells_it() {
    let mut fell = Vec::new();
    let mut recovered = 0;
    for ns in [20.0, 30.0, 40.0] {
        for k in 0..16 {
            let deg = 22.5 * k as f64;
            let s = run(ns, deg);
            if s.fell {
                fell.push(format!("{ns} N s at {deg}°: {:?}", s.failure));
            }
            recovered += s.recovered as usize;
        }
    }
    eprintln!("recovered {recovered} of 48");
    assert!(fell.is_empty(), "fell: {fell:#?}");
}
