//! Stopping a walk in one double stance, on a step placed by the foot placement estimator,
//! by the capture point of a linear inverted pendulum (gait termination). Pure functions
//! and plain data, no engine.
//!
//! At the stopping step's touchdown the reference leaves the SLIP. The body stays the
//! SLIP's point mass (the HAT COM) at a constant height `z`, its ground force passing
//! through a centre of pressure `p` that the controller chooses: `ẍ = ω² (x − p)`,
//! `ω = √(g/z)`. The capture point (divergent component of motion) `ξ = x + ẋ/ω` obeys
//! `ξ̇ = ω (ξ − p)`: the body comes to rest over `p` exactly when `ξ = p`, and with the
//! COP anywhere else `ξ` runs away from it. So the stop is a loop on `ξ`:
//!
//! - **[`CaptureStop`]**, each control step: the COP that drives `ξ` to its target,
//!   `p = ξ + (k (ξ − ξ*) − ξ̇*)/ω` (then `ξ̇ = ξ̇* − k (ξ − ξ*)`). The COP is split
//!   between the feet by the lever rule between their centres; the leading foot's share
//!   of the vertical load rises from the SLIP's zero at touchdown no faster than over
//!   `handover_s`, and the COP is kept where that split and each foot's own COP range can
//!   put it. The target starts where the capture point will be after the hand-over
//!   (below), kept between the two feet's centres, and once the body has settled there it
//!   glides by minimum jerk to the middle of the feet, to stand on both.
//! - **[`handover_capture`]**: where `ξ` ends if the COP moves from the SLIP's (its
//!   trailing foot point) onto the leading foot by minimum jerk in `handover_s`. `ξ` runs
//!   on during the hand-over, so the stopping step is placed with its foot's centre there
//!   (longer than a walking step), and the loop's first target is this point again,
//!   computed from the state at the touchdown (a foot that lands early or short leaves the
//!   capture point behind its centre).
//!
//! - **[`fpe_after_handover`]** places the stopping step by the thesis's foot placement
//!   estimator (Eqs. 6.1–6.9, [`crate::balance::fpe`]) of the SLIP mass as a rigid body,
//!   the choice of stopping step: the FPE assumes the support moves to the new
//!   foot at once, so it is evaluated at the state the pendulum reaches after the same
//!   hand-over (a fixed point, as above). At the default gait it lands 7 mm short of the
//!   hand-over capture point ([`StopPlacement`] chooses; the loop is the same).
//!
//! The planned shares ask the feet for the COP the deceleration needs: shares that
//! disagree with it drive one foot onto its toe or heel (a stop that followed an
//! open-loop deceleration to rest behind an FPE step, tried first, see `control::walk`).

use super::swing::min_jerk;
use super::{ControlError, Result};
use crate::balance::fpe::solve_planar_fpe;
use crate::balance::{FpeOptions, PlanarState};

/// Where the stopping step puts its foot's centre (also `gaitlab walk --stop-at`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum StopPlacement {
    /// At the foot placement estimator (Eqs. 6.1–6.9) of the SLIP mass, evaluated for the
    /// hand-over ([`fpe_after_handover`]), or at the hand-over capture point where Eq. 6.8
    /// has no root.
    Fpe,
    /// At the capture point after the hand-over ([`handover_capture`]).
    CapturePoint,
}

/// Timing and gain of a stop.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct StopParams {
    /// How the stopping step is placed.
    pub placement: StopPlacement,
    /// Shortest hand-over of the vertical load to the leading foot (s).
    pub handover_s: f64,
    /// Time over the leading foot before the shift to both feet (s).
    pub settle_s: f64,
    /// Shift of the capture point to the middle of the feet (s).
    pub shift_s: f64,
    /// Rate at which the capture point converges to its target (1/s).
    pub gain: f64,
    pub gravity: f64,
}

impl Default for StopParams {
    /// A 50 ms hand-over and `k = 3/s`: with them the default walk stops standing after
    /// every step count tried (2–16); with 80 ms and `k = 2/s` one of them fell, and 120 ms
    /// lost more (see `control::walk`).
    fn default() -> Self {
        StopParams { placement: StopPlacement::Fpe, handover_s: 0.05, settle_s: 1.2, shift_s: 1.0, gain: 3.0, gravity: crate::sim::GRAVITY }
    }
}

impl StopParams {
    fn validated(self) -> Result<Self> {
        let options = [
            ("stop handover_s", self.handover_s),
            ("stop settle_s", self.settle_s),
            ("stop shift_s", self.shift_s),
            ("stop gain", self.gain),
            ("gravity", self.gravity),
        ];
        super::require_positive(&options, "a finite value above 0")?;
        Ok(self)
    }

    /// From the stop's start to the end of the shift (s).
    pub fn duration(&self) -> f64 {
        self.handover_s + self.settle_s + self.shift_s
    }
}

/// The capture point `ξ = x + ẋ/ω` of a linear inverted pendulum.
pub fn capture_point(x: f64, v: f64, omega: f64) -> f64 {
    x + v / omega
}

/// The pendulum `ẍ = ω² (x − p(t))` from `(x0, v0)` over `duration` in `n` RK4 steps:
/// `(x, ẋ)` at every step, the start included.
pub(super) fn pendulum_rk4(w2: f64, x0: f64, v0: f64, duration: f64, n: usize, cop: impl Fn(f64) -> f64) -> Vec<[f64; 2]> {
    let h = duration / n as f64;
    let acc = |t: f64, x: f64| w2 * (x - cop(t));
    let (mut x, mut v) = (x0, v0);
    let mut out = Vec::with_capacity(n + 1);
    out.push([x, v]);
    for i in 0..n {
        let t = i as f64 * h;
        let (k1x, k1v) = (v, acc(t, x));
        let (k2x, k2v) = (v + 0.5 * h * k1v, acc(t + 0.5 * h, x + 0.5 * h * k1x));
        let (k3x, k3v) = (v + 0.5 * h * k2v, acc(t + 0.5 * h, x + 0.5 * h * k2x));
        let (k4x, k4v) = (v + h * k3v, acc(t + h, x + h * k3x));
        x += h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
        v += h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
        out.push([x, v]);
    }
    out
}

/// The point mass where a stop starts: `[x, z]`, `[ẋ, ż]`, `[ẍ, z̈]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MassState {
    pub pos: [f64; 2],
    pub vel: [f64; 2],
    pub acc: [f64; 2],
}

/// A hand-over from `start`: the COP moves from the start's own, `x − z ẍ/(g + z̈)`, onto a
/// foot by minimum jerk over `duration` while the pendulum runs on at the start's height.
struct Handover {
    start: MassState,
    cop0: f64,
    w2: f64,
    duration: f64,
}

impl Handover {
    /// An error unless the mass is above the ground and pressing on it.
    fn new(start: MassState, duration: f64, gravity: f64) -> Result<Handover> {
        let [x0, z] = start.pos;
        let support = gravity + start.acc[1];
        if !(z > 0.0 && support > 0.0 && duration > 0.0) || start.pos.iter().chain(&start.vel).chain(&start.acc).any(|v| !v.is_finite()) {
            return Err(ControlError::Model(format!(
                "stop: the mass must be above the ground and pressing on it (z = {z}, g + z̈ = {support}, hand-over {duration} s)"
            )));
        }
        Ok(Handover { start, cop0: x0 - z * start.acc[0] / support, w2: gravity / z, duration })
    }

    /// `(x, ẋ)` at the end of the hand-over onto a foot at `foot`.
    fn end(&self, foot: f64) -> [f64; 2] {
        let (p0, t) = (self.cop0, self.duration);
        let path = pendulum_rk4(self.w2, self.start.pos[0], self.start.vel[0], t, 400, |s| p0 + (foot - p0) * min_jerk(s / t).0);
        *path.last().expect("integrated")
    }
}

/// The COP `p_f` at which a linear inverted pendulum at the start's height comes to rest
/// when its COP moves there from the start's own, `x − z ẍ/(g + z̈)`, by minimum jerk over
/// `handover_s`: the capture point at the end of that hand-over. `ξ(T)` is affine in
/// `p_f`, so two RK4 integrations give it.
pub fn handover_capture(start: MassState, handover_s: f64, gravity: f64) -> Result<f64> {
    let h = Handover::new(start, handover_s, gravity)?;
    let xi_end = |pf: f64| {
        let [x, v] = h.end(pf);
        capture_point(x, v, h.w2.sqrt())
    };
    let (a, slope) = (xi_end(0.0), xi_end(1.0) - xi_end(0.0));
    // ξ(T) = a + slope p_f = p_f; the slope is negative (a COP further ahead holds ξ back).
    Ok(a / (1.0 - slope))
}

/// Where a rigid body of `mass` and pitch `inertia` about its COM, moving as `state` (the
/// torso upright and not turning), comes to rest upright over a rigid leg placed now: the
/// planar foot placement estimator (thesis Eqs. 6.1–6.9), world x. `None` where Eq. 6.8
/// has no root within reach.
pub fn fpe_step(state: MassState, mass: f64, inertia: f64, gravity: f64) -> Result<Option<f64>> {
    let body = PlanarState { mass, inertia, height: state.pos[1], vx: state.vel[0], vz: state.vel[1], spin: 0.0, gravity };
    let outcome =
        solve_planar_fpe(&body, &FpeOptions::default()).map_err(|e| ControlError::Model(format!("stop: foot placement estimator: {e}")))?;
    Ok(outcome.step().map(|f| state.pos[0] + f.x))
}

/// [`fpe_step`] for a support that moves onto the new foot over `handover_s` instead of at
/// once (Eq. 6.1's impact): the FPE of the state the pendulum reaches at the end of the
/// hand-over, its COP moving from the start's own onto that foot by minimum jerk and its
/// height held, as in the stop. The foot centre `c` is the fixed point
/// `c = x(T; c) + X_FPE(ẋ(T; c))`, found by iteration (`x(T)` and `ẋ(T)` depend on `c`
/// only through the hand-over, weakly).
pub fn fpe_after_handover(start: MassState, handover_s: f64, mass: f64, inertia: f64, gravity: f64) -> Result<Option<f64>> {
    let h = Handover::new(start, handover_s, gravity)?;
    let z = start.pos[1];
    let Some(mut c) = fpe_step(start, mass, inertia, gravity)? else { return Ok(None) };
    for _ in 0..50 {
        let [x, v] = h.end(c);
        let Some(next) = fpe_step(MassState { pos: [x, z], vel: [v, 0.0], acc: [0.0; 2] }, mass, inertia, gravity)? else {
            return Ok(None);
        };
        if (next - c).abs() < 1e-9 {
            return Ok(Some(next));
        }
        c = next;
    }
    Ok(Some(c))
}

/// The closed-loop stop on two feet (see the module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct CaptureStop {
    pub params: StopParams,
    /// Centres of the trailing and leading feet (world x): the lever-rule anchors.
    pub trail_centre: f64,
    pub lead_centre: f64,
    /// How far a foot's own COP may sit from its centre (m).
    pub half_foot: f64,
    /// The HAT COM height held during the stop (m).
    pub height: f64,
    /// The capture point's first target (world x).
    pub rest: f64,
    /// When the stop started (s).
    pub t0: f64,
    /// The leading foot's current share of the vertical load.
    pub share: f64,
}

/// What [`CaptureStop::command`] asks of the torso controller, and why.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct CaptureCommand {
    /// Commanded horizontal acceleration of the HAT COM, `ω² (x − p)`.
    pub acc_x: f64,
    /// The leading foot's planned share of the vertical load.
    pub lead_share: f64,
    /// The COP the command needs (world x).
    pub cop: f64,
    pub capture_point: f64,
    pub target: f64,
}

impl CaptureStop {
    /// A stop starting at `t0` on feet centred at `trail_centre` and `lead_centre`, the
    /// body held at `height`, the leading foot still unloaded, the capture point sent first
    /// to `rest` (kept between the feet's centres).
    pub fn new(
        params: StopParams,
        trail_centre: f64,
        lead_centre: f64,
        half_foot: f64,
        height: f64,
        t0: f64,
        rest: f64,
    ) -> Result<CaptureStop> {
        let params = params.validated()?;
        if !((lead_centre - trail_centre).abs() > 1e-3 && half_foot >= 0.0 && height > 0.0 && rest.is_finite()) {
            return Err(ControlError::Model(format!(
                "stop: feet at {trail_centre} and {lead_centre}, half foot {half_foot}, height {height}, rest {rest}"
            )));
        }
        let rest = rest.clamp(trail_centre.min(lead_centre), trail_centre.max(lead_centre));
        Ok(CaptureStop { params, trail_centre, lead_centre, half_foot, height, rest, t0, share: 0.0 })
    }

    pub fn omega(&self) -> f64 {
        (self.params.gravity / self.height).sqrt()
    }

    /// The capture point's target at time `t` and its rate.
    pub fn target(&self, t: f64) -> (f64, f64) {
        let p = &self.params;
        let mid = 0.5 * (self.trail_centre + self.lead_centre);
        let (b, db, _) = min_jerk((t - self.t0 - p.handover_s - p.settle_s) / p.shift_s);
        (self.rest + (mid - self.rest) * b, (mid - self.rest) * db / p.shift_s)
    }

    /// One control step at `t` from the measured HAT COM position `x` and velocity `v`;
    /// `dt` limits the share's change.
    pub fn command(&mut self, t: f64, x: f64, v: f64, dt: f64) -> CaptureCommand {
        let w = self.omega();
        let xi = capture_point(x, v, w);
        let (target, rate) = self.target(t);
        let want = xi + (self.params.gain * (xi - target) - rate) / w;
        let span = self.lead_centre - self.trail_centre;
        let wanted_share = ((want - self.trail_centre) / span).clamp(0.0, 1.0);
        let most = dt / self.params.handover_s;
        self.share += (wanted_share - self.share).clamp(-most, most);
        let split = self.trail_centre + self.share * span;
        let cop = want.clamp(split - self.half_foot, split + self.half_foot);
        CaptureCommand { acc_x: w * w * (x - cop), lead_share: self.share, cop, capture_point: xi, target }
    }
}
