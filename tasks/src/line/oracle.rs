//! The line world's scripted oracle: step toward the goal cell, read from privileged state.

use spp_benchmark::{ActInput, Action, Agent, AgentError};

/// Moves toward the goal cell; uses privileged state (marked in results).
#[derive(Clone, Debug, Default)]
pub struct LineOracle;

impl Agent for LineOracle {
    fn name(&self) -> String {
        "oracle".into()
    }

    fn act(&mut self, input: ActInput<'_>) -> Result<Vec<Action>, AgentError> {
        if input.privileged.len() != input.observations.len() {
            return Err(AgentError::Incompatible(
                "the line oracle needs privileged state (declare uses_privileged_state)".into(),
            ));
        }
        input
            .privileged
            .iter()
            .map(|p| match p.as_slice() {
                [pos, goal] => Ok(Action::Discrete(if goal > pos {
                    2
                } else if goal < pos {
                    0
                } else {
                    1
                })),
                other => Err(AgentError::Incompatible(format!(
                    "the line oracle needs privileged [position, goal], got {other:?}"
                ))),
            })
            .collect()
    }

    fn uses_privileged_state(&self) -> bool {
        true
    }
}
