//! Near-irreversibility measures (DESIGN "Measures", the paper's appendix "Measures of
//! Irreversibility"): fed every step's measure states, evaluated at the end of a failed phase.
//!
//! - dispersion measures on the phase that just failed: [`std`](std_dev) and [`ent`](entropy);
//! - distance measures on a sliding 600-state history kept across phases until a success or a
//!   reset: [`l2`](distance), the reference's [`dtw`](dtw) between two states' coordinate
//!   sequences, and `dtw-window`, a true DTW between the last window and past windows.

pub mod distance;
pub mod dtw;
pub mod entropy;
mod groups;
pub mod std_dev;

pub use distance::{DistanceMeasure, DistanceParams, PointDistance};
pub use entropy::Entropy;
pub use groups::{Groups, LowRule};
pub use std_dev::StdDev;

use serde::{Deserialize, Serialize};
use spp_benchmark::{MeasureState, RegimeError};

/// One group's value at a check.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GroupValue {
    /// The group's name (its keys joined with `+`).
    pub group: String,
    /// The measure's value.
    pub value: f64,
    /// The group's threshold.
    pub threshold: f64,
}

/// The result of a check: each group's value, and whether every group is low.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Evaluation {
    /// Per-group values.
    pub values: Vec<GroupValue>,
    /// Every group is at or below its threshold (the phase counts as near-irreversible).
    pub low: bool,
}

/// A near-irreversibility measure.
pub trait NearIrreversibility: Send {
    /// Stable name (`std`, `ent`, `l2`, `dtw`, `dtw-window`).
    fn name(&self) -> &'static str;

    /// Takes one step's measure states.
    fn feed(&mut self, state: &MeasureState);

    /// Checks at the end of a failed phase; `None` while there is not enough history.
    fn evaluate(&mut self) -> Option<Evaluation>;

    /// Forgets everything (after a success or a reset).
    fn clear(&mut self);

    /// Groups, thresholds and windows, recorded in `run.json`.
    fn params(&self) -> serde_json::Value {
        serde_json::Value::Null
    }

    /// The buffered states, for checkpoints.
    fn save_state(&self) -> serde_json::Value;

    /// Restores what `save_state` returned.
    fn load_state(&mut self, state: &serde_json::Value) -> Result<(), RegimeError>;
}
