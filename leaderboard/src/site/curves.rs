//! The curves of a set of runs on one split: the estimate over seeds per checkpoint (mean with
//! min/max, or from 5 seeds the IQM with its bootstrap interval, as the report's plots) and
//! every seed's own checkpoints, each with its numbers for the hover text.

use spp_benchmark::results::EvalRecord;

use super::chart::{Line, Point, XAxis};
use super::html::{count, int};
use super::SiteRun;
use crate::entry::Entry;
use crate::stats::estimate;

fn evals_of<'a>(run: &'a SiteRun, split: &str) -> Vec<&'a EvalRecord> {
    let mut v: Vec<&EvalRecord> = run.loaded.evals.iter().filter(|e| e.split == split).collect();
    v.sort_by_key(|e| e.total_steps);
    v
}

fn x_of(e: &EvalRecord, axis: XAxis) -> f64 {
    match axis {
        XAxis::Resets => e.total_resets as f64,
        XAxis::Steps => e.total_steps as f64,
    }
}

/// The line of `runs` (seeds of one configuration) on `split` along `axis`, or `None` when no
/// run evaluated the split. With one run the band is its Wilson 95 % interval.
pub(crate) fn line(runs: &[&SiteRun], split: &str, label: &str, axis: XAxis) -> Option<Line> {
    let per_run: Vec<Vec<&EvalRecord>> = runs.iter().map(|r| evals_of(r, split)).collect();
    let n = per_run.iter().map(Vec::len).min().unwrap_or(0);
    if n == 0 {
        return None;
    }
    let seeds = per_run.len();
    let mut points = Vec::with_capacity(n);
    for c in 0..n {
        let at: Vec<&EvalRecord> = per_run.iter().map(|r| r[c]).collect();
        let x = at.iter().map(|e| x_of(e, axis)).sum::<f64>() / seeds as f64;
        let resets = at.iter().map(|e| e.total_resets as f64).sum::<f64>() / seeds as f64;
        let steps = at.iter().map(|e| e.total_steps as f64).sum::<f64>() / seeds as f64;
        let ys: Vec<f64> = at.iter().map(|e| e.success_rate).collect();
        let Some(est) = estimate(&ys, c as u64) else { continue };
        let (low, high, band) = if seeds == 1 {
            (at[0].success_ci95.0, at[0].success_ci95.1, "Wilson 95 % interval".to_string())
        } else if est.iqm {
            (est.low, est.high, format!("IQM of {seeds} seeds, 95 % bootstrap interval"))
        } else {
            (est.low, est.high, format!("mean of {seeds} seeds, min to max"))
        };
        let tip = format!(
            "checkpoint {}: success {:.3} [{low:.3}, {high:.3}] ({band}); {} resets, {} steps",
            at[0].checkpoint,
            est.value,
            int(resets.round() as u64),
            int(steps.round() as u64),
        );
        points.push(Point { x, y: est.value, low, high, tip });
    }
    let mut seed_points = Vec::new();
    if seeds > 1 {
        for (run, evals) in runs.iter().zip(&per_run) {
            let r = &run.loaded.run;
            for e in evals {
                let tip = format!(
                    "seed {} ({}): success {:.3} [{:.3}, {:.3}], {} of {} episodes; {} resets, {} \
                     steps",
                    r.settings.seed,
                    r.run_id,
                    e.success_rate,
                    e.success_ci95.0,
                    e.success_ci95.1,
                    e.successes,
                    e.episodes,
                    int(e.total_resets),
                    int(e.total_steps)
                );
                seed_points.push(Point {
                    x: x_of(e, axis),
                    y: e.success_rate,
                    low: e.success_ci95.0,
                    high: e.success_ci95.1,
                    tip,
                });
            }
        }
    }
    Some(Line { label: label.to_string(), points, seeds: seed_points })
}

/// The splits the runs evaluated, in the order of the first run's settings.
pub(crate) fn splits_of(runs: &[&SiteRun]) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    for r in runs {
        let listed = r.loaded.run.settings.eval_splits.iter();
        for s in listed.chain(r.loaded.evals.iter().map(|e| &e.split)) {
            if !out.contains(s) {
                out.push(s.clone());
            }
        }
    }
    out
}

/// An entry's own mean curve on `split` (resets only: entries keep no steps), for when the
/// site was not given its runs.
pub(crate) fn entry_mean_line(entry: &Entry, split: &str) -> Option<Line> {
    let r = entry.splits.get(split)?;
    let points = r
        .curve
        .iter()
        .enumerate()
        .map(|(c, &(resets, success))| Point {
            x: resets,
            y: success,
            low: success,
            high: success,
            tip: format!(
                "checkpoint {c}: mean success {success:.3} of {} seeds; {} mean resets",
                r.seeds,
                count(resets)
            ),
        })
        .collect();
    Some(Line { label: entry.name.clone(), points, seeds: Vec::new() })
}
