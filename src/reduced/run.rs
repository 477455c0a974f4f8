//! The run function the command line calls: a limit-cycle gait of one model
//! for N steps, summarised with the JSON keys of the CLI, plus plain time
//! series for a logger.

use super::aslip::{self, AslipOffset, AslipParams};
use super::laslip::{self, LaslipParams, LegState};
use super::limit_cycle::{CycleTarget, LimitCycle, find_limit_cycle};
use super::slip::{self, SlipEvent, Stop};
use super::{GaitPhase, ReducedError, Reference};
use serde::{Deserialize, Serialize};

/// Which reduced model to run.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ModelKind {
    Slip,
    Aslip,
    Laslip,
}

impl std::str::FromStr for ModelKind {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        crate::range::parse_name(s)
    }
}

/// One logged instant. Points are `[x, y]` in metres; torques in N m.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GaitSample {
    pub t: f64,
    pub phase: GaitPhase,
    /// Model COM (the SLIP mass for the SLIP).
    pub com: [f64; 2],
    /// SLIP reference COM.
    pub com_ref: [f64; 2],
    pub torso: f64,
    pub hip: [f64; 2],
    /// Contact point of each leg in stance.
    pub contacts: [Option<[f64; 2]>; 2],
    /// Polyline of each leg: SLIP [COM, foot]; ASLIP [hip, foot];
    /// LASLIP [hip, knee, ankle, heel, toe]. Empty for a SLIP leg in swing.
    pub legs: [Vec<[f64; 2]>; 2],
    /// Ground reaction force of each leg.
    pub grf: [[f64; 2]; 2],
    /// `[hip, knee, ankle]` torque of each leg (knee and ankle zero for the ASLIP,
    /// all zero for the SLIP).
    pub torques: [[f64; 3]; 2],
    /// LASLIP leg states (S for the other models' swing legs, F for their stance legs).
    pub leg_states: [LegState; 2],
}

/// Summary of a run; serialises to exactly the CLI's JSON keys.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct GaitRun {
    pub steps_completed: usize,
    /// Norm of the stride return-map residual at the fixed point.
    pub limit_cycle_residual: f64,
    /// Largest relative change of the SLIP (reference) total energy over the run.
    pub energy_drift_rel: f64,
    /// Local maxima of leg 1's vertical GRF in its first complete stance.
    pub vertical_grf_humps: usize,
    /// Mean total vertical GRF over the first stride divided by m g.
    pub mean_vertical_grf_over_weight: f64,
    /// ASLIP and LASLIP: largest COM distance from the SLIP (null for the SLIP).
    pub max_com_error_m: Option<f64>,
    /// ASLIP and LASLIP: largest torso error from the set point (null for the SLIP).
    pub max_torso_error_rad: Option<f64>,
    pub step_length_m: f64,
    /// Stride period (two steps), s.
    pub period_s: f64,
    pub speed_mps: f64,
    /// Floquet multipliers `[re, im]` of the stride map on the energy level.
    pub floquet_multipliers: Vec<[f64; 2]>,
    #[serde(skip)]
    pub samples: Vec<GaitSample>,
    #[serde(skip)]
    pub limit_cycle: Option<LimitCycle>,
}

/// Options of [`run_gait_with`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RunOptions {
    pub speed: f64,
    /// Sampling interval of the time series (s).
    pub sample_dt: f64,
    pub laslip: LaslipParams,
}

impl Default for RunOptions {
    fn default() -> Self {
        Self { speed: 1.2, sample_dt: 0.002, laslip: LaslipParams::thesis() }
    }
}

/// Run `model` on the thesis limit cycle (1.2 m/s) for `steps` steps.
pub fn run_gait(model: ModelKind, steps: usize) -> Result<GaitRun, ReducedError> {
    run_gait_with(model, steps, &RunOptions::default())
}

fn simpson(f: &dyn Fn(f64) -> f64, a: f64, b: f64, n: usize) -> f64 {
    let h = (b - a) / n as f64;
    let mut s = f(a) + f(b);
    for i in 1..n {
        s += f(a + i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 };
    }
    s * h / 3.0
}

/// Run with explicit options.
pub fn run_gait_with(model: ModelKind, steps: usize, o: &RunOptions) -> Result<GaitRun, ReducedError> {
    // The open-loop limit cycles are unstable: the thesis SLIP falls after about 500 steps.
    crate::range::count("steps", steps, 1, 1000)?;
    crate::range::above("speed (m/s)", o.speed, 0.0, 10.0)?;
    if !(o.sample_dt.is_finite() && o.sample_dt > 0.0) {
        return Err(ReducedError::BadParameter { name: "sample_dt".into(), value: o.sample_dt });
    }
    let lp = o.laslip;
    let ap: AslipParams = lp.aslip;
    let sp = ap.slip;
    let lc = find_limit_cycle(&sp, CycleTarget::Speed(o.speed))?;
    let s0 = lc.initial_state();
    let stop = Stop::MidStances(steps);
    // One closure per model turns a time into (sample, SLIP reference vector).
    let slip_traj;
    let aslip_traj;
    let laslip_run;
    let (events, t_end): (Vec<(f64, SlipEvent)>, f64);
    let sample: Box<dyn Fn(f64) -> (GaitSample, [f64; 6])> = match model {
        ModelKind::Slip => {
            slip_traj = slip::simulate(&sp, &s0, stop)?;
            events = slip_traj.events.clone();
            t_end = slip_traj.t_end();
            let tr = &slip_traj;
            Box::new(move |t| {
                let mut y = [0.0; 6];
                let ph = tr.state_at(t, &mut y);
                let s = tr.sample(t);
                let legs = std::array::from_fn(|i| s.contacts[i].map_or(Vec::new(), |c| vec![s.com, c]));
                let st = std::array::from_fn(|i| if ph.contact[i] { LegState::F } else { LegState::S });
                (
                    GaitSample {
                        t,
                        phase: s.phase,
                        com: s.com,
                        com_ref: s.com,
                        torso: s.torso,
                        hip: s.com,
                        contacts: s.contacts,
                        legs,
                        grf: s.grf,
                        torques: [[0.0; 3]; 2],
                        leg_states: st,
                    },
                    y,
                )
            })
        }
        ModelKind::Aslip => {
            aslip_traj = aslip::simulate(&ap, &s0, AslipOffset::ZERO, stop)?;
            events = aslip_traj.hybrid.events.clone();
            t_end = aslip_traj.t_end();
            let tr = &aslip_traj;
            Box::new(move |t| {
                let (y, c, _) = tr.state(t);
                let s = tr.sample(t);
                let inst = tr.instant(t);
                let hip = aslip::leg_geometry(ap.hip_to_com, y[6], y[7], y[10], 0.0).hip;
                let legs = std::array::from_fn(|i| s.contacts[i].map_or(Vec::new(), |f| vec![hip, f]));
                let tau = inst.map_or([0.0; 2], |i| i.tau);
                let st = std::array::from_fn(|i| if c[i] { LegState::F } else { LegState::S });
                let r = [y[0], y[1], y[2], y[3], y[4], y[5]];
                (
                    GaitSample {
                        t,
                        phase: s.phase,
                        com: s.com,
                        com_ref: [y[0], y[1]],
                        torso: s.torso,
                        hip,
                        contacts: s.contacts,
                        legs,
                        grf: s.grf,
                        torques: [[tau[0], 0.0, 0.0], [tau[1], 0.0, 0.0]],
                        leg_states: st,
                    },
                    r,
                )
            })
        }
        ModelKind::Laslip => {
            laslip_run = laslip::simulate(&lp, &s0, AslipOffset::ZERO, stop)?;
            events = laslip_run.hybrid.events.clone();
            t_end = laslip_run.t_end();
            let tr = &laslip_run;
            Box::new(move |t| {
                let (y, m, _) = tr.state(t);
                let s = tr.sample(t);
                let inst = tr.instant(t);
                let hip = aslip::leg_geometry(ap.hip_to_com, y[6], y[7], y[10], 0.0).hip;
                let legs = std::array::from_fn(|i| {
                    inst.and_then(|n| n.postures[i]).map_or(Vec::new(), |p| vec![p.hip, p.knee, p.ankle, p.heel, p.toe])
                });
                let torques = std::array::from_fn(|i| inst.map_or([0.0; 3], |n| n.loads[i].torques));
                let r = [y[0], y[1], y[2], y[3], y[4], y[5]];
                (
                    GaitSample {
                        t,
                        phase: s.phase,
                        com: s.com,
                        com_ref: [y[0], y[1]],
                        torso: s.torso,
                        hip,
                        contacts: s.contacts,
                        legs,
                        grf: s.grf,
                        torques,
                        leg_states: [m[0].state, m[1].state],
                    },
                    r,
                )
            })
        }
    };
    let n = (t_end / o.sample_dt).ceil() as usize;
    let mut samples = Vec::with_capacity(n + 1);
    let (mut e_drift, mut com_err, mut th_err) = (0.0f64, 0.0f64, 0.0f64);
    let mut e0 = None;
    for k in 0..=n {
        let t = (k as f64 * o.sample_dt).min(t_end);
        let (g, r) = sample(t);
        let contact = [r_contact(&g, 0), r_contact(&g, 1)];
        let e = sp.energy(&r, contact);
        let e0v = *e0.get_or_insert(e);
        e_drift = e_drift.max(((e - e0v) / e0v).abs());
        com_err = com_err.max((g.com[0] - g.com_ref[0]).hypot(g.com[1] - g.com_ref[1]));
        th_err = th_err.max((g.torso - ap.theta0).abs());
        samples.push(g);
    }
    // GRF shape over leg 1's first full stance and the mean over the first stride.
    let td = events.iter().find(|(_, e)| *e == SlipEvent::Touchdown(1)).map(|e| e.0);
    let lo = td.and_then(|td| events.iter().find(|(t, e)| *e == SlipEvent::LiftOff(1) && *t > td).map(|e| e.0));
    let humps = match (td, lo) {
        (Some(a), Some(b)) => {
            let m = 2000;
            let f: Vec<f64> = (0..=m).map(|i| sample(a + (b - a) * i as f64 / m as f64).0.grf[1][1]).collect();
            (1..m).filter(|&i| f[i] > f[i - 1] && f[i] >= f[i + 1]).count()
        }
        _ => 0,
    };
    let stride_end = lc.stride_period.min(t_end);
    let mut knots = vec![0.0];
    knots.extend(events.iter().map(|e| e.0).filter(|t| *t < stride_end));
    knots.push(stride_end);
    let fy = |t: f64| {
        let g = sample(t).0;
        g.grf[0][1] + g.grf[1][1]
    };
    let impulse: f64 = knots.windows(2).map(|w| simpson(&fy, w[0], w[1], 400)).sum();
    let mean_fy = impulse / stride_end / (sp.mass * sp.gravity);
    let steps_completed = events.iter().filter(|(_, e)| matches!(e, SlipEvent::MidStance(_))).count();
    let is_slip = model == ModelKind::Slip;
    drop(sample);
    Ok(GaitRun {
        steps_completed,
        limit_cycle_residual: lc.residual,
        energy_drift_rel: e_drift,
        vertical_grf_humps: humps,
        mean_vertical_grf_over_weight: mean_fy,
        max_com_error_m: (!is_slip).then_some(com_err),
        max_torso_error_rad: (!is_slip).then_some(th_err),
        step_length_m: lc.step_length,
        period_s: lc.stride_period,
        speed_mps: lc.speed,
        floquet_multipliers: lc.floquet.clone(),
        samples,
        limit_cycle: Some(lc),
    })
}

fn r_contact(g: &GaitSample, i: usize) -> bool {
    match g.phase {
        GaitPhase::Flight => false,
        GaitPhase::SingleStance { stance } => stance == i,
        GaitPhase::DoubleStance { .. } => true,
    }
}
