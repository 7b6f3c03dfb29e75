//! Reading key groups (one key, or several merged) out of each step's measure states.

use spp_benchmark::{KeyThreshold, MeasureState, RegimeError};

use super::{Evaluation, GroupValue};

/// When a measure's value counts as low against its threshold: the one statement of the rule,
/// read by the measures and by `spp-bench calibrate`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LowRule {
    /// Strictly below the threshold (the dispersion measures: std, ent).
    StrictlyBelow,
    /// At most the threshold (the distance measures: l2, dtw).
    AtMost,
}

impl LowRule {
    /// Whether `value` is low against `threshold`.
    pub fn is_low(self, value: f64, threshold: f64) -> bool {
        match self {
            Self::StrictlyBelow => value < threshold,
            Self::AtMost => value <= threshold,
        }
    }
}

/// The key groups a measure reads, with their thresholds.
#[derive(Clone, Debug, PartialEq)]
pub struct Groups {
    /// Keys of each group, concatenated in order.
    pub keys: Vec<Vec<String>>,
    /// Threshold of each group.
    pub thresholds: Vec<f64>,
}

impl Groups {
    /// Groups from a task's settings; at least one group, each with at least one key.
    pub fn new(groups: &[KeyThreshold], measure: &str) -> Result<Self, RegimeError> {
        if groups.is_empty() || groups.iter().any(|g| g.keys.is_empty()) {
            return Err(RegimeError::Config(format!(
                "the task gives no key groups for measure `{measure}`; it cannot be used here"
            )));
        }
        Ok(Self {
            keys: groups.iter().map(|g| g.keys.clone()).collect(),
            thresholds: groups.iter().map(|g| g.threshold).collect(),
        })
    }

    /// Number of groups.
    pub fn len(&self) -> usize {
        self.keys.len()
    }

    /// Whether there are no groups.
    pub fn is_empty(&self) -> bool {
        self.keys.is_empty()
    }

    /// A group's display name (`hand`, `tcp+peg`).
    pub fn name(&self, group: usize) -> String {
        self.keys[group].join("+")
    }

    /// Group `group`'s vector from `state` (missing keys contribute nothing).
    pub fn read(&self, group: usize, state: &MeasureState, out: &mut Vec<f32>) {
        out.clear();
        for k in &self.keys[group] {
            if let Some(v) = state.get(k) {
                out.extend_from_slice(v);
            }
        }
    }

    /// Each group's value from `value(group)`, and whether all are low by `rule`.
    pub fn evaluation(&self, value: impl Fn(usize) -> f64, rule: LowRule) -> Evaluation {
        let values: Vec<GroupValue> = (0..self.len())
            .map(|g| GroupValue {
                group: self.name(g),
                value: value(g),
                threshold: self.thresholds[g],
            })
            .collect();
        let low = values.iter().all(|v| rule.is_low(v.value, v.threshold));
        Evaluation { values, low }
    }

    /// Group names and thresholds, for records.
    pub fn params(&self) -> serde_json::Value {
        (0..self.len())
            .map(|g| (self.name(g), serde_json::json!(self.thresholds[g])))
            .collect::<serde_json::Map<_, _>>()
            .into()
    }
}
