//! Driving one task with a scripted agent (an oracle) until a test holds: the way back of the
//! `oracle-reset` regime, the forward drive of a solved start, and the oracles' own checks.

use serde::{Deserialize, Serialize};

use crate::agent::{ActInput, ActMode, Agent};
use crate::harness::HarnessError;
use crate::names::UnknownName;
use crate::observation::Observation;
use crate::rng::stream;
use crate::space::Action;
use crate::task::{SimFault, StepOutcome, Task, TaskSpec};
use crate::task_factory::TaskFactory;

/// What follows every reset of a training env.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum EpisodeStart {
    /// The reset's start state, and the task goal (the protocol's).
    #[default]
    Reset,
    /// The state the task's forward oracle reaches from the reset (the task solved), and the
    /// backward goal; a backward phase succeeds by the task's start-state test. For backward
    /// demonstrations (`spp_bench.datasets`), not a training protocol.
    Solved,
}

impl EpisodeStart {
    /// Every value, in order.
    pub const ALL: [EpisodeStart; 2] = [EpisodeStart::Reset, EpisodeStart::Solved];

    /// The name used in requests (`reset`, `solved`).
    pub fn as_str(self) -> &'static str {
        match self {
            EpisodeStart::Reset => "reset",
            EpisodeStart::Solved => "solved",
        }
    }

    /// Parses a name, or the error naming the accepted ones.
    pub fn parse(name: &str) -> Result<Self, UnknownName> {
        Self::ALL.into_iter().find(|s| s.as_str() == name).ok_or_else(|| {
            UnknownName::new("episode start", name, &Self::ALL.map(EpisodeStart::as_str))
        })
    }
}

/// The scripted drives of one env or of a run, counted apart from resets (their steps are in
/// `env_steps` too: every simulated step is).
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct ScriptedCounts {
    /// Returns the `oracle-reset` regime made (one per phase end where it resets).
    pub returns: u64,
    /// Returns that passed the task's start-state test (no reset spent).
    pub returns_reached: u64,
    /// Env steps the backward oracle took in returns.
    pub return_steps: u64,
    /// Forward-oracle drives after a reset (episode start `solved`).
    pub solved_starts: u64,
    /// Of those, drives that did not solve the task (the env was reset again).
    pub unsolved_starts: u64,
    /// Env steps the forward oracle took in solved starts.
    pub solve_steps: u64,
}

impl ScriptedCounts {
    /// Whether nothing was scripted (the counts are then left out of records).
    pub fn is_zero(&self) -> bool {
        *self == Self::default()
    }

    /// Adds `o` into `self`.
    pub fn add(&mut self, o: &ScriptedCounts) {
        self.returns += o.returns;
        self.returns_reached += o.returns_reached;
        self.return_steps += o.return_steps;
        self.solved_starts += o.solved_starts;
        self.unsolved_starts += o.unsolved_starts;
        self.solve_steps += o.solve_steps;
    }
}

/// The scripted agents one env needs: the forward oracle for solved starts, the backward
/// oracle for `oracle-reset` returns.
#[derive(Default)]
pub(crate) struct Scripts {
    pub forward: Option<Box<dyn Agent>>,
    pub backward: Option<Box<dyn Agent>>,
}

impl Scripts {
    /// The oracles of `factory`'s task that `returns` (the regime returns by script) and
    /// `start` need, or the error saying which the task lacks.
    pub fn build(
        factory: &dyn TaskFactory,
        spec: &TaskSpec,
        returns: bool,
        start: EpisodeStart,
    ) -> Result<Self, HarnessError> {
        let mut scripts = Scripts::default();
        if returns {
            scripts.backward = Some(factory.backward_oracle(spec).ok_or_else(|| {
                HarnessError::Config(format!(
                    "regime `oracle-reset` drives envs back with the task's backward oracle;                      task `{}` has none (SPP, Sawyer-Peg and the line world have one)",
                    spec.id
                ))
            })?);
        }
        if start == EpisodeStart::Solved {
            if factory.backward_oracle(spec).is_none() {
                return Err(HarnessError::Config(format!(
                    "episode start `solved` needs a task with a start-state test and a backward                      oracle; task `{}` has none",
                    spec.id
                )));
            }
            scripts.forward = Some(factory.oracle(spec).ok_or_else(|| {
                HarnessError::Config(format!("task `{}` has no scripted oracle", spec.id))
            })?);
        }
        Ok(scripts)
    }
}

/// Refuses, with the error naming what is missing, a regime that returns by script
/// (`returns`) or an episode start of `start` on a task without the oracles they need: the
/// one check the CLI, the sweeps and the Python envs make before anything is written.
pub fn check_scripts(
    factory: &dyn TaskFactory,
    spec: &TaskSpec,
    returns: bool,
    start: EpisodeStart,
) -> Result<(), HarnessError> {
    Scripts::build(factory, spec, returns, start).map(|_| ())
}

/// Whether the task's start-state test holds.
pub fn at_start(task: &dyn Task) -> bool {
    task.start_state_reached() == Some(true)
}

/// Whether the task's forward goal holds.
pub fn solved(task: &dyn Task) -> bool {
    task.task_goal_satisfied()
}

/// What a scripted drive did.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ScriptedDrive {
    /// Env steps taken.
    pub steps: u32,
    /// The test held when the drive stopped.
    pub reached: bool,
    /// Steps spent in a ground-truth irreversible state.
    pub ground_truth_steps: u32,
    /// The fault that stopped the drive, if one did.
    pub fault: Option<SimFault>,
    /// Failed actions among the steps.
    pub failed_actions: u32,
    /// In-place repairs made during the steps.
    pub repairs: u32,
}

/// Steps `task` (env slot `env`) with `agent`'s actions until `done(task)` holds (checked
/// before every step, so a state that already passes takes no step), a step faults, or
/// `budget` steps are spent; `on_step` sees each outcome. The agent gets an empty observation
/// and the task's privileged state (scripted agents read only that) and must draw no random
/// numbers: its stream is a fixed one, the same at every drive.
pub fn drive_scripted(
    task: &mut dyn Task,
    agent: &mut dyn Agent,
    env: usize,
    budget: u32,
    done: &dyn Fn(&dyn Task) -> bool,
    on_step: &mut dyn FnMut(&dyn Task, &Action, &StepOutcome),
) -> Result<ScriptedDrive, HarnessError> {
    let observations = [Observation::default()];
    let mut rngs = [stream(0, "scripted", env as u64)];
    let mut drive = ScriptedDrive::default();
    let space = task.spec().action_space.clone();
    while drive.steps < budget {
        if done(task) {
            drive.reached = true;
            return Ok(drive);
        }
        let privileged = [task.privileged_state()];
        let actions = agent
            .act(ActInput {
                observations: &observations,
                envs: &[env],
                phase_start: &[drive.steps == 0],
                rngs: &mut rngs,
                privileged: &privileged,
                mode: ActMode::Eval { greedy: true },
            })
            .map_err(HarnessError::Agent)?;
        let [action] = <[Action; 1]>::try_from(actions)
            .map_err(|a| HarnessError::ActionCount { got: a.len(), expected: 1 })?;
        space.validate(&action).map_err(|e| HarnessError::invalid_action(env, e, &space))?;
        let out = task.step(&action).map_err(|e| HarnessError::task(env, e))?;
        drive.steps += 1;
        drive.ground_truth_steps += u32::from(task.ground_truth_irreversible());
        drive.failed_actions += u32::from(out.failed_action);
        drive.repairs += out.repairs;
        on_step(task, &action, &out);
        if out.fault.is_some() {
            drive.fault = out.fault;
            return Ok(drive);
        }
    }
    drive.reached = done(task);
    Ok(drive)
}
