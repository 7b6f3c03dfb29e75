//! The steps of a run session that every driver takes in the same order, with the same
//! checks and messages: the CLI and the sweeps ([`crate::execute`]) and the Python `Run`
//! (`spp_bench._native`). A session either opens a new run folder ([`open_new_run`]) or finds
//! the checkpoint to continue from ([`checkpoint_to_resume`]) and, once the driver has
//! restored it, reopens the folder ([`reopen_run`]); at each checkpoint it updates `run.json`
//! ([`record_checkpoint`]); at the end it writes the final record ([`finish_run`]).
//! The drivers differ only in who steps the envs (the CLI's trainer with a Rust agent, or
//! Python between calls) and in how they marshal arguments.

use std::path::{Path, PathBuf};

use spp_benchmark::harness::checkpoint::latest_valid_checkpoint;
use spp_benchmark::harness::Counters;
use spp_benchmark::results::{names, write_json_atomic, RunDir, RunRecord};

use crate::run_record::{continue_record, finish_record};
use crate::RunnerError;

type Result<T, E = RunnerError> = std::result::Result<T, E>;

/// Creates the folder of a new run at `root` and writes its first `run.json`.
pub fn open_new_run(root: &Path, record: &RunRecord) -> Result<RunDir> {
    let mut dir = RunDir::create(root)?;
    dir.set_keep_checkpoints(record.keep_checkpoints);
    dir.write_run(record)?;
    Ok(dir)
}

/// The newest undamaged checkpoint of the stopped run in `dir` (`None`: it has none yet, so it
/// continues from the start) and why each newer one was passed over; refused when every
/// checkpoint is damaged, before anything changes.
pub fn checkpoint_to_resume(dir: &Path) -> Result<(Option<PathBuf>, Vec<String>)> {
    let (latest, skipped) = latest_valid_checkpoint(dir)?;
    if latest.is_none() && !skipped.is_empty() {
        return Err(RunnerError::NoUndamagedCheckpoint {
            dir: dir.to_path_buf(),
            why: skipped.join("; "),
        });
    }
    Ok((latest.map(|(_, path)| path), skipped))
}

/// How the invocation that continues a run differs from the one that started it.
#[derive(Clone, Debug)]
pub struct Continuation {
    /// Worker threads of this invocation.
    pub threads: usize,
    /// This invocation's command line, argument by argument (kept in `run.json`'s
    /// `command_lines`).
    pub command_line: Vec<String>,
    /// Checkpoints to keep (`None`: what the run started with).
    pub keep_checkpoints: Option<usize>,
}

/// Reopens the run folder `dir` after its state was restored: cuts the logs back to the
/// restored checkpoint's `(train, eval)` byte lengths, adds this invocation to `record` and
/// writes it.
pub fn reopen_run(
    dir: &Path,
    logs: (u64, u64),
    record: &mut RunRecord,
    continuation: Continuation,
) -> Result<RunDir> {
    let mut run_dir = RunDir::resume(dir, logs.0, logs.1)?;
    continue_record(
        record,
        continuation.threads,
        continuation.command_line,
        continuation.keep_checkpoints,
    );
    run_dir.set_keep_checkpoints(record.keep_checkpoints);
    run_dir.write_run(record)?;
    Ok(run_dir)
}

/// Updates `run.json` in `root` at a checkpoint: the counters so far.
pub fn record_checkpoint(root: &Path, record: &mut RunRecord, totals: Counters) -> Result<()> {
    record.counters = totals;
    write_json_atomic(&root.join(names::RUN), record)?;
    Ok(())
}

/// Writes the final `run.json` in `root`: complete (with its finishing time) when training
/// reached its steps, else the counters of a run that is still going.
pub fn finish_run(
    root: &Path,
    record: &mut RunRecord,
    totals: Counters,
    complete: bool,
) -> Result<()> {
    if complete {
        finish_record(record, totals);
        write_json_atomic(&root.join(names::RUN), record)?;
        Ok(())
    } else {
        record_checkpoint(root, record, totals)
    }
}
