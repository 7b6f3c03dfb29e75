//! `episodic`: a reset after every phase, task goals only.

use spp_benchmark::{GoalContext, GoalKind, PhaseDecision, PhaseSummary, ResetRegime, StreamRng};

/// Resets after every phase; every phase has the task goal.
#[derive(Clone, Debug, Default)]
pub struct Episodic;

impl ResetRegime for Episodic {
    fn name(&self) -> String {
        "episodic".into()
    }

    fn resets_every_phase(&self) -> bool {
        true
    }

    fn goal_kind(&mut self, _context: &GoalContext, _rng: &mut StreamRng) -> GoalKind {
        GoalKind::Task
    }

    fn on_phase_end(&mut self, _phase: &PhaseSummary) -> PhaseDecision {
        PhaseDecision::Reset
    }
}
