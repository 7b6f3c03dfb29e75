//! An entry's page: its facts, its numbers per split, and its curves: from the entry's own
//! runs when the site was given them (every seed on hover), else from the entry's mean curve.

use super::chart::{self, Chart, XAxis};
use super::curves;
use super::html::{self, count, esc, facts, int, slug, table, Cell};
use super::{Page, SiteInput, SiteRun};
use crate::entry::{agent_label, regime_label, Entry};

/// The runs an entry was made from: same task, agent and regime, and every command line of the
/// run among the entry's commands.
pub(crate) fn runs_of<'a>(entry: &Entry, input: &'a SiteInput) -> Vec<(usize, &'a SiteRun)> {
    input
        .runs
        .iter()
        .enumerate()
        .filter(|(_, r)| {
            let run = &r.loaded.run;
            run.settings.task.to_string() == entry.task
                && run.agent.name == entry.agent
                && run.regime.name == entry.regime
                && run.track == entry.track
                && !run.command_lines.is_empty()
                && run.command_lines.iter().all(|c| entry.commands.contains(&c.join(" ")))
        })
        .collect()
}

/// The entry's runs (linked, with seed, resets and steps) and the commands that made it.
fn runs_and_commands(entry: &Entry, runs: &[(usize, &SiteRun)], slugs: &[String]) -> String {
    let mut body = String::new();
    if !runs.is_empty() {
        body.push_str("<h2>Runs</h2>\n<ul>\n");
        for (i, r) in runs {
            body.push_str(&format!(
                "<li><a href=\"../runs/{}.html\">{}</a> (seed {}, {} resets, {} steps)</li>\n",
                slugs[*i],
                esc(&r.loaded.run.run_id),
                r.loaded.run.settings.seed,
                int(r.loaded.run.counters.resets),
                int(r.loaded.run.counters.env_steps)
            ));
        }
        body.push_str("</ul>\n");
    }
    body.push_str("<h2>Commands</h2>\n<ul class=\"commands\">\n");
    for c in &entry.commands {
        body.push_str(&format!("<li><code>{}</code></li>\n", esc(c)));
    }
    body.push_str("</ul>\n");
    body
}

/// `entries/<name>.html`.
pub(crate) fn page(entry: &Entry, input: &SiteInput, slugs: &[String]) -> Page {
    let runs = runs_of(entry, input);
    let run_refs: Vec<&SiteRun> = runs.iter().map(|(_, r)| *r).collect();
    let mut body = facts(&[
        ("task", entry.task.clone()),
        ("track", entry.track.clone()),
        ("agent", agent_label(entry)),
        ("regime", regime_label(entry)),
        ("training envs K", entry.num_envs.to_string()),
        ("semantics version", entry.semantics_version.to_string()),
        ("produced by", entry.produced_by.clone()),
    ]);
    let about = match super::task_page::page_of_task(&entry.task, input) {
        Some(file) => format!("<a href=\"../{file}\">About the task</a> · "),
        None => String::new(),
    };
    body.push_str(&format!(
        "<p>{about}<a href=\"../index.html\">Back to the leaderboard</a></p>\n\
         <h2>Results per split</h2>\n"
    ));
    let rows: Vec<(String, Vec<Cell>)> = entry
        .splits
        .iter()
        .map(|(split, r)| {
            let cells = vec![
                Cell::Text(split.clone()),
                Cell::Num(r.seeds.to_string(), r.seeds as f64),
                Cell::Num(format!("{:.3}", r.score), r.score),
                Cell::Num(format!("{:.3}", r.final_success), r.final_success),
                Cell::Num(count(r.final_resets), r.final_resets),
            ];
            (String::new(), cells)
        })
        .collect();
    body.push_str(&table(&["split", "seeds", "score", "final success", "final resets"], &rows));
    body.push_str("<h2>Curves</h2>\n");
    if run_refs.is_empty() {
        body.push_str(
            "<p>The site was not given this entry's run folders: the curves are the entry's \
             mean over seeds (pass the runs with <code>--runs</code> to see every seed).</p>\n",
        );
    } else {
        body.push_str(
            "<p>The line is the estimate over seeds, the band its interval; hover a dot for the \
             exact numbers of a checkpoint, a ring for one seed's.</p>\n",
        );
    }
    for split in entry.splits.keys() {
        body.push_str(&format!("<h3>{}</h3>\n<div class=\"charts\">\n", esc(split)));
        for (axis, what) in [(XAxis::Resets, "resets"), (XAxis::Steps, "env steps")] {
            let line = if run_refs.is_empty() {
                (axis == XAxis::Resets).then(|| curves::entry_mean_line(entry, split)).flatten()
            } else {
                curves::line(&run_refs, split, &entry.name, axis)
            };
            if let Some(line) = line {
                let title = format!("{} {split}: success versus {what}", entry.name);
                body.push_str(&chart::render(&Chart { title, axis, lines: vec![line] }));
            }
        }
        body.push_str("</div>\n");
    }
    body.push_str(&runs_and_commands(entry, &runs, slugs));
    Page {
        path: format!("entries/{}.html", slug(&entry.name)),
        html: html::page(&format!("Entry {}", entry.name), 1, &body),
    }
}
