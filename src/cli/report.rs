//! `spp-bench report RESULTS...`: success-versus-resets and -steps plots, tables and an index.

use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use clap::Args;
use comfy_table::{presets::UTF8_FULL_CONDENSED, Table};
use spp_benchmark::results::{names, write_atomic};
use spp_benchmark::results::{read_jsonl, PhaseRecord};
use spp_leaderboard::plots::{series, trace_of, write_plot, write_trace, Axis};
use spp_leaderboard::report::{budgets, cell, csv, markdown, rows};
use spp_leaderboard::{group_evals, load_run, LoadedRun};

use super::run::CRATE_VERSION;

/// Arguments of `spp-bench report`.
#[derive(Args, Debug)]
pub struct ReportArgs {
    /// Run folders, or folders holding run folders.
    #[arg(required = true)]
    results: Vec<PathBuf>,
    /// Folder the report is written to.
    #[arg(long, default_value = "report")]
    out: PathBuf,
}

fn collect(paths: &[PathBuf]) -> Result<Vec<PathBuf>> {
    let mut out = Vec::new();
    for p in paths {
        if p.join(names::RUN).exists() {
            out.push(p.clone());
        } else if p.is_dir() {
            let mut inner: Vec<PathBuf> = std::fs::read_dir(p)?
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|q| q.join(names::RUN).exists())
                .collect();
            if inner.is_empty() {
                bail!(
                    "{}: neither a run folder (no run.json) nor a folder of run folders",
                    p.display()
                );
            }
            inner.sort();
            out.extend(inner);
        } else {
            bail!("{}: no such run folder", p.display());
        }
    }
    Ok(out)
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

/// Writes the report.
pub fn report(args: ReportArgs) -> Result<()> {
    let dirs = collect(&args.results)?;
    let runs: Vec<LoadedRun> = dirs
        .iter()
        .map(|d| {
            load_run(d, CRATE_VERSION).with_context(|| format!("cannot report {}", d.display()))
        })
        .collect::<Result<_>>()?;
    let groups = group_evals(&runs);
    if groups.is_empty() {
        bail!("the runs hold no evaluation records yet");
    }
    let k = runs.iter().map(|r| r.run.settings.num_envs as u64).min().unwrap_or(1);
    let max_resets =
        runs.iter().flat_map(|r| r.evals.iter().map(|e| e.total_resets)).max().unwrap_or(k);
    let budgets = budgets(k, max_resets);
    let rows = rows(&groups, &budgets);
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("cannot create {}", args.out.display()))?;
    let out = |name: &str| args.out.join(name);
    write_atomic(&out("table.md"), markdown(&rows, &budgets).as_bytes())?;
    write_atomic(&out("table.csv"), csv(&rows, &budgets).as_bytes())?;
    // One pair of plots per (task, split): lines are (regime, agent) groups.
    let mut panels: std::collections::BTreeMap<(String, String), _> = Default::default();
    for (key, g) in &groups {
        panels
            .entry((key.task.clone(), key.split.clone()))
            .or_insert_with(std::collections::BTreeMap::new)
            .insert(key.clone(), g.clone());
    }
    let mut figures = String::new();
    for ((task, split), panel) in &panels {
        let stem = |what: &str| format!("{what}_{task}_{split}");
        for (what, title, axis) in [
            ("success_vs_resets", "success versus resets", Axis::Resets),
            ("success_vs_steps", "success versus env steps", Axis::Steps),
        ] {
            let title = format!("{task} {split}: {title}");
            write_plot(&out(&stem(what)), &title, &series(panel, axis), axis)
                .map_err(anyhow::Error::msg)?;
        }
        figures.push_str(&format!(
            "### {task} {split}\n\n![success versus resets]({r}.png) ![success versus steps]({s}.png)\n\nSVG: [resets]({r}.svg), [steps]({s}.svg)\n\n",
            r = stem("success_vs_resets"),
            s = stem("success_vs_steps"),
        ));
    }
    let mut traces = String::new();
    for (dir, run) in dirs.iter().zip(&runs) {
        let phases: Vec<PhaseRecord> = read_jsonl(&dir.join(names::TRAIN))?;
        let trace = trace_of(&phases);
        if trace.measures.is_empty() {
            continue;
        }
        let stem = format!("trace_{}", run.run.run_id);
        let title = format!("{} · {} (env 0)", run.run.regime.name, run.run.agent.name);
        write_trace(&out(&stem), &title, &trace).map_err(anyhow::Error::msg)?;
        traces.push_str(&format!(
            "### {}

![measure trace]({stem}.png)

",
            run.run.run_id
        ));
    }
    if traces.is_empty() {
        traces = "No run logged measure values (only ours-* and probe-N regimes do).\n".into();
    }
    let index = format!(
        "# spp-bench report\n\n{} runs in {} groups (task, split, regime, agent); spp-bench {CRATE_VERSION}.\n\n\
         ## Curves\n\nMean over seeds with a min/max band (from 5 seeds: IQM with a 95 % bootstrap band).\n\n{}\
         ## Success at reset budgets\n\n{}\n[CSV](table.csv)\n\n\
         ## Detector diagnostics\n\nPrecision: share of the regime's resets made in a ground-truth irreversible state. \
         Recall: share of ground-truth irreversible phase ends followed by a reset.\n\n{}\n\
         ## Measure traces\n\nEach measure at env 0's failed phase ends; red lines are its resets.\n\n{}\n## Runs\n\n{}\n",
        runs.len(),
        groups.len(),
        figures,
        markdown(&rows, &budgets),
        diagnostics(&runs),
        traces,
        dirs.iter().map(|d| format!("- {}\n", display(d))).collect::<String>()
    );
    write_atomic(&out("index.md"), index.as_bytes())?;
    let mut t = Table::new();
    let mut header = vec!["split".to_string(), "regime".into(), "agent".into(), "seeds".into()];
    header.extend(budgets.iter().map(|b| format!("@ {b} resets")));
    header.push("final".into());
    t.load_preset(UTF8_FULL_CONDENSED).set_header(header);
    for r in &rows {
        let mut cells = vec![
            r.key.split.clone(),
            r.key.regime_label(),
            r.key.agent.clone(),
            r.final_success.map_or(0, |e| e.n).to_string(),
        ];
        cells.extend(r.at_budget.iter().map(|e| cell(e, 3)));
        cells.push(cell(&r.final_success, 3));
        t.add_row(cells);
    }
    println!("{t}\nreport: {}", display(&out("index.md")));
    Ok(())
}

fn display(p: &Path) -> String {
    p.display().to_string()
}
