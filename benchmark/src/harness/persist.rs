//! A run's harness state in a checkpoint: the K envs (task snapshots, counters, phases, RNG
//! streams, regime states, unresolved phase ends), the checkpoint schedule and what the driver
//! keeps, saved and restored. The CLI's trainer and the Python vector env both checkpoint
//! through here, so a run resumes the same way whichever drove it.

use std::path::{Path, PathBuf};

use crate::harness::checkpoint::{
    prune_checkpoints, read_checkpoint, write_checkpoint, CheckpointState, EnvCheckpoint,
    CHECKPOINT_VERSION,
};
use crate::harness::lockstep::Lockstep;
use crate::harness::schedule::CheckpointSchedule;
use crate::harness::HarnessError;
use crate::results::RunOutput;
use crate::task::{TaskId, TaskSnapshot};

/// What restoring a checkpoint gave back besides the envs.
#[derive(Clone, Debug, PartialEq)]
pub struct Restored {
    /// Bytes of `train.jsonl` the checkpoint covers (the log is cut back to them).
    pub train_log_bytes: u64,
    /// Bytes of `eval.jsonl` the checkpoint covers.
    pub eval_log_bytes: u64,
    /// The driver's own state, as it saved it.
    pub driver: Option<serde_json::Value>,
}

impl Lockstep {
    fn env_checkpoints(&self) -> Result<(Vec<EnvCheckpoint>, Vec<TaskSnapshot>), HarnessError> {
        let mut snapshots = Vec::with_capacity(self.envs.len());
        let mut envs = Vec::with_capacity(self.envs.len());
        for (i, env) in self.envs.iter().enumerate() {
            snapshots.push(env.task.snapshot().map_err(|e| HarnessError::task(i, e))?);
            envs.push(EnvCheckpoint {
                counters: env.counters.clone(),
                phase: env.phase.clone(),
                streams: env.streams.clone(),
                agent_rng: self.agent_rngs[i].clone(),
                phase_start: self.phase_start[i],
                regime: env.regime.save_state(),
                pending: env.pending.clone(),
            });
        }
        Ok((envs, snapshots))
    }

    fn restore_envs(
        &mut self,
        saved: Vec<EnvCheckpoint>,
        snapshots: &[TaskSnapshot],
    ) -> Result<(), HarnessError> {
        for (i, (env, saved)) in self.envs.iter_mut().zip(saved).enumerate() {
            env.task.restore(&snapshots[i]).map_err(|e| HarnessError::task(i, e))?;
            env.regime.load_state(&saved.regime)?;
            env.counters = saved.counters;
            env.phase = saved.phase;
            env.streams = saved.streams;
            env.pending = saved.pending;
            self.agent_rngs[i] = saved.agent_rng;
            self.phase_start[i] = saved.phase_start;
            env.task.observe(&mut self.observations[i]).map_err(|e| HarnessError::task(i, e))?;
        }
        Ok(())
    }
}

/// Writes a checkpoint of `core` at its current step into `out`'s checkpoint folder (none when
/// `out` keeps no checkpoints): the logs it covers are synced first, `save_agent` fills its
/// `agent/` folder, and older checkpoints are pruned to `out`'s `keep_checkpoints`. Returns the
/// checkpoint's folder.
pub fn save_run_checkpoint(
    core: &Lockstep,
    task: &TaskId,
    schedule: &CheckpointSchedule,
    driver: Option<serde_json::Value>,
    out: &mut dyn RunOutput,
    save_agent: impl FnOnce(&Path) -> Result<(), HarnessError>,
) -> Result<Option<PathBuf>, HarnessError> {
    let Some(root) = out.checkpoint_dir() else { return Ok(None) };
    // The logs the checkpoint covers reach the disk before the checkpoint does.
    out.sync()?;
    let (train_log_bytes, eval_log_bytes) = out.log_sizes();
    let (envs, snapshots) = core.env_checkpoints()?;
    let state = CheckpointState {
        version: CHECKPOINT_VERSION,
        task: task.clone(),
        lockstep: core.lockstep,
        checkpoints_done: schedule.done,
        next_checkpoint: schedule.next,
        train_log_bytes,
        eval_log_bytes,
        envs,
        driver,
    };
    let path = write_checkpoint(&root, core.total_steps(), &state, &snapshots, save_agent)?;
    if let Some(keep) = out.keep_checkpoints() {
        prune_checkpoints(&root, keep)?;
    }
    Ok(Some(path))
}

/// Restores checkpoint folder `dir` into `core` (built with the run's seed and settings) and
/// `schedule`, then lets `load_agent` read its `agent/` folder. A checkpoint of another task or
/// another number of envs is refused before anything changes.
pub fn restore_run_checkpoint(
    dir: &Path,
    core: &mut Lockstep,
    task: &TaskId,
    schedule: &mut CheckpointSchedule,
    load_agent: impl FnOnce(&Path) -> Result<(), HarnessError>,
) -> Result<Restored, HarnessError> {
    let (state, snapshots) = read_checkpoint(dir)?;
    let mismatch =
        |what: String| HarnessError::Checkpoint { path: dir.to_path_buf(), message: what };
    if state.task != *task {
        return Err(mismatch(format!("is for task {}, this run is {task}", state.task)));
    }
    if state.envs.len() != core.envs.len() {
        return Err(mismatch(format!(
            "has {} envs, this run has {}",
            state.envs.len(),
            core.envs.len()
        )));
    }
    core.restore_envs(state.envs, &snapshots)?;
    load_agent(&dir.join("agent"))?;
    core.lockstep = state.lockstep;
    schedule.done = state.checkpoints_done;
    schedule.next = state.next_checkpoint;
    Ok(Restored {
        train_log_bytes: state.train_log_bytes,
        eval_log_bytes: state.eval_log_bytes,
        driver: state.driver,
    })
}

#[cfg(test)]
mod tests {
    use crate::harness::env_slot::PhaseState;

    /// A phase's running return (an f64 sum) must come back from `harness.json` bit for bit:
    /// the value below came back one ulp off with serde_json's default float parser (a
    /// resumed run's phase record then differed from the unbroken run's in its 17th digit).
    #[test]
    fn phase_returns_survive_the_checkpoint_json_bit_for_bit() {
        let tricky = [-0.29999993927776814_f64, 10.186666393652558, 0.1 + 0.2, f64::MIN_POSITIVE];
        let mut state = PhaseState {
            index: 3,
            goal_kind: crate::goal::GoalKind::Task,
            length: 50,
            return_: 0.0,
            ground_truth_steps: 0,
            steps_since_reset: 7,
            phases_since_reset: 1,
            ground_truth_steps_since_reset: 0,
        };
        let mut x = -0.3_f64;
        for step in 0..2000 {
            x += f64::from(step as f32 * 1e-3).sin() * 1e-2;
            for value in tricky.iter().copied().chain([x]) {
                state.return_ = value;
                let back: PhaseState =
                    serde_json::from_str(&serde_json::to_string(&state).unwrap()).unwrap();
                assert_eq!(back.return_.to_bits(), value.to_bits(), "{value:?}");
            }
        }
    }
}
