//! The harness: the phase loop over K envs, reset accounting, checkpoint evaluation.

pub mod checkpoint;
pub mod checkpoint_manifest;
pub mod checkpoint_step;
pub mod counters;
pub mod env_slot;
pub mod eval;
pub mod eval_pool;
pub mod events;
pub mod lockstep;
pub mod persist;
pub mod schedule;
pub mod scripted;
pub mod train;
pub mod workers;

use std::path::PathBuf;

use thiserror::Error;

use crate::agent::AgentError;
use crate::regime::RegimeError;
use crate::results::ResultsError;
use crate::space::{ActionError, Space};
use crate::task::TaskError;

pub use checkpoint_step::CheckpointStep;
pub use counters::{Counters, DetectorCounts, PerGoalKind, ResetCause, ResetCounts};
pub use eval::{evaluate, EpisodeResult, EvalSpec, EvalSummary};
pub use eval_pool::{evaluate_at_checkpoint, CheckpointEval, EvalPool, EvalRecorder, EvalSettings};
pub use events::HarnessEvents;
pub use lockstep::{Lockstep, LockstepConfig, RegimeBuilder, ResolvedEnd};
pub use persist::{restore_run_checkpoint, save_run_checkpoint, Restored};
pub use schedule::{
    check_eval_every, check_split_eval_every, split_is_due, CheckpointSchedule, DueCheckpoint,
};
pub use scripted::{check_scripts, drive_scripted, EpisodeStart, ScriptedCounts, ScriptedDrive};
pub use train::{RunSummary, TrainConfig, Trainer};
pub use workers::{Parallelism, Workers};

/// Errors of a training or evaluation run.
#[derive(Debug, Error)]
pub enum HarnessError {
    /// A task failed.
    #[error("env {env}: {error}")]
    Task {
        /// Env slot.
        env: usize,
        /// The task's error (in the message, not behind `source()`: a printed chain says it
        /// once).
        error: TaskError,
    },
    /// The agent failed.
    #[error("agent: {0}")]
    Agent(AgentError),
    /// The agent returned an action outside the action space.
    #[error("agent gave env {env} an invalid action for the space {space}: {error}")]
    InvalidAction {
        /// Env slot.
        env: usize,
        /// The violation.
        error: ActionError,
        /// The action space, as text.
        space: String,
    },
    /// The agent returned the wrong number of actions.
    #[error("agent returned {got} actions for {expected} observations")]
    ActionCount {
        /// Actions returned.
        got: usize,
        /// Observations given.
        expected: usize,
    },
    /// A regime failed.
    #[error("regime: {0}")]
    Regime(RegimeError),
    /// Result files failed.
    #[error(transparent)]
    Results(#[from] ResultsError),
    /// A checkpoint is missing, corrupt or from another run.
    #[error("checkpoint {path}: {message}")]
    Checkpoint {
        /// Folder or file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// A bad run configuration.
    #[error("{0}")]
    Config(String),
    /// The run stopped on request (`interrupt_at_step`, used to test resuming).
    #[error("run interrupted at {at_step} env steps (resume it with --resume)")]
    Interrupted {
        /// Env steps done.
        at_step: u64,
    },
}

impl HarnessError {
    /// Wraps a task error of env `env`.
    pub fn task(env: usize, source: TaskError) -> Self {
        HarnessError::Task { env, error: source }
    }

    /// An invalid action of env `env`.
    pub fn invalid_action(env: usize, error: ActionError, space: &Space) -> Self {
        HarnessError::InvalidAction { env, error, space: space.to_string() }
    }
}

impl From<RegimeError> for HarnessError {
    /// A regime's error (in the message, not behind `source()`).
    fn from(e: RegimeError) -> Self {
        HarnessError::Regime(e)
    }
}
