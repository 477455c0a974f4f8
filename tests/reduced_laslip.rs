//! LASLIP (Eqs. 5.33–5.43): SLIP emulation on the reference, statics of the
//! torque mappings for the five postures of Fig. 5.5, torso regulation.

use gaitlab::reduced::aslip::AslipOffset;
use gaitlab::reduced::laslip::{self, LegMode, LegState, closed_loop};
use gaitlab::reduced::*;

fn setup() -> (LaslipParams, LimitCycle) {
    let lp = LaslipParams::thesis();
    let lc = find_limit_cycle(&lp.aslip.slip, CycleTarget::Speed(1.2)).unwrap();
    (lp, lc)
}

fn cross(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

#[test]
fn laslip_on_the_reference_reproduces_the_slip() {
    let (lp, lc) = setup();
    let run = laslip::simulate(&lp, &lc.initial_state(), AslipOffset::ZERO, Stop::MidStances(6)).unwrap();
    let slip = simulate(&lp.aslip.slip, &lc.initial_state(), Stop::MidStances(6)).unwrap();
    let (mut ec, mut et) = (0.0f64, 0.0f64);
    for i in 0..=3000 {
        let t = run.t_end() * i as f64 / 3000.0;
        let a = run.sample(t);
        let s = slip.sample(t);
        ec = ec.max((a.com[0] - s.com[0]).hypot(a.com[1] - s.com[1]));
        et = et.max((a.torso - lp.aslip.theta0).abs());
    }
    assert!(ec < 1e-9 && et < 1e-12, "COM {ec:e}, torso {et:e}");
    let seen = run.postures_visited();
    assert!(seen.contains(&(LegState::F, LegState::S)) && seen.contains(&(LegState::F, LegState::Uh)), "{seen:?}");
}

#[test]
fn laslip_torso_follows_the_critically_damped_closed_form() {
    let (lp, lc) = setup();
    let delta = 0.05;
    let run = laslip::simulate(&lp, &lc.initial_state(), AslipOffset { theta: delta, ..AslipOffset::ZERO }, Stop::MidStances(2)).unwrap();
    let mut com_err: f64 = 0.0;
    for i in 0..=200 {
        let t = run.t_end() * i as f64 / 200.0;
        let s = run.sample(t);
        let exact = delta * (-10.0 * t).exp() * (1.0 + 10.0 * t);
        assert!((s.torso - lp.aslip.theta0 - exact).abs() < 1e-8, "t {t}");
        let (y, _, _) = run.state(t);
        com_err = com_err.max((y[6] - y[0]).hypot(y[7] - y[1]));
    }
    // The torso transient does move the COM off the SLIP (the hip torque pushes it).
    assert!(com_err > 1e-6, "{com_err}");
}

/// Check the statics of one mapping by ground-side formulas, independent of
/// the hip-side ones the solver uses: every joint torque equals the moment of
/// that leg's ground force about the joint, applied at its pivot or centre of
/// pressure, and the moment of all ground forces about the COM is J ν.
fn check_posture(lp: &LaslipParams, modes: [LegMode; 2], r: &[f64], a: &[f64], track_y: bool) -> laslip::LaslipInstant {
    let inst = closed_loop(lp, &modes, r, a).unwrap_or_else(|| panic!("posture {modes:?} infeasible"));
    let s = &lp.aslip.slip;
    let com = [a[0], a[1]];
    let contact = [modes[0].state != LegState::S, modes[1].state != LegState::S];
    let acc_s = s.acceleration(&[a[0], a[1], a[2], a[3], r[4], r[5]], contact);
    let (mut f, mut moment) = ([0.0; 2], 0.0);
    for i in 0..2 {
        if !contact[i] {
            continue;
        }
        let load = inst.loads[i];
        let p = inst.postures[i].unwrap();
        let q = [load.cop.unwrap(), 0.0];
        let fi = load.force;
        let scale = 1.0 + fi[0].abs() + fi[1].abs();
        let [th, tk, ta] = load.torques;
        assert!((th - cross([q[0] - p.hip[0], q[1] - p.hip[1]], fi)).abs() < 1e-9 * scale, "hip {modes:?}");
        assert!((tk - cross([q[0] - p.knee[0], q[1] - p.knee[1]], fi)).abs() < 1e-9 * scale, "knee {modes:?}");
        assert!((ta - cross([q[0] - p.ankle[0], q[1] - p.ankle[1]], fi)).abs() < 1e-9 * scale, "ankle {modes:?}");
        f[0] += fi[0];
        f[1] += fi[1];
        moment += cross([q[0] - com[0], q[1] - com[1]], fi);
    }
    let m = s.mass;
    let pd = |k: usize| lp.aslip.com_kp * (r[k] - a[k]) + lp.aslip.com_kd * (r[k + 2] - a[k + 2]);
    let n_unknown: usize = modes
        .iter()
        .map(|m| match m.state {
            LegState::S => 0,
            LegState::F => 3,
            _ => 2,
        })
        .sum();
    let (px, py) = if n_unknown >= 4 { (pd(0), pd(1)) } else { (0.0, 0.0) };
    assert!((f[0] - m * (acc_s[0] + px)).abs() < 1e-8, "Fx {modes:?}");
    if track_y {
        assert!((f[1] - m * (acc_s[1] + s.gravity + py)).abs() < 1e-8, "Fy {modes:?}");
    }
    let nu = lp.aslip.nu(a[4], a[5]);
    assert!((moment - lp.aslip.inertia * nu).abs() < 1e-8, "moment {moment} vs {} for {modes:?}", lp.aslip.inertia * nu);
    assert!((inst.acc[2] - nu).abs() < 1e-9);
    inst
}

#[test]
fn torque_mappings_of_the_five_postures_satisfy_statics_and_emulation() {
    let (lp, lc) = setup();
    let g = lp.geometry;
    let slip = simulate(&lp.aslip.slip, &lc.initial_state(), Stop::MidStances(2)).unwrap();
    // A double-stance instant (leg 0 trailing, leg 1 leading) and a single-stance one.
    let td = slip.event_times(SlipEvent::Touchdown(1))[0];
    let lo = slip.event_times(SlipEvent::LiftOff(0))[0];
    let mut r_ds = [0.0; 6];
    slip.state_at(0.5 * (td + lo), &mut r_ds);
    let mut r_ss = [0.0; 6];
    slip.state_at(0.6 * lo + 0.4 * slip.event_times(SlipEvent::MidStance(1))[0], &mut r_ss);
    // Torso perturbed so ν ≠ 0 and the COM slightly off the reference.
    let torso = |r: &[f64; 6]| [r[0] + 0.002, r[1] - 0.001, r[2], r[3] + 0.01, lp.aslip.theta0 + 0.02, -0.1];
    let flat = |heel: f64| LegMode { state: LegState::F, knee_lock: g.knee_swing, heel_ground: heel };
    let heel = |heel: f64| LegMode { state: LegState::Uh, knee_lock: g.knee_swing, heel_ground: heel };
    // Toe at the SLIP contact, knee locked near straight.
    let toe = |c: f64| LegMode { state: LegState::Ut, knee_lock: g.knee_min, heel_ground: c - g.heel_x - g.toe_x };
    let swing = LegMode { state: LegState::S, knee_lock: g.knee_swing, heel_ground: 0.0 };
    let a_ds = torso(&r_ds);
    let a_ss = torso(&r_ss);
    // UtUh, UtF, FUh in double stance.
    let utuh = check_posture(&lp, [toe(r_ds[4]), heel(r_ds[5])], &r_ds, &a_ds, true);
    let w0 = lp.aslip.slip.leg_force(a_ds[0], a_ds[1], r_ds[4])[1];
    let w1 = lp.aslip.slip.leg_force(a_ds[0], a_ds[1], r_ds[5])[1];
    let sh = |i: &laslip::LaslipInstant| (i.loads[0].torques[0] * w1 - i.loads[1].torques[0] * w0).abs();
    assert!(sh(&utuh) < 1e-8 * (1.0 + w0 + w1), "sharing (5.43)");
    // A flat leading foot must be within reach: place it 15 cm behind the SLIP contact.
    let utf = check_posture(&lp, [toe(r_ds[4]), flat(r_ds[5] - 0.15)], &r_ds, &a_ds, true);
    assert!(sh(&utf) < 1e-8 * (1.0 + w0 + w1));
    let fuh = check_posture(&lp, [flat(r_ds[4]), heel(r_ds[5])], &r_ds, &a_ds, true);
    assert!(sh(&fuh) < 1e-8 * (1.0 + w0 + w1));
    // Two-stage mapping: the flat leg's ankle torque is the one it would need
    // carrying the whole target wrench alone: F = m(a + g) and
    // τ_h = J ν − (h − COM) × F, so τ_ankle = τ_h + (h − ankle) × F.
    {
        let s = &lp.aslip.slip;
        let (m, a) = (s.mass, &a_ds);
        let acc_s = s.acceleration(&[a[0], a[1], a[2], a[3], r_ds[4], r_ds[5]], [true, true]);
        let pd = |k: usize| lp.aslip.com_kp * (r_ds[k] - a[k]) + lp.aslip.com_kd * (r_ds[k + 2] - a[k + 2]);
        let f = [m * (acc_s[0] + pd(0)), m * (acc_s[1] + s.gravity + pd(1))];
        let p = fuh.postures[0].unwrap();
        let tau_h = lp.aslip.inertia * lp.aslip.nu(a[4], a[5]) - cross([p.hip[0] - a[0], p.hip[1] - a[1]], f);
        let tau_a = tau_h + cross([p.hip[0] - p.ankle[0], p.hip[1] - p.ankle[1]], f);
        assert!((fuh.loads[0].torques[2] - tau_a).abs() < 1e-8 * (1.0 + tau_a.abs()), "{} vs {tau_a}", fuh.loads[0].torques[2]);
    }
    // FS and UtS in single stance on leg 1 (leg 0 swinging).
    check_posture(&lp, [swing, flat(r_ss[5])], &r_ss, &a_ss, true);
    let uts = check_posture(&lp, [swing, toe(r_ss[5])], &r_ss, &a_ss, false);
    // Underactuated: the ankle torque is the only one that moves the toe pivot moment.
    assert!(uts.loads[1].torques.iter().all(|v| v.is_finite()));
}

#[test]
fn bad_laslip_geometry_is_rejected() {
    let (mut lp, lc) = setup();
    lp.geometry.thigh = -0.48;
    let e = laslip::simulate(&lp, &lc.initial_state(), AslipOffset::ZERO, Stop::MidStances(1)).unwrap_err();
    assert!(e.to_string().contains("thigh"), "{e}");
}
