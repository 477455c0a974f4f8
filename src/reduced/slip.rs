//! The spring-loaded inverted pendulum (SLIP), monopod and biped (Eqs. 5.1–5.7),
//! and the hybrid engine (phases, touchdown / lift-off events, dense
//! trajectories) that the ASLIP and LASLIP reuse by *augmenting* the SLIP state
//! with their own torso state.
//!
//! Conventions: x forward, y up, ground at y = 0. A leg angle `α` is the
//! direction of the vector from the point mass to the foot, measured from +x
//! (so it is negative during stance, Eq. 5.3's `α_{S,i}`).
//! State vector of the SLIP: `[x, y, vx, vy, c0, c1]`, where `c_i` is the
//! ground contact x of leg i (it moves at the contact-point velocity while the
//! leg is in stance and is meaningless in swing).
//!
//! A leg may end in a roller foot ([`SlipParams::roll_radius`], Whittington & Thelen
//! 2009): an arc of radius `R` fixed to the leg, which rolls without slipping, so the
//! centre of pressure travels forward as the leg turns (heel to toe). The spring runs
//! from the mass to the arc's centre, rest length `r0 − R` (so a vertical leg at rest
//! still holds the mass at `r0`); the massless leg passes the ground force from the
//! contact point straight to the mass. `R = 0` is the point foot of Eqs. 5.1–5.7.

use super::ode::{self, Crossing, Event, OdeOptions, Segment};
use super::{GaitPhase, ReducedError, RefSample, Reference};
use serde::{Deserialize, Serialize};

/// Number of SLIP state entries.
pub const SLIP_DIM: usize = 6;

/// How a swing leg is oriented until it touches down.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum LegPlacement {
    /// Swing leg held at `phi` (rad) ahead of the stance leg (Sec. 5.1). In
    /// flight, relative to the angle the last stance leg had at lift-off.
    RelativeToStance { phi: f64 },
    /// Swing leg held at a fixed attack angle (rad) above the ground, ahead of
    /// the mass (Geyer et al. 2006): the leg angle is `α = -attack`.
    FixedAttack { attack: f64 },
}

/// Immutable SLIP parameters.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SlipParams {
    /// Point mass m (kg).
    pub mass: f64,
    /// Leg stiffness k (N/m), same for every leg.
    pub stiffness: f64,
    /// Leg rest length r0 (m).
    pub rest_length: f64,
    /// Gravitational acceleration g (m/s²).
    pub gravity: f64,
    /// 1 (monopod) or 2 (biped).
    pub legs: usize,
    pub placement: LegPlacement,
    /// Forward velocity of a stance contact point (m/s); 0 for the classic SLIP.
    /// The translating contact point of Sec. 5.1 (matched to the mean COP velocity).
    pub contact_velocity: f64,
    /// Radius of the roller foot (m); 0 for a point foot. Its contact point moves by
    /// `R` per radian the leg turns, on top of `contact_velocity`.
    #[serde(default)]
    pub roll_radius: f64,
    pub ode: OdeOptions,
}

impl SlipParams {
    /// The thesis walking SLIP (Sec. 5.3): HAT mass m = 54.2 kg, k = 13 kN/m,
    /// φ_SW = 0.6 rad, r0 from [`super::Anthropometry::thesis`].
    pub fn thesis() -> Self {
        let a = super::Anthropometry::thesis();
        Self {
            mass: 54.2,
            stiffness: 13_000.0,
            rest_length: a.slip_rest_length(),
            gravity: 9.81,
            legs: 2,
            placement: LegPlacement::RelativeToStance { phi: 0.6 },
            contact_velocity: 0.0,
            roll_radius: 0.0,
            ode: OdeOptions::default(),
        }
    }

    /// Geyer, Seyfarth & Blickhan (2006) whole-body walking SLIP: 80 kg, 1 m
    /// legs, k = 14 kN/m, attack angle 69°.
    pub fn geyer2006() -> Self {
        Self {
            mass: 80.0,
            stiffness: 14_000.0,
            rest_length: 1.0,
            gravity: 9.81,
            legs: 2,
            placement: LegPlacement::FixedAttack { attack: 69f64.to_radians() },
            contact_velocity: 0.0,
            roll_radius: 0.0,
            ode: OdeOptions::default(),
        }
    }

    /// Check every parameter, naming the first bad one.
    pub fn validate(&self) -> Result<(), ReducedError> {
        let pos = |name: &str, v: f64| {
            if v.is_finite() && v > 0.0 { Ok(()) } else { Err(ReducedError::BadParameter { name: name.into(), value: v }) }
        };
        pos("mass", self.mass)?;
        pos("stiffness", self.stiffness)?;
        pos("rest_length", self.rest_length)?;
        pos("gravity", self.gravity)?;
        if !(self.legs == 1 || self.legs == 2) {
            return Err(ReducedError::BadParameter { name: "legs".into(), value: self.legs as f64 });
        }
        if !self.contact_velocity.is_finite() {
            return Err(ReducedError::BadParameter { name: "contact_velocity".into(), value: self.contact_velocity });
        }
        if !(self.roll_radius.is_finite() && self.roll_radius >= 0.0 && self.roll_radius < 0.9 * self.rest_length) {
            return Err(ReducedError::BadParameter { name: "roll_radius (0 ≤ R < 0.9 r0)".into(), value: self.roll_radius });
        }
        match self.placement {
            LegPlacement::RelativeToStance { phi } if !(phi.is_finite() && phi > 0.0 && phi < std::f64::consts::PI) => {
                Err(ReducedError::BadParameter { name: "placement.phi".into(), value: phi })
            }
            LegPlacement::FixedAttack { attack } if !(attack.is_finite() && attack > 0.0 && attack < std::f64::consts::PI) => {
                Err(ReducedError::BadParameter { name: "placement.attack".into(), value: attack })
            }
            _ => Ok(()),
        }
    }

    /// Leg angle α and length r of a stance point-foot leg with contact x `c`.
    #[inline]
    pub fn leg_geometry(x: f64, y: f64, c: f64) -> (f64, f64) {
        let (dx, dy) = (c - x, -y);
        (dy.atan2(dx), dx.hypot(dy))
    }

    /// Rest length of the spring, mass to the roller's centre (`r0 − R`).
    #[inline]
    pub fn spring_rest_length(&self) -> f64 {
        self.rest_length - self.roll_radius
    }

    /// Angle α and spring length of a stance leg whose contact point is at `c`: the
    /// vector from the mass to the roller's centre, which sits `R` above the contact
    /// point (the point foot's [`SlipParams::leg_geometry`] for `R = 0`).
    #[inline]
    pub fn stance_leg(&self, x: f64, y: f64, c: f64) -> (f64, f64) {
        let (dx, dy) = (c - x, self.roll_radius - y);
        (dy.atan2(dx), dx.hypot(dy))
    }

    /// Force of one stance leg on the mass, equal to that leg's ground reaction force.
    /// Point foot: Eqs. 5.3–5.5, `-p (cos α, sin α)` with `p = -k (r - r0)`. Roller foot:
    /// the gradient of the spring energy `½ k (L − L0)²` with the contact point rolling,
    /// `k (L0 − L) / (L + R cos ψ) · (mass − contact)` (ψ the leg's angle from vertical):
    /// along the line from the contact point to the mass.
    #[inline]
    pub fn leg_force(&self, x: f64, y: f64, c: f64) -> [f64; 2] {
        let r = self.roll_radius;
        let (_, l) = self.stance_leg(x, y, c);
        let cos_psi = (y - r) / l;
        let s = self.stiffness * (self.spring_rest_length() - l) / (l + r * cos_psi);
        [s * (x - c), s * y]
    }

    /// Rate of a stance contact point with contact x `c` for the mass state `s`
    /// (`[x, y, vx, vy, ..]`): `contact_velocity + R ψ̇`, where rolling without slipping
    /// gives `ψ̇ (L + R cos ψ) = cos ψ ẋ − sin ψ ẏ`.
    #[inline]
    pub fn contact_rate(&self, s: &[f64], c: f64) -> f64 {
        let r = self.roll_radius;
        if r == 0.0 {
            return self.contact_velocity;
        }
        let (_, l) = self.stance_leg(s[0], s[1], c);
        let (sin_psi, cos_psi) = ((s[0] - c) / l, (s[1] - r) / l);
        self.contact_velocity + r * (cos_psi * s[2] - sin_psi * s[3]) / (l + r * cos_psi)
    }

    /// COM acceleration, Eqs. 5.6–5.7, for the legs in `contact`.
    pub fn acceleration(&self, y: &[f64], contact: [bool; 2]) -> [f64; 2] {
        let mut f = [0.0, 0.0];
        for i in 0..2 {
            if contact[i] {
                let fi = self.leg_force(y[0], y[1], y[4 + i]);
                f[0] += fi[0];
                f[1] += fi[1];
            }
        }
        [f[0] / self.mass, f[1] / self.mass - self.gravity]
    }

    /// Total mechanical energy: kinetic + gravitational + spring (fixed contacts).
    pub fn energy(&self, y: &[f64], contact: [bool; 2]) -> f64 {
        let mut e = 0.5 * self.mass * (y[2] * y[2] + y[3] * y[3]) + self.mass * self.gravity * y[1];
        for i in 0..2 {
            if contact[i] {
                let (_, l) = self.stance_leg(y[0], y[1], y[4 + i]);
                e += 0.5 * self.stiffness * (l - self.spring_rest_length()).powi(2);
            }
        }
        e
    }

    /// Angle at which the swing leg is held, given the stance leg's angle (or
    /// the last lift-off angle in flight).
    pub fn swing_angle(&self, stance_angle: f64) -> f64 {
        match self.placement {
            LegPlacement::RelativeToStance { phi } => stance_angle + phi,
            LegPlacement::FixedAttack { attack } => -attack,
        }
    }
}

/// Hybrid-phase events of the SLIP.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum SlipEvent {
    /// Leg i's foot reached the ground.
    Touchdown(usize),
    /// Leg i's spring returned to rest length.
    LiftOff(usize),
    /// Single stance on leg i with the mass above the contact (vertical leg).
    MidStance(usize),
    /// Flight apex (vertical velocity zero).
    Apex,
    /// An event of an augmenting model (its own index).
    Augment(usize),
}

/// When to stop a hybrid simulation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Stop {
    Time(f64),
    /// After this many mid-stance (vertical-leg) crossings.
    MidStances(usize),
    /// After this many flight apexes.
    Apexes(usize),
    /// After this many touchdowns.
    Touchdowns(usize),
}

/// Initial or instantaneous SLIP state.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SlipState {
    pub t: f64,
    pub x: f64,
    pub y: f64,
    pub vx: f64,
    pub vy: f64,
    /// Contact x of each leg in stance, `None` in swing.
    pub feet: [Option<f64>; 2],
    /// Reference angle for a swing leg in flight (the last stance leg angle).
    pub flight_ref_angle: f64,
}

impl SlipState {
    fn vector(&self) -> Vec<f64> {
        vec![self.x, self.y, self.vx, self.vy, self.feet[0].unwrap_or(0.0), self.feet[1].unwrap_or(0.0)]
    }
    fn contact(&self) -> [bool; 2] {
        [self.feet[0].is_some(), self.feet[1].is_some()]
    }
}

/// A model riding on the SLIP reference: extra state entries after the six of
/// the SLIP, a discrete mode, extra events. The SLIP itself uses `()`.
pub trait Augment {
    type Mode: Clone + std::fmt::Debug;
    fn dim(&self) -> usize;
    /// Fill `dy[SLIP_DIM..]` (the SLIP part is already filled).
    fn rhs(&self, mode: &Self::Mode, contact: [bool; 2], t: f64, y: &[f64], dy: &mut [f64]);
    fn events<'a>(&'a self, _mode: &Self::Mode, _contact: [bool; 2]) -> Vec<Event<'a>> {
        Vec::new()
    }
    /// Called after the SLIP or one of this model's events fired, with the
    /// SLIP contact set already updated. May change the mode and the state.
    fn on_event(&self, _mode: &mut Self::Mode, _event: SlipEvent, _contact: [bool; 2], _t: f64, _y: &mut [f64]) {}
}

impl Augment for () {
    type Mode = ();
    fn dim(&self) -> usize {
        0
    }
    fn rhs(&self, _: &(), _: [bool; 2], _: f64, _: &[f64], _: &mut [f64]) {}
}

/// One hybrid phase: the contact set, the augment mode and the dense solution.
#[derive(Clone, Debug)]
pub struct PhaseRecord<M> {
    pub contact: [bool; 2],
    /// The leg that touched down last (leading leg) in double stance.
    pub leading: Option<usize>,
    pub flight_ref_angle: f64,
    pub mode: M,
    pub segment: Segment,
    pub end: Option<SlipEvent>,
}

impl<M> PhaseRecord<M> {
    pub fn phase(&self) -> GaitPhase {
        match self.contact {
            [true, true] => GaitPhase::DoubleStance { leading: self.leading.unwrap_or(1) },
            [true, false] => GaitPhase::SingleStance { stance: 0 },
            [false, true] => GaitPhase::SingleStance { stance: 1 },
            [false, false] => GaitPhase::Flight,
        }
    }
}

/// A dense hybrid trajectory of the SLIP (plus any augmenting model).
#[derive(Clone, Debug)]
pub struct HybridTrajectory<M> {
    pub params: SlipParams,
    pub phases: Vec<PhaseRecord<M>>,
    /// Every event that fired, with its time.
    pub events: Vec<(f64, SlipEvent)>,
}

/// The SLIP's own trajectory.
pub type SlipTrajectory = HybridTrajectory<()>;

impl<M> HybridTrajectory<M> {
    pub fn t_start(&self) -> f64 {
        self.phases.first().map_or(0.0, |p| p.segment.t_start())
    }
    pub fn t_end(&self) -> f64 {
        self.phases.last().map_or(0.0, |p| p.segment.t_end)
    }
    /// The phase containing time t (clamped) and the dense state there.
    pub fn state_at(&self, t: f64, out: &mut [f64]) -> &PhaseRecord<M> {
        let t = t.clamp(self.t_start(), self.t_end());
        let i = self.phases.partition_point(|p| p.segment.t_end < t).min(self.phases.len() - 1);
        let p = &self.phases[i];
        p.segment.eval(t, out);
        p
    }
    /// Final full state vector.
    pub fn final_vector(&self) -> &[f64] {
        &self.phases.last().expect("non-empty trajectory").segment.y_end
    }
    /// Final SLIP state.
    pub fn final_state(&self) -> SlipState {
        let p = self.phases.last().expect("non-empty trajectory");
        let y = &p.segment.y_end;
        // The contact set after the final event.
        let contact = after_event(p.contact, p.end);
        SlipState {
            t: p.segment.t_end,
            x: y[0],
            y: y[1],
            vx: y[2],
            vy: y[3],
            feet: [contact[0].then_some(y[4]), contact[1].then_some(y[5])],
            flight_ref_angle: p.flight_ref_angle,
        }
    }
    /// Times of all events of one kind.
    pub fn event_times(&self, kind: SlipEvent) -> Vec<f64> {
        self.events.iter().filter(|(_, e)| *e == kind).map(|(t, _)| *t).collect()
    }
    /// Ground reaction force of each leg at time t (zero in swing).
    pub fn grf(&self, t: f64) -> [[f64; 2]; 2] {
        let mut y = vec![0.0; self.phases[0].segment.y_end.len()];
        let p = self.state_at(t, &mut y);
        let mut out = [[0.0; 2]; 2];
        for i in 0..2 {
            if p.contact[i] {
                out[i] = self.params.leg_force(y[0], y[1], y[4 + i]);
            }
        }
        out
    }
}

fn after_event(mut c: [bool; 2], e: Option<SlipEvent>) -> [bool; 2] {
    match e {
        Some(SlipEvent::Touchdown(i)) => c[i] = true,
        Some(SlipEvent::LiftOff(i)) => c[i] = false,
        _ => {}
    }
    c
}

/// Simulate the SLIP from `s0` until `stop`.
pub fn simulate(p: &SlipParams, s0: &SlipState, stop: Stop) -> Result<SlipTrajectory, ReducedError> {
    simulate_augmented(p, s0, &(), (), &[], stop)
}

/// Simulate the SLIP with an augmenting model whose extra state starts at `extra0`.
pub fn simulate_augmented<A: Augment>(
    p: &SlipParams,
    s0: &SlipState,
    aug: &A,
    mode0: A::Mode,
    extra0: &[f64],
    stop: Stop,
) -> Result<HybridTrajectory<A::Mode>, ReducedError> {
    p.validate()?;
    for (name, v) in [("t", s0.t), ("x", s0.x), ("y", s0.y), ("vx", s0.vx), ("vy", s0.vy)] {
        if !v.is_finite() {
            return Err(ReducedError::BadParameter { name: format!("initial state {name}"), value: v });
        }
    }
    if s0.y <= 0.0 {
        return Err(ReducedError::BadParameter { name: "initial state y".into(), value: s0.y });
    }
    if p.legs == 1 && s0.feet[1].is_some() {
        return Err(ReducedError::BadParameter { name: "feet[1] of a monopod".into(), value: s0.feet[1].unwrap() });
    }
    if extra0.len() != aug.dim() {
        return Err(ReducedError::BadParameter { name: "augmented state length".into(), value: extra0.len() as f64 });
    }
    let mut y = s0.vector();
    y.extend_from_slice(extra0);
    let mut contact = s0.contact();
    let mut leading: Option<usize> = None;
    let mut flight_ref = s0.flight_ref_angle;
    let mut t = s0.t;
    let mut mode = mode0;
    let mut phases = Vec::new();
    let mut events_log = Vec::new();
    let t_limit = match stop {
        Stop::Time(tf) => tf,
        _ => t + 1e3,
    };
    let (mut n_mid, mut n_apex, mut n_td) = (0usize, 0usize, 0usize);
    let r0 = p.rest_length;
    let (l0, roll) = (p.spring_rest_length(), p.roll_radius);
    for _phase_guard in 0..100_000 {
        if t >= t_limit {
            break;
        }
        let c = contact;
        let rhs = |tt: f64, s: &[f64], ds: &mut [f64]| {
            let a = p.acceleration(s, c);
            ds[0] = s[2];
            ds[1] = s[3];
            ds[2] = a[0];
            ds[3] = a[1];
            ds[4] = if c[0] { p.contact_rate(s, s[4]) } else { 0.0 };
            ds[5] = if c[1] { p.contact_rate(s, s[5]) } else { 0.0 };
            aug.rhs(&mode, c, tt, s, ds);
        };
        // Build this phase's events, remembering what each index means.
        let mut evs: Vec<Event> = Vec::new();
        let mut kinds: Vec<SlipEvent> = Vec::new();
        let n_contact = c.iter().take(p.legs).filter(|b| **b).count();
        for i in 0..p.legs {
            if c[i] {
                evs.push(Event::new(Crossing::Rising, move |_t, s: &[f64]| p.stance_leg(s[0], s[1], s[4 + i]).1 - l0));
                kinds.push(SlipEvent::LiftOff(i));
            } else if n_contact < p.legs {
                // Swing leg: touchdown when its foot's lowest point, y + L0 sin(α_sw) − R
                // (y + r0 sin(α_sw) for a point foot), reaches 0.
                let other = 1 - i;
                let single = p.legs == 2 && c[other];
                let fr = flight_ref;
                evs.push(Event::new(Crossing::Rising, move |_t, s: &[f64]| {
                    let ref_angle = if single { p.stance_leg(s[0], s[1], s[4 + other]).0 } else { fr };
                    -(s[1] + l0 * p.swing_angle(ref_angle).sin() - roll)
                }));
                kinds.push(SlipEvent::Touchdown(i));
            }
        }
        if n_contact == 1 {
            let i = if c[0] { 0 } else { 1 };
            evs.push(Event::new(Crossing::Rising, move |_t, s: &[f64]| s[0] - s[4 + i]));
            kinds.push(SlipEvent::MidStance(i));
        }
        if n_contact == 0 {
            evs.push(Event::new(Crossing::Falling, |_t, s: &[f64]| s[3]));
            kinds.push(SlipEvent::Apex);
        }
        // The mass must stay above the ground.
        evs.push(Event::new(Crossing::Falling, |_t, s: &[f64]| s[1] - 0.05 * r0));
        let fall_idx = evs.len() - 1;
        let aug_evs = aug.events(&mode, c);
        let n_aug = aug_evs.len();
        evs.extend(aug_evs);
        let seg = ode::integrate(rhs, t, &y, t_limit, &evs, &p.ode)?;
        drop(evs);
        let end = match seg.event {
            None => None,
            Some(i) if i == fall_idx => {
                return Err(ReducedError::Fell { t: seg.t_end, y: seg.y_end[1] });
            }
            Some(i) if i < fall_idx => Some(kinds[i]),
            Some(i) => {
                debug_assert!(i - fall_idx - 1 < n_aug);
                Some(SlipEvent::Augment(i - fall_idx - 1))
            }
        };
        t = seg.t_end;
        y.copy_from_slice(&seg.y_end);
        phases.push(PhaseRecord { contact: c, leading, flight_ref_angle: flight_ref, mode: mode.clone(), segment: seg, end });
        let Some(e) = end else { break };
        events_log.push((t, e));
        match e {
            SlipEvent::Touchdown(i) => {
                // Foot placed where the held swing leg meets the ground.
                let other = 1 - i;
                let ref_angle = if p.legs == 2 && contact[other] { p.stance_leg(y[0], y[1], y[4 + other]).0 } else { flight_ref };
                y[4 + i] = y[0] + l0 * p.swing_angle(ref_angle).cos();
                contact[i] = true;
                leading = Some(i);
                n_td += 1;
            }
            SlipEvent::LiftOff(i) => {
                flight_ref = p.stance_leg(y[0], y[1], y[4 + i]).0;
                contact[i] = false;
                leading = None;
            }
            SlipEvent::MidStance(_) => n_mid += 1,
            SlipEvent::Apex => n_apex += 1,
            SlipEvent::Augment(_) => {}
        }
        aug.on_event(&mut mode, e, contact, t, &mut y);
        let done = match stop {
            Stop::Time(_) => false,
            Stop::MidStances(n) => n_mid >= n,
            Stop::Apexes(n) => n_apex >= n,
            Stop::Touchdowns(n) => n_td >= n,
        };
        if done {
            break;
        }
    }
    if phases.is_empty() {
        return Err(ReducedError::Integration { t, reason: "empty time span".into() });
    }
    // Keep the post-event state (e.g. a new foot position) in the last record.
    if let Some(last) = phases.last_mut() {
        last.segment.y_end.copy_from_slice(&y);
    }
    Ok(HybridTrajectory { params: *p, phases, events: events_log })
}

impl Reference for SlipTrajectory {
    fn t_start(&self) -> f64 {
        HybridTrajectory::t_start(self)
    }
    fn t_end(&self) -> f64 {
        HybridTrajectory::t_end(self)
    }
    fn sample(&self, t: f64) -> RefSample {
        let mut y = [0.0; SLIP_DIM];
        let p = self.state_at(t, &mut y);
        slip_sample(&self.params, t, &y, p.contact, p.phase())
    }
}

/// A reference sample of the SLIP part of a state vector.
pub(crate) fn slip_sample(params: &SlipParams, t: f64, y: &[f64], contact: [bool; 2], phase: GaitPhase) -> RefSample {
    let a = params.acceleration(y, contact);
    let mut grf = [[0.0; 2]; 2];
    let mut contacts = [None; 2];
    for i in 0..2 {
        if contact[i] {
            grf[i] = params.leg_force(y[0], y[1], y[4 + i]);
            contacts[i] = Some([y[4 + i], 0.0]);
        }
    }
    RefSample {
        t,
        com: [y[0], y[1]],
        com_vel: [y[2], y[3]],
        com_acc: a,
        torso: std::f64::consts::FRAC_PI_2,
        torso_rate: 0.0,
        torso_acc: 0.0,
        contacts,
        grf,
        phase,
    }
}
