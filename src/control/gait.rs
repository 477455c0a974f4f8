//! The SLIP walking reference laid onto the model's ground (thesis Sec. 5.1, 5.5.1).
//!
//! One step of the bipedal SLIP's walking limit cycle (mid-stance on one leg to
//! mid-stance on the other, [`limit_cycle::step_map`]) is repeated with the legs
//! alternating and the mass carried forward one step length per step: by the left/right
//! symmetry of the cycle this is the periodic gait exactly, without integrating the
//! (mildly unstable) cycle over many steps. What the torso controller needs at any time
//! comes out of it: the reference COM with its velocity and acceleration (Eqs. 5.44–5.45
//! take all three), which model legs are in stance and where their foot points are, and
//! each leg's vertical force, the planned double-stance shares. Pure data, no engine.

use std::sync::Mutex;

use crate::reduced::ReducedError;
use crate::reduced::limit_cycle::{self, CycleTarget, LimitCycle};
use crate::reduced::slip::{SlipEvent, SlipParams, SlipTrajectory};

/// The SLIP gait on the ground: SLIP leg 0 of step 0 is model leg `first`, its foot at
/// world x `x0`.
#[derive(Clone, Debug)]
pub struct SlipGait {
    pub cycle: LimitCycle,
    step: SlipTrajectory,
    /// Touchdown of the swing leg and lift-off of the stance leg within a step (s).
    pub touchdown_s: f64,
    pub liftoff_s: f64,
    pub x0: f64,
    pub first: usize,
}

/// The gaits last searched in this process, by parameters and speed: a search integrates
/// the SLIP many times (0.1–0.2 s), and a walk asks for its gait up to three times (its
/// duration, its start's plan and the runner).
static FOUND: Mutex<Vec<((SlipParams, u64), SlipGait)>> = Mutex::new(Vec::new());
const FOUND_KEPT: usize = 8;

/// The reference at one instant, in model legs and world coordinates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GaitSample {
    pub com: [f64; 2],
    pub vel: [f64; 2],
    pub acc: [f64; 2],
    /// World x of each model leg's foot point while it is in stance.
    pub foot: [Option<f64>; 2],
    /// Vertical force of each model leg (N; zero in swing).
    pub load: [f64; 2],
}

impl SlipGait {
    /// The walking limit cycle of `params` at `speed` (m/s), laid onto the ground.
    pub fn new(params: &SlipParams, speed: f64, first: usize, x0: f64) -> Result<SlipGait, ReducedError> {
        let key = (*params, speed.to_bits());
        let found = FOUND.lock().ok().and_then(|f| f.iter().find(|(k, _)| *k == key).map(|(_, g)| g.clone()));
        let gait = match found {
            Some(g) => g,
            None => {
                let g = SlipGait::search(params, speed)?;
                if let Ok(mut f) = FOUND.lock() {
                    if f.len() == FOUND_KEPT {
                        f.remove(0);
                    }
                    f.push((key, g.clone()));
                }
                g
            }
        };
        Ok(SlipGait { x0, first, ..gait })
    }

    /// [`SlipGait::new`] at `first` 0 and `x0` 0, searched anew.
    fn search(params: &SlipParams, speed: f64) -> Result<SlipGait, ReducedError> {
        let cycle = limit_cycle::find_limit_cycle(params, CycleTarget::Speed(speed))?;
        let step = limit_cycle::step_map(params, cycle.z)?.trajectory;
        let at = |e: SlipEvent| step.event_times(e).first().copied();
        let (Some(touchdown_s), Some(liftoff_s)) = (at(SlipEvent::Touchdown(1)), at(SlipEvent::LiftOff(0))) else {
            return Err(ReducedError::NotWalking { events: format!("{:?}", step.events) });
        };
        Ok(SlipGait { cycle, step, touchdown_s, liftoff_s, x0: 0.0, first: 0 })
    }

    pub fn period(&self) -> f64 {
        self.cycle.step_period
    }

    pub fn length(&self) -> f64 {
        self.cycle.step_length
    }

    /// Model leg playing SLIP leg `i` in step `n`.
    fn model_leg(&self, n: i64, i: usize) -> usize {
        (self.first as i64 + n + i as i64).rem_euclid(2) as usize
    }

    /// The reference at gait time `t` (s; step 0 starts at 0).
    pub fn sample(&self, t: f64) -> GaitSample {
        let (period, length) = (self.period(), self.length());
        let n = (t / period).floor();
        let tau = t - n * period;
        let mut y = [0.0; 6];
        let rec = self.step.state_at(tau, &mut y);
        let shift = self.x0 + n * length;
        let p = &self.step.params;
        let mut out = GaitSample { com: [y[0] + shift, y[1]], vel: [y[2], y[3]], acc: [0.0, -p.gravity], foot: [None; 2], load: [0.0; 2] };
        for i in 0..2 {
            if rec.contact[i] {
                let f = p.leg_force(y[0], y[1], y[4 + i]);
                let k = self.model_leg(n as i64, i);
                out.foot[k] = Some(y[4 + i] + shift);
                out.load[k] = f[1];
                out.acc[0] += f[0] / p.mass;
                out.acc[1] += f[1] / p.mass;
            }
        }
        out
    }

    /// The first touchdown of model leg `leg` after gait time `t`: `(time, foot x)`.
    pub fn next_touchdown(&self, t: f64, leg: usize) -> (f64, f64) {
        let (period, length) = (self.period(), self.length());
        let mut n = (t / period).floor() as i64 - 1;
        loop {
            let at = n as f64 * period + self.touchdown_s;
            if self.model_leg(n, 1) == leg && at > t {
                return (at, self.x0 + (n + 1) as f64 * length);
            }
            n += 1;
        }
    }

    /// The first lift-off of model leg `leg` after gait time `t`.
    pub fn next_liftoff(&self, t: f64, leg: usize) -> f64 {
        let period = self.period();
        let mut n = (t / period).floor() as i64 - 1;
        loop {
            let at = n as f64 * period + self.liftoff_s;
            if self.model_leg(n, 0) == leg && at > t {
                return at;
            }
            n += 1;
        }
    }
}

/// What a walk on the SLIP is asked for: the SLIP (its speed, leg rest length, stiffness
/// and leg spread, which set step length and timing) and where its foot point sits on
/// the model's flat foot.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct GaitSpec {
    /// Mean forward speed (m/s).
    pub speed: f64,
    /// Leg rest length, HAT COM to ground (m).
    pub rest_length: f64,
    /// Leg stiffness (N/m).
    pub stiffness: f64,
    /// Angle between the legs at touchdown (rad, the thesis's φ_SW).
    pub leg_angle: f64,
    /// The SLIP's foot point ahead of the model's ankle joint (m).
    pub foot_point: f64,
    /// Forward lean of the torso that the walk holds (rad; the torso-angle set point
    /// `θ₀ = −torso_lean`, Eq. 5.49): it carries the hips back under the HAT COM, toward the
    /// trailing foot.
    pub torso_lean: f64,
    /// Toe-down pitch of the swing foot at its landing, from flat (rad; negative lands heel
    /// first). Flat suits the gaits tested at 1 ms steps; at sub-millisecond steps the
    /// default gait needs a forefoot-first landing (0.01–0.05 rad, see `control::walk`).
    pub landing_toe_down: f64,
}

impl Default for GaitSpec {
    /// The gait `sagittal11` walks: 0.6 m/s on a stiff SLIP leg (35 kN/m; the thesis's
    /// walking SLIP has 13 kN/m, Sec. 5.3) of rest length 1.25 m with a 0.3 rad leg
    /// spread (a 0.37 m step of 0.62 s, 0.115 s of double stance, a 0.505 s swing), the
    /// foot point 95 mm ahead of the ankle (the middle of the pads is 63 mm ahead). Found
    /// by a scan of speed (0.6–1.2 m/s), stiffness, spread, rest length and foot point:
    /// softer legs lengthen the double stance and with it the hip's travel over the planted
    /// foot, past the ankle's 0.52 rad dorsiflexion; faster gaits shorten the swing.
    /// With the contact-mode damping of `Gains::walking` most neighbouring settings at 0.6
    /// and 0.8 m/s walk too (see `control::walk`).
    fn default() -> Self {
        GaitSpec { speed: 0.6, rest_length: 1.25, stiffness: 35_000.0, leg_angle: 0.3, foot_point: 0.095, torso_lean: 0.0, landing_toe_down: 0.0 }
    }
}

impl GaitSpec {
    /// The walking SLIP for a model whose HAT has mass `hat_mass`.
    pub fn slip(&self, hat_mass: f64) -> SlipParams {
        let mut p = SlipParams::thesis();
        p.mass = hat_mass;
        p.rest_length = self.rest_length;
        p.stiffness = self.stiffness;
        p.placement = crate::reduced::slip::LegPlacement::RelativeToStance { phi: self.leg_angle };
        p
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_gait_found_before_is_the_search_laid_where_asked() {
        let spec = GaitSpec::default();
        let p = spec.slip(54.24);
        let fresh = SlipGait::search(&p, spec.speed).unwrap();
        let _ = SlipGait::new(&p, spec.speed, 0, 0.0).unwrap();
        let reused = SlipGait::new(&p, spec.speed, 1, 0.5).unwrap();
        assert_eq!((reused.first, reused.x0), (1, 0.5));
        for i in 0..50 {
            let t = 2.0 * fresh.period() * i as f64 / 50.0;
            let (a, b) = (fresh.sample(t), reused.sample(t));
            assert!((b.com[0] - a.com[0] - 0.5).abs() < 1e-12 && b.com[1] == a.com[1], "t {t}");
            assert_eq!((b.vel, b.acc), (a.vel, a.acc), "t {t}");
            // The legs swap: model leg 1 plays SLIP leg 0.
            assert_eq!(b.load, [a.load[1], a.load[0]], "t {t}");
            for (got, want) in b.foot.into_iter().zip([a.foot[1], a.foot[0]]) {
                assert_eq!(got.is_some(), want.is_some(), "t {t}");
                assert!(got.zip(want).is_none_or(|(g, w)| (g - w - 0.5).abs() < 1e-12), "t {t}: {got:?} {want:?}");
            }
        }
        // Another speed is another search.
        let faster = SlipGait::new(&p, 0.7, 0, 0.0).unwrap();
        assert!((faster.length() / faster.period() - 0.7).abs() < 1e-6);
    }
}
