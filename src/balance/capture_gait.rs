//! Walking by capture-point foot placement on the linear inverted pendulum: the offsets of
//! a steady gait and the foot placement that restores them in one step.
//!
//! The capture point (Eq. 7.50 with the leg's height held, the "divergent component" of the
//! linear inverted pendulum) obeys `ξ̇ = ω (ξ − p)`, `ω = √(g/h)`, for a centre of pressure
//! `p`. A step is a single stance of `Ts` on the stance foot `p_k` (COP held there), then a
//! double stance of `Td` in which the COP travels in a straight line to the new foot
//! `p_{k+1}`. Over these two phases, in closed form:
//!
//! * single stance: `ξ(Ts) = p_k + (ξ₀ − p_k) e^{ω Ts}`;
//! * double stance: with `ṗ = (p_{k+1} − p_k)/Td`, `e = ξ − p − ṗ/ω` grows as `e^{ω t}`, so
//!   `ξ(Td) − p_{k+1} = E (ξ_td − p_k) − γ (p_{k+1} − p_k)`, `E = e^{ω Td}`,
//!   `γ = (E − 1)/(ω Td)` (γ → 1 as `Td` → 0).
//!
//! A steady walk at speed `v` steps `L = v T` forward (`T = Ts + Td`) and `±W` sideways,
//! alternating; its capture point starts each single stance at the offset `b` from the
//! stance foot, forward `b_x = γ L/(E e^{ω Ts} − 1)` and across
//! `b_y = γ d_y/(E e^{ω Ts} + 1)` (`d_y` the coming step's lateral part, so the capture
//! point lies inboard). [`LipStep::place_foot`] puts the next foot where the capture point, carried
//! through the touchdown's double stance, lands at the next step's offset: in the pendulum
//! model the gait is restored in one step whatever the speed before (deadbeat), which is
//! how a speed command, a turn or a push is taken up.
//!
//! Pure functions over horizontal vectors (world x, y); a walker rotates the step frame by
//! its heading before calling them.

use nalgebra::Vector2;

/// The timing of a step on a linear inverted pendulum.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LipStep {
    /// `√(g/h)` (1/s).
    pub omega: f64,
    /// Single stance (s).
    pub single: f64,
    /// Double stance (s), 0 for an instant transfer.
    pub double: f64,
}

impl LipStep {
    /// `E = e^{ω Td}`.
    fn e_double(&self) -> f64 {
        (self.omega * self.double).exp()
    }

    /// `γ = (E − 1)/(ω Td)`, the double stance's share of the step in the placement
    /// (1 for an instant transfer).
    pub fn gamma(&self) -> f64 {
        let x = self.omega * self.double;
        if x < 1e-9 { 1.0 } else { x.exp_m1() / x }
    }

    /// The capture point after a single stance of `t` on the COP `p`.
    pub fn after_single(&self, xi: Vector2<f64>, p: Vector2<f64>, t: f64) -> Vector2<f64> {
        p + (xi - p) * (self.omega * t).exp()
    }

    /// The capture point after the double stance whose COP goes from `from` to `to` in a
    /// straight line, beginning at `xi`.
    pub fn after_double(&self, xi: Vector2<f64>, from: Vector2<f64>, to: Vector2<f64>) -> Vector2<f64> {
        to + (xi - from) * self.e_double() - (to - from) * self.gamma()
    }

    /// Where the capture point must be at the start of that double stance for it to end
    /// at `goal` (the inverse of [`LipStep::after_double`]).
    pub fn before_double(&self, goal: Vector2<f64>, from: Vector2<f64>, to: Vector2<f64>) -> Vector2<f64> {
        from + (goal - to + (to - from) * self.gamma()) / self.e_double()
    }

    /// The capture point `t` into that double stance (`t` within `[0, Td]`):
    /// `p(t) + ṗ/ω + (ξ₀ − from − ṗ/ω) e^{ω t}`.
    pub fn during_double(&self, xi: Vector2<f64>, from: Vector2<f64>, to: Vector2<f64>, t: f64) -> Vector2<f64> {
        if self.double <= 0.0 {
            return xi;
        }
        let rate = (to - from) / self.double;
        let lead = rate / self.omega;
        from + rate * t + lead + (xi - from - lead) * (self.omega * t).exp()
    }

    /// The COP that makes the capture point's error from its reference decay at `gain`
    /// (1/s) about the planned COP: `p = p* + (1 + k/ω)(ξ − ξ*)`, since then
    /// `d(ξ − ξ*)/dt = −k (ξ − ξ*)`.
    pub fn tracking_cop(&self, planned: Vector2<f64>, xi: Vector2<f64>, reference: Vector2<f64>, gain: f64) -> Vector2<f64> {
        planned + (xi - reference) * (1.0 + gain / self.omega)
    }

    /// The capture point after `duration` under the COP `cop(t, ξ)` (held over each of
    /// `substeps` pieces, each piece exact): a prediction through a clamped feedback.
    pub fn predict(
        &self,
        xi: Vector2<f64>,
        duration: f64,
        substeps: usize,
        cop: impl Fn(f64, Vector2<f64>) -> Vector2<f64>,
    ) -> Vector2<f64> {
        let n = substeps.max(1);
        let h = duration.max(0.0) / n as f64;
        (0..n).fold(xi, |x, i| self.after_single(x, cop(i as f64 * h, x), h))
    }

    /// The steady gait's capture-point offset from the stance foot at the start of its
    /// single stance, for a coming step `d` (stance foot → next foot) whose forward part
    /// repeats and whose lateral part alternates in sign, in the step's own frame (x
    /// forward, y left).
    pub fn steady_offset(&self, d: Vector2<f64>) -> Vector2<f64> {
        let grow = self.e_double() * (self.omega * self.single).exp();
        let g = self.gamma();
        Vector2::new(g * d.x / (grow - 1.0), g * d.y / (grow + 1.0))
    }

    /// The next foot (world) such that the capture point, `xi_td` at touchdown over the
    /// stance foot `stance`, starts the next single stance at `offset` from it.
    pub fn place_foot(&self, xi_td: Vector2<f64>, stance: Vector2<f64>, offset: Vector2<f64>) -> Vector2<f64> {
        stance + ((xi_td - stance) * self.e_double() - offset) / self.gamma()
    }

    /// The constant COP that takes the capture point from `xi` to `goal` in time `t` (a
    /// double stance's weight shift): `p = (goal − ξ e^{ωt})/(1 − e^{ωt})`.
    pub fn cop_toward(&self, xi: Vector2<f64>, goal: Vector2<f64>, t: f64) -> Vector2<f64> {
        let g = (self.omega * t.max(1e-3)).exp();
        (goal - xi * g) / (1.0 - g)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The capture point of a pendulum whose COP follows `cop(t)` for `t` (RK4, 0.1 ms):
    /// an integration independent of the closed forms.
    fn integrate(s: &LipStep, xi: Vector2<f64>, t: f64, cop: impl Fn(f64) -> Vector2<f64>) -> Vector2<f64> {
        let n = (t / 1e-4).ceil().max(1.0) as usize;
        let h = t / n as f64;
        let f = |tt: f64, x: Vector2<f64>| (x - cop(tt)) * s.omega;
        let mut x = xi;
        for i in 0..n {
            let tt = i as f64 * h;
            let k1 = f(tt, x);
            let k2 = f(tt + h / 2.0, x + k1 * (h / 2.0));
            let k3 = f(tt + h / 2.0, x + k2 * (h / 2.0));
            let k4 = f(tt + h, x + k3 * h);
            x += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
        }
        x
    }

    const STEP: LipStep = LipStep { omega: 3.3, single: 0.5, double: 0.12 };

    #[test]
    fn the_closed_forms_match_an_integrated_pendulum() {
        let (xi, a, b) = (Vector2::new(0.05, -0.04), Vector2::new(0.0, 0.09), Vector2::new(0.6, -0.09));
        let single = integrate(&STEP, xi, STEP.single, |_| a);
        assert!((single - STEP.after_single(xi, a, STEP.single)).norm() < 1e-9);
        let double = integrate(&STEP, xi, STEP.double, |t| a + (b - a) * (t / STEP.double));
        assert!((double - STEP.after_double(xi, a, b)).norm() < 1e-9);
        let part = integrate(&STEP, xi, 0.05, |t| a + (b - a) * (t / STEP.double));
        assert!((part - STEP.during_double(xi, a, b, 0.05)).norm() < 1e-9);
        assert!((STEP.during_double(xi, a, b, STEP.double) - double).norm() < 1e-9);
        assert!((STEP.before_double(double, a, b) - xi).norm() < 1e-12);
        let goal = Vector2::new(0.02, 0.07);
        let p = STEP.cop_toward(xi, goal, 0.4);
        assert!((integrate(&STEP, xi, 0.4, |_| p) - goal).norm() < 1e-9);
    }

    /// Steps of the pendulum with the placement rule, integrated; returns the feet.
    fn walk(s: &LipStep, mut xi: Vector2<f64>, mut foot: Vector2<f64>, steps: usize, length: f64, width: f64) -> Vec<Vector2<f64>> {
        let mut feet = vec![foot];
        let mut lateral = -width; // the first stance foot is the left one: it steps right
        for _ in 0..steps {
            let p = foot;
            xi = integrate(s, xi, s.single, |_| p);
            let next = s.place_foot(xi, foot, s.steady_offset(Vector2::new(length, -lateral)));
            if s.double > 0.0 {
                xi = integrate(s, xi, s.double, |t| p + (next - p) * (t / s.double));
            }
            foot = next;
            feet.push(foot);
            lateral = -lateral;
        }
        feet
    }

    #[test]
    fn a_steady_offset_repeats_its_step() {
        let (l, w) = (0.62, 0.18);
        for s in [STEP, LipStep { double: 0.0, ..STEP }, LipStep { omega: 3.0, single: 0.7, double: 0.2 }] {
            let b = s.steady_offset(Vector2::new(l, -w));
            let foot = Vector2::new(0.0, w / 2.0);
            let feet = walk(&s, foot + b, foot, 6, l, w);
            for (i, pair) in feet.windows(2).enumerate() {
                let d = pair[1] - pair[0];
                let lateral = if i % 2 == 0 { -w } else { w };
                assert!((d.x - l).abs() < 1e-6 && (d.y - lateral).abs() < 1e-6, "{s:?} step {i}: {d:?}");
            }
        }
    }

    #[test]
    fn one_placement_restores_the_gait_after_any_start() {
        // A capture point far off the steady offset (a push, a speed change): the step
        // after the first placement is the steady step.
        let (l, w) = (0.5, 0.18);
        let foot = Vector2::new(0.0, w / 2.0);
        for kick in [Vector2::new(0.15, 0.0), Vector2::new(-0.05, 0.06), Vector2::new(0.0, -0.08)] {
            let b = STEP.steady_offset(Vector2::new(l, -w));
            let feet = walk(&STEP, foot + b + kick, foot, 4, l, w);
            for (i, pair) in feet.windows(2).enumerate().skip(1) {
                let d = pair[1] - pair[0];
                let lateral = if i % 2 == 0 { -w } else { w };
                assert!((d.x - l).abs() < 1e-6 && (d.y - lateral).abs() < 1e-6, "kick {kick:?} step {i}: {d:?}");
            }
        }
    }

    #[test]
    fn a_tracking_cop_makes_the_error_decay_at_its_gain() {
        // Reference: the pendulum on a fixed COP; the tracked one starts 3 cm off.
        let (p, xi0) = (Vector2::new(0.0, 0.09), Vector2::new(0.04, 0.06));
        let reference = |t: f64| STEP.after_single(xi0, p, t);
        let start = xi0 + Vector2::new(0.03, -0.01);
        let gain = 6.0;
        let cop = |t: f64, x: Vector2<f64>| STEP.tracking_cop(p, x, reference(t), gain);
        let (t, fine) = (0.3, STEP.predict(start, 0.3, 3000, cop));
        let want = (start - xi0) * (-gain * t).exp();
        assert!((fine - reference(t) - want).norm() < 1e-4, "{:?} vs {want:?}", fine - reference(t));
    }

    #[test]
    fn an_instant_transfer_places_the_foot_behind_the_capture_point() {
        let s = LipStep { double: 0.0, ..STEP };
        let (xi, stance, b) = (Vector2::new(0.7, 0.02), Vector2::new(0.1, 0.09), Vector2::new(0.03, 0.01));
        assert!((s.place_foot(xi, stance, b) - (xi - b)).norm() < 1e-12);
        assert_eq!(s.gamma(), 1.0);
    }
}
