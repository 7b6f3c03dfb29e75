//! `probe-N`: periodic-N resets with random goals, and every measure evaluated and logged at
//! every failed phase end without deciding anything: the data `spp-bench calibrate` reads to
//! choose thresholds for a task.

use spp_benchmark::{
    GoalContext, GoalKind, MeasureValue, PhaseDecision, PhaseSummary, RegimeError, ResetRegime,
    StepVerdict, StepView, StreamRng,
};

use super::goals::random_goal_kind;
use super::steps::format_steps;
use crate::measures::NearIrreversibility;

/// Logs every measure; resets every `interval` env steps at a phase end.
pub struct Probe {
    measures: Vec<Box<dyn NearIrreversibility>>,
    interval: u64,
    last: Vec<MeasureValue>,
}

impl Probe {
    /// A probe over `measures`.
    pub fn new(measures: Vec<Box<dyn NearIrreversibility>>, interval: u64) -> Self {
        Self { measures, interval, last: Vec::new() }
    }
}

impl ResetRegime for Probe {
    fn name(&self) -> String {
        format!("probe-{}", format_steps(self.interval))
    }

    fn goal_kind(&mut self, context: &GoalContext, rng: &mut StreamRng) -> GoalKind {
        random_goal_kind(context, rng)
    }

    fn on_step(&mut self, step: &StepView<'_>) -> StepVerdict {
        for m in &mut self.measures {
            m.feed(step.measure);
        }
        StepVerdict::Continue
    }

    fn on_phase_end(&mut self, phase: &PhaseSummary) -> PhaseDecision {
        self.last.clear();
        for m in &mut self.measures {
            if phase.success {
                m.clear();
            } else if let Some(e) = m.evaluate() {
                let name = m.name();
                self.last.extend(
                    e.values.iter().map(|v| MeasureValue {
                        name: format!("{name}/{}", v.group),
                        value: v.value,
                    }),
                );
            }
        }
        if phase.steps_since_reset >= self.interval {
            PhaseDecision::Reset
        } else {
            PhaseDecision::Continue
        }
    }

    fn on_reset(&mut self) {
        self.measures.iter_mut().for_each(|m| m.clear());
    }

    fn last_values(&self) -> Vec<MeasureValue> {
        self.last.clone()
    }

    fn params(&self) -> serde_json::Value {
        serde_json::json!({ "interval": self.interval, "measures": self.measures.iter().map(|m| m.name()).collect::<Vec<_>>() })
    }

    fn save_state(&self) -> serde_json::Value {
        serde_json::Value::Array(self.measures.iter().map(|m| m.save_state()).collect())
    }

    fn load_state(&mut self, state: &serde_json::Value) -> Result<(), RegimeError> {
        let states = state
            .as_array()
            .ok_or_else(|| RegimeError::State("probe state must be a list".into()))?;
        for (m, s) in self.measures.iter_mut().zip(states) {
            m.load_state(s)?;
        }
        Ok(())
    }
}
