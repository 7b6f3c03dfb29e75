//! The `Task` trait: a simulated world with a goal space, driven by the harness.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::goal::{Goal, GoalKind};
use crate::measure_state::MeasureState;
use crate::observation::{ObsMode, Observation, ObservationSpace};
use crate::rng::StreamRng;
use crate::space::{Action, ActionError, Space};
pub use crate::task_id::TaskId;

/// Whether a task instance trains or is evaluated (ObjectNav's soft vs hard End, for example).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum TaskMode {
    /// Reset-minimizing training under a regime.
    Train,
    /// Episodic evaluation on a split.
    Eval,
}

/// One named measure-state vector a task exposes, with its dimension.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MeasureKey {
    /// Key name (`hand`, `obj`, `tcp`, `peg`, `agent`).
    pub name: String,
    /// Vector length.
    pub dim: usize,
}

/// Protocol defaults of a task (DESIGN "Official protocol per task").
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TaskDefaults {
    /// Number of training envs K (part of the protocol: each env's initial reset counts).
    pub num_envs: usize,
    /// Reset interval in env steps of the `periodic` regime.
    pub periodic_reset_steps: u64,
    /// Reset interval in env steps of the `fb-rl-gt` regime.
    pub fb_reset_steps: u64,
    /// Training env steps of the CPU-sized `lite` protocol, the default for learning agents.
    pub lite_train_steps: u64,
    /// Checkpoint interval of the `lite` protocol.
    pub lite_eval_every: u64,
    /// Steps of an evaluation episode.
    pub eval_episode_len: u32,
    /// The paper's training hyper-parameters for the task, where reference learners start.
    #[serde(default)]
    pub learner: LearnerDefaults,
}

/// The paper's per-task training hyper-parameters (Appendix "Training Hyperparameters"): the
/// task owns them, so a reference learner (PPO) never names a concrete task; a learner's own
/// settings override them. The default is SPP's, which the paper's other settings build on.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LearnerDefaults {
    /// Learning rate at the start of training.
    pub lr: f64,
    /// Learning rate at the end (linear decay over the run).
    pub lr_end: f64,
    /// Steps per env per rollout.
    pub rollout: usize,
    /// Epochs per update.
    pub epochs: usize,
    /// Minibatches per epoch.
    pub minibatches: usize,
    /// Surrogate clip range.
    pub clip: f32,
    /// Width of a recurrent state (0: feed-forward).
    pub recurrent: usize,
}

impl Default for LearnerDefaults {
    fn default() -> Self {
        Self {
            lr: 3e-4,
            lr_end: 2e-4,
            rollout: 200,
            epochs: 10,
            minibatches: 4,
            clip: 0.1,
            recurrent: 0,
        }
    }
}

/// Everything fixed about a task instance: its ID, spaces, phase budget and defaults.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TaskSpec {
    /// Versioned ID.
    pub id: TaskId,
    /// Observation mode of this instance.
    pub obs_mode: ObsMode,
    /// The action space.
    pub action_space: Space,
    /// Names of the actions of a discrete space, for tables and plots (may be empty).
    pub action_names: Vec<String>,
    /// The observation space of this instance's mode.
    pub observation_space: ObservationSpace,
    /// Maximum steps of a training phase (300 for the paper's tasks).
    pub phase_len: u32,
    /// Keys of [`Task::measure_state`].
    pub measure_keys: Vec<MeasureKey>,
    /// Thresholds and key groups of the near-irreversibility measures.
    pub measures: crate::measure_config::MeasureThresholds,
    /// Protocol defaults.
    pub defaults: TaskDefaults,
}

/// A physically invalid simulation state, counted in the results (never a silent number).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, Error)]
#[error("simulation fault ({kind}): {detail}")]
pub struct SimFault {
    /// Short stable kind (`non-finite`, `escaped`, ...).
    pub kind: String,
    /// What happened, for the log.
    pub detail: String,
}

/// What one step did.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct StepOutcome {
    /// Reward of the step.
    pub reward: f32,
    /// The current goal is achieved (checked every step).
    pub success: bool,
    /// The phase ends by the task's own rule: success, or a hard End (Gymnasium's `terminated`).
    pub terminated: bool,
    /// The action was blocked or had no effect (a joint limit, a PickUp with nothing in reach).
    pub failed_action: bool,
    /// The world became physically invalid; the harness ends the phase and resets.
    pub fault: Option<SimFault>,
    /// Number of in-place repairs (same pose, zero velocity) made during the step: not resets.
    pub repairs: u32,
}

/// The complete state of a task instance, as opaque bytes the task can restore.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct TaskSnapshot(pub Vec<u8>);

/// Errors a task reports.
#[derive(Debug, Error)]
pub enum TaskError {
    /// An action outside the action space.
    #[error("invalid action: {0}")]
    InvalidAction(ActionError),
    /// A goal the task cannot take.
    #[error("invalid goal {goal:?}: {reason}")]
    InvalidGoal {
        /// The goal given.
        goal: Goal,
        /// Why it was refused.
        reason: String,
    },
    /// A snapshot that is corrupt or from another task.
    #[error("cannot restore snapshot: {0}")]
    Snapshot(String),
    /// A bad task option or configuration.
    #[error("invalid task configuration: {0}")]
    Config(String),
    /// A task-specific failure (renderer, asset...).
    #[error("{0}")]
    Other(String),
}

/// A simulated world with a goal space, driven step by step by the harness.
///
/// Lifecycle: `reset(seed)` (an intervention the harness counts), then `sample_goal` +
/// `set_goal`, then `step` until the phase ends; the next phase either continues from the
/// current state with a new goal or starts with another `reset`.
pub trait Task: Send {
    /// The task's fixed description.
    fn spec(&self) -> &TaskSpec;

    /// Moves the world to a new start state drawn from the task's split with `seed`.
    fn reset(&mut self, seed: u64) -> Result<(), TaskError>;

    /// Told once, after the instance is built for training, whether its regime resets after
    /// every phase (`episodic`); a task whose episodic training rules differ switches here
    /// (RM-ObjectNav's hard End). The default ignores it.
    fn use_episodic_rules(&mut self, _episodic: bool) {}

    /// Draws a goal of `kind` for the current state.
    fn sample_goal(&mut self, kind: GoalKind, rng: &mut StreamRng) -> Goal;

    /// Makes `goal` the current goal.
    fn set_goal(&mut self, goal: &Goal) -> Result<(), TaskError>;

    /// The current goal.
    fn goal(&self) -> &Goal;

    /// Whether the forward task goal already holds (then `ours` never picks it as the next goal).
    fn task_goal_satisfied(&self) -> bool {
        false
    }

    /// Writes the current observation into `out`, reusing its buffers.
    fn observe(&mut self, out: &mut Observation) -> Result<(), TaskError>;

    /// Applies one action (already validated against the action space by the harness).
    fn step(&mut self, action: &Action) -> Result<StepOutcome, TaskError>;

    /// Writes the named measure-state vectors (`hand`, `obj`, ...) into `out`.
    fn measure_state(&self, out: &mut MeasureState);

    /// The task's ground-truth irreversibility test (object off the table, peg off the table).
    fn ground_truth_irreversible(&self) -> bool;

    /// Privileged state (object poses) for scripted oracles, available in either mode.
    fn privileged_state(&self) -> Vec<f32>;

    /// The task's own "back at the start" test: whether the current state lies in the
    /// support of its split's start-state distribution (a state a reset could have drawn, to
    /// the tolerances the task documents). It decides a backward oracle's success and ends an
    /// `oracle-reset` return. `None`: the task defines no such test (and has no backward
    /// oracle).
    fn start_state_reached(&self) -> Option<bool> {
        None
    }

    /// Task metrics of the episode that just ended (for example `spl`), for evaluation.
    fn episode_metrics(&self) -> BTreeMap<String, f64> {
        BTreeMap::new()
    }

    /// Captures the complete state, so that `restore` followed by stepping is bit-identical.
    fn snapshot(&self) -> Result<TaskSnapshot, TaskError>;

    /// Restores a state captured by `snapshot`.
    fn restore(&mut self, snapshot: &TaskSnapshot) -> Result<(), TaskError>;

    /// Appends the scene's solid primitives (robot links, objects, furniture, a goal marker)
    /// in the world frame, for recordings; tasks without a 3-D scene add nothing.
    fn scene_primitives(&self, _out: &mut Vec<crate::scene::ScenePrimitive>) {}

    /// Provenance of the simulator stack (physics engine version, render adapter and driver).
    fn provenance(&self) -> BTreeMap<String, String> {
        BTreeMap::new()
    }
}

impl From<ActionError> for TaskError {
    /// An action outside the space (in the message, not behind `source()`).
    fn from(e: ActionError) -> Self {
        TaskError::InvalidAction(e)
    }
}
