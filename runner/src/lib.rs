//! # spp-runner
//!
//! What turns the names a user types into a run: the registry of tasks, agents and regimes
//! (with did-you-mean errors), agent settings, and the settings, track and provenance of a new
//! run. The `spp-bench` CLI and the Python package both call it, so there is one registry.

pub mod agent_config;
pub mod cpu;
pub mod execute;
pub mod limits;
pub mod memory;
pub mod new_run;
pub mod registry;
pub mod run_record;
pub mod run_settings;
pub mod session;
pub mod trajectory;

use std::path::PathBuf;

use spp_benchmark::harness::HarnessError;
use spp_benchmark::results::ResultsError;
use spp_benchmark::{AgentError, RegimeError, TaskError, TaskId, UnknownName};
use thiserror::Error;

pub use execute::{
    execute, training_spec, Finished, Invocation, Recording, RunPlan, MAX_KEEP_CHECKPOINTS,
};
pub use new_run::{check_run_id, NewRun, MAX_EPISODES};
pub use registry::{AgentInfo, Registry, AGENTS};
pub use run_record::{
    continue_record, default_run_id, finish_record, new_record, resumable_record, RecordStart,
};
pub use run_settings::{provenance, track, train_config, EVAL_BATCH};

/// The crate version written into every result record.
pub const CRATE_VERSION: &str = env!("CARGO_PKG_VERSION");

/// The git commit this build comes from (`unknown` outside a checkout).
pub const GIT_COMMIT: &str = env!("SPP_BENCH_GIT_COMMIT");

/// Why a name or a setting could not be resolved.
#[derive(Debug, Error)]
pub enum RunnerError {
    /// An unknown task, split or agent (with the closest name and the accepted ones).
    #[error(transparent)]
    Unknown(#[from] UnknownName),
    /// An agent could not be built (bad settings, unreadable checkpoint).
    #[error(transparent)]
    Agent(#[from] AgentError),
    /// A regime could not be built.
    #[error(transparent)]
    Regime(#[from] RegimeError),
    /// Any other invalid request, with what is wrong.
    #[error("{0}")]
    Invalid(String),
    /// A task could not be built (bad options, unreadable assets).
    #[error("task {task}: {error}")]
    Task {
        /// The task.
        task: TaskId,
        /// Its error (in the message, not behind `source()`).
        error: TaskError,
    },
    /// Training or evaluation failed.
    #[error(transparent)]
    Harness(#[from] HarnessError),
    /// A result file could not be read or written.
    #[error(transparent)]
    Results(#[from] ResultsError),
    /// Every checkpoint of a run to resume is damaged: nothing is changed.
    #[error("cannot resume {}: no undamaged checkpoint ({why}); nothing was changed", dir.display())]
    NoUndamagedCheckpoint {
        /// The run folder.
        dir: PathBuf,
        /// Why each checkpoint was passed over.
        why: String,
    },
    /// The run stopped at the test hook `interrupt_at_step`; its folder can be resumed.
    #[error("run interrupted at {at_step} env steps; continue it with --resume {}", root.display())]
    Interrupted {
        /// Env steps done.
        at_step: u64,
        /// The run folder.
        root: PathBuf,
    },
}
