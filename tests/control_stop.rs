//! Gait initiation and termination (`control::start`, `control::stop`): the pendulum
//! references and the capture-point loop, checked against the pendulum integrated here
//! independently, and walks that start from standing, stop in one double stance and stand.

use gaitlab::balance::{FpeOptions, PlanarState};
use gaitlab::control::gait::GaitSpec;
use gaitlab::control::stop::{self, CaptureStop, MassState, StopParams, StopPlacement};
use gaitlab::control::walk::{self, GaitChange, WalkOptions};

const G: f64 = 9.81;

/// A walking-like start: the COM 0.15 m past a foot point at x = 0 and moving on, the
/// acceleration that foot point's force gives (its COP at the foot point).
fn start() -> MassState {
    let (x, z) = (0.15, 1.23);
    MassState { pos: [x, z], vel: [0.67, -0.1], acc: [G * x / z, 0.0] }
}

/// The pendulum `ẍ = (g/z)(x − p(t))` stepped by semi-implicit Euler at `h`.
fn pendulum(x0: f64, v0: f64, z: f64, duration: f64, h: f64, cop: impl Fn(f64) -> f64) -> (f64, f64) {
    let (mut x, mut v) = (x0, v0);
    let n = (duration / h).round() as usize;
    for i in 0..n {
        v += h * G / z * (x - cop(i as f64 * h));
        x += h * v;
    }
    (x, v)
}

/// The minimum-jerk blend `10r³ − 15r⁴ + 6r⁵`, written here apart from the library's.
fn blend(r: f64) -> f64 {
    let r = r.clamp(0.0, 1.0);
    r * r * r * (10.0 - 15.0 * r + 6.0 * r * r)
}

#[test]
fn the_hand_over_capture_cop_is_where_the_pendulum_comes_to_rest() {
    let s = start();
    let (x0, z) = (s.pos[0], s.pos[1]);
    let w = (G / z).sqrt();
    // No hand-over: the capture point itself.
    let instant = stop::handover_capture(s, 1e-5, G).unwrap();
    assert!((instant - stop::capture_point(x0, s.vel[0], w)).abs() < 1e-4, "{instant}");
    // A hand-over of 80 ms: the COP moves from the foot point (x − z ẍ/g = 0) to p_f by
    // minimum jerk. Integrated independently, the pendulum ends the hand-over with its
    // capture point at p_f, so held there the COP brings it to rest (x − p_f then decays
    // as e^{−ωt}); the pendulum is also followed for 1.5 s to see it settle.
    let th = 0.08;
    let pf = stop::handover_capture(s, th, G).unwrap();
    assert!(pf > instant, "the capture point runs on during the hand-over: {pf} vs {instant}");
    let (xt, vt) = pendulum(x0, s.vel[0], z, th, 1e-6, |t| pf * blend(t / th));
    assert!(
        (stop::capture_point(xt, vt, w) - pf).abs() < 1e-5,
        "capture point {} after the hand-over, p_f {pf}",
        stop::capture_point(xt, vt, w)
    );
    let (x, v) = pendulum(x0, s.vel[0], z, 1.5, 1e-6, |t| pf * blend(t / th));
    let settled = pf + (xt - pf) * (-w * (1.5 - th)).exp();
    assert!(
        (x - settled).abs() < 1e-3 && v.abs() < 0.02 && (x - pf).abs() < (xt - pf).abs() / 20.0,
        "after 1.5 s: x {x}, expected {settled} (p_f {pf}), v {v}"
    );
    // Hand over to a COP 1 cm short of p_f, and the capture point is left ahead of it: the
    // body runs away.
    let (x, v) = pendulum(x0, s.vel[0], z, th, 1e-6, |t| (pf - 0.01) * blend(t / th));
    assert!(stop::capture_point(x, v, w) - (pf - 0.01) > 0.005, "capture point {} left ahead of the COP", stop::capture_point(x, v, w));
    assert!(stop::handover_capture(MassState { pos: [0.0, -1.0], ..s }, th, G).is_err());
}

#[test]
fn the_stopping_fpe_accounts_for_the_hand_over() {
    // The FPE of the HAT of sagittal11 (54.2 kg, 3.59 kg m², upright, not turning) at a walking
    // touchdown state. With an instant hand-over it is Eqs. 6.1–6.9's own point.
    let s = start();
    let (mass, inertia) = (54.2, 3.586);
    let instant = stop::fpe_step(s, mass, inertia, G).unwrap().expect("a stopping step exists");
    let fpe = gaitlab::balance::fpe::solve_planar_fpe(
        &PlanarState { mass, inertia, height: s.pos[1], vx: s.vel[0], vz: s.vel[1], spin: 0.0, gravity: G },
        &FpeOptions::default(),
    )
    .unwrap();
    assert!((instant - s.pos[0] - fpe.step().unwrap().x).abs() < 1e-12);
    // Over an 80 ms hand-over the pendulum runs on; integrated independently with the COP
    // moving onto the returned foot centre c, the FPE of the state it reaches (height held,
    // so no vertical speed) is c again: the fixed point.
    let th = 0.08;
    let c = stop::fpe_after_handover(s, th, mass, inertia, G).unwrap().expect("a stopping step exists");
    assert!(c > instant, "the body runs on during the hand-over: {c} vs {instant}");
    let (x0, z) = (s.pos[0], s.pos[1]);
    let p0 = x0 - z * s.acc[0] / G;
    let (xt, vt) = pendulum(x0, s.vel[0], z, th, 1e-6, |t| p0 + (c - p0) * blend(t / th));
    let after = gaitlab::balance::fpe::solve_planar_fpe(
        &PlanarState { mass, inertia, height: z, vx: vt, vz: 0.0, spin: 0.0, gravity: G },
        &FpeOptions::default(),
    )
    .unwrap();
    assert!(
        (xt + after.step().unwrap().x - c).abs() < 1e-4,
        "FPE after the hand-over at {}, foot centre {c}",
        xt + after.step().unwrap().x
    );
    // Here the FPE's rigid-body step is a little shorter than the pendulum's capture point
    // (as at the default gait, 7 mm), and a body moving backwards steps back.
    assert!(c < stop::handover_capture(s, th, G).unwrap());
    let back = MassState { vel: [-s.vel[0], s.vel[1]], ..s };
    assert!(stop::fpe_after_handover(back, th, mass, inertia, G).unwrap().is_some_and(|b| b < x0));
    assert!(stop::fpe_after_handover(MassState { pos: [0.0, -1.0], ..s }, th, mass, inertia, G).is_err());
}

#[test]
fn the_capture_loop_brings_a_pendulum_to_rest_on_both_feet() {
    // The loop closed on the pendulum (each step the COP it asks for acts for 1 ms).
    let (z, dt) = (1.23, 1e-3);
    let p = StopParams::default();
    let (trail, lead, half) = (0.0, 0.41, 0.06);
    let mut cs = CaptureStop::new(p, trail, lead, half, z, 0.0, lead).unwrap();
    let (mut x, mut v) = (0.15, 0.67);
    let mut last_share = 0.0;
    let n = ((p.duration() + 1.5) / dt) as usize;
    for i in 0..n {
        let c = cs.command(i as f64 * dt, x, v, dt);
        assert!((0.0..=1.0).contains(&c.lead_share));
        assert!((c.lead_share - last_share).abs() <= dt / p.handover_s + 1e-12, "share jumped at step {i}");
        let split = trail + c.lead_share * (lead - trail);
        assert!((c.cop - split).abs() <= half + 1e-12, "COP {} outside the feet's reach of {split}", c.cop);
        assert!((c.acc_x - G / z * (x - c.cop)).abs() < 1e-9);
        last_share = c.lead_share;
        let (nx, nv) = pendulum(x, v, z, dt, dt / 10.0, |_| c.cop);
        (x, v) = (nx, nv);
        if i == ((p.handover_s + p.settle_s) / dt) as usize {
            // Settled over the leading foot's centre before the shift (the COM follows its
            // capture point at the pendulum's own rate ω).
            assert!((x - lead).abs() < 0.01 && v.abs() < 0.03, "before the shift: x {x}, v {v}");
        }
    }
    // 1.5 s after the shift the capture point's error has decayed by e^{−k·1.5} (k = 3/s).
    assert!((x - 0.5 * (trail + lead)).abs() < 2e-3 && v.abs() < 5e-3, "at the end: x {x}, v {v}");
    assert!((last_share - 0.5).abs() < 0.01, "share {last_share}");
    assert!(CaptureStop::new(p, 0.0, 0.0, half, z, 0.0, lead).is_err());
    assert!(CaptureStop::new(StopParams { handover_s: 0.0, ..p }, trail, lead, half, z, 0.0, lead).is_err());
}

#[test]
fn a_walk_stops_in_one_double_stance_and_stands_on_both_feet() {
    // Six steps of the default gait, the stop on the sixth touchdown, then standing, the
    // stopping step placed by the FPE (the default) and, in a second run, at the capture
    // point.
    for placement in [StopPlacement::Fpe, StopPlacement::CapturePoint] {
        stops_and_stands(placement);
    }
}

fn stops_and_stands(placement: StopPlacement) {
    let mut o = WalkOptions::walk_and_stop(GaitSpec::default(), 6).unwrap();
    o.stop.as_mut().unwrap().params.placement = placement;
    let mut last = None;
    let s = walk::run_with(&o, |_, x| last = Some(x.clone())).unwrap();
    assert!(!s.fell && s.stop_reason.is_none(), "{:?}", s.stop_reason);
    assert_eq!(s.steps_completed, 6, "no step after the stopping one");
    let st = s.stop.expect("the stop started");
    assert_eq!(st.aimed.fpe_ahead_of_com_m.is_some(), placement == StopPlacement::Fpe, "{:?}", st.aimed);
    let last = last.unwrap();
    assert!(last.t > st.touchdown_s + o.stop.unwrap().params.duration(), "the run outlasts the stop");
    assert!(st.final_com_speed_mps < 0.005, "still moving at {} m/s", st.final_com_speed_mps);
    assert!(st.final_com_from_feet_middle_m.abs() < 0.01, "COM {} m from the middle of the feet", st.final_com_from_feet_middle_m);
    for f in st.final_loads_n {
        assert!((f / s.body_weight_n - 0.5).abs() < 0.05, "loads {:?} N of {} N", st.final_loads_n, s.body_weight_n);
    }
    assert!(st.standing);
    assert!(s.max_torso_error_rad < 0.05, "torso error {} rad", s.max_torso_error_rad);
    assert!(s.max_com_tracking_error_m < 0.01, "COM error {} m", s.max_com_tracking_error_m);
    assert!(last.capture.is_some_and(|c| (c.lead_share - 0.5).abs() < 0.02), "{:?}", last.capture);
}

/// The SLIP state at the trailing leg's lift-off of the default gait: where a start from
/// standing must arrive.
fn lift_off_state() -> (MassState, f64) {
    let spec = GaitSpec::default();
    let g = gaitlab::control::gait::SlipGait::new(&spec.slip(54.24), spec.speed, 0, 0.0).unwrap();
    let e = g.sample(g.base.liftoff_s - 1e-9);
    (MassState { pos: e.com, vel: e.vel, acc: e.acc }, e.foot[0].unwrap())
}

#[test]
fn a_start_from_rest_reaches_the_slips_lift_off_state_on_the_pendulum() {
    use gaitlab::control::start::{GaitStart, StartParams};
    let (end, trail_foot) = lift_off_state();
    let p = StartParams::default();
    let s = GaitStart::plan(end, trail_foot - 0.06, p).unwrap();
    let z = end.pos[1];
    // At rest over the COP at the start, at the SLIP's state at the end.
    let (x0, v0, a0, p0) = s.sample(0.0);
    assert!(v0 == 0.0 && a0.abs() < 1e-9 && (p0 - x0).abs() < 1e-12, "start {x0} {v0} {a0} {p0}");
    let (xt, vt, _, pt) = s.sample(s.duration());
    assert!((xt - end.pos[0]).abs() < 1e-4 && (vt - end.vel[0]).abs() < 1e-3, "end ({xt}, {vt}) vs {:?}", end);
    // The end COP is the SLIP's own: its force's line through the mass.
    assert!((pt - (end.pos[0] - z * end.acc[0] / (G + end.acc[1]))).abs() < 1e-9);
    // Integrated independently with the COP the plan reports, the pendulum follows it.
    let (x, v) = pendulum(s.x0, 0.0, z, s.duration(), 1e-6, |t| s.sample(t).3);
    assert!((x - xt).abs() < 1e-3 && (v - vt).abs() < 5e-3, "independent ({x}, {v}) vs plan ({xt}, {vt})");
    // The COP stays between the standing point, the trailing foot and the end.
    for i in 0..=100 {
        let c = s.sample(s.duration() * i as f64 / 100.0).3;
        assert!(c >= s.trail_cop - 1e-12 && c <= s.end_cop.max(s.x0) + 1e-12, "COP {c}");
    }
    // Too fast to reach from rest over these feet: refused.
    let fast = MassState { vel: [3.0, 0.0], ..end };
    assert!(GaitStart::plan(fast, trail_foot - 0.06, p).is_err());
}

#[test]
fn a_walk_started_from_standing_walks_and_stops_standing() {
    let o = WalkOptions::walk_and_stop(GaitSpec::default(), 6).unwrap().starting_from_standing().unwrap();
    let mut first = Vec::new();
    let mut after_stop = 0;
    let s = walk::run_with(&o, |_, x| {
        if x.t < 0.45 {
            first.push(x.com);
        }
        after_stop += x.capture.is_some() as u64;
    })
    .unwrap();
    // The torques by phase count the standing before the set-off (0.5 s) and from the
    // stop's touchdown on (the capture loop's steps) as standing, both legs each step.
    let standing = s.joint_torques_by_phase["standing"]["knee"].control_steps;
    assert!(standing >= 2 * (500 + after_stop) && standing < 2 * (700 + after_stop), "{standing} standing, {after_stop} stopping steps");
    // Quiet standing before setting off: the HAT COM does not move.
    let (a, b) = (first[0], *first.last().unwrap());
    assert!((a[0] - b[0]).abs() < 1e-3 && (a[1] - b[1]).abs() < 1e-3, "moved from {a:?} to {b:?} while standing");
    assert!(!s.fell && s.stop_reason.is_none(), "{:?}", s.stop_reason);
    assert_eq!(s.steps_completed, 6);
    assert!(s.max_com_tracking_error_m < 0.01, "COM error {} m", s.max_com_tracking_error_m);
    assert!(s.max_torso_error_rad < 0.05, "torso error {} rad", s.max_torso_error_rad);
    assert!(s.stop.is_some_and(|st| st.standing), "{:?}", s.stop);
}

#[test]
fn a_0_75_m_per_s_walk_starts_from_standing_with_the_cop_further_back_and_stops() {
    // From rest, the COP held 6 cm behind the trailing foot point cannot gather 0.83 m/s by
    // the SLIP's lift-off; 8 cm behind (still on the heel pad) can. Measured: COM within
    // 9.0 mm, stopping standing after 3, 6 and 10 steps.
    let spec = GaitSpec { speed: 0.75, leg_angle: 0.35, ..GaitSpec::default() };
    let o = WalkOptions::walk_and_stop(spec, 6).unwrap().starting_from_standing().unwrap();
    let s = walk::run(&o).unwrap();
    assert!(!s.fell && s.stop_reason.is_none(), "{:?}", s.stop_reason);
    assert_eq!(s.steps_completed, 6);
    assert!(s.max_com_tracking_error_m < 0.01, "COM error {} m", s.max_com_tracking_error_m);
    assert!(s.stop.is_some_and(|st| st.standing), "{:?}", s.stop);
    // 0.8 m/s is out of reach from rest even so, and says where the COP was held.
    let fast = GaitSpec { speed: 0.8, leg_angle: 0.375, foot_point: 0.0875, ..GaitSpec::default() };
    let e = WalkOptions::walk(fast, 4).unwrap().starting_from_standing().expect_err("no start at 0.8 m/s").to_string();
    assert!(e.contains("cannot reach the SLIP's lift-off state") && e.contains("-0.080"), "{e}");
}

#[test]
fn a_walk_started_from_standing_speeds_up_to_0_8_m_per_s_and_stops() {
    // 0.8 m/s is out of reach from rest (above); begun on the default 0.6 m/s gait and
    // changed to it over two steps (0.7 m/s at 0.325 rad, then 0.8 m/s at 0.35 rad) it is
    // reached. Measured: COM within 14.7 mm, standing still a second after the stop (after
    // 6 and 14 steps it is still settling then, at 2.7 and 1.1 cm/s).
    let to = GaitSpec { speed: 0.8, leg_angle: 0.35, ..GaitSpec::default() };
    let change = GaitChange { from: GaitSpec::default(), steps: 2 };
    let o = WalkOptions { gait_change: Some(change), ..WalkOptions::default() }
        .walking_and_stopping(to, 10)
        .unwrap()
        .starting_from_standing()
        .unwrap();
    let s = walk::run(&o).unwrap();
    assert!(!s.fell && s.stop_reason.is_none(), "{:?}", s.stop_reason);
    assert_eq!(s.steps_completed, 10);
    assert!(s.max_com_tracking_error_m < 0.02, "COM error {} m", s.max_com_tracking_error_m);
    assert!(s.stop.is_some_and(|st| st.standing), "{:?}", s.stop);
    assert_eq!(s.touchdowns.len(), 10, "{:?}", s.touchdowns);
    // Once changed it walks at 0.8 m/s: the mean HAT speed over touchdowns 4 to 9 (five of
    // the 0.8 m/s gait's steps, the model within 2 cm of it at either end).
    let speed = s.speed_between_touchdowns(4, 9).unwrap();
    assert!((speed - 0.8).abs() < 0.02, "{speed} m/s over touchdowns 4 to 9");
    let gait = s.slip_gait.unwrap();
    assert!((gait.step_length_m / gait.step_period_s - 0.8).abs() < 1e-6, "{gait:?}");
}
