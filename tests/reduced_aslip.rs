//! Bipedal ASLIP (Eqs. 5.8–5.32): embedding of the SLIP in single and double
//! stance, torso regulation, convergence from off the reference.

use gaitlab::reduced::aslip::{self, AslipOffset, closed_loop, leg_geometry, single_stance_closed_loop, single_stance_controls};
use gaitlab::reduced::*;

fn setup() -> (AslipParams, LimitCycle) {
    let ap = AslipParams::thesis();
    let lc = find_limit_cycle(&ap.slip, CycleTarget::Speed(1.2)).unwrap();
    (ap, lc)
}

#[test]
fn aslip_on_the_reference_reproduces_the_slip() {
    let (ap, lc) = setup();
    let tr = aslip::simulate(&ap, &lc.initial_state(), AslipOffset::ZERO, Stop::MidStances(8)).unwrap();
    // The SLIP simulated on its own (not the copy inside the ASLIP run).
    let slip = simulate(&ap.slip, &lc.initial_state(), Stop::MidStances(8)).unwrap();
    assert!((slip.t_end() - tr.t_end()).abs() < 1e-9);
    let mut worst_com: f64 = 0.0;
    let mut worst_theta: f64 = 0.0;
    for i in 0..=4000 {
        let t = tr.t_end() * i as f64 / 4000.0;
        let a = tr.sample(t);
        let s = slip.sample(t);
        worst_com = worst_com.max((a.com[0] - s.com[0]).hypot(a.com[1] - s.com[1]));
        worst_theta = worst_theta.max((a.torso - ap.theta0).abs());
    }
    assert!(worst_com < 1e-9, "COM error {worst_com:e}");
    assert!(worst_theta < 1e-12, "torso error {worst_theta:e}");
}

#[test]
fn embedding_forces_equal_slip_forces_in_both_phases() {
    // Independent check by vectors: the hip force of each leg is
    // p·(foot→hip unit) + (τ/l)·(that unit rotated by −90°); the net force on the
    // torso must equal the SLIP spring forces and the net moment about the COM
    // must be J ν.
    let (ap, lc) = setup();
    let tr = aslip::simulate(&ap, &lc.initial_state(), AslipOffset { theta: 0.05, omega: -0.3, ..AslipOffset::ZERO }, Stop::MidStances(2))
        .unwrap();
    let mut checked = [0, 0];
    for i in 1..200 {
        let t = tr.t_end() * i as f64 / 200.0;
        let (y, c, _) = tr.state(t);
        let inst = closed_loop(&ap, c, &y[..6], &y[6..]).unwrap();
        let (x, yy, th) = (y[6], y[7], y[10]);
        let mut f = [0.0; 2];
        let mut moment = 0.0;
        for k in 0..2 {
            if !c[k] {
                continue;
            }
            let hip = [x - ap.hip_to_com * th.cos(), yy - ap.hip_to_com * th.sin()];
            let d = [hip[0] - y[4 + k], hip[1]];
            let l = d[0].hypot(d[1]);
            let u = [d[0] / l, d[1] / l];
            let e = [u[1], -u[0]];
            let fk = [inst.p[k] * u[0] + inst.tau[k] / l * e[0], inst.p[k] * u[1] + inst.tau[k] / l * e[1]];
            f[0] += fk[0];
            f[1] += fk[1];
            moment += (hip[0] - x) * fk[1] - (hip[1] - yy) * fk[0] + inst.tau[k];
        }
        let nu = ap.nu(th, y[11]);
        assert!((moment - ap.inertia * nu).abs() < 1e-8 * (1.0 + f[1].abs()), "moment {moment} vs {}", ap.inertia * nu);
        let own = [x, yy, y[8], y[9], y[4], y[5]];
        let a_s = ap.slip.acceleration(&own, c);
        let n = c.iter().filter(|b| **b).count();
        if n == 1 {
            // Single stance, ν ≠ 0: the printed closed loop (5.25–5.26) must agree.
            let k = if c[0] { 0 } else { 1 };
            let g = leg_geometry(ap.hip_to_com, x, yy, th, y[4 + k]);
            let cf = single_stance_closed_loop(&ap, th, &g, nu);
            assert!((cf[0] - f[0] / ap.slip.mass).abs() < 1e-8 && (cf[1] - (f[1] / ap.slip.mass - ap.slip.gravity)).abs() < 1e-8);
            // With ν = 0 the forces reduce to the SLIP spring (Eq. 5.24 embedding).
            let (pa, tau) = single_stance_controls(&ap, &g, 0.0);
            let a0 = aslip::accelerations(&ap, th, &[(g, pa, tau)]);
            let cf0 = [a0[0], a0[1]];
            assert!(a0[2].abs() < 1e-9, "torso acceleration {} with nu = 0", a0[2]);
            assert!((cf0[0] - a_s[0]).abs() < 1e-8 && (cf0[1] - a_s[1]).abs() < 1e-8, "{cf0:?} vs {a_s:?}");
            checked[0] += 1;
        } else if n == 2 {
            // Double stance: COM target = SLIP acceleration + PD on the reference error.
            let tx = a_s[0] + ap.com_kp * (y[0] - x) + ap.com_kd * (y[2] - y[8]);
            let ty = a_s[1] + ap.com_kp * (y[1] - yy) + ap.com_kd * (y[3] - y[9]);
            assert!((f[0] / ap.slip.mass - tx).abs() < 1e-8 && (f[1] / ap.slip.mass - ap.slip.gravity - ty).abs() < 1e-8);
            // Torque sharing (5.32) in proportion to the SLIP legs' vertical loads.
            let w0 = ap.slip.leg_force(x, yy, y[4])[1].max(0.0);
            let w1 = ap.slip.leg_force(x, yy, y[5])[1].max(0.0);
            assert!((inst.tau[0] * w1 - inst.tau[1] * w0).abs() < 1e-9 * (1.0 + (inst.tau[0] * w1).abs() + (inst.tau[1] * w0).abs()));
            checked[1] += 1;
        }
    }
    assert!(checked[0] > 20 && checked[1] > 5, "{checked:?}");
}

#[test]
fn torso_follows_the_critically_damped_closed_form() {
    // θ̈ = ν = −K(θ−θ0) − Dθ̇ with K = 100, D = 20: θ − θ0 = δ e^{−10t}(1 + 10t).
    let (ap, lc) = setup();
    assert_eq!((ap.k_theta, ap.d_theta), (100.0, 20.0));
    let delta = 0.1;
    let tr = aslip::simulate(&ap, &lc.initial_state(), AslipOffset { theta: delta, ..AslipOffset::ZERO }, Stop::MidStances(3)).unwrap();
    for i in 0..=300 {
        let t = tr.t_end() * i as f64 / 300.0;
        let exact = delta * (-10.0 * t).exp() * (1.0 + 10.0 * t);
        let s = tr.sample(t);
        assert!((s.torso - ap.theta0 - exact).abs() < 1e-8, "t {t}: {} vs {exact}", s.torso - ap.theta0);
    }
}

#[test]
fn aslip_started_off_the_reference_converges() {
    let (ap, lc) = setup();
    let off = AslipOffset { com: [0.01, 0.01], theta: 0.1, ..AslipOffset::ZERO };
    let tr = aslip::simulate(&ap, &lc.initial_state(), off, Stop::MidStances(30)).unwrap();
    let mids = tr.hybrid.events.iter().filter(|(_, e)| matches!(e, SlipEvent::MidStance(_))).map(|(t, _)| *t).collect::<Vec<_>>();
    let step_err = |a: f64, b: f64| {
        (0..=200)
            .map(|k| {
                let (y, _, _) = tr.state(a + (b - a) * k as f64 / 200.0);
                (y[6] - y[0]).hypot(y[7] - y[1])
            })
            .fold(0.0, f64::max)
    };
    let first = step_err(0.0, mids[0]);
    let last = step_err(mids[mids.len() - 2], mids[mids.len() - 1]);
    assert!(last < first / 100.0, "first step {first:e}, last step {last:e}");
    let (y, _, _) = tr.state(tr.t_end());
    assert!((y[10] - ap.theta0).abs() < 1e-12);
}

#[test]
fn bad_aslip_parameters_are_rejected() {
    let mut ap = AslipParams::thesis();
    ap.inertia = 0.0;
    let lc = find_limit_cycle(&ap.slip, CycleTarget::Speed(1.2)).unwrap();
    let e = aslip::simulate(&ap, &lc.initial_state(), AslipOffset::ZERO, Stop::MidStances(1)).unwrap_err();
    assert!(e.to_string().contains("inertia"), "{e}");
}
