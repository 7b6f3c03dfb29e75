//! The run a Python vector env writes: its folder, record, checkpoint schedule, evaluation
//! pools and the agent's `save` (its own module: the env's state holds one, and
//! `run_folder` builds and drives it, without the two importing each other).

use std::path::PathBuf;

use pyo3::prelude::*;
use spp_benchmark::harness::{CheckpointSchedule, EvalPool};
use spp_benchmark::results::RunRecord;

/// The run a vector env writes.
pub struct RunState {
    /// The run folder.
    pub root: PathBuf,
    /// Its `run.json`, kept current.
    pub record: RunRecord,
    /// When checkpoints fall.
    pub schedule: CheckpointSchedule,
    /// The evaluation tasks of its splits.
    pub pools: Vec<EvalPool>,
    /// The agent's `save(dir)` callable (`None`: checkpoints hold no agent part).
    pub save: Option<Py<PyAny>>,
}
