//! A comparison page per board table with two or more entries: one line and band per entry
//! against resets (log scale) and against env steps, the same estimates as `report` and the
//! entry pages; the legend toggles entries, every dot gives its numbers on hover. This is the
//! paper's central figure, drawn from the committed records.

use super::board_page::{row_cells, ROW_HEADER};
use super::chart::{self, Chart, XAxis};
use super::curves;
use super::entry_page::runs_of;
use super::html::{self, esc, table, Cell};
use super::{Page, SiteInput, SiteRun};
use crate::board::{board_tables, BoardTable, Standing};

/// The comparison page of table `t` (relative to the site root), if it has one (two or more
/// entries).
pub(crate) fn path_of(t: &BoardTable<'_>) -> Option<String> {
    (t.rows.len() >= 2).then(|| format!("compare/{}.html", t.key()))
}

/// The lines of the table's entries on one axis, and the entries that have none there (no
/// runs given: entries keep their mean curve against resets, not against steps).
fn lines(t: &BoardTable<'_>, input: &SiteInput, axis: XAxis) -> (Vec<chart::Line>, Vec<String>) {
    let mut out = Vec::new();
    let mut missing = Vec::new();
    for (e, _, _) in &t.rows {
        let runs: Vec<&SiteRun> = runs_of(e, input).into_iter().map(|(_, r)| r).collect();
        let line = if runs.is_empty() {
            (axis == XAxis::Resets).then(|| curves::entry_mean_line(e, &t.split)).flatten()
        } else {
            // The estimate only: each seed's rings are on the entry's own page.
            curves::line(&runs, &t.split, &e.name, axis).map(|mut l| {
                l.seeds.clear();
                l
            })
        };
        match line {
            Some(l) => out.push(l),
            None => missing.push(e.name.clone()),
        }
    }
    (out, missing)
}

fn page(t: &BoardTable<'_>, path: String, input: &SiteInput) -> Page {
    let mut body = format!(
        "<p class=\"lead\">One line per entry of the board's table <b>{}</b>: the estimate over \
         the entry's seeds at each checkpoint (mean with min to max over fewer than 5 seeds, \
         the IQM with its 95 % bootstrap interval from 5; one seed: its Wilson 95 % interval), \
         placed at the seeds' mean resets or steps. Click a name in a legend to hide or show \
         that entry in both charts; hover a dot for its numbers.</p>\n\
         <p><a href=\"../index.html\">Back to the leaderboard</a></p>\n",
        esc(&t.title())
    );
    if let Standing::Superseded(why) = &t.standing {
        body.push_str(&format!("<p class=\"superseded\">Superseded: {}.</p>\n", esc(why)));
    }
    body.push_str("<div class=\"charts\">\n");
    let mut notes = Vec::new();
    for (axis, what) in [(XAxis::Resets, "resets"), (XAxis::Steps, "env steps")] {
        let (lines, missing) = lines(t, input, axis);
        if !missing.is_empty() {
            notes.push(format!(
                "Not in the chart against {what} (the site was not given their run folders): {}.",
                missing.join(", ")
            ));
        }
        if !lines.is_empty() {
            let title = format!("{}: success versus {what}", t.title());
            body.push_str(&chart::render(&Chart { title, axis, lines }));
        }
    }
    body.push_str("</div>\n");
    for n in notes {
        body.push_str(&format!("<p class=\"superseded\">{}</p>\n", esc(&n)));
    }
    let rows: Vec<(String, Vec<Cell>)> =
        t.rows.iter().map(|row| (String::new(), row_cells(row, "../"))).collect();
    body.push_str(&table(&ROW_HEADER, &rows));
    Page { path, html: html::page(&format!("Compare: {}", t.title()), 1, &body) }
}

/// Every comparison page of the board.
pub(crate) fn pages(input: &SiteInput) -> Vec<Page> {
    board_tables(&input.entries, &input.board_tasks)
        .iter()
        .filter_map(|t| path_of(t).map(|path| page(t, path, input)))
        .collect()
}
