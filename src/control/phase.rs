//! Gait phase state machine (thesis Fig. 5.9A, with the transitions the thesis
//! left open): swing → heel contact → double stance → push-off → swing.
//!
//! Transitions are made continuous rather than abrupt:
//! - contact is detected from measured pad load with hysteresis (on above
//!   `on_n`, off below `off_n`), so pad chatter does not toggle the phase;
//! - in double stance the two legs share the torso load in proportion to their
//!   measured vertical loads (Eqs. 5.65–5.67, see [`super::feedback`]), so a
//!   foot that touches down takes load as its pads compress and a trailing foot
//!   sheds it as it unloads: the controller's output is continuous through
//!   heel contact and lift-off;
//! - a leg enters swing only once it is nearly unloaded (`off_n`), and its
//!   swing is planned from its measured state ([`super::swing`]).

/// Which legs are in stance.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub enum Phase {
    /// Both feet loaded; `leading` touched down last (`None` in quiet standing).
    Double { leading: Option<usize> },
    /// One foot loaded, the other swinging.
    Single { stance: usize },
}

/// Hysteresis thresholds on foot vertical load (N).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactThresholds {
    pub on_n: f64,
    pub off_n: f64,
}

impl Default for ContactThresholds {
    fn default() -> Self {
        ContactThresholds { on_n: 15.0, off_n: 10.0 }
    }
}

/// What changed in one update.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Transition {
    None,
    /// Leg touched down: single → double stance.
    Touchdown(usize),
    /// Leg lifted off: double → single stance.
    LiftOff(usize),
}

/// When a swinging foot's contact counts as its touchdown.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Landing {
    /// At its first load above `on_n` once the swing is `min_swing_phase` through.
    #[default]
    OnContact,
    /// At the swing's planned end (phase 1: the reference's touchdown), or earlier once
    /// the foot carries `early_n`. A foot that brushes the ground before its planned
    /// touchdown stays under swing control and is pressed on to its landing, instead of
    /// being handed a stance share of zero and lifting off again (touch-and-go).
    Planned { early_n: f64 },
}

/// The phase machine: phase plus per-foot contact flags.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PhaseMachine {
    pub phase: Phase,
    pub thresholds: ContactThresholds,
    /// Swing phase at which touchdown may be accepted (guards against the
    /// swing foot scuffing right after lift-off).
    pub min_swing_phase: f64,
    pub landing: Landing,
}

impl PhaseMachine {
    pub fn standing() -> Self {
        PhaseMachine {
            phase: Phase::Double { leading: None },
            thresholds: ContactThresholds::default(),
            min_swing_phase: 0.85,
            landing: Landing::OnContact,
        }
    }

    /// Advances the machine given the measured foot loads, the swing phase
    /// of the swinging leg (if any) and whether the controller requests the
    /// trailing leg to push off (`release`: the trailing leg of a double
    /// stance is allowed to leave once its load drops below `off_n`).
    pub fn update(&mut self, loads: [f64; 2], swing_phase: f64, release: Option<usize>) -> Transition {
        match self.phase {
            Phase::Single { stance } => {
                let swing = 1 - stance;
                let landed = match self.landing {
                    Landing::OnContact => loads[swing] > self.thresholds.on_n,
                    Landing::Planned { early_n } => (swing_phase >= 1.0 && loads[swing] > self.thresholds.on_n) || loads[swing] > early_n,
                };
                if swing_phase >= self.min_swing_phase && landed {
                    self.phase = Phase::Double { leading: Some(swing) };
                    return Transition::Touchdown(swing);
                }
            }
            Phase::Double { .. } => {
                if let Some(leg) = release
                    && loads[leg] < self.thresholds.off_n
                {
                    self.phase = Phase::Single { stance: 1 - leg };
                    return Transition::LiftOff(leg);
                }
            }
        }
        Transition::None
    }
}
