//! The scenario options every simulation command shares, and `gaitlab run`.

use std::path::PathBuf;

use clap::Args;
use gaitlab::scenario::{self, Given, Override, Settings};

#[derive(Args, Debug, Clone, Default)]
pub struct ScenarioArgs {
    /// Read the run's settings from this scenario file (TOML; its keys are those of the
    /// command's JSON `scenario`; presets in `scenarios/`). Flags override its keys.
    #[arg(long, value_name = "FILE.toml", help_heading = "Scenario")]
    pub config: Option<PathBuf>,
    /// Set one key of the scenario, after the file and the flags (`--set slip.stiffness=25000`,
    /// `--set mode=stand`); repeatable.
    #[arg(long = "set", value_name = "KEY=VALUE", help_heading = "Scenario")]
    pub set: Vec<String>,
}

impl ScenarioArgs {
    /// The command's settings: defaults, the file, the flags given (`shortcuts`), the `--set`s.
    pub fn load<S: Settings>(&self, shortcuts: Vec<Override>) -> anyhow::Result<(S, Given)> {
        let mut overrides = shortcuts;
        for s in &self.set {
            overrides.push(Override::parse(s)?);
        }
        Ok(match &self.config {
            Some(path) => scenario::load_file::<S>(path, &overrides)?,
            None => scenario::load::<S>(None, &overrides)?,
        })
    }
}

/// The overrides of the flags a user gave: `(key, value)` for each `Some`.
#[macro_export]
macro_rules! shortcuts {
    ($( $key:literal => $value:expr ),* $(,)?) => {{
        let mut v: Vec<gaitlab::scenario::Override> = Vec::new();
        $( if let Some(x) = &$value { v.push(gaitlab::scenario::Override::of($key, x)); } )*
        v
    }};
}

#[derive(Args, Debug)]
pub struct RunArgs {
    /// The scenario file; its `command` key names the command that runs it.
    #[arg(value_name = "SCENARIO.toml")]
    pub file: PathBuf,
    /// Set one key of the scenario (`--set speed=0.8`); repeatable.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Print the summary as JSON on stdout.
    #[arg(long)]
    pub json: bool,
    /// Save a Rerun recording to this .rrd file.
    #[arg(long, value_name = "FILE")]
    pub rrd: Option<PathBuf>,
}

impl RunArgs {
    /// The command line of the command the file names: `gaitlab COMMAND --config FILE ...`.
    pub fn command_line(&self) -> anyhow::Result<Vec<String>> {
        let name = self.file.display().to_string();
        let text = std::fs::read_to_string(&self.file).map_err(|e| anyhow::anyhow!("{name}: cannot read: {e}"))?;
        let command = scenario::command_of(&text, &name)?;
        let mut argv = vec!["gaitlab".to_string(), command, "--config".into(), name];
        for s in &self.set {
            argv.extend(["--set".to_string(), s.clone()]);
        }
        if self.json {
            argv.push("--json".into());
        }
        if let Some(rrd) = &self.rrd {
            argv.extend(["--rrd".to_string(), rrd.display().to_string()]);
        }
        Ok(argv)
    }
}
