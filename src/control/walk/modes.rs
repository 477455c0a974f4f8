//! The walker's modes and the reference each provides: what the torso should do and how
//! the legs share the load this control step.
//!
//! One mode holds at a time, chosen by `ModeState::mode`: a stop under way over a start
//! from standing over the SLIP walk, and, outside a walk, the shift of one step's landing,
//! the unloading of a leg, or quiet standing. Each mode's provider returns a whole
//! [`Reference`] (COM target with its velocity and acceleration, the torso angle, load
//! shares, how the double-stance wrench is split, and which leg it lets go); nothing
//! overwrites another mode's targets. The phase events that move between modes (a
//! lift-off plans a swing, a touchdown starts a shift or a stop) are in `events`.

use crate::control::feedback::{Sharing, TorsoTarget};
use crate::control::phase::{Phase, PhaseMachine};
use crate::control::stop::{CaptureCommand, CaptureStop};
use crate::control::swing::{SwingTrajectory, min_jerk};

use super::*;

/// The mode the walker is in this control step.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    /// Quiet standing on both feet (also a one-leg stance and a step's swing).
    Stand,
    /// A leg's share of the load ramps to zero before it lifts.
    Unload,
    /// After a single step's touchdown: the landed leg takes its share while the COM moves
    /// to the middle of the new base of support.
    Shift,
    /// Walking on the SLIP (or roller-foot SLIP) reference.
    Walk,
    /// From standing to the SLIP's first lift-off.
    Start,
    /// The capture-point stop from its touchdown on.
    Stop,
}

/// What a mode asks of the controller this step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Reference {
    pub target: TorsoTarget,
    /// Each leg's weight in the double-stance sharing (Eqs. 5.65–5.67).
    pub load: [f64; 2],
    pub sharing: Sharing,
    /// A leg the mode lets go in double stance (its lift-off).
    pub release: Option<usize>,
    /// The stop's capture-point loop, when stopping.
    pub capture: Option<CaptureCommand>,
}

/// A single step's touchdown: the landed leg, when, and the COM's shift in x.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Landed {
    pub lead: usize,
    pub t: f64,
    pub from_x: f64,
    pub to_x: f64,
}

/// The controller's mutable state: phase, the mode's plans, the last solve.
pub(super) struct ModeState {
    pub machine: PhaseMachine,
    /// The standing target: the HAT COM where it started, at rest, the torso at its set point.
    pub rest: TorsoTarget,
    pub landed: Option<Landed>,
    /// The swing of a one-leg stance or a single step.
    pub swing_plan: Option<(usize, SwingTrajectory)>,
    /// The SLIP gait of [`Scenario::Walk`].
    pub plan: Option<GaitPlan>,
    pub starting: Option<Starting>,
    /// A stop under way: the leading leg and the capture loop.
    pub stopping: Option<(usize, CaptureStop)>,
    /// Where the stopping step was aimed, once its swing is planned.
    pub stop_step: Option<StopStep>,
    /// The last solve's joint accelerations (a swing's start).
    pub last_qdd: Option<nalgebra::DVector<f64>>,
    /// Each foot's last measured COP (a pin for a foot that has just lost its load).
    pub last_cop: [Option<f64>; 2],
}

impl ModeState {
    /// The mode at `t`: a stop over a start over the walk; outside a walk, the shift after
    /// a landing, the unloading ramp, or standing.
    pub fn mode(&self, o: &WalkOptions, t: f64) -> Mode {
        if self.stopping.is_some() {
            Mode::Stop
        } else if self.starting.as_ref().is_some_and(|st| t < st.set_off + st.reference.duration()) {
            Mode::Start
        } else if self.plan.is_some() {
            Mode::Walk
        } else if self.landed.is_some() && matches!(o.scenario, Scenario::Step { .. }) {
            Mode::Shift
        } else if o.scenario.lift().is_some_and(|(_, release_s, ..)| t >= release_s)
            && matches!(self.machine.phase, Phase::Double { .. })
            && self.swing_plan.is_none()
            && self.landed.is_none()
        {
            Mode::Unload
        } else {
            Mode::Stand
        }
    }

    /// The reference of the mode at `t`, from the measured HAT COM `pos` and `vel`.
    pub fn reference(&mut self, o: &WalkOptions, t: f64, pos: &[f64; 3], vel: &[f64; 3]) -> Reference {
        let theta0 = self.rest.theta0;
        match self.mode(o, t) {
            Mode::Stand => stand(self.rest),
            Mode::Unload => {
                let (leg, release_s, unload_s, _) = o.scenario.lift().expect("an unloading scenario lifts a leg");
                unload(self.rest, leg, (t - release_s) / unload_s)
            }
            Mode::Shift => {
                let Scenario::Step { shift_s, .. } = o.scenario else { unreachable!("a shift is a step's") };
                shift(self.rest, self.landed.expect("a shift follows a landing"), t, shift_s)
            }
            Mode::Walk => {
                let plan = self.plan.as_ref().expect("a walk has a gait plan");
                slip_walk(plan, o.double_stance_forces, self.machine.phase, theta0, t)
            }
            Mode::Start => start(self.starting.as_ref().expect("a start is under way"), theta0, t),
            Mode::Stop => {
                let (lead, cs) = self.stopping.as_mut().expect("a stop is under way");
                stop(*lead, cs, theta0, t, pos[0], vel[0], o.dt)
            }
        }
    }
}

/// Quiet standing: equal shares, Eqs. 5.65–5.67's hip-wrench sharing. (Measured loads as
/// weights feed back on themselves: the more loaded leg is told to push harder.)
fn stand(rest: TorsoTarget) -> Reference {
    Reference { target: rest, load: [1.0, 1.0], sharing: Sharing::HipWrench, release: None, capture: None }
}

/// Unloading `leg` at ramp fraction `r`: its ground-force share follows a minimum-jerk
/// ramp 1 → 0, and the leg is let go once the ramp ends.
fn unload(rest: TorsoTarget, leg: usize, r: f64) -> Reference {
    let r = r.clamp(0.0, 1.0);
    let mut load = [1.0, 1.0];
    load[leg] = 1.0 - min_jerk(r).0;
    Reference { target: rest, load, sharing: Sharing::GroundForce, release: (r >= 1.0).then_some(leg), capture: None }
}

/// After a step's touchdown, at `t`, the shift lasting `shift_s`: the leading leg's ground-force
/// share ramps 0 → 1 (continuous with swing, where it carried nothing) while the COM
/// reference moves to the middle of the new base of support; the feet share the ground
/// moments too (`Sharing::GroundWrench`), so neither foot is driven onto its toe or heel
/// while the other has room.
fn shift(rest: TorsoTarget, l: Landed, t: f64, shift_s: f64) -> Reference {
    let r = (t - l.t) / shift_s;
    let (b, db, ddb) = min_jerk(r);
    let mut load = [1.0, 1.0];
    let mut target = rest;
    if r < 1.0 {
        load[l.lead] = b;
    }
    target.com[0] = l.from_x + (l.to_x - l.from_x) * b;
    target.com_vel[0] = if r < 1.0 { (l.to_x - l.from_x) * db / shift_s } else { 0.0 };
    target.com_acc[0] = if r < 1.0 { (l.to_x - l.from_x) * ddb / (shift_s * shift_s) } else { 0.0 };
    Reference { target, load, sharing: Sharing::GroundWrench, release: None, capture: None }
}

/// Walking on the SLIP: the reference COM (with its velocity and acceleration, Eqs.
/// 5.44–5.45), the double-stance shares (each leg's SLIP vertical force, which starts from
/// zero at the SLIP's touchdown and returns to zero at its lift-off, so the load hand-over
/// is continuous) and the release of the trailing leg when the SLIP lifts it.
fn slip_walk(p: &GaitPlan, forces: DoubleStanceForces, phase: Phase, theta0: f64, t: f64) -> Reference {
    let g = p.gait.sample(t + p.t0);
    let sharing = match forces {
        DoubleStanceForces::Parallel => Sharing::GroundWrench,
        // Each SLIP leg's slope, foot point (on the ground) to mass; a leg the SLIP has
        // in the air has no load share, so its slope does not matter.
        DoubleStanceForces::SlipLegs => Sharing::SlipLegs { slope: g.cop.map(|f| f.map_or(0.0, |x| (g.com[0] - x) / g.com[1])) },
    };
    let release = match phase {
        Phase::Double { leading } => (0..2).find(|&k| g.foot[k].is_none() && Some(k) != leading),
        _ => None,
    };
    Reference {
        target: TorsoTarget { com: g.com, com_vel: g.vel, com_acc: g.acc, theta0 },
        load: g.load.map(|f| f.max(0.0)),
        sharing,
        release,
        capture: None,
    }
}

/// Starting from standing: the pendulum reference from rest to the SLIP's lift-off state,
/// the shares the lever rule of its COP between the feet (parallel forces, not the SLIP
/// legs'); no leg is released until the SLIP lifts the trailing one.
fn start(st: &Starting, theta0: f64, t: f64) -> Reference {
    let (x, xd, xdd, cop) = st.reference.sample(t - st.set_off);
    let (z, zd, zdd) = st.height(t - st.set_off);
    let [c_trail, c_lead] = st.centres;
    let w = ((cop - c_trail) / (c_lead - c_trail)).clamp(0.0, 1.0);
    let mut load = [0.0; 2];
    load[st.lead] = w;
    load[1 - st.lead] = 1.0 - w;
    Reference {
        target: TorsoTarget { com: [x, z], com_vel: [xd, zd], com_acc: [xdd, zdd], theta0 },
        load,
        sharing: Sharing::GroundWrench,
        release: None,
        capture: None,
    }
}

/// Stopping: the capture-point loop sets the horizontal acceleration (its own feedback, so
/// the COM target is the measured COM) and the shares (parallel forces), the height is
/// held, and no leg is released.
fn stop(lead: usize, cs: &mut CaptureStop, theta0: f64, t: f64, x: f64, xd: f64, dt: f64) -> Reference {
    let c = cs.command(t, x, xd, dt);
    let mut load = [0.0; 2];
    load[lead] = c.lead_share;
    load[1 - lead] = 1.0 - c.lead_share;
    Reference {
        target: TorsoTarget { com: [x, cs.height], com_vel: [xd, 0.0], com_acc: [c.acc_x, 0.0], theta0 },
        load,
        sharing: Sharing::GroundWrench,
        release: None,
        capture: Some(c),
    }
}
