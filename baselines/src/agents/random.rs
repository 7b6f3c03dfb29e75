//! `random`: uniform actions from the action space, drawn from the harness's seeded streams.

use spp_benchmark::{ActInput, Action, Agent, AgentError, Space};

/// Acts uniformly at random; learns nothing. `--greedy` makes no difference (no action is more
/// likely than another).
#[derive(Clone, Debug)]
pub struct RandomAgent {
    space: Space,
}

impl RandomAgent {
    /// A random agent for `space`.
    pub fn new(space: Space) -> Self {
        Self { space }
    }
}

impl Agent for RandomAgent {
    fn name(&self) -> String {
        "random".into()
    }

    fn act(&mut self, input: ActInput<'_>) -> Result<Vec<Action>, AgentError> {
        Ok(input.rngs.iter_mut().map(|rng| self.space.sample(rng)).collect())
    }
}
