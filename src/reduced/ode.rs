//! One explicit integrator shared by every reduced model: Dormand–Prince 5(4)
//! with adaptive steps, its 4th-order continuous extension (dense output) and
//! event location on that dense output, refined by re-stepping so the state at
//! an event carries the full 5th-order accuracy.
//!
//! The state is a plain `Vec<f64>`; the right-hand side is a closure
//! `f(t, y, dy)`. Events are scalar functions `g(t, y)` with a crossing
//! direction; each fires only after it has been *armed* (seen strictly on its
//! "before" side), so an event whose function is zero at the start of a phase
//! (a leg that has just touched down is exactly at rest length) does not
//! fire spuriously.

use super::ReducedError;

/// The Dormand & Prince (1980) RK5(4)7M coefficients: the one tableau every
/// integrator in gaitlab uses.
pub(crate) mod tableau {
    // Butcher tableau of Dormand & Prince (1980), RK5(4)7M.
    pub const C2: f64 = 1.0 / 5.0;
    pub const C3: f64 = 3.0 / 10.0;
    pub const C4: f64 = 4.0 / 5.0;
    pub const C5: f64 = 8.0 / 9.0;
    pub const A21: f64 = 1.0 / 5.0;
    pub const A31: f64 = 3.0 / 40.0;
    pub const A32: f64 = 9.0 / 40.0;
    pub const A41: f64 = 44.0 / 45.0;
    pub const A42: f64 = -56.0 / 15.0;
    pub const A43: f64 = 32.0 / 9.0;
    pub const A51: f64 = 19372.0 / 6561.0;
    pub const A52: f64 = -25360.0 / 2187.0;
    pub const A53: f64 = 64448.0 / 6561.0;
    pub const A54: f64 = -212.0 / 729.0;
    pub const A61: f64 = 9017.0 / 3168.0;
    pub const A62: f64 = -355.0 / 33.0;
    pub const A63: f64 = 46732.0 / 5247.0;
    pub const A64: f64 = 49.0 / 176.0;
    pub const A65: f64 = -5103.0 / 18656.0;
    pub const A71: f64 = 35.0 / 384.0;
    pub const A73: f64 = 500.0 / 1113.0;
    pub const A74: f64 = 125.0 / 192.0;
    pub const A75: f64 = -2187.0 / 6784.0;
    pub const A76: f64 = 11.0 / 84.0;
    // Error estimate coefficients (5th minus embedded 4th order).
    pub const E1: f64 = 71.0 / 57600.0;
    pub const E3: f64 = -71.0 / 16695.0;
    pub const E4: f64 = 71.0 / 1920.0;
    pub const E5: f64 = -17253.0 / 339200.0;
    pub const E6: f64 = 22.0 / 525.0;
    pub const E7: f64 = -1.0 / 40.0;
    // Dense output coefficients (Hairer, Nørsett & Wanner, Solving ODEs I).
    pub const D1: f64 = -12715105075.0 / 11282082432.0;
    pub const D3: f64 = 87487479700.0 / 32700410799.0;
    pub const D4: f64 = -10690763975.0 / 1880347072.0;
    pub const D5: f64 = 701980252875.0 / 199316789632.0;
    pub const D6: f64 = -1453857185.0 / 822651844.0;
    pub const D7: f64 = 69997945.0 / 29380423.0;
}
use tableau::*;

/// Tolerances and limits of the integrator.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct OdeOptions {
    pub rtol: f64,
    pub atol: f64,
    /// Largest step (s); also bounds how coarse the dense output may be.
    pub h_max: f64,
    pub h_init: f64,
    pub max_steps: usize,
    /// Events are located to this time tolerance (s).
    pub event_tol: f64,
}

impl Default for OdeOptions {
    fn default() -> Self {
        Self { rtol: 1e-11, atol: 1e-12, h_max: 0.02, h_init: 1e-4, max_steps: 200_000, event_tol: 1e-13 }
    }
}

/// Direction in which an event function must cross zero to fire.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Crossing {
    /// From negative to non-negative.
    Rising,
    /// From positive to non-positive.
    Falling,
}

impl Crossing {
    fn sign(self) -> f64 {
        match self {
            Crossing::Rising => 1.0,
            Crossing::Falling => -1.0,
        }
    }
}

/// An event function `g(t, y)`.
pub type EventFn<'a> = Box<dyn Fn(f64, &[f64]) -> f64 + 'a>;

/// An event: `g(t, y) = 0` crossed in `direction`.
pub struct Event<'a> {
    pub g: EventFn<'a>,
    pub direction: Crossing,
}

impl<'a> Event<'a> {
    pub fn new(direction: Crossing, g: impl Fn(f64, &[f64]) -> f64 + 'a) -> Self {
        Self { g: Box::new(g), direction }
    }
}

/// One accepted step with its continuous extension.
#[derive(Clone, Debug, PartialEq)]
pub struct DenseStep {
    pub t0: f64,
    pub h: f64,
    /// `5 * dim` coefficients: y(t0 + s h) = r1 + s (r2 + (1-s)(r3 + s (r4 + (1-s) r5))).
    rc: Vec<f64>,
}

impl DenseStep {
    pub fn t1(&self) -> f64 {
        self.t0 + self.h
    }
    pub fn dim(&self) -> usize {
        self.rc.len() / 5
    }
    /// Interpolated state at `t` (4th order, continuous across steps).
    pub fn eval(&self, t: f64, out: &mut [f64]) {
        let n = self.dim();
        let s = if self.h == 0.0 { 0.0 } else { (t - self.t0) / self.h };
        let s1 = 1.0 - s;
        for i in 0..n {
            let r = &self.rc;
            out[i] = r[i] + s * (r[n + i] + s1 * (r[2 * n + i] + s * (r[3 * n + i] + s1 * r[4 * n + i])));
        }
    }
}

/// The result of integrating until an event or the end time.
#[derive(Clone, Debug, PartialEq)]
pub struct Segment {
    pub steps: Vec<DenseStep>,
    pub t_end: f64,
    pub y_end: Vec<f64>,
    /// Index of the event that ended the segment, if any.
    pub event: Option<usize>,
}

impl Segment {
    pub fn t_start(&self) -> f64 {
        self.steps.first().map_or(self.t_end, |s| s.t0)
    }
    /// Dense state at `t` (clamped to the segment).
    pub fn eval(&self, t: f64, out: &mut [f64]) {
        if self.steps.is_empty() {
            out.copy_from_slice(&self.y_end);
            return;
        }
        let t = t.clamp(self.t_start(), self.t_end);
        // Binary search for the step containing t.
        let idx = self.steps.partition_point(|s| s.t1() < t).min(self.steps.len() - 1);
        self.steps[idx].eval(t, out);
    }
}

/// The stages of one step: `k[0]` must hold `f(t, y)` before a step.
pub(crate) struct Work {
    pub k: [Vec<f64>; 7],
    tmp: Vec<f64>,
    pub y1: Vec<f64>,
}

impl Work {
    pub fn new(n: usize) -> Self {
        Self { k: std::array::from_fn(|_| vec![0.0; n]), tmp: vec![0.0; n], y1: vec![0.0; n] }
    }
}

/// How a step's error is measured over the components, each scaled by `atol + rtol |y|`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum ErrorNorm {
    /// Root mean square (Hairer's choice, used by the reduced models).
    Rms,
    /// The largest component (the Euler pendulum's portraits are classified with it).
    Max,
}

/// One Dormand–Prince step from (t, y) with k[0] = f(t, y) already filled.
/// Leaves the new state in `w.y1`, f(t+h, y1) in `w.k[6]`; returns the scaled error norm.
fn dp_step<F: Fn(f64, &[f64], &mut [f64])>(f: &F, t: f64, y: &[f64], h: f64, w: &mut Work, o: &OdeOptions) -> f64 {
    let mut g = |t: f64, y: &[f64], out: &mut [f64]| {
        f(t, y, out);
        true
    };
    try_step(&mut g, t, y, h, w, o.rtol, o.atol, ErrorNorm::Rms).unwrap_or(f64::NAN)
}

/// The one Dormand–Prince 5(4) step of the crate, for right-hand sides that may fail
/// (`f` returns false: `None`). Leaves the new state in `w.y1`, f(t+h, y1) in `w.k[6]`;
/// returns the scaled error norm (≤ 1 means accept).
#[allow(clippy::too_many_arguments)]
pub(crate) fn try_step<F: FnMut(f64, &[f64], &mut [f64]) -> bool>(
    f: &mut F,
    t: f64,
    y: &[f64],
    h: f64,
    w: &mut Work,
    rtol: f64,
    atol: f64,
    norm: ErrorNorm,
) -> Option<f64> {
    let n = y.len();
    let Work { k, tmp, y1 } = w;
    macro_rules! stage {
        ($dst:expr, $c:expr, $( ($a:expr, $j:expr) ),* ) => {{
            for i in 0..n { tmp[i] = y[i] + h * (0.0 $( + $a * k[$j][i] )*); }
            let (_, rest) = k.split_at_mut($dst);
            if !f(t + $c * h, tmp, &mut rest[0]) {
                return None;
            }
        }};
    }
    stage!(1, C2, (A21, 0));
    stage!(2, C3, (A31, 0), (A32, 1));
    stage!(3, C4, (A41, 0), (A42, 1), (A43, 2));
    stage!(4, C5, (A51, 0), (A52, 1), (A53, 2), (A54, 3));
    stage!(5, 1.0, (A61, 0), (A62, 1), (A63, 2), (A64, 3), (A65, 4));
    for i in 0..n {
        y1[i] = y[i] + h * (A71 * k[0][i] + A73 * k[2][i] + A74 * k[3][i] + A75 * k[4][i] + A76 * k[5][i]);
    }
    if !f(t + h, y1, &mut k[6]) {
        return None;
    }
    let (mut sum, mut max) = (0.0, 0.0f64);
    for i in 0..n {
        let e = h * (E1 * k[0][i] + E3 * k[2][i] + E4 * k[3][i] + E5 * k[4][i] + E6 * k[5][i] + E7 * k[6][i]);
        let r = e / (atol + rtol * y[i].abs().max(y1[i].abs()));
        sum += r * r;
        max = max.max(r.abs());
    }
    let err = match norm {
        ErrorNorm::Rms => (sum / n as f64).sqrt(),
        ErrorNorm::Max => max,
    };
    (err.is_finite() && y1.iter().all(|x| x.is_finite())).then_some(err)
}

/// The next step size from an error norm (the standard safety-factor controller).
pub(crate) fn next_h(h: f64, err: f64) -> f64 {
    h * if err == 0.0 { 5.0 } else { (0.9 * err.powf(-0.2)).clamp(0.2, 5.0) }
}

fn dense_of(t: f64, y: &[f64], h: f64, w: &Work) -> DenseStep {
    let n = y.len();
    let mut rc = vec![0.0; 5 * n];
    for i in 0..n {
        let dy = w.y1[i] - y[i];
        let bspl = h * w.k[0][i] - dy;
        rc[i] = y[i];
        rc[n + i] = dy;
        rc[2 * n + i] = bspl;
        rc[3 * n + i] = dy - h * w.k[6][i] - bspl;
        rc[4 * n + i] = h * (D1 * w.k[0][i] + D3 * w.k[2][i] + D4 * w.k[3][i] + D5 * w.k[4][i] + D6 * w.k[5][i] + D7 * w.k[6][i]);
    }
    DenseStep { t0: t, h, rc }
}

/// Integrate `f` from `(t0, y0)` until `t_end` or the first event that fires.
///
/// Event times are found on the dense output by the Illinois (modified regula
/// falsi) method and then refined by secant iterations on true Dormand–Prince
/// steps from the start of the step, so the event time is accurate to the
/// integration error rather than the (lower-order) interpolation error.
pub fn integrate<F>(f: F, t0: f64, y0: &[f64], t_end: f64, events: &[Event<'_>], o: &OdeOptions) -> Result<Segment, ReducedError>
where
    F: Fn(f64, &[f64], &mut [f64]),
{
    let n = y0.len();
    if y0.iter().any(|v| !v.is_finite()) || !t0.is_finite() || !t_end.is_finite() {
        return Err(ReducedError::NonFinite { what: "initial state or time span".into() });
    }
    let mut w = Work::new(n);
    let mut y = y0.to_vec();
    let mut t = t0;
    let mut h = o.h_init.min(o.h_max).min((t_end - t0).max(0.0));
    let mut steps = Vec::new();
    let mut armed: Vec<bool> = events.iter().map(|e| e.direction.sign() * (e.g)(t, &y) < -1e-10).collect();
    let mut g_prev: Vec<f64> = events.iter().map(|e| (e.g)(t, &y)).collect();
    f(t, &y, &mut w.k[0]);
    let mut count = 0usize;
    while t < t_end {
        count += 1;
        if count > o.max_steps {
            return Err(ReducedError::Integration { t, reason: format!("more than {} steps", o.max_steps) });
        }
        h = h.min(t_end - t).min(o.h_max);
        if h <= 1e-14 * t.abs().max(1.0) {
            // Remaining span below resolution: finish here.
            break;
        }
        let err = dp_step(&f, t, &y, h, &mut w, o);
        if !err.is_finite() {
            h *= 0.25;
            if h < 1e-14 {
                return Err(ReducedError::NonFinite { what: format!("state at t = {t}") });
            }
            continue;
        }
        if err > 1.0 {
            h *= (0.9 * err.powf(-0.2)).max(0.2);
            continue;
        }
        let t1 = t + h;
        // Event check on the accepted step.
        let mut first: Option<(usize, f64)> = None;
        let mut g_new = vec![0.0; events.len()];
        for (i, e) in events.iter().enumerate() {
            g_new[i] = (e.g)(t1, &w.y1);
            let s = e.direction.sign();
            if armed[i] && s * g_prev[i] < 0.0 && s * g_new[i] >= 0.0 {
                let step = dense_of(t, &y, h, &w);
                let te = locate_on_dense(&step, &e.g, t, t1, g_prev[i], g_new[i], o.event_tol);
                if first.is_none_or(|(_, tf)| te < tf) {
                    first = Some((i, te));
                }
            }
        }
        if let Some((idx, te)) = first {
            // Refine the event on true steps from (t, y), then keep that truncated step.
            let te = refine_event(&f, &events[idx].g, t, &y, te, t1, g_prev[idx], g_new[idx], &mut w, o);
            let hh = te - t;
            f(t, &y, &mut w.k[0]);
            dp_step(&f, t, &y, hh, &mut w, o);
            steps.push(dense_of(t, &y, hh, &w));
            return Ok(Segment { steps, t_end: te, y_end: w.y1.clone(), event: Some(idx) });
        }
        steps.push(dense_of(t, &y, h, &w));
        for (i, e) in events.iter().enumerate() {
            if e.direction.sign() * g_new[i] < -1e-10 {
                armed[i] = true;
            }
        }
        g_prev = g_new;
        t = t1;
        y.copy_from_slice(&w.y1);
        let k6 = w.k[6].clone();
        w.k[0].copy_from_slice(&k6);
        h = next_h(h, err);
    }
    Ok(Segment { steps, t_end: t, y_end: y, event: None })
}

fn locate_on_dense(step: &DenseStep, g: &dyn Fn(f64, &[f64]) -> f64, mut a: f64, mut b: f64, mut ga: f64, mut gb: f64, tol: f64) -> f64 {
    let mut buf = vec![0.0; step.dim()];
    let mut side = 0i32;
    for _ in 0..200 {
        if (b - a).abs() < tol {
            break;
        }
        let c = if ga == gb { 0.5 * (a + b) } else { (a * gb - b * ga) / (gb - ga) };
        let c = c.clamp(a.min(b), a.max(b));
        step.eval(c, &mut buf);
        let gc = g(c, &buf);
        if gc == 0.0 {
            return c;
        }
        if gc.signum() == gb.signum() {
            b = c;
            gb = gc;
            if side == 1 {
                ga *= 0.5;
            }
            side = 1;
        } else {
            a = c;
            ga = gc;
            if side == -1 {
                gb *= 0.5;
            }
            side = -1;
        }
    }
    b
}

#[allow(clippy::too_many_arguments)]
fn refine_event<F: Fn(f64, &[f64], &mut [f64])>(
    f: &F,
    g: &dyn Fn(f64, &[f64]) -> f64,
    t: f64,
    y: &[f64],
    te0: f64,
    t1: f64,
    g0: f64,
    g1: f64,
    w: &mut Work,
    o: &OdeOptions,
) -> f64 {
    // Illinois iterations on true steps from (t, y), keeping a bracket [lo, hi]
    // with g(lo) on the "before" side and g(hi) on the "after" side; the
    // returned time is hi, so the event has always fired there.
    let (mut lo, mut glo, mut hi, mut ghi) = (t, g0, t1, g1);
    let eval = |tt: f64, w: &mut Work| -> f64 {
        f(t, y, &mut w.k[0]);
        dp_step(f, t, y, tt - t, w, o);
        g(tt, &w.y1)
    };
    let mut te = te0.clamp(lo, hi);
    let mut side = 0i32;
    for _ in 0..60 {
        let ge = eval(te, w);
        if ge == 0.0 || ge.signum() == ghi.signum() {
            hi = te;
            ghi = ge;
            if side == 1 {
                glo *= 0.5;
            }
            side = 1;
        } else {
            lo = te;
            glo = ge;
            if side == -1 {
                ghi *= 0.5;
            }
            side = -1;
        }
        if hi - lo < o.event_tol || ghi == 0.0 {
            break;
        }
        te = if ghi == glo { 0.5 * (lo + hi) } else { (lo * ghi - hi * glo) / (ghi - glo) };
        if !(te > lo && te < hi) {
            te = 0.5 * (lo + hi);
        }
    }
    hi
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn harmonic_oscillator_matches_closed_form() {
        let f = |_t: f64, y: &[f64], dy: &mut [f64]| {
            dy[0] = y[1];
            dy[1] = -y[0];
        };
        let seg = integrate(f, 0.0, &[1.0, 0.0], 10.0, &[], &OdeOptions::default()).unwrap();
        assert!((seg.y_end[0] - 10f64.cos()).abs() < 1e-9);
        let mut b = [0.0; 2];
        seg.eval(3.3, &mut b);
        assert!((b[0] - 3.3f64.cos()).abs() < 1e-8, "{}", b[0] - 3.3f64.cos());
    }

    #[test]
    fn event_located_at_closed_form_time() {
        // x = cos t crosses zero falling at pi/2.
        let f = |_t: f64, y: &[f64], dy: &mut [f64]| {
            dy[0] = y[1];
            dy[1] = -y[0];
        };
        let ev = [Event::new(Crossing::Falling, |_t, y: &[f64]| y[0])];
        let seg = integrate(f, 0.0, &[1.0, 0.0], 10.0, &ev, &OdeOptions::default()).unwrap();
        assert_eq!(seg.event, Some(0));
        assert!((seg.t_end - std::f64::consts::FRAC_PI_2).abs() < 1e-10);
    }
}
