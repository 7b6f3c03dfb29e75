//! The line world's scripted oracles: step toward the goal cell (forward) or toward the
//! canonical start cell (backward), read from privileged state.

use spp_benchmark::{ActInput, Action, Agent, AgentError};

use super::world::CANONICAL_START;

/// The action stepping from `pos` toward `goal` (0 left, 1 stay, 2 right).
fn toward(pos: f32, goal: f32) -> Action {
    Action::Discrete(if goal > pos {
        2
    } else if goal < pos {
        0
    } else {
        1
    })
}

/// `[position, goal]` of each env, or the error naming what was given.
fn cells(input: &ActInput<'_>, who: &str) -> Result<Vec<(f32, f32)>, AgentError> {
    if input.privileged.len() != input.observations.len() {
        return Err(AgentError::Incompatible(format!(
            "the line {who} needs privileged state (declare uses_privileged_state)"
        )));
    }
    input
        .privileged
        .iter()
        .map(|p| match p.as_slice() {
            [pos, goal] => Ok((*pos, *goal)),
            other => Err(AgentError::Incompatible(format!(
                "the line {who} needs privileged [position, goal], got {other:?}"
            ))),
        })
        .collect()
}

/// Moves toward the goal cell; uses privileged state (marked in results).
#[derive(Clone, Debug, Default)]
pub struct LineOracle;

impl Agent for LineOracle {
    fn name(&self) -> String {
        "oracle".into()
    }

    fn act(&mut self, input: ActInput<'_>) -> Result<Vec<Action>, AgentError> {
        Ok(cells(&input, "oracle")?.into_iter().map(|(pos, goal)| toward(pos, goal)).collect())
    }

    fn uses_privileged_state(&self) -> bool {
        true
    }
}

/// Walks back to the canonical start cell (inside every split's start cells); the start test
/// is [`Task::start_state_reached`](spp_benchmark::Task::start_state_reached).
#[derive(Clone, Debug, Default)]
pub struct LineBackwardOracle;

impl Agent for LineBackwardOracle {
    fn name(&self) -> String {
        "backward-oracle".into()
    }

    fn act(&mut self, input: ActInput<'_>) -> Result<Vec<Action>, AgentError> {
        let start = CANONICAL_START as f32;
        Ok(cells(&input, "backward oracle")?
            .into_iter()
            .map(|(pos, _)| toward(pos, start))
            .collect())
    }

    fn uses_privileged_state(&self) -> bool {
        true
    }
}
