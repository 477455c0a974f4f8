//! The SLIP walking reference laid onto the ground (`control::gait`), the swing foot's
//! path, a start in motion, and the walk as far as it goes: double stance on the SLIP.

use gaitlab::control::feedback;
use gaitlab::control::gait::{GaitSpec, SlipGait};
use gaitlab::control::phase::Phase;
use gaitlab::control::swing::FootSwing;
use gaitlab::control::torques::TorqueStats;
use gaitlab::control::walk::{self, DoubleStanceForces, Scenario, WalkOptions};
use nalgebra::Point3;
use std::collections::BTreeMap;

fn gait() -> SlipGait {
    let spec = GaitSpec::default();
    SlipGait::new(&spec.slip(54.24), spec.speed, 0, 0.0).unwrap()
}

#[test]
fn reference_acceleration_is_the_derivative_of_its_velocity() {
    let g = gait();
    differentiates(&g, 3.0 * g.period(), 300);
    // The same across a change of gait (0.6 → 0.7 → 0.8 m/s, spread 0.3 → 0.35 rad),
    // the part each new cycle carries over included.
    let spec = GaitSpec::default();
    let to = |speed: f64, leg_angle: f64| (GaitSpec { speed, leg_angle, ..spec }.slip(54.24), speed);
    let changed = gait().then(&[to(0.7, 0.325), to(0.8, 0.35)]).unwrap();
    differentiates(&changed, changed.step_start(4).0, 400);
}

/// Over `n` instants of `span`, the reference's acceleration is its velocity's derivative
/// and the velocity its position's (central differences).
fn differentiates(g: &SlipGait, span: f64, n: usize) {
    let h = 1e-5;
    for i in 0..n {
        let t = span * i as f64 / n as f64 + 1e-3;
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
    assert!((length / period - GaitSpec::default().speed).abs() < 1e-6, "speed {}", length / period);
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
        assert!(after.foot[k].is_some_and(|f| (f - x).abs() < 1e-9), "foot {:?}, touchdown at {x}", after.foot[k]);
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
        assert!((lo - td - (g.period() + g.base.liftoff_s - g.base.touchdown_s)).abs() < 1e-9);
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

fn walk_options(spec: GaitSpec, seconds: f64) -> WalkOptions {
    WalkOptions { scenario: Scenario::Walk(spec), duration_s: seconds, ..WalkOptions::default() }
}

#[test]
fn a_walk_starts_mid_stance_moving_with_the_slip() {
    // Upright, and with the torso leaned forward.
    for lean in [0.0, 0.1] {
        starts_mid_stance_moving_with_the_slip(lean);
    }
}

fn starts_mid_stance_moving_with_the_slip(lean: f64) {
    let o = WalkOptions::walk(GaitSpec { torso_lean: lean, ..GaitSpec::default() }, 1).unwrap();
    let (_walker, world) = walk::Walker::new(&o).unwrap();
    let (model, d, map) = walk::load_model(&o).unwrap();
    let (q, v) = walk::read_state(&world, &d).unwrap();
    let g = walk::walk_gait(&o).unwrap();
    // Gait time 0 is the limit cycle's section: mid single stance on leg 0.
    let r = g.sample(0.0);
    assert!(r.foot[0].is_some() && r.foot[1].is_none());
    let (pos, vel) = feedback::torso_state(&d, &map, &q, &v).unwrap();
    for j in 0..2 {
        assert!((pos[j] - r.com[j]).abs() < 1e-6, "HAT COM {pos:?}, SLIP {:?}", r.com);
        assert!((vel[j] - r.vel[j]).abs() < 1e-4, "HAT COM velocity {vel:?}, SLIP {:?}", r.vel);
    }
    // (Rapier keeps joint positions in f32.)
    assert!((pos[2] + lean).abs() < 1e-6 && vel[2].abs() < 1e-4, "torso {pos:?} {vel:?}");
    // Leaning forward by `lean` about the hips carries them back under the HAT COM by
    // |hip − COM| sin(lean) (0.342 m from the HAT COM to the hips, upright).
    let hip = d.point_position(&q, map.legs[0].bodies[0], &Point3::origin()).unwrap();
    let reach = (hip.x - pos[0]).hypot(hip.z - pos[1]);
    assert!((reach - 0.342).abs() < 1e-3, "hips {reach} m from the HAT COM");
    assert!((hip.x - pos[0] + reach * lean.sin()).abs() < 1e-6, "hips {} m ahead of the HAT COM at a {lean} rad lean", hip.x - pos[0]);
    // The stance foot is planted: its pad centres do not move.
    let stance = &map.legs[0];
    for (body, (c, _)) in [(stance.hindfoot, stance.heel_pad), (stance.forefoot, stance.fore_pad)] {
        let pv = d.point_velocity(&q, &v, body, &c).unwrap();
        assert!(pv.norm() < 1e-3, "pad centre of '{}' moves at {pv:?}", model.bodies[body].name);
    }
    // The swing foot is mid-swing: off the ground, and passing the body forward.
    let swing = &map.legs[1];
    let (ankle, stance_ankle) = [swing, stance].map(|l| d.point_position(&q, l.hindfoot, &Point3::origin()).unwrap()).into();
    let ankle_v = d.point_velocity(&q, &v, swing.hindfoot, &Point3::origin()).unwrap();
    assert!(ankle.z > stance_ankle.z + 0.03, "swing ankle at {}, stance ankle at {}", ankle.z, stance_ankle.z);
    assert!(ankle_v.x > 2.0 * r.vel[0], "swing ankle at {} m/s, body at {} m/s", ankle_v.x, r.vel[0]);
}

#[test]
fn an_unreachable_walking_start_is_refused_clearly() {
    let far = GaitSpec { foot_point: 0.3, ..GaitSpec::default() };
    let e = walk::Walker::new(&walk_options(far, 1.0)).err().expect("an ankle 0.3 m behind the foot point is out of reach").to_string();
    assert!(e.contains("cannot reach its foot point") || (e.contains("ankle") && e.contains("outside the limits")), "{e}");
    let bad = GaitSpec { stiffness: -1.0, ..GaitSpec::default() };
    let e = walk::Walker::new(&walk_options(bad, 1.0)).err().expect("a negative stiffness").to_string();
    assert!(e.contains("stiffness") && e.contains("-1"), "{e}");
    for (bad, name) in [
        (GaitSpec { landing_toe_down: 0.7, ..GaitSpec::default() }, "landing_toe_down"),
        (GaitSpec { torso_lean: f64::NAN, ..GaitSpec::default() }, "torso_lean"),
    ] {
        let e = walk::Walker::new(&walk_options(bad, 1.0)).err().expect(name).to_string();
        assert!(e.contains(name) && e.contains("expected a finite angle under 0.5 rad"), "{e}");
    }
}

#[test]
fn at_half_millisecond_steps_the_default_gait_walks_landing_forefoot_first() {
    // Landing flat, the default gait falls after 3 steps at 0.5 ms (and 0.25 ms) steps, its
    // trailing ankle held at its −0.87 rad limit; a 0.03 rad toe-down landing walks 20
    // steps at 1, 0.5 and 0.25 ms. Measured: COM within 3.1 mm at each.
    let spec = GaitSpec { landing_toe_down: 0.03, ..GaitSpec::default() };
    let o = WalkOptions { dt: 0.0005, ..WalkOptions::walk(spec, 20).unwrap() };
    assert_walked_twenty_steps_on_the_pads(&walk::run(&o).unwrap());
}

/// The targets for a 20-step walk: no fall, each step through a double stance,
/// the HAT COM within 1 cm of the SLIP, the torso within a few degrees, and the pads
/// compressed less than their thickness (Sec. 4.4: 22.8 mm heel, 13.2 mm forefoot).
fn assert_walked_twenty_steps_on_the_pads(s: &walk::WalkSummary) {
    assert_walked_twenty_steps_within(s, 0.01);
}

/// [`assert_walked_twenty_steps_on_the_pads`] with the COM within `com_error` (m).
fn assert_walked_twenty_steps_within(s: &walk::WalkSummary, com_error: f64) {
    assert_walked_steps_within(s, 20, com_error);
}

/// [`assert_walked_twenty_steps_within`] for a walk of `steps` steps.
fn assert_walked_steps_within(s: &walk::WalkSummary, steps: usize, com_error: f64) {
    assert!(!s.fell && s.stop_reason.is_none(), "{:?}", s.stop_reason);
    assert_eq!(s.steps_completed, steps);
    assert_eq!(s.double_stance_phases, steps + 1, "every step through a double stance");
    assert!(s.max_com_tracking_error_m < com_error, "COM error {} m", s.max_com_tracking_error_m);
    assert!(s.max_torso_error_rad < 0.05, "torso error {} rad", s.max_torso_error_rad);
    for (pad, depth) in &s.max_pad_compression_m {
        let thickness = if pad.contains("heel") { 0.0228 } else { 0.0132 };
        assert!(*depth < thickness, "{pad} compressed {depth} m");
    }
}

#[test]
fn walks_twenty_steps_on_the_slip_through_double_stances() {
    // The targets at the default gait (0.6 m/s; at 1.2 m/s it walks on the pads
    // but not within 1 cm, see the test below): 20 steps without falling, each through a double
    // stance, the HAT COM within 1 cm of the SLIP, the torso within a few degrees, the
    // pads compressed less than their thickness (Sec. 4.4: 22.8 mm heel, 13.2 mm
    // forefoot). Measured: COM within 2.8 mm (RMS 0.8 mm), torso within 0.0066 rad,
    // heel pads 14.2 mm, forefoot pads 7.2 mm.
    let o = WalkOptions::walk(GaitSpec::default(), 20).unwrap();
    let period = walk::walk_gait(&o).unwrap().period();
    // Vertical momentum over whole steps: the mean ground force is the body weight.
    let (t_from, t_to) = (2.0 * period, 19.0 * period);
    let (mut fz, mut n) = (0.0, 0usize);
    let mut commanded: [Vec<f64>; 3] = Default::default();
    // The same by what each leg was doing, classified here from the sample's phase (the
    // mapping's own test is in `control::torques`; this checks the statistics kept).
    let mut by_phase: BTreeMap<&str, [Vec<f64>; 3]> = BTreeMap::new();
    // Touchdowns: the phase turning from single to double stance, with the HAT COM there.
    let (mut touchdowns, mut single) = (Vec::new(), false);
    let s = walk::run_with(&o, |_, x| {
        let now = matches!(x.phase, Phase::Single { .. });
        if single && !now {
            touchdowns.push(walk::TouchdownAt { time_s: x.t, hat_com_x_m: x.com[0] });
        }
        single = now;
        if x.t >= t_from && x.t < t_to {
            fz += x.loads[0] + x.loads[1];
            n += 1;
        }
        for (k, leg) in x.tau.into_iter().enumerate() {
            let phase = match x.phase {
                Phase::Single { stance } if stance == k => "single_stance",
                Phase::Single { .. } => "swing",
                Phase::Double { leading: None } => "standing",
                Phase::Double { leading: Some(l) } if l == k => "double_stance_leading",
                Phase::Double { .. } => "double_stance_trailing",
            };
            for (j, tau) in leg.into_iter().enumerate() {
                commanded[j].push(tau.abs());
                by_phase.entry(phase).or_default()[j].push(tau.abs());
            }
        }
    })
    .unwrap();
    assert_walked_twenty_steps_on_the_pads(&s);
    assert_eq!(s.touchdowns, touchdowns);
    let speed = (touchdowns[19].hat_com_x_m - touchdowns[9].hat_com_x_m) / (touchdowns[19].time_s - touchdowns[9].time_s);
    assert_eq!(s.speed_between_touchdowns(10, 20), Some(speed));
    assert!(
        (speed - 0.6).abs() < 0.02 && s.speed_between_touchdowns(10, 21).is_none() && s.speed_between_touchdowns(0, 2).is_none(),
        "{speed} m/s"
    );
    let mean = fz / n as f64;
    assert!((mean / s.body_weight_n - 1.0).abs() < 0.01, "mean vertical GRF {mean} N, weight {} N", s.body_weight_n);
    assert_torque_statistics_match(&s.joint_torques, s.body_weight_n, commanded);
    // Bounded: 95 % of the commands within the effort limits (measured at the default gait:
    // 95th percentiles 117, 163 and 106 N m, 1.5, 2.0 and 1.3 N m/kg).
    for (kind, limit) in ["hip", "knee", "ankle"].into_iter().zip(effort_limits()) {
        assert!(s.joint_torques[kind].p95_nm < limit, "{kind}: {:?}", s.joint_torques[kind]);
    }
    // By phase: a walk begun in motion never stands, and every phase of walking is there.
    assert_eq!(s.joint_torques_by_phase.keys().map(String::as_str).collect::<Vec<_>>(), by_phase.keys().copied().collect::<Vec<_>>());
    assert_eq!(by_phase.keys().copied().collect::<Vec<_>>(), ["double_stance_leading", "double_stance_trailing", "single_stance", "swing"]);
    for (phase, commanded) in by_phase {
        assert_torque_statistics_match(&s.joint_torques_by_phase[phase], s.body_weight_n, commanded);
    }
    // Where the torques are: a swinging leg's ankle moves only its foot (measured: 95th
    // percentile 2 N m, against 111 N m in single stance), and the trailing knee of a
    // double stance carries the most (228 N m, single stance 121 N m).
    let p95 = |phase: &str, kind: &str| s.joint_torques_by_phase[phase][kind].p95_nm;
    assert!(p95("swing", "ankle") < 0.1 * p95("single_stance", "ankle"));
    assert!(p95("double_stance_trailing", "knee") > p95("single_stance", "knee"));
}

/// The URDF's effort limits of one leg's hip, knee and ankle (both legs have the same).
fn effort_limits() -> [f64; 3] {
    let (model, _, map) = walk::load_model(&WalkOptions::default()).unwrap();
    [0, 1, 2].map(|j| {
        model
            .bodies
            .iter()
            .find(|b| b.joint.name == map.actuated[j])
            .and_then(|b| b.joint.effort)
            .expect("an actuated joint with an effort limit")
    })
}

/// The summary's torque statistics against the commanded torques of every sample, sorted
/// here: nearest-rank quantiles (the summary's are to its 1 N m bins, never below), the
/// largest, per kg of body mass; the commands over the limit are those the world cut.
fn assert_torque_statistics_match(stats: &BTreeMap<String, TorqueStats>, body_weight_n: f64, mut commanded: [Vec<f64>; 3]) {
    let body_mass = body_weight_n / 9.81;
    let limits = effort_limits();
    for (j, kind) in ["hip", "knee", "ankle"].into_iter().enumerate() {
        let t = &stats[kind];
        let v = &mut commanded[j];
        v.sort_by(f64::total_cmp);
        assert_eq!(t.control_steps as usize, v.len(), "{kind}");
        for (p, got) in [(0.5, t.median_nm), (0.95, t.p95_nm)] {
            let rank = (p * v.len() as f64).ceil() as usize;
            let want = v[rank - 1];
            assert!(got >= want && got < want + 1.0, "{kind} {p}-quantile {got} N m, sorted {want} N m");
        }
        assert_eq!(t.max_nm, *v.last().unwrap(), "{kind}");
        assert!((t.p95_nm_per_kg - t.p95_nm / body_mass).abs() < 1e-9 * t.p95_nm.max(1.0), "{kind}");
        let over = v.iter().filter(|&&x| x > limits[j]).count() as f64 / v.len() as f64;
        assert!((t.over_limit_fraction - over).abs() < 1e-12, "{kind}: {} against {over}", t.over_limit_fraction);
    }
}

#[test]
fn slip_leg_forces_in_double_stance_bring_the_hips_to_human_torques() {
    // The default gait with each double stance's foot forces leaning like the SLIP legs
    // instead of parallel. Measured: hip 95th percentile 0.91 N m/kg against 1.46 (human
    // walking's peak about 1.0), in double stance 1.51 and 1.61 against 1.89 and 1.96
    // (leading, trailing leg), the trailing knee 2.42 against 2.85; COM within 2.7 mm.
    let parallel = walk::run(&WalkOptions::walk(GaitSpec::default(), 20).unwrap()).unwrap();
    let o = WalkOptions { double_stance_forces: DoubleStanceForces::SlipLegs, ..WalkOptions::walk(GaitSpec::default(), 20).unwrap() };
    let leaning = walk::run(&o).unwrap();
    assert_walked_twenty_steps_on_the_pads(&leaning);
    let hip = |s: &walk::WalkSummary| s.joint_torques["hip"].p95_nm_per_kg;
    assert!(hip(&leaning) < 1.0 && hip(&leaning) < 0.75 * hip(&parallel), "hip p95 {} against {} N m/kg", hip(&leaning), hip(&parallel));
    for phase in ["double_stance_leading", "double_stance_trailing"] {
        let p95 = |s: &walk::WalkSummary, kind: &str| s.joint_torques_by_phase[phase][kind].p95_nm;
        assert!(p95(&leaning, "hip") < 0.9 * p95(&parallel, "hip"), "{phase}");
    }
    let knee = |s: &walk::WalkSummary| s.joint_torques_by_phase["double_stance_trailing"]["knee"].p95_nm;
    assert!(knee(&leaning) < 0.9 * knee(&parallel));
    // Single stance has no sharing: its torques differ only through the state the double
    // stances leave (measured: 95th percentiles within 1 %; asserted within 5 %).
    for kind in ["hip", "knee", "ankle"] {
        let p95 = |s: &walk::WalkSummary| s.joint_torques_by_phase["single_stance"][kind].p95_nm;
        assert!((p95(&leaning) - p95(&parallel)).abs() <= 0.05 * p95(&parallel), "{kind}");
    }
}

#[test]
fn walks_twenty_steps_at_1_0_m_per_s_on_the_volumetric_pads() {
    // A softer, longer-legged SLIP (25 kN/m, 0.4 rad, foot point 90 mm: a 0.49 m step every
    // 0.49 s, 122 steps/min). Measured: COM within 5.9 mm (RMS 2.3 mm), torso within
    // 0.011 rad, past 60 steps; 12 of 18 settings around it walk 20 steps (see
    // `control::walk`).
    let spec = GaitSpec { speed: 1.0, stiffness: 25_000.0, leg_angle: 0.4, foot_point: 0.09, ..GaitSpec::default() };
    let s = walk::run(&WalkOptions::walk(spec, 20).unwrap()).unwrap();
    assert_walked_twenty_steps_on_the_pads(&s);
}

#[test]
fn walks_twenty_steps_at_1_2_m_per_s_on_the_volumetric_pads_but_not_within_1_cm() {
    // The speed on a soft SLIP (20 kN/m, rest length 1.26 m, 0.5 rad, foot point
    // 110 mm, near the forefoot pad: a 0.62 m step every 0.51 s, 117 steps/min). Measured:
    // 20 steps and on past 60, COM within 26.4 mm (RMS 6.8 mm) — the issue asks for 1 cm:
    // the COM sags while a knee command exceeds its 240 N m limit (in 20 % of the control
    // steps, mostly the trailing knee in double stance), see `control::walk`. The 26.4 mm
    // is the second step's, after the start in motion; from the fifth step on each step is
    // within 9–16 mm.
    let spec = GaitSpec { speed: 1.2, rest_length: 1.26, stiffness: 20_000.0, leg_angle: 0.5, foot_point: 0.11, ..GaitSpec::default() };
    let s = walk::run(&WalkOptions::walk(spec, 20).unwrap()).unwrap();
    assert_walked_twenty_steps_within(&s, 0.03);
    let by_step = &s.max_com_tracking_error_by_step_m;
    assert_eq!(by_step.len(), s.steps_completed + 1);
    assert_eq!(by_step.iter().fold(0.0f64, |m, e| m.max(*e)), s.max_com_tracking_error_m);
    assert_eq!(by_step[1], s.max_com_tracking_error_m, "{by_step:?}");
    assert!(by_step[4..].iter().all(|&e| e > 0.005 && e < 0.02), "{by_step:?}");
    let g = s.slip_gait.unwrap();
    assert!((g.step_length_m / g.step_period_s - 1.2).abs() < 1e-6);
}

#[test]
fn from_standing_it_speeds_up_to_1_2_m_per_s_and_walks_within_1_cm_of_the_slip() {
    // The targets at its speed: `WalkOptions::fast_from_standing` stands, starts on
    // the default gait, changes to the 1.0 m/s gait over 5 steps and, after gait step 8, to
    // the 1.2 m/s gait (`GaitSpec::fast`) over 4, its double stances split like the SLIP
    // legs. Measured: 40 steps, COM within 8.5 mm (RMS 2.8 mm) from standing to the end, torso
    // within 0.015 rad, heel pads 19.9 mm and forefoot pads 9.3 mm; 1.200 m/s over touchdowns
    // 20–40. It falls after 212 steps, and neighbouring gaits and routes fall sooner (see
    // `control::walk`).
    let s = walk::run(&WalkOptions::default().fast_from_standing(40).unwrap()).unwrap();
    assert_walked_steps_within(&s, 40, 0.01);
    let speed = s.speed_between_touchdowns(20, 40).unwrap();
    assert!((speed - 1.2).abs() < 0.02, "{speed} m/s over touchdowns 20-40");
    let g = s.slip_gait.unwrap();
    assert!((g.step_length_m / g.step_period_s - 1.2).abs() < 1e-6, "{g:?}");
}

#[test]
fn a_change_planned_after_a_step_is_the_change_told_while_that_step_is_under_way() {
    // `fast_from_standing` plans its change to the 1.2 m/s gait after gait step 8; a walker
    // on the same options without it is told at its 8th touchdown (step 8 under way). The
    // two walk the same, sample for sample, to rounding (measured: HAT COM and torques
    // within 5.8e-9 m and N m of each other over 14 steps).
    let planned = WalkOptions::default().fast_from_standing(14).unwrap();
    let told = WalkOptions { planned_changes: Vec::new(), ..planned.clone() };
    let ((mut a, mut wa), (mut b, mut wb)) = (walk::Walker::new(&planned).unwrap(), walk::Walker::new(&told).unwrap());
    let (mut told_at, mut worst) = (None, 0.0f64);
    while a.summary().steps_completed < 14 {
        let (xa, xb) = (a.control(&mut wa).unwrap().unwrap(), b.control(&mut wb).unwrap().unwrap());
        assert_eq!((xa.t, xa.phase), (xb.t, xb.phase));
        let d = xa
            .com
            .iter()
            .zip(xb.com)
            .chain(xa.tau.iter().flatten().zip(xb.tau.into_iter().flatten()))
            .fold(0.0f64, |m, (p, q)| m.max((p - q).abs()));
        worst = worst.max(d);
        if b.summary().steps_completed == 8 && told_at.is_none() {
            b.change_gait(GaitSpec::fast(), 4).unwrap();
            told_at = Some(xb.t);
        }
        for (w, walker) in [(&mut wa, &mut a), (&mut wb, &mut b)] {
            w.advance().unwrap();
            walker.advanced();
        }
    }
    assert!(told_at.is_some());
    assert!(worst < 1e-6, "{worst}");
    assert_eq!(a.summary().slip_gait, b.summary().slip_gait);
    // Changes out of order are refused.
    let change = |after_step| walk::PlannedChange { after_step, to: GaitSpec::fast(), steps: 4 };
    let o = WalkOptions { planned_changes: vec![change(8), change(8)], ..planned };
    let e = walk::walk_gait(&o).unwrap_err().to_string();
    assert!(e.contains("after_step") && e.contains('8'), "{e}");
}

#[test]
fn walks_with_the_torso_leaned_forward() {
    // θ₀ = −0.1 rad (Eq. 5.49's set point): the torso is held there, the COM on the SLIP.
    // Measured over 20 steps: COM within 3.4 mm, torso within 0.01 rad of −0.1.
    let spec = GaitSpec { torso_lean: 0.1, ..GaitSpec::default() };
    let mut torso = Vec::new();
    let s = walk::run_with(&WalkOptions::walk(spec, 10).unwrap(), |_, x| torso.push(x.torso)).unwrap();
    assert!(!s.fell && s.stop_reason.is_none() && s.steps_completed == 10, "{:?}", s.stop_reason);
    assert!(s.max_com_tracking_error_m < 0.01, "COM error {} m", s.max_com_tracking_error_m);
    assert!(s.max_torso_error_rad < 0.05, "torso error {} rad", s.max_torso_error_rad);
    let mean = torso.iter().sum::<f64>() / torso.len() as f64;
    assert!((mean + 0.1).abs() < 0.01, "mean torso angle {mean} rad");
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

#[test]
fn rigid_contact_loads_read_from_the_solver_carry_the_weight() {
    // Rapier's own contact on the pad spheres: the loads the walker senses are read back
    // from the solver's impulses. Standing still, they must carry the body weight.
    let o = WalkOptions { rigid_contact: true, duration_s: 2.0, ..WalkOptions::default() };
    let s = walk::run(&o).unwrap();
    assert!(!s.fell && s.stop_reason.is_none(), "{:?}", s.stop_reason);
    let rel = (s.final_mean_vertical_force_n - s.body_weight_n).abs() / s.body_weight_n;
    assert!(rel < 0.01, "rigid pads carry {} N of {} N", s.final_mean_vertical_force_n, s.body_weight_n);
    // And the SLIP walk runs on them too (measured: 20 steps, COM within 3.1 mm).
    let s = walk::run(&WalkOptions { rigid_contact: true, ..WalkOptions::walk(GaitSpec::default(), 20).unwrap() }).unwrap();
    assert!(!s.fell && s.steps_completed == 20, "{:?}", s.stop_reason);
    assert!(s.max_com_tracking_error_m < 0.01, "COM error {} m", s.max_com_tracking_error_m);
}

#[test]
fn on_rigid_contact_the_controller_walks_twenty_steps_at_1_2_m_per_s() {
    // The speed. On Rapier's rigid contact 20 of 27 neighbouring settings at
    // 1.2 m/s walk 20 steps; on the volumetric pads this stiff SLIP does not (see
    // `control::walk`). Measured here: 21 touchdowns in 6.3 s, COM within 6.2 mm of the SLIP.
    let spec = GaitSpec { speed: 1.2, stiffness: 30_000.0, leg_angle: 0.3, foot_point: 0.095, ..GaitSpec::default() };
    let o = WalkOptions { rigid_contact: true, ..WalkOptions::walk(spec, 20).unwrap() };
    let s = walk::run(&o).unwrap();
    assert!(!s.fell && s.stop_reason.is_none(), "{:?}", s.stop_reason);
    assert!(s.steps_completed >= 20, "{} steps", s.steps_completed);
    assert_eq!(s.double_stance_phases, s.steps_completed + 1, "every step through a double stance");
    assert!(s.max_com_tracking_error_m < 0.01, "COM error {} m", s.max_com_tracking_error_m);
    let g = walk::walk_gait(&o).unwrap();
    assert!((g.length() / g.period() - 1.2).abs() < 1e-6);
}

#[test]
fn a_walk_from_standing_changes_to_1_0_m_per_s_and_walks_20_steps_within_1_cm() {
    // The 1.0 m/s gait of `control::walk` (25 kN/m, 0.4 rad, foot point 90 mm), begun from
    // standing on the default 0.6 m/s gait and changed over 9 steps, each on its own limit
    // cycle. Measured: 20 steps, COM within 6.4 mm, torso within 0.011 rad.
    let to = GaitSpec { speed: 1.0, stiffness: 25_000.0, leg_angle: 0.4, foot_point: 0.09, ..GaitSpec::default() };
    let change = walk::GaitChange { from: GaitSpec::default(), steps: 9 };
    let o = WalkOptions { gait_change: Some(change), ..WalkOptions::default() }.walking(to, 20).unwrap().starting_from_standing().unwrap();
    let s = walk::run(&o).unwrap();
    assert!(!s.fell && s.stop_reason.is_none(), "{:?}", s.stop_reason);
    assert!(
        s.steps_completed >= 20 && s.double_stance_phases > s.steps_completed,
        "{} steps, {} double stances",
        s.steps_completed,
        s.double_stance_phases
    );
    assert!(s.max_com_tracking_error_m < 0.01, "COM error {} m", s.max_com_tracking_error_m);
    assert!(s.max_torso_error_rad < 0.03, "torso error {} rad", s.max_torso_error_rad);
    let gait = s.slip_gait.unwrap();
    assert!((gait.step_length_m / gait.step_period_s - 1.0).abs() < 1e-6, "{gait:?}");
}

#[test]
fn a_walk_speeds_up_and_slows_down_when_told_to() {
    use gaitlab::control::phase::Phase;
    // In motion on the default 0.6 m/s gait; after touchdown 4, told to walk at 0.8 m/s
    // (0.35 rad) over 4 steps; after touchdown 12, back to 0.6 m/s over 5. Measured: COM
    // within 6.9 mm; 0.600, 0.803 and 0.604 m/s over touchdowns 1–4, 8–12 and 16–20.
    let fast = GaitSpec { speed: 0.8, leg_angle: 0.35, ..GaitSpec::default() };
    let o = WalkOptions::walk(GaitSpec::default(), 40).unwrap();
    let (mut walker, mut world) = walk::Walker::new(&o).unwrap();
    let (mut touchdowns, mut single) = (Vec::new(), false);
    while touchdowns.len() < 20 {
        let Some(x) = walker.control(&mut world).unwrap() else { break };
        let now = matches!(x.phase, Phase::Single { .. });
        if single && !now {
            touchdowns.push((x.t, x.com[0]));
            match touchdowns.len() {
                4 => walker.change_gait(fast, 4).unwrap(),
                12 => walker.change_gait(GaitSpec::default(), 5).unwrap(),
                _ => {}
            }
        }
        single = now;
        world.advance().unwrap();
        walker.advanced();
    }
    let s = walker.summary();
    assert!(!s.fell && s.stop_reason.is_none(), "{:?} after {} touchdowns", s.stop_reason, touchdowns.len());
    assert_eq!(touchdowns.len(), 20);
    assert!(s.max_com_tracking_error_m < 0.01, "COM error {} m", s.max_com_tracking_error_m);
    let speed = |a: usize, b: usize| (touchdowns[b - 1].1 - touchdowns[a - 1].1) / (touchdowns[b - 1].0 - touchdowns[a - 1].0);
    let (before, during, after) = (speed(1, 4), speed(8, 12), speed(16, 20));
    assert!((before - 0.6).abs() < 0.02 && (during - 0.8).abs() < 0.02 && (after - 0.6).abs() < 0.02, "{before} / {during} / {after} m/s");
}

#[test]
fn a_refused_change_of_gait_leaves_the_walk_as_it_was() {
    // Two walkers in step; one is told, after a second, to change over 0 steps, over too
    // many, and to a SLIP without a walking cycle (0.9 m/s, 27.5 kN/m, 0.375 rad). Each is
    // refused, and the two walk the same to the end.
    let o = WalkOptions::walk(GaitSpec::default(), 4).unwrap();
    let ((mut a, mut wa), (mut b, mut wb)) = (walk::Walker::new(&o).unwrap(), walk::Walker::new(&o).unwrap());
    let gap = GaitSpec { speed: 0.9, stiffness: 27_500.0, leg_angle: 0.375, ..GaitSpec::default() };
    let fast = GaitSpec { speed: 0.8, leg_angle: 0.35, ..GaitSpec::default() };
    let mut steps = 0;
    loop {
        if steps == 1000 {
            assert!(b.change_gait(fast, 0).is_err() && b.change_gait(fast, walk::MAX_CHANGE_STEPS + 1).is_err());
            let e = b.change_gait(gap, 1).unwrap_err().to_string();
            assert!(e.contains("change of gait after step") && e.contains("no limit cycle"), "{e}");
        }
        let (sa, sb) = (a.control(&mut wa).unwrap(), b.control(&mut wb).unwrap());
        assert_eq!(sa, sb, "control step {steps}");
        let Some(_) = sa else { break };
        wa.advance().unwrap();
        wb.advance().unwrap();
        a.advanced();
        b.advanced();
        steps += 1;
        if steps as f64 * o.dt >= o.duration_s {
            break;
        }
    }
    assert!(steps > 2000, "{steps} control steps");
    assert_eq!(a.summary().steps_completed, 4);
}
