//! `push` and `stand`: the 3D humanoid's balance and push recovery (Ch. 7, issue 7).

use std::path::PathBuf;

use clap::Args;
use gaitlab::scenario::stepping::{Push, Stand};
use gaitlab::sim::dim3::World;
use gaitlab::stepping::push;
use gaitlab::stepping::stand;
use gaitlab::stepping::{BalanceTelemetry, Humanoid, StepEvent};

use super::output::{OutputArgs, Recording};
use super::scenario::ScenarioArgs;
use crate::shortcuts;

#[derive(Args, Debug)]
#[command(allow_negative_numbers = true)]
pub struct PushArgs {
    /// Humanoid URDF with a floating root and pads [default: urdf/humanoid3d.urdf].
    #[arg(long)]
    pub model: Option<PathBuf>,
    /// Impulse at the torso COM (N s), 0–1e4 [default: 10].
    #[arg(long, value_name = "NS")]
    pub impulse: Option<f64>,
    /// Push direction from the model's forward (+x) axis, counter-clockwise about the
    /// vertical (degrees, −360 to 360; 90 pushes to the left) [default: 0].
    #[arg(long, value_name = "DEG")]
    pub direction: Option<f64>,
    /// Quiet standing before the push (s), 0–60 [default: 1].
    #[arg(long)]
    pub settle: Option<f64>,
    /// Longest run after the push (s), up to 600 [default: 5].
    #[arg(long)]
    pub seconds: Option<f64>,
    /// Never step: balance by the centre of pressure alone.
    #[arg(long)]
    pub no_step: bool,
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    #[command(flatten)]
    pub output: OutputArgs,
}

#[derive(Args, Debug)]
#[command(allow_negative_numbers = true)]
pub struct StandArgs {
    /// Humanoid URDF with a floating root and pads [default: urdf/humanoid3d.urdf].
    #[arg(long)]
    pub model: Option<PathBuf>,
    /// Simulated time (s), up to 3600 [default: 10].
    #[arg(long)]
    pub seconds: Option<f64>,
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    #[command(flatten)]
    pub output: OutputArgs,
}

/// Bodies and pads are recorded every this many steps (50 Hz at 1 ms, a display rate, as
/// the walk's); the balance telemetry every step.
const SNAPSHOT_EVERY: usize = 20;

/// A per-step observer that records to Rerun (if asked) and keeps the first error.
fn recorder_observer<'a>(
    rec: &'a Option<Recording>,
    error: &'a mut Option<String>,
) -> impl FnMut(&World, &Humanoid, &BalanceTelemetry, &[StepEvent]) + 'a {
    let mut logged_steps = 0;
    let mut k = 0usize;
    move |world, h, tel, steps| {
        #[cfg(feature = "rerun")]
        if let Some(rec) = rec {
            use gaitlab::record::stepping::{log_balance, log_skeleton, log_step_event};
            let go = || -> Result<(), gaitlab::record::RecordError> {
                log_balance(rec, tel, steps)?;
                for e in &steps[logged_steps..] {
                    log_step_event(rec, e)?;
                }
                if k.is_multiple_of(SNAPSHOT_EVERY) {
                    rec.log_snapshot(&world.snapshot())?;
                    log_skeleton(rec, world, h)?;
                }
                Ok(())
            };
            if let Err(e) = go() {
                error.get_or_insert(e.to_string());
            }
        }
        #[cfg(not(feature = "rerun"))]
        let _ = (rec, &error, world, h, tel);
        logged_steps = steps.len();
        k += 1;
    }
}

pub fn push(a: &PushArgs) -> anyhow::Result<()> {
    let no_step = a.no_step.then_some(false);
    let (s, _) = a.scenario.load::<Push>(shortcuts! {
        "model" => a.model, "impulse" => a.impulse, "direction" => a.direction,
        "settle" => a.settle, "seconds" => a.seconds, "stepping" => no_step,
    })?;
    let opts = s.options();
    let rec = a.output.recorder("gaitlab push")?;
    let mut error = None;
    let bar = super::output::progress(opts.settle_s + opts.max_time_s, gaitlab::sim::DEFAULT_DT, a.output.json);
    let summary = {
        let mut observe = recorder_observer(&rec, &mut error);
        push::run_with(&opts, |w, h, t, s| {
            bar.inc(1);
            observe(w, h, t, s)
        })?
    };
    bar.finish_and_clear();
    if let Some(e) = error {
        anyhow::bail!("recording failed: {e}");
    }
    a.output.finish(Some(&s), &summary, rec, [])
}

pub fn stand(a: &StandArgs) -> anyhow::Result<()> {
    let (s, _) = a.scenario.load::<Stand>(shortcuts! { "model" => a.model, "seconds" => a.seconds })?;
    let opts = s.options();
    let rec = a.output.recorder("gaitlab stand")?;
    let mut error = None;
    let bar = super::output::progress(opts.seconds, gaitlab::sim::DEFAULT_DT, a.output.json);
    let summary = {
        let mut observe = recorder_observer(&rec, &mut error);
        stand::run_with(&opts, |w, h, t, s| {
            bar.inc(1);
            observe(w, h, t, s)
        })?
    };
    bar.finish_and_clear();
    if let Some(e) = error {
        anyhow::bail!("recording failed: {e}");
    }
    a.output.finish(Some(&s), &summary, rec, [])
}
