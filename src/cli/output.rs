//! Options every experiment shares: `--json` and the Rerun sinks.

use std::path::PathBuf;

use clap::Args;

pub use super::staged::{Staged, stage};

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

/// A recording under way: the recorder, and the file it writes under a temporary name.
pub struct Recording {
    pub recorder: Recorder,
    file: Option<Staged>,
    /// Its registration with the interrupt handler.
    #[cfg(feature = "rerun")]
    watched: u64,
}

#[cfg(feature = "rerun")]
impl Drop for Recording {
    fn drop(&mut self) {
        super::interrupt::unwatch(self.watched);
    }
}

impl std::ops::Deref for Recording {
    type Target = Recorder;
    fn deref(&self) -> &Recorder {
        &self.recorder
    }
}

impl Recording {
    /// Closes the recording and gives its file its name.
    pub fn finish(mut self) -> anyhow::Result<()> {
        #[cfg(feature = "rerun")]
        {
            super::interrupt::unwatch(self.watched);
            self.recorder.clone().finish()?;
        }
        if let Some(file) = self.file.take() {
            file.commit()?;
        }
        Ok(())
    }
}

impl OutputArgs {
    /// The recording the flags ask for, if any; a file is created now (under a temporary
    /// name), so an unwritable path fails before the run.
    pub fn recorder(&self, app: &'static str) -> anyhow::Result<Option<Recording>> {
        self.recorder_framing(app, None)
    }

    /// [`OutputArgs::recorder`] for a run whose bodies will cover the box `path` (lowest and
    /// highest corner, m): the recording's 3D view opens framing it.
    pub fn recorder_framing(&self, app: &'static str, path: Option<([f64; 3], [f64; 3])>) -> anyhow::Result<Option<Recording>> {
        #[cfg(feature = "rerun")]
        {
            use gaitlab::record::Sink;
            let file = stage(self.rrd.as_ref())?;
            let sink = match (&file, &self.connect) {
                (Some(f), _) => Sink::File(f.path().to_path_buf()),
                (None, Some(addr)) if addr.is_empty() => Sink::Viewer(None),
                (None, Some(addr)) => Sink::Viewer(Some(addr.clone())),
                (None, None) => return Ok(None),
            };
            let recorder = gaitlab::record::Recorder::framing(app, &sink, path)?;
            let watched = super::interrupt::watch(&recorder, file.as_ref().map(|f| (f.path().to_path_buf(), f.target().to_path_buf())));
            Ok(Some(Recording { recorder, file, watched }))
        }
        #[cfg(not(feature = "rerun"))]
        {
            let _ = (app, path);
            if self.rrd.is_some() || self.connect.is_some() {
                anyhow::bail!("this gaitlab was built without the `rerun` feature: --rrd and --connect are unavailable");
            }
            Ok(None)
        }
    }

    /// The end of a successful run: the summary checked, the recording closed and every
    /// staged file given its name, then the report printed: with `--json` the summary with
    /// the effective scenario under `scenario` (the run replays from it), else a short text.
    pub fn finish<S: gaitlab::scenario::Settings, T: serde::Serialize>(
        &self,
        scenario: Option<&S>,
        summary: &T,
        recording: Option<Recording>,
        files: impl IntoIterator<Item = Staged>,
    ) -> anyhow::Result<()> {
        check_finite(summary)?;
        if let Some(r) = recording {
            r.finish()?;
        }
        for f in files {
            f.commit()?;
        }
        let report = match scenario {
            Some(s) => with_scenario(&s.echo(), summary)?,
            None => serde_json::to_value(summary)?,
        };
        if self.json {
            emit(&format!("{}\n", serde_json::to_string_pretty(&report)?))
        } else {
            emit(&super::text::render(&report, &["scenario"]))
        }
    }
}

/// `summary` (an object) with `scenario` as its first key.
pub fn with_scenario<S: serde::Serialize, T: serde::Serialize>(scenario: &S, summary: &T) -> anyhow::Result<serde_json::Value> {
    let mut out = serde_json::Map::new();
    out.insert("scenario".into(), serde_json::to_value(scenario)?);
    match serde_json::to_value(summary)? {
        serde_json::Value::Object(m) => out.extend(m),
        other => {
            out.insert("summary".into(), other);
        }
    }
    Ok(serde_json::Value::Object(out))
}

/// A NaN or infinite number anywhere in a summary is a failed computation, not a result.
pub fn check_finite<T: serde::Serialize>(summary: &T) -> anyhow::Result<()> {
    match super::finite::first_non_finite(summary) {
        Some((path, value)) => anyhow::bail!("the result's `{path}` is {value}: the computation failed"),
        None => Ok(()),
    }
}

/// Standard output could not be written (a full disk, a closed pipe).
#[derive(Debug, thiserror::Error)]
#[error("writing to standard output: {0}")]
pub struct StdoutError(#[from] pub std::io::Error);

/// Writes `text` to standard output and flushes it. Unlike `print!`, a closed pipe or a
/// full disk is an error the caller sees (`main` leaves quietly on a closed pipe).
pub fn emit(text: &str) -> anyhow::Result<()> {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    out.write_all(text.as_bytes()).and_then(|()| out.flush()).map_err(StdoutError)?;
    Ok(())
}

/// A progress bar over the `dt` steps of `seconds` of simulation, hidden for short runs
/// and with `--json` (stdout is then for the summary).
pub fn progress(seconds: f64, dt: f64, json: bool) -> indicatif::ProgressBar {
    let steps = (seconds / dt).round() as u64;
    let bar = if json || seconds < 5.0 { indicatif::ProgressBar::hidden() } else { indicatif::ProgressBar::new(steps) };
    bar.set_style(
        indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} steps {elapsed_precise} (eta {eta})").expect("valid template"),
    );
    bar
}
