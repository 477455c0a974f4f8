//! `fpe` and `euler-pendulum`: the balance estimators of Ch. 6–7.

use std::path::PathBuf;

use clap::Args;
use gaitlab::balance::PlaneSpin;
use gaitlab::balance::portrait::euler_portrait;
use gaitlab::range::parse_name;
use gaitlab::scenario::balance::{EulerPendulum, Fpe};

use super::output::{OutputArgs, Staged};
use super::scenario::ScenarioArgs;
use crate::shortcuts;

#[derive(Args, Debug)]
#[command(allow_negative_numbers = true)]
pub struct FpeArgs {
    /// Whole-body state: mass, gravity, com, com_velocity, inertia_about_com, angular_velocity or
    /// angular_momentum_about_com, ground_point, ground_normal.
    #[arg(long, value_name = "STATE.json")]
    pub state: Option<PathBuf>,
    /// The projected plane's spin: `eq-7-48`, the thesis's `J ω⊥` with ω the average
    /// angular velocity (as Millard's own implementation), or `com-momentum`, the COM
    /// angular momentum along the plane normal (equal when the normal is a principal axis)
    /// [default: eq-7-48].
    #[arg(long, value_name = "eq-7-48|com-momentum", value_parser = parse_name::<PlaneSpin>)]
    pub plane_spin: Option<PlaneSpin>,
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    #[command(flatten)]
    pub output: OutputArgs,
}

pub fn fpe(a: &FpeArgs) -> anyhow::Result<()> {
    if a.output.rrd.is_some() || a.output.connect.is_some() {
        anyhow::bail!("fpe evaluates one state and records nothing: --rrd and --connect do not apply");
    }
    let (s, _) = a.scenario.load::<Fpe>(shortcuts! { "state" => a.state, "plane_spin" => a.plane_spin })?;
    let report = s.report()?;
    if let Some(reason) = &report.no_step {
        eprintln!("gaitlab: no step can stop this body: {reason}");
    }
    a.output.finish(Some(&s), &report, None, [])
}

#[derive(Args, Debug)]
#[command(allow_negative_numbers = true)]
pub struct EulerArgs {
    /// Write the phase portraits of Fig. 7.5 to this PNG.
    #[arg(long, value_name = "FILE.png", default_value = "euler-pendulum.png")]
    pub portrait: PathBuf,
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    #[command(flatten)]
    pub output: OutputArgs,
}

pub fn euler_pendulum(a: &EulerArgs) -> anyhow::Result<()> {
    let (s, _) = a.scenario.load::<EulerPendulum>(Vec::new())?;
    let png = Staged::create(&a.portrait)?;
    let rec = a.output.recorder("gaitlab euler-pendulum")?;
    let mut portrait = euler_portrait(png.path(), &s.options())?;
    portrait.png = a.portrait.display().to_string();
    #[cfg(feature = "rerun")]
    if let Some(rec) = &rec {
        for grid in &portrait.grids {
            gaitlab::record::portrait::log_phase_grid(rec, grid)?;
        }
    }
    a.output.finish(Some(&s), &portrait, rec, [png])
}
