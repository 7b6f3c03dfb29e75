//! Goals: what a phase asks of the agent, and which kind of goal it is.

use std::fmt;

use serde::{Deserialize, Serialize};

/// The three kinds of goal of the reset-minimizing protocol (DESIGN "The contract").
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum GoalKind {
    /// The forward task goal (put the object into the container, insert the peg, ...).
    Task,
    /// A goal drawn from the task's random-goal space.
    Random,
    /// The backward goal of FB-RL: the canonical start state.
    Backward,
}

impl GoalKind {
    /// All kinds, in a fixed order (used for per-kind counters).
    pub const ALL: [GoalKind; 3] = [GoalKind::Task, GoalKind::Random, GoalKind::Backward];

    /// Stable lower-case name used in records.
    pub fn as_str(self) -> &'static str {
        match self {
            GoalKind::Task => "task",
            GoalKind::Random => "random",
            GoalKind::Backward => "backward",
        }
    }

    /// Position in [`GoalKind::ALL`].
    pub fn index(self) -> usize {
        match self {
            GoalKind::Task => 0,
            GoalKind::Random => 1,
            GoalKind::Backward => 2,
        }
    }
}

impl fmt::Display for GoalKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// A concrete goal: its kind, a task-defined target vector and a human-readable label.
///
/// Each task documents what `target` holds (a cell index, a 3-d point, an object index...).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Goal {
    /// Which kind of goal this is.
    pub kind: GoalKind,
    /// Task-defined target coordinates.
    pub target: Vec<f32>,
    /// Human-readable description (also the prompt where the task uses one).
    pub label: String,
}

impl Goal {
    /// Refuses a point goal (random or backward) whose target is not a finite 3-d point;
    /// `what` names the point in the error (`peg-head position`). Task goals pass.
    pub fn check_point_target(&self, what: &str) -> Result<(), crate::TaskError> {
        let point = self.kind != GoalKind::Task;
        if point && (self.target.len() != 3 || self.target.iter().any(|v| !v.is_finite())) {
            return Err(crate::TaskError::InvalidGoal {
                goal: self.clone(),
                reason: format!("a point goal's target is a finite 3-d {what} (x, y, z)"),
            });
        }
        Ok(())
    }
}
