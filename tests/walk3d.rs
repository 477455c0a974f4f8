//! The 3D humanoid walking on a velocity command (issue 20): from standing, at the
//! commanded speed with a human step, turning, stopping; bad commands refused.

use gaitlab::reduced::human_gait::{human_cadence, human_step_length};
use gaitlab::stepping::walk::WalkCommand;
use gaitlab::stepping::walk::run::{Walk3dOptions, Walk3dSummary, WalkPush, run};

fn walk(speed: f64, turn_deg_s: f64, steps: usize, stop: bool) -> Walk3dSummary {
    let opts = Walk3dOptions {
        command: WalkCommand { speed, turn_rate: turn_deg_s.to_radians(), sideways: 0.0 },
        steps,
        stop,
        ..Walk3dOptions::default()
    };
    run(&opts).expect("the walk runs")
}

#[test]
fn from_standing_it_walks_thirty_steps_at_the_commanded_speed_with_a_human_step() {
    let v = 0.8;
    let s = walk(v, 0.0, 30, false);
    assert!(!s.fell && s.steps_completed == 30, "{} steps, {}", s.steps_completed, s.stop_reason);
    // Issue 20: speed within 5 % over the last 20 steps; step length and cadence within
    // ±15 % of human walking at that speed (the walk ratio, Grieve 1968 via Kuo 2001).
    let speed = s.mean_speed_mps.expect("a speed");
    assert!((speed / v - 1.0).abs() < 0.05, "mean speed {speed} m/s");
    let (length, cadence) = (s.step_length_m.expect("a step"), s.cadence_steps_per_min.expect("a cadence"));
    assert!((length / human_step_length(v) - 1.0).abs() < 0.15, "step {length} m");
    assert!((cadence / human_cadence(v) - 1.0).abs() < 0.15, "cadence {cadence} /min");
    // Every landing near its target.
    for f in &s.footsteps {
        let miss = ((f.placed[0] - f.target[0]).powi(2) + (f.placed[1] - f.target[1]).powi(2)).sqrt();
        assert!(miss < 0.05, "foot {} at t {:.3} missed its target by {miss:.3} m", f.foot, f.time);
    }
}

#[test]
fn it_stops_on_command_within_two_steps_and_stands() {
    let s = walk(0.8, 0.0, 8, true);
    assert!(!s.fell && s.standing_at_end, "{}", s.stop_reason);
    assert!(s.steps_completed <= 8 + 2, "{} steps for a stop after 8", s.steps_completed);
}

/// The direction of the COM's travel over each stride (two steps, so that the sideways
/// sway cancels) beside the commanded heading at its middle (degrees): the largest
/// difference.
fn largest_travel_heading_error(s: &Walk3dSummary) -> f64 {
    s.footsteps
        .windows(3)
        .skip(2)
        .map(|w| {
            let (a, b) = (w[0].com, w[2].com);
            let travel = (b[1] - a[1]).atan2(b[0] - a[0]);
            let e = travel - w[1].heading;
            e.sin().atan2(e.cos()).to_degrees().abs()
        })
        .fold(0.0, f64::max)
}

#[test]
fn turning_at_ten_degrees_a_second_its_path_follows_the_heading() {
    let s = walk(0.8, 10.0, 20, false);
    assert!(!s.fell && s.steps_completed == 20, "{} steps, {}", s.steps_completed, s.stop_reason);
    let last = s.footsteps.last().expect("steps");
    assert!(last.heading.to_degrees() > 90.0, "turned {} deg", last.heading.to_degrees());
    // Issue 20: the heading follows the command within 10° (here the direction walked;
    // the torso's own yaw sways more, `max_heading_error_deg`).
    let e = largest_travel_heading_error(&s);
    assert!(e < 10.0, "the path is {e:.1} deg off the commanded heading");
    // The summary reports the same measure.
    let reported = s.max_path_heading_error_deg.expect("enough steps");
    assert!((reported - e).abs() < 1e-9, "summary {reported} vs {e}");
}

#[test]
fn a_command_out_of_range_is_refused_by_name() {
    let opts = Walk3dOptions { command: WalkCommand { speed: 3.0, ..WalkCommand::default() }, ..Walk3dOptions::default() };
    let e = run(&opts).expect_err("3 m/s is refused").to_string();
    assert!(e.contains("walk speed") && e.contains('3'), "{e}");
    let opts = Walk3dOptions { command: WalkCommand { turn_rate: 2.0, ..WalkCommand::default() }, ..Walk3dOptions::default() };
    assert!(run(&opts).expect_err("2 rad/s is refused").to_string().contains("turn rate"));
}

#[test]
fn a_backward_push_of_the_issues_size_is_walked_through() {
    // Issue 20: 0.1 s pushes at the pelvis of Δv = 0.3 m/s (24 N s on 80 kg) while walking
    // at 1.0 m/s; here from behind the walker's back (180°: against the walk), after 6 s.
    let push = WalkPush { impulse_ns: 24.0, direction_deg: 180.0, at_s: 6.0, duration_s: WalkPush::DURATION_S };
    let opts = Walk3dOptions {
        command: WalkCommand { speed: 1.0, ..WalkCommand::default() },
        steps: 16,
        pushes: vec![push],
        ..Walk3dOptions::default()
    };
    let s = run(&opts).expect("the walk runs");
    let p = &s.pushes[0];
    assert!(p.time_s.is_some() && p.recovered && !s.fell, "{p:?}, {} steps", s.steps_completed);
    assert!((p.world_direction_deg.expect("pushed") - 180.0).abs() < 1e-9);
}

#[test]
fn at_1_2_m_s_it_walks_thirty_steps_and_the_knee_stays_within_the_issues_bound() {
    let s = walk(1.2, 0.0, 30, false);
    assert!(!s.fell && s.steps_completed == 30, "{} steps, {}", s.steps_completed, s.stop_reason);
    // Issue 20: knee 95th percentile ≤ 1.5 N m/kg at 1.2 m/s (commanded, both legs).
    let knee = s.joint_torques["knee"].p95_nm_per_kg;
    assert!(knee <= 1.5, "knee p95 {knee} N m/kg");
}

#[test]
fn a_sudden_change_of_speed_changes_the_gait_and_it_walks_on() {
    use gaitlab::stepping::walk::run::{CommandChange, gait_numbers};
    // Issue 20: a command may change at any time and the gait changes smoothly. From 0.6
    // to 1.0 m/s at once, then going back: the gait follows within a few steps.
    let at = |after_steps: usize, speed: f64| CommandChange { after_steps, command: WalkCommand { speed, ..WalkCommand::default() } };
    let opts = Walk3dOptions {
        command: WalkCommand { speed: 0.6, ..WalkCommand::default() },
        steps: 34,
        changes: vec![at(8, 1.0), at(22, 0.6)],
        ..Walk3dOptions::default()
    };
    let s = run(&opts).expect("the walk runs");
    assert!(!s.fell && s.steps_completed == 34, "{} steps, {}", s.steps_completed, s.stop_reason);
    for (steps, v) in [(&s.footsteps[..22], 1.0), (&s.footsteps[..], 0.6)] {
        let speed = gait_numbers(steps, 8).0.expect("a speed");
        assert!((speed / v - 1.0).abs() < 0.05, "{speed} m/s over the 8 steps before step {}, asked {v}", steps.len());
    }
}
