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
            eprintln!("error: {}", error_text(&e));
            ExitCode::FAILURE
        }
    }
}

/// The error and its causes, each said once: `top: cause: cause`, leaving out a cause whose
/// message the text already holds (an error that prints its source in its own message).
fn error_text(e: &anyhow::Error) -> String {
    let mut text = String::new();
    for cause in e.chain() {
        let message = cause.to_string();
        if text.contains(&message) {
            continue;
        }
        if !text.is_empty() {
            text.push_str(": ");
        }
        text.push_str(&message);
    }
    text
}
