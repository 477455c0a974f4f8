//! The `slip` scenario: a reduced gait model on its walking limit cycle (Ch. 5.1–5.4).

use serde::{Deserialize, Serialize};

use super::{Given, Result, Run, Settings};
use crate::reduced::{GaitRun, ModelKind, RunOptions, run_gait_with};

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Slip {
    /// `slip`, `aslip` or `laslip`.
    pub model: ModelKind,
    /// Steps to walk on the limit cycle (1 to 1000: the open-loop cycle is unstable).
    pub steps: usize,
    /// Target walking speed of the limit cycle (m/s).
    pub speed: f64,
}

impl Default for Slip {
    fn default() -> Self {
        Slip { model: ModelKind::Slip, steps: 10, speed: 1.2 }
    }
}

impl Settings for Slip {
    const COMMAND: &'static str = "slip";
    fn validate(&self, _: &Given) -> Result<()> {
        crate::range::count("steps", self.steps, 1, 1000)?;
        crate::range::above("speed (m/s)", self.speed, 0.0, 10.0)?;
        Ok(())
    }
}

impl Slip {
    /// The run with its time series (for a recording).
    pub fn run_gait(&self) -> anyhow::Result<GaitRun> {
        Ok(run_gait_with(self.model, self.steps, &RunOptions { speed: self.speed, ..RunOptions::default() })?)
    }
}

impl Run for Slip {
    fn run(&self) -> anyhow::Result<serde_json::Value> {
        Ok(serde_json::to_value(self.run_gait()?)?)
    }
}
