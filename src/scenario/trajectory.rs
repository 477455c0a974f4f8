//! The `trajectory-walk` scenario: the thesis's Ch. 3 joint-trajectory walker
//! (`control::trajectory`), its settings as they are.

use super::{Given, Result, Run, Settings};
use crate::control::trajectory::{self, TrajectoryOptions};

impl Settings for TrajectoryOptions {
    const COMMAND: &'static str = "trajectory-walk";
    fn validate(&self, given: &Given) -> Result<()> {
        if self.gait.is_some() {
            given.refuse(&["gait_source"], "given `gait` trajectories")?;
        }
        crate::range::count("steps", self.steps, 1, 10_000)?;
        crate::range::within("speed (m/s)", self.speed, 0.0, 3.0)?;
        crate::range::above("max_time_s", self.max_time_s, 0.0, 3600.0)?;
        crate::range::within("dt (s)", self.dt, 1e-4, 5e-3)?;
        if let Some(g) = &self.gait {
            crate::range::above("gait.period_s", g.period_s, 0.2, 5.0)?;
            crate::range::within("gait.start_phase", g.start_phase, 0.0, 1.0)?;
        }
        Ok(())
    }
    fn inapplicable(&self) -> Vec<&'static str> {
        vec!["gait_source"]
    }
    /// The trajectories the run follows, designed ones included, so that the echo replays
    /// without designing again and a search can start from its numbers.
    fn echo(&self) -> serde_json::Value {
        let resolved = self.resolved().unwrap_or_else(|_| self.clone());
        let mut v = serde_json::to_value(&resolved).unwrap_or_default();
        if let Some(m) = v.as_object_mut() {
            m.remove("gait_source");
            m.insert("command".into(), serde_json::Value::String(Self::COMMAND.into()));
        }
        v
    }
}

impl Run for TrajectoryOptions {
    fn run(&self) -> anyhow::Result<serde_json::Value> {
        Ok(serde_json::to_value(trajectory::run(self)?)?)
    }
}
