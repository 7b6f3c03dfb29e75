//! The lockstep core: K training envs stepped together under their regimes.
//!
//! This is the one place where the semantics that decide the numbers run: actions are
//! validated, every env steps, phase ends are resolved (the regime's decision, the agent's
//! reset request, resets, the next goal), counters move and phase records are written. The
//! CLI's push-style [`Trainer`](crate::harness::Trainer) and the Python vector env are two
//! drivers of it.
//!
//! A lockstep is two halves: [`Lockstep::step`] applies actions (a phase that ends is left
//! *pending*) and [`Lockstep::resolve_phase_ends`] resolves the pending ends. The trainer runs
//! both halves in one call (Gymnasium's same-step autoreset); a driver may also resolve an
//! env's end at its next call and leave that env unstepped in between (next-step autoreset).

use crate::agent::Transition;
use crate::harness::counters::{Counters, ResetCause};
use crate::harness::env_slot::EnvSlot;
use crate::harness::scripted::{EpisodeStart, Scripts};
use crate::harness::workers::Workers;
use crate::harness::HarnessError;
use crate::observation::{ObsMode, Observation};
use crate::record::Recorder;
use crate::regime::{RegimeError, ResetRegime};
use crate::results::{PhaseRecord, RunOutput};
use crate::rng::{stream, StreamRng};
use crate::space::Action;
use crate::task::{TaskMode, TaskSpec};
use crate::task_factory::{TaskFactory, TaskOptions, TaskRequest};

/// Builds one regime instance per env.
pub type RegimeBuilder<'a> = dyn Fn(&TaskSpec) -> Result<Box<dyn ResetRegime>, RegimeError> + 'a;

/// What the K training envs are built from.
#[derive(Clone, Debug)]
pub struct LockstepConfig {
    /// Run seed: every env's streams derive from (seed, env index).
    pub seed: u64,
    /// Training envs K.
    pub num_envs: usize,
    /// Observation mode.
    pub obs_mode: ObsMode,
    /// Task options.
    pub options: TaskOptions,
    /// The split resets draw from (`None`: the task's training split, the protocol's).
    pub split: Option<String>,
    /// What follows every reset (the protocol: the reset's own start state).
    pub start: EpisodeStart,
}

/// A phase end that was resolved: its record (already written) and the last observation of
/// the phase (the observation that follows it belongs to the next phase).
#[derive(Clone, Debug)]
pub struct ResolvedEnd {
    /// Env slot.
    pub env: usize,
    /// The phase record, as written to `train.jsonl`.
    pub record: PhaseRecord,
    /// The last observation of the ended phase.
    pub final_observation: Observation,
}

impl ResolvedEnd {
    /// The reset that followed the phase, if one did.
    pub fn reset(&self) -> Option<ResetCause> {
        self.record.reset
    }
}

/// K training envs in lockstep, with their observations, agent streams and phase flags.
pub struct Lockstep {
    pub(crate) envs: Vec<EnvSlot>,
    pub(crate) observations: Vec<Observation>,
    pub(crate) agent_rngs: Vec<StreamRng>,
    pub(crate) phase_start: Vec<bool>,
    pub(crate) lockstep: u64,
    env_ids: Vec<usize>,
    workers: Workers,
}

impl Lockstep {
    /// Builds `config.num_envs` envs on `factory`'s training split (or `config.split`), each
    /// with its regime (and the oracles a returning regime or a solved start needs), and gives
    /// each its initial (counted) reset and first goal.
    pub fn new(
        factory: &dyn TaskFactory,
        config: &LockstepConfig,
        workers: Workers,
        make_regime: &RegimeBuilder<'_>,
    ) -> Result<Self, HarnessError> {
        let k = config.num_envs;
        let split = match &config.split {
            Some(name) => factory.split(name).map_err(|e| HarnessError::Config(e.to_string()))?,
            None => factory.train_split(),
        };
        let mut envs = Vec::with_capacity(k);
        for i in 0..k {
            let request = TaskRequest {
                split,
                mode: TaskMode::Train,
                obs_mode: config.obs_mode,
                options: &config.options,
                env: i,
            };
            let mut task = factory.make(&request).map_err(|e| HarnessError::task(i, e))?;
            let regime = make_regime(task.spec())?;
            task.use_episodic_rules(regime.resets_every_phase());
            let scripts =
                Scripts::build(factory, task.spec(), regime.returns_by_script(), config.start)?;
            envs.push(
                EnvSlot::new(i, config.seed, task, regime).with_scripts(scripts, config.start),
            );
        }
        let mut observations = vec![Observation::default(); k];
        for (env, obs) in envs.iter_mut().zip(observations.iter_mut()) {
            env.start(obs)?;
        }
        Ok(Self {
            envs,
            observations,
            agent_rngs: (0..k).map(|i| stream(config.seed, "agent", i as u64)).collect(),
            phase_start: vec![true; k],
            lockstep: 0,
            env_ids: (0..k).collect(),
            workers,
        })
    }

    /// Number of envs K.
    pub fn num_envs(&self) -> usize {
        self.envs.len()
    }

    /// The task spec of the envs (`None` with no envs).
    pub fn spec(&self) -> Option<&TaskSpec> {
        self.envs.first().map(|e| e.task.spec())
    }

    /// A snapshot of env `i`'s task (a viewer renders it; the env is not touched).
    pub fn snapshot_env(&self, i: usize) -> Result<crate::task::TaskSnapshot, HarnessError> {
        let env = self.envs.get(i).ok_or_else(|| {
            HarnessError::Config(format!("env {i}; accepted: 0..{}", self.envs.len()))
        })?;
        env.task.snapshot().map_err(|e| HarnessError::task(i, e))
    }

    /// The current observation of every env.
    pub fn observations(&self) -> &[Observation] {
        &self.observations
    }

    /// Env slot indices `0..K` (what agents key per-env state on).
    pub fn env_ids(&self) -> &[usize] {
        &self.env_ids
    }

    /// Whether each env's current observation is the first of a phase.
    pub fn phase_start(&self) -> &[bool] {
        &self.phase_start
    }

    /// The observations, env ids, phase flags and the agent's seeded streams, borrowed
    /// together for one `act` call.
    pub fn act_view(&mut self) -> (&[Observation], &[usize], &[bool], &mut [StreamRng]) {
        (&self.observations, &self.env_ids, &self.phase_start, &mut self.agent_rngs)
    }

    /// Each env's privileged state (scripted agents read it).
    pub fn privileged_states(&self) -> Vec<Vec<f32>> {
        self.envs.iter().map(|e| e.task.privileged_state()).collect()
    }

    /// Whether env `i`'s phase ended and waits for [`Lockstep::resolve_phase_ends`].
    pub fn is_pending(&self, i: usize) -> bool {
        self.envs.get(i).is_some_and(|e| e.pending.is_some())
    }

    /// Env steps over all envs so far.
    pub fn total_steps(&self) -> u64 {
        self.envs.iter().map(|e| e.counters.env_steps).sum()
    }

    /// Lockstep calls of [`Lockstep::step`] so far.
    pub fn locksteps(&self) -> u64 {
        self.lockstep
    }

    /// Counters over all envs.
    pub fn totals(&self) -> Counters {
        Counters::sum(self.envs.iter().map(|e| &e.counters))
    }

    /// Per-env counters.
    pub fn env_counters(&self) -> Vec<Counters> {
        self.envs.iter().map(|e| e.counters.clone()).collect()
    }

    /// The worker threads the envs step on (evaluation uses them too).
    pub fn workers(&self) -> &Workers {
        &self.workers
    }

    /// Simulator provenance of the first env's task.
    pub fn simulator_provenance(&self) -> std::collections::BTreeMap<String, String> {
        self.envs.first().map(|e| e.task.provenance()).unwrap_or_default()
    }

    /// Validates `actions` (one per env; `None` leaves that env unstepped), steps the envs that
    /// have one, and returns their transitions in env order. A phase that ends is left pending;
    /// a pending env must be resolved before it is stepped again.
    pub fn step(&mut self, actions: &[Option<Action>]) -> Result<Vec<Transition>, HarnessError> {
        let k = self.envs.len();
        if actions.len() != k {
            return Err(HarnessError::ActionCount { got: actions.len(), expected: k });
        }
        for (i, a) in actions.iter().enumerate() {
            let Some(a) = a else { continue };
            if self.envs[i].pending.is_some() {
                return Err(HarnessError::Config(format!(
                    "env {i} is stepped while its phase end is unresolved"
                )));
            }
            let space = &self.envs[i].task.spec().action_space;
            space.validate(a).map_err(|e| HarnessError::invalid_action(i, e, space))?;
        }
        let phase_len = self.spec().map_or(0, |s| s.phase_len);
        let results =
            self.workers.map3(&mut self.envs, &mut self.observations, actions, |_, env, obs, a| {
                a.as_ref().map(|a| env.step(a, obs, phase_len)).transpose()
            });
        self.lockstep += 1;
        let mut transitions = Vec::with_capacity(k);
        for (i, r) in results.into_iter().enumerate() {
            let Some(r) = r? else { continue };
            transitions.push(Transition {
                env: i,
                reward: r.reward,
                terminated: r.terminated,
                truncated: r.truncated,
                success: r.success,
                failed_action: r.failed_action,
                phase_end: self.envs[i].pending.is_some(),
                reset: false,
                goal_kind: self.envs[i].phase.goal_kind,
                final_observation: None,
            });
            self.phase_start[i] = false;
        }
        Ok(transitions)
    }

    /// Resolves the pending phase ends of the envs where `select(i)` is true (in env order):
    /// asks `wants_reset(i)` for the agent's request, applies the regime's decision, resets
    /// and draws the next goal, writes each phase record to `out` (and `recorder`), and
    /// returns what was resolved. Running totals in the records count resets in env order.
    pub fn resolve_phase_ends(
        &mut self,
        select: &dyn Fn(usize) -> bool,
        wants_reset: &mut dyn FnMut(usize) -> bool,
        out: &mut dyn RunOutput,
        mut recorder: Option<&mut dyn Recorder>,
    ) -> Result<Vec<ResolvedEnd>, HarnessError> {
        let chosen: Vec<bool> =
            (0..self.envs.len()).map(|i| self.envs[i].pending.is_some() && select(i)).collect();
        if !chosen.contains(&true) {
            return Ok(Vec::new());
        }
        let requests: Vec<Option<bool>> =
            chosen.iter().enumerate().map(|(i, &c)| c.then(|| wants_reset(i))).collect();
        let before: Vec<u64> = self.envs.iter().map(|e| e.counters.resets).collect();
        let mut running_resets: u64 = before.iter().sum();
        let outcomes = self.workers.map3(
            &mut self.envs,
            &mut self.observations,
            &requests,
            |_, env, obs, req| match req {
                Some(req) => env.finish_phase(*req, obs),
                None => Ok(None),
            },
        );
        let total_steps = self.total_steps();
        let mut resolved = Vec::new();
        for (i, outcome) in outcomes.into_iter().enumerate() {
            let Some(mut phase) = outcome? else { continue };
            running_resets += self.envs[i].counters.resets - before[i];
            phase.record.total_steps = total_steps;
            phase.record.total_resets = running_resets;
            out.phase(&phase.record)?;
            if let Some(r) = recorder.as_mut() {
                r.training_phase(&phase.record).map_err(|e| HarnessError::Config(e.to_string()))?;
            }
            self.phase_start[i] = true;
            resolved.push(ResolvedEnd {
                env: i,
                record: phase.record,
                final_observation: phase.final_observation,
            });
        }
        Ok(resolved)
    }
}
