//! Training success, what EARL calls continuing evaluation: between two checkpoints, the share
//! of the phases with the task's own goal that the agent solved while it learned (random goals
//! and backward phases left out), against the resets and steps at the later checkpoint. It is
//! the quantity the paper's "success versus resets / steps" figures plot; `report` shows it as
//! one more split, [`TRAINING_SPLIT`], with the same curves, bands and budget tables as the
//! evaluation splits. Read from `train.jsonl` (plain or packed) or, for a record that keeps
//! only its summary, `train-summary.json`'s per-checkpoint intervals.

use std::collections::BTreeMap;
use std::path::Path;

use serde::Deserialize;
use spp_benchmark::goal::GoalKind;
use spp_benchmark::results::{
    names, packed_copy, read_json, read_jsonl, EvalRecord, PhaseRecord, ResultsError,
};
use spp_benchmark::stats::wilson_interval;

use crate::LoadedRun;

/// The split name training success goes under in reports.
pub const TRAINING_SPLIT: &str = "training (task goals)";

/// One interval's task-goal phases.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct Tally {
    phases: u64,
    successes: u64,
    return_sum: f64,
}

#[derive(Deserialize)]
struct Summary {
    intervals: Vec<SummaryInterval>,
}

#[derive(Deserialize)]
struct SummaryInterval {
    steps_to: u64,
    phases: BTreeMap<String, SummaryPhases>,
}

#[derive(Deserialize)]
struct SummaryPhases {
    phases: u64,
    successes: u64,
    mean_return: f64,
}

/// The checkpoints of a run: (total steps, total resets), in order, one per checkpoint.
fn checkpoints(run: &LoadedRun) -> Vec<(u64, u64, u64)> {
    let mut at: Vec<(u64, u64, u64)> =
        run.evals.iter().map(|e| (e.total_steps, e.total_resets, e.checkpoint)).collect();
    at.sort_unstable();
    at.dedup_by_key(|c| c.0);
    at.retain(|c| c.0 > 0);
    at
}

/// Task-goal phases per checkpoint interval from the phase log: a phase belongs to the first
/// checkpoint at or past its end (`total_steps`), as `scripts/summarize-log` counts them.
fn from_log(dir: &Path, at: &[(u64, u64, u64)]) -> Result<Vec<Tally>, ResultsError> {
    let phases: Vec<PhaseRecord> = read_jsonl(&dir.join(names::TRAIN))?;
    let mut tallies = vec![Tally::default(); at.len()];
    for p in phases.iter().filter(|p| p.goal_kind == GoalKind::Task) {
        let Some(i) = at.iter().position(|c| p.total_steps <= c.0) else { continue };
        tallies[i].phases += 1;
        tallies[i].successes += u64::from(p.success);
        tallies[i].return_sum += p.return_;
    }
    Ok(tallies)
}

/// Task-goal phases per checkpoint interval from `train-summary.json`.
fn from_summary(dir: &Path, at: &[(u64, u64, u64)]) -> Result<Vec<Tally>, ResultsError> {
    let summary: Summary = read_json(&dir.join(names::TRAIN_SUMMARY))?;
    let mut tallies = vec![Tally::default(); at.len()];
    for interval in &summary.intervals {
        let Some(i) = at.iter().position(|c| interval.steps_to <= c.0) else { continue };
        if let Some(task) = interval.phases.get("task") {
            tallies[i].phases += task.phases;
            tallies[i].successes += task.successes;
            tallies[i].return_sum += task.mean_return * task.phases as f64;
        }
    }
    Ok(tallies)
}

/// The run's training success at each of its checkpoints, as records of [`TRAINING_SPLIT`]
/// (`episodes`: the interval's task-goal phases; no per-phase string, so no bootstrap; an
/// interval without a task-goal phase is kept, as 0 of 0 with the interval [0, 1], so that the
/// seeds' records stay aligned checkpoint by checkpoint); empty
/// when the run keeps neither its phase log nor its summary, or trained nothing.
pub fn training_records(dir: &Path, run: &LoadedRun) -> Result<Vec<EvalRecord>, ResultsError> {
    let at = checkpoints(run);
    if at.is_empty() {
        return Ok(Vec::new());
    }
    let log = dir.join(names::TRAIN);
    let tallies = if log.exists() || packed_copy(&log).is_some() {
        from_log(dir, &at)?
    } else if dir.join(names::TRAIN_SUMMARY).exists() {
        from_summary(dir, &at)?
    } else {
        return Ok(Vec::new());
    };
    Ok(at
        .iter()
        .zip(tallies)
        .map(|(&(steps, resets, checkpoint), t)| {
            let rate = if t.phases == 0 { 0.0 } else { t.successes as f64 / t.phases as f64 };
            EvalRecord {
                checkpoint,
                total_steps: steps,
                total_resets: resets,
                split: TRAINING_SPLIT.into(),
                episodes: t.phases.min(u64::from(u32::MAX)) as u32,
                successes: t.successes.min(u64::from(u32::MAX)) as u32,
                success_rate: rate,
                success_ci95: wilson_interval(t.successes, t.phases),
                mean_return: if t.phases == 0 { 0.0 } else { t.return_sum / t.phases as f64 },
                mean_length: 0.0,
                metrics: BTreeMap::new(),
                episode_success: String::new(),
                faults: 0,
            }
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn training_success_comes_from_the_log_or_the_summary() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../docs/claims/v3/runs");
        let dir = root.join("spp-ppo-ours-std-s1");
        let run = crate::load_run(&dir, env!("CARGO_PKG_VERSION")).unwrap();
        let from_log = training_records(&dir, &run).unwrap();
        assert_eq!(from_log.len(), 10, "one record per 500k-step checkpoint");
        assert!(from_log.iter().all(|r| r.split == TRAINING_SPLIT && r.episodes > 0));
        // the first interval learns little, the last solves most task phases
        assert!(from_log[0].success_rate < 0.5 && from_log[9].success_rate > 0.9, "{from_log:?}");
        // a record that keeps only its summary (scripts/summarize-log) gives the same tallies
        let summarized = root.join("spp-ppo-ours-std-s2");
        let run2 = crate::load_run(&summarized, env!("CARGO_PKG_VERSION")).unwrap();
        let from_summary = training_records(&summarized, &run2).unwrap();
        assert_eq!(from_summary.len(), 10);
        assert_eq!(from_summary[0].episodes, 754, "train-summary.json: 754 task phases to 500k");
        assert_eq!(from_summary[0].successes, 35);
    }
}
