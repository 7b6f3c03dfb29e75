//! The vector features of an observation (proprio, goal vector, the task's state vector where
//! the mode gives it, the goal kind one-hot) and their running normalisation.

use serde::{Deserialize, Serialize};
use spp_benchmark::{GoalKind, Observation, ObservationSpace};

/// Feature length of observations of `space`.
pub fn feature_len(space: &ObservationSpace) -> usize {
    space.proprio.dim()
        + space.goal.dim()
        + space.state.as_ref().map_or(0, |p| p.dim())
        + GoalKind::ALL.len()
}

/// (offset, length) of the goal vector within the features of observations of `space`.
pub fn goal_span(space: &ObservationSpace) -> (usize, usize) {
    (space.proprio.dim(), space.goal.dim())
}

/// Appends the features of `obs` to `out`.
pub fn push_features(obs: &Observation, out: &mut Vec<f32>) {
    out.extend_from_slice(&obs.proprio);
    out.extend_from_slice(&obs.goal);
    if let Some(p) = &obs.state {
        out.extend_from_slice(p);
    }
    for k in GoalKind::ALL {
        out.push(if obs.goal_kind == Some(k) { 1.0 } else { 0.0 });
    }
}

/// The smallest spread a feature is divided by. A feature that is constant in training (the
/// goal of episodic Sawyer-Peg, a fixed container) has a variance near 0: divided by
/// `sqrt(var + 1e-8)` alone, a 1 cm shift at evaluation saturated it at the clip (+/- 10).
/// With this floor the same shift moves it by 0.2. (The reference does not normalise inputs;
/// it feeds them to a linear layer and a LayerNorm.)
pub const MIN_SPREAD: f64 = 0.05;

/// Running mean and variance per feature (Welford, merged per batch), applied as
/// `(x - mean) / max(sqrt(var + 1e-8), min_spread)` clipped to +/- 10 (`min_spread` is
/// [`MIN_SPREAD`] unless the PPO setting `input_min_spread` says otherwise); frozen in evaluation.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunningNorm {
    mean: Vec<f64>,
    var: Vec<f64>,
    count: f64,
}

impl RunningNorm {
    /// Identity statistics for `dim` features.
    pub fn new(dim: usize) -> Self {
        Self { mean: vec![0.0; dim], var: vec![1.0; dim], count: 1e-4 }
    }

    /// Whether these statistics fit `dim` features: one finite mean and non-negative variance
    /// per feature and a positive count (a checkpoint's normaliser is checked before use).
    pub fn check(&self, dim: usize) -> Result<(), String> {
        if self.mean.len() != dim || self.var.len() != dim {
            return Err(format!(
                "the normaliser has {} means and {} variances, the network reads {dim} features",
                self.mean.len(),
                self.var.len()
            ));
        }
        let ok = self.mean.iter().all(|m| m.is_finite())
            && self.var.iter().all(|v| v.is_finite() && *v >= 0.0)
            && self.count.is_finite()
            && self.count > 0.0;
        if ok {
            Ok(())
        } else {
            Err("the normaliser holds a non-finite mean, a negative variance or a bad count".into())
        }
    }

    /// Merges a batch of rows of `dim` features.
    pub fn update(&mut self, rows: &[f32]) {
        let dim = self.mean.len();
        let n = (rows.len() / dim) as f64;
        if n == 0.0 {
            return;
        }
        for d in 0..dim {
            let col = rows.iter().skip(d).step_by(dim).map(|v| f64::from(*v));
            let m = col.clone().sum::<f64>() / n;
            let v = col.map(|x| (x - m).powi(2)).sum::<f64>() / n;
            let total = self.count + n;
            let delta = m - self.mean[d];
            self.mean[d] += delta * n / total;
            self.var[d] =
                (self.var[d] * self.count + v * n + delta * delta * self.count * n / total) / total;
        }
        self.count += n;
    }

    /// Normalises rows in place, dividing by at least `min_spread`.
    pub fn apply(&self, rows: &mut [f32], min_spread: f64) {
        let dim = self.mean.len();
        for (i, x) in rows.iter_mut().enumerate() {
            let d = i % dim;
            let spread = (self.var[d] + 1e-8).sqrt().max(min_spread);
            let z = (f64::from(*x) - self.mean[d]) / spread;
            *x = z.clamp(-10.0, 10.0) as f32;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_feature_constant_in_training_moves_by_less_than_one_for_a_centimetre() {
        let mut norm = RunningNorm::new(2);
        // Feature 0 is constant (a goal fixed at 0.6 m), feature 1 spreads over a metre.
        let rows: Vec<f32> = (0..1000).flat_map(|i| [0.6, (i % 100) as f32 / 100.0]).collect();
        norm.update(&rows);
        let mut at = [0.6, 0.5];
        let mut shifted = [0.61, 0.51];
        norm.apply(&mut at, MIN_SPREAD);
        norm.apply(&mut shifted, MIN_SPREAD);
        let moved = (shifted[0] - at[0]).abs();
        assert!(moved < 1.0, "1 cm moved the constant feature's input by {moved}");
        assert!(moved > 0.05, "the constant feature no longer reacts at all: {moved}");
        // A feature with a real spread is normalised by it, as before.
        let spread = (shifted[1] - at[1]).abs();
        assert!((spread - 0.01 / 0.2887).abs() < 2e-3, "{spread}");
    }

    #[test]
    fn without_the_floor_a_centimetre_saturates_a_constant_feature_as_in_semantics_v2() {
        let mut norm = RunningNorm::new(1);
        norm.update(&[0.6; 1000]);
        let mut at = [0.6];
        let mut shifted = [0.61];
        norm.apply(&mut at, 0.0);
        norm.apply(&mut shifted, 0.0);
        assert!(at[0].abs() < 0.01, "{}", at[0]);
        assert_eq!(shifted[0], 10.0, "the ablation setting lost v2's clip");
    }
}
