//! The `walk` scenario: the 11-dof sagittal model under torso-tracking control (Ch. 5.5).
//!
//! `mode` is explicit: `stand` (quiet standing), `step` (one step from standing and stop)
//! or `walk` (`steps` steps on the SLIP gait, from quiet standing unless `start =
//! "in-motion"`). Keys that shape a walk are refused in the other modes; `gait` names a
//! ready gait in place of `speed` and the `slip` keys.

use std::path::PathBuf;

use serde::{Deserialize, Serialize};

use super::{Given, Result, Run, ScenarioError, Settings};
use crate::control::gait::GaitSpec;
use crate::control::phase::Landing;
use crate::control::stop::StopPlacement;
use crate::control::walk::{self, DoubleStanceForces, GaitChange, WalkOptions, WalkSample, WalkSummary};
use crate::experiments::reference_grf::{self, GrfComparison};
use crate::sim::dim2::World;

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Mode {
    /// Quiet standing on both feet.
    Stand,
    /// Gait initiation, one step with the right leg, and stop.
    Step,
    /// `steps` steps on the SLIP gait.
    #[default]
    Walk,
}

/// Where a walk begins.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Start {
    /// Quiet standing in the SLIP's double-stance stance, gathered into the walk.
    #[default]
    Standing,
    /// Mid single stance, already moving with the SLIP.
    InMotion,
}

/// The gaits ready to walk.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Preset {
    /// `GaitSpec::default()`, 0.6 m/s, parallel double-stance forces.
    Default,
    /// `GaitSpec::brisk()`, 1.0 m/s, forces leaning like the SLIP legs; from standing it is
    /// reached from the default gait over 5 steps.
    Brisk,
    /// `GaitSpec::fast()`, 1.2 m/s, reached from standing through `brisk`.
    Fast,
}

/// The rest lengths (HAT COM to ground, m) a human reference at the default rest length
/// tries, in order, for a start the model can take.
pub const HUMAN_REST_LENGTHS_M: &[f64] = &[1.25, 1.27, 1.29, 1.23];

/// The reduced model a walk tracks.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Reference {
    /// The point-foot SLIP of the `slip` keys.
    #[default]
    Point,
    /// The roller-foot SLIP chosen from `speed` alone (`reduced::human_gait`): human step
    /// length and cadence; `slip.rest_length` and `slip.foot_point` are kept (at the
    /// default rest length, the first of [`HUMAN_REST_LENGTHS_M`] the model can start
    /// from is taken), its stiffness, leg angle and roll radius chosen.
    Human,
}

/// When a walking step's swing foot counts as landed.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum LandingRule {
    /// At its first contact late in the swing.
    #[default]
    OnContact,
    /// At the reference's touchdown, or once it carries `control::walk::EARLY_LANDING_N`.
    Planned,
}

/// Centre-of-pressure travel per stance of the human reference (m): within the 0.148 m
/// between the heel and forefoot pad centres of `sagittal11`.
pub const HUMAN_COP_TRAVEL_M: f64 = 0.13;

/// Foot contact.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Contact {
    /// The model's own volumetric pads (Table B.1 in sagittal11).
    #[default]
    Volumetric,
    /// Table A.2's Hunt–Crossley points at the pad spheres.
    HuntCrossley,
    /// Rapier's own rigid contact on the pad spheres.
    Rigid,
}

/// The SLIP reference's shape.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Slip {
    /// Leg rest length, HAT COM to ground (m).
    pub rest_length: f64,
    /// Leg stiffness (N/m).
    pub stiffness: f64,
    /// Angle between the legs at touchdown (rad).
    pub leg_angle: f64,
    /// Where the SLIP's foot point sits on the flat foot, ahead of the ankle (m).
    pub foot_point: f64,
    /// Radius of the SLIP's roller foot (m; 0 for a point foot).
    pub roll_radius: f64,
}

impl Default for Slip {
    fn default() -> Self {
        let g = GaitSpec::default();
        Slip {
            rest_length: g.rest_length,
            stiffness: g.stiffness,
            leg_angle: g.leg_angle,
            foot_point: g.foot_point,
            roll_radius: g.roll_radius,
        }
    }
}

/// A walk's first steps on another gait, changing to the walk's.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Change {
    /// The starting gait's speed (m/s).
    pub from_speed: f64,
    /// Begin on the default gait's SLIP (rest length, stiffness, leg angle, foot point).
    pub on_default_slip: bool,
    /// Steps over which the speed changes to the walk's.
    pub steps: usize,
}

impl Default for Change {
    fn default() -> Self {
        Change { from_speed: GaitSpec::default().speed, on_default_slip: false, steps: 4 }
    }
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Walk {
    pub mode: Mode,
    /// Planar gait model URDF (none: `urdf/sagittal11.urdf`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub model: Option<PathBuf>,
    /// Control and physics step (s).
    pub dt: f64,
    /// Simulated time (s; none: what the mode needs).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub seconds: Option<f64>,
    pub contact: Contact,
    /// Compare the stances' vertical forces with the measured human half cycle in this
    /// OpenSim `.sto` file (e.g. `tests/data/referenceGRF.sto`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reference_grf: Option<PathBuf>,
    /// Walk: steps to take.
    pub steps: usize,
    pub start: Start,
    /// Walk: stop on the last touchdown and stand.
    pub stop: bool,
    /// Where the stopping step goes: `fpe` or `capture-point`.
    pub stop_at: StopPlacement,
    /// A ready gait, in place of `speed`, `slip`, `torso_lean`, `landing_toe_down` and
    /// `double_stance_forces`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub gait: Option<Preset>,
    /// Walking speed of the SLIP reference (m/s).
    pub speed: f64,
    /// `point` (the `slip` keys) or `human` (chosen from `speed`).
    pub reference: Reference,
    pub slip: Slip,
    /// Forward lean of the torso held while walking (rad).
    pub torso_lean: f64,
    /// Toe-down pitch of the swing foot at each landing (rad; negative: heel first).
    pub landing_toe_down: f64,
    pub double_stance_forces: DoubleStanceForces,
    /// `on-contact` or `planned` (no touch-and-go on the default gait).
    pub landing: LandingRule,
    /// Begin on another gait and change to this one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub change: Option<Change>,
}

impl Default for Walk {
    fn default() -> Self {
        let g = GaitSpec::default();
        Walk {
            mode: Mode::Walk,
            model: None,
            dt: WalkOptions::default().dt,
            seconds: None,
            contact: Contact::Volumetric,
            reference_grf: None,
            steps: 20,
            start: Start::Standing,
            stop: false,
            stop_at: StopPlacement::Fpe,
            gait: None,
            speed: g.speed,
            reference: Reference::Point,
            slip: Slip::default(),
            torso_lean: g.torso_lean,
            landing_toe_down: g.landing_toe_down,
            double_stance_forces: DoubleStanceForces::Parallel,
            landing: LandingRule::OnContact,
            change: None,
        }
    }
}

/// The keys a named `gait` sets itself.
const PRESET_KEYS: [&str; 7] = ["speed", "reference", "slip", "torso_lean", "landing_toe_down", "double_stance_forces", "change"];

/// The keys that shape a walk, refused in the other modes.
const WALK_KEYS: [&str; 13] = [
    "landing",
    "steps",
    "start",
    "stop",
    "stop_at",
    "gait",
    "speed",
    "reference",
    "slip",
    "torso_lean",
    "landing_toe_down",
    "double_stance_forces",
    "change",
];

/// The `slip` keys the human reference chooses itself.
const CHOSEN_BY_HUMAN: [&str; 3] = ["slip.stiffness", "slip.leg_angle", "slip.roll_radius"];

impl Settings for Walk {
    const COMMAND: &'static str = "walk";
    fn inapplicable(&self) -> Vec<&'static str> {
        match self.mode {
            Mode::Stand | Mode::Step => WALK_KEYS.to_vec(),
            Mode::Walk => {
                let mut out = if self.gait.is_some() { PRESET_KEYS.to_vec() } else { Vec::new() };
                if !self.stop {
                    out.push("stop_at");
                }
                if self.gait.is_none() && self.reference == Reference::Human {
                    out.extend(CHOSEN_BY_HUMAN);
                }
                out
            }
        }
    }
    fn validate(&self, given: &Given) -> Result<()> {
        match self.mode {
            Mode::Stand => given.refuse(&WALK_KEYS, "mode `stand` (quiet standing)")?,
            Mode::Step => given.refuse(&WALK_KEYS, "mode `step` (one step from standing and stop)")?,
            Mode::Walk => {
                if self.steps < 2 {
                    return Err(ScenarioError::Invalid(format!(
                        "a walk takes 2 steps or more, got steps = {}: one step and stop is mode `step`, quiet standing mode `stand`",
                        self.steps
                    )));
                }
                crate::range::count("steps", self.steps, 2, 100_000)?;
                if self.gait.is_some() {
                    given.refuse(&PRESET_KEYS, "a walk on a named `gait`")?;
                }
                if !self.stop {
                    given.refuse(&["stop_at"], "a walk without `stop`")?;
                }
                if self.reference == Reference::Human {
                    given.refuse(&CHOSEN_BY_HUMAN, "`reference = human`, which chooses them from the speed")?;
                    // Where its cycles are gaits (at 1.8 m/s the only one found is a crouch).
                    crate::range::within("speed (m/s) of the human reference", self.speed, 0.5, 1.6)?;
                }
                crate::range::above("speed (m/s)", self.speed, 0.0, 3.0)?;
                if let Some(c) = &self.change {
                    crate::range::above("change.from_speed (m/s)", c.from_speed, 0.0, 3.0)?;
                    crate::range::count("change.steps", c.steps, 1, walk::MAX_CHANGE_STEPS)?;
                }
            }
        }
        crate::range::within("dt (s)", self.dt, walk::MIN_DT_S, walk::MAX_DT_S)?;
        if let Some(s) = self.seconds {
            crate::range::above("seconds", s, 0.0, 86_400.0)?;
        }
        Ok(())
    }
}

impl Walk {
    /// The walker's options for these settings. A human reference at the default rest
    /// length takes the first of [`HUMAN_REST_LENGTHS_M`] whose start pose the model can
    /// take (at 0.8 m/s the default's puts an ankle past its limit): the gait from the
    /// speed alone, the same choice every time.
    pub fn options(&self) -> anyhow::Result<WalkOptions> {
        let auto = self.mode == Mode::Walk
            && self.gait.is_none()
            && self.reference == Reference::Human
            && self.slip.rest_length == GaitSpec::default().rest_length;
        if !auto {
            return self.options_at(self.slip.rest_length);
        }
        let mut first = None;
        for &r in HUMAN_REST_LENGTHS_M {
            let tried = self.options_at(r).and_then(|o| walk::Walker::new(&o).map(|_| o).map_err(anyhow::Error::from));
            match tried {
                Ok(o) => return Ok(o),
                Err(e) => {
                    first.get_or_insert(e);
                }
            }
        }
        let e = first.expect("rest lengths were tried");
        Err(e.context(format!(
            "reference = human at {} m/s: no start at rest lengths {HUMAN_REST_LENGTHS_M:?} m (set slip.rest_length to choose one)",
            self.speed
        )))
    }

    /// [`Walk::options`] with the human reference's rest length `rest_length` (m).
    fn options_at(&self, rest_length: f64) -> anyhow::Result<WalkOptions> {
        let urdf = self.model.clone().unwrap_or_else(|| WalkOptions::default().urdf);
        let mut o = match self.mode {
            Mode::Stand => WalkOptions { scenario: walk::Scenario::Stand, ..WalkOptions::default() },
            Mode::Step => WalkOptions::one_step(),
            Mode::Walk => {
                let spec = match self.gait {
                    None if self.reference == Reference::Human => {
                        let (_, _, map) = walk::load_model(&WalkOptions { urdf: urdf.clone(), ..WalkOptions::default() })?;
                        GaitSpec {
                            torso_lean: self.torso_lean,
                            landing_toe_down: self.landing_toe_down,
                            ..GaitSpec::human(self.speed, map.hat_mass, rest_length, HUMAN_COP_TRAVEL_M, self.slip.foot_point)
                                .map_err(|e| anyhow::anyhow!("reference = human at {} m/s: {e}", self.speed))?
                        }
                    }
                    None => GaitSpec {
                        speed: self.speed,
                        rest_length: self.slip.rest_length,
                        stiffness: self.slip.stiffness,
                        leg_angle: self.slip.leg_angle,
                        foot_point: self.slip.foot_point,
                        roll_radius: self.slip.roll_radius,
                        torso_lean: self.torso_lean,
                        landing_toe_down: self.landing_toe_down,
                    },
                    Some(Preset::Default) => GaitSpec::default(),
                    // The fast walk is a walk on the brisk gait that changes to the fast one.
                    Some(Preset::Brisk | Preset::Fast) => GaitSpec::brisk(),
                };
                let gait_change = self.change.as_ref().map(|c| {
                    let slip = if c.on_default_slip {
                        GaitSpec { torso_lean: spec.torso_lean, landing_toe_down: spec.landing_toe_down, ..GaitSpec::default() }
                    } else {
                        spec
                    };
                    GaitChange { from: GaitSpec { speed: c.from_speed, ..slip }, steps: c.steps }
                });
                // The gait's period comes from the model's HAT mass: the model first.
                let mut model = WalkOptions { urdf: urdf.clone(), gait_change, ..WalkOptions::default() };
                match (self.gait, self.start) {
                    (Some(Preset::Fast), _) => model = model.on_the_way_to_fast(),
                    // From standing, brisk is reached as the fast walk reaches it: from the
                    // default gait over 5 steps.
                    (Some(Preset::Brisk), Start::Standing) => {
                        model = WalkOptions { planned_changes: Vec::new(), ..model.on_the_way_to_fast() };
                    }
                    (Some(Preset::Brisk), Start::InMotion) => model.double_stance_forces = DoubleStanceForces::SlipLegs,
                    _ => model.double_stance_forces = self.double_stance_forces,
                }
                let o = if self.stop { model.walking_and_stopping(spec, self.steps)? } else { model.walking(spec, self.steps)? };
                if self.start == Start::Standing || self.gait == Some(Preset::Fast) { o.starting_from_standing()? } else { o }
            }
        };
        if let Some(ws) = o.stop.as_mut() {
            ws.params.placement = self.stop_at;
        }
        o.landing = match self.landing {
            LandingRule::OnContact => Landing::OnContact,
            LandingRule::Planned => Landing::Planned { early_n: walk::EARLY_LANDING_N },
        };
        match self.contact {
            Contact::Volumetric => {}
            Contact::HuntCrossley => o.pads = Some(crate::model::pads::PadParams::HUNT_CROSSLEY),
            Contact::Rigid => o.rigid_contact = true,
        }
        o.urdf = urdf;
        o.dt = self.dt;
        if let Some(seconds) = self.seconds {
            o.duration_s = seconds;
        }
        Ok(o)
    }

    /// Runs the walk, showing `observe` the world and each control step's sample (for a
    /// recording or a CSV file).
    pub fn run_with(&self, observe: impl FnMut(&World, &WalkSample)) -> anyhow::Result<WalkReport> {
        self.run_options_with(&self.options()?, observe)
    }

    /// [`Walk::run_with`] on options already made by [`Walk::options`] (a human
    /// reference's gait choice takes seconds; a caller that has them need not choose twice).
    pub fn run_options_with(&self, opts: &WalkOptions, mut observe: impl FnMut(&World, &WalkSample)) -> anyhow::Result<WalkReport> {
        let reference = self.reference_grf.as_deref().map(reference_grf::read_sto).transpose()?;
        let (mut time, mut loads) = (Vec::new(), [Vec::new(), Vec::new()]);
        let summary = walk::run_with(opts, |world, sample| {
            if reference.is_some() {
                time.push(sample.t);
                for f in 0..2 {
                    loads[f].push(sample.loads[f]);
                }
            }
            observe(world, sample);
        })?;
        // A walk that ended before a whole stance still reports how it ended.
        let (grf_comparison, grf_comparison_error) =
            match reference.map(|r| reference_grf::compare(&r, &time, [&loads[0], &loads[1]], summary.body_weight_n, GRF_SMOOTHING_S)) {
                None => (None, None),
                Some(Ok(c)) => (Some(c), None),
                Some(Err(e)) => (None, Some(e.to_string())),
            };
        let grf_rms_from_reference_bw = grf_comparison.as_ref().map(|c| c.rms_difference_bw);
        Ok(WalkReport { summary, grf_rms_from_reference_bw, grf_comparison, grf_comparison_error })
    }
}

/// The model's loads are smoothed over this before their stances are compared (s): the
/// pads' 30 Hz bounce is not in force-plate data sampled at about 100 Hz.
const GRF_SMOOTHING_S: f64 = 0.03;

/// The walk's summary, with the GRF comparison when one was asked for.
#[derive(Clone, Debug, Serialize)]
pub struct WalkReport {
    #[serde(flatten)]
    pub summary: WalkSummary,
    /// RMS distance of the mean stance's vertical force from the reference's (body
    /// weights; `grf_comparison.rms_difference_bw`), when one was asked for.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub grf_rms_from_reference_bw: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub grf_comparison: Option<GrfComparison>,
    /// Why no comparison was made, when one was asked for.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub grf_comparison_error: Option<String>,
}

impl Run for Walk {
    fn run(&self) -> anyhow::Result<serde_json::Value> {
        Ok(serde_json::to_value(self.run_with(|_, _| {})?)?)
    }
}
