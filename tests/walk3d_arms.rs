//! `humanoid3d-arms`, whose upper arms swing at shoulder pitch joints: the walker swings
//! each arm against its own side's leg, which takes the swing leg's yaw momentum off the
//! trunk (issue 20's turning and speed); standing, the arms are held and the pushes of
//! issue 7 are still caught.

use gaitlab::stepping::push::{self, PushOptions};
use gaitlab::stepping::walk::WalkCommand;
use gaitlab::stepping::walk::run::{CommandChange, Walk3dOptions, Walk3dSummary, run, run_with};
use std::path::PathBuf;

fn arms_model() -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/urdf/humanoid3d-arms.urdf"))
}

fn opts(model: Option<PathBuf>, speed: f64, steps: usize) -> Walk3dOptions {
    Walk3dOptions { model, command: WalkCommand { speed, ..WalkCommand::default() }, steps, ..Walk3dOptions::default() }
}

/// Pearson correlation of two series.
fn correlation(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len() as f64;
    let (ma, mb) = (a.iter().sum::<f64>() / n, b.iter().sum::<f64>() / n);
    let cov: f64 = a.iter().zip(b).map(|(x, y)| (x - ma) * (y - mb)).sum();
    let va: f64 = a.iter().map(|x| (x - ma).powi(2)).sum();
    let vb: f64 = b.iter().map(|y| (y - mb).powi(2)).sum();
    cov / (va * vb).sqrt()
}

#[test]
fn each_arm_swings_against_its_own_leg() {
    let (mut shoulder, mut hips, mut swing) = (Vec::new(), Vec::new(), 0.0f64);
    let s = run_with(&opts(Some(arms_model()), 1.0, 12), |world, h, _| {
        let (q, _) = h.state(world).unwrap();
        let angle = |name: &str| q[h.actuated.iter().find(|a| a.name == name).expect(name).q_index];
        if world.time() > 2.0 {
            shoulder.push(angle("shoulder_l"));
            hips.push(angle("hip_pitch_l") - angle("hip_pitch_r"));
            swing = swing.max(angle("shoulder_l").abs());
        }
    })
    .expect("the walk runs");
    assert!(!s.fell && s.steps_completed == 12, "{} steps, {}", s.steps_completed, s.stop_reason);
    // The left arm goes forward as the left leg goes back: against the lead of the left
    // hip over the right.
    let r = correlation(&shoulder, &hips);
    assert!(r < -0.8, "left shoulder against the left hip's lead: correlation {r}");
    assert!(swing > 0.1, "the arm swings {swing} rad");
}

#[test]
fn at_one_point_four_metres_a_second_it_walks_thirty_steps() {
    // Issue 20: 30 steps from standing at 1.4 m/s (humanoid3d, arms welded, falls after 5).
    let s: Walk3dSummary = run(&opts(Some(arms_model()), 1.4, 30)).expect("the walk runs");
    assert!(!s.fell && s.steps_completed == 30, "{} steps, {}", s.steps_completed, s.stop_reason);
}

#[test]
fn turning_at_thirty_degrees_a_second_inside_a_walk_its_path_keeps_within_ten_degrees() {
    // Issue 20: at 1.0 m/s with 30°/s the heading follows the command within 10°, and a
    // 90° turn completes. Here 30°/s from the 8th step to the 30th (330° in all): the inner
    // steps of the curve are judged across the step's own direction (across the heading of
    // now they looked 7 cm narrower and were clamped wide: 20°/s fell), and each stance's
    // capture-point reference is turned to the heading it ends at (else the path lagged 28°).
    let mut o = opts(Some(arms_model()), 1.0, 30);
    let turning = WalkCommand { turn_rate: 30f64.to_radians(), ..o.command };
    o.changes = vec![CommandChange { after_steps: 8, command: turning }];
    let s = run(&o).expect("the walk runs");
    assert!(!s.fell && s.steps_completed == 30, "{} steps, {}", s.steps_completed, s.stop_reason);
    assert!(s.heading_change_deg >= 90.0, "turned {:.0}°", s.heading_change_deg);
    let e = s.max_path_heading_error_deg.expect("enough steps");
    assert!(e < 10.0, "the path is {e:.1}° off the commanded heading");
}

#[test]
fn it_walks_round_a_circle_three_metres_across() {
    // Issue 20: a walk around a 3 m circle completes: 0.8 m/s at 0.8 / 1.5 rad/s (30.6°/s),
    // 40 steps from standing, more than once round.
    let mut o = opts(Some(arms_model()), 0.8, 40);
    o.command.turn_rate = 0.8 / 1.5;
    let s = run(&o).expect("the walk runs");
    assert!(!s.fell && s.steps_completed == 40, "{} steps, {}", s.steps_completed, s.stop_reason);
    assert!(s.heading_change_deg >= 360.0, "turned {:.0}°", s.heading_change_deg);
}

#[test]
fn the_swinging_arms_keep_the_trunk_nearer_its_heading_than_welded_ones() {
    let welded = run(&opts(None, 1.0, 20)).expect("the walk runs");
    let arms = run(&opts(Some(arms_model()), 1.0, 20)).expect("the walk runs");
    assert!(!arms.fell && arms.steps_completed == 20, "{} steps, {}", arms.steps_completed, arms.stop_reason);
    assert!(
        arms.max_heading_error_deg < welded.max_heading_error_deg,
        "torso yaw error: arms {:.1}°, welded {:.1}°",
        arms.max_heading_error_deg,
        welded.max_heading_error_deg
    );
}

#[test]
fn standing_with_free_shoulders_it_catches_issue_sevens_forty_newton_second_pushes() {
    let mut failures = Vec::new();
    for k in 0..8 {
        let deg = 45.0 * k as f64;
        let s = push::run(&PushOptions { model: Some(arms_model()), impulse_ns: 40.0, direction_deg: deg, ..Default::default() }).unwrap();
        if !s.recovered || s.fell || s.steps_taken > 3 {
            failures.push(format!("{deg}°: recovered {} fell {} steps {}", s.recovered, s.fell, s.steps_taken));
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}
