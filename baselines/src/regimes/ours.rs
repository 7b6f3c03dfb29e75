//! `ours-{measure}`: random goals, no periodic resets; a reset only when the measure finds the
//! agent stuck in a near-irreversible state (DESIGN "ours" and "Measures see every step").
//!
//! The measure sees every step's measure states and decides only at the end of a failed phase;
//! a success clears its history and the count of low phases. A reset comes when the count of low
//! checks reaches `n_tol` (2 for std/ent, 1 for the distance measures), then the count
//! restarts. How low phases are counted is the task's default (`since-success` on SPP and
//! Sawyer-Peg, `consecutive` on RM-ObjectNav, as the reference's samplers); `consecutive`
//! restarts the count at every failed phase that is not low.

use serde_json::json;
use spp_benchmark::{
    GoalContext, GoalKind, MeasureValue, PhaseDecision, PhaseSummary, RegimeError, ResetRegime,
    StepVerdict, StepView, StreamRng,
};

use super::goals::random_goal_kind;
use crate::measures::NearIrreversibility;

pub use spp_benchmark::NTolMode;

/// The measure-triggered regime.
pub struct Ours {
    measure: Box<dyn NearIrreversibility>,
    n_tol: u32,
    mode: NTolMode,
    low_phases: u32,
    last: Vec<MeasureValue>,
}

impl Ours {
    /// `ours` with `measure`, resetting after `n_tol` low phases counted by `mode`.
    pub fn new(measure: Box<dyn NearIrreversibility>, n_tol: u32, mode: NTolMode) -> Self {
        Self { measure, n_tol: n_tol.max(1), mode, low_phases: 0, last: Vec::new() }
    }
}

impl ResetRegime for Ours {
    fn name(&self) -> String {
        format!("ours-{}", self.measure.name())
    }

    fn goal_kind(&mut self, context: &GoalContext, rng: &mut StreamRng) -> GoalKind {
        random_goal_kind(context, rng)
    }

    fn on_step(&mut self, step: &StepView<'_>) -> StepVerdict {
        self.measure.feed(step.measure);
        StepVerdict::Continue
    }

    fn on_phase_end(&mut self, phase: &PhaseSummary) -> PhaseDecision {
        let name = self.measure.name();
        if phase.success {
            self.measure.clear();
            self.low_phases = 0;
            self.last = vec![MeasureValue { name: format!("{name}/low_phases"), value: 0.0 }];
            return PhaseDecision::Continue;
        }
        let Some(eval) = self.measure.evaluate() else {
            self.last = vec![MeasureValue {
                name: format!("{name}/low_phases"),
                value: f64::from(self.low_phases),
            }];
            return PhaseDecision::Continue;
        };
        if eval.low {
            self.low_phases += 1;
        } else if self.mode == NTolMode::Consecutive {
            self.low_phases = 0;
        }
        let fire = self.low_phases >= self.n_tol;
        self.last = eval
            .values
            .iter()
            .map(|v| MeasureValue { name: format!("{name}/{}", v.group), value: v.value })
            .chain(std::iter::once(MeasureValue {
                name: format!("{name}/low_phases"),
                value: f64::from(self.low_phases),
            }))
            .collect();
        if fire {
            self.low_phases = 0;
            PhaseDecision::Reset
        } else {
            PhaseDecision::Continue
        }
    }

    fn on_reset(&mut self) {
        // A new start state: the history before it says nothing about the agent now.
        self.measure.clear();
        self.low_phases = 0;
    }

    fn last_values(&self) -> Vec<MeasureValue> {
        self.last.clone()
    }

    fn params(&self) -> serde_json::Value {
        let mode = self.mode.as_str();
        json!({ "measure": self.measure.name(), "n_tol": self.n_tol, "n_tol_mode": mode, "task_goal_probability": super::goals::TASK_GOAL_PROBABILITY, "measure_params": self.measure.params() })
    }

    fn save_state(&self) -> serde_json::Value {
        json!({ "measure": self.measure.save_state(), "low_phases": self.low_phases })
    }

    fn load_state(&mut self, state: &serde_json::Value) -> Result<(), RegimeError> {
        self.measure.load_state(&state["measure"])?;
        self.low_phases = state["low_phases"]
            .as_u64()
            .ok_or_else(|| RegimeError::State("low_phases missing".into()))?
            as u32;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::measures::Evaluation;
    use spp_benchmark::MeasureState;

    /// A measure whose checks return a scripted sequence of low / not low.
    struct Scripted(Vec<bool>, usize, usize);

    impl NearIrreversibility for Scripted {
        fn name(&self) -> &'static str {
            "scripted"
        }
        fn feed(&mut self, _: &MeasureState) {}
        fn evaluate(&mut self) -> Option<Evaluation> {
            let low = self.0[self.1];
            self.1 += 1;
            Some(Evaluation { values: vec![], low })
        }
        fn clear(&mut self) {
            self.2 += 1;
        }
        fn save_state(&self) -> serde_json::Value {
            serde_json::Value::Null
        }
        fn load_state(&mut self, _: &serde_json::Value) -> Result<(), RegimeError> {
            Ok(())
        }
    }

    fn failed() -> PhaseSummary {
        PhaseSummary {
            goal_kind: GoalKind::Random,
            success: false,
            length: 300,
            steps_since_reset: 300,
            ground_truth_irreversible: false,
            agent_requested_reset: false,
        }
    }

    fn decisions(mode: NTolMode, lows: &[bool]) -> Vec<bool> {
        let mut r = Ours::new(Box::new(Scripted(lows.to_vec(), 0, 0)), 2, mode);
        lows.iter().map(|_| r.on_phase_end(&failed()) == PhaseDecision::Reset).collect()
    }

    #[test]
    fn since_success_counts_low_phases_that_are_not_consecutive() {
        let lows = [true, false, true, true, true, false, false, true];
        assert_eq!(
            decisions(NTolMode::SinceSuccess, &lows),
            [false, false, true, false, true, false, false, false]
        );
    }

    #[test]
    fn consecutive_restarts_the_count_at_a_phase_that_is_not_low() {
        let lows = [true, false, true, true, true, false, true, false];
        assert_eq!(
            decisions(NTolMode::Consecutive, &lows),
            [false, false, false, true, false, false, false, false]
        );
    }

    #[test]
    fn a_success_clears_the_count_and_the_history() {
        let mut r =
            Ours::new(Box::new(Scripted(vec![true, true], 0, 0)), 2, NTolMode::SinceSuccess);
        assert_eq!(r.on_phase_end(&failed()), PhaseDecision::Continue);
        let won = PhaseSummary { success: true, ..failed() };
        assert_eq!(r.on_phase_end(&won), PhaseDecision::Continue);
        assert_eq!(r.low_phases, 0);
        assert_eq!(r.on_phase_end(&failed()), PhaseDecision::Continue, "the count restarted");
    }
}
