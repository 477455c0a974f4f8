//! Where a walking step lands (`Walker3d::place`): the capture point carried to
//! touchdown through the ankle's clamped feedback and placed so that the next single stance
//! begins at the steady gait's offset (stopping: midway between the feet), taken sooner when
//! it would land out of reach, then clamped for self-collision and reach across the step's
//! own direction.

use nalgebra::Vector2;

use super::super::stance::clamp_to_polygon;
use super::{Walker3d, rotate, side, wrap_angle};
use crate::balance::capture_gait::LipStep;

impl Walker3d {
    /// The target of `foot` and its touchdown time, now `t` with touchdown planned at
    /// `end` (the single stance begun at `t0`, its capture-point reference from `xi0`): the
    /// capture point `xi`, carried to touchdown through the ankle's clamped feedback, then
    /// placed so that the next stance begins at its steady offset (or, stopping, midway
    /// between the feet). A step that would land beyond [`WalkParams::early_step`] of the
    /// reach is taken sooner, when the capture point has run less far (not sooner than
    /// [`MIN_SWING_LEFT`] from now).
    #[allow(clippy::too_many_arguments)]
    pub(super) fn place(
        &self,
        foot: usize,
        xi: Vector2<f64>,
        t: f64,
        end: f64,
        t0: f64,
        xi0: [f64; 2],
        last: bool,
        timing: &LipStep,
    ) -> ([f64; 2], f64) {
        let p = &self.params.swing;
        let stance = self.planted[1 - foot].centroid;
        // The clamps' frame: midway between the stance foot's yaw and the landing's (the
        // heading at touchdown). In a turn the heading frame of now is turned from the
        // step's own direction, and across it a curve's inner step looks narrower than it
        // is by about (step length)² × turn rate / (2 × speed): 7 cm at 1.0 m/s and 20°/s.
        let landing_yaw = self.heading + self.walking.turn_rate * (end - t + timing.double);
        let planted_yaw = self.planted[1 - foot].yaw;
        let frame = planted_yaw + 0.5 * wrap_angle(landing_yaw - planted_yaw);
        let step = |remaining: f64| rotate(-frame, self.wanted_step(foot, xi, remaining, t - t0, xi0, last, timing) - stance);
        let mut end = end;
        let mut d = step((end - t).max(0.0));
        let far = self.params.early_step * p.max_reach;
        if !last && d.norm() > far && end - t > MIN_SWING_LEFT {
            // The step grows with the time left: bisect for the time that lands it at `far`.
            let (mut lo, mut hi) = (MIN_SWING_LEFT, end - t);
            if step(lo).norm() < far {
                for _ in 0..20 {
                    let mid = 0.5 * (lo + hi);
                    if step(mid).norm() > far { hi = mid } else { lo = mid }
                }
            }
            end = t + lo;
            d = step(lo);
        }
        // The swing foot stays on its own side of the stance foot (self-collision), within
        // reach.
        if side(foot) * d.y < p.min_width {
            d.y = side(foot) * p.min_width;
        }
        if d.norm() > p.max_reach {
            d *= p.max_reach / d.norm();
        }
        let g = stance + rotate(frame, d);
        ([g.x, g.y], end)
    }

    /// Where `foot` should land (world, before the clamps) with `remaining` of single
    /// stance left, `elapsed` into it.
    #[allow(clippy::too_many_arguments)]
    fn wanted_step(
        &self,
        foot: usize,
        xi: Vector2<f64>,
        remaining: f64,
        elapsed: f64,
        xi0: [f64; 2],
        last: bool,
        timing: &LipStep,
    ) -> Vector2<f64> {
        let stance = self.planted[1 - foot].centroid;
        let polygon = &self.planted[1 - foot].polygon;
        let xi0 = Vector2::new(xi0[0], xi0[1]);
        let xi_td = timing.predict(xi, remaining, 10, |tau, x| {
            let cop = self.tracking_cop(timing, stance, x, timing.after_single(xi0, stance, elapsed + tau));
            let c = clamp_to_polygon([cop.x, cop.y], polygon);
            Vector2::new(c[0], c[1])
        });
        if last {
            // The capture point midway between the feet: the stance controller can then
            // hold it still.
            stance + (xi_td - stance) * 2.0
        } else {
            let offset = rotate(self.heading, timing.steady_offset(self.step_of(foot, timing)));
            timing.place_foot(xi_td, stance, offset)
        }
    }
}

/// The shortest single stance left when a step is taken sooner (s): the swing leg's time
/// to reach the ground.
pub const MIN_SWING_LEFT: f64 = 0.12;
