//! A walking gait chosen from its speed alone: human step length and cadence, and the
//! roller-foot SLIP limit cycle that walks them.
//!
//! People walk at a nearly constant *walk ratio*, step length over cadence, about
//! 0.0065 m·min across their walking speeds (Grieve 1968, via Kuo 2001): at a speed `v`
//! the step is `√(0.0065 · 60 v)` m long (0.62 m and 96 steps/min at 1.0 m/s, 0.68 m and
//! 105 at 1.2, 0.79 m and 122 at 1.6).
//!
//! [`choose`] finds the bipedal roller-foot SLIP ([`super::slip`], Whittington & Thelen
//! 2009) whose walking limit cycle at `v` has
//! - that step length,
//! - a centre of pressure that travels a given distance under each stance (the model
//!   foot's heel-to-toe span, so the reference's contact point stays on the foot), and
//! - a single-stance valley of vertical force [`human_valley_bw`] (the dip between the
//!   two humps deepens with speed),
//!
//! by Newton's method on the leg spread φ, the stiffness k and the roll radius R (mass
//! and rest length are the body's). Cadence follows from step length and speed.
//! Each limit cycle is searched from the one before (continuation), so the family of
//! cycles is kept while the parameters move.

use super::ReducedError;
use super::limit_cycle::{self, CycleTarget, LimitCycle};
use super::slip::{LegPlacement, SlipEvent, SlipParams};

/// Step length over cadence of human walking (m per step/min; Grieve 1968).
pub const WALK_RATIO_M_MIN: f64 = 0.0065;

/// Human step length at `speed` (m/s) from the walk ratio (m).
pub fn human_step_length(speed: f64) -> f64 {
    (WALK_RATIO_M_MIN * 60.0 * speed).sqrt()
}

/// Human cadence at `speed` (steps/min).
pub fn human_cadence(speed: f64) -> f64 {
    60.0 * speed / human_step_length(speed)
}

/// The single-stance valley of the vertical ground force asked of the reference (body
/// weights): 0.7 at 1.2 m/s (the middle of 0.55–0.9 for human walking at that speed),
/// deeper by 0.35 per m/s faster, kept within 0.55–0.92.
pub fn human_valley_bw(speed: f64) -> f64 {
    (0.7 - 0.35 * (speed - 1.2)).clamp(0.55, 0.92)
}

/// What [`choose`] matched, and the cycle that walks it.
#[derive(Clone, Debug)]
pub struct ChosenGait {
    pub params: SlipParams,
    pub cycle: LimitCycle,
    /// Leg spread at touchdown (rad, the `phi` of `params.placement`).
    pub leg_angle: f64,
    /// Centre-of-pressure travel over one stance (m).
    pub cop_travel: f64,
    /// Vertical force at mid single stance (body weights).
    pub valley_bw: f64,
    /// Largest vertical force over the step (body weights).
    pub peak_bw: f64,
}

impl ChosenGait {
    pub fn cadence(&self) -> f64 {
        60.0 / self.cycle.step_period
    }
}

/// Measure a cycle: COP travel over a whole stance, valley and peak vertical force.
fn measure(p: &SlipParams, cycle: LimitCycle) -> Result<ChosenGait, ReducedError> {
    let step = limit_cycle::step_map(p, cycle.z)?;
    let tr = &step.trajectory;
    let at = |e: SlipEvent| tr.event_times(e).first().copied();
    let (Some(td), Some(lo)) = (at(SlipEvent::Touchdown(1)), at(SlipEvent::LiftOff(0))) else {
        return Err(ReducedError::NotWalking { events: format!("{:?}", tr.events) });
    };
    let mut y = [0.0; 6];
    let contact = |t: f64, leg: usize, y: &mut [f64; 6]| {
        tr.state_at(t, y);
        y[4 + leg]
    };
    // By symmetry a whole stance is leg 1 from its touchdown to mid-stance plus leg 0
    // from mid-stance to its lift-off.
    let landed = contact(td + 1e-9, 1, &mut y);
    let end = contact(step.duration, 1, &mut y);
    let left = contact(lo - 1e-9, 0, &mut y);
    let cop_travel = (end - landed) + (left - 0.0);
    let w = p.mass * p.gravity;
    let n = 400;
    let peak_bw = (0..=n).map(|i| tr.grf(step.duration * i as f64 / n as f64)).map(|g| (g[0][1] + g[1][1]) / w).fold(0.0, f64::max);
    let valley_bw = p.leg_force(0.0, cycle.z[0], 0.0)[1] / w;
    let leg_angle = match p.placement {
        LegPlacement::RelativeToStance { phi } => phi,
        LegPlacement::FixedAttack { attack } => attack,
    };
    Ok(ChosenGait { params: *p, cycle, leg_angle, cop_travel, valley_bw, peak_bw })
}

/// The roller-foot SLIP with `base`'s mass, rest length and gravity that walks at
/// `speed` with a human step length ([`human_step_length`]), a single-stance valley of
/// [`human_valley_bw`] and a centre of pressure travelling `cop_travel` (m) per stance.
/// Solved at [`ANCHOR_SPEED`] first and followed from there to `speed` in steps of at
/// most 0.1 m/s, each solve begun from the last one's parameters and cycle.
pub fn choose(base: &SlipParams, speed: f64, cop_travel: f64) -> Result<ChosenGait, ReducedError> {
    if !(speed.is_finite() && (0.3..=2.2).contains(&speed)) {
        return Err(ReducedError::BadParameter { name: "walking speed (0.3–2.2 m/s)".into(), value: speed });
    }
    if !(cop_travel.is_finite() && (0.0..0.5 * base.rest_length).contains(&cop_travel)) {
        return Err(ReducedError::BadParameter { name: "cop_travel (0 ≤ d < r0/2)".into(), value: cop_travel });
    }
    // A start inside the family of cycles that walk 0.6–1.8 m/s: a spread of about
    // 0.8 rad per metre of step, k ≈ 24 m g / r0 (10 kN/m for a 54 kg HAT on 1.3 m legs).
    let mut u = [0.8 * human_step_length(ANCHOR_SPEED), 24.0f64.ln(), 0.2];
    let mut near = None;
    let n = ((speed - ANCHOR_SPEED).abs() / 0.1).ceil().max(0.0) as usize;
    let mut chosen = None;
    for i in 0..=n {
        let v = if n == 0 { speed } else { ANCHOR_SPEED + (speed - ANCHOR_SPEED) * i as f64 / n as f64 };
        let (g, un) = solve_at(base, v, cop_travel, u, near).map_err(|e| match e {
            ReducedError::NoLimitCycle { reason } if v != speed => {
                ReducedError::NoLimitCycle { reason: format!("on the way from {ANCHOR_SPEED} to {speed} m/s, at {v:.2} m/s: {reason}") }
            }
            e => e,
        })?;
        (u, near) = (un, Some(g.cycle.z));
        chosen = Some(g);
    }
    chosen.ok_or_else(|| ReducedError::NoLimitCycle { reason: "empty continuation".into() })
}

/// Where [`choose`] first solves (m/s).
pub const ANCHOR_SPEED: f64 = 1.0;

/// Unknowns `u = (φ, ln(k / (m g / r0)), R)`: a dimensionless stiffness keeps the
/// Jacobian's scale the same for any body.
fn params_of(base: &SlipParams, u: [f64; 3]) -> SlipParams {
    let mut p = *base;
    p.placement = LegPlacement::RelativeToStance { phi: u[0] };
    p.stiffness = base.mass * base.gravity / base.rest_length * u[1].exp();
    p.roll_radius = u[2].max(0.0);
    p
}

/// Damped Newton from `u` on the three targets at one speed. Where no cycle meets the
/// valley (the cycles end before it), the valley is let go: the stiffness is held where
/// the descent stopped and step length and COP travel are met by the spread and radius.
fn solve_at(
    base: &SlipParams,
    speed: f64,
    cop_travel: f64,
    u: [f64; 3],
    near: Option<[f64; 3]>,
) -> Result<(ChosenGait, [f64; 3]), ReducedError> {
    match newton(base, speed, cop_travel, u, near, &[0, 1, 2]) {
        Ok(done) => Ok(done),
        Err(Stalled { u, near, reason }) => newton(base, speed, cop_travel, u, near, &[0, 2])
            .map_err(|s| ReducedError::NoLimitCycle { reason: format!("{reason}; {}", s.reason) }),
    }
}

/// Where a descent stopped.
struct Stalled {
    u: [f64; 3],
    near: Option<[f64; 3]>,
    reason: String,
}

/// Newton's method on the unknowns and residuals `free` (indices into `u` and the
/// residuals: 0 step length by spread, 1 valley by stiffness, 2 COP travel by radius).
fn newton(
    base: &SlipParams,
    speed: f64,
    cop_travel: f64,
    mut u: [f64; 3],
    mut near: Option<[f64; 3]>,
    free: &[usize],
) -> Result<(ChosenGait, [f64; 3]), Stalled> {
    let want = [human_step_length(speed), human_valley_bw(speed), cop_travel];
    let eval = |u: [f64; 3], near: &mut Option<[f64; 3]>| -> Result<(ChosenGait, [f64; 3]), ReducedError> {
        let p = params_of(base, u);
        let cycle = match *near {
            Some(z) => limit_cycle::find_limit_cycle_near(&p, CycleTarget::Speed(speed), z)?,
            None => limit_cycle::find_limit_cycle(&p, CycleTarget::Speed(speed))?,
        };
        let g = measure(&p, cycle)?;
        *near = Some(g.cycle.z);
        let r = [g.cycle.step_length / want[0] - 1.0, g.valley_bw - want[1], (g.cop_travel - want[2]) / base.rest_length];
        Ok((g, r))
    };
    let norm = |r: &[f64; 3]| free.iter().map(|&i| r[i] * r[i]).sum::<f64>();
    let stalled = |u, near, why: String| Stalled {
        u,
        near,
        reason: format!(
            "no roller-foot SLIP walks {speed:.2} m/s with a {:.3} m step, a {:.2} W valley and {:.3} m of COP travel ({why})",
            want[0], want[1], want[2]
        ),
    };
    let (mut g, mut r) = eval(u, &mut near).map_err(|e| stalled(u, near, e.to_string()))?;
    for _ in 0..20 {
        if free.iter().all(|&i| r[i].abs() < 1e-4) {
            return Ok((g, u));
        }
        let n = free.len();
        let mut j = nalgebra::DMatrix::zeros(n, n);
        let h = [1e-4, 1e-3, 1e-4];
        for (c, &uc) in free.iter().enumerate() {
            let mut up = u;
            up[uc] += h[uc];
            let (_, rp) = eval(up, &mut near.clone()).map_err(|e| stalled(u, near, e.to_string()))?;
            for (i, &ri) in free.iter().enumerate() {
                j[(i, c)] = (rp[ri] - r[ri]) / h[uc];
            }
        }
        let rhs = nalgebra::DVector::from_iterator(n, free.iter().map(|&i| -r[i]));
        let Some(du) = j.lu().solve(&rhs) else {
            return Err(stalled(u, near, "singular Jacobian".into()));
        };
        // Damped: halve the step until the cycle exists and the residual falls.
        let mut t = 1.0;
        loop {
            let mut un = u;
            for (c, &uc) in free.iter().enumerate() {
                un[uc] += t * du[c];
            }
            un[2] = un[2].max(0.0);
            let mut near_t = near;
            if let Ok((gn, rn)) = eval(un, &mut near_t)
                && norm(&rn) < norm(&r)
            {
                (u, g, r, near) = (un, gn, rn, near_t);
                break;
            }
            t *= 0.5;
            if t < 1e-3 {
                return Err(stalled(u, near, format!("residual {:.1e}", norm(&r).sqrt())));
            }
        }
    }
    Err(stalled(u, near, format!("no convergence, residual {:.1e}", norm(&r).sqrt())))
}
