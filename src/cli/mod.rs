//! Argument parsing and dispatch; each experiment lives in its own file.

mod balance;
mod contact;
mod finite;
#[cfg(feature = "rerun")]
pub mod interrupt;
mod model;
mod output;
mod reduced;
mod scenario;
mod staged;
mod stepping;
mod sweep;
mod text;
mod trajectory;
mod walk;
mod walk3d;

pub use output::StdoutError;

use clap::{Parser, Subcommand};

#[derive(Parser, Debug)]
#[command(name = "gaitlab", version, about = "Human gait and balance on Rapier (Millard 2011)")]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// Drive the heel pad through an in vivo style load cycle (Fig. 4.3).
    HeelDrop(contact::HeelDropArgs),
    /// Drop one pad sphere carrying a mass until it rests.
    Drop(contact::DropArgs),
    /// Walk the SLIP, ASLIP or LASLIP on its limit cycle (Ch. 5.1–5.4).
    Slip(reduced::SlipArgs),
    /// Foot placement estimator, 3DFPE and capture point of a whole-body state (Ch. 6–7).
    Fpe(balance::FpeArgs),
    /// Phase portraits of the Euler pendulum (Fig. 7.5).
    EulerPendulum(balance::EulerArgs),
    /// Write an anthropometric URDF (sagittal11, peasgood7, humanoid3d) for any person.
    Model(model::ModelArgs),
    /// Load a URDF and print its multibody tree, dofs, mass, COM and pads.
    Inspect(model::InspectArgs),
    /// Push the 3D humanoid at the torso and let it recover, stepping where the 3DFPE says (Ch. 7).
    Push(stepping::PushArgs),
    /// Quiet standing of the 3D humanoid on its pads.
    Stand(stepping::StandArgs),
    /// The 11-dof sagittal model on its volumetric feet under torso-tracking control
    /// (Ch. 5.5): quiet standing, one step, or a walk on the SLIP (`--steps N`).
    Walk(Box<walk::WalkArgs>),
    /// The thesis's Ch. 3 walker: Fourier joint trajectories (Eq. 3.3) under PD control
    /// with a pitch controller, on two-point Hunt–Crossley feet (Sec. 3.1–3.4).
    TrajectoryWalk(trajectory::TrajectoryArgs),
    /// Run a scenario file, whatever its command (`command = "walk"` in it).
    Run(scenario::RunArgs),
    /// Run a scenario over axes of its keys on every core, resumable (`points.jsonl`,
    /// `results.csv`).
    Sweep(sweep::SweepArgs),
    /// The greedy pattern search of thesis Sec. 3.5 over numeric keys of a scenario,
    /// minimising a summary key (`evaluations.jsonl`, `best.toml`).
    PatternSearch(sweep::PatternArgs),
}

pub fn run(cli: Cli) -> anyhow::Result<()> {
    match cli.command {
        Command::HeelDrop(a) => contact::heel_drop(&a),
        Command::Drop(a) => contact::drop(&a),
        Command::Slip(a) => reduced::slip(&a),
        Command::Fpe(a) => balance::fpe(&a),
        Command::EulerPendulum(a) => balance::euler_pendulum(&a),
        Command::Model(a) => model::model(&a),
        Command::Inspect(a) => model::inspect(&a),
        Command::Push(a) => stepping::push(&a),
        Command::Stand(a) => stepping::stand(&a),
        Command::Walk(a) => walk::walk(&a),
        Command::TrajectoryWalk(a) => trajectory::trajectory_walk(&a),
        Command::Run(a) => run(Cli::try_parse_from(a.command_line()?)?),
        Command::Sweep(a) => sweep::sweep(&a),
        Command::PatternSearch(a) => sweep::pattern_search(&a),
    }
}
