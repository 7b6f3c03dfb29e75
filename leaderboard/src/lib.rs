//! # spp-leaderboard
//!
//! Reports and the leaderboard of spp-bench are pure functions of result records. This crate
//! reads run folders (`run.json` + `eval.jsonl`) and groups them by (task, split, regime,
//! agent), the unit every table and plot is drawn over.

pub mod axis_ticks;
pub mod board;
pub mod entries_dir;
pub mod entry;
pub mod plots;
pub mod report;
pub mod report_files;
pub mod runs;
pub mod site;
pub mod stats;
pub mod training_success;

#[cfg(test)]
pub(crate) use runs::test_eval;
pub use runs::{group_evals, load_run, GroupKey, LoadedRun};
