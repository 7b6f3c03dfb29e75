//! The checkpoint step every driver takes when a checkpoint falls due after a lockstep (the
//! CLI's trainer and the Python `Run`): evaluate the agent on every split due, then save the
//! checkpoint. The drivers differ only in who chose the actions in between.

use std::path::{Path, PathBuf};

use crate::agent::Agent;
use crate::harness::eval_pool::{
    evaluate_at_checkpoint, CheckpointEval, EvalPool, EvalRecorder, EvalSettings,
};
use crate::harness::events::HarnessEvents;
use crate::harness::lockstep::Lockstep;
use crate::harness::persist::save_run_checkpoint;
use crate::harness::schedule::{CheckpointSchedule, DueCheckpoint};
use crate::harness::HarnessError;
use crate::results::{EvalRecord, RunOutput};
use crate::task::TaskId;

/// What a run's checkpoints are made of: its training envs, schedule (already moved past the
/// checkpoint that fell), evaluation pools and settings, and where its records go.
pub struct CheckpointStep<'a> {
    /// The training envs.
    pub core: &'a Lockstep,
    /// The schedule, after [`CheckpointSchedule::due_checkpoint`].
    pub schedule: &'a CheckpointSchedule,
    /// One pool per evaluation split.
    pub pools: &'a mut [EvalPool],
    /// The task.
    pub task: &'a TaskId,
    /// The run's evaluation settings.
    pub settings: EvalSettings<'a>,
    /// The run's records.
    pub out: &'a mut dyn RunOutput,
}

impl CheckpointStep<'_> {
    /// Evaluates `agent` on every split the checkpoint `due` evaluates (the recorder, if any,
    /// records its chosen episodes) and returns the records.
    pub fn evaluate(
        &mut self,
        due: DueCheckpoint,
        agent: &mut dyn Agent,
        events: &mut dyn HarnessEvents,
        recording: Option<EvalRecorder<'_>>,
    ) -> Result<Vec<EvalRecord>, HarnessError> {
        let at = CheckpointEval::due(
            self.task,
            &self.settings,
            self.schedule,
            self.core,
            due.since,
            due.last,
        );
        evaluate_at_checkpoint(
            self.pools,
            agent,
            &at,
            self.core.workers(),
            self.out,
            events,
            recording,
        )
    }

    /// [`Self::evaluate`], then saves the checkpoint: the envs, the schedule, the driver's own
    /// `driver` state, and the agent's part, which `save_agent(agent, dir)` writes. Returns
    /// the records and the checkpoint folder (`None` when the output keeps no checkpoints).
    pub fn take(
        mut self,
        due: DueCheckpoint,
        agent: &mut dyn Agent,
        events: &mut dyn HarnessEvents,
        recording: Option<EvalRecorder<'_>>,
        driver: Option<serde_json::Value>,
        save_agent: impl FnOnce(&mut dyn Agent, &Path) -> Result<(), HarnessError>,
    ) -> Result<(Vec<EvalRecord>, Option<PathBuf>), HarnessError> {
        let records = self.evaluate(due, agent, events, recording)?;
        let saved =
            save_run_checkpoint(self.core, self.task, self.schedule, driver, self.out, |dir| {
                save_agent(agent, dir)
            })?;
        Ok((records, saved))
    }
}
