//! The articulated-leg bipedal ASLIP (LASLIP, Sec. 5.4): the ASLIP torso on
//! massless legs with thigh, shank and foot, knee locking, leg states
//! S / Ut / F / Uh and the posture-dependent torque mappings (Eqs. 5.33–5.43).
//!
//! Statics of a massless leg (derived here, the thesis leaves Eqs. 5.37–5.38 in
//! functional form): with F the force the leg applies to the hip (equal to its
//! ground reaction force) and τ_h the hip torque on the torso, the joint
//! torques are `τ_knee = τ_h + (h − k) × F` and `τ_ankle = τ_h + (h − a) × F`
//! (2-D cross product, h, k, a hip, knee and ankle positions). A foot rotating
//! about a point P (states Uh, Ut) transmits no moment there, so
//! `τ_h = −(h − P) × F`: the leg can produce any F but its hip torque follows.
//! A flat foot (state F) can produce any F and τ_h, the knee being free; its
//! centre of pressure is `h_x + (τ_h − h_y F_x)/F_y`. A swing leg (S) applies
//! nothing.
//!
//! Mappings (Fig. 5.5), all aiming at the emulation targets 5.40–5.42
//! (SLIP COM acceleration at the LASLIP's own COM, ν_θ for the torso):
//! - FS: 3 unknowns (F, τ_h), 3 equations, exact;
//! - US (UtS or UhS): 2 unknowns; Eqs. 5.40 and 5.42 are met, 5.41 is ignored;
//! - UU (UtUh): 4 unknowns, 3 equations plus hip-torque sharing 5.43;
//! - UF / FU (UtF, FUh): two stages: the flat leg's ankle torque from the FS
//!   mapping as if the other leg swung, then the remaining 4 unknowns from the
//!   three equations plus sharing 5.43;
//! - FF (not in walking): minimum-norm solution of the three equations plus sharing.
//!
//! The sharing rule uses the SLIP legs' vertical loads (as in the ASLIP), which
//! keeps it linear.

use super::aslip::{AslipOffset, AslipParams};
use super::ode::{Crossing, Event};
use super::slip::{self, Augment, HybridTrajectory, SLIP_DIM, SlipEvent, SlipState, Stop};
use super::{GaitPhase, ReducedError, RefSample, Reference};
use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

/// Leg and foot geometry, Sec. 5.4.4.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct LaslipGeometry {
    /// L1 (m).
    pub thigh: f64,
    /// L2 (m).
    pub shank: f64,
    /// Ankle height above the sole, AnkleY (m).
    pub ankle_y: f64,
    /// Heel behind the ankle, HeelX (m).
    pub heel_x: f64,
    /// Toe ahead of the ankle, ToeX (m).
    pub toe_x: f64,
    /// Knee angle held in swing and heel contact, β_SW (rad, negative = flexed).
    pub knee_swing: f64,
    /// Knee lock before full extension, β_MIN (rad).
    pub knee_min: f64,
}

impl LaslipGeometry {
    pub fn thesis() -> Self {
        Self {
            thigh: 0.48,
            shank: 0.48,
            ankle_y: 0.068,
            heel_x: 0.068,
            toe_x: 0.137,
            knee_swing: (-12f64).to_radians(),
            knee_min: (-1f64).to_radians(),
        }
    }
    /// Hip–ankle distance for knee angle β (cosine law).
    pub fn hip_ankle(&self, beta: f64) -> f64 {
        (self.thigh.powi(2) + self.shank.powi(2) + 2.0 * self.thigh * self.shank * beta.cos()).sqrt()
    }
    /// Knee angle (≤ 0) for a hip–ankle distance d.
    pub fn knee_angle(&self, d: f64) -> f64 {
        let c = (d * d - self.thigh.powi(2) - self.shank.powi(2)) / (2.0 * self.thigh * self.shank);
        -c.clamp(-1.0, 1.0).acos()
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct LaslipParams {
    pub aslip: AslipParams,
    pub geometry: LaslipGeometry,
}

impl LaslipParams {
    pub fn thesis() -> Self {
        Self { aslip: AslipParams::thesis(), geometry: LaslipGeometry::thesis() }
    }
    pub fn validate(&self) -> Result<(), ReducedError> {
        self.aslip.validate()?;
        let g = &self.geometry;
        for (n, v) in [("thigh", g.thigh), ("shank", g.shank), ("ankle_y", g.ankle_y), ("heel_x", g.heel_x), ("toe_x", g.toe_x)] {
            if !(v.is_finite() && v > 0.0) {
                return Err(ReducedError::BadParameter { name: n.into(), value: v });
            }
        }
        for (n, v) in [("knee_swing", g.knee_swing), ("knee_min", g.knee_min)] {
            if !(v.is_finite() && v < 0.0 && v > -std::f64::consts::PI) {
                return Err(ReducedError::BadParameter { name: n.into(), value: v });
            }
        }
        Ok(())
    }
}

/// Topological state of one leg (Fig. 5.5).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum LegState {
    /// Swing.
    S,
    /// Underactuated stance rotating about the toe.
    Ut,
    /// Fully actuated, foot flat.
    F,
    /// Underactuated stance rotating about the heel.
    Uh,
}

/// Discrete state of one leg.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct LegMode {
    pub state: LegState,
    /// Knee angle while locked (Uh, Ut, S).
    pub knee_lock: f64,
    /// Ground x of the heel when it landed (Eq. 5.33: at the SLIP contact).
    pub heel_ground: f64,
}

/// Posture of one leg: joint positions and angles.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct LegPosture {
    pub hip: [f64; 2],
    pub knee: [f64; 2],
    pub ankle: [f64; 2],
    pub heel: [f64; 2],
    pub toe: [f64; 2],
    /// Knee angle β (0 straight, negative flexed).
    pub beta: f64,
    /// Foot pitch (positive toe up).
    pub foot_pitch: f64,
}

fn sub(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [a[0] - b[0], a[1] - b[1]]
}
fn cross(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

/// Intersection of circles (c0, r0) and (c1, r1); `left` picks the point to
/// the left of c0→c1.
fn circles(c0: [f64; 2], r0: f64, c1: [f64; 2], r1: f64, left: bool) -> Option<[f64; 2]> {
    let d = sub(c1, c0);
    let dist = d[0].hypot(d[1]);
    if dist > r0 + r1 + 1e-12 || dist < (r0 - r1).abs() - 1e-12 || dist == 0.0 {
        return None;
    }
    let a = (r0 * r0 - r1 * r1 + dist * dist) / (2.0 * dist);
    let h = (r0 * r0 - a * a).max(0.0).sqrt();
    let (ux, uy) = (d[0] / dist, d[1] / dist);
    let s = if left { 1.0 } else { -1.0 };
    Some([c0[0] + a * ux - s * h * uy, c0[1] + a * uy + s * h * ux])
}

impl LaslipGeometry {
    /// Knee between hip and ankle, bent forward (ahead of the hip→ankle line).
    fn knee_pos(&self, hip: [f64; 2], ankle: [f64; 2]) -> Option<[f64; 2]> {
        // From hip towards ankle (downwards), "left" is +x when the leg is vertical.
        circles(hip, self.thigh, ankle, self.shank, true)
    }

    /// Posture of a leg rotating about its heel at `heel` with the knee locked at `beta`.
    pub fn posture_heel(&self, hip: [f64; 2], heel: [f64; 2], beta: f64) -> Option<LegPosture> {
        let dha = self.hip_ankle(beta);
        let dah = self.heel_x.hypot(self.ankle_y);
        // Ankle ahead of the heel→hip line: to the right of heel→hip.
        let ankle = circles(heel, dah, hip, dha, false)?;
        let v = sub(ankle, heel);
        let pitch = v[1].atan2(v[0]) - self.ankle_y.atan2(self.heel_x);
        self.finish(hip, ankle, heel, pitch, beta)
    }

    /// Posture of a leg rotating about its toe at `toe` with the knee locked at `beta`.
    pub fn posture_toe(&self, hip: [f64; 2], toe: [f64; 2], beta: f64) -> Option<LegPosture> {
        let dha = self.hip_ankle(beta);
        let dat = self.toe_x.hypot(self.ankle_y);
        // Ankle behind the toe→hip line: to the left of toe→hip.
        let ankle = circles(toe, dat, hip, dha, true)?;
        let v = sub(ankle, toe);
        // Flat: toe→ankle points at angle π − atan(AnkleY/ToeX).
        let flat = std::f64::consts::PI - self.ankle_y.atan2(self.toe_x);
        let pitch = v[1].atan2(v[0]) - flat;
        self.finish(hip, ankle, [0.0; 2], pitch, beta)
    }

    /// Posture of a flat foot with the heel at `heel`; the knee is free.
    pub fn posture_flat(&self, hip: [f64; 2], heel: [f64; 2]) -> Option<LegPosture> {
        let ankle = [heel[0] + self.heel_x, heel[1] + self.ankle_y];
        let d = sub(hip, ankle);
        let dist = d[0].hypot(d[1]);
        if dist > self.thigh + self.shank {
            return None;
        }
        self.finish(hip, ankle, heel, 0.0, self.knee_angle(dist))
    }

    fn finish(&self, hip: [f64; 2], ankle: [f64; 2], _heel: [f64; 2], pitch: f64, beta: f64) -> Option<LegPosture> {
        let knee = self.knee_pos(hip, ankle)?;
        let (c, s) = (pitch.cos(), pitch.sin());
        // Sole points from the ankle, foot rotated by `pitch`.
        let rot = |p: [f64; 2]| [ankle[0] + c * p[0] - s * p[1], ankle[1] + s * p[0] + c * p[1]];
        Some(LegPosture {
            hip,
            knee,
            ankle,
            heel: rot([-self.heel_x, -self.ankle_y]),
            toe: rot([self.toe_x, -self.ankle_y]),
            beta,
            foot_pitch: pitch,
        })
    }

    /// Posture of a leg in a given mode. `swing_heel` is where a swing heel is aimed.
    pub fn posture(&self, mode: &LegMode, hip: [f64; 2], swing_heel: [f64; 2]) -> Option<LegPosture> {
        match mode.state {
            LegState::Uh => self.posture_heel(hip, [mode.heel_ground, 0.0], mode.knee_lock),
            LegState::F => self.posture_flat(hip, [mode.heel_ground, 0.0]),
            LegState::Ut => self.posture_toe(hip, [mode.heel_ground + self.heel_x + self.toe_x, 0.0], mode.knee_lock),
            LegState::S => {
                // Knee fixed; heel on the SLIP swing foot (5.33), pulled in along the
                // hip→target line if out of reach.
                let d = sub(swing_heel, hip);
                let dist = d[0].hypot(d[1]);
                let reach = self.hip_ankle(mode.knee_lock) + self.heel_x.hypot(self.ankle_y) - 1e-6;
                let target = if dist > reach { [hip[0] + d[0] * reach / dist, hip[1] + d[1] * reach / dist] } else { swing_heel };
                self.posture_heel(hip, target, mode.knee_lock)
            }
        }
    }
}

/// Hip wrench and joint torques of one leg.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct LegLoad {
    /// Force on the hip = ground reaction force.
    pub force: [f64; 2],
    /// `[hip, knee, ankle]` torques.
    pub torques: [f64; 3],
    /// Centre of pressure x (flat foot) or the pivot x (Uh, Ut).
    pub cop: Option<f64>,
}

/// The LASLIP at one instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LaslipInstant {
    pub postures: [Option<LegPosture>; 2],
    pub loads: [LegLoad; 2],
    pub nu: f64,
    /// `[ẍ, ÿ, θ̈]` from Eqs. 5.34–5.36.
    pub acc: [f64; 3],
}

/// Unknowns of one leg in the wrench solve: columns of (F_x, F_y, τ_h).
enum Kind {
    Swing,
    Pivot([f64; 2]),
    Flat,
}

/// Closed-loop LASLIP at one instant; `r` SLIP reference (6), `a` torso `[x, y, vx, vy, θ, ω]`.
pub fn closed_loop(lp: &LaslipParams, modes: &[LegMode; 2], r: &[f64], a: &[f64]) -> Option<LaslipInstant> {
    let ap = &lp.aslip;
    let g = &lp.geometry;
    let s = &ap.slip;
    let (x, y, th) = (a[0], a[1], a[4]);
    let hip = [x - ap.hip_to_com * th.cos(), y - ap.hip_to_com * th.sin()];
    let com = [x, y];
    let nu = ap.nu(th, a[5]);
    let contact = [modes[0].state != LegState::S, modes[1].state != LegState::S];
    // Swing heel target: the SLIP swing foot at the held angle.
    let mut postures = [None; 2];
    for i in 0..2 {
        let target = if contact[1 - i] {
            let (alpha, _) = slip::SlipParams::leg_geometry(r[0], r[1], r[5 - i]);
            let sw = s.swing_angle(alpha);
            [x + s.rest_length * sw.cos(), (y + s.rest_length * sw.sin()).max(0.0)]
        } else {
            [x, 0.0]
        };
        postures[i] = Some(g.posture(&modes[i], hip, target)?);
    }
    // Emulation targets (5.40–5.42); PD on the COM only where it is overactuated.
    let own = [x, y, a[2], a[3], r[4], r[5]];
    let acc_s = s.acceleration(&own, contact);
    let kinds: Vec<Kind> = (0..2)
        .map(|i| match modes[i].state {
            LegState::S => Kind::Swing,
            LegState::F => Kind::Flat,
            LegState::Uh => Kind::Pivot([modes[i].heel_ground, 0.0]),
            LegState::Ut => Kind::Pivot([modes[i].heel_ground + g.heel_x + g.toe_x, 0.0]),
        })
        .collect();
    let n_unknown: usize = kinds
        .iter()
        .map(|k| match k {
            Kind::Swing => 0,
            Kind::Pivot(_) => 2,
            Kind::Flat => 3,
        })
        .sum();
    let pd = n_unknown >= 4;
    let m = s.mass;
    let target = [
        m * (acc_s[0] + if pd { ap.com_kp * (r[0] - x) + ap.com_kd * (r[2] - a[2]) } else { 0.0 }),
        m * (acc_s[1] + s.gravity + if pd { ap.com_kp * (r[1] - y) + ap.com_kd * (r[3] - a[3]) } else { 0.0 }),
        ap.inertia * nu,
    ];
    let load = [
        if contact[0] { s.leg_force(x, y, r[4])[1].max(0.0) } else { 0.0 },
        if contact[1] { s.leg_force(x, y, r[5])[1].max(0.0) } else { 0.0 },
    ];
    let wrench = solve_wrench(&kinds, hip, com, target, load, postures)?;
    let mut loads = [LegLoad { force: [0.0; 2], torques: [0.0; 3], cop: None }; 2];
    let (mut f, mut tau) = ([0.0; 2], 0.0);
    for i in 0..2 {
        let (fi, ti) = wrench[i];
        let p = postures[i].unwrap();
        let cop = match kinds[i] {
            Kind::Swing => None,
            Kind::Pivot(pv) => Some(pv[0]),
            Kind::Flat => Some(hip[0] + (ti - hip[1] * fi[0]) / fi[1]),
        };
        loads[i] = LegLoad { force: fi, torques: [ti, ti + cross(sub(hip, p.knee), fi), ti + cross(sub(hip, p.ankle), fi)], cop };
        f[0] += fi[0];
        f[1] += fi[1];
        tau += ti;
    }
    let l = ap.hip_to_com;
    let acc = [f[0] / m, f[1] / m - s.gravity, (l * (f[0] * th.sin() - f[1] * th.cos()) + tau) / ap.inertia];
    Some(LaslipInstant { postures, loads, nu, acc })
}

/// Solve for each leg's (F, τ_h) given the posture topology. Rows: Fx, Fy,
/// moment about the COM, then sharing / ankle constraints.
fn solve_wrench(
    kinds: &[Kind],
    hip: [f64; 2],
    com: [f64; 2],
    target: [f64; 3],
    load: [f64; 2],
    post: [Option<LegPosture>; 2],
) -> Option<[([f64; 2], f64); 2]> {
    let hc = sub(hip, com);
    // Column layout: for each leg, F_x, F_y, τ_h (τ_h column unused for pivots).
    // Moment row of a leg: (h − c) × F + τ_h; for a pivot τ_h = −(h − P) × F.
    let moment_coef = |k: &Kind| -> [f64; 3] {
        match k {
            Kind::Pivot(p) => {
                let hp = sub(hip, *p);
                [-hc[1] + hp[1], hc[0] - hp[0], 0.0]
            }
            _ => [-hc[1], hc[0], 1.0],
        }
    };
    let tau_h_coef = |k: &Kind| -> [f64; 3] {
        match k {
            Kind::Pivot(p) => {
                let hp = sub(hip, *p);
                [hp[1], -hp[0], 0.0]
            }
            _ => [0.0, 0.0, 1.0],
        }
    };
    let n_of = |k: &Kind| match k {
        Kind::Swing => 0,
        Kind::Pivot(_) => 2,
        Kind::Flat => 3,
    };
    let offs = [0, n_of(&kinds[0])];
    let n = offs[1] + n_of(&kinds[1]);
    let mut rows: Vec<(Vec<f64>, f64)> = Vec::new();
    let row_force = |dir: usize| {
        let mut r = vec![0.0; n];
        for i in 0..2 {
            if n_of(&kinds[i]) > 0 {
                r[offs[i] + dir] = 1.0;
            }
        }
        r
    };
    let row_moment = || {
        let mut r = vec![0.0; n];
        for i in 0..2 {
            let c = moment_coef(&kinds[i]);
            for j in 0..n_of(&kinds[i]) {
                r[offs[i] + j] = c[j];
            }
        }
        r
    };
    let row_share = || {
        // τ_h,0 · load1 − τ_h,1 · load0 = 0 (Eq. 5.43).
        let mut r = vec![0.0; n];
        for (i, w) in [(0usize, load[1]), (1usize, -load[0])] {
            let c = tau_h_coef(&kinds[i]);
            for j in 0..n_of(&kinds[i]) {
                r[offs[i] + j] = w * c[j];
            }
        }
        r
    };
    let counts = (n_of(&kinds[0]), n_of(&kinds[1]));
    match counts {
        (0, 0) => {}
        (2, 0) | (0, 2) => {
            // US: x force and torso moment; vertical ignored (Sec. 5.4.3).
            rows.push((row_force(0), target[0]));
            rows.push((row_moment(), target[2]));
        }
        (3, 0) | (0, 3) | (2, 2) => {
            rows.push((row_force(0), target[0]));
            rows.push((row_force(1), target[1]));
            rows.push((row_moment(), target[2]));
            if n == 4 {
                rows.push((row_share(), 0.0));
            }
        }
        (2, 3) | (3, 2) => {
            // Stage 1: the flat leg alone (other leg as if in swing).
            let fi = if counts.0 == 3 { 0 } else { 1 };
            let alone: Vec<Kind> = (0..2).map(|i| if i == fi { Kind::Flat } else { Kind::Swing }).collect();
            let w1 = solve_wrench(&alone, hip, com, target, load, post)?;
            let ankle = post[fi]?.ankle;
            let (f1, t1) = w1[fi];
            let tau_ankle = t1 + cross(sub(hip, ankle), f1);
            // Stage 2: fix that ankle torque: τ_h + (h − a) × F = τ_ankle.
            let ha = sub(hip, ankle);
            let mut r = vec![0.0; n];
            r[offs[fi]] = -ha[1];
            r[offs[fi] + 1] = ha[0];
            r[offs[fi] + 2] = 1.0;
            rows.push((row_force(0), target[0]));
            rows.push((row_force(1), target[1]));
            rows.push((row_moment(), target[2]));
            rows.push((row_share(), 0.0));
            rows.push((r, tau_ankle));
        }
        _ => {
            // FF: minimum-norm solution of 3 equations plus sharing.
            rows.push((row_force(0), target[0]));
            rows.push((row_force(1), target[1]));
            rows.push((row_moment(), target[2]));
            rows.push((row_share(), 0.0));
        }
    }
    let mut u = vec![0.0; n];
    if n > 0 {
        let a = DMatrix::from_fn(rows.len(), n, |i, j| rows[i].0[j]);
        let b = DVector::from_iterator(rows.len(), rows.iter().map(|r| r.1));
        if a.iter().chain(b.iter()).any(|v| !v.is_finite()) {
            return None;
        }
        let sol =
            if rows.len() == n { a.lu().solve(&b)? } else { nalgebra::SVD::try_new(a, true, true, 1e-14, 500)?.solve(&b, 1e-12).ok()? };
        u.copy_from_slice(sol.as_slice());
    }
    if u.iter().any(|v| !v.is_finite()) {
        return None;
    }
    let mut out = [([0.0; 2], 0.0); 2];
    for i in 0..2 {
        let o = offs[i];
        match &kinds[i] {
            Kind::Swing => {}
            Kind::Pivot(p) => {
                let f = [u[o], u[o + 1]];
                out[i] = (f, -cross(sub(hip, *p), f));
            }
            Kind::Flat => out[i] = ([u[o], u[o + 1]], u[o + 2]),
        }
    }
    Some(out)
}

struct LaslipAug<'a> {
    lp: &'a LaslipParams,
}

fn hip_of(lp: &LaslipParams, a: &[f64]) -> [f64; 2] {
    let l = lp.aslip.hip_to_com;
    [a[0] - l * a[4].cos(), a[1] - l * a[4].sin()]
}

impl Augment for LaslipAug<'_> {
    type Mode = [LegMode; 2];
    fn dim(&self) -> usize {
        6
    }
    fn rhs(&self, mode: &Self::Mode, _contact: [bool; 2], _t: f64, y: &[f64], dy: &mut [f64]) {
        let (r, a) = y.split_at(SLIP_DIM);
        let acc = closed_loop(self.lp, mode, r, a).map_or([f64::NAN; 3], |c| c.acc);
        dy[SLIP_DIM] = a[2];
        dy[SLIP_DIM + 1] = a[3];
        dy[SLIP_DIM + 2] = acc[0];
        dy[SLIP_DIM + 3] = acc[1];
        dy[SLIP_DIM + 4] = a[5];
        dy[SLIP_DIM + 5] = acc[2];
    }
    fn events<'a>(&'a self, mode: &Self::Mode, _contact: [bool; 2]) -> Vec<Event<'a>> {
        // One event per leg, index = leg: Uh → F when the foot becomes flat,
        // F → Ut when the knee reaches β_MIN; none in S and Ut.
        let g = self.lp.geometry;
        let mut ev = Vec::new();
        for i in 0..2 {
            let m = mode[i];
            let lp = self.lp;
            match m.state {
                LegState::Uh => ev.push(Event::new(Crossing::Falling, move |_t, y: &[f64]| {
                    g.posture_heel(hip_of(lp, &y[SLIP_DIM..]), [m.heel_ground, 0.0], m.knee_lock).map_or(1.0, |p| p.foot_pitch)
                })),
                LegState::F => ev.push(Event::new(Crossing::Rising, move |_t, y: &[f64]| {
                    let h = hip_of(lp, &y[SLIP_DIM..]);
                    let ankle = [m.heel_ground + g.heel_x, g.ankle_y];
                    (h[0] - ankle[0]).hypot(h[1] - ankle[1]) - g.hip_ankle(g.knee_min)
                })),
                _ => ev.push(Event::new(Crossing::Rising, |_t, _y: &[f64]| -1.0)),
            }
        }
        ev
    }
    fn on_event(&self, mode: &mut Self::Mode, event: SlipEvent, _contact: [bool; 2], _t: f64, y: &mut [f64]) {
        let g = &self.lp.geometry;
        match event {
            SlipEvent::Touchdown(i) => {
                mode[i] = LegMode { state: LegState::Uh, knee_lock: g.knee_swing, heel_ground: y[4 + i] };
                // Already past flat at contact: go straight to the flat foot.
                let hip = hip_of(self.lp, &y[SLIP_DIM..]);
                if g.posture_heel(hip, [y[4 + i], 0.0], g.knee_swing).is_none_or(|p| p.foot_pitch <= 0.0) {
                    mode[i].state = LegState::F;
                }
            }
            SlipEvent::LiftOff(i) => {
                mode[i].state = LegState::S;
                mode[i].knee_lock = g.knee_swing;
            }
            SlipEvent::Augment(k) => {
                let i = k;
                match mode[i].state {
                    LegState::Uh => mode[i].state = LegState::F,
                    LegState::F => {
                        mode[i].state = LegState::Ut;
                        mode[i].knee_lock = g.knee_min;
                    }
                    _ => {}
                }
            }
            _ => {}
        }
    }
}

/// A closed-loop LASLIP trajectory on its SLIP reference.
#[derive(Clone, Debug)]
pub struct LaslipRun {
    pub params: LaslipParams,
    pub hybrid: HybridTrajectory<[LegMode; 2]>,
}

/// Simulate the LASLIP from SLIP state `s0` (the leg in stance starts flat
/// with its heel behind the contact point by nothing: heel at the contact).
pub fn simulate(lp: &LaslipParams, s0: &SlipState, offset: AslipOffset, stop: Stop) -> Result<LaslipRun, ReducedError> {
    lp.validate()?;
    let g = &lp.geometry;
    let mut modes = [LegMode { state: LegState::S, knee_lock: g.knee_swing, heel_ground: 0.0 }; 2];
    for i in 0..2 {
        if let Some(c) = s0.feet[i] {
            modes[i] = LegMode { state: LegState::F, knee_lock: g.knee_swing, heel_ground: c };
        }
    }
    let extra = [
        s0.x + offset.com[0],
        s0.y + offset.com[1],
        s0.vx + offset.com_vel[0],
        s0.vy + offset.com_vel[1],
        lp.aslip.theta0 + offset.theta,
        offset.omega,
    ];
    let hybrid = slip::simulate_augmented(&lp.aslip.slip, s0, &LaslipAug { lp }, modes, &extra, stop)?;
    Ok(LaslipRun { params: *lp, hybrid })
}

impl LaslipRun {
    pub fn state(&self, t: f64) -> ([f64; 12], [LegMode; 2], GaitPhase) {
        let mut y = [0.0; 12];
        let p = self.hybrid.state_at(t, &mut y);
        (y, p.mode, p.phase())
    }
    pub fn instant(&self, t: f64) -> Option<LaslipInstant> {
        let (y, m, _) = self.state(t);
        closed_loop(&self.params, &m, &y[..6], &y[6..])
    }
    /// The sequence of distinct leg-state pairs visited, e.g. `[(F, S), (F, Uh), ...]`.
    pub fn postures_visited(&self) -> Vec<(LegState, LegState)> {
        let mut out: Vec<(LegState, LegState)> = Vec::new();
        for p in &self.hybrid.phases {
            let s = (p.mode[0].state, p.mode[1].state);
            if out.last() != Some(&s) {
                out.push(s);
            }
        }
        out
    }
}

impl Reference for LaslipRun {
    fn t_start(&self) -> f64 {
        self.hybrid.t_start()
    }
    fn t_end(&self) -> f64 {
        self.hybrid.t_end()
    }
    fn sample(&self, t: f64) -> RefSample {
        let (y, m, phase) = self.state(t);
        let inst = closed_loop(&self.params, &m, &y[..6], &y[6..]);
        let acc = inst.map_or([f64::NAN; 3], |i| i.acc);
        let mut contacts = [None; 2];
        for i in 0..2 {
            contacts[i] = match m[i].state {
                LegState::S => None,
                LegState::Ut => Some([m[i].heel_ground + self.params.geometry.heel_x + self.params.geometry.toe_x, 0.0]),
                _ => Some([m[i].heel_ground, 0.0]),
            };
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
            grf: inst.map_or([[f64::NAN; 2]; 2], |i| [i.loads[0].force, i.loads[1].force]),
            phase,
        }
    }
}
