//! `ent`: entropy in bits of the occupancy histogram of the failed phase's states over a grid of
//! the task's box (states outside it fall into the border cells); low when below the threshold.

use serde_json::json;
use spp_benchmark::{EntropyKey, KeyThreshold, MeasureState, RegimeError};

use super::{Evaluation, Groups, LowRule, NearIrreversibility};

/// The `ent` measure.
pub struct Entropy {
    groups: Groups,
    grids: Vec<EntropyKey>,
    cells: Vec<Vec<u64>>,
    scratch: Vec<f32>,
}

/// The cell index of `p` on `grid` (clamped into the box).
fn cell(grid: &EntropyKey, p: &[f32]) -> u64 {
    let mut index = 0u64;
    for d in 0..grid.bins.len() {
        let bins = grid.bins[d].max(1);
        let span = (grid.high[d] - grid.low[d]).max(f32::EPSILON);
        let x = p.get(d).copied().unwrap_or(0.0);
        let b =
            (((x - grid.low[d]) / span) * bins as f32).floor().clamp(0.0, (bins - 1) as f32) as u64;
        index = index * u64::from(bins) + b;
    }
    index
}

/// Entropy in bits of the empirical distribution of `cells`.
pub fn entropy_bits(cells: &[u64]) -> f64 {
    let mut sorted = cells.to_vec();
    sorted.sort_unstable();
    let n = sorted.len() as f64;
    let mut h = 0.0;
    let mut i = 0;
    while i < sorted.len() {
        let j = sorted[i..].iter().position(|&c| c != sorted[i]).map_or(sorted.len(), |k| i + k);
        let p = (j - i) as f64 / n;
        h -= p * p.log2();
        i = j;
    }
    h
}

impl Entropy {
    /// Low means strictly below the threshold (a dispersion measure).
    pub const LOW: LowRule = LowRule::StrictlyBelow;

    /// `ent` over the task's grids.
    pub fn new(grids: &[EntropyKey]) -> Result<Self, RegimeError> {
        let as_groups: Vec<KeyThreshold> = grids
            .iter()
            .map(|g| KeyThreshold { keys: g.keys.clone(), threshold: g.threshold })
            .collect();
        let groups = Groups::new(&as_groups, "ent")?;
        for g in grids {
            if g.low.len() != g.bins.len() || g.high.len() != g.bins.len() || g.bins.contains(&0) {
                return Err(RegimeError::Config(format!(
                    "entropy grid of {:?}: low, high and bins need one positive entry per dimension",
                    g.keys
                )));
            }
        }
        Ok(Self {
            cells: vec![Vec::new(); groups.len()],
            groups,
            grids: grids.to_vec(),
            scratch: Vec::new(),
        })
    }
}

impl NearIrreversibility for Entropy {
    fn name(&self) -> &'static str {
        "ent"
    }

    fn feed(&mut self, state: &MeasureState) {
        for g in 0..self.groups.len() {
            self.groups.read(g, state, &mut self.scratch);
            self.cells[g].push(cell(&self.grids[g], &self.scratch));
        }
    }

    fn evaluate(&mut self) -> Option<Evaluation> {
        if self.cells.iter().any(Vec::is_empty) {
            return None;
        }
        let e = self.groups.evaluation(|g| entropy_bits(&self.cells[g]), Self::LOW);
        self.clear();
        Some(e)
    }

    fn params(&self) -> serde_json::Value {
        json!({ "thresholds": self.groups.params() })
    }

    fn clear(&mut self) {
        self.cells.iter_mut().for_each(Vec::clear);
    }

    fn save_state(&self) -> serde_json::Value {
        json!({ "cells": self.cells })
    }

    fn load_state(&mut self, state: &serde_json::Value) -> Result<(), RegimeError> {
        self.cells = serde_json::from_value(state["cells"].clone())
            .map_err(|e| RegimeError::State(e.to_string()))?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn known_histograms_give_known_entropies() {
        assert_eq!(entropy_bits(&[3; 50]), 0.0);
        assert!((entropy_bits(&[0, 1, 2, 3]) - 2.0).abs() < 1e-12);
        assert!((entropy_bits(&[0, 0, 1, 1]) - 1.0).abs() < 1e-12);
        // p = (1/2, 1/4, 1/4): 1.5 bits.
        assert!((entropy_bits(&[7, 7, 8, 9]) - 1.5).abs() < 1e-12);
    }

    #[test]
    fn states_are_binned_on_the_task_grid() {
        let grid = EntropyKey {
            keys: vec!["p".into()],
            low: vec![0.0, 0.0],
            high: vec![1.0, 2.0],
            bins: vec![4, 2],
            threshold: 1.0,
        };
        assert_eq!(cell(&grid, &[0.1, 0.1]), 0);
        assert_eq!(cell(&grid, &[0.3, 1.5]), 3);
        assert_eq!(cell(&grid, &[0.99, 1.99]), 7);
        assert_eq!(cell(&grid, &[5.0, -3.0]), 6, "outside the box: clamped into the border cells");
        let mut m = Entropy::new(&[grid]).unwrap();
        let mut s = MeasureState::default();
        for p in [[0.1, 0.1], [0.3, 1.5], [0.6, 0.2], [0.9, 1.9]] {
            s.set("p", &p);
            m.feed(&s);
        }
        let e = m.evaluate().unwrap();
        assert!((e.values[0].value - 2.0).abs() < 1e-12 && !e.low);
    }
}
