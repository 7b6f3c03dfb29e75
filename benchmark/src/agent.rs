//! The `Agent` trait: what a submission implements. Batched over the K envs.

use std::path::Path;

use thiserror::Error;

use crate::goal::GoalKind;
use crate::observation::Observation;
use crate::rng::StreamRng;
use crate::space::Action;

/// Whether the agent acts for training (and may learn) or for a frozen evaluation.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ActMode {
    /// Training: the actions will be followed by `observe`.
    Train,
    /// Evaluation: no `observe` follows; keep any per-episode state apart from training state.
    Eval {
        /// Take the most likely action instead of sampling (`--greedy`).
        greedy: bool,
    },
}

/// The input of one batched `act` call.
pub struct ActInput<'a> {
    /// One observation per acting env.
    pub observations: &'a [Observation],
    /// For each observation, its env slot (stable over an episode; recurrent agents key on it).
    pub envs: &'a [usize],
    /// For each observation, whether it is the first of a phase (or evaluation episode).
    pub phase_start: &'a [bool],
    /// One seeded random stream per observation: sample actions from these only.
    pub rngs: &'a mut [StreamRng],
    /// Privileged state per observation, filled only for agents that declare
    /// [`Agent::uses_privileged_state`] (empty slice otherwise).
    pub privileged: &'a [Vec<f32>],
    /// Training or evaluation.
    pub mode: ActMode,
}

/// What happened to one env after one action (the unit an agent learns from).
#[derive(Clone, Debug)]
pub struct Transition {
    /// Env slot.
    pub env: usize,
    /// Reward of the step.
    pub reward: f32,
    /// The phase ended by the task's rule (success or hard End): do not bootstrap.
    pub terminated: bool,
    /// The phase ended for any other reason (budget, GT reset, fault): bootstrap from
    /// `final_observation`.
    pub truncated: bool,
    /// The goal was achieved at this step.
    pub success: bool,
    /// The action was blocked or had no effect.
    pub failed_action: bool,
    /// The phase ended at this step (`terminated || truncated`).
    pub phase_end: bool,
    /// A reset follows: the next observation comes from a new start state.
    pub reset: bool,
    /// Goal kind of the phase this step belonged to.
    pub goal_kind: GoalKind,
    /// At a phase end, the observation before the goal switch or reset (for bootstrapping).
    pub final_observation: Option<Observation>,
}

/// Errors an agent reports.
#[derive(Debug, Error)]
pub enum AgentError {
    /// Saving or loading failed.
    #[error("agent checkpoint {path}: {message}")]
    Checkpoint {
        /// File or folder.
        path: String,
        /// What went wrong.
        message: String,
    },
    /// The agent cannot act on this task (wrong action space, missing observation...).
    #[error("agent is incompatible with the task: {0}")]
    Incompatible(String),
    /// Any other failure.
    #[error("{0}")]
    Other(String),
    /// A failure of the agent's own code outside Rust (a Python exception, for example),
    /// carried whole so that the driver that called into it can hand it back as it was.
    #[error("{0}")]
    External(Box<dyn std::error::Error + Send + Sync>),
}

/// A batched agent over the K envs. Implement `name` and `act`; the rest has defaults.
///
/// The harness calls `act` once per lockstep with every env's observation, then `observe`
/// with every env's transition. At a phase end it asks `wants_reset`. Evaluation calls `act`
/// with [`ActMode::Eval`] and never calls `observe`.
pub trait Agent: Send {
    /// Stable name, used as the key in result files and the leaderboard.
    fn name(&self) -> String;

    /// One action per observation.
    fn act(&mut self, input: ActInput<'_>) -> Result<Vec<Action>, AgentError>;

    /// Learns from one lockstep of transitions (one per env, in env order).
    fn observe(&mut self, _transitions: &[Transition]) -> Result<(), AgentError> {
        Ok(())
    }

    /// Asked at a phase end of `env`: does the agent request a reset? (Counted like any other.)
    fn wants_reset(&mut self, _env: usize) -> bool {
        false
    }

    /// Whether the agent learns (then `run` trains by default).
    fn learns(&self) -> bool {
        false
    }

    /// Whether the agent reads privileged state (scripted oracles); results mark it.
    fn uses_privileged_state(&self) -> bool {
        false
    }

    /// The agent's parameters, recorded in `run.json`.
    fn params(&self) -> serde_json::Value {
        serde_json::Value::Null
    }

    /// Saves everything needed to continue bit-identically into the folder `dir`.
    fn save(&self, _dir: &Path) -> Result<(), AgentError> {
        Ok(())
    }

    /// Loads what `save` wrote.
    fn load(&mut self, _dir: &Path) -> Result<(), AgentError> {
        Ok(())
    }
}

/// A boxed agent is an agent (so wrappers and registries can hold `Box<dyn Agent>`).
impl<A: Agent + ?Sized> Agent for Box<A> {
    fn name(&self) -> String {
        (**self).name()
    }
    fn act(&mut self, input: ActInput<'_>) -> Result<Vec<Action>, AgentError> {
        (**self).act(input)
    }
    fn observe(&mut self, transitions: &[Transition]) -> Result<(), AgentError> {
        (**self).observe(transitions)
    }
    fn wants_reset(&mut self, env: usize) -> bool {
        (**self).wants_reset(env)
    }
    fn learns(&self) -> bool {
        (**self).learns()
    }
    fn uses_privileged_state(&self) -> bool {
        (**self).uses_privileged_state()
    }
    fn params(&self) -> serde_json::Value {
        (**self).params()
    }
    fn save(&self, dir: &Path) -> Result<(), AgentError> {
        (**self).save(dir)
    }
    fn load(&mut self, dir: &Path) -> Result<(), AgentError> {
        (**self).load(dir)
    }
}
