//! `std`: per-axis (population) standard deviation over the failed phase's states, averaged
//! over the axes; a group is low when below its threshold.

use serde_json::json;
use spp_benchmark::{KeyThreshold, MeasureState, RegimeError};

use super::{Evaluation, Groups, LowRule, NearIrreversibility};

/// The `std` measure.
pub struct StdDev {
    groups: Groups,
    phase: Vec<Vec<Vec<f32>>>,
    scratch: Vec<f32>,
}

impl StdDev {
    /// Low means strictly below the threshold (a dispersion measure).
    pub const LOW: LowRule = LowRule::StrictlyBelow;

    /// `std` over the task's groups.
    pub fn new(groups: &[KeyThreshold]) -> Result<Self, RegimeError> {
        let groups = Groups::new(groups, "std")?;
        Ok(Self { phase: vec![Vec::new(); groups.len()], groups, scratch: Vec::new() })
    }
}

/// Mean over axes of the per-axis population standard deviation of `points`.
pub fn mean_axis_std(points: &[Vec<f32>]) -> f64 {
    let Some(first) = points.first() else { return 0.0 };
    let n = points.len() as f64;
    let dims = first.len();
    if dims == 0 {
        return 0.0;
    }
    let mut total = 0.0;
    for d in 0..dims {
        let mean = points.iter().map(|p| f64::from(p[d])).sum::<f64>() / n;
        let var = points.iter().map(|p| (f64::from(p[d]) - mean).powi(2)).sum::<f64>() / n;
        total += var.sqrt();
    }
    total / dims as f64
}

impl NearIrreversibility for StdDev {
    fn name(&self) -> &'static str {
        "std"
    }

    fn feed(&mut self, state: &MeasureState) {
        for g in 0..self.groups.len() {
            self.groups.read(g, state, &mut self.scratch);
            self.phase[g].push(self.scratch.clone());
        }
    }

    fn evaluate(&mut self) -> Option<Evaluation> {
        if self.phase.iter().any(|p| p.len() < 2) {
            self.clear();
            return None;
        }
        let e = self.groups.evaluation(|g| mean_axis_std(&self.phase[g]), Self::LOW);
        self.clear();
        Some(e)
    }

    fn params(&self) -> serde_json::Value {
        json!({ "thresholds": self.groups.params() })
    }

    fn clear(&mut self) {
        self.phase.iter_mut().for_each(Vec::clear);
    }

    fn save_state(&self) -> serde_json::Value {
        json!({ "phase": self.phase })
    }

    fn load_state(&mut self, state: &serde_json::Value) -> Result<(), RegimeError> {
        self.phase = serde_json::from_value(state["phase"].clone())
            .map_err(|e| RegimeError::State(e.to_string()))?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_constant_trajectory_has_zero_std_and_a_known_one_its_value() {
        assert_eq!(mean_axis_std(&vec![vec![1.0, 2.0]; 10]), 0.0);
        // x alternates 0, 2 (std 1); y is constant: mean over axes 0.5.
        let pts: Vec<Vec<f32>> =
            (0..10).map(|i| vec![if i % 2 == 0 { 0.0 } else { 2.0 }, 5.0]).collect();
        assert!((mean_axis_std(&pts) - 0.5).abs() < 1e-12);
    }

    #[test]
    fn low_only_when_every_group_is_below_its_threshold() {
        let groups = [
            KeyThreshold { keys: vec!["hand".into()], threshold: 0.1 },
            KeyThreshold { keys: vec!["obj".into()], threshold: 0.02 },
        ];
        let mut m = StdDev::new(&groups).unwrap();
        let mut s = MeasureState::default();
        for i in 0..20 {
            s.set("hand", &[i as f32 * 0.1, 0.0, 0.0]);
            s.set("obj", &[0.5, 0.5, 0.0]);
            m.feed(&s);
        }
        let e = m.evaluate().unwrap();
        assert!(!e.low, "the hand moved: {e:?}");
        assert_eq!(e.values[1].value, 0.0);
        for _ in 0..20 {
            m.feed(&s);
        }
        assert!(m.evaluate().unwrap().low, "nothing moved");
    }
}
