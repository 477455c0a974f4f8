//! `push` and `stand` scenarios: the 3D humanoid's balance and push recovery (Ch. 7).

use std::path::PathBuf;

use serde::{Deserialize, Serialize};

use super::{Given, Result, Run, Settings};
use crate::stepping::push::{self, PushOptions};
use crate::stepping::stand::{self, StandOptions};

/// Stand the humanoid, push its torso, let it recover.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Push {
    /// Humanoid URDF with a floating root and pads (none: `urdf/humanoid3d.urdf`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub model: Option<PathBuf>,
    /// Impulse at the torso COM (N s).
    pub impulse: f64,
    /// Direction from the model's forward (+x), counter-clockwise seen from above (degrees).
    pub direction: f64,
    /// Quiet standing before the push (s).
    pub settle: f64,
    /// Longest run after the push (s).
    pub seconds: f64,
    /// Step when the 3DFPE and the capture point leave the support polygon (false: the
    /// centre of pressure alone balances).
    pub stepping: bool,
}

impl Default for Push {
    fn default() -> Self {
        let d = PushOptions::default();
        Push { model: None, impulse: d.impulse_ns, direction: 0.0, settle: d.settle_s, seconds: d.max_time_s, stepping: true }
    }
}

impl Settings for Push {
    const COMMAND: &'static str = "push";
    fn validate(&self, _: &Given) -> Result<()> {
        self.options().validate().map_err(|e| super::ScenarioError::Invalid(e.to_string()))
    }
}

impl Push {
    pub fn options(&self) -> PushOptions {
        PushOptions {
            model: self.model.clone(),
            impulse_ns: self.impulse,
            direction_deg: self.direction,
            settle_s: self.settle,
            max_time_s: self.seconds,
            stepping: self.stepping,
            ..PushOptions::default()
        }
    }
}

impl Run for Push {
    fn run(&self) -> anyhow::Result<serde_json::Value> {
        Ok(serde_json::to_value(push::run(&self.options())?)?)
    }
}

/// Quiet standing of the humanoid on its pads.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Stand {
    #[serde(skip_serializing_if = "Option::is_none")]
    pub model: Option<PathBuf>,
    /// Simulated time (s).
    pub seconds: f64,
}

impl Default for Stand {
    fn default() -> Self {
        Stand { model: None, seconds: 10.0 }
    }
}

impl Settings for Stand {
    const COMMAND: &'static str = "stand";
    fn validate(&self, _: &Given) -> Result<()> {
        crate::range::above("stand time (s)", self.seconds, 0.0, 3600.0)?;
        Ok(())
    }
}

impl Stand {
    pub fn options(&self) -> StandOptions {
        StandOptions { model: self.model.clone(), seconds: self.seconds, ..StandOptions::default() }
    }
}

impl Run for Stand {
    fn run(&self) -> anyhow::Result<serde_json::Value> {
        Ok(serde_json::to_value(stand::run(&self.options())?)?)
    }
}
