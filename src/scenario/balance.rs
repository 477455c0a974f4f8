//! `fpe` and `euler-pendulum` scenarios: the balance estimators of Ch. 6–7.

use std::path::PathBuf;

use serde::{Deserialize, Serialize};

use super::{Given, Result, Run, ScenarioError, Settings};
use crate::balance::portrait::{EulerPortrait, EulerPortraitOptions, PortraitSpec, classify_portraits};
use crate::balance::{FpeOptions, FpeReport, PlaneSpin, fpe_report, parse_fpe_state};

/// The 3DFPE and capture point of a whole-body state in a STATE.json file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Fpe {
    /// The STATE.json file (keys in `balance::state_json`).
    pub state: PathBuf,
    /// `eq-7-48` (the thesis, as Millard's own implementation) or `com-momentum`.
    pub plane_spin: PlaneSpin,
}

impl Default for Fpe {
    fn default() -> Self {
        Fpe { state: PathBuf::new(), plane_spin: PlaneSpin::default() }
    }
}

impl Settings for Fpe {
    const COMMAND: &'static str = "fpe";
    fn validate(&self, _: &Given) -> Result<()> {
        if self.state.as_os_str().is_empty() {
            return Err(ScenarioError::Invalid("fpe: `state` names no STATE.json file".into()));
        }
        Ok(())
    }
}

impl Fpe {
    pub fn report(&self) -> anyhow::Result<FpeReport> {
        use anyhow::Context;
        let name = self.state.display();
        let text = std::fs::read_to_string(&self.state).with_context(|| format!("reading {name}"))?;
        let options = FpeOptions { plane_spin: self.plane_spin, ..FpeOptions::default() };
        parse_fpe_state(&text).and_then(|input| fpe_report(&input, &options)).with_context(|| format!("in {name}"))
    }
}

impl Run for Fpe {
    fn run(&self) -> anyhow::Result<serde_json::Value> {
        Ok(serde_json::to_value(self.report()?)?)
    }
}

/// The Euler pendulum's phase portraits (Fig. 7.5).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct EulerPendulum {
    /// One panel per initial spin θ̇ (rad/s); Fig. 7.5 has 0 and 5.
    pub theta_dots: Vec<f64>,
    /// Cells along α and along α̇.
    pub cells: [usize; 2],
}

impl Default for EulerPendulum {
    fn default() -> Self {
        let spec = PortraitSpec::fig_7_5(0.0);
        EulerPendulum { theta_dots: vec![0.0, 5.0], cells: [spec.n_alpha, spec.n_alpha_dot] }
    }
}

impl Settings for EulerPendulum {
    const COMMAND: &'static str = "euler-pendulum";
    fn validate(&self, _: &Given) -> Result<()> {
        crate::range::count("panels (theta_dots)", self.theta_dots.len(), 1, 8)?;
        for &t in &self.theta_dots {
            crate::range::within("theta_dot (rad/s)", t, -100.0, 100.0)?;
        }
        for &n in &self.cells {
            crate::range::count("cells", n, 2, 1000)?;
        }
        Ok(())
    }
}

impl EulerPendulum {
    pub fn options(&self) -> EulerPortraitOptions {
        let mut o = EulerPortraitOptions { theta_dots: self.theta_dots.clone(), ..EulerPortraitOptions::default() };
        o.spec.n_alpha = self.cells[0];
        o.spec.n_alpha_dot = self.cells[1];
        o
    }
}

impl Run for EulerPendulum {
    fn run(&self) -> anyhow::Result<serde_json::Value> {
        let p: EulerPortrait = classify_portraits(&self.options())?;
        Ok(serde_json::to_value(p)?)
    }
}
