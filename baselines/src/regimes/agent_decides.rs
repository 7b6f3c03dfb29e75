//! `agent`: random goals, and resets only when the agent asks for one (a submission's own
//! reset policy).

use spp_benchmark::{GoalContext, GoalKind, PhaseDecision, PhaseSummary, ResetRegime, StreamRng};

use super::goals::random_goal_kind;

/// Defers every reset decision to the agent's `wants_reset`; random goals.
#[derive(Clone, Debug, Default)]
pub struct AgentDecides;

impl ResetRegime for AgentDecides {
    fn name(&self) -> String {
        "agent".into()
    }

    fn goal_kind(&mut self, context: &GoalContext, rng: &mut StreamRng) -> GoalKind {
        random_goal_kind(context, rng)
    }

    fn on_phase_end(&mut self, _phase: &PhaseSummary) -> PhaseDecision {
        // The harness resets whenever the agent requested it; the regime adds nothing.
        PhaseDecision::Continue
    }
}
