//! Walking of the 3D humanoid from a velocity command (issue 20): steps placed by the
//! capture point, stance by the whole-body [`StanceController`], swing by computed torque.
//!
//! * Gait: from the commanded speed, a human step (length and cadence from the walk ratio,
//!   `reduced::human_gait`, the same source as the sagittal walker's reference), a fifth of
//!   it in double stance ([`WalkParams::double_fraction`]); sideways the feet keep
//!   [`WalkParams::width`] apart, plus the commanded sideways speed times the step time.
//! * Balance is foot placement (Sec. 7.4): in single stance the centre of pressure is
//!   planned at the stance foot's pad centroid, and the capture point `ξ = c + ċ/ω` runs
//!   away from it as the linear inverted pendulum's does, the COP moving within the foot to
//!   keep ξ on that reference (the ankle's share, [`WalkParams::cop_gain`]); each control
//!   step the swing target is put where ξ, carried to touchdown and through the double
//!   stance, starts the next step at the steady gait's offset ([`LipStep::place_foot`]): a
//!   speed change, a turn or a push is taken up by the next placement, and a step out of
//!   reach is taken sooner ([`WalkParams::early_step`]). In double stance the COP travels
//!   from the old foot to the new one. Height and trunk are tracked by the stance
//!   controller throughout (`StanceController::command_at`: the COP given), on the ground
//!   under the stance foot; the swing lands on the ground seen under its target.
//! * Heading turns at the commanded rate; the torso's yaw target follows it and each landing
//!   foot is turned to it. On a curve each stance's capture-point reference is turned to
//!   the heading that stance ends at (so that the path keeps to the command), and a
//!   landing's self-collision and reach clamps are taken across the step's own direction
//!   (midway between the two feet's yaws, so that the inner step is not clamped wide). A new
//!   command's speeds are reached at [`WalkParams::acceleration`] (a sudden one would be
//!   taken in one step).
//! * Start: a double stance of [`WalkParams::shift_time`] whose COP moves the capture point
//!   to the first step's offset over the first stance foot, then the steps; the heading
//!   turns from the first lift-off. Stop
//!   ([`Walker3d::stop`]): the next foot goes where the capture point then lies midway
//!   between the feet, and the stance controller stands on both.
//! * A fall (COM below [`WalkParams::fall_height`] of its standing height, or the torso
//!   tilted by more than 1 rad) ends the walk: [`Walker3d::fallen`].

mod feet;
mod options;
mod place;
pub mod run;
pub mod sample;

use feet::{Feet, Planted};
pub use options::{WalkCommand, WalkParams};
pub use place::MIN_SWING_LEFT;

use nalgebra::{DVector, Point3, UnitQuaternion, Vector2, Vector3};

use super::legs::{Legs, SwingClock};
use super::stance::{StanceCommand, StanceController, clamp_to_polygon};
use super::swing::StepParams;
use super::telemetry::{self, FOOT_CONTACT_FORCE};
use super::{Humanoid, Result, Side, SteppingError};
use crate::balance::capture_gait::LipStep;
use crate::dynamics::Kinematics;
use crate::reduced::human_gait::{human_cadence, human_step_length};
use crate::sim::GRAVITY;
use crate::sim::dim3::World;

/// The gait phase. Each walking phase keeps the start of its capture-point reference
/// (`xi0`, ground x, y) and the COP the reference is planned on.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
#[serde(rename_all = "snake_case", tag = "phase")]
pub enum WalkPhase {
    Stand,
    /// Weight shift onto `stance` before the first step, on the constant COP `cop`.
    Shift {
        stance: usize,
        t0: f64,
        cop: [f64; 2],
        xi0: [f64; 2],
    },
    /// `foot` swinging toward `target` (ground x, y), turned to `yaw`; the COP planned at
    /// the stance foot's pad centroid; `last`: the stopping step.
    Swing {
        foot: usize,
        t0: f64,
        target: [f64; 2],
        yaw: f64,
        xi0: [f64; 2],
        last: bool,
        /// The swing path's parameter, its rate (1/s) and the touchdown time planned
        /// (world, s): a step that would land out of reach is taken sooner.
        progress: f64,
        rate: f64,
        end: f64,
    },
    /// Double stance after `foot` landed, the COP planned from `from` to `to` in a straight
    /// line, the capture point's reference ending at the next single stance's start.
    Transfer {
        foot: usize,
        t0: f64,
        from: [f64; 2],
        to: [f64; 2],
        xi0: [f64; 2],
        last: bool,
    },
    /// Standing again after a stop.
    Settle {
        t0: f64,
    },
    Fallen,
}

/// One touchdown.
#[derive(Clone, Copy, Debug, serde::Serialize)]
pub struct Footstep {
    /// 0 left, 1 right.
    pub foot: usize,
    pub time: f64,
    /// Target chosen and pad centroid placed (ground x, y).
    pub target: [f64; 2],
    pub placed: [f64; 2],
    /// Whole-body COM (ground x, y) and heading (rad) at touchdown.
    pub com: [f64; 2],
    pub heading: f64,
}

/// The 3D walker: a humanoid's stance controller and legs, the command and the gait state.
#[derive(Clone, Debug)]
pub struct Walker3d {
    pub params: WalkParams,
    stance: StanceController,
    legs: Legs,
    command: WalkCommand,
    /// The command the gait follows: `command`'s speeds reached at
    /// [`WalkParams::acceleration`], so that a sudden command changes the gait over a few
    /// steps.
    walking: WalkCommand,
    stopping: bool,
    phase: WalkPhase,
    heading: f64,
    /// The heading it stood at (the landing feet turn relative to their standing yaw).
    heading0: f64,
    /// Standing COM height (m).
    standing_height: f64,
    /// Hindfoot origin at lift-off.
    swing_start: Point3<f64>,
    /// Each foot's pads as it was planted (touchdown, or the start): centroid and COP
    /// polygon on the ground. A stance plans on these, not on a foot rolling under load.
    planted: [Planted; 2],
    pub footsteps: Vec<Footstep>,
    /// Torques commanded in the last control step (per `Humanoid::actuated`, before saturation).
    pub last_torques: Vec<f64>,
    /// What the last control step estimated and asked.
    pub telemetry: WalkTelemetry,
    /// `Legs::landing_fraction` of the swing parameters it was found for (a scan of the
    /// path, found again only when `params.swing` changes).
    landing: Option<(StepParams, f64)>,
}

/// What a control step estimated and asked (ground x, y).
#[derive(Clone, Copy, Debug, Default, serde::Serialize)]
pub struct WalkTelemetry {
    /// Capture point of the pendulum, `c + ċ/ω`, and its reference.
    pub capture_point: [f64; 2],
    pub capture_reference: [f64; 2],
    /// The COP planned (the reference's), asked (with the capture point's feedback, before
    /// the support polygon's clamp) and commanded.
    pub cop_planned: [f64; 2],
    pub cop_wanted: [f64; 2],
    pub cop: [f64; 2],
    /// Whole-body COM (x, y, z) and its velocity.
    pub com: [f64; 3],
    pub com_velocity: [f64; 3],
    /// The torso's yaw (rad).
    pub torso_yaw: f64,
}

/// +1 for the left foot (0), −1 for the right.
fn side(foot: usize) -> f64 {
    if foot == 0 { 1.0 } else { -1.0 }
}

fn xy(p: &Point3<f64>) -> Vector2<f64> {
    Vector2::new(p.x, p.y)
}

/// An angle in (−π, π].
fn wrap_angle(a: f64) -> f64 {
    let (s, c) = a.sin_cos();
    s.atan2(c)
}

fn rotate(yaw: f64, v: Vector2<f64>) -> Vector2<f64> {
    let (s, c) = yaw.sin_cos();
    Vector2::new(c * v.x - s * v.y, s * v.x + c * v.y)
}

impl Walker3d {
    /// A walker for `h` standing in the configuration `q`, heading along its torso's yaw.
    pub fn new(h: &Humanoid, q: &DVector<f64>) -> Result<Walker3d> {
        let stance = StanceController::new(h, q)?;
        let legs = Legs::standing(h, q)?;
        let heading = stance.torso_target.euler_angles().2;
        Ok(Walker3d {
            params: WalkParams::default(),
            standing_height: stance.com_target.z,
            stance,
            legs,
            command: WalkCommand::default(),
            walking: WalkCommand::default(),
            stopping: false,
            phase: WalkPhase::Stand,
            heading,
            heading0: heading,
            swing_start: Point3::origin(),
            planted: Default::default(),
            footsteps: Vec::new(),
            last_torques: Vec::new(),
            telemetry: WalkTelemetry::default(),
            landing: None,
        })
    }

    /// Sets the command (refused, naming the value, outside its range); a standing walker
    /// starts, a stopping one walks on. A command to stand still while walking is a
    /// [`Walker3d::stop`]: the steps under way keep their gait, the next one stops.
    pub fn command(&mut self, c: WalkCommand) -> Result<()> {
        c.validate()?;
        if c.moving() {
            self.command = c;
            self.stopping = false;
        } else if matches!(self.phase, WalkPhase::Stand | WalkPhase::Settle { .. } | WalkPhase::Fallen) {
            self.command = c;
        } else {
            self.stopping = true;
        }
        Ok(())
    }

    /// Stops: the next foot placed stops the body and the walker stands.
    pub fn stop(&mut self) {
        self.stopping = true;
    }

    /// The command asked.
    pub fn commanded(&self) -> WalkCommand {
        self.command
    }

    /// The command the gait follows now, on its way to the one asked.
    pub fn walking_command(&self) -> WalkCommand {
        self.walking
    }

    /// Moves the gait's command toward the one asked by one step's allowed change; standing
    /// without a command to walk, it is zero.
    fn ramp_command(&mut self, dt: f64) {
        if self.phase == WalkPhase::Fallen || (self.phase == WalkPhase::Stand && !self.command.moving()) {
            self.walking = WalkCommand::default();
            return;
        }
        // The start from standing has its own weight shift to the first step's gait.
        if self.phase == WalkPhase::Stand {
            self.walking = self.command;
            return;
        }
        let toward = |from: f64, to: f64| from + (to - from).clamp(-self.params.acceleration * dt, self.params.acceleration * dt);
        self.walking = WalkCommand {
            speed: toward(self.walking.speed, self.command.speed),
            turn_rate: self.command.turn_rate,
            sideways: toward(self.walking.sideways, self.command.sideways),
        };
    }

    /// The foot swinging now and the ground point it is steered to (re-placed every
    /// control step until it lands); `None` outside a swing.
    pub fn next_footstep(&self) -> Option<(usize, [f64; 2])> {
        match self.phase {
            WalkPhase::Swing { foot, target, .. } => Some((foot, target)),
            _ => None,
        }
    }

    /// The torso's yaw in the last control step (rad): the heading walked.
    pub fn measured_heading(&self) -> f64 {
        self.telemetry.torso_yaw
    }

    pub fn phase(&self) -> WalkPhase {
        self.phase
    }

    pub fn heading(&self) -> f64 {
        self.heading
    }

    pub fn fallen(&self) -> bool {
        self.phase == WalkPhase::Fallen
    }

    /// Standing still on both feet (never started, or stopped and settled).
    pub fn standing(&self) -> bool {
        self.phase == WalkPhase::Stand
    }

    /// The step timing at the gait's speed ([`Walker3d::walking_command`]) on a pendulum of
    /// height `height`.
    pub fn timing(&self, height: f64) -> LipStep {
        let v = self.walking.speed.max(self.params.slowest_timing);
        let step = 60.0 / human_cadence(v);
        LipStep {
            omega: (GRAVITY / height.max(0.1)).sqrt(),
            single: step * (1.0 - self.params.double_fraction),
            double: step * self.params.double_fraction,
        }
    }

    /// The coming step of a stance on `stance`, in the heading frame (x forward, y left).
    fn step_of(&self, stance: usize, t: &LipStep) -> Vector2<f64> {
        let period = t.single + t.double;
        let v = self.walking.speed.max(0.0);
        let length = if v > 0.0 { (v * period).min(human_step_length(WalkCommand::SPEED.1)) } else { 0.0 };
        Vector2::new(length, -side(stance) * self.params.width + self.walking.sideways * period)
    }

    /// One control step without the world step: reads the state, applies torques for the
    /// coming step. Several walkers in one world each call this, then the world steps once.
    pub fn control(&mut self, world: &mut World, h: &Humanoid) -> Result<StanceCommand> {
        if self.landing.is_none_or(|(p, _)| p != self.params.swing) {
            self.landing = Some((self.params.swing, self.legs.landing_fraction(&self.params.swing)));
        }
        let (q, v) = h.state(world)?;
        let k = h.dynamics.kinematics(&q, Some(&v))?;
        let t = world.time();
        let c = k.center_of_mass()?;
        let cv = {
            let x = k.com_jacobian()? * &v;
            Vector3::new(x[0], x[1], x[2])
        };
        if !c.coords.iter().chain(cv.iter()).all(|x| x.is_finite()) {
            return Err(SteppingError::Invalid(format!("the walk diverged at t = {t:.3} s (COM {c:?})")));
        }
        let tilt = k.poses()[h.torso].rotation.angle_to(&self.stance.torso_target);
        // Heights are over the ground the stance stands on (a slope's, a bump's).
        let ground = self.ground_under(t);
        if c.z - ground < self.params.fall_height * self.standing_height || (self.phase != WalkPhase::Stand && tilt > 1.0) {
            self.phase = WalkPhase::Fallen;
        }
        self.ramp_command(world.dt());
        let timing = self.timing(c.z - ground);
        let xi = xy(&c) + Vector2::new(cv.x, cv.y) / timing.omega;
        // The weight shift before the first step is made standing: the heading turns from
        // the first lift-off (turning through the shift too, 20 and 30°/s at 1.0 m/s from
        // standing fell after 5 and 1 steps on humanoid3d;
        // docs/experiments/2026-12-25-walk3d-turns.md).
        let turning = matches!(self.phase, WalkPhase::Swing { .. } | WalkPhase::Transfer { .. } | WalkPhase::Settle { .. });
        if turning {
            self.heading += self.walking.turn_rate * world.dt();
        }
        self.stance.torso_target = UnitQuaternion::from_euler_angles(0.0, 0.0, self.heading);
        self.stance.yaw_rate_target = if turning { self.walking.turn_rate } else { 0.0 };
        let feet = Feet { h, k: &k, world, margin: self.params.cop_margin };
        self.transition(world, &feet, t, xi, &timing)?;

        let ground = self.ground_under(t);
        let walking_height = ground + self.standing_height - self.params.lower;
        let mut stance = self.stance.clone();
        stance.gains = self.params.stance;
        stance.ground_height = ground;
        stance.arm_targets = self.arm_swing(h, &k);
        let v2 = |p: [f64; 2]| Vector2::new(p[0], p[1]);
        // Each walking phase: the feet in contact, the COP planned, the capture point's
        // reference on it.
        let plan = match self.phase {
            WalkPhase::Stand | WalkPhase::Settle { .. } | WalkPhase::Fallen => None,
            WalkPhase::Shift { t0, cop, xi0, .. } => {
                // Lower to the walking height over the shift.
                let r = ((t - t0) / self.params.shift_time).clamp(0.0, 1.0);
                stance.com_target.z = ground + self.standing_height - self.params.lower * r;
                Some(([true, true], v2(cop), timing.after_single(v2(xi0), v2(cop), t - t0)))
            }
            WalkPhase::Swing { foot, t0, xi0, .. } => {
                stance.com_target.z = walking_height;
                let mut contact = [true, true];
                contact[foot] = false;
                let planned = self.planted[1 - foot].centroid;
                Some((contact, planned, timing.after_single(v2(xi0), planned, t - t0)))
            }
            WalkPhase::Transfer { t0, from, to, xi0, .. } => {
                stance.com_target.z = walking_height;
                let tt = (t - t0).min(timing.double);
                let planned = v2(from) + (v2(to) - v2(from)) * (tt / timing.double.max(1e-9));
                Some(([true, true], planned, timing.during_double(v2(xi0), v2(from), v2(to), tt)))
            }
        };
        let mut cmd = match plan {
            None => stance.command(h, &k, if world.steps() == 0 { [true, true] } else { telemetry::feet_on_ground(world, h, &k) })?,
            Some((contact, planned, reference)) => {
                let p = self.tracking_cop(&timing, planned, xi, reference);
                self.telemetry.cop_planned = [planned.x, planned.y];
                self.telemetry.capture_reference = [reference.x, reference.y];
                stance.command_at(h, &k, contact, Some([p.x, p.y]))?
            }
        };
        if let WalkPhase::Swing { foot, target, yaw, progress, rate, .. } = self.phase {
            let period = 1.0 / rate.max(1e-6);
            let clock = SwingClock { elapsed: progress * period, period };
            let landing = [target[0], target[1], self.ground_at(world, target, foot)];
            let r = self.legs.path(foot, &self.swing_start, landing, yaw - self.heading0, clock, &self.params.swing);
            self.legs.track(h, &k, foot, &r, &self.params.swing, &mut cmd.torques)?;
        }
        StanceController::apply(world, h, &cmd)?;
        self.last_torques.clone_from(&cmd.torques);
        self.telemetry = WalkTelemetry {
            capture_point: [xi.x, xi.y],
            capture_reference: self.telemetry.capture_reference,
            cop_planned: self.telemetry.cop_planned,
            cop_wanted: [cmd.cop_wanted.x, cmd.cop_wanted.y],
            cop: [cmd.cop.x, cmd.cop.y],
            com: [c.x, c.y, c.z],
            com_velocity: [cv.x, cv.y, cv.z],
            torso_yaw: k.poses()[h.torso].rotation.euler_angles().2,
        };
        Ok(cmd)
    }

    /// Each arm's target: forward by `arm_swing` times half the lead of the other leg's
    /// hip pitch over its own side's, so that it swings against its own side's leg.
    fn arm_swing(&self, h: &Humanoid, k: &Kinematics) -> Vec<f64> {
        let q = k.q();
        let flexion = |foot: usize| h.hip_pitch[foot].map_or(0.0, |p| p.forward * q[h.actuated[p.actuated].q_index]);
        h.arms
            .iter()
            .map(|arm| {
                let own = if arm.side == Side::Left { 0 } else { 1 };
                let swing = if arm.swings { self.params.arm_swing } else { 0.0 };
                arm.pitch.forward * swing * 0.5 * (flexion(1 - own) - flexion(own))
            })
            .collect()
    }

    /// [`Walker3d::control`], then the world's step.
    pub fn step(&mut self, world: &mut World, h: &Humanoid) -> Result<StanceCommand> {
        let cmd = self.control(world, h)?;
        world.step()?;
        Ok(cmd)
    }

    /// The COP that takes the capture point back to its reference at `cop_gain` across the
    /// heading and `cop_gain_forward` along it ([`LipStep::tracking_cop`] per axis).
    fn tracking_cop(&self, timing: &LipStep, planned: Vector2<f64>, xi: Vector2<f64>, reference: Vector2<f64>) -> Vector2<f64> {
        let e = rotate(-self.heading, xi - reference);
        let along = timing.tracking_cop(Vector2::zeros(), Vector2::new(e.x, 0.0), Vector2::zeros(), self.params.cop_gain_forward);
        let across = timing.tracking_cop(Vector2::zeros(), Vector2::new(0.0, e.y), Vector2::zeros(), self.params.cop_gain);
        planned + rotate(self.heading, along + across)
    }

    /// The height of the ground the body stands on at `t`: the stance foot's in single
    /// stance, going from the old foot's to the new one's over a double stance, both feet's
    /// mean otherwise (0 until the first footfall on a terrain).
    fn ground_under(&self, t: f64) -> f64 {
        let [a, b] = [self.planted[0].height, self.planted[1].height];
        match self.phase {
            WalkPhase::Swing { foot, .. } => self.planted[1 - foot].height,
            WalkPhase::Transfer { foot, t0, .. } => {
                let double = (self.timing(self.standing_height).double).max(1e-9);
                let s = ((t - t0) / double).clamp(0.0, 1.0);
                self.planted[1 - foot].height * (1.0 - s) + self.planted[foot].height * s
            }
            _ => (a + b) / 2.0,
        }
    }

    /// The ground's height under a swing target, as the world shows it (the stance foot's
    /// where there is no ground to see).
    fn ground_at(&self, world: &World, target: [f64; 2], foot: usize) -> f64 {
        world.ground_height(target[0], target[1]).unwrap_or(self.planted[1 - foot].height)
    }

    /// The fraction of a swing's path at which its foot lands (`Legs::landing_fraction`,
    /// found again at the start of a control step when `params.swing` has changed).
    fn landing_fraction(&self) -> f64 {
        self.landing.map_or_else(|| self.legs.landing_fraction(&self.params.swing), |(_, f)| f)
    }

    /// The capture point at which a single stance on `stance`, beginning in `starts_in`,
    /// should begin: the steady gait's offset for the command, in the frame of the heading
    /// that stance ends at.
    fn planned_start(&self, stance: Vector2<f64>, foot: usize, timing: &LipStep, starts_in: f64) -> Vector2<f64> {
        stance + rotate(self.stance_heading(starts_in, timing), timing.steady_offset(self.step_of(foot, timing)))
    }

    /// The heading at the end of the single stance that begins in `starts_in`: that
    /// stance's capture-point reference starts at the steady offset turned to it, so that
    /// on a curve the ankle leads the body into the turn (turned to the heading of now, the
    /// path lagged the command by 11° at 20°/s). The next foot is still placed for the
    /// offset at the heading of now: placed for the turned one too, the path kept to the
    /// command but a walk with a 10°/s turn every 50 steps fell after 304
    /// (docs/experiments/2026-12-25-walk3d-turns.md).
    fn stance_heading(&self, starts_in: f64, timing: &LipStep) -> f64 {
        self.heading + self.walking.turn_rate * (starts_in + timing.single)
    }

    fn transition(&mut self, world: &World, feet: &Feet, t: f64, xi: Vector2<f64>, timing: &LipStep) -> Result<()> {
        let arr = |v: Vector2<f64>| [v.x, v.y];
        match self.phase {
            WalkPhase::Stand => {
                if self.command.moving() && !self.stopping && world.steps() > 0 {
                    // The first stance foot: the one on the side of the sideways command
                    // (the other steps away from it), else the left. The shift's COP takes
                    // the capture point to the first single stance's start over it.
                    let stance = if self.command.sideways > 0.0 { 1 } else { 0 };
                    self.planted = [feet.planted(0, self.heading), feet.planted(1, self.heading)];
                    let goal = self.planned_start(self.planted[stance].centroid, stance, timing, 0.0);
                    let cop = timing.cop_toward(xi, goal, self.params.shift_time);
                    let cop = clamp_to_polygon(arr(cop), &feet.support(&[0, 1]));
                    self.phase = WalkPhase::Shift { stance, t0: t, cop, xi0: arr(xi) };
                }
            }
            WalkPhase::Shift { stance, t0, .. } => {
                if t - t0 >= self.params.shift_time {
                    self.lift_off(feet, 1 - stance, t, timing);
                }
            }
            WalkPhase::Swing { foot, t0, target, yaw, xi0, last, progress, rate, end } => {
                let land = self.landing_fraction();
                let s = progress / land;
                let low = telemetry::lowest_pad(feet.h, feet.k, foot) - self.ground_at(world, target, foot);
                let (target, end) = if s < 0.8 || low > self.params.swing.retarget_height {
                    self.place(foot, xi, t, end, t0, xi0, last, timing)
                } else {
                    (target, end)
                };
                // The path's parameter reaches its landing value at `end`, then goes on at
                // the rate it had (a late foot keeps descending).
                let rate = if progress < land && end - t > 1e-3 { (land - progress) / (end - t) } else { rate };
                let progress = progress + rate * world.dt();
                if s > 0.8 && (feet.h.foot_load(world, foot) > FOOT_CONTACT_FORCE || low < self.params.swing.touchdown_height) {
                    self.planted[foot] = feet.planted(foot, yaw);
                    let placed = self.planted[foot].centroid;
                    let c = feet.k.center_of_mass()?;
                    self.footsteps.push(Footstep { foot, time: t, target, placed: arr(placed), com: [c.x, c.y], heading: self.heading });
                    // The double stance's reference ends where the next single stance
                    // begins; the feedback takes the capture point onto it from where it is.
                    let from = self.planted[1 - foot].centroid;
                    let xi0 = timing.before_double(self.planned_start(placed, foot, timing, timing.double), from, placed);
                    self.phase = WalkPhase::Transfer { foot, t0: t, from: arr(from), to: arr(placed), xi0: arr(xi0), last };
                } else {
                    self.phase = WalkPhase::Swing { foot, t0, target, yaw, xi0, last, progress, rate, end };
                }
            }
            WalkPhase::Transfer { foot, t0, last, .. } => {
                if t - t0 >= timing.double {
                    if last {
                        // Stand over the middle of the feet.
                        let m = (feet.centroid(0) + feet.centroid(1)) / 2.0;
                        let g = (self.planted[0].height + self.planted[1].height) / 2.0;
                        self.stance.com_target = Point3::new(m.x, m.y, g + self.standing_height - self.params.lower);
                        self.phase = WalkPhase::Settle { t0: t };
                    } else {
                        self.lift_off(feet, 1 - foot, t, timing);
                    }
                }
            }
            WalkPhase::Settle { t0 } => {
                if t - t0 > 1.0 {
                    self.phase = WalkPhase::Stand;
                }
            }
            WalkPhase::Fallen => {}
        }
        Ok(())
    }

    fn lift_off(&mut self, feet: &Feet, foot: usize, t: f64, timing: &LipStep) {
        self.swing_start = Point3::from(feet.k.poses()[feet.h.feet[foot].body].translation.vector);
        let stance = self.planted[1 - foot].centroid;
        let xi0 = self.planned_start(stance, 1 - foot, timing, 0.0);
        // A stop asked during a swing takes effect from the next one.
        let last = self.stopping;
        let (target, end) = self.place(foot, xi0, t, t + timing.single, t, [xi0.x, xi0.y], last, timing);
        // The landing foot turns to the heading it will have at touchdown.
        let yaw = self.heading + self.walking.turn_rate * (timing.single + timing.double);
        let land = self.landing_fraction();
        self.phase = WalkPhase::Swing { foot, t0: t, target, yaw, xi0: [xi0.x, xi0.y], last, progress: 0.0, rate: land / (end - t), end };
    }
}
