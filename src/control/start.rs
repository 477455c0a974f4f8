//! Gait initiation: from quiet standing in a walking stance into the SLIP's walk, in one
//! double stance. Pure functions and plain data, no engine.
//!
//! The body is the SLIP's point mass at a constant height `z` whose ground force passes
//! through a centre of pressure `p`: `ẍ = ω² (x − p)`, `ω = √(g/z)`, the linear inverted
//! pendulum of [`super::stop`]. Standing at rest over `x0` the COP is under it; to set off,
//! the COP moves back onto the trailing foot (`shift_s`, minimum jerk), the body falls
//! forward over the feet, and the COP moves on to the leading foot (`handover_s`) so that
//! the body arrives at the SLIP's state at the trailing leg's lift-off, with the COP where
//! the SLIP's single leg then has it (the leading foot point). From there the walk goes on
//! on the SLIP: the trailing leg, unloaded, is released into its swing.
//!
//! The reference is found by shooting: for a time spent with the COP on the trailing foot,
//! `x(T)` and `ẋ(T)` are affine in `x0`, which sets the capture point at the end
//! (`x + ẋ/ω`); that time is then found by bisection so that `x(T)` is the SLIP's too.
//! It is the time reverse, in spirit, of the capture stop: there the capture point is
//! brought to rest over the feet, here it is sent ahead of them.

use super::stop::{MassState, capture_point, pendulum_rk4};
use super::swing::min_jerk;
use super::{ControlError, Result};

/// Timing of a start.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct StartParams {
    /// COP from under the standing body to the trailing foot (s).
    pub shift_s: f64,
    /// COP from the trailing foot to the leading foot point at the end (s).
    pub handover_s: f64,
    pub gravity: f64,
}

impl Default for StartParams {
    /// A 0.3 s shift and a 50 ms hand-over. The hand-over must be short: while the COP
    /// moves forward it brakes the body, and with 0.2 s no hold time reaches the default
    /// gait's lift-off state from rest (the body arrives at least 3 cm too far and 0.08 m/s
    /// too slow).
    fn default() -> Self {
        StartParams { shift_s: 0.3, handover_s: 0.05, gravity: crate::sim::GRAVITY }
    }
}

/// A planned start: the COP's profile and the pendulum's motion under it.
#[derive(Clone, Debug, PartialEq)]
pub struct GaitStart {
    pub params: StartParams,
    /// Where the body stands at rest, and the COP's three stations (m, world x).
    pub x0: f64,
    pub trail_cop: f64,
    pub end_cop: f64,
    /// Time with the COP on the trailing foot (s).
    pub hold_s: f64,
    pub height: f64,
    /// `(x, ẋ)` at every `STEP_S` from rest to the end.
    samples: Vec<[f64; 2]>,
}

/// Integration step of the reference (s).
const STEP_S: f64 = 1e-4;

/// The COP at `t` of a start from `x0` holding the trailing COP for `hold` s.
fn cop(p: &StartParams, x0: f64, trail: f64, end: f64, hold: f64, t: f64) -> f64 {
    if t < p.shift_s {
        x0 + (trail - x0) * min_jerk(t / p.shift_s).0
    } else if t < p.shift_s + hold {
        trail
    } else {
        trail + (end - trail) * min_jerk((t - p.shift_s - hold) / p.handover_s).0
    }
}

/// RK4 of the pendulum from rest at `x0`, every `STEP_S`, over the whole start.
fn integrate(p: &StartParams, w2: f64, x0: f64, trail: f64, end: f64, hold: f64) -> Vec<[f64; 2]> {
    let total = p.shift_s + hold + p.handover_s;
    let n = (total / STEP_S).round().max(1.0) as usize;
    pendulum_rk4(w2, x0, 0.0, total, n, |t| cop(p, x0, trail, end, hold, t))
}

impl GaitStart {
    /// Plans a start that ends at `end` (the SLIP at its trailing leg's lift-off) with the
    /// COP on the trailing foot at `trail_cop` while the body gathers speed.
    pub fn plan(end: MassState, trail_cop: f64, params: StartParams) -> Result<GaitStart> {
        let p = params;
        super::require_positive(
            &[("start shift_s", p.shift_s), ("start handover_s", p.handover_s), ("gravity", p.gravity)],
            "a finite value above 0",
        )?;
        let [xt, z] = end.pos;
        let support = p.gravity + end.acc[1];
        if !(z > 0.0 && support > 0.0 && end.vel[0] > 0.0 && trail_cop.is_finite()) {
            return Err(ControlError::Model(format!(
                "start: the end state must press on the ground moving forward (z = {z}, ẋ = {})",
                end.vel[0]
            )));
        }
        let end_cop = xt - z * end.acc[0] / support;
        let w2 = p.gravity / z;
        let w = w2.sqrt();
        let xi_t = capture_point(xt, end.vel[0], w);
        // For a hold time: the x0 that puts the end capture point right (ξ(T) is affine
        // in x0), and the x(T) it gives.
        let for_hold = |hold: f64| -> (f64, f64) {
            let end_of = |x0: f64| *integrate(&p, w2, x0, trail_cop, end_cop, hold).last().expect("integrated");
            let (a, b) = (end_of(trail_cop), end_of(trail_cop + 1.0));
            let (xi_a, xi_b) = (capture_point(a[0], a[1], w), capture_point(b[0], b[1], w));
            let x0 = trail_cop + (xi_t - xi_a) / (xi_b - xi_a);
            (x0, end_of(x0)[0])
        };
        // x(T) − x_T over the hold time, by bisection on a bracket found by doubling.
        let miss = |hold: f64| for_hold(hold).1 - xt;
        let (mut lo, mut hi) = (0.0, 0.05);
        let m0 = miss(lo);
        while miss(hi).signum() == m0.signum() {
            hi *= 2.0;
            if hi > 5.0 {
                return Err(ControlError::Model(format!(
                    "start from standing: the pendulum cannot reach the SLIP's lift-off state (x = {xt:.3} m at {:.2} m/s) with its COP held on the trailing foot at {trail_cop:.3} m; a slower gait, or a start in motion, can",
                    end.vel[0]
                )));
            }
        }
        for _ in 0..50 {
            let mid = 0.5 * (lo + hi);
            if miss(mid).signum() == m0.signum() { lo = mid } else { hi = mid }
        }
        let hold_s = 0.5 * (lo + hi);
        let (x0, _) = for_hold(hold_s);
        let samples = integrate(&p, w2, x0, trail_cop, end_cop, hold_s);
        Ok(GaitStart { params, x0, trail_cop, end_cop, hold_s, height: z, samples })
    }

    /// From rest to the SLIP's lift-off state (s).
    pub fn duration(&self) -> f64 {
        self.params.shift_s + self.hold_s + self.params.handover_s
    }

    /// `(x, ẋ, ẍ, p)` at `t` s after the start began (held at the end state after it).
    pub fn sample(&self, t: f64) -> (f64, f64, f64, f64) {
        let total = self.duration();
        let n = self.samples.len() - 1;
        let h = total / n as f64;
        let s = (t.clamp(0.0, total) / h).min(n as f64 - 1e-9);
        let i = s.floor() as usize;
        let u = s - i as f64;
        let ([x1, v1], [x2, v2]) = (self.samples[i], self.samples[i + 1]);
        let (h00, h10, h01, h11) =
            (2.0 * u.powi(3) - 3.0 * u * u + 1.0, u.powi(3) - 2.0 * u * u + u, -2.0 * u.powi(3) + 3.0 * u * u, u.powi(3) - u * u);
        let x = h00 * x1 + h10 * h * v1 + h01 * x2 + h11 * h * v2;
        let v = v1 + (v2 - v1) * u;
        let p = cop(&self.params, self.x0, self.trail_cop, self.end_cop, self.hold_s, t.clamp(0.0, total));
        (x, v, self.params.gravity / self.height * (x - p), p)
    }
}
