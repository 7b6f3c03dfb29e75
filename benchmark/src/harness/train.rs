//! The training harness: K envs in lockstep, phases under a regime, checkpoints and evaluation.
//!
//! Step accounting: one lockstep steps every env once, so total env steps = locksteps x K.
//! Training stops at the first lockstep where total steps reach `train_steps` (so it may run
//! up to K - 1 steps past it), and a checkpoint falls at the first lockstep at or past each
//! multiple of `eval_every`, and at the end.

use crate::agent::{ActInput, ActMode, Agent, Transition};
use crate::harness::counters::Counters;
use crate::harness::env_slot::EnvSlot;
use crate::harness::eval::{evaluate, EvalSpec};
use crate::harness::events::HarnessEvents;
use crate::harness::workers::{Parallelism, Workers};
use crate::harness::HarnessError;
use crate::observation::{ObsMode, Observation};
use crate::record::{Recorder, Recording};
use crate::regime::{RegimeError, ResetRegime};
use crate::results::{EvalRecord, RunOutput};
use crate::rng::{stream, StreamRng};
use crate::space::Space;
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
    envs: Vec<EnvSlot>,
    env_ids: Vec<usize>,
    observations: Vec<Observation>,
    agent_rngs: Vec<StreamRng>,
    phase_start: Vec<bool>,
    workers: Workers,
    eval_pools: Vec<EvalPool>,
    lockstep: u64,
    checkpoints_done: u64,
    next_checkpoint: u64,
    recording: Option<(Vec<u32>, Box<dyn Recorder>)>,
}

/// Builds one regime instance per env.
pub type RegimeBuilder<'a> = dyn Fn(&TaskSpec) -> Result<Box<dyn ResetRegime>, RegimeError> + 'a;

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
        let train_split = factory.train_split();
        let k = if config.train_steps > 0 { config.num_envs } else { 0 };
        let mut envs = Vec::with_capacity(k);
        let mut observations = vec![Observation::default(); k];
        for i in 0..k {
            let mut task = make(train_split, TaskMode::Train, i)?;
            let regime = make_regime(task.spec())?;
            task.use_episodic_rules(regime.resets_every_phase());
            envs.push(EnvSlot::new(i, config.seed, task, regime));
        }
        let spec = match (envs.first(), eval_pools.first()) {
            (Some(e), _) => e.task.spec().clone(),
            (None, Some(p)) => p.tasks[0].spec().clone(),
            (None, None) => make(train_split, TaskMode::Train, 0)?.spec().clone(),
        };
        for (env, obs) in envs.iter_mut().zip(observations.iter_mut()) {
            env.start(obs)?;
        }
        Ok(Self {
            factory,
            agent_rngs: (0..k).map(|i| stream(config.seed, "agent", i as u64)).collect(),
            phase_start: vec![true; k],
            env_ids: (0..k).collect(),
            next_checkpoint: config.eval_every,
            config,
            spec,
            envs,
            observations,
            workers,
            eval_pools,
            lockstep: 0,
            checkpoints_done: 0,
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
        self.lockstep * self.envs.len() as u64
    }

    /// Counters over all envs.
    pub fn totals(&self) -> Counters {
        Counters::sum(self.envs.iter().map(|e| &e.counters))
    }

    /// Per-env counters.
    pub fn env_counters(&self) -> Vec<Counters> {
        self.envs.iter().map(|e| e.counters.clone()).collect()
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
        let action_space = self.spec.action_space.clone();
        while self.total_steps() < self.config.train_steps {
            self.lockstep_once(agent, out, &action_space)?;
            let steps = self.total_steps();
            if self.lockstep % 64 == 0 {
                events.train_progress(&self.totals());
            }
            if let Some(stop) = self.config.interrupt_at_step {
                if steps >= stop {
                    return Err(HarnessError::Interrupted { at_step: steps });
                }
            }
            if steps >= self.next_checkpoint || steps >= self.config.train_steps {
                self.checkpoints_done += 1;
                while self.next_checkpoint <= steps {
                    self.next_checkpoint += self.config.eval_every;
                }
                let last = steps >= self.config.train_steps;
                evals.extend(self.evaluate_all(agent, out, events, last)?);
                self.save_checkpoint(agent, out, events)?;
            }
        }
        events.train_progress(&self.totals());
        events.train_finished();
        self.finish_recording()?;
        Ok(RunSummary { totals: self.totals(), evals })
    }

    fn lockstep_once(
        &mut self,
        agent: &mut dyn Agent,
        out: &mut dyn RunOutput,
        action_space: &Space,
    ) -> Result<(), HarnessError> {
        let k = self.envs.len();
        let privileged: Vec<Vec<f32>> = if agent.uses_privileged_state() {
            self.envs.iter().map(|e| e.task.privileged_state()).collect()
        } else {
            Vec::new()
        };
        let actions = agent
            .act(ActInput {
                observations: &self.observations,
                envs: &self.env_ids,
                phase_start: &self.phase_start,
                rngs: &mut self.agent_rngs,
                privileged: &privileged,
                mode: ActMode::Train,
            })
            .map_err(HarnessError::Agent)?;
        if actions.len() != k {
            return Err(HarnessError::ActionCount { got: actions.len(), expected: k });
        }
        for (i, a) in actions.iter().enumerate() {
            action_space
                .validate(a)
                .map_err(|e| HarnessError::invalid_action(i, e, action_space))?;
        }
        let phase_len = self.spec.phase_len;
        let results = self.workers.map3(
            &mut self.envs,
            &mut self.observations,
            &actions,
            |_, env, obs, a| env.step(a, obs, phase_len),
        );
        self.lockstep += 1;
        let mut transitions = Vec::with_capacity(k);
        let mut any_end = false;
        for (i, r) in results.into_iter().enumerate() {
            let r = r?;
            let phase_end = self.envs[i].pending.is_some();
            any_end |= phase_end;
            transitions.push(Transition {
                env: i,
                reward: r.reward,
                terminated: r.terminated,
                truncated: r.truncated,
                success: r.success,
                failed_action: r.failed_action,
                phase_end,
                reset: false,
                goal_kind: self.envs[i].phase.goal_kind,
                final_observation: None,
            });
            self.phase_start[i] = false;
        }
        if any_end {
            self.resolve_phase_ends(agent, out, &mut transitions)?;
        }
        agent.observe(&transitions).map_err(HarnessError::Agent)
    }

    fn resolve_phase_ends(
        &mut self,
        agent: &mut dyn Agent,
        out: &mut dyn RunOutput,
        transitions: &mut [Transition],
    ) -> Result<(), HarnessError> {
        let requests: Vec<bool> = (0..self.envs.len())
            .map(|i| self.envs[i].pending.is_some() && agent.wants_reset(i))
            .collect();
        let before: Vec<u64> = self.envs.iter().map(|e| e.counters.resets).collect();
        let mut running_resets: u64 = before.iter().sum();
        let outcomes = self.workers.map3(
            &mut self.envs,
            &mut self.observations,
            &requests,
            |_, env, obs, &req| env.finish_phase(req, obs),
        );
        let total_steps = self.total_steps();
        for (i, outcome) in outcomes.into_iter().enumerate() {
            let Some(mut phase) = outcome? else { continue };
            running_resets += self.envs[i].counters.resets - before[i];
            phase.record.total_steps = total_steps;
            phase.record.total_resets = running_resets;
            out.phase(&phase.record)?;
            if let Some((_, r)) = self.recording.as_mut() {
                r.training_phase(&phase.record).map_err(|e| HarnessError::Config(e.to_string()))?;
            }
            transitions[i].reset = phase.record.reset.is_some();
            transitions[i].final_observation = Some(phase.final_observation);
            self.phase_start[i] = true;
        }
        Ok(())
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
            let summary =
                evaluate(&mut pool.tasks, agent, &spec, &self.workers, events, recording.as_mut())?;
            let record = EvalRecord {
                checkpoint: self.checkpoints_done,
                total_steps: self.lockstep * self.envs.len() as u64,
                total_resets: totals.resets,
                split: spec.split.clone(),
                episodes: spec.episodes,
                successes: summary.successes,
                success_rate: summary.success_rate,
                success_ci95: summary.success_ci95,
                mean_return: summary.mean_return,
                mean_length: summary.mean_length,
                metrics: summary.metrics.clone(),
                episode_success: summary.success_string(),
            };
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
        match (self.envs.first(), self.eval_pools.first()) {
            (Some(e), _) => e.task.provenance(),
            (None, Some(p)) => p.tasks[0].provenance(),
            (None, None) => Default::default(),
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
