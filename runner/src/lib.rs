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
    /// A run folder this build cannot continue (nothing is changed).
    #[error("cannot resume {}: {why}", dir.display())]
    CannotResume {
        /// The run folder.
        dir: PathBuf,
        /// Why.
        why: ResumeRefusal,
    },
    /// A run whose estimated memory does not fit in the memory available.
    #[error(
        "this run needs about {:.1} GiB ({:.1} GiB of observation buffers, {:.1} GiB of \
         rollout) and {:.1} GiB is free: lower --envs, or the agent's rollout / image_size \
         (--agent-option rollout=..., image_size=...)",
        gib(needs.total()), gib(needs.observations), gib(needs.rollout), gib(*free)
    )]
    OutOfMemory {
        /// The estimate.
        needs: memory::MemoryEstimate,
        /// Bytes available.
        free: u64,
    },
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

fn gib(bytes: u64) -> f64 {
    bytes as f64 / (1u64 << 30) as f64
}

/// Why a run folder cannot be continued by this build.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum ResumeRefusal {
    /// It was run under another semantics version.
    OtherSemantics {
        /// The run's version.
        run: u32,
    },
    /// It is complete.
    Complete,
    /// It was last written by the build of another commit (and no commit change is allowed).
    OtherCommit {
        /// The run's last commit.
        run: String,
    },
    /// It was run on another version of its task.
    OtherTask {
        /// The run's task.
        run: TaskId,
        /// This build's.
        this: TaskId,
    },
}

impl std::fmt::Display for ResumeRefusal {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ResumeRefusal::OtherSemantics { run } => write!(
                f,
                "it was run under semantics version {run}; this spp-bench has {} and cannot \
                 continue it with the same meaning: start a new run",
                spp_benchmark::results::SEMANTICS_VERSION
            ),
            ResumeRefusal::Complete => f.write_str("it is a complete run; nothing to resume"),
            ResumeRefusal::OtherCommit { run } => write!(
                f,
                "it was last written by the build of commit {run}, this is {GIT_COMMIT}: its \
                 records would mix two versions of the code; resume it with that build, or pass \
                 --allow-commit-change (Python: `allow_commit_change=True`) to continue anyway \
                 (the commits are recorded in run.json)"
            ),
            ResumeRefusal::OtherTask { run, this } => {
                write!(f, "it was run on {run}, this spp-bench has {this}")
            }
        }
    }
}
