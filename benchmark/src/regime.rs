//! The `ResetRegime` trait: the baseline that decides goals and resets.

use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::goal::GoalKind;
use crate::measure_state::MeasureState;
use crate::rng::StreamRng;

/// What a regime knows when it picks the next goal kind (never right after a reset: the first
/// goal after any reset is the task goal, DESIGN "Goals after a reset").
#[derive(Clone, Debug)]
pub struct GoalContext {
    /// Kind of the phase that just ended.
    pub previous_kind: GoalKind,
    /// Whether the forward task goal already holds in the current state.
    pub task_goal_satisfied: bool,
    /// Phases since the last reset (the phase about to start excluded).
    pub phases_since_reset: u64,
}

/// What a regime sees after every step.
#[derive(Clone, Debug)]
pub struct StepView<'a> {
    /// The task's measure states after the step.
    pub measure: &'a MeasureState,
    /// The task's ground-truth irreversibility test after the step.
    pub ground_truth_irreversible: bool,
    /// The goal was achieved at this step.
    pub success: bool,
    /// Env steps since the last reset, this step included.
    pub steps_since_reset: u64,
}

/// A regime's answer to a step.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StepVerdict {
    /// Carry on.
    Continue,
    /// End the phase at once and reset (the GT reset of FB-RL+GT).
    ResetNow,
}

/// A summary of a phase that just ended.
#[derive(Clone, Debug)]
pub struct PhaseSummary {
    /// Goal kind of the phase.
    pub goal_kind: GoalKind,
    /// The goal was achieved.
    pub success: bool,
    /// Steps in the phase.
    pub length: u32,
    /// Env steps since the last reset.
    pub steps_since_reset: u64,
    /// The task's ground-truth test at the phase end.
    pub ground_truth_irreversible: bool,
    /// The agent asked for a reset at this phase end.
    pub agent_requested_reset: bool,
}

/// A regime's answer at a phase end.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PhaseDecision {
    /// Keep the current state; the next phase gets a new goal.
    Continue,
    /// Spend a reset.
    Reset,
}

/// Errors of regime construction and state restore.
#[derive(Debug, Error)]
pub enum RegimeError {
    /// A bad regime name or parameter.
    #[error("{0}")]
    Config(String),
    /// A saved state that cannot be restored.
    #[error("cannot restore regime state: {0}")]
    State(String),
}

/// One named measure value recorded at a phase end (for traces and plots).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MeasureValue {
    /// Measure and key, for example `std/hand`.
    pub name: String,
    /// Its value.
    pub value: f64,
}

/// A reset regime: chooses each phase's goal kind, watches every step and answers continue or
/// reset at each phase end. One instance per env.
pub trait ResetRegime: Send {
    /// Stable name (`episodic`, `periodic-10k`), the key in result files.
    fn name(&self) -> String;

    /// Whether the regime resets after every phase (the `episodic` baseline); the task is told
    /// (see [`crate::Task::use_episodic_rules`]).
    fn resets_every_phase(&self) -> bool {
        false
    }

    /// Whether, at a phase end where this regime resets, the task's backward oracle drives
    /// the env back into its start-state support instead (the `oracle-reset` regime): the
    /// return's steps count as env steps and in `counters.scripted`, not as a reset; a return
    /// that fails spends a real reset.
    fn returns_by_script(&self) -> bool {
        false
    }

    /// The goal kind of the next phase when no reset happened.
    fn goal_kind(&mut self, context: &GoalContext, rng: &mut StreamRng) -> GoalKind;

    /// Decides at a phase end.
    fn on_phase_end(&mut self, phase: &PhaseSummary) -> PhaseDecision;

    /// Sees every step; may end the phase at once with a reset.
    fn on_step(&mut self, _step: &StepView<'_>) -> StepVerdict {
        StepVerdict::Continue
    }

    /// Told after every reset (whatever caused it), so a measure can clear its history.
    fn on_reset(&mut self) {}

    /// Measure values computed at the last phase end, recorded in `train.jsonl`.
    fn last_values(&self) -> Vec<MeasureValue> {
        Vec::new()
    }

    /// The regime's parameters, recorded in `run.json`.
    fn params(&self) -> serde_json::Value {
        serde_json::Value::Null
    }

    /// The regime's mutable state, for checkpoints.
    fn save_state(&self) -> serde_json::Value {
        serde_json::Value::Null
    }

    /// Restores what `save_state` returned.
    fn load_state(&mut self, _state: &serde_json::Value) -> Result<(), RegimeError> {
        Ok(())
    }
}
