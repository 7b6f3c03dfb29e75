//! Progress callbacks of the harness (the CLI draws progress bars with them).

use std::path::Path;

use crate::harness::counters::Counters;
use crate::results::EvalRecord;

/// Progress notifications; every method has a no-op default and `()` ignores them all.
pub trait HarnessEvents {
    /// Training starts (or resumes at `done` of `total` env steps).
    fn train_started(&mut self, _total: u64, _done: u64) {}
    /// Training advanced; `totals` are the run's counters.
    fn train_progress(&mut self, _totals: &Counters) {}
    /// Evaluation of `split` with `episodes` episodes starts.
    fn eval_started(&mut self, _split: &str, _episodes: u32) {}
    /// `done` evaluation episodes finished.
    fn eval_progress(&mut self, _done: u32) {}
    /// One split was evaluated.
    fn eval_finished(&mut self, _record: &EvalRecord) {}
    /// A checkpoint was written to `path`; `totals` are the run's counters at it.
    fn checkpoint_saved(&mut self, _path: &Path, _totals: &Counters) {}
    /// Training finished.
    fn train_finished(&mut self) {}
}

impl HarnessEvents for () {}
