//! `oracle-reset`: the episodic protocol with the reset replaced by the task's scripted way
//! back (EARL's "oracle" reference row): an upper reference for reset-free learning.

use spp_benchmark::{GoalContext, GoalKind, PhaseDecision, PhaseSummary, ResetRegime, StreamRng};

/// After every phase the task's backward oracle drives the env back into its start-state
/// support (counted as env steps and in `counters.scripted`, not as a reset); a return that
/// fails the start-state test within two phases' steps spends a real reset. Task goals only.
#[derive(Clone, Debug, Default)]
pub struct OracleReset;

impl ResetRegime for OracleReset {
    fn name(&self) -> String {
        "oracle-reset".into()
    }

    fn returns_by_script(&self) -> bool {
        true
    }

    fn goal_kind(&mut self, _context: &GoalContext, _rng: &mut StreamRng) -> GoalKind {
        GoalKind::Task
    }

    fn on_phase_end(&mut self, _phase: &PhaseSummary) -> PhaseDecision {
        PhaseDecision::Reset
    }
}
