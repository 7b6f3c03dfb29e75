//! Distance measures (`l2`, `dtw`, `dtw-window`) on a sliding history kept across phases until
//! a check, a success or a reset (DESIGN "Protocol").
//!
//! At a failed phase's end, once the history holds `history` (600) states `h`: for `i` in
//! `0..window` (100), `p = h[history - window + i]` and `past = h[0 .. history - window - gap + i]`
//! (a `gap` of 100 steps, so `p` is never compared with its own neighbours);
//! `d_i = min over past of dist(p, past_k)`; the measure is `max_i d_i`. `dtw-window` instead
//! takes the DTW between the last window and past windows of the same length (every quarter
//! window), per step: `min_k DTW(h[history-window..], h[k..k+window]) / window`.

use std::collections::VecDeque;

use serde_json::json;
use spp_benchmark::{KeyThreshold, MeasureState, RegimeError};

use super::dtw::{dtw_coordinates, dtw_windows};
use super::{Evaluation, Groups, LowRule, NearIrreversibility};

/// Which distance a [`DistanceMeasure`] uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PointDistance {
    /// Euclidean distance between states (`l2`).
    L2,
    /// The reference's DTW between two states' coordinate sequences (`dtw`).
    DtwCoordinates,
    /// DTW between the last window and past windows (`dtw-window`).
    DtwWindow,
}

/// Longest history a distance measure keeps (states per key group and env; the paper's is 600).
pub const MAX_HISTORY: usize = 20_000;

/// History length, window and gap (the paper's 600, 100, 100).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct DistanceParams {
    /// States kept.
    pub history: usize,
    /// Length of the checked window `M`.
    pub window: usize,
    /// Steps between the window and the past it is compared with.
    pub gap: usize,
}

impl Default for DistanceParams {
    fn default() -> Self {
        Self { history: 600, window: 100, gap: 100 }
    }
}

/// A distance-based measure.
pub struct DistanceMeasure {
    kind: PointDistance,
    params: DistanceParams,
    groups: Groups,
    history: Vec<VecDeque<Vec<f32>>>,
    scratch: Vec<f32>,
}

impl DistanceMeasure {
    /// Low means at most the threshold (a distance measure).
    pub const LOW: LowRule = LowRule::AtMost;

    /// A measure of `kind` over the task's groups.
    pub fn new(
        kind: PointDistance,
        groups: &[KeyThreshold],
        params: DistanceParams,
    ) -> Result<Self, RegimeError> {
        let needed = params.window.checked_mul(2).and_then(|w| w.checked_add(params.gap));
        let fits = needed.is_some_and(|n| n <= params.history);
        if params.window == 0 || !fits || params.history > MAX_HISTORY {
            return Err(RegimeError::Config(format!(
                "distance measure needs window > 0, history >= 2 x window + gap and history <= \
                 {MAX_HISTORY}; got history = {}, window = {}, gap = {}",
                params.history, params.window, params.gap
            )));
        }
        let name = match kind {
            PointDistance::L2 => "l2",
            PointDistance::DtwCoordinates => "dtw",
            PointDistance::DtwWindow => "dtw-window",
        };
        let groups = Groups::new(groups, name)?;
        Ok(Self {
            kind,
            params,
            history: vec![VecDeque::new(); groups.len()],
            groups,
            scratch: Vec::new(),
        })
    }

    fn value(&self, h: &VecDeque<Vec<f32>>) -> f64 {
        let DistanceParams { history, window, gap } = self.params;
        let h: Vec<&Vec<f32>> = h.iter().collect();
        match self.kind {
            PointDistance::DtwWindow => {
                let last: Vec<Vec<f32>> =
                    h[history - window..].iter().map(|v| (*v).clone()).collect();
                let end = history - window - gap;
                let stride = (window / 4).max(1);
                let mut best = f64::INFINITY;
                let mut k = 0;
                while k + window <= end {
                    let past: Vec<Vec<f32>> =
                        h[k..k + window].iter().map(|v| (*v).clone()).collect();
                    best = best.min(dtw_windows(&last, &past) / window as f64);
                    k += stride;
                }
                best
            }
            PointDistance::L2 => (0..window)
                .map(|i| {
                    let p = h[history - window + i];
                    // Minimise the squared distance; one square root per window point.
                    let sq = |q: &&Vec<f32>| {
                        p.iter().zip(q.iter()).map(|(x, y)| (x - y) * (x - y)).sum::<f32>()
                    };
                    let min = h[..history - window - gap + i]
                        .iter()
                        .map(sq)
                        .fold(f32::INFINITY, f32::min);
                    f64::from(min).sqrt()
                })
                .fold(0.0, f64::max),
            PointDistance::DtwCoordinates => (0..window)
                .map(|i| {
                    let p = h[history - window + i];
                    let past = &h[..history - window - gap + i];
                    past.iter().map(|q| dtw_coordinates(p, q)).fold(f64::INFINITY, f64::min)
                })
                .fold(0.0, f64::max),
        }
    }
}

impl NearIrreversibility for DistanceMeasure {
    fn name(&self) -> &'static str {
        match self.kind {
            PointDistance::L2 => "l2",
            PointDistance::DtwCoordinates => "dtw",
            PointDistance::DtwWindow => "dtw-window",
        }
    }

    fn feed(&mut self, state: &MeasureState) {
        for g in 0..self.groups.len() {
            self.groups.read(g, state, &mut self.scratch);
            let h = &mut self.history[g];
            if h.len() == self.params.history {
                h.pop_front();
            }
            h.push_back(self.scratch.clone());
        }
    }

    /// Checks the full history, then clears it: every check, low or not, starts a new
    /// history (paper Alg. "Distance-Based Measure"), so the next check sees 600 new states
    /// and no window is counted twice.
    fn evaluate(&mut self) -> Option<Evaluation> {
        if self.history.iter().any(|h| h.len() < self.params.history) {
            return None;
        }
        let evaluation = self.groups.evaluation(|g| self.value(&self.history[g]), Self::LOW);
        self.clear();
        Some(evaluation)
    }

    fn params(&self) -> serde_json::Value {
        let p = self.params;
        json!({ "thresholds": self.groups.params(), "history": p.history, "window": p.window, "gap": p.gap })
    }

    fn clear(&mut self) {
        self.history.iter_mut().for_each(VecDeque::clear);
    }

    fn save_state(&self) -> serde_json::Value {
        json!({ "history": self.history })
    }

    fn load_state(&mut self, state: &serde_json::Value) -> Result<(), RegimeError> {
        self.history = serde_json::from_value(state["history"].clone())
            .map_err(|e| RegimeError::State(e.to_string()))?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn feed(m: &mut DistanceMeasure, xs: impl Iterator<Item = f32>) {
        let mut s = MeasureState::default();
        for x in xs {
            s.set("hand", &[x, 0.0, 0.0]);
            m.feed(&s);
        }
    }

    fn groups() -> Vec<KeyThreshold> {
        vec![KeyThreshold { keys: vec!["hand".into()], threshold: 0.2 }]
    }

    #[test]
    fn a_trajectory_that_returns_to_its_past_is_low_and_one_that_explores_is_not() {
        for kind in [PointDistance::L2, PointDistance::DtwCoordinates, PointDistance::DtwWindow] {
            let mut m = DistanceMeasure::new(kind, &groups(), DistanceParams::default()).unwrap();
            feed(&mut m, (0..599).map(|i| (i as f32 * 0.1).sin()));
            assert!(m.evaluate().is_none(), "{kind:?}: not enough history yet");
            feed(&mut m, std::iter::once(0.0));
            let e = m.evaluate().unwrap();
            assert!(
                e.low && e.values[0].value < 0.05,
                "{kind:?}: periodic motion revisits its past: {e:?}"
            );
            assert!(m.evaluate().is_none(), "{kind:?}: a check clears the history");
            feed(&mut m, (0..600).map(|i| i as f32 * 0.01));
            let e = m.evaluate().unwrap();
            assert!(
                !e.low && e.values[0].value > 0.9,
                "{kind:?}: a straight run keeps leaving its past: {e:?}"
            );
        }
    }

    #[test]
    fn l2_matches_a_hand_computed_value() {
        // Constant at 0 for 500 steps, then at 0.3: every window point is 0.3 from the past.
        let mut m =
            DistanceMeasure::new(PointDistance::L2, &groups(), DistanceParams::default()).unwrap();
        feed(&mut m, (0..600).map(|i| if i < 500 { 0.0 } else { 0.3 }));
        let v = m.evaluate().unwrap().values[0].value;
        assert!((v - 0.3).abs() < 1e-6, "{v}");
    }
}
