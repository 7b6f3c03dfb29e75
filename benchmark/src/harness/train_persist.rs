//! Saving a trainer to a checkpoint and restoring it (a child module of `train`, so it sees the
//! trainer's fields).

use std::path::Path;

use super::Trainer;
use crate::agent::Agent;
use crate::harness::checkpoint::{
    prune_checkpoints, read_checkpoint, write_checkpoint, CheckpointState, EnvCheckpoint,
    CHECKPOINT_VERSION,
};
use crate::harness::events::HarnessEvents;
use crate::harness::HarnessError;
use crate::results::RunOutput;

impl Trainer<'_> {
    /// Restores the state of checkpoint folder `dir` into the envs and `agent`; returns the
    /// (train, eval) log sizes the checkpoint covers.
    pub fn restore(
        &mut self,
        dir: &Path,
        agent: &mut dyn Agent,
    ) -> Result<(u64, u64), HarnessError> {
        let (state, snaps) = read_checkpoint(dir)?;
        let mismatch =
            |what: String| HarnessError::Checkpoint { path: dir.to_path_buf(), message: what };
        if state.task != self.spec.id {
            return Err(mismatch(format!(
                "is for task {}, this run is {}",
                state.task, self.spec.id
            )));
        }
        let core = &mut self.core;
        if state.envs.len() != core.envs.len() {
            return Err(mismatch(format!(
                "has {} envs, this run has {}",
                state.envs.len(),
                core.envs.len()
            )));
        }
        for (i, (env, saved)) in core.envs.iter_mut().zip(state.envs).enumerate() {
            env.task.restore(&snaps[i]).map_err(|e| HarnessError::task(i, e))?;
            env.regime.load_state(&saved.regime)?;
            env.counters = saved.counters;
            env.phase = saved.phase;
            env.streams = saved.streams;
            core.agent_rngs[i] = saved.agent_rng;
            core.phase_start[i] = saved.phase_start;
            env.task.observe(&mut core.observations[i]);
        }
        agent.load(&dir.join("agent")).map_err(HarnessError::Agent)?;
        core.lockstep = state.lockstep;
        self.schedule.done = state.checkpoints_done;
        self.schedule.next = state.next_checkpoint;
        Ok((state.train_log_bytes, state.eval_log_bytes))
    }

    pub(super) fn save_checkpoint(
        &mut self,
        agent: &mut dyn Agent,
        out: &mut dyn RunOutput,
        events: &mut dyn HarnessEvents,
    ) -> Result<(), HarnessError> {
        let Some(root) = out.checkpoint_dir() else { return Ok(()) };
        // The logs the checkpoint covers reach the disk before the checkpoint does.
        out.sync()?;
        let (train_log_bytes, eval_log_bytes) = out.log_sizes();
        let core = &self.core;
        let mut snapshots = Vec::with_capacity(core.envs.len());
        let mut envs = Vec::with_capacity(core.envs.len());
        for (i, env) in core.envs.iter().enumerate() {
            snapshots.push(env.task.snapshot().map_err(|e| HarnessError::task(i, e))?);
            envs.push(EnvCheckpoint {
                counters: env.counters.clone(),
                phase: env.phase.clone(),
                streams: env.streams.clone(),
                agent_rng: core.agent_rngs[i].clone(),
                phase_start: core.phase_start[i],
                regime: env.regime.save_state(),
            });
        }
        let state = CheckpointState {
            version: CHECKPOINT_VERSION,
            task: self.spec.id.clone(),
            lockstep: core.lockstep,
            checkpoints_done: self.schedule.done,
            next_checkpoint: self.schedule.next,
            train_log_bytes,
            eval_log_bytes,
            envs,
        };
        let path = write_checkpoint(&root, self.total_steps(), &state, &snapshots, |dir| {
            agent.save(dir).map_err(HarnessError::Agent)
        })?;
        if let Some(keep) = out.keep_checkpoints() {
            prune_checkpoints(&root, keep)?;
        }
        events.checkpoint_saved(&path, &self.totals());
        Ok(())
    }
}
