//! Run folders read and checked, and their evaluation records grouped by (task, split,
//! regime, agent), the unit every table and plot is drawn over.

use std::collections::{BTreeMap, BTreeSet};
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
    /// Training env steps of the runs (`settings.train_steps`): runs trained for different
    /// lengths are never averaged into one curve.
    pub train_steps: u64,
    /// Whether the label names the training length: set when the runs given together hold
    /// this configuration at more than one length (`episodic [3m steps]`).
    pub steps_in_label: bool,
}

impl GroupKey {
    /// The regime as tables and plots show it: marked when the runs were made under older
    /// semantics (`ours-std [semantics v1]`), so old and new numbers are never read as one.
    pub fn regime_label(&self) -> String {
        let mut label = self.regime.clone();
        if self.semantics != spp_benchmark::results::SEMANTICS_VERSION {
            label.push_str(&format!(" [semantics v{}]", self.semantics));
        }
        if self.steps_in_label {
            label.push_str(&format!(" [{} steps]", spp_benchmark::format_steps(self.train_steps)));
        }
        if self.unfinished {
            label.push_str(" [unfinished]");
        }
        label
    }

    /// The configuration without the training length: the groups that may need it named.
    fn configuration(&self) -> Configuration {
        let k = self.clone();
        (k.task, k.split, k.regime, k.agent, k.semantics, k.unfinished)
    }
}

/// A group's key without its training length.
type Configuration = (String, String, String, String, u32, bool);

/// Reads a run folder written by spp-bench `crate_version`, refusing other versions.
pub fn load_run(dir: &Path, crate_version: &str) -> Result<LoadedRun, ResultsError> {
    let run = read_run(dir, crate_version)?;
    let evals = read_jsonl(&dir.join(names::EVAL))?;
    Ok(LoadedRun { run, evals })
}

/// Evaluation records of many runs grouped by (task, split, regime, agent, semantics, status,
/// training length); within a group, one list per run, in the order the runs were given.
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
                train_steps: r.run.settings.train_steps,
                steps_in_label: false,
            };
            groups.entry(key).or_default().push(evals);
        }
    }
    name_lengths_that_differ(groups)
}

/// Marks the groups whose configuration appears at more than one training length.
fn name_lengths_that_differ(
    groups: BTreeMap<GroupKey, Vec<Vec<EvalRecord>>>,
) -> BTreeMap<GroupKey, Vec<Vec<EvalRecord>>> {
    let mut lengths: BTreeMap<Configuration, BTreeSet<u64>> = BTreeMap::new();
    for key in groups.keys() {
        lengths.entry(key.configuration()).or_default().insert(key.train_steps);
    }
    groups
        .into_iter()
        .map(|(mut key, per_run)| {
            key.steps_in_label = lengths[&key.configuration()].len() > 1;
            (key, per_run)
        })
        .collect()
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
