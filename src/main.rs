//! `spp-bench`: the command line of the reset-minimizing RL benchmark.

mod cli;
mod malloc_tuning;
mod progress;
mod summary;

use std::process::ExitCode;

fn main() -> ExitCode {
    malloc_tuning::keep_freed_memory();
    match cli::main() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}
