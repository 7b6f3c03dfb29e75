//! `fb-rl-gt`: forward/backward goals, periodic resets, and a ground-truth reset the step the
//! task's irreversibility test fires (the FB-RL+GT baseline of the paper).

use serde_json::json;
use spp_benchmark::{
    GoalContext, GoalKind, PhaseDecision, PhaseSummary, ResetRegime, StepVerdict, StepView,
    StreamRng,
};

use super::steps::format_steps;

/// Alternates forward (task) and backward (canonical start) phases; resets every `interval`
/// env steps at a phase end, and at once when the ground-truth test fires.
#[derive(Clone, Debug)]
pub struct FbRlGt {
    /// Env steps between periodic resets.
    pub interval: u64,
}

impl ResetRegime for FbRlGt {
    fn name(&self) -> String {
        format!("fb-rl-gt-{}", format_steps(self.interval))
    }

    fn goal_kind(&mut self, context: &GoalContext, _rng: &mut StreamRng) -> GoalKind {
        match context.previous_kind {
            GoalKind::Task => GoalKind::Backward,
            _ => GoalKind::Task,
        }
    }

    fn on_step(&mut self, step: &StepView<'_>) -> StepVerdict {
        if step.ground_truth_irreversible {
            StepVerdict::ResetNow
        } else {
            StepVerdict::Continue
        }
    }

    fn on_phase_end(&mut self, phase: &PhaseSummary) -> PhaseDecision {
        if phase.steps_since_reset >= self.interval {
            PhaseDecision::Reset
        } else {
            PhaseDecision::Continue
        }
    }

    fn params(&self) -> serde_json::Value {
        json!({ "interval": self.interval, "ground_truth_reset": "every step" })
    }
}
