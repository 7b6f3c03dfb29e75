//! # spp-leaderboard
//!
//! Reports and the leaderboard of spp-bench are pure functions of result records. This crate
//! reads run folders (`run.json` + `eval.jsonl`) and groups them by (task, split, regime,
//! agent), the unit every table and plot is drawn over.

pub mod axis_ticks;
pub mod entries_dir;
pub mod entry;
pub mod plots;
pub mod report;
pub mod report_files;
pub mod site;
pub mod stats;

use std::collections::BTreeMap;
use std::path::Path;

use spp_benchmark::results::{names, read_jsonl, read_run, EvalRecord, ResultsError, RunRecord};

/// One run folder, read and checked.
#[derive(Clone, Debug, PartialEq)]
pub struct LoadedRun {
    /// `run.json`.
    pub run: RunRecord,
    /// Every line of `eval.jsonl`, in file order.
    pub evals: Vec<EvalRecord>,
}

/// The key results are grouped by: seeds of one configuration share it.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct GroupKey {
    /// Task ID with version.
    pub task: String,
    /// Evaluation split.
    pub split: String,
    /// Regime name.
    pub regime: String,
    /// Agent name.
    pub agent: String,
    /// Semantics version of the runs (`run.json`'s `semantics_version`): runs made under
    /// other semantics are never mixed into one curve.
    pub semantics: u32,
    /// Whether the runs are unfinished (`run.json` status `running`): they are shown apart
    /// from complete runs of the same configuration and marked.
    pub unfinished: bool,
}

impl GroupKey {
    /// The regime as tables and plots show it: marked when the runs were made under older
    /// semantics (`ours-std [semantics v1]`), so old and new numbers are never read as one.
    pub fn regime_label(&self) -> String {
        let mut label = self.regime.clone();
        if self.semantics != spp_benchmark::results::SEMANTICS_VERSION {
            label.push_str(&format!(" [semantics v{}]", self.semantics));
        }
        if self.unfinished {
            label.push_str(" [unfinished]");
        }
        label
    }
}

/// Reads a run folder written by spp-bench `crate_version`, refusing other versions.
pub fn load_run(dir: &Path, crate_version: &str) -> Result<LoadedRun, ResultsError> {
    let run = read_run(dir, crate_version)?;
    let evals = read_jsonl(&dir.join(names::EVAL))?;
    Ok(LoadedRun { run, evals })
}

/// Evaluation records of many runs grouped by (task, split, regime, agent); within a group,
/// one list per run, in the order the runs were given.
pub fn group_evals(runs: &[LoadedRun]) -> BTreeMap<GroupKey, Vec<Vec<EvalRecord>>> {
    let mut groups: BTreeMap<GroupKey, Vec<Vec<EvalRecord>>> = BTreeMap::new();
    for r in runs {
        let mut by_split: BTreeMap<&str, Vec<EvalRecord>> = BTreeMap::new();
        for e in &r.evals {
            by_split.entry(e.split.as_str()).or_default().push(e.clone());
        }
        for (split, evals) in by_split {
            let key = GroupKey {
                task: r.run.settings.task.to_string(),
                split: split.to_string(),
                regime: r.run.regime.name.clone(),
                agent: r.run.agent.name.clone(),
                semantics: r.run.semantics_version,
                unfinished: r.run.status != spp_benchmark::results::RunStatus::Complete,
            };
            groups.entry(key).or_default().push(evals);
        }
    }
    groups
}

/// An evaluation record with only the fields the report and board read (unit tests).
#[cfg(test)]
pub(crate) fn test_eval(steps: u64, resets: u64, success: f64) -> EvalRecord {
    EvalRecord {
        checkpoint: 1,
        total_steps: steps,
        total_resets: resets,
        split: "far".into(),
        episodes: 10,
        successes: (success * 10.0) as u32,
        success_rate: success,
        success_ci95: (0.0, 1.0),
        mean_return: 0.0,
        mean_length: 0.0,
        metrics: Default::default(),
        episode_success: String::new(),
        faults: 0,
    }
}
