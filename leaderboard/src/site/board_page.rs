//! The landing page: the leaderboard, one sortable table per (task, split, track, semantics),
//! the paper's current tasks first and open; tutorial tasks and superseded tables folded away
//! (one click opens them). Filters for task, track and regime; every entry linked to its page
//! and every table with two or more entries to its comparison chart.

use std::collections::BTreeSet;

use super::compare_page;
use super::html::{self, count, esc, slug, table, Cell};
use super::{Page, SiteInput};
use crate::board::{board_tables, BoardRow, BoardTable, Standing, PARETO_MEANING};
use crate::entry::{agent_label, regime_label, SCORE_DECADES};

fn filter(name: &str, label: &str, values: &BTreeSet<String>) -> String {
    let mut s = format!(
        "<label>{} <select data-filter=\"{name}\"><option value=\"\">all</option>",
        esc(label)
    );
    for v in values {
        s.push_str(&format!("<option value=\"{0}\">{0}</option>", esc(v)));
    }
    s.push_str("</select></label>\n");
    s
}

/// The columns of a board row (the board's tables and the comparison pages).
pub(crate) const ROW_HEADER: [&str; 8] =
    ["entry", "agent", "regime", "seeds", "score", "final success", "final resets", "Pareto"];

/// The cells of a board row; `up` is the path from the page to the site root.
pub(crate) fn row_cells(row: &BoardRow<'_>, up: &str) -> Vec<Cell> {
    let (e, r, front) = row;
    let link = format!("<a href=\"{up}entries/{}.html\">{}</a>", slug(&e.name), esc(&e.name));
    vec![
        Cell::Html(link, e.name.clone()),
        Cell::Text(agent_label(e)),
        Cell::Text(regime_label(e)),
        Cell::Num(r.seeds.to_string(), r.seeds as f64),
        Cell::Num(format!("{:.3}", r.score), r.score),
        Cell::Num(format!("{:.3}", r.final_success), r.final_success),
        Cell::Num(count(r.final_resets.round()), r.final_resets),
        Cell::Text(if *front { "yes".into() } else { String::new() }),
    ]
}

/// One table of the board, in its `<section>`.
fn section(t: &BoardTable<'_>) -> String {
    let cells: Vec<(String, Vec<Cell>)> = t
        .rows
        .iter()
        .map(|row| {
            let (e, _, front) = row;
            let attrs = format!(
                " data-regime=\"{}\"{}",
                esc(&e.regime),
                if *front { " class=\"pareto\"" } else { "" }
            );
            (attrs, row_cells(row, ""))
        })
        .collect();
    let mut s = format!(
        "<section class=\"board\" data-task=\"{}\" data-track=\"{}\" data-table=\"{}\">\n<h2>{}</h2>\n",
        esc(&t.task),
        esc(&t.track),
        esc(&t.key()),
        esc(&t.title()),
    );
    if let Standing::Superseded(why) = &t.standing {
        s.push_str(&format!("<p class=\"superseded\">Superseded: {}.</p>\n", esc(why)));
    }
    if let Some(path) = compare_page::path_of(t) {
        s.push_str(&format!(
            "<p class=\"compare\"><a href=\"{path}\">Compare these {} entries on one chart</a> \
             (success against resets and against steps)</p>\n",
            t.rows.len()
        ));
    }
    s.push_str(&table(&ROW_HEADER, &cells));
    s.push_str("</section>\n");
    s
}

/// `index.html`.
pub(crate) fn page(input: &SiteInput) -> Page {
    let tables = board_tables(&input.entries, &input.board_tasks);
    let mut tasks = BTreeSet::new();
    let mut tracks = BTreeSet::new();
    let mut regimes = BTreeSet::new();
    for e in &input.entries {
        tasks.insert(e.task.clone());
        tracks.insert(e.track.clone());
        regimes.insert(e.regime.clone());
    }
    let mut body = format!(
        "<p class=\"lead\">{} entries over {} tables: the paper's tasks at their current \
         versions and semantics first; tutorial tasks and superseded tables (older task \
         versions or semantics, never compared with the current ones) are folded away below. \
         <b>Score</b>: the area under success versus log<sub>10</sub> resets from K to \
         10<sup>{}</sup> K resets, in [0, 1] (1: full success from the first resets). \
         <b>{}</b>. Click a column header to sort; the filters hide what you do not need.</p>\n\
         <div class=\"filters\">\n{}{}{}</div>\n",
        input.entries.len(),
        tables.len(),
        SCORE_DECADES,
        esc(PARETO_MEANING),
        filter("task", "task", &tasks),
        filter("track", "track", &tracks),
        filter("regime", "regime", &regimes),
    );
    if tables.is_empty() {
        body.push_str("<p>No entries yet: <code>spp-bench submit</code> makes one.</p>\n");
    }
    let mut i = 0;
    while i < tables.len() {
        let group = tables[i].standing.group();
        let end = tables[i..]
            .iter()
            .position(|t| t.standing.group() != group)
            .map_or(tables.len(), |n| i + n);
        let sections: String = tables[i..end].iter().map(section).collect();
        if tables[i].standing == Standing::Current {
            body.push_str(&sections);
        } else {
            let kind =
                if tables[i].standing == Standing::Tutorial { "tutorial" } else { "superseded" };
            body.push_str(&format!(
                "<details class=\"fold\" data-group=\"{kind}\">\n<summary>{} ({} tables)</summary>\n{sections}</details>\n",
                esc(group),
                end - i
            ));
        }
        i = end;
    }
    Page { path: "index.html".into(), html: html::page("Leaderboard", 0, &body) }
}
