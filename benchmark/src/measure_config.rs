//! Per-task settings of the near-irreversibility measures: which measure-state keys each
//! measure reads (several keys may be merged into one vector) and their thresholds.
//!
//! Values come from the task (DESIGN "Measures"); the regimes of spp-baselines read them.

use serde::{Deserialize, Serialize};

/// A group of measure-state keys read as one concatenated vector, with its threshold.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct KeyThreshold {
    /// Keys concatenated in this order (one key, or e.g. `tcp` + `peg` merged).
    pub keys: Vec<String>,
    /// The group is "low" when its value is below (std, ent) or at most (l2, dtw) this.
    pub threshold: f64,
}

/// An entropy group: keys, the box its occupancy grid covers, bins per dimension, threshold.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EntropyKey {
    /// Keys concatenated in this order.
    pub keys: Vec<String>,
    /// Lower corner of the grid's box (one value per dimension).
    pub low: Vec<f32>,
    /// Upper corner.
    pub high: Vec<f32>,
    /// Bins per dimension.
    pub bins: Vec<u32>,
    /// Entropy threshold in bits.
    pub threshold: f64,
}

/// How `ours-{std,ent}` count low phases toward `n_tol` (a task's default, overridable per
/// regime with the `-consecutive` / `-since-success` suffixes).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum NTolMode {
    /// Low phases since the last success (the reference's SPP and Sawyer-Peg samplers).
    #[default]
    SinceSuccess,
    /// Consecutive low phases: a failed phase that is not low clears the count (the
    /// reference's ObjectNav sampler, and the paper's text).
    Consecutive,
}

impl NTolMode {
    /// Stable name (`since-success`, `consecutive`).
    pub fn as_str(self) -> &'static str {
        match self {
            NTolMode::SinceSuccess => "since-success",
            NTolMode::Consecutive => "consecutive",
        }
    }
}

/// Every measure's groups for one task.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct MeasureThresholds {
    /// `std`: per-axis standard deviation over the failed phase, mean over axes.
    pub std: Vec<KeyThreshold>,
    /// `ent`: entropy of the failed phase's occupancy histogram.
    pub ent: Vec<EntropyKey>,
    /// `l2`: max over the last window of the min Euclidean distance to the past.
    pub l2: Vec<KeyThreshold>,
    /// `dtw`: as `l2` with the reference's DTW between two states' coordinate sequences.
    pub dtw: Vec<KeyThreshold>,
    /// `dtw-window`: DTW between the last window and past windows, per step.
    pub dtw_window: Vec<KeyThreshold>,
    /// How low phases are counted by default on this task.
    #[serde(default)]
    pub n_tol_mode: NTolMode,
}
