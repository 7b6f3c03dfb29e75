//! Checkpoints: everything needed to continue a run bit-identically.
//!
//! A checkpoint is a folder `ckpt-<total steps>/` in the run folder holding `harness.json`
//! (counters, phase states, RNG streams, regime states, log sizes), one `task-<env>.bin`
//! snapshot per env, `agent/` (what the agent's `save` wrote) and `manifest.json` (the SHA-256 of
//! every other file). It is written into a temporary folder, every file and folder synced to
//! disk, then renamed and the run folder synced, so a crash or a power loss leaves either no
//! checkpoint or a whole one; reading checks the manifest first.

use std::fs;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::harness::checkpoint_manifest::{seal, verify, MANIFEST_FILE};
use crate::harness::counters::Counters;
use crate::harness::env_slot::{EnvStreams, PendingEnd, PhaseState};
use crate::harness::HarnessError;
use crate::results::atomic::sync_dir;
use crate::results::{names, read_json, write_json_atomic};
use crate::rng::StreamRng;
use crate::task::{TaskId, TaskSnapshot};

/// Version of the checkpoint format (2: with `manifest.json`).
pub const CHECKPOINT_VERSION: u32 = 2;

/// One env's state in a checkpoint (its task snapshot is stored beside, as bytes).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct EnvCheckpoint {
    /// Counters.
    pub counters: Counters,
    /// Phase in progress.
    pub phase: PhaseState,
    /// Harness-owned RNG streams.
    pub streams: EnvStreams,
    /// The agent's action stream for this env.
    pub agent_rng: StreamRng,
    /// Whether the next observation starts a phase.
    pub phase_start: bool,
    /// The regime's saved state.
    pub regime: serde_json::Value,
    /// A phase end not yet resolved (a driver with next-step autoreset checkpoints between the
    /// end and its resolution; absent otherwise, so the trainer's checkpoints are unchanged).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pending: Option<PendingEnd>,
}

/// `harness.json` of a checkpoint.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct CheckpointState {
    /// [`CHECKPOINT_VERSION`].
    pub version: u32,
    /// Task ID the envs run.
    pub task: TaskId,
    /// Locksteps done.
    pub lockstep: u64,
    /// Checkpoints done, this one included.
    pub checkpoints_done: u64,
    /// Env steps at which the next checkpoint falls.
    pub next_checkpoint: u64,
    /// Bytes of `train.jsonl` covered by this checkpoint.
    pub train_log_bytes: u64,
    /// Bytes of `eval.jsonl` covered by this checkpoint.
    pub eval_log_bytes: u64,
    /// Per-env state.
    pub envs: Vec<EnvCheckpoint>,
    /// What the driver keeps beyond the envs (the Python vector env: its pending reset
    /// requests); absent for the CLI's trainer.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub driver: Option<serde_json::Value>,
}

const STATE_FILE: &str = "harness.json";

fn err(path: &Path, message: impl std::fmt::Display) -> HarnessError {
    HarnessError::Checkpoint { path: path.to_path_buf(), message: message.to_string() }
}

/// The folder of the checkpoint at `total_steps` under `root`.
pub fn checkpoint_path(root: &Path, total_steps: u64) -> PathBuf {
    root.join(format!("{}{total_steps}", names::CHECKPOINT_PREFIX))
}

/// Writes a checkpoint atomically; `save_agent` fills the `agent/` folder.
pub fn write_checkpoint(
    root: &Path,
    total_steps: u64,
    state: &CheckpointState,
    snapshots: &[TaskSnapshot],
    save_agent: impl FnOnce(&Path) -> Result<(), HarnessError>,
) -> Result<PathBuf, HarnessError> {
    let target = checkpoint_path(root, total_steps);
    let tmp = root.join(format!(".tmp-{}{total_steps}", names::CHECKPOINT_PREFIX));
    if tmp.exists() {
        fs::remove_dir_all(&tmp).map_err(|e| err(&tmp, e))?;
    }
    fs::create_dir_all(tmp.join("agent")).map_err(|e| err(&tmp, e))?;
    for (i, snap) in snapshots.iter().enumerate() {
        let p = tmp.join(format!("task-{i}.bin"));
        fs::write(&p, &snap.0).map_err(|e| err(&p, e))?;
    }
    save_agent(&tmp.join("agent"))?;
    write_json_atomic(&tmp.join(STATE_FILE), state).map_err(HarnessError::Results)?;
    seal(&tmp)?;
    if target.exists() {
        fs::remove_dir_all(&target).map_err(|e| err(&target, e))?;
    }
    fs::rename(&tmp, &target).map_err(|e| err(&target, e))?;
    sync_dir(root).map_err(|e| err(root, e))?;
    Ok(target)
}

/// Reads a checkpoint's state and task snapshots, after checking every file against its
/// manifest and the state against the snapshots it names.
pub fn read_checkpoint(dir: &Path) -> Result<(CheckpointState, Vec<TaskSnapshot>), HarnessError> {
    verify(dir)?;
    let state: CheckpointState = read_json(&dir.join(STATE_FILE)).map_err(HarnessError::Results)?;
    if state.version != CHECKPOINT_VERSION {
        return Err(err(
            dir,
            format!(
                "checkpoint format {}, this spp-bench reads {CHECKPOINT_VERSION}",
                state.version
            ),
        ));
    }
    let mut snaps = Vec::with_capacity(state.envs.len().min(4096));
    for i in 0..state.envs.len() {
        let p = dir.join(format!("task-{i}.bin"));
        snaps.push(TaskSnapshot(fs::read(&p).map_err(|e| err(&p, e))?));
    }
    Ok((state, snaps))
}

/// Every checkpoint folder under `root`, newest first: sealed ones (a manifest written) and
/// older-format ones (a `harness.json` without a manifest), which [`latest_valid_checkpoint`]
/// then refuses by name instead of silently starting over. Unrenamed temporary folders of a
/// checkpoint torn by a crash are not listed.
pub fn checkpoints(root: &Path) -> Result<Vec<(u64, PathBuf)>, HarnessError> {
    let mut found = Vec::new();
    for entry in fs::read_dir(root).map_err(|e| err(root, e))? {
        let entry = entry.map_err(|e| err(root, e))?;
        let name = entry.file_name();
        let Some(steps) = name
            .to_str()
            .and_then(|n| n.strip_prefix(names::CHECKPOINT_PREFIX))
            .and_then(|n| n.parse::<u64>().ok())
        else {
            continue;
        };
        let p = entry.path();
        if p.join(MANIFEST_FILE).exists() || p.join(STATE_FILE).exists() {
            found.push((steps, p));
        }
    }
    found.sort_by_key(|c| std::cmp::Reverse(c.0));
    Ok(found)
}

/// A checkpoint: its total steps and its folder.
pub type Found = (u64, PathBuf);

/// The newest checkpoint under `root` whose files match its manifest, with the reasons the
/// newer ones were passed over (a checkpoint torn by a crash, a corrupted file).
pub fn latest_valid_checkpoint(root: &Path) -> Result<(Option<Found>, Vec<String>), HarnessError> {
    let mut skipped = Vec::new();
    for (steps, path) in checkpoints(root)? {
        match verify(&path) {
            Ok(()) => return Ok((Some((steps, path)), skipped)),
            Err(e) => skipped.push(e.to_string()),
        }
    }
    Ok((None, skipped))
}

/// Removes all but the newest `keep` complete checkpoints under `root`.
pub fn prune_checkpoints(root: &Path, keep: usize) -> Result<(), HarnessError> {
    for (_, path) in checkpoints(root)?.into_iter().skip(keep.max(1)) {
        fs::remove_dir_all(&path).map_err(|e| err(&path, e))?;
    }
    sync_dir(root).map_err(|e| err(root, e))
}

/// The checkpoint with the most steps under `root` (complete ones only), if any.
pub fn latest_checkpoint(root: &Path) -> Result<Option<(u64, PathBuf)>, HarnessError> {
    Ok(checkpoints(root)?.into_iter().next())
}
