//! The `gaitlab` command-line tool: each subcommand runs one experiment, prints
//! a summary (JSON with `--json`) and optionally records it to Rerun.

mod cli;

fn main() -> std::process::ExitCode {
    use clap::Parser;
    let args = cli::Cli::parse();
    #[cfg(feature = "rerun")]
    cli::interrupt::install();
    match cli::run(args) {
        Ok(()) => std::process::ExitCode::SUCCESS,
        // A reader that stopped reading (`| head`) is not an error of ours.
        Err(e) if e.downcast_ref::<cli::StdoutError>().is_some_and(|s| s.0.kind() == std::io::ErrorKind::BrokenPipe) => {
            std::process::ExitCode::SUCCESS
        }
        Err(e) => {
            let message = gaitlab::scenario::describe(&e);
            eprintln!("gaitlab: error: {message}");
            std::process::ExitCode::FAILURE
        }
    }
}
