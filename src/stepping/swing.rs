//! Stepping: when the 3DFPE and the capture point both leave the support polygon, pick a
//! swing foot and a target on the segment between them (the thesis's bound for compliant
//! legs, Sec. 7.4), swing the foot there on a smooth bounded trajectory, touch down and
//! regulate back to standing over the new support; step again if the estimate still asks.
//!
//! * Target: the midpoint of the FPE and the capture point (the capture point alone when
//!   no single step stops the body), carried forward to the expected touchdown by the
//!   linear-inverted-pendulum growth of the capture point about the stance foot, moved
//!   [`StepParams::overshoot`] further along the step and [`StepParams::lateral_margin`]
//!   outboard (lateral falls diverge fastest, so the estimate should land between the
//!   feet), clamped for reachability (at most [`StepParams::max_reach`] from the stance
//!   foot) and for self-collision (the swing foot stays at least [`StepParams::min_width`]
//!   to its own side of the stance foot). It is re-estimated during the first 80 % of the
//!   swing and after it while the swing foot is still above [`StepParams::retarget_height`],
//!   then frozen.
//! * Swing foot: for the first step the foot that reaches the estimate without crossing the
//!   other leg (the one whose target the self-collision clamp moves least; the less loaded
//!   one when both reach it alike); then the feet alternate (a lateral fall is caught by
//!   bringing the trailing foot in and stepping out again, never by crossing the legs).
//! * Swing: minimum-jerk in the horizontal plane with a `sin(π s)` clearance bump, tracked by
//!   computed torque on the swing leg (Eqs. 5.76–5.77: reference acceleration plus PD,
//!   through the leg's damped-least-squares Jacobian inverse and its block of the mass
//!   matrix); the stance leg runs the stance controller on one foot (its COP saturates at
//!   the foot's edge, so the body falls toward the step as the FPE assumes, trunk held
//!   upright), with the COM target lowered by up to [`StepParams::crouch`] for long steps
//!   so that the swing leg can reach the ground.
//! * Touchdown after 80 % of the swing when the swing foot's pads carry
//!   [`super::telemetry::FOOT_CONTACT_FORCE`] or its lowest pad is within
//!   [`StepParams::touchdown_height`] of the ground; the stance controller then re-targets
//!   the COM to the capture point clamped into the new double support.

use nalgebra::{DVector, Point3, Vector3};

use super::legs::{Legs, SwingClock, centroid};
use super::stance::{StanceCommand, StanceController};
use super::telemetry::{self, BalanceTelemetry};
use super::{Humanoid, Result};
use crate::dynamics::Kinematics;
use crate::sim::dim3::World;

/// Parameters of the stepping controller.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepParams {
    /// Swing duration (s).
    pub swing_time: f64,
    /// Foot clearance at mid-swing (m).
    pub clearance: f64,
    /// Largest distance of the step target from the stance foot centre (m).
    pub max_reach: f64,
    /// The target is moved this far beyond the estimate, along the step (m).
    pub overshoot: f64,
    /// The COM target is lowered by up to this much during a swing of full reach (m).
    pub crouch: f64,
    /// The target is moved this far outboard, to the swing foot's own side (m).
    pub lateral_margin: f64,
    /// Smallest lateral distance of the swing foot centre from the stance foot centre (m).
    pub min_width: f64,
    /// Swing foot position gains of the computed-torque swing, per unit mass: stiffness
    /// (1/s²) and damping (1/s).
    pub foot_kp: f64,
    pub foot_kd: f64,
    /// Swing foot orientation gains, per unit inertia (1/s², 1/s).
    pub foot_kr: f64,
    pub foot_dr: f64,
    /// Damped-least-squares damping λ² of the swing leg's Jacobian (m²): bounds the joint
    /// accelerations near a straight knee at the price of slower tracking there.
    pub ik_damping: f64,
    /// A swinging foot whose lowest pad is this close to the ground after 80 % of the
    /// swing counts as down (m): the stance controller then loads it.
    pub touchdown_height: f64,
    /// The swing reference ends this far below the standing foot height (m).
    pub touchdown_depth: f64,
    /// After 80 % of the swing the target is frozen once the swing foot's lowest pad is
    /// below this height (m); above it (a late swing whose leg cannot yet reach the
    /// ground) the target keeps following the growing estimate.
    pub retarget_height: f64,
    /// After a touchdown the COM target is the capture point clamped into the double
    /// support shrunk about its centre to this fraction.
    pub restand_scale: f64,
    /// Double stance after a touchdown before the step condition is looked at again (s).
    pub settle_time: f64,
    /// At most this many steps. Issue 7 asks a push to be caught in three; a fourth and
    /// fifth are there for pushes that a third leaves moving (with the arms on shoulder
    /// joints, 40 N s at 112.5° fell after three steps, and stands after four).
    pub max_steps: usize,
    /// The step condition must hold for this many consecutive control steps.
    pub confirm_steps: usize,
    /// ... with the FPE and capture point at least this far outside the polygon (m).
    pub trigger_margin: f64,
}

impl Default for StepParams {
    fn default() -> Self {
        StepParams {
            swing_time: 0.28,
            clearance: 0.05,
            max_reach: 0.7,
            overshoot: 0.02,
            lateral_margin: 0.03,
            crouch: 0.1,
            min_width: 0.14,
            foot_kp: 900.0,
            foot_kd: 60.0,
            foot_kr: 900.0,
            foot_dr: 60.0,
            touchdown_depth: 0.012,
            touchdown_height: 0.005,
            retarget_height: 0.02,
            ik_damping: 1e-2,
            restand_scale: 0.8,
            settle_time: 0.1,
            max_steps: 5,
            confirm_steps: 10,
            trigger_margin: 0.01,
        }
    }
}

/// One step taken.
#[derive(Clone, Debug, serde::Serialize)]
pub struct StepEvent {
    pub foot: super::Side,
    /// Time the step was decided (s, world time).
    pub decided_at: f64,
    /// Touchdown time (s, world time).
    pub touchdown_at: f64,
    /// Target chosen (ground, world).
    pub target: [f64; 2],
    /// Centre of the placed foot's pads at touchdown.
    pub placed: [f64; 2],
    /// 3DFPE and capture point at touchdown.
    pub fpe_at_contact: Option<[f64; 2]>,
    pub capture_at_contact: [f64; 2],
}

#[derive(Clone, Debug)]
enum Phase {
    Stand,
    Swing { foot: usize, t0: f64, decided_at: f64, start: Point3<f64>, target: [f64; 2] },
    Settle { since: f64 },
}

/// Stance + stepping state machine.
#[derive(Clone, Debug)]
pub struct Stepper {
    pub stance: StanceController,
    pub params: StepParams,
    pub steps: Vec<StepEvent>,
    phase: Phase,
    /// The feet as they stood and each leg's joints.
    legs: Legs,
    /// Consecutive control steps the step condition has held.
    needed_for: usize,
    /// Torques commanded in the last control step (per `Humanoid::actuated`, before
    /// saturation at the effort limits).
    pub last_torques: Vec<f64>,
}

/// Two candidate first steps whose self-collision clamps differ by less than this (m)
/// count as equally good; the less loaded foot steps.
const PICK_TOLERANCE: f64 = 0.01;

/// +1 for the left foot (0), −1 for the right: the sign of the swing foot's own side in y.
fn side(foot: usize) -> f64 {
    if foot == 0 { 1.0 } else { -1.0 }
}

impl Stepper {
    pub fn new(h: &Humanoid, q: &DVector<f64>) -> Result<Stepper> {
        let stance = StanceController::new(h, q)?;
        let legs = Legs::standing(h, q)?;
        Ok(Stepper {
            stance,
            params: StepParams::default(),
            steps: Vec::new(),
            phase: Phase::Stand,
            legs,
            needed_for: 0,
            last_torques: Vec::new(),
        })
    }

    /// Whether a foot is swinging now.
    pub fn swinging(&self) -> Option<usize> {
        match self.phase {
            Phase::Swing { foot, .. } => Some(foot),
            _ => None,
        }
    }

    /// The step target on the ground for a swing of `foot` given the telemetry.
    ///
    /// `remaining` is the swing time left (s): the estimate is carried forward to the
    /// expected touchdown with the linear-inverted-pendulum growth of the capture point about
    /// the stance foot, `ξ(t) = p + (ξ₀ − p) e^{ω t}`, `ω = √(g/h)` (the FPE is moved by the
    /// same amount).
    pub fn choose_target(&self, h: &Humanoid, k: &Kinematics, tel: &BalanceTelemetry, foot: usize, remaining: f64) -> Result<[f64; 2]> {
        let p = &self.params;
        let (s, mut d) = self.wanted_step(h, k, tel, foot, remaining);
        if self.crossing(foot, &d) > 0.0 {
            d.y = side(foot) * p.min_width;
        }
        // Overshoot along the step so that the estimate lands inside the foot, not on its edge.
        if d.norm() > 1e-9 {
            d *= 1.0 + p.overshoot / d.norm();
        }
        if d.norm() > p.max_reach {
            d *= p.max_reach / d.norm();
        }
        Ok([s.x + d.x, s.y + d.y])
    }

    /// The stance foot centre and the step `foot` should take from it before the
    /// self-collision and reach clamps: the estimate carried to touchdown, moved
    /// `lateral_margin` outboard.
    fn wanted_step(
        &self,
        h: &Humanoid,
        k: &Kinematics,
        tel: &BalanceTelemetry,
        foot: usize,
        remaining: f64,
    ) -> (Point3<f64>, Vector3<f64>) {
        let p = &self.params;
        let stance = 1 - foot;
        let s = centroid(&h.pad_centers(k, stance));
        let cp = tel.capture_point;
        let omega = (crate::sim::GRAVITY / tel.com.z.max(0.1)).sqrt();
        let growth = (omega * remaining.max(0.0)).exp() - 1.0;
        let shift = Vector3::new(cp.x - s.x, cp.y - s.y, 0.0) * growth;
        let goal = match tel.fpe {
            Some(f) => (f + cp) / 2.0,
            None => cp,
        } + shift;
        let mut d = Vector3::new(goal.x - s.x, goal.y - s.y, 0.0);
        // Land a little outboard of the estimate, so that it falls between the feet rather
        // than on the new foot's outer edge (lateral falls diverge fastest: the stance COP
        // is on the wrong side of the COM).
        d.y += side(foot) * p.lateral_margin;
        (s, d)
    }

    /// How far the step `d` of `foot` (from the stance foot centre) must move sideways to
    /// stay on the swing foot's own side of the stance foot, `min_width` from it
    /// (self-collision); 0 when it already does.
    fn crossing(&self, foot: usize, d: &Vector3<f64>) -> f64 {
        (self.params.min_width - side(foot) * d.y).max(0.0)
    }

    fn pick_foot(&self, h: &Humanoid, world: &World, k: &Kinematics, tel: &BalanceTelemetry) -> usize {
        // After a step, the other foot (a lateral fall is then caught by bringing the
        // trailing foot in, then stepping out again, never by crossing the legs).
        if let Some(last) = self.steps.last() {
            return if last.foot == super::Side::Left { 1 } else { 0 };
        }
        // First step: the foot that reaches the estimate without crossing the other leg
        // (the self-collision clamp moves its target least); when both reach it alike,
        // the less loaded one.
        let crossing = |foot: usize| self.crossing(foot, &self.wanted_step(h, k, tel, foot, self.params.swing_time).1);
        let (c0, c1) = (crossing(0), crossing(1));
        if (c0 - c1).abs() > PICK_TOLERANCE {
            return if c0 < c1 { 0 } else { 1 };
        }
        if h.foot_load(world, 0) <= h.foot_load(world, 1) { 0 } else { 1 }
    }

    /// One control step (read state, torques, optional push, world step). Returns the
    /// telemetry and the largest commanded and applied torque ratios.
    pub fn step(&mut self, world: &mut World, h: &Humanoid) -> Result<(BalanceTelemetry, f64, f64)> {
        let out = self.control(world, h)?;
        world.step()?;
        Ok(out)
    }

    /// [`Stepper::step`] without the world step: reads the state, applies this humanoid's
    /// torques for the coming step. Several humanoids in one world each call this, then the
    /// world steps once. Outside forces (a push, [`Humanoid::apply_impulse`]) go on the
    /// world before its step, in either order.
    pub fn control(&mut self, world: &mut World, h: &Humanoid) -> Result<(BalanceTelemetry, f64, f64)> {
        let (q, v) = h.state(world)?;
        // One forward pass for everything below.
        let k = h.dynamics.kinematics(&q, Some(&v))?;
        let tel = telemetry::measure(world, h, &k)?;
        let t = world.time();
        let on_ground = telemetry::feet_on_ground(world, h, &k);
        // Phase transitions.
        match self.phase.clone() {
            Phase::Stand => {
                let beyond = |d: Option<f64>| d.is_none_or(|d| d > self.params.trigger_margin);
                let needed = tel.step_needed && beyond(tel.fpe_distance) && beyond(Some(tel.capture_distance));
                self.needed_for = if needed { self.needed_for + 1 } else { 0 };
                if self.needed_for >= self.params.confirm_steps && self.steps.len() < self.params.max_steps && world.steps() > 0 {
                    self.needed_for = 0;
                    let foot = self.pick_foot(h, world, &k, &tel);
                    let target = self.choose_target(h, &k, &tel, foot, self.params.swing_time)?;
                    let start = Point3::from(k.poses()[h.feet[foot].body].translation.vector);
                    self.phase = Phase::Swing { foot, t0: t, decided_at: t, start, target };
                }
            }
            Phase::Swing { foot, t0, decided_at, start, target } => {
                let s = (t - t0) / self.params.swing_time;
                let load = h.foot_load(world, foot);
                let low = telemetry::lowest_pad(h, &k, foot);
                // Re-estimated until the foot is about to land: a late swing that hovers
                // keeps following the estimate, which grows while the foot waits.
                let retarget = s < 0.8 || low > self.params.retarget_height;
                let target =
                    if retarget { self.choose_target(h, &k, &tel, foot, ((1.0 - s) * self.params.swing_time).max(0.0))? } else { target };
                if s > 0.8 && (load > telemetry::FOOT_CONTACT_FORCE || low < self.params.touchdown_height) {
                    let placed = centroid(&h.pad_centers(&k, foot));
                    self.steps.push(StepEvent {
                        foot: h.feet[foot].side,
                        decided_at,
                        touchdown_at: t,
                        target,
                        placed: [placed.x, placed.y],
                        fpe_at_contact: tel.fpe.map(|f| [f.x, f.y]),
                        capture_at_contact: [tel.capture_point.x, tel.capture_point.y],
                    });
                    // Re-stand: the COM goes to the capture point, clamped into the new
                    // double support shrunk about its centre by `restand_scale`, so it is
                    // neither pulled back against its motion nor parked on an edge.
                    let mut pts: Vec<[f64; 2]> = h.foot_polygon(&k, 0, 1.0);
                    pts.extend(h.foot_polygon(&k, 1, 1.0));
                    let support = super::stance::hull(&pts);
                    let n = support.len().max(1) as f64;
                    let mid = support.iter().fold([0.0, 0.0], |a, p| [a[0] + p[0] / n, a[1] + p[1] / n]);
                    let k = self.params.restand_scale;
                    let shrunk: Vec<[f64; 2]> =
                        support.iter().map(|p| [mid[0] + k * (p[0] - mid[0]), mid[1] + k * (p[1] - mid[1])]).collect();
                    let goal = super::stance::clamp_to_polygon([tel.capture_point.x, tel.capture_point.y], &shrunk);
                    self.stance.com_target.x = goal[0];
                    self.stance.com_target.y = goal[1];
                    self.phase = Phase::Settle { since: t };
                } else {
                    self.phase = Phase::Swing { foot, t0, decided_at, start, target };
                }
            }
            Phase::Settle { since } => {
                if t - since > self.params.settle_time {
                    self.phase = Phase::Stand;
                }
            }
        }
        let cmd = match self.phase.clone() {
            Phase::Swing { foot, t0, start, target, .. } => self.swing_command(h, &k, foot, t - t0, &start, target)?,
            _ => self.stance.command(h, &k, if world.steps() == 0 { [true, true] } else { on_ground })?,
        };
        let applied = StanceController::apply(world, h, &cmd)?;
        let ratio = |t: &[f64]| h.actuated.iter().zip(t).map(|(a, t)| t.abs() / a.effort).fold(0.0, f64::max);
        let out = (tel, ratio(&cmd.torques), ratio(&applied));
        self.last_torques = cmd.torques;
        Ok(out)
    }

    #[allow(clippy::too_many_arguments)]
    fn swing_command(
        &self,
        h: &Humanoid,
        k: &Kinematics,
        foot: usize,
        elapsed: f64,
        start: &Point3<f64>,
        target: [f64; 2],
    ) -> Result<StanceCommand> {
        let p = &self.params;
        // Long steps need a lower hip: the COM target sinks with the square of the step
        // length relative to the reach, so the swing leg can reach the ground.
        let mut single = self.stance.clone();
        let reach = ((target[0] - start.x).powi(2) + (target[1] - start.y).powi(2)).sqrt() / p.max_reach;
        single.com_target.z -= p.crouch * reach.min(1.0).powi(2);
        let mut contact = [true, true];
        contact[foot] = false;
        let mut cmd = single.command(h, k, contact)?;
        let r = self.legs.path(foot, start, [target[0], target[1], 0.0], 0.0, SwingClock { elapsed, period: p.swing_time }, p);
        self.legs.track(h, k, foot, &r, p, &mut cmd.torques)?;
        Ok(cmd)
    }
}
