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
//!
//! A change of gait ([`SlipGait::then`]) walks each later step on its own cycle. Every
//! step begins on the section (the mass over its stance foot), so the position along the
//! ground joins up; the cycles' section heights, velocities and accelerations differ, and
//! each step that begins on a new cycle carries the difference from the step before and
//! lets it go over the step (a quintic: zero, with its rate and acceleration, at the
//! step's end), so the reference stays twice differentiable. The SLIP is conservative, so
//! no SLIP motion joins two cycles of different energy; the joined reference is the
//! nearest to one.

use std::sync::{Arc, Mutex};

use crate::reduced::ReducedError;
use crate::reduced::human_gait;
use crate::reduced::limit_cycle::{self, CycleTarget, LimitCycle};
use crate::reduced::slip::{SlipEvent, SlipParams, SlipTrajectory};

/// One step of a walking limit cycle: mid-stance on SLIP leg 0 to mid-stance on leg 1.
#[derive(Clone, Debug)]
pub struct CycleStep {
    pub cycle: LimitCycle,
    trajectory: SlipTrajectory,
    /// Touchdown of the swing leg and lift-off of the stance leg within the step (s).
    pub touchdown_s: f64,
    pub liftoff_s: f64,
}

/// What a step that begins on a new cycle carries from the step before: the previous
/// cycle's state at its step's end less this cycle's at its start (x, z), as position,
/// velocity and acceleration.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct Carried {
    pos: [f64; 2],
    vel: [f64; 2],
    acc: [f64; 2],
}

/// One of steps 1, 2, … of a changed gait.
#[derive(Clone, Debug)]
struct Later {
    cycle: Arc<CycleStep>,
    /// What it carries over, if it begins a new cycle.
    carried: Option<Carried>,
    /// Its start time and stance foot x (before the shift by `x0`).
    start: (f64, f64),
}

/// The SLIP gait on the ground: SLIP leg 0 of step 0 is model leg `first`, its foot at
/// world x `x0`.
#[derive(Clone, Debug)]
pub struct SlipGait {
    /// The cycle of step 0 and of every step before it.
    pub base: CycleStep,
    /// Steps 1, 2, … of a change, the last one's cycle walked on after them; empty for a
    /// periodic gait.
    later: Vec<Later>,
    pub x0: f64,
    pub first: usize,
}

/// The cycles last searched in this process, by parameters and speed: a search integrates
/// the SLIP many times (0.1–0.2 s), and a walk asks for its gait up to three times (its
/// duration, its start's plan and the runner).
static FOUND: Mutex<Vec<(CycleKey, CycleStep)>> = Mutex::new(Vec::new());
/// Parameters, speed and the section point a search began from (a continuation can find
/// another family of cycles than the grid search).
type CycleKey = (SlipParams, u64, Option<[u64; 3]>);
const FOUND_KEPT: usize = 16;

/// The reference at one instant, in model legs and world coordinates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GaitSample {
    pub com: [f64; 2],
    pub vel: [f64; 2],
    pub acc: [f64; 2],
    /// World x of each model leg's foot point while it is in stance: where its contact
    /// is at its mid-stance, so a rolling contact's foot stays put.
    pub foot: [Option<f64>; 2],
    /// World x of each stance leg's contact point (its centre of pressure), which rolls
    /// from behind the foot point to ahead of it on a roller-foot SLIP and is the foot
    /// point on a point-foot one.
    pub cop: [Option<f64>; 2],
    /// Vertical force of each model leg (N; zero in swing).
    pub load: [f64; 2],
}

impl CycleStep {
    /// The walking limit cycle of `params` at `speed` (m/s), from this process's last
    /// searches if it is among them, else searched from the section point `near` if given.
    fn of(params: &SlipParams, speed: f64, near: Option<[f64; 3]>) -> Result<CycleStep, ReducedError> {
        let key = (*params, speed.to_bits(), near.map(|z| z.map(f64::to_bits)));
        if let Some(c) = FOUND.lock().ok().and_then(|f| f.iter().find(|(k, _)| *k == key).map(|(_, c)| c.clone())) {
            return Ok(c);
        }
        let c = CycleStep::search(params, speed, near)?;
        if let Ok(mut f) = FOUND.lock() {
            if f.len() == FOUND_KEPT {
                f.remove(0);
            }
            f.push((key, c.clone()));
        }
        Ok(c)
    }

    fn search(params: &SlipParams, speed: f64, near: Option<[f64; 3]>) -> Result<CycleStep, ReducedError> {
        let target = CycleTarget::Speed(speed);
        let cycle = match near {
            Some(z) => limit_cycle::find_limit_cycle_near(params, target, z)?,
            None => limit_cycle::find_limit_cycle(params, target)?,
        };
        let trajectory = limit_cycle::step_map(params, cycle.z)?.trajectory;
        let at = |e: SlipEvent| trajectory.event_times(e).first().copied();
        let (Some(touchdown_s), Some(liftoff_s)) = (at(SlipEvent::Touchdown(1)), at(SlipEvent::LiftOff(0))) else {
            return Err(ReducedError::NotWalking { events: format!("{:?}", trajectory.events) });
        };
        Ok(CycleStep { cycle, trajectory, touchdown_s, liftoff_s })
    }

    pub fn period(&self) -> f64 {
        self.cycle.step_period
    }

    pub fn length(&self) -> f64 {
        self.cycle.step_length
    }

    /// The step at `tau` (s from its start), in SLIP legs, x from the stance foot.
    fn local(&self, tau: f64) -> GaitSample {
        let mut y = [0.0; 6];
        let rec = self.trajectory.state_at(tau, &mut y);
        let p = &self.trajectory.params;
        let mut out =
            GaitSample { com: [y[0], y[1]], vel: [y[2], y[3]], acc: [0.0, -p.gravity], foot: [None; 2], cop: [None; 2], load: [0.0; 2] };
        // Leg 0 is at mid-stance at the step's start (x = 0), leg 1 at its end.
        let anchor = [0.0, self.length()];
        for i in 0..2 {
            if rec.contact[i] {
                let f = p.leg_force(y[0], y[1], y[4 + i]);
                out.foot[i] = Some(anchor[i]);
                out.cop[i] = Some(y[4 + i]);
                out.load[i] = f[1];
                out.acc[0] += f[0] / p.mass;
                out.acc[1] += f[1] / p.mass;
            }
        }
        out
    }

    /// What a step on `self` carries when the step before walked on `before`.
    fn carried_from(&self, before: &CycleStep) -> Carried {
        let (end, start) = (before.local(before.period()), self.local(0.0));
        let end_x = end.com[0] - before.length();
        Carried {
            pos: [end_x - start.com[0], end.com[1] - start.com[1]],
            vel: [0, 1].map(|j| end.vel[j] - start.vel[j]),
            acc: [0, 1].map(|j| end.acc[j] - start.acc[j]),
        }
    }
}

/// The quintic that starts at `(p, v, a)` and is at rest at zero after `period`:
/// `(position, velocity, acceleration)` at `tau`.
fn let_go(p: f64, v: f64, a: f64, period: f64, tau: f64) -> [f64; 3] {
    let s = (tau / period).clamp(0.0, 1.0);
    let (s2, s3, s4, s5) = (s * s, s * s * s, s.powi(4), s.powi(5));
    // Hermite bases: value, slope and curvature one at s = 0, all three zero at s = 1.
    let h = [1.0 - 10.0 * s3 + 15.0 * s4 - 6.0 * s5, s - 6.0 * s3 + 8.0 * s4 - 3.0 * s5, 0.5 * (s2 - 3.0 * s3 + 3.0 * s4 - s5)];
    let dh =
        [-30.0 * s2 + 60.0 * s3 - 30.0 * s4, 1.0 - 18.0 * s2 + 32.0 * s3 - 15.0 * s4, 0.5 * (2.0 * s - 9.0 * s2 + 12.0 * s3 - 5.0 * s4)];
    let ddh = [-60.0 * s + 180.0 * s2 - 120.0 * s3, -36.0 * s + 96.0 * s2 - 60.0 * s3, 0.5 * (2.0 - 18.0 * s + 36.0 * s2 - 20.0 * s3)];
    let w = [p, v * period, a * period * period];
    let dot = |b: [f64; 3]| b[0] * w[0] + b[1] * w[1] + b[2] * w[2];
    [dot(h), dot(dh) / period, dot(ddh) / (period * period)]
}

impl SlipGait {
    /// The walking limit cycle of `params` at `speed` (m/s), laid onto the ground.
    pub fn new(params: &SlipParams, speed: f64, first: usize, x0: f64) -> Result<SlipGait, ReducedError> {
        Ok(SlipGait { base: CycleStep::of(params, speed, None)?, later: Vec::new(), x0, first })
    }

    /// This gait changed (any earlier change replaced): steps 1, 2, … walk on the limit
    /// cycles of these `(params, speed)` in turn, and the last goes on. Each cycle is
    /// searched from the one before it (the grid search if that fails), so a change in
    /// small steps keeps to one family of cycles where it can.
    pub fn then(self, cycles: &[(SlipParams, f64)]) -> Result<SlipGait, ReducedError> {
        self.changed_after(0, cycles)
    }

    /// This gait with steps up to `max(n, 0)` kept and the steps after on these cycles in
    /// turn, as [`SlipGait::then`]: a change of gait during a walk.
    pub fn changed_after(mut self, n: i64, cycles: &[(SlipParams, f64)]) -> Result<SlipGait, ReducedError> {
        let keep = n.max(0) as usize;
        self.later.truncate(keep);
        while self.later.len() < keep {
            let cycle = self.later.last().map_or_else(|| Arc::new(self.base.clone()), |l| l.cycle.clone());
            let start = self.next_start();
            self.later.push(Later { cycle, carried: None, start });
        }
        for (params, speed) in cycles {
            let before = self.last();
            let c = CycleStep::of(params, *speed, Some(before.cycle.z))?;
            let carried = Some(c.carried_from(before));
            let start = self.next_start();
            self.later.push(Later { cycle: Arc::new(c), carried, start });
        }
        Ok(self)
    }

    /// Start time and stance foot x of the step after the last of `later`.
    fn next_start(&self) -> (f64, f64) {
        self.later.last().map_or((self.base.period(), self.base.length()), |l| (l.start.0 + l.cycle.period(), l.start.1 + l.cycle.length()))
    }

    /// Step period and length of step 0's cycle: of every step for a periodic gait, of the
    /// steps before the change for a changed one ([`SlipGait::step_start`] has the rest).
    pub fn period(&self) -> f64 {
        self.base.period()
    }

    pub fn length(&self) -> f64 {
        self.base.length()
    }

    /// The cycle the walk ends on.
    pub fn last(&self) -> &CycleStep {
        self.later.last().map_or(&self.base, |l| &l.cycle)
    }

    /// Step `n`: its start time, its stance foot's x (before the shift by `x0`), its cycle,
    /// and what it carries over if it begins a new cycle.
    fn step(&self, n: i64) -> (f64, f64, &CycleStep, Option<Carried>) {
        let b = &self.base;
        let Some(last) = self.later.last().filter(|_| n > 0) else {
            return (n as f64 * b.period(), n as f64 * b.length(), b, None);
        };
        let changed = self.later.len() as i64;
        if n <= changed {
            let l = &self.later[(n - 1) as usize];
            return (l.start.0, l.start.1, &l.cycle, l.carried);
        }
        let on = (n - changed) as f64;
        (last.start.0 + on * last.cycle.period(), last.start.1 + on * last.cycle.length(), &last.cycle, None)
    }

    /// The step that gait time `t` falls in.
    pub fn step_at(&self, t: f64) -> i64 {
        let b = &self.base;
        // NaN or before step 1 (or periodic): on the base cycle.
        if self.later.is_empty() || !(t >= b.period()) {
            return (t / b.period()).floor() as i64;
        }
        // Steps 1 to i start at or before t.
        let i = self.later.partition_point(|l| l.start.0 <= t);
        let l = &self.later[i - 1];
        if i < self.later.len() { i as i64 } else { (i as i64).saturating_add(((t - l.start.0) / l.cycle.period()).floor() as i64) }
    }

    /// Start time and stance foot x (on the ground) of step `n`.
    pub fn step_start(&self, n: i64) -> (f64, f64) {
        let (t, x, ..) = self.step(n);
        (t, self.x0 + x)
    }

    /// Model leg playing SLIP leg `i` in step `n`.
    fn model_leg(&self, n: i64, i: usize) -> usize {
        (self.first as i64 + n + i as i64).rem_euclid(2) as usize
    }

    /// The reference at gait time `t` (s; step 0 starts at 0).
    pub fn sample(&self, t: f64) -> GaitSample {
        let n = self.step_at(t);
        let (start, x, c, carried) = self.step(n);
        let tau = t - start;
        let local = c.local(tau);
        let shift = self.x0 + x;
        let mut out = GaitSample {
            com: [local.com[0] + shift, local.com[1]],
            vel: local.vel,
            acc: local.acc,
            foot: [None; 2],
            cop: [None; 2],
            load: [0.0; 2],
        };
        for i in 0..2 {
            let k = self.model_leg(n, i);
            out.foot[k] = local.foot[i].map(|f| f + shift);
            out.cop[k] = local.cop[i].map(|f| f + shift);
            out.load[k] = local.load[i];
        }
        if let Some(cr) = carried {
            for j in 0..2 {
                let [p, v, a] = let_go(cr.pos[j], cr.vel[j], cr.acc[j], c.period(), tau);
                out.com[j] += p;
                out.vel[j] += v;
                out.acc[j] += a;
            }
        }
        out
    }

    /// The first touchdown of model leg `leg` after gait time `t`: `(time, foot x)`.
    pub fn next_touchdown(&self, t: f64, leg: usize) -> (f64, f64) {
        let mut n = self.step_at(t) - 1;
        loop {
            let (start, _, c, _) = self.step(n);
            let at = start + c.touchdown_s;
            if self.model_leg(n, 1) == leg && at > t {
                return (at, self.step_start(n + 1).1);
            }
            n += 1;
        }
    }

    /// The first lift-off of model leg `leg` after gait time `t`.
    pub fn next_liftoff(&self, t: f64, leg: usize) -> f64 {
        let mut n = self.step_at(t) - 1;
        loop {
            let (start, _, c, _) = self.step(n);
            let at = start + c.liftoff_s;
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
    /// The SLIP's foot point ahead of the model's ankle joint (m): where its contact is
    /// at mid-stance.
    pub foot_point: f64,
    /// Radius of the SLIP's roller foot (m; 0 for a point foot, [`SlipParams::roll_radius`]).
    pub roll_radius: f64,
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
        GaitSpec {
            speed: 0.6,
            rest_length: 1.25,
            stiffness: 35_000.0,
            leg_angle: 0.3,
            foot_point: 0.095,
            roll_radius: 0.0,
            torso_lean: 0.0,
            landing_toe_down: 0.0,
        }
    }
}

impl GaitSpec {
    /// 1.0 m/s on a softer SLIP leg (25 kN/m, 0.4 rad spread, foot point 90 mm): a 0.49 m
    /// step every 0.49 s, 122 steps/min, near human cadence (see `control::walk`).
    pub fn brisk() -> Self {
        GaitSpec { speed: 1.0, stiffness: 25_000.0, leg_angle: 0.4, foot_point: 0.09, ..GaitSpec::default() }
    }

    /// 1.2 m/s, the thesis's walking speed (Sec. 5.3), on a soft, slightly longer SLIP leg
    /// (rest length 1.26 m, 21 kN/m, 0.5 rad spread, foot point 90 mm): a 0.62 m step every
    /// 0.51 s. `sagittal11` reaches it from standing through [`GaitSpec::brisk`]
    /// (`WalkOptions::fast_from_standing`, where the measurements are).
    pub fn fast() -> Self {
        GaitSpec { speed: 1.2, rest_length: 1.26, stiffness: 21_000.0, leg_angle: 0.5, foot_point: 0.09, ..GaitSpec::default() }
    }

    /// The gait of a person walking at `speed` (m/s): the roller-foot SLIP of
    /// [`human_gait::choose`] (human step length and cadence) for a HAT of `hat_mass`
    /// on legs of `rest_length`, its contact rolling `cop_travel` per stance, centred
    /// `foot_point` ahead of the ankle.
    pub fn human(speed: f64, hat_mass: f64, rest_length: f64, cop_travel: f64, foot_point: f64) -> Result<Self, ReducedError> {
        let mut base = SlipParams::thesis();
        base.mass = hat_mass;
        base.rest_length = rest_length;
        let g = human_gait::choose(&base, speed, cop_travel)?;
        Ok(GaitSpec {
            speed,
            rest_length,
            stiffness: g.params.stiffness,
            leg_angle: g.leg_angle,
            foot_point,
            roll_radius: g.params.roll_radius,
            ..GaitSpec::default()
        })
    }

    /// The walking SLIP for a model whose HAT has mass `hat_mass`.
    pub fn slip(&self, hat_mass: f64) -> SlipParams {
        let mut p = SlipParams::thesis();
        p.mass = hat_mass;
        p.rest_length = self.rest_length;
        p.stiffness = self.stiffness;
        p.roll_radius = self.roll_radius;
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
        let fresh = SlipGait { base: CycleStep::search(&p, spec.speed, None).unwrap(), later: Vec::new(), x0: 0.0, first: 0 };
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

    /// The default gait changed over two steps to 0.7 and then 0.8 m/s at a 0.35 rad spread.
    fn changing() -> (SlipGait, SlipParams) {
        let spec = GaitSpec::default();
        let p = spec.slip(54.24);
        let to = GaitSpec { speed: 0.8, leg_angle: 0.35, ..spec }.slip(54.24);
        let mid = GaitSpec { speed: 0.7, leg_angle: 0.325, ..spec }.slip(54.24);
        (SlipGait::new(&p, spec.speed, 0, 0.0).unwrap().then(&[(mid, 0.7), (to, 0.8)]).unwrap(), to)
    }

    #[test]
    fn a_change_of_gait_is_twice_differentiable_across_its_steps() {
        let (g, _) = changing();
        for n in 1..5 {
            let (t, _) = g.step_start(n);
            let (a, b) = (g.sample(t - 1e-9), g.sample(t + 1e-9));
            for j in 0..2 {
                assert!((a.com[j] - b.com[j]).abs() < 1e-6, "step {n} axis {j}: {a:?} / {b:?}");
                assert!((a.vel[j] - b.vel[j]).abs() < 1e-5, "step {n} axis {j}: {a:?} / {b:?}");
                assert!((a.acc[j] - b.acc[j]).abs() < 1e-3, "step {n} axis {j}: {a:?} / {b:?}");
            }
        }
        // Within the steps the derivatives agree too: `tests/control_gait.rs` checks them by
        // central differences on this change as on the periodic gait.
    }

    #[test]
    fn after_a_change_the_gait_is_the_last_cycle_laid_on() {
        let (g, to) = changing();
        let target = SlipGait::new(&to, 0.8, 0, 0.0).unwrap();
        assert!((g.last().length() / g.last().period() - 0.8).abs() < 1e-6);
        // Steps 0, 1 and 2 are one step each of 0.6, 0.7 and 0.8 m/s.
        let lengths: Vec<f64> = (0..4).map(|n| g.step_start(n + 1).1 - g.step_start(n).1).collect();
        assert!(lengths[0] < lengths[1] && lengths[1] < lengths[2], "{lengths:?}");
        // Each step's mass goes one of its own cycle's step lengths (the sampled reference,
        // carried part included, which is zero at the step's end).
        for n in 0..4 {
            let ((t0, _), (t1, _)) = (g.step_start(n), g.step_start(n + 1));
            let moved = g.sample(t1 - 1e-9).com[0] - g.sample(t0).com[0];
            assert!((moved - lengths[n as usize]).abs() < 1e-6, "step {n}: {moved} against {}", lengths[n as usize]);
        }
        // From step 3 on it is the 0.8 m/s gait exactly, laid at step 3's foot with the
        // legs of an odd step.
        let (t3, x3) = g.step_start(3);
        let laid = SlipGait { x0: x3, first: 1, ..target };
        for i in 0..100 {
            let tau = 3.0 * laid.period() * i as f64 / 100.0;
            let (a, b) = (g.sample(t3 + tau), laid.sample(tau));
            assert!((0..2).all(|j| (a.com[j] - b.com[j]).abs() < 1e-9 && (a.vel[j] - b.vel[j]).abs() < 1e-9), "tau {tau}: {a:?} / {b:?}");
            assert!((0..2).all(|k| (a.load[k] - b.load[k]).abs() < 1e-6), "tau {tau}: {:?} / {:?}", a.load, b.load);
        }
        // Touchdowns land on the next step's stance foot, at that step's cycle's time.
        let (td, x) = g.next_touchdown(0.0, 1);
        assert!((td - g.base.touchdown_s).abs() < 1e-12 && (x - g.step_start(1).1).abs() < 1e-12);
        let (td, x) = g.next_touchdown(td, 0);
        let (t1, x1) = g.step_start(1);
        assert!((td - t1 - g.later[0].cycle.touchdown_s).abs() < 1e-12 && (x - g.step_start(2).1).abs() < 1e-12 && x > x1);
    }

    #[test]
    fn a_gait_changed_during_a_walk_keeps_the_steps_under_way() {
        let (g, to) = changing();
        // At step 4 (on 0.8 m/s) change back to the default gait over one step.
        let back = GaitSpec::default().slip(54.24);
        let h = g.clone().changed_after(4, &[(back, 0.6)]).unwrap();
        let (t5, x5) = h.step_start(5);
        let (g5, gx5) = g.step_start(5);
        assert!((t5 - g5).abs() < 1e-12 && (x5 - gx5).abs() < 1e-12, "steps up to 4 keep their times and feet");
        let near = |a: f64, b: f64| (a - b).abs() < 1e-12;
        for i in 0..200 {
            let t = t5 * i as f64 / 200.0;
            let (a, b) = (g.sample(t), h.sample(t));
            let same = (0..2)
                .all(|j| near(a.com[j], b.com[j]) && near(a.vel[j], b.vel[j]) && near(a.acc[j], b.acc[j]) && near(a.load[j], b.load[j]));
            let feet = a.foot.iter().zip(b.foot).all(|(p, q)| p.is_some() == q.is_some() && p.zip(q).is_none_or(|(p, q)| near(p, q)));
            assert!(same && feet, "t {t}: {a:?} / {b:?}");
        }
        // Step 5 on: the 0.6 m/s cycle, joined twice differentiably at step 5's start.
        let (a, b) = (h.sample(t5 - 1e-9), h.sample(t5 + 1e-9));
        assert!(
            (0..2).all(|j| (a.com[j] - b.com[j]).abs() < 1e-6 && (a.vel[j] - b.vel[j]).abs() < 1e-5 && (a.acc[j] - b.acc[j]).abs() < 1e-3),
            "{a:?} / {b:?}"
        );
        assert!((h.step_start(7).1 - h.step_start(6).1 - h.base.length()).abs() < 1e-12);
        assert!((h.last().length() / h.last().period() - 0.6).abs() < 1e-6);
        // Changing after step 1 drops the later steps of the first change: from step 3 on
        // (after step 2's carried part) it is the 0.8 m/s gait laid at step 3.
        let early = g.changed_after(1, &[(to, 0.8)]).unwrap();
        let (t3, x3) = early.step_start(3);
        let laid = SlipGait { x0: x3, first: 1, ..SlipGait::new(&to, 0.8, 0, 0.0).unwrap() };
        for i in 0..50 {
            let tau = 2.0 * laid.period() * i as f64 / 50.0;
            let (a, b) = (early.sample(t3 + tau), laid.sample(tau));
            assert!((0..2).all(|j| (a.com[j] - b.com[j]).abs() < 1e-9 && (a.vel[j] - b.vel[j]).abs() < 1e-9), "tau {tau}: {a:?} / {b:?}");
        }
        assert!(early.step_at(f64::NAN) <= 0 && early.step_at(f64::INFINITY) > 3);
    }
}
