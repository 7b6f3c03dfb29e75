//! `spp-bench`: the command line of the reset-minimizing RL benchmark.

mod cli;
mod progress;
mod summary;

use std::process::ExitCode;

fn main() -> ExitCode {
    match cli::main() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}
