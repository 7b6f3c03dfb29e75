//! `periodic-N`: random goals and a reset at the first phase end after N env steps since the
//! last reset.

use serde_json::json;
use spp_benchmark::{GoalContext, GoalKind, PhaseDecision, PhaseSummary, ResetRegime, StreamRng};

use super::goals::random_goal_kind;
use super::steps::format_steps;

/// Random goals; a reset at the first phase end once `interval` env steps passed since the last.
#[derive(Clone, Debug)]
pub struct Periodic {
    /// Env steps between resets.
    pub interval: u64,
}

impl ResetRegime for Periodic {
    fn name(&self) -> String {
        format!("periodic-{}", format_steps(self.interval))
    }

    fn goal_kind(&mut self, context: &GoalContext, rng: &mut StreamRng) -> GoalKind {
        random_goal_kind(context, rng)
    }

    fn on_phase_end(&mut self, phase: &PhaseSummary) -> PhaseDecision {
        if phase.steps_since_reset >= self.interval {
            PhaseDecision::Reset
        } else {
            PhaseDecision::Continue
        }
    }

    fn params(&self) -> serde_json::Value {
        json!({ "interval": self.interval, "task_goal_probability": super::goals::TASK_GOAL_PROBABILITY })
    }
}
