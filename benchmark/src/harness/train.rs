//! The training harness: K envs in lockstep, phases under a regime, checkpoints and evaluation.
//!
//! Step accounting: one lockstep steps every env once, so total env steps = locksteps x K.
//! Training stops at the first lockstep where total steps reach `train_steps` (so it may run
//! up to K - 1 steps past it), and a checkpoint falls at the first lockstep at or past each
//! multiple of `eval_every`, and at the end.

use std::collections::BTreeMap;
use std::path::Path;

use crate::agent::{ActInput, ActMode, Agent};
use crate::harness::checkpoint_step::CheckpointStep;
use crate::harness::counters::Counters;
use crate::harness::eval_pool::{EvalPool, EvalRecorder, EvalSettings};
use crate::harness::events::HarnessEvents;
use crate::harness::lockstep::{Lockstep, LockstepConfig, RegimeBuilder};
use crate::harness::persist::restore_run_checkpoint;
use crate::harness::schedule::{
    check_eval_every, check_split_eval_every, CheckpointSchedule, DueCheckpoint,
};
use crate::harness::workers::{Parallelism, Workers};
use crate::harness::HarnessError;
use crate::observation::ObsMode;
use crate::record::Recorder;
use crate::results::{EvalRecord, RunOutput};
use crate::space::Action;
use crate::task::{TaskId, TaskMode, TaskSpec};
use crate::task_factory::{TaskFactory, TaskOptions, TaskRequest};

/// What to train and evaluate.
#[derive(Clone, Debug)]
pub struct TrainConfig {
    /// Run seed: every env's streams derive from (seed, env index).
    pub seed: u64,
    /// Training envs K.
    pub num_envs: usize,
    /// Training env steps (0: evaluate once, without training).
    pub train_steps: u64,
    /// Checkpoint (and evaluation) interval in env steps.
    pub eval_every: u64,
    /// Splits evaluated at each checkpoint.
    pub eval_splits: Vec<String>,
    /// Splits evaluated on a longer interval of their own (a multiple of `eval_every`): only
    /// at the checkpoints on it and at the last.
    pub split_eval_every: BTreeMap<String, u64>,
    /// Episodes per split (`None`: each split's own number).
    pub eval_episodes: Option<u32>,
    /// Tasks evaluated in lockstep at a time.
    pub eval_batch: usize,
    /// Greedy evaluation.
    pub greedy: bool,
    /// Observation mode.
    pub obs_mode: ObsMode,
    /// Task options.
    pub options: TaskOptions,
    /// Stop with [`HarnessError::Interrupted`] at this many steps (tests of resuming).
    pub interrupt_at_step: Option<u64>,
    /// When the worker pool is used (results never depend on it).
    pub parallelism: Parallelism,
}

impl TrainConfig {
    /// Training only (no evaluation, no interruption), state observations, default options:
    /// for benchmarks and calibration.
    pub fn training_only(seed: u64, num_envs: usize, train_steps: u64) -> Self {
        Self {
            seed,
            num_envs,
            train_steps,
            eval_every: train_steps.max(1),
            eval_splits: Vec::new(),
            split_eval_every: BTreeMap::new(),
            eval_episodes: None,
            eval_batch: 1,
            greedy: false,
            obs_mode: ObsMode::State,
            options: TaskOptions::new(),
            interrupt_at_step: None,
            parallelism: Parallelism::Adaptive,
        }
    }
}

/// What a `run` call did.
#[derive(Clone, Debug)]
pub struct RunSummary {
    /// Counters over all envs at the end.
    pub totals: Counters,
    /// Evaluation records written in this call.
    pub evals: Vec<EvalRecord>,
}

/// The phase loop over K envs, with checkpointing and evaluation.
pub struct Trainer<'f> {
    factory: &'f dyn TaskFactory,
    config: TrainConfig,
    spec: TaskSpec,
    core: Lockstep,
    eval_pools: Vec<EvalPool>,
    schedule: CheckpointSchedule,
    recording: Option<(Vec<u32>, Box<dyn Recorder>)>,
}

impl<'f> Trainer<'f> {
    /// Builds the K training envs (with their initial, counted resets) and the evaluation pools.
    pub fn new(
        factory: &'f dyn TaskFactory,
        config: TrainConfig,
        threads: usize,
        make_regime: &RegimeBuilder<'_>,
    ) -> Result<Self, HarnessError> {
        if config.num_envs == 0 || config.eval_batch == 0 {
            return Err(HarnessError::Config("num_envs and eval_batch must be at least 1".into()));
        }
        if config.train_steps > 0 {
            check_eval_every(config.eval_every).map_err(HarnessError::Config)?;
        }
        check_split_eval_every(&config.split_eval_every, &config.eval_splits, config.eval_every)
            .map_err(HarnessError::Config)?;
        let workers = Workers::with_policy(threads, config.parallelism)
            .map_err(|e| HarnessError::Config(format!("threads: {e}")))?;
        let eval_pools = EvalPool::build(
            factory,
            &config.eval_splits,
            config.obs_mode,
            &config.options,
            config.eval_batch,
        )?;
        let core_config = LockstepConfig {
            seed: config.seed,
            num_envs: if config.train_steps > 0 { config.num_envs } else { 0 },
            obs_mode: config.obs_mode,
            options: config.options.clone(),
            split: None,
            start: crate::harness::EpisodeStart::Reset,
        };
        let core = Lockstep::new(factory, &core_config, workers, make_regime)?;
        let spec = match (core.spec(), eval_pools.first()) {
            (Some(s), _) => s.clone(),
            (None, Some(p)) => p.first_task().spec().clone(),
            (None, None) => factory
                .make(&TaskRequest {
                    split: factory.train_split(),
                    mode: TaskMode::Train,
                    obs_mode: config.obs_mode,
                    options: &config.options,
                    env: 0,
                })
                .map_err(|e| HarnessError::task(0, e))?
                .spec()
                .clone(),
        };
        Ok(Self {
            factory,
            schedule: CheckpointSchedule::new(config.train_steps, config.eval_every),
            config,
            spec,
            core,
            eval_pools,
            recording: None,
        })
    }

    /// Records evaluation episodes `episodes` (task indices) of every split at the final
    /// evaluation into `recorder`, and finishes it when the run ends.
    pub fn record(&mut self, episodes: Vec<u32>, recorder: Box<dyn Recorder>) {
        self.recording = Some((episodes, recorder));
    }

    fn finish_recording(&mut self) -> Result<(), HarnessError> {
        if let Some((_, r)) = self.recording.as_mut() {
            r.finish().map_err(|e| HarnessError::Config(e.to_string()))?;
        }
        Ok(())
    }

    /// The task's spec.
    pub fn spec(&self) -> &TaskSpec {
        &self.spec
    }

    /// Env steps over all envs so far.
    pub fn total_steps(&self) -> u64 {
        self.core.total_steps()
    }

    /// Counters over all envs.
    pub fn totals(&self) -> Counters {
        self.core.totals()
    }

    /// Per-env counters.
    pub fn env_counters(&self) -> Vec<Counters> {
        self.core.env_counters()
    }

    /// Trains to `train_steps` (evaluating at every checkpoint), or evaluates once if it is 0.
    pub fn run(
        &mut self,
        agent: &mut dyn Agent,
        out: &mut dyn RunOutput,
        events: &mut dyn HarnessEvents,
    ) -> Result<RunSummary, HarnessError> {
        let mut evals = Vec::new();
        if self.config.train_steps == 0 {
            let only = DueCheckpoint { since: 0, last: true };
            evals.extend(self.checkpoint(only, agent, out, events, false)?);
            self.finish_recording()?;
            return Ok(RunSummary { totals: self.totals(), evals });
        }
        events.train_started(self.config.train_steps, self.total_steps());
        while self.total_steps() < self.config.train_steps {
            self.lockstep_once(agent, out)?;
            let steps = self.total_steps();
            if self.core.locksteps().is_multiple_of(64) {
                events.train_progress(&self.totals());
            }
            if let Some(stop) = self.config.interrupt_at_step {
                if steps >= stop {
                    return Err(HarnessError::Interrupted { at_step: steps });
                }
            }
            if let Some(due) = self.schedule.due_checkpoint(steps) {
                evals.extend(self.checkpoint(due, agent, out, events, true)?);
            }
        }
        events.train_progress(&self.totals());
        events.train_finished();
        self.finish_recording()?;
        Ok(RunSummary { totals: self.totals(), evals })
    }

    /// One lockstep driven by `agent`: act, step every env, resolve the phase ends at once
    /// (asking the agent for reset requests), then let the agent learn.
    fn lockstep_once(
        &mut self,
        agent: &mut dyn Agent,
        out: &mut dyn RunOutput,
    ) -> Result<(), HarnessError> {
        let privileged: Vec<Vec<f32>> =
            if agent.uses_privileged_state() { self.core.privileged_states() } else { Vec::new() };
        let (observations, envs, phase_start, rngs) = self.core.act_view();
        let actions = agent
            .act(ActInput {
                observations,
                envs,
                phase_start,
                rngs,
                privileged: &privileged,
                mode: ActMode::Train,
            })
            .map_err(HarnessError::Agent)?;
        let actions: Vec<Option<Action>> = actions.into_iter().map(Some).collect();
        let mut transitions = self.core.step(&actions)?;
        let recorder = self.recording.as_mut().map(|(_, r)| r.as_mut() as &mut dyn Recorder);
        let resolved = self.core.resolve_phase_ends(
            &|_| true,
            &mut |i| agent.wants_reset(i),
            out,
            recorder,
        )?;
        for end in resolved {
            let t = &mut transitions[end.env];
            t.reset = end.record.reset.is_some();
            t.final_observation = Some(end.final_observation);
        }
        agent.observe(&transitions).map_err(HarnessError::Agent)
    }

    /// The checkpoint `due`: evaluates every split due (the recorder records its chosen
    /// episodes at the last) and, when `save`, saves the checkpoint ([`CheckpointStep`], the
    /// step the Python `Run` takes too).
    fn checkpoint(
        &mut self,
        due: DueCheckpoint,
        agent: &mut dyn Agent,
        out: &mut dyn RunOutput,
        events: &mut dyn HarnessEvents,
        save: bool,
    ) -> Result<Vec<EvalRecord>, HarnessError> {
        let recording = self.recording.as_mut().map(|(episodes, recorder)| EvalRecorder {
            recorder: recorder.as_mut(),
            episodes: due.last.then_some(episodes.as_slice()),
        });
        let mut step = CheckpointStep {
            core: &self.core,
            schedule: &self.schedule,
            pools: &mut self.eval_pools,
            task: &self.spec.id,
            settings: EvalSettings {
                episodes: self.config.eval_episodes,
                episode_len: self.spec.defaults.eval_episode_len,
                greedy: self.config.greedy,
                split_eval_every: &self.config.split_eval_every,
            },
            out,
        };
        if !save {
            return step.evaluate(due, agent, events, recording);
        }
        let (records, saved) = step.take(due, agent, events, recording, None, |agent, dir| {
            agent.save(dir).map_err(HarnessError::Agent)
        })?;
        if let Some(path) = saved {
            events.checkpoint_saved(&path, &self.totals());
        }
        Ok(records)
    }

    /// Simulator provenance reported by the first task instance.
    pub fn simulator_provenance(&self) -> std::collections::BTreeMap<String, String> {
        match (self.core.num_envs(), self.eval_pools.first()) {
            (1.., _) => self.core.simulator_provenance(),
            (0, Some(p)) => p.first_task().provenance(),
            (0, None) => Default::default(),
        }
    }

    /// The factory this trainer builds tasks with.
    pub fn factory(&self) -> &dyn TaskFactory {
        self.factory
    }

    /// The task ID.
    pub fn task_id(&self) -> &TaskId {
        &self.spec.id
    }

    /// Restores the state of checkpoint folder `dir` into the envs and `agent`; returns the
    /// (train, eval) log sizes the checkpoint covers.
    pub fn restore(
        &mut self,
        dir: &Path,
        agent: &mut dyn Agent,
    ) -> Result<(u64, u64), HarnessError> {
        let restored =
            restore_run_checkpoint(dir, &mut self.core, &self.spec.id, &mut self.schedule, |d| {
                agent.load(d).map_err(HarnessError::Agent)
            })?;
        Ok((restored.train_log_bytes, restored.eval_log_bytes))
    }
}
