//! What a walk is asked for: the scenario, the walk's options and their builders, gait
//! changes and the stop.

use std::path::PathBuf;

use super::*;
use crate::control::gait::GaitSpec;
use crate::control::phase::Landing;
use crate::control::start::StartParams;
use crate::control::stop::StopParams;
use crate::control::{Gains, Result};

/// What the runner does.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub enum Scenario {
    /// Stand still.
    Stand,
    /// Stand, then at `release_s` start unloading `leg` over `unload_s`, lift
    /// it (hip flexion `lift_hip`, knee flexion `lift_knee`, rad) in `swing_s`
    /// and stand on the other leg.
    OneLeg { leg: usize, release_s: f64, unload_s: f64, swing_s: f64, lift_hip: f64, lift_knee: f64 },
    /// One step and stop: unload and lift `leg` as in `OneLeg`, swing it so
    /// its heel lands `step_length` ahead of the stance ankle at the end of
    /// `swing_s`, then load it and move the COM reference to the middle of
    /// the new base of support over `shift_s` (gait initiation and
    /// termination in one step).
    Step { leg: usize, release_s: f64, unload_s: f64, swing_s: f64, step_length: f64, shift_s: f64 },
    /// Walk on the SLIP's limit cycle, started already at speed at mid single stance (the
    /// stance foot flat on its foot point, the other leg mid-swing, the body moving with
    /// the SLIP mass), or from standing with [`WalkOptions::start_standing`].
    Walk(GaitSpec),
}

impl Scenario {
    /// `(leg, release_s, unload_s, swing_s)` of a scenario that lifts a leg.
    pub(super) fn lift(&self) -> Option<(usize, f64, f64, f64)> {
        match *self {
            Scenario::Stand | Scenario::Walk(_) => None,
            Scenario::OneLeg { leg, release_s, unload_s, swing_s, .. } | Scenario::Step { leg, release_s, unload_s, swing_s, .. } => {
                Some((leg, release_s, unload_s, swing_s))
            }
        }
    }
}

/// Options of [`run`].
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct WalkOptions {
    pub urdf: PathBuf,
    pub duration_s: f64,
    pub dt: f64,
    pub gains: Gains,
    pub scenario: Scenario,
    /// Start posture: ankle joint behind the hip (m), knee angle (negative
    /// is flexion, rad), both legs.
    pub ankle_back: f64,
    pub stance_knee: f64,
    /// Record a time series every this many steps (0: none).
    pub sample_every: usize,
    /// The world's stiction model (default: the elastic anchor,
    /// `contact::Stiction::default()`); `None` leaves Eq. 3.2's velocity-regularised
    /// friction, on which the feet creep.
    pub stiction: Option<crate::contact::Stiction>,
    /// Replace every pad's contact law and parameters with these (centres and radii
    /// kept), e.g. `PadParams::HUNT_CROSSLEY` for Table A.2's point contacts.
    #[serde(skip)]
    pub pads: Option<crate::model::pads::PadParams>,
    /// Leave the pads to Rapier's own rigid contact (the baseline of issue 6): no
    /// contact hook, the loads read back from the solver's impulses.
    pub rigid_contact: bool,
    /// End a walk standing: stop in the double stance of this touchdown ([`crate::control::stop`]).
    pub stop: Option<WalkStop>,
    /// Begin a walk from quiet standing in the SLIP's double-stance stance instead of in
    /// motion ([`crate::control::start`]).
    pub start_standing: Option<StartParams>,
    /// Begin a walk on another gait and change to the walk's over some steps.
    pub gait_change: Option<GaitChange>,
    /// Later changes of gait, planned with the walk, in order of their steps.
    pub planned_changes: Vec<PlannedChange>,
    /// How a walk's double stances split the load between the feet.
    pub double_stance_forces: DoubleStanceForces,
    /// When a walking step's swing foot counts as landed (the stopping step's always on
    /// contact): [`Landing::Planned`] keeps a foot that brushes the ground early under
    /// swing control until the reference's touchdown, which takes away the touch-and-go
    /// landings of [`Landing::OnContact`] on the default gait (see
    /// `docs/experiments/2026-12-24-human-reference.md`).
    pub landing: Landing,
}

/// A walking step's swing foot counts as landed before the reference's touchdown once it
/// carries this (N) under [`Landing::Planned`]: pressed into the ground early, it is on its
/// way to stance.
pub const EARLY_LANDING_N: f64 = 40.0;

/// How a walk on the SLIP splits each double stance's ground force between the feet
/// (the module docs, "Double-stance forces"). Both give each foot the SLIP leg's share of the
/// vertical load and set the centres of pressure alike.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum DoubleStanceForces {
    /// The feet's forces parallel ([`crate::control::feedback::Sharing::GroundWrench`]): walks the widest range of
    /// gaits tried, 1.2 m/s among them.
    #[default]
    Parallel,
    /// Each foot's force leaning like its SLIP leg, toward the mass
    /// ([`crate::control::feedback::Sharing::SlipLegs`]): lower hip torques and COM errors from 0.6 to 1.0 m/s;
    /// 1.2 m/s gaits begun in motion fall with it, [`WalkOptions::fast_from_standing`]
    /// walks with it.
    SlipLegs,
}

/// A walk's first steps on another gait: step 0 (and a start from standing) on `from`,
/// then `steps` steps whose SLIP parameters, speed and foot point go linearly from
/// `from`'s to the walk's, each step on its own limit cycle ([`crate::control::gait::SlipGait::then`]). The
/// torso lean and the landing are the walk's throughout. A stop is made from the walk's
/// gait: changing back to `from` before it stood after fewer stops (see `control::walk`).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct GaitChange {
    pub from: GaitSpec,
    pub steps: usize,
}

/// A change of a walk's gait planned with it: after gait step `after_step`, the SLIP goes
/// to `to` over `steps` steps, as [`Walker::change_gait`] does during a walk (the plan
/// that call makes while step `after_step` is under way, to the rounding of the cycle
/// searches).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct PlannedChange {
    pub after_step: i64,
    pub to: GaitSpec,
    pub steps: usize,
}

/// The most steps a change of gait is spread over (each is one limit-cycle search).
pub const MAX_CHANGE_STEPS: usize = 100;
pub(super) const CHANGE_STEPS_EXPECTED: &str = "a whole number of steps from 1 to 100";

impl GaitChange {
    /// The gait of step `n` of a walk on `to`.
    pub(super) fn spec(&self, to: &GaitSpec, n: i64) -> GaitSpec {
        let w = (n as f64 / self.steps.max(1) as f64).clamp(0.0, 1.0);
        let mix = |a: f64, b: f64| a + (b - a) * w;
        let f = &self.from;
        GaitSpec {
            speed: mix(f.speed, to.speed),
            rest_length: mix(f.rest_length, to.rest_length),
            stiffness: mix(f.stiffness, to.stiffness),
            leg_angle: mix(f.leg_angle, to.leg_angle),
            foot_point: mix(f.foot_point, to.foot_point),
            roll_radius: mix(f.roll_radius, to.roll_radius),
            ..*to
        }
    }
}

/// When and how a walk stops.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct WalkStop {
    /// The touchdown to stop on, counted as `steps_completed`: that step is lengthened to
    /// where the capture point will be.
    pub step: usize,
    pub params: StopParams,
}

impl Default for WalkOptions {
    fn default() -> Self {
        WalkOptions {
            urdf: PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/urdf/sagittal11.urdf")),
            duration_s: 2.0,
            dt: 1e-3,
            gains: Gains::sampled(),
            scenario: Scenario::Stand,
            ankle_back: 0.06,
            stance_knee: -0.3,
            sample_every: 0,
            stiction: Some(crate::contact::Stiction::default()),
            pads: None,
            rigid_contact: false,
            stop: None,
            start_standing: None,
            gait_change: None,
            planned_changes: Vec::new(),
            double_stance_forces: DoubleStanceForces::Parallel,
            landing: Landing::OnContact,
        }
    }
}

impl WalkOptions {
    /// Walking `steps` steps on the SLIP gait `spec` ([`Scenario::Walk`]) with
    /// [`Gains::walking`], from a start already moving: `steps` SLIP steps (of the change
    /// of gait, if any) and 0.1 s.
    pub fn walk(spec: GaitSpec, steps: usize) -> Result<Self> {
        WalkOptions::default().walking(spec, steps)
    }

    /// [`WalkOptions::walk`] with these options' model (the SLIP's mass, and so its step
    /// period, is the model's HAT mass), contact settings and change of gait.
    pub fn walking(self, spec: GaitSpec, steps: usize) -> Result<Self> {
        let mut o = WalkOptions { scenario: Scenario::Walk(spec), gains: Gains::walking(), ..self };
        o.duration_s = walk_gait(&o)?.step_start(steps as i64).0 + 0.1;
        Ok(o)
    }

    /// [`WalkOptions::walking`] begun from quiet standing ([`crate::control::start`]): half a second
    /// standing still, the start, then `steps` steps.
    pub fn starting_from_standing(self) -> Result<Self> {
        let params = StartParams::default();
        let mut o = WalkOptions { start_standing: Some(params), ..self };
        o.duration_s += STANDING_BEFORE_START_S + plan_start(&walk_gait(&o)?, params)?.0.duration();
        Ok(o)
    }

    /// The walk at 1.2 m/s ([`GaitSpec::fast`]) from quiet standing, `steps` steps in all:
    /// it starts on the default gait, changes to [`GaitSpec::brisk`] over 5 steps, after
    /// gait step 8 to the fast gait over 4, and splits its double stances like the SLIP legs
    /// ([`DoubleStanceForces::SlipLegs`]). What it measures is in the module docs ("1.2 m/s
    /// within 1 cm").
    pub fn fast_from_standing(self, steps: usize) -> Result<Self> {
        self.on_the_way_to_fast().walking(GaitSpec::brisk(), steps)?.starting_from_standing()
    }

    /// The gaits and double-stance forces of [`WalkOptions::fast_from_standing`], for a walk
    /// on [`GaitSpec::brisk`] begun from standing (`walking` or `walking_and_stopping`, then
    /// `starting_from_standing`).
    pub fn on_the_way_to_fast(self) -> Self {
        WalkOptions {
            gait_change: Some(GaitChange { from: GaitSpec::default(), steps: 5 }),
            planned_changes: vec![PlannedChange { after_step: 8, to: GaitSpec::fast(), steps: 4 }],
            double_stance_forces: DoubleStanceForces::SlipLegs,
            ..self
        }
    }

    /// [`WalkOptions::walk`] that stops on its last touchdown and stands: `steps` step
    /// periods, the stop's hand-over, settling and shift, then a second of standing.
    pub fn walk_and_stop(spec: GaitSpec, steps: usize) -> Result<Self> {
        WalkOptions::default().walking_and_stopping(spec, steps)
    }

    /// [`WalkOptions::walking`] that stops on its last touchdown, as [`WalkOptions::walk_and_stop`].
    pub fn walking_and_stopping(self, spec: GaitSpec, steps: usize) -> Result<Self> {
        let params = StopParams::default();
        let mut o = self.walking(spec, steps)?;
        o.duration_s += params.duration() + STANDING_AFTER_STOP_S;
        o.stop = Some(WalkStop { step: steps, params });
        Ok(o)
    }

    /// Gait initiation, one step of the right leg and stop, at the parameters that work
    /// (see the module docs): 0.15 m step, knee −0.6 rad stance, 0.6 s swing, 0.8 s shift,
    /// 4 s in all.
    pub fn one_step() -> Self {
        WalkOptions {
            duration_s: 4.0,
            scenario: Scenario::Step { leg: 1, release_s: 0.5, unload_s: 0.5, swing_s: 0.6, step_length: 0.15, shift_s: 0.8 },
            stance_knee: -0.6,
            ..WalkOptions::default()
        }
    }
}
