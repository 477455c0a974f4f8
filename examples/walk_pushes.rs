//! Pushes on the sagittal walker: a walk on `GaitSpec::default()` (0.6 m/s) begun in
//! motion is pushed at the HAT COM for 0.1 s, forward and backward, at 10 evenly spaced
//! phases of the stride after its 6th touchdown; a push is recovered if the walk goes on
//! to its last step and, from the 3rd step after the push, the HAT COM stays within the
//! issue's 1 cm of its reference. Prints, per phase and direction, whether a
//! push of Δv = 0.25 m/s (the issue's, impulse Δv × body mass) is recovered, the largest
//! Δv recovered and the largest walked on without falling (bisection to 0.01 m/s, up to
//! 1.5 m/s). The table behind
//! `docs/experiments/2026-12-24-human-reference-stance.md`.
//!
//! `cargo run --release --example walk_pushes -- [STEPS]`
use gaitlab::control::gait::GaitSpec;
use gaitlab::control::walk::{WalkOptions, WalkSummary, Walker};

const PUSH_S: f64 = 0.1;
const PUSHED_AFTER: usize = 6;
const SETTLE_STEPS: usize = 3;

/// The walk with a push of `dv` m/s (signed) at `phase` of the stride after touchdown
/// `PUSHED_AFTER`; `None` for no push.
fn walk(o: &WalkOptions, push: Option<(f64, f64)>, stride_s: f64) -> WalkSummary {
    let (mut w, mut world) = Walker::new(o).expect("the walk starts");
    let mass = w.model().total_mass();
    let n = (o.duration_s / o.dt).round() as usize;
    let (mut at, mut pushed) = (None, false);
    for _ in 0..n {
        let s = w.summary();
        if let (Some((_, phase)), None) = (push, at)
            && s.steps_completed == PUSHED_AFTER
        {
            at = Some(s.touchdowns[PUSHED_AFTER - 1].time_s + phase * stride_s);
        }
        if let (Some(t), Some((dv, _)), false) = (at, push, pushed)
            && s.simulated_s >= t - 0.5 * o.dt
        {
            w.push(dv * mass, PUSH_S).expect("a push in range");
            pushed = true;
        }
        match w.step(&mut world) {
            Ok(Some(_)) => {}
            _ => break,
        }
    }
    w.summary()
}

/// Walked on to the end without falling.
fn walked_on(s: &WalkSummary, steps: usize) -> bool {
    !s.fell && s.stop_reason.is_none() && s.steps_completed >= steps
}

/// Walked on to the end, and from the `SETTLE_STEPS`th step after the push the COM within
/// the 1 cm of its reference.
fn recovered(s: &WalkSummary, steps: usize) -> bool {
    walked_on(s, steps) && s.max_com_tracking_error_by_step_m[PUSHED_AFTER + SETTLE_STEPS..steps].iter().all(|&e| e <= COM_BOUND_M)
}

const COM_BOUND_M: f64 = 0.01;

fn main() {
    let steps: usize = std::env::args().nth(1).map_or(16, |s| s.parse().expect("a step count"));
    let o = WalkOptions::walk(GaitSpec::default(), steps).expect("the default gait walks");
    let plain = walk(&o, None, 0.0);
    let worst = plain.max_com_tracking_error_by_step_m[PUSHED_AFTER + SETTLE_STEPS..steps].iter().fold(0.0f64, |a, &b| a.max(b));
    let stride_s = 2.0 * plain.slip_gait.expect("a SLIP walk").step_period_s;
    println!(
        "unpushed: {} steps, worst COM error from step {} on {:.4} m; stride {stride_s:.3} s",
        plain.steps_completed,
        PUSHED_AFTER + SETTLE_STEPS,
        worst
    );
    println!(
        "| phase | fwd 0.25 recovered | largest fwd recovered | largest fwd walked on | back 0.25 recovered | largest back recovered | largest back walked on |"
    );
    println!("|---|---|---|---|---|---|---|");
    let mut all = 0;
    for i in 0..10 {
        let phase = i as f64 / 10.0;
        let mut row = format!("| {phase:.1} |");
        for sign in [1.0, -1.0] {
            let run = |dv: f64| walk(&o, Some((sign * dv, phase)), stride_s);
            let at_025 = recovered(&run(0.25), steps);
            all += at_025 as usize;
            let largest = |ok: &dyn Fn(&WalkSummary) -> bool| {
                let (mut lo, mut hi) = (0.0, 1.5);
                if ok(&run(hi)) {
                    return hi;
                }
                while hi - lo > 0.01 {
                    let mid = 0.5 * (lo + hi);
                    if ok(&run(mid)) { lo = mid } else { hi = mid }
                }
                lo
            };
            let (rec, on) = (largest(&|s| recovered(s, steps)), largest(&|s| walked_on(s, steps)));
            row += &format!(" {} | {rec:.2} | {on:.2} |", if at_025 { "yes" } else { "no" });
        }
        println!("{row}");
    }
    println!("recovered at 0.25 m/s: {all} of 20");
}
