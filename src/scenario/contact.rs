//! `heel-drop` and `drop` scenarios: the contact experiments of Ch. 4.

use serde::{Deserialize, Serialize};

use super::{Given, Result, Run, Settings};
use crate::contact::VolumetricPad;
use crate::experiments::drop::{self, ContactKind, DropParams};
use crate::experiments::heel_drop::{HeelDropParams, HeelDropSummary, LoadCycle};
use crate::sim::GroundKind;

/// The heel pad of Table B.1 through an in vivo style load cycle (Fig. 4.3).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct HeelDrop {
    /// Pad damping a (s/m); Table B.1's heel: 0.0648.
    pub damping: f64,
    /// Pad stiffness k (N/m³); Table B.1's heel: 3.72e7.
    pub stiffness: f64,
    /// Pad radius R (m); Table B.1's heel: 0.0459.
    pub radius: f64,
    /// Peak normal compression speed of the cycle (m/s).
    pub load_rate: f64,
    /// Body mass whose weight is the peak load (kg).
    pub body_mass: f64,
    /// Also find the constant damping that loses this percentage of the loading work.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fit_damping_percent: Option<f64>,
}

impl Default for HeelDrop {
    fn default() -> Self {
        let heel = VolumetricPad::HEEL;
        HeelDrop {
            damping: heel.damping,
            stiffness: heel.stiffness,
            radius: heel.radius,
            load_rate: 0.2,
            body_mass: 80.0,
            fit_damping_percent: None,
        }
    }
}

impl Settings for HeelDrop {
    const COMMAND: &'static str = "heel-drop";
    fn validate(&self, _: &Given) -> Result<()> {
        crate::range::above("body mass (kg)", self.body_mass, 0.0, 1e4)?;
        if let Some(p) = self.fit_damping_percent {
            crate::range::above("fit damping (percent lost)", p, 0.0, 99.9)?;
        }
        Ok(())
    }
}

impl HeelDrop {
    pub fn params(&self) -> HeelDropParams {
        HeelDropParams {
            pad: VolumetricPad {
                radius: self.radius,
                stiffness: self.stiffness,
                damping: self.damping,
                friction: VolumetricPad::HEEL.friction,
            },
            body_weight: self.body_mass * crate::sim::GRAVITY,
            load_rate: self.load_rate,
        }
    }

    /// The summary and the sampled cycle (for a recording).
    pub fn run_cycle(&self) -> anyhow::Result<(HeelDropSummary, LoadCycle)> {
        Ok(self.params().run(self.fit_damping_percent)?)
    }
}

impl Run for HeelDrop {
    fn run(&self) -> anyhow::Result<serde_json::Value> {
        Ok(serde_json::to_value(self.run_cycle()?.0)?)
    }
}

/// One pad sphere carrying a mass, dropped until it rests.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Drop {
    /// 2 (rapier2d, sagittal plane) or 3 (rapier3d).
    pub dim: u8,
    pub ground: GroundKind,
    pub contact: ContactKind,
    /// Carried mass (kg).
    pub mass: f64,
    /// Pad radius (m).
    pub radius: f64,
    /// Volumetric stiffness k (N/m³); Hunt–Crossley uses Table A.2's.
    pub stiffness: f64,
    /// Volumetric damping a (s/m).
    pub damping: f64,
    /// Initial gap under the sphere (m).
    pub height: f64,
    /// Give up after this much simulated time (s).
    pub max_time: f64,
}

impl Default for Drop {
    fn default() -> Self {
        let d = DropParams::default();
        Drop {
            dim: d.dim,
            ground: d.ground,
            contact: d.contact,
            mass: d.mass,
            radius: d.radius,
            stiffness: d.stiffness,
            damping: d.damping,
            height: d.height,
            max_time: d.max_time,
        }
    }
}

impl Settings for Drop {
    const COMMAND: &'static str = "drop";
    fn inapplicable(&self) -> Vec<&'static str> {
        if self.contact == ContactKind::HuntCrossley { vec!["stiffness", "damping"] } else { Vec::new() }
    }
    fn validate(&self, given: &Given) -> Result<()> {
        given.refuse(&self.inapplicable(), "a Hunt–Crossley pad (Table A.2's law)")?;
        self.params().validate().map_err(|e| super::ScenarioError::Invalid(e.to_string()))
    }
}

impl Drop {
    pub fn params(&self) -> DropParams {
        DropParams {
            dim: self.dim,
            ground: self.ground,
            contact: self.contact,
            mass: self.mass,
            radius: self.radius,
            stiffness: self.stiffness,
            damping: self.damping,
            height: self.height,
            max_time: self.max_time,
        }
    }
}

impl Run for Drop {
    fn run(&self) -> anyhow::Result<serde_json::Value> {
        Ok(serde_json::to_value(drop::run(&self.params())?)?)
    }
}
