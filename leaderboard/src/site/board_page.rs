//! The landing page: the leaderboard, one sortable table per (task, split, track), with
//! filters for task, track and regime, every entry linked to its page.

use std::collections::BTreeSet;

use super::html::{self, count, esc, slug, table, Cell};
use super::{Page, SiteInput};
use crate::entry::{agent_label, board_tables, regime_label, SCORE_DECADES};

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

/// `index.html`.
pub(crate) fn page(input: &SiteInput) -> Page {
    let tables = board_tables(&input.entries);
    let mut tasks = BTreeSet::new();
    let mut tracks = BTreeSet::new();
    let mut regimes = BTreeSet::new();
    for e in &input.entries {
        tasks.insert(e.task.clone());
        tracks.insert(e.track.clone());
        regimes.insert(e.regime.clone());
    }
    let mut body = format!(
        "<p class=\"lead\">{} entries over {} tables. <b>Score</b>: the area under success versus \
         log<sub>10</sub> resets from K to 10<sup>{}</sup> K resets, in [0, 1] (1: full success \
         from the first resets). <b>Pareto</b>: no other entry of the table has at most as many \
         final resets and at least as much final success. Click a column header to sort; the \
         filters hide what you do not need. Entries made under older semantics are labelled \
         and never compared as equals.</p>\n<div class=\"filters\">\n{}{}{}</div>\n",
        input.entries.len(),
        tables.len(),
        SCORE_DECADES,
        filter("task", "task", &tasks),
        filter("track", "track", &tracks),
        filter("regime", "regime", &regimes),
    );
    if tables.is_empty() {
        body.push_str("<p>No entries yet: <code>spp-bench submit</code> makes one.</p>\n");
    }
    let header =
        ["entry", "agent", "regime", "seeds", "score", "final success", "final resets", "Pareto"];
    for ((task, track, split), rows) in tables {
        let cells: Vec<(String, Vec<Cell>)> = rows
            .iter()
            .map(|(e, r, front)| {
                let link =
                    format!("<a href=\"entries/{}.html\">{}</a>", slug(&e.name), esc(&e.name));
                let attrs = format!(
                    " data-regime=\"{}\"{}",
                    esc(&e.regime),
                    if *front { " class=\"pareto\"" } else { "" }
                );
                let cells = vec![
                    Cell::Html(link, e.name.clone()),
                    Cell::Text(agent_label(e)),
                    Cell::Text(regime_label(e)),
                    Cell::Num(r.seeds.to_string(), r.seeds as f64),
                    Cell::Num(format!("{:.3}", r.score), r.score),
                    Cell::Num(format!("{:.3}", r.final_success), r.final_success),
                    Cell::Num(count(r.final_resets.round()), r.final_resets),
                    Cell::Text(if *front { "yes".into() } else { String::new() }),
                ];
                (attrs, cells)
            })
            .collect();
        body.push_str(&format!(
            "<section class=\"board\" data-task=\"{}\" data-track=\"{}\">\n<h2>{} · {} · {}</h2>\n{}\
             </section>\n",
            esc(&task),
            esc(&track),
            esc(&task),
            esc(&split),
            esc(&track),
            table(&header, &cells)
        ));
    }
    Page { path: "index.html".into(), html: html::page("Leaderboard", 0, &body) }
}
