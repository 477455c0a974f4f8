//! The bipedal ASLIP: a torso of mass m and inertia J on massless telescoping
//! legs with hip torques (Eqs. 5.8–5.19), closed loop so that its COM follows
//! the SLIP (single stance: Poulakakis & Grizzle's embedding, Eqs. 5.20–5.27;
//! double stance: the 4×4 system of Eqs. 5.28–5.32, solved numerically).
//!
//! Geometry (consistent with Eq. 5.10): the torso angle θ is the direction of
//! the hip→COM axis from +x (upright θ = π/2), the hip sits at
//! `COM − L (cos θ, sin θ)`. The leg angle α_A is measured from the torso so
//! that the hip→foot direction is `(sin(θ+α), −cos(θ+α))`; leg length l is
//! hip to foot. The ASLIP's feet are the SLIP reference's contact points (the
//! thesis sets the ASLIP swing angle so that both models' feet coincide).
//!
//! The ASLIP state `[x, y, vx, vy, θ, ω]` is integrated together with the SLIP
//! reference (the reference decides touchdown and lift-off).

use super::slip::{self, Augment, HybridTrajectory, SLIP_DIM, SlipParams, SlipState, Stop};
use super::{Anthropometry, GaitPhase, ReducedError, RefSample, Reference};
use nalgebra::{Matrix4, Vector4};
use serde::{Deserialize, Serialize};

/// Immutable ASLIP parameters (the SLIP reference included).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct AslipParams {
    pub slip: SlipParams,
    /// Torso inertia J about its COM (kg m²).
    pub inertia: f64,
    /// Hip to torso COM distance L (m).
    pub hip_to_com: f64,
    /// Torso set point θ0 (rad), Eq. 5.23.
    pub theta0: f64,
    /// K_θ of Eq. 5.23 (1/s²).
    pub k_theta: f64,
    /// D_θ of Eq. 5.23 (1/s).
    pub d_theta: f64,
    /// Extra COM feedback in double stance (overactuated there): target
    /// acceleration = SLIP acceleration + kp·(reference − COM) + kd·(velocity error).
    /// Zero error on the reference, so the embedding stays exact there.
    pub com_kp: f64,
    pub com_kd: f64,
}

impl AslipParams {
    /// Thesis Sec. 5.3 values: m = 54.2 kg, J = 3.6 kg m², k = 13 kN/m,
    /// L from [`Anthropometry`]; torso gains critically damped at 10 rad/s.
    pub fn thesis() -> Self {
        Self {
            slip: SlipParams::thesis(),
            inertia: 3.6,
            hip_to_com: Anthropometry::thesis().hip_to_com(),
            theta0: std::f64::consts::FRAC_PI_2,
            k_theta: 100.0,
            d_theta: 20.0,
            com_kp: 100.0,
            com_kd: 20.0,
        }
    }

    pub fn validate(&self) -> Result<(), ReducedError> {
        self.slip.validate()?;
        if self.slip.roll_radius != 0.0 {
            // The hip-to-COM leg geometry below is a point foot's.
            return Err(ReducedError::BadParameter {
                name: "slip.roll_radius (the ASLIP's legs have point feet)".into(),
                value: self.slip.roll_radius,
            });
        }
        let pos = |name: &str, v: f64| {
            if v.is_finite() && v > 0.0 { Ok(()) } else { Err(ReducedError::BadParameter { name: name.into(), value: v }) }
        };
        pos("inertia", self.inertia)?;
        pos("hip_to_com", self.hip_to_com)?;
        for (n, v) in [
            ("theta0", self.theta0),
            ("k_theta", self.k_theta),
            ("d_theta", self.d_theta),
            ("com_kp", self.com_kp),
            ("com_kd", self.com_kd),
        ] {
            if !v.is_finite() || (n != "theta0" && v < 0.0) {
                return Err(ReducedError::BadParameter { name: n.into(), value: v });
            }
        }
        Ok(())
    }

    /// Feedback term ν of Eq. 5.23.
    pub fn nu(&self, theta: f64, omega: f64) -> f64 {
        -self.k_theta * (theta - self.theta0) - self.d_theta * omega
    }
}

/// Geometry of one ASLIP leg.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AslipLeg {
    /// Leg angle relative to the torso α_A.
    pub alpha: f64,
    /// Hip to foot length l_A.
    pub l: f64,
    /// COM to foot length r_A (the embedded SLIP leg).
    pub r: f64,
    pub hip: [f64; 2],
}

/// Leg geometry for torso state `(x, y, θ)` and foot `(cx, 0)`.
pub fn leg_geometry(l_hip: f64, x: f64, y: f64, theta: f64, cx: f64) -> AslipLeg {
    let hip = [x - l_hip * theta.cos(), y - l_hip * theta.sin()];
    let d = [cx - hip[0], -hip[1]];
    let beta = d[1].atan2(d[0]);
    AslipLeg { alpha: beta - theta + std::f64::consts::FRAC_PI_2, l: d[0].hypot(d[1]), r: (cx - x).hypot(y), hip }
}

/// Net hip force of legs with actuator forces p and hip torques τ, Eqs. 5.15–5.16.
pub fn hip_force(theta: f64, legs: &[(AslipLeg, f64, f64)]) -> [f64; 2] {
    let mut f = [0.0; 2];
    for (g, p, tau) in legs {
        let a = theta + g.alpha;
        f[0] += -p * a.sin() + tau / g.l * a.cos();
        f[1] += p * a.cos() + tau / g.l * a.sin();
    }
    f
}

/// Accelerations of the torso, Eqs. 5.8–5.10 with 5.15–5.16.
pub fn accelerations(ap: &AslipParams, theta: f64, legs: &[(AslipLeg, f64, f64)]) -> [f64; 3] {
    let f = hip_force(theta, legs);
    let m = ap.slip.mass;
    let tau: f64 = legs.iter().map(|l| l.2).sum();
    [f[0] / m, f[1] / m - ap.slip.gravity, (ap.hip_to_com * (f[0] * theta.sin() - f[1] * theta.cos()) + tau) / ap.inertia]
}

/// Single-stance controls: hip torque of Eq. 5.22 and leg force of Eq. 5.24.
/// Returns `(p_A, τ_A)`.
pub fn single_stance_controls(ap: &AslipParams, leg: &AslipLeg, nu: f64) -> (f64, f64) {
    let s = &ap.slip;
    let ps = -s.stiffness * (leg.r - s.rest_length);
    let den = leg.l - ap.hip_to_com * leg.alpha.sin();
    let pa = den / leg.r * ps;
    let tau = leg.l * (nu * ap.inertia + ap.hip_to_com * pa * leg.alpha.cos()) / den;
    (pa, tau)
}

/// Closed-loop single-stance COM accelerations as printed in Eqs. 5.25–5.26.
pub fn single_stance_closed_loop(ap: &AslipParams, theta: f64, leg: &AslipLeg, nu: f64) -> [f64; 2] {
    let s = &ap.slip;
    let (l, lc, a, m, j) = (leg.l, ap.hip_to_com, leg.alpha, s.mass, ap.inertia);
    let ps = -s.stiffness * (leg.r - s.rest_length);
    let den = m * (lc * a.sin() - l);
    let k = l - lc * a.sin();
    let xdd = (k * (l * (theta + a).sin() - lc * theta.cos()) * ps / leg.r - (theta + a).cos() * nu * j) / den;
    let ydd = (k * (-l * (theta + a).cos() - lc * theta.sin()) * ps / leg.r) / den + (m * s.gravity * k - nu * j * (theta + a).sin()) / den;
    [xdd, ydd]
}

/// Solution of the double-stance system (Eqs. 5.28–5.32).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DoubleStanceControls {
    pub p: [f64; 2],
    pub tau: [f64; 2],
}

/// Solve the 4×4 linear system of Eqs. 5.28–5.32 for `(p1, p2, τ1, τ2)`.
///
/// `acc` is the target COM acceleration, `nu` the torso term, `load` the
/// vertical load of each SLIP leg used by the sharing rule 5.32
/// (`τ1 / load1 = τ2 / load2`, written `τ1 load2 − τ2 load1 = 0` so that it is
/// linear and defined when one load is zero).
pub fn double_stance_controls(
    ap: &AslipParams,
    theta: f64,
    legs: [&AslipLeg; 2],
    acc: [f64; 2],
    nu: f64,
    load: [f64; 2],
) -> Option<DoubleStanceControls> {
    let lc = ap.hip_to_com;
    let mut a = Matrix4::zeros();
    for i in 0..2 {
        let g = legs[i];
        let s = theta + g.alpha;
        a[(0, i)] = -s.sin();
        a[(0, 2 + i)] = s.cos() / g.l;
        a[(1, i)] = s.cos();
        a[(1, 2 + i)] = s.sin() / g.l;
        a[(2, i)] = -lc * g.alpha.cos();
        a[(2, 2 + i)] = (g.l - lc * g.alpha.sin()) / g.l;
    }
    a[(3, 2)] = load[1];
    a[(3, 3)] = -load[0];
    let m = ap.slip.mass;
    let b = Vector4::new(m * acc[0], m * (acc[1] + ap.slip.gravity), ap.inertia * nu, 0.0);
    let u = a.lu().solve(&b)?;
    if u.iter().any(|v| !v.is_finite()) {
        return None;
    }
    Some(DoubleStanceControls { p: [u[0], u[1]], tau: [u[2], u[3]] })
}

/// Everything the closed loop computes at one instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AslipInstant {
    pub legs: [Option<AslipLeg>; 2],
    pub p: [f64; 2],
    pub tau: [f64; 2],
    pub nu: f64,
    /// `[ẍ, ÿ, θ̈]`.
    pub acc: [f64; 3],
    /// Force each leg applies to the hip (= its ground reaction force).
    pub leg_force: [[f64; 2]; 2],
}

/// Closed-loop ASLIP at one instant. `r` is the SLIP reference state vector
/// (6 entries), `a` the ASLIP state `[x, y, vx, vy, θ, ω]`.
pub fn closed_loop(ap: &AslipParams, contact: [bool; 2], r: &[f64], a: &[f64]) -> Option<AslipInstant> {
    let (x, y, th, om) = (a[0], a[1], a[4], a[5]);
    let nu = ap.nu(th, om);
    let mut legs = [None; 2];
    for i in 0..2 {
        if contact[i] {
            legs[i] = Some(leg_geometry(ap.hip_to_com, x, y, th, r[4 + i]));
        }
    }
    let (p, tau) = match (legs[0], legs[1]) {
        (Some(g), None) => {
            let (pa, t) = single_stance_controls(ap, &g, nu);
            ([pa, 0.0], [t, 0.0])
        }
        (None, Some(g)) => {
            let (pa, t) = single_stance_controls(ap, &g, nu);
            ([0.0, pa], [0.0, t])
        }
        (Some(g0), Some(g1)) => {
            // SLIP acceleration at the ASLIP's own COM with the same feet (Eqs. 5.28–5.29).
            let own = [x, y, a[2], a[3], r[4], r[5]];
            let acc_s = ap.slip.acceleration(&own, contact);
            let acc = [
                acc_s[0] + ap.com_kp * (r[0] - x) + ap.com_kd * (r[2] - a[2]),
                acc_s[1] + ap.com_kp * (r[1] - y) + ap.com_kd * (r[3] - a[3]),
            ];
            let load = [ap.slip.leg_force(x, y, r[4])[1].max(0.0), ap.slip.leg_force(x, y, r[5])[1].max(0.0)];
            let c = double_stance_controls(ap, th, [&g0, &g1], acc, nu, load)?;
            (c.p, c.tau)
        }
        (None, None) => ([0.0; 2], [0.0; 2]),
    };
    let active: Vec<(AslipLeg, f64, f64)> = (0..2).filter_map(|i| legs[i].map(|g| (g, p[i], tau[i]))).collect();
    let acc = accelerations(ap, th, &active);
    let mut leg_force = [[0.0; 2]; 2];
    for i in 0..2 {
        if let Some(g) = legs[i] {
            leg_force[i] = hip_force(th, &[(g, p[i], tau[i])]);
        }
    }
    Some(AslipInstant { legs, p, tau, nu, acc, leg_force })
}

struct AslipAug<'a> {
    ap: &'a AslipParams,
}

impl Augment for AslipAug<'_> {
    type Mode = ();
    fn dim(&self) -> usize {
        6
    }
    fn rhs(&self, _: &(), contact: [bool; 2], _t: f64, y: &[f64], dy: &mut [f64]) {
        let (r, a) = y.split_at(SLIP_DIM);
        let acc = closed_loop(self.ap, contact, r, a).map_or([f64::NAN; 3], |c| c.acc);
        dy[SLIP_DIM] = a[2];
        dy[SLIP_DIM + 1] = a[3];
        dy[SLIP_DIM + 2] = acc[0];
        dy[SLIP_DIM + 3] = acc[1];
        dy[SLIP_DIM + 4] = a[5];
        dy[SLIP_DIM + 5] = acc[2];
    }
}

/// Initial ASLIP state: torso angle, rate and COM offset from the SLIP state.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct AslipOffset {
    pub com: [f64; 2],
    pub com_vel: [f64; 2],
    pub theta: f64,
    pub omega: f64,
}

impl AslipOffset {
    pub const ZERO: Self = Self { com: [0.0; 2], com_vel: [0.0; 2], theta: 0.0, omega: 0.0 };
}

/// A closed-loop ASLIP trajectory riding on its SLIP reference.
#[derive(Clone, Debug)]
pub struct AslipTrajectory {
    pub params: AslipParams,
    pub hybrid: HybridTrajectory<()>,
}

/// Simulate the closed-loop ASLIP from the SLIP state `s0`, starting the ASLIP
/// at `s0` plus `offset` (torso at θ0 plus the offset).
pub fn simulate(ap: &AslipParams, s0: &SlipState, offset: AslipOffset, stop: Stop) -> Result<AslipTrajectory, ReducedError> {
    ap.validate()?;
    let extra = [
        s0.x + offset.com[0],
        s0.y + offset.com[1],
        s0.vx + offset.com_vel[0],
        s0.vy + offset.com_vel[1],
        ap.theta0 + offset.theta,
        offset.omega,
    ];
    let hybrid = slip::simulate_augmented(&ap.slip, s0, &AslipAug { ap }, (), &extra, stop)?;
    Ok(AslipTrajectory { params: *ap, hybrid })
}

impl AslipTrajectory {
    /// The full state vector (SLIP reference then ASLIP) and phase at t.
    pub fn state(&self, t: f64) -> ([f64; 12], [bool; 2], GaitPhase) {
        let mut y = [0.0; 12];
        let p = self.hybrid.state_at(t, &mut y);
        (y, p.contact, p.phase())
    }
    /// The closed-loop quantities (controls, leg forces) at t.
    pub fn instant(&self, t: f64) -> Option<AslipInstant> {
        let (y, c, _) = self.state(t);
        closed_loop(&self.params, c, &y[..6], &y[6..])
    }
    /// The SLIP reference at t.
    pub fn reference(&self, t: f64) -> RefSample {
        let (y, c, ph) = self.state(t);
        slip::slip_sample(&self.params.slip, t, &y[..6], c, ph)
    }
    /// Largest COM distance from the reference and torso error from θ0 over
    /// `n` uniform samples.
    pub fn max_errors(&self, n: usize) -> (f64, f64) {
        let (t0, t1) = (self.hybrid.t_start(), self.hybrid.t_end());
        let (mut ec, mut et) = (0.0f64, 0.0f64);
        for i in 0..=n {
            let (y, _, _) = self.state(t0 + (t1 - t0) * i as f64 / n as f64);
            ec = ec.max((y[6] - y[0]).hypot(y[7] - y[1]));
            et = et.max((y[10] - self.params.theta0).abs());
        }
        (ec, et)
    }
}

impl Reference for AslipTrajectory {
    fn t_start(&self) -> f64 {
        self.hybrid.t_start()
    }
    fn t_end(&self) -> f64 {
        self.hybrid.t_end()
    }
    fn sample(&self, t: f64) -> RefSample {
        let (y, c, phase) = self.state(t);
        let inst = closed_loop(&self.params, c, &y[..6], &y[6..]);
        let acc = inst.map_or([f64::NAN; 3], |i| i.acc);
        let mut contacts = [None; 2];
        for i in 0..2 {
            if c[i] {
                contacts[i] = Some([y[4 + i], 0.0]);
            }
        }
        RefSample {
            t,
            com: [y[6], y[7]],
            com_vel: [y[8], y[9]],
            com_acc: [acc[0], acc[1]],
            torso: y[10],
            torso_rate: y[11],
            torso_acc: acc[2],
            contacts,
            grf: inst.map_or([[f64::NAN; 2]; 2], |i| i.leg_force),
            phase,
        }
    }
}
