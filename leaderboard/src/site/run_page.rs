//! Run pages: `runs.html` lists every run folder the site was given; `runs/<id>.html` shows one
//! run's settings, provenance, counters by reset cause, detector diagnostics, curves and
//! evaluation records, with links to its raw records.

use spp_benchmark::results::{RunRecord, RunStatus};

use super::chart::{self, Chart, XAxis};
use super::curves;
use super::html::{self, esc, facts, int, table, Cell};
use super::{Page, SiteInput, SiteRun};

fn status(r: &RunRecord) -> &'static str {
    if r.status == RunStatus::Complete {
        "complete"
    } else {
        "unfinished"
    }
}

/// Final success per split, `train 0.975 · pos-ood 0.955`.
fn finals(run: &SiteRun) -> String {
    let mut parts = Vec::new();
    for split in curves::splits_of(&[run]) {
        let last =
            run.loaded.evals.iter().filter(|e| e.split == split).max_by_key(|e| e.total_steps);
        if let Some(e) = last {
            parts.push(format!("{split} {:.3}", e.success_rate));
        }
    }
    parts.join(" · ")
}

/// `runs.html`.
pub(crate) fn index(input: &SiteInput, slugs: &[String]) -> Page {
    let rows: Vec<(String, Vec<Cell>)> = input
        .runs
        .iter()
        .zip(slugs)
        .map(|(run, slug)| {
            let r = &run.loaded.run;
            let link = format!("<a href=\"runs/{slug}.html\">{}</a>", esc(&r.run_id));
            let cells = vec![
                Cell::Html(link, r.run_id.clone()),
                Cell::Text(r.settings.task.to_string()),
                Cell::Text(r.regime.name.clone()),
                Cell::Text(r.agent.name.clone()),
                Cell::Num(r.settings.seed.to_string(), r.settings.seed as f64),
                Cell::Text(status(r).into()),
                Cell::Num(r.semantics_version.to_string(), f64::from(r.semantics_version)),
                Cell::Num(int(r.counters.env_steps), r.counters.env_steps as f64),
                Cell::Num(int(r.counters.resets), r.counters.resets as f64),
                Cell::Text(finals(run)),
            ];
            (format!(" data-regime=\"{}\"", esc(&r.regime.name)), cells)
        })
        .collect();
    let header = [
        "run",
        "task",
        "regime",
        "agent",
        "seed",
        "status",
        "semantics",
        "env steps",
        "resets",
        "final success",
    ];
    let body = format!(
        "<p class=\"lead\">{} run folders. Click a header to sort.</p>\n{}",
        input.runs.len(),
        table(&header, &rows)
    );
    Page { path: "runs.html".into(), html: html::page("Runs", 0, &body) }
}

fn settings(r: &RunRecord) -> String {
    let s = &r.settings;
    let options: Vec<String> = s.options.iter().map(|(k, v)| format!("{k}={v}")).collect();
    facts(&[
        ("task", s.task.to_string()),
        ("track", r.track.clone()),
        (
            "agent",
            format!("{}{}", r.agent.name, if r.privileged_agent { " (privileged)" } else { "" }),
        ),
        ("regime", r.regime.name.clone()),
        ("regime parameters", r.regime.params.to_string()),
        ("seed", s.seed.to_string()),
        ("training envs K", s.num_envs.to_string()),
        ("train split", s.train_split.clone()),
        ("eval splits", s.eval_splits.join(", ")),
        ("train steps", int(s.train_steps)),
        ("eval every", int(s.eval_every)),
        ("eval episodes", s.eval_episodes.map_or("the split's own".into(), |n| n.to_string())),
        ("observation mode", s.obs_mode.to_string()),
        ("greedy evaluation", s.greedy.to_string()),
        ("task options", if options.is_empty() { "defaults".into() } else { options.join(", ") }),
        ("agent settings", s.agent_config.clone().unwrap_or_else(|| "defaults".into())),
    ])
}

fn provenance(r: &RunRecord) -> String {
    let p = &r.provenance;
    let commits = if r.commits.is_empty() { vec![p.git_commit.clone()] } else { r.commits.clone() };
    let rows = [
        ("status", status(r).to_string()),
        ("semantics version", r.semantics_version.to_string()),
        ("task version", p.task.to_string()),
        ("spp-bench", p.crate_version.clone()),
        ("commits", commits.join(", ")),
        ("platform", p.platform.clone()),
        ("CPUs", if r.cpus.is_empty() { "not recorded".into() } else { r.cpus.join(", ") }),
        ("driver", r.driver.clone().unwrap_or_else(|| "spp-bench CLI".into())),
    ];
    let sim: Vec<(String, String)> =
        p.simulator.iter().map(|(k, v)| (k.clone(), v.clone())).collect();
    let mut s = facts(&rows);
    if !sim.is_empty() {
        let sim_rows: Vec<(&str, String)> =
            sim.iter().map(|(k, v)| (k.as_str(), v.clone())).collect();
        s.push_str("<h3>Simulator</h3>\n");
        s.push_str(&facts(&sim_rows));
    }
    s
}

fn counters(r: &RunRecord) -> String {
    let c = &r.counters;
    let by = &c.resets_by_cause;
    let d = &c.detector;
    let pct = |v: Option<f64>| v.map_or("-".to_string(), |x| format!("{:.1} %", 100.0 * x));
    let mut s = facts(&[
        ("env steps", int(c.env_steps)),
        ("resets, all causes", int(c.resets)),
        ("initial resets", int(by.initial)),
        ("regime resets", int(by.regime)),
        ("agent-requested resets", int(by.agent)),
        ("ground-truth resets", int(by.ground_truth)),
        ("phases", int(c.phases)),
        ("failed actions", int(c.failed_actions)),
        ("simulation faults", int(c.faults)),
        ("steps in ground-truth irreversible states", int(c.ground_truth_irreversible_steps)),
    ]);
    s.push_str("<h3>Detector</h3>\n");
    s.push_str(&facts(&[
        ("precision (regime resets made in a ground-truth irreversible state)", pct(d.precision())),
        ("recall (ground-truth irreversible phase ends followed by a reset)", pct(d.recall())),
        (
            "mean steps stuck before a reset",
            d.mean_steps_before_reset().map_or("-".into(), |x| format!("{x:.1}")),
        ),
    ]));
    s
}

fn evals(run: &SiteRun) -> String {
    let mut evals: Vec<_> = run.loaded.evals.iter().collect();
    evals.sort_by(|a, b| a.split.cmp(&b.split).then(a.total_steps.cmp(&b.total_steps)));
    let rows: Vec<(String, Vec<Cell>)> = evals
        .iter()
        .map(|e| {
            let cells = vec![
                Cell::Text(e.split.clone()),
                Cell::Num(e.checkpoint.to_string(), e.checkpoint as f64),
                Cell::Num(int(e.total_steps), e.total_steps as f64),
                Cell::Num(int(e.total_resets), e.total_resets as f64),
                Cell::Num(format!("{:.3}", e.success_rate), e.success_rate),
                Cell::Text(format!("[{:.3}, {:.3}]", e.success_ci95.0, e.success_ci95.1)),
                Cell::Num(format!("{} / {}", e.successes, e.episodes), f64::from(e.successes)),
                Cell::Num(format!("{:.1}", e.mean_length), e.mean_length),
            ];
            (String::new(), cells)
        })
        .collect();
    let header =
        ["split", "checkpoint", "env steps", "resets", "success", "95 % CI", "successes", "length"];
    table(&header, &rows)
}

/// `runs/<slug>.html`.
pub(crate) fn page(run: &SiteRun, slug: &str, input: &SiteInput) -> Page {
    let r = &run.loaded.run;
    let mut body = format!(
        "<p>Folder <code>{}</code>. Raw records: <a href=\"../raw/{slug}/run.json\">run.json</a>, \
         <a href=\"../raw/{slug}/eval.jsonl\">eval.jsonl</a> (the phase log \
         <code>train.jsonl</code> stays in the folder).",
        esc(&run.dir.display().to_string())
    );
    if let Some(file) = super::task_page::page_of_task(&r.settings.task.to_string(), input) {
        body.push_str(&format!(" <a href=\"../{file}\">About the task</a>."));
    }
    body.push_str("</p>\n<h2>Curves</h2>\n");
    for split in curves::splits_of(&[run]) {
        body.push_str(&format!("<h3>{}</h3>\n<div class=\"charts\">\n", esc(&split)));
        for (axis, what) in [(XAxis::Resets, "resets"), (XAxis::Steps, "env steps")] {
            if let Some(line) = curves::line(&[run], &split, &r.run_id, axis) {
                let title = format!("{} {split}: success versus {what}", r.run_id);
                body.push_str(&chart::render(&Chart { title, axis, lines: vec![line] }));
            }
        }
        body.push_str("</div>\n");
    }
    body.push_str("<h2>Settings</h2>\n");
    body.push_str(&settings(r));
    body.push_str("<h2>Provenance</h2>\n");
    body.push_str(&provenance(r));
    body.push_str("<h2>Counters</h2>\n");
    body.push_str(&counters(r));
    body.push_str("<h2>Evaluations</h2>\n");
    body.push_str(&evals(run));
    body.push_str("<h2>Command lines</h2>\n<ul class=\"commands\">\n");
    for c in &r.command_lines {
        body.push_str(&format!("<li><code>{}</code></li>\n", esc(&c.join(" "))));
    }
    body.push_str("</ul>\n");
    Page {
        path: format!("runs/{slug}.html"),
        html: html::page(&format!("Run {}", r.run_id), 1, &body),
    }
}
