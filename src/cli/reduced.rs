//! `slip`: the reduced gait models of Ch. 5.1–5.4 on their walking limit cycle.

use clap::Args;
use gaitlab::reduced::ModelKind;
use gaitlab::scenario::reduced::Slip;

use super::output::OutputArgs;
use super::scenario::ScenarioArgs;
use crate::shortcuts;

#[derive(Args, Debug)]
#[command(allow_negative_numbers = true)]
pub struct SlipArgs {
    /// slip, aslip or laslip [default: slip].
    #[arg(long)]
    pub model: Option<ModelKind>,
    /// Steps to walk on the limit cycle, 1–1000 [default: 10].
    #[arg(long)]
    pub steps: Option<usize>,
    /// Target walking speed of the limit cycle (m/s) [default: 1.2].
    #[arg(long)]
    pub speed: Option<f64>,
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    #[command(flatten)]
    pub output: OutputArgs,
}

pub fn slip(a: &SlipArgs) -> anyhow::Result<()> {
    let (s, _) = a.scenario.load::<Slip>(shortcuts! { "model" => a.model, "steps" => a.steps, "speed" => a.speed })?;
    let rec = a.output.recorder("gaitlab slip")?;
    let run = s.run_gait()?;
    #[cfg(feature = "rerun")]
    if let Some(rec) = &rec {
        gaitlab::record::reduced::log_gait(rec, &run.samples)?;
    }
    a.output.finish(Some(&s), &run, rec, [])
}
