//! The training harness: K envs in lockstep, phases under a regime, checkpoints and evaluation.
//!
//! Step accounting: one lockstep steps every env once, so total env steps = locksteps x K.
//! Training stops at the first lockstep where total steps reach `train_steps` (so it may run
//! up to K - 1 steps past it), and a checkpoint falls at the first lockstep at or past each
//! multiple of `eval_every`, and at the end.

use crate::agent::{ActInput, ActMode, Agent};
use crate::harness::counters::Counters;
use crate::harness::eval::{evaluate, EvalSpec};
use crate::harness::events::HarnessEvents;
use crate::harness::lockstep::{Lockstep, LockstepConfig, RegimeBuilder};
use crate::harness::schedule::CheckpointSchedule;
use crate::harness::workers::{Parallelism, Workers};
use crate::harness::HarnessError;
use crate::observation::ObsMode;
use crate::record::{Recorder, Recording};
use crate::results::{EvalRecord, RunOutput};
use crate::space::Action;
use crate::split::SplitDef;
use crate::task::{Task, TaskId, TaskMode, TaskSpec};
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

struct EvalPool {
    split: SplitDef,
    tasks: Vec<Box<dyn Task>>,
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
        if config.train_steps > 0 && config.eval_every == 0 {
            return Err(HarnessError::Config("eval_every must be at least 1".into()));
        }
        let workers = Workers::with_policy(threads, config.parallelism)
            .map_err(|e| HarnessError::Config(format!("threads: {e}")))?;
        let make = |split: &SplitDef, mode, env| {
            factory
                .make(&TaskRequest {
                    split,
                    mode,
                    obs_mode: config.obs_mode,
                    options: &config.options,
                    env,
                })
                .map_err(|e| HarnessError::task(0, e))
        };
        let mut eval_pools = Vec::new();
        for name in &config.eval_splits {
            let split =
                factory.split(name).map_err(|e| HarnessError::Config(e.to_string()))?.clone();
            let tasks = (0..config.eval_batch)
                .map(|_| make(&split, TaskMode::Eval, 0))
                .collect::<Result<Vec<_>, _>>()?;
            eval_pools.push(EvalPool { split, tasks });
        }
        let core_config = LockstepConfig {
            seed: config.seed,
            num_envs: if config.train_steps > 0 { config.num_envs } else { 0 },
            obs_mode: config.obs_mode,
            options: config.options.clone(),
        };
        let core = Lockstep::new(factory, &core_config, workers, make_regime)?;
        let spec = match (core.spec(), eval_pools.first()) {
            (Some(s), _) => s.clone(),
            (None, Some(p)) => p.tasks[0].spec().clone(),
            (None, None) => make(factory.train_split(), TaskMode::Train, 0)?.spec().clone(),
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
            evals.extend(self.evaluate_all(agent, out, events, true)?);
            self.finish_recording()?;
            return Ok(RunSummary { totals: self.totals(), evals });
        }
        events.train_started(self.config.train_steps, self.total_steps());
        while self.total_steps() < self.config.train_steps {
            self.lockstep_once(agent, out)?;
            let steps = self.total_steps();
            if self.core.locksteps() % 64 == 0 {
                events.train_progress(&self.totals());
            }
            if let Some(stop) = self.config.interrupt_at_step {
                if steps >= stop {
                    return Err(HarnessError::Interrupted { at_step: steps });
                }
            }
            if let Some(last) = self.schedule.due(steps) {
                evals.extend(self.evaluate_all(agent, out, events, last)?);
                self.save_checkpoint(agent, out, events)?;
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

    fn evaluate_all(
        &mut self,
        agent: &mut dyn Agent,
        out: &mut dyn RunOutput,
        events: &mut dyn HarnessEvents,
        last: bool,
    ) -> Result<Vec<EvalRecord>, HarnessError> {
        let totals = self.totals();
        let mut records = Vec::new();
        for pool in &mut self.eval_pools {
            let spec = EvalSpec {
                task: self.spec.id.clone(),
                split: pool.split.name.clone(),
                episodes: self.config.eval_episodes.unwrap_or(pool.split.episodes),
                episode_len: self.spec.defaults.eval_episode_len,
                greedy: self.config.greedy,
            };
            let mut recording = match (&mut self.recording, last) {
                (Some((episodes, recorder)), true) => {
                    Some(Recording { episodes: episodes.clone(), recorder: recorder.as_mut() })
                }
                _ => None,
            };
            let summary = evaluate(
                &mut pool.tasks,
                agent,
                &spec,
                self.core.workers(),
                events,
                recording.as_mut(),
            )?;
            let record =
                summary.record(&spec, self.schedule.done, self.core.total_steps(), totals.resets);
            out.eval(&record)?;
            if let Some((_, r)) = self.recording.as_mut() {
                r.evaluation(&record).map_err(|e| HarnessError::Config(e.to_string()))?;
            }
            events.eval_finished(&record);
            records.push(record);
        }
        Ok(records)
    }

    /// Simulator provenance reported by the first task instance.
    pub fn simulator_provenance(&self) -> std::collections::BTreeMap<String, String> {
        match (self.core.num_envs(), self.eval_pools.first()) {
            (1.., _) => self.core.simulator_provenance(),
            (0, Some(p)) => p.tasks[0].provenance(),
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
}

#[path = "train_persist.rs"]
mod persist;
