//! The evaluation tasks of a run's splits, and their evaluation at a checkpoint: one record per
//! split appended to `eval.jsonl`. The CLI's trainer and the Python run folder both evaluate
//! through here.

use std::collections::BTreeMap;

use crate::agent::Agent;
use crate::harness::eval::{evaluate, EvalSpec};
use crate::harness::events::HarnessEvents;
use crate::harness::lockstep::Lockstep;
use crate::harness::schedule::{split_is_due, CheckpointSchedule};
use crate::harness::workers::Workers;
use crate::harness::HarnessError;
use crate::observation::ObsMode;
use crate::record::{Recorder, Recording};
use crate::results::{EvalRecord, RunOutput};
use crate::split::SplitDef;
use crate::task::{Task, TaskId, TaskMode};
use crate::task_factory::{TaskFactory, TaskOptions, TaskRequest};

/// One split's evaluation task instances (evaluated `tasks.len()` at a time).
pub struct EvalPool {
    split: SplitDef,
    tasks: Vec<Box<dyn Task>>,
}

impl EvalPool {
    /// The pools of `splits` (each checked by name), `batch` task instances each.
    pub fn build(
        factory: &dyn TaskFactory,
        splits: &[String],
        obs_mode: ObsMode,
        options: &TaskOptions,
        batch: usize,
    ) -> Result<Vec<EvalPool>, HarnessError> {
        let mut pools = Vec::with_capacity(splits.len());
        for name in splits {
            let split =
                factory.split(name).map_err(|e| HarnessError::Config(e.to_string()))?.clone();
            let tasks = (0..batch.max(1))
                .map(|_| {
                    factory
                        .make(&TaskRequest {
                            split: &split,
                            mode: TaskMode::Eval,
                            obs_mode,
                            options,
                            env: 0,
                        })
                        .map_err(|e| HarnessError::task(0, e))
                })
                .collect::<Result<Vec<_>, _>>()?;
            pools.push(EvalPool { split, tasks });
        }
        Ok(pools)
    }

    /// The split.
    pub fn split(&self) -> &SplitDef {
        &self.split
    }

    /// The first task instance.
    pub fn first_task(&self) -> &dyn Task {
        self.tasks[0].as_ref()
    }

    /// The task instances.
    pub fn into_tasks(self) -> Vec<Box<dyn Task>> {
        self.tasks
    }
}

/// What an evaluation at a checkpoint is: the protocol settings and where training stands.
#[derive(Clone, Debug)]
pub struct CheckpointEval<'a> {
    /// The task.
    pub task: &'a TaskId,
    /// Episodes per split (`None`: each split's own number).
    pub episodes: Option<u32>,
    /// Steps per evaluation episode.
    pub episode_len: u32,
    /// Greedy evaluation.
    pub greedy: bool,
    /// Checkpoints done, this one included.
    pub checkpoint: u64,
    /// Training env steps so far.
    pub total_steps: u64,
    /// Training resets so far.
    pub resets: u64,
    /// Where this checkpoint's window opens ([`CheckpointSchedule::window_start`] before the
    /// checkpoint fell).
    ///
    /// [`CheckpointSchedule::window_start`]: crate::harness::CheckpointSchedule::window_start
    pub since: u64,
    /// Splits evaluated on a longer interval of their own (env steps, a multiple of
    /// `eval_every`): only at the checkpoints on it and at the last.
    pub split_eval_every: &'a BTreeMap<String, u64>,
    /// This is the run's final checkpoint.
    pub last: bool,
}

/// A run's evaluation settings, the same at every checkpoint.
#[derive(Clone, Copy, Debug)]
pub struct EvalSettings<'a> {
    /// Episodes per split (`None`: each split's own number).
    pub episodes: Option<u32>,
    /// Steps per evaluation episode.
    pub episode_len: u32,
    /// Greedy evaluation.
    pub greedy: bool,
    /// Splits evaluated on a longer interval of their own.
    pub split_eval_every: &'a BTreeMap<String, u64>,
}

impl<'a> CheckpointEval<'a> {
    /// The checkpoint that fell due for the envs of `core` under `schedule` (after its
    /// `due`): its index, the envs' steps and resets, the window that opened at `since`.
    /// Every driver builds its checkpoints this way (the trainer and the Python `Run`).
    pub fn due(
        task: &'a TaskId,
        settings: &EvalSettings<'a>,
        schedule: &CheckpointSchedule,
        core: &Lockstep,
        since: u64,
        last: bool,
    ) -> Self {
        Self {
            task,
            episodes: settings.episodes,
            episode_len: settings.episode_len,
            greedy: settings.greedy,
            checkpoint: schedule.done,
            total_steps: core.total_steps(),
            resets: core.totals().resets,
            since,
            split_eval_every: settings.split_eval_every,
            last,
        }
    }
}

impl CheckpointEval<'_> {
    /// Whether this checkpoint evaluates `split`.
    pub fn evaluates(&self, split: &str) -> bool {
        let every = self.split_eval_every.get(split).copied();
        split_is_due(every, self.since, self.total_steps, self.last)
    }
}

/// Where a run's recorder (`--record-rerun`, `--record-mcap`) takes part in an evaluation.
pub struct EvalRecorder<'r> {
    /// The recorder: it gets every evaluation record.
    pub recorder: &'r mut dyn Recorder,
    /// The task indices of every split whose episodes it records at this evaluation (`None`:
    /// none; a run records them at its final evaluation).
    pub episodes: Option<&'r [u32]>,
}

/// Evaluates `agent` on every pool the checkpoint evaluates ([`CheckpointEval::evaluates`]), appends each split's record to `out` (and hands it to the
/// recorder, which also records its chosen episodes) and returns the records in split order.
pub fn evaluate_at_checkpoint(
    pools: &mut [EvalPool],
    agent: &mut dyn Agent,
    at: &CheckpointEval<'_>,
    workers: &Workers,
    out: &mut dyn RunOutput,
    events: &mut dyn HarnessEvents,
    mut recording: Option<EvalRecorder<'_>>,
) -> Result<Vec<EvalRecord>, HarnessError> {
    let mut records = Vec::with_capacity(pools.len());
    if let Some(r) = recording.as_mut().filter(|r| r.episodes.is_some()) {
        r.recorder.checkpoint(at.total_steps).map_err(|e| HarnessError::Config(e.to_string()))?;
    }
    for pool in pools.iter_mut().filter(|p| at.evaluates(&p.split.name)) {
        let spec = EvalSpec {
            task: at.task.clone(),
            split: pool.split.name.clone(),
            episodes: at.episodes.unwrap_or(pool.split.episodes),
            episode_len: at.episode_len,
            greedy: at.greedy,
        };
        let mut chosen = recording.as_mut().and_then(|r| {
            r.episodes.map(|episodes| Recording {
                episodes: episodes.to_vec(),
                recorder: &mut *r.recorder,
            })
        });
        let summary = evaluate(&mut pool.tasks, agent, &spec, workers, events, chosen.as_mut())?;
        drop(chosen);
        let record = summary.record(&spec, at.checkpoint, at.total_steps, at.resets);
        out.eval(&record)?;
        if let Some(r) = recording.as_mut() {
            r.recorder.evaluation(&record).map_err(|e| HarnessError::Config(e.to_string()))?;
        }
        events.eval_finished(&record);
        records.push(record);
    }
    Ok(records)
}
