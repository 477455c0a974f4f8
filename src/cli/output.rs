//! Options every experiment shares: `--json` and the Rerun sinks.

use std::path::PathBuf;

use clap::Args;

#[derive(Args, Debug, Clone, Default)]
pub struct OutputArgs {
    /// Print the summary as JSON on stdout.
    #[arg(long)]
    pub json: bool,
    /// Save a Rerun recording to this .rrd file.
    #[arg(long, value_name = "FILE")]
    pub rrd: Option<PathBuf>,
    /// Stream to a running Rerun viewer (default rerun+http://127.0.0.1:9876/proxy).
    #[arg(long, value_name = "ADDR", num_args = 0..=1, default_missing_value = "")]
    pub connect: Option<String>,
}

#[cfg(feature = "rerun")]
pub type Recorder = gaitlab::record::Recorder;
#[cfg(not(feature = "rerun"))]
pub type Recorder = ();

impl OutputArgs {
    /// The recorder the flags ask for, if any.
    pub fn recorder(&self, app: &'static str) -> anyhow::Result<Option<Recorder>> {
        #[cfg(feature = "rerun")]
        {
            use gaitlab::record::Sink;
            let sink = match (&self.rrd, &self.connect) {
                (Some(path), _) => Sink::File(path.clone()),
                (None, Some(addr)) if addr.is_empty() => Sink::Viewer(None),
                (None, Some(addr)) => Sink::Viewer(Some(addr.clone())),
                (None, None) => return Ok(None),
            };
            Ok(Some(gaitlab::record::Recorder::new(app, &sink)?))
        }
        #[cfg(not(feature = "rerun"))]
        {
            let _ = app;
            if self.rrd.is_some() || self.connect.is_some() {
                anyhow::bail!("this gaitlab was built without the `rerun` feature: --rrd and --connect are unavailable");
            }
            Ok(None)
        }
    }

    /// Prints the summary: JSON, or one `key: value` line per field.
    pub fn print<T: serde::Serialize>(&self, summary: &T) -> anyhow::Result<()> {
        let value = serde_json::to_value(summary)?;
        if self.json {
            println!("{}", serde_json::to_string_pretty(&value)?);
        } else if let serde_json::Value::Object(map) = value {
            for (k, v) in map {
                println!("{k}: {v}");
            }
        }
        Ok(())
    }
}

/// A progress bar over the `dt` steps of `seconds` of simulation, hidden for short runs
/// and with `--json` (stdout is then for the summary).
pub fn progress(seconds: f64, dt: f64, json: bool) -> indicatif::ProgressBar {
    let steps = (seconds / dt).round() as u64;
    let bar = if json || seconds < 5.0 { indicatif::ProgressBar::hidden() } else { indicatif::ProgressBar::new(steps) };
    bar.set_style(indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} steps {elapsed_precise} (eta {eta})").expect("valid template"));
    bar
}
