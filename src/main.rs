//! `spp-bench`: the command line of the reset-minimizing RL benchmark.

mod agent_config;
mod cli;
mod progress;
mod registry;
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
