//! The RM-ObjectNav oracle: follows the shortest-path expert the task computes from its
//! navigation grid (the last privileged value: A* to a viewpoint facing an instance of the
//! goal category, tilt toward it, End).

use spp_benchmark::{ActInput, Action, Agent, AgentError};

use super::spec::PRIVILEGED_OBS_LEN;

/// Length of [`spp_benchmark::Task::privileged_state`]: the state-mode privileged vector and
/// the expert's next action index.
pub const PRIVILEGED_LEN: usize = PRIVILEGED_OBS_LEN + 1;

/// The shortest-path oracle.
#[derive(Default)]
pub struct ObjectNavOracle;

impl Agent for ObjectNavOracle {
    fn name(&self) -> String {
        "oracle".into()
    }

    fn act(&mut self, input: ActInput<'_>) -> Result<Vec<Action>, AgentError> {
        if input.privileged.len() != input.observations.len() {
            return Err(AgentError::Incompatible(
                "the ObjectNav oracle needs privileged state (declare uses_privileged_state)"
                    .into(),
            ));
        }
        input
            .privileged
            .iter()
            .map(|v| match v.get(PRIVILEGED_OBS_LEN) {
                Some(&a) if v.len() == PRIVILEGED_LEN && (0.0..6.0).contains(&a) => Ok(Action::Discrete(a as u32)),
                _ => Err(AgentError::Incompatible(format!(
                    "the ObjectNav oracle needs {PRIVILEGED_LEN} privileged values ending in the expert's action, got {v:?}"
                ))),
            })
            .collect()
    }

    fn uses_privileged_state(&self) -> bool {
        true
    }
}
