//! `fpe` and `euler-pendulum`: the balance estimators of Ch. 6–7.

use std::path::PathBuf;

use anyhow::Context;
use clap::Args;
use gaitlab::balance::portrait::EulerPortraitOptions;
use gaitlab::balance::{FpeOptions, PlaneSpin, euler_portrait, fpe_report, parse_fpe_state};
use gaitlab::range::parse_name;

use super::output::{OutputArgs, Staged};

#[derive(Args, Debug)]
#[command(allow_negative_numbers = true)]
pub struct FpeArgs {
    /// Whole-body state: mass, gravity, com, com_velocity, inertia_about_com, angular_velocity or
    /// angular_momentum_about_com, ground_point, ground_normal.
    #[arg(long, value_name = "STATE.json")]
    pub state: PathBuf,
    /// The projected plane's spin: `eq-7-48`, the thesis's `J ω⊥` with ω the average
    /// angular velocity (as Millard's own implementation), or `com-momentum`, the COM
    /// angular momentum along the plane normal (equal when the normal is a principal axis).
    #[arg(long, value_name = "eq-7-48|com-momentum", value_parser = parse_name::<PlaneSpin>, default_value = "eq-7-48")]
    pub plane_spin: PlaneSpin,
    /// Print the result as JSON on stdout.
    #[arg(long)]
    pub json: bool,
}

pub fn fpe(a: &FpeArgs) -> anyhow::Result<()> {
    let text = std::fs::read_to_string(&a.state).with_context(|| format!("reading {}", a.state.display()))?;
    let options = FpeOptions { plane_spin: a.plane_spin, ..FpeOptions::default() };
    let report =
        parse_fpe_state(&text).and_then(|input| fpe_report(&input, &options)).with_context(|| format!("in {}", a.state.display()))?;
    if let Some(reason) = &report.no_step {
        eprintln!("gaitlab: no step can stop this body: {reason}");
    }
    OutputArgs { json: a.json, ..OutputArgs::default() }.print(&report)
}

#[derive(Args, Debug)]
#[command(allow_negative_numbers = true)]
pub struct EulerArgs {
    /// Write the phase portraits of Fig. 7.5 to this PNG.
    #[arg(long, value_name = "FILE.png", default_value = "euler-pendulum.png")]
    pub portrait: PathBuf,
    #[command(flatten)]
    pub output: OutputArgs,
}

pub fn euler_pendulum(a: &EulerArgs) -> anyhow::Result<()> {
    let png = Staged::create(&a.portrait)?;
    let rec = a.output.recorder("gaitlab euler-pendulum")?;
    let mut portrait = euler_portrait(png.path(), &EulerPortraitOptions::default())?;
    portrait.png = a.portrait.display().to_string();
    #[cfg(feature = "rerun")]
    if let Some(rec) = &rec {
        for grid in &portrait.grids {
            gaitlab::record::portrait::log_phase_grid(rec, grid)?;
        }
    }
    a.output.finish(&portrait, rec, [png])
}
