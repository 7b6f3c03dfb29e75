//! A report folder from run folders (`spp-bench report`, and a sweep's end): `index.md`,
//! success-versus-resets and -steps plots per (task, split), the table at reset budgets
//! (Markdown and CSV), detector diagnostics and measure traces.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::Deserialize;
use spp_benchmark::results::guard::{replace_folder, ReplaceError};
use spp_benchmark::results::{
    names, packed_copy, read_json, read_jsonl, write_atomic, EvalRecord, PhaseRecord, ResultsError,
};
use thiserror::Error;

use crate::plots::{series, trace_of, write_plot, write_trace, Axis};
use crate::report::{budgets, markdown, rows, Row};
use crate::training_success::{training_records, TRAINING_SPLIT};
use crate::{group_evals, load_run, GroupKey, LoadedRun};

/// Why a report could not be written.
#[derive(Debug, Error)]
pub enum ReportError {
    /// A path is neither a run folder nor a folder of run folders.
    #[error("{path}: {why}")]
    NotRuns {
        /// The path given.
        path: PathBuf,
        /// What it is instead.
        why: String,
    },
    /// A run folder could not be read, or a report file written.
    #[error(transparent)]
    Results(#[from] ResultsError),
    /// The output folder may not be written.
    #[error(transparent)]
    Guard(#[from] spp_benchmark::results::guard::GuardError),
    /// The runs hold no evaluation records yet.
    #[error("the runs hold no evaluation records yet")]
    Empty,
    /// A plot could not be drawn.
    #[error("plot {path}: {message}")]
    Plot {
        /// The plot's file stem.
        path: PathBuf,
        /// The plotting library's message.
        message: String,
    },
}

/// What [`write_report`] wrote.
pub struct WrittenReport {
    /// The run folders reported, in order.
    pub runs: Vec<PathBuf>,
    /// The reset budgets of the table's columns.
    pub budgets: Vec<u64>,
    /// One row per (task, split, regime, agent) group.
    pub rows: Vec<Row>,
    /// `index.md`.
    pub index: PathBuf,
}

/// The run folders among `paths`: each is a run folder (has `run.json`) or a folder of run
/// folders (sorted by name).
pub fn collect_runs(paths: &[PathBuf]) -> Result<Vec<PathBuf>, ReportError> {
    let mut out = Vec::new();
    for p in paths {
        if p.join(names::RUN).exists() {
            out.push(p.clone());
        } else if p.is_dir() {
            let entries = std::fs::read_dir(p).map_err(|error| ResultsError::Io {
                op: "read",
                path: p.clone(),
                error,
            })?;
            let mut inner: Vec<PathBuf> = entries
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|q| q.join(names::RUN).exists())
                .collect();
            if inner.is_empty() {
                return Err(ReportError::NotRuns {
                    path: p.clone(),
                    why: "neither a run folder (no run.json) nor a folder of run folders".into(),
                });
            }
            inner.sort();
            out.extend(inner);
        } else {
            let why = if p.exists() { "a file, not a run folder" } else { "no such run folder" };
            return Err(ReportError::NotRuns { path: p.clone(), why: why.into() });
        }
    }
    Ok(out)
}

fn write(path: &Path, bytes: &[u8]) -> Result<(), ReportError> {
    write_atomic(path, bytes)
        .map_err(|error| ResultsError::Io { op: "write", path: path.to_path_buf(), error }.into())
}

fn diagnostics(runs: &[LoadedRun]) -> String {
    let pct = |v: Option<f64>| v.map_or("-".to_string(), |x| format!("{:.1} %", 100.0 * x));
    let mut s = String::from("| run | regime | agent | resets | precision | recall | mean steps stuck before a reset |\n|---|---|---|---|---|---|---|\n");
    for r in runs {
        let d = &r.run.counters.detector;
        s.push_str(&format!(
            "| {} | {} | {} | {} | {} | {} | {} |\n",
            r.run.run_id,
            r.run.regime.name,
            r.run.agent.name,
            r.run.counters.resets,
            pct(d.precision()),
            pct(d.recall()),
            d.mean_steps_before_reset().map_or("-".into(), |x| format!("{x:.1}"))
        ));
    }
    s
}

/// The part of `train-summary.json` a report reads: whether any interval logged measures.
#[derive(Deserialize)]
struct SummaryIntervals {
    intervals: Vec<SummaryInterval>,
}

#[derive(Deserialize)]
struct SummaryInterval {
    measures: BTreeMap<String, serde_json::Value>,
}

/// For a run folder that keeps its phase log's summary in place of the log (plain or packed):
/// whether the summary has measure values; `None` when the log is there or no summary is.
fn summary_in_place_of_log(dir: &Path) -> Result<Option<bool>, ResultsError> {
    let log = dir.join(names::TRAIN);
    let summary = dir.join(names::TRAIN_SUMMARY);
    if log.exists() || packed_copy(&log).is_some() || !summary.exists() {
        return Ok(None);
    }
    let read: SummaryIntervals = read_json(&summary)?;
    Ok(Some(read.intervals.iter().any(|i| !i.measures.is_empty())))
}

/// The runs, each with its status and the commit(s) of the builds that wrote it; a warning
/// first when they come from more than one commit.
fn run_list(dirs: &[PathBuf], runs: &[LoadedRun]) -> String {
    let commits_of = |r: &LoadedRun| -> Vec<String> {
        let c = &r.run.commits;
        if c.is_empty() {
            vec![r.run.provenance.git_commit.clone()]
        } else {
            c.clone()
        }
    };
    let all: std::collections::BTreeSet<String> = runs.iter().flat_map(commits_of).collect();
    let mut s = String::new();
    if all.len() > 1 {
        s.push_str(&format!(
            "**These runs were written by builds of {} commits**: runs are grouped by semantics \
             version, so numbers of different semantics never share a curve, but other code \
             changes between the commits are not detected.\n\n",
            all.len()
        ));
    }
    let cpus: std::collections::BTreeSet<&str> = runs
        .iter()
        .flat_map(|r| r.run.cpus.iter().map(String::as_str))
        .filter(|c| *c != "not recorded")
        .collect();
    if cpus.len() > 1 {
        s.push_str(&format!(
            "**These runs were made on {} different CPUs** ({}): a run is bit-identical only on \
             one CPU (docs/protocol.md, \"Determinism\").\n\n",
            cpus.len(),
            cpus.into_iter().collect::<Vec<_>>().join("; ")
        ));
    }
    for (d, r) in dirs.iter().zip(runs) {
        let short: Vec<String> =
            commits_of(r).iter().map(|c| c.chars().take(10).collect()).collect();
        let status = if r.run.status == spp_benchmark::results::RunStatus::Complete {
            "complete"
        } else {
            "unfinished"
        };
        s.push_str(&format!("- {} ({status}; commit {})\n", d.display(), short.join(", ")));
    }
    s
}

/// Writes the report of the run folders in `paths` into `out`: a new folder, or one an earlier
/// `spp-bench report` wrote (its marker file says so), replaced whole once the new report is
/// complete; a folder with other files, a file, `.` or an ancestor of the current folder is
/// refused with nothing changed. `crate_version` is the reader's version (run folders of
/// another format are refused).
pub fn write_report(
    paths: &[PathBuf],
    out: &Path,
    crate_version: &str,
) -> Result<WrittenReport, ReportError> {
    // The output folder first (a protected or foreign folder is refused before anything is read).
    spp_benchmark::results::guard::check_folder(out, "report")?;
    let dirs = collect_runs(paths)?;
    if let Ok(resolved) = std::fs::canonicalize(out) {
        for d in &dirs {
            if std::fs::canonicalize(d).is_ok_and(|d| d.starts_with(&resolved)) {
                return Err(ReportError::NotRuns {
                    path: d.clone(),
                    why: format!(
                        "a run the report reads is inside {}, which the report would replace: \
                         give another --out",
                        out.display()
                    ),
                });
            }
        }
    }
    let mut runs: Vec<LoadedRun> =
        dirs.iter().map(|d| load_run(d, crate_version)).collect::<Result<_, _>>()?;
    // Training success (task-goal phases between checkpoints) as one more split.
    for (dir, run) in dirs.iter().zip(runs.iter_mut()) {
        let training = training_records(dir, run)?;
        run.evals.extend(training);
    }
    let groups = group_evals(&runs);
    if groups.is_empty() {
        return Err(ReportError::Empty);
    }
    let k = runs.iter().map(|r| r.run.settings.num_envs as u64).min().unwrap_or(1);
    let max_resets =
        runs.iter().flat_map(|r| r.evals.iter().map(|e| e.total_resets)).max().unwrap_or(k);
    let budgets = budgets(k, max_resets);
    let rows = rows(&groups, &budgets);
    let build =
        |dir: &Path| write_files(dir, &dirs, &runs, &groups, &budgets, &rows, crate_version);
    replace_folder(out, "report", crate_version, build).map_err(|e| match e {
        ReplaceError::Guard(g) => ReportError::Guard(g),
        ReplaceError::Build(b) => b,
        ReplaceError::Io { op, path, error } => ResultsError::Io { op, path, error }.into(),
    })?;
    Ok(WrittenReport { runs: dirs, budgets, rows, index: out.join("index.md") })
}

/// Writes the report's files into `dir` (a fresh folder): tables, curves, traces, index.
fn write_files(
    dir: &Path,
    dirs: &[PathBuf],
    runs: &[LoadedRun],
    groups: &BTreeMap<GroupKey, Vec<Vec<EvalRecord>>>,
    budgets: &[u64],
    rows: &[Row],
    crate_version: &str,
) -> Result<(), ReportError> {
    write(&dir.join("table.md"), markdown(rows, budgets).as_bytes())?;
    write(&dir.join("table.csv"), crate::report::csv(rows, budgets).as_bytes())?;
    let figures = write_curves(dir, groups)?;
    let traces = write_traces(dir, dirs, runs)?;
    let index = format!(
        "# spp-bench report\n\n{} runs in {} groups (task, split, regime, agent); spp-bench {crate_version}.\n\n\
         ## Curves\n\nMean over seeds with a min/max band (from 5 seeds: IQM with a 95 % bootstrap band). \
         `{TRAINING_SPLIT}` is training success, what EARL calls continuing evaluation and what the paper's \
         success-versus-resets figures plot: the share of the phases with the task's own goal that the agent \
         solved between two checkpoints while it learned (random-goal and backward phases left out; from \
         `train.jsonl` or `train-summary.json`); the other splits are evaluations on their seeded tasks.\n\n{}\
         ## Success at reset budgets\n\n{}\n[CSV](table.csv)\n\n\
         ## Detector diagnostics\n\nPrecision: share of the regime's resets made in a ground-truth irreversible state. \
         Recall: share of ground-truth irreversible phase ends followed by a reset.\n\n{}\n\
         ## Measure traces\n\nEach measure at env 0's failed phase ends; red lines are its resets.\n\n{}\n## Runs\n\n{}\n",
        runs.len(),
        groups.len(),
        figures,
        markdown(rows, budgets),
        diagnostics(runs),
        traces,
        run_list(dirs, runs)
    );
    write(&dir.join("index.md"), index.as_bytes())
}

fn plot_err(path: PathBuf) -> impl FnOnce(String) -> ReportError {
    move |message| ReportError::Plot { path, message }
}

/// One pair of plots per (task, split), lines the (regime, agent) groups, into `dir`; returns
/// the index's "Curves" section.
fn write_curves(
    dir: &Path,
    groups: &BTreeMap<GroupKey, Vec<Vec<EvalRecord>>>,
) -> Result<String, ReportError> {
    let mut panels: BTreeMap<(String, String), BTreeMap<_, _>> = BTreeMap::new();
    for (key, g) in groups {
        panels
            .entry((key.task.clone(), key.split.clone()))
            .or_default()
            .insert(key.clone(), g.clone());
    }
    let mut figures = String::new();
    for ((task, split), panel) in &panels {
        let slug: String = split
            .chars()
            .map(|c| if c.is_ascii_alphanumeric() || c == '-' { c } else { '-' })
            .collect();
        let slug = slug.trim_matches('-').replace("--", "-");
        let stem = |what: &str| format!("{what}_{task}_{slug}");
        for (what, title, axis) in [
            ("success_vs_resets", "success versus resets", Axis::Resets),
            ("success_vs_steps", "success versus env steps", Axis::Steps),
        ] {
            let title = format!("{task} {split}: {title}");
            let path = dir.join(stem(what));
            write_plot(&path, &title, &series(panel, axis), axis)
                .map_err(plot_err(path.clone()))?;
        }
        figures.push_str(&format!(
            "### {task} {split}\n\n![success versus resets]({r}.png) ![success versus steps]({s}.png)\n\nSVG: [resets]({r}.svg), [steps]({s}.svg)\n\n",
            r = stem("success_vs_resets"),
            s = stem("success_vs_steps"),
        ));
    }
    Ok(figures)
}

/// Each run's measure trace (env 0) into `dir`; returns the index's "Measure traces" section.
fn write_traces(dir: &Path, dirs: &[PathBuf], runs: &[LoadedRun]) -> Result<String, ReportError> {
    let mut traces = String::new();
    let mut summarized = Vec::new();
    for (run_dir, run) in dirs.iter().zip(runs) {
        if let Some(measured) = summary_in_place_of_log(run_dir)? {
            if measured {
                summarized.push(format!("`{}`", run.run.run_id));
            }
            continue;
        }
        let phases: Vec<PhaseRecord> = read_jsonl(&run_dir.join(names::TRAIN))?;
        let trace = trace_of(&phases);
        if trace.measures.is_empty() {
            continue;
        }
        let stem = format!("trace_{}", run.run.run_id);
        let title = format!("{} · {} (env 0)", run.run.regime.name, run.run.agent.name);
        let path = dir.join(&stem);
        write_trace(&path, &title, &trace).map_err(plot_err(path.clone()))?;
        traces.push_str(&format!("### {}\n\n![measure trace]({stem}.png)\n\n", run.run.run_id));
    }
    if traces.is_empty() && summarized.is_empty() {
        traces = "No run logged measure values (only ours-* and probe-N regimes do).\n".into();
    }
    if !summarized.is_empty() {
        traces.push_str(&format!(
            "Not traced: {} (each keeps `{}`, its phase log summed up per checkpoint with the log's SHA-256, in place of the log).\n",
            summarized.join(", "),
            names::TRAIN_SUMMARY
        ));
    }
    Ok(traces)
}
