//! `slip`: the reduced gait models of Ch. 5.1–5.4 on their walking limit cycle.

use clap::Args;
use gaitlab::reduced::{ModelKind, RunOptions, run_gait_with};

use super::output::OutputArgs;

#[derive(Args, Debug)]
#[command(allow_negative_numbers = true)]
pub struct SlipArgs {
    /// slip, aslip or laslip.
    #[arg(long, default_value = "slip")]
    pub model: ModelKind,
    /// Steps to walk on the limit cycle.
    #[arg(long, default_value_t = 10)]
    pub steps: usize,
    /// Target walking speed of the limit cycle (m/s).
    #[arg(long, default_value_t = 1.2)]
    pub speed: f64,
    #[command(flatten)]
    pub output: OutputArgs,
}

pub fn slip(a: &SlipArgs) -> anyhow::Result<()> {
    let options = RunOptions { speed: a.speed, ..RunOptions::default() };
    let rec = a.output.recorder("gaitlab slip")?;
    let run = run_gait_with(a.model, a.steps, &options)?;
    #[cfg(feature = "rerun")]
    if let Some(rec) = &rec {
        gaitlab::record::reduced::log_gait(rec, &run.samples)?;
    }
    a.output.finish(&run, rec, [])
}
