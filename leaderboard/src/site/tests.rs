//! The site's generator over committed records: the pages hold the records' values, every
//! link resolves, and a failed build leaves the previous site as it was.

use std::path::{Path, PathBuf};

use super::*;
use crate::board::registry_order;
use crate::entries_dir::read_entries;
use crate::entry::Entry;
use crate::load_run;

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// Two committed entries and one committed run of the first.
fn fixture() -> SiteInput {
    let entries: Vec<Entry> = read_entries(&repo().join("leaderboard/entries"))
        .unwrap()
        .into_iter()
        .filter(|e| e.name == "line-oracle-episodic" || e.name == "line-random-episodic")
        .collect();
    assert_eq!(entries.len(), 2);
    let dir = repo().join("docs/reference/runs/line-oracle-episodic-short-s1");
    let loaded = load_run(&dir, env!("CARGO_PKG_VERSION")).unwrap();
    let view = Media { file: "line-v1/far-view.png".into(), alt: "far".into(), bytes: vec![1, 2] };
    let task = TaskInfo {
        id: "line-v1".into(),
        name: "line".into(),
        description: "A point on a line".into(),
        protocol: vec![("training envs K".into(), "4".into())],
        splits: vec![SplitInfo {
            name: "far".into(),
            role: "eval".into(),
            episodes: 20,
            description: "far goals".into(),
            prompt: None,
            views: vec![view],
            strip: None,
            strip_caption: String::new(),
        }],
    };
    SiteInput {
        entries,
        runs: vec![SiteRun { dir, loaded }],
        tasks: vec![task],
        board_tasks: registry_order(),
        crate_version: env!("CARGO_PKG_VERSION").into(),
    }
}

fn read(root: &Path, rel: &str) -> String {
    std::fs::read_to_string(root.join(rel)).unwrap()
}

#[test]
fn the_pages_show_the_records_values_and_every_link_resolves() {
    let input = fixture();
    let out = tempfile::tempdir().unwrap();
    let site = out.path().join("site");
    let written = write_site(&input, &site).unwrap();
    assert!(broken_links(&site).unwrap().is_empty());
    let board = read(&site, "index.html");
    for e in &input.entries {
        for r in e.splits.values() {
            assert!(board.contains(&format!("{:.3}", r.score)), "score of {}", e.name);
            assert!(board.contains(&format!("data-v=\"{}\"", r.final_success)));
        }
        assert!(board.contains(&format!("href=\"entries/{}.html\"", e.name)));
    }
    assert!(board.contains("<select data-filter=\"regime\">"));
    let run = &input.runs[0].loaded;
    let page = read(&site, &format!("runs/{}.html", run.run.run_id));
    assert!(page.contains(&html::int(run.run.counters.resets)));
    for e in &run.evals {
        assert!(page.contains(&format!("{:.3}", e.success_rate)));
        assert!(page.contains(&html::int(e.total_steps)));
    }
    assert!(page.contains("<svg"));
    assert_eq!(read(&site, &format!("raw/{}/run.json", run.run.run_id)).len() as u64, {
        std::fs::metadata(input.runs[0].dir.join("run.json")).unwrap().len()
    });
    // The entry made from the run draws the run's seed on hover and links it.
    let entry = read(&site, "entries/line-oracle-episodic.html");
    assert!(entry.contains(&format!("href=\"../runs/{}.html\"", run.run.run_id)));
    assert!(entry.contains("About the task"));
    let other = read(&site, "entries/line-random-episodic.html");
    assert!(other.contains("not given this entry's run folders"));
    let task = read(&site, "tasks/line.html");
    assert!(task.contains("src=\"../media/line-v1/far-view.png\""));
    assert!(written.files.iter().any(|(p, n)| p == Path::new("assets/site.js") && *n > 0));
}

#[test]
fn a_failed_build_leaves_the_previous_site_and_no_temporary_folder() {
    let mut input = fixture();
    let out = tempfile::tempdir().unwrap();
    let site = out.path().join("site");
    write_site(&input, &site).unwrap();
    let before = read(&site, "index.html");
    let copy = input.entries[0].clone();
    input.entries.push(copy);
    let err = write_site(&input, &site).unwrap_err();
    assert!(err.to_string().contains("entry name `line-oracle-episodic` appears twice"), "{err}");
    assert_eq!(read(&site, "index.html"), before);
    let left: Vec<_> =
        std::fs::read_dir(out.path()).unwrap().map(|e| e.unwrap().file_name()).collect();
    assert_eq!(left, ["site"]);
}

#[test]
fn the_board_opens_on_a_current_paper_task_and_folds_tutorials_and_superseded_tables() {
    let mut input = fixture();
    input.entries = read_entries(&repo().join("leaderboard/entries")).unwrap();
    let out = tempfile::tempdir().unwrap();
    let site = out.path().join("site");
    write_site(&input, &site).unwrap();
    let board = read(&site, "index.html");
    let first_fold = board.find("<details class=\"fold\"").unwrap();
    let first_table = board.find("<section class=\"board\"").unwrap();
    assert!(first_table < first_fold);
    let current = &board[first_table..first_fold];
    assert!(
        current.starts_with("<section class=\"board\" data-task=\"spp-v2\""),
        "{}",
        &current[..200]
    );
    assert!(!current.contains("data-task=\"line-v1\""), "the line world is a tutorial");
    assert!(!current.contains("· semantics v"), "superseded tables are folded");
    let tutorial = board.find("<details class=\"fold\" data-group=\"tutorial\">").unwrap();
    let superseded = board.find("<details class=\"fold\" data-group=\"superseded\">").unwrap();
    assert!(tutorial < superseded);
    assert!(board[superseded..].contains("semantics v2, superseded by v3."));
    assert!(board[superseded..].contains("Superseded: spp-v1, superseded by spp-v2"));
    // Nothing with final success 0 is marked Pareto, on any table.
    for row in board.split("<tr").filter(|r| r.contains("class=\"pareto\"")) {
        let success = row.split("data-num=\"1\">").nth(3).unwrap();
        assert!(!success.starts_with("0.000<"), "{row}");
    }
    assert!(board.contains("an entry whose final success is 0 is never marked"));
}

#[test]
fn a_table_with_two_entries_gets_a_comparison_page_with_one_toggled_series_per_entry() {
    let input = fixture();
    let out = tempfile::tempdir().unwrap();
    let site = out.path().join("site");
    let written = write_site(&input, &site).unwrap();
    let v = spp_benchmark::results::SEMANTICS_VERSION;
    let page = format!("compare/line-v1.state_custom.far.v{v}.html");
    assert!(written.files.iter().any(|(p, _)| p == Path::new(&page)), "{:?}", written.files);
    let board = read(&site, "index.html");
    assert!(board.contains(&format!("href=\"{page}\"")));
    let html = read(&site, &page);
    for e in &input.entries {
        let series = format!("<g class=\"series\" data-label=\"{}\">", e.name);
        // One series per entry in the chart against resets; the oracle's runs were given, so
        // it is in the chart against steps too, and the random agent's absence is said.
        let n = html.matches(&series).count();
        assert_eq!(n, if e.name == "line-oracle-episodic" { 2 } else { 1 }, "{}", e.name);
        assert!(html.contains(&format!("data-series=\"{}\"", e.name)));
        assert!(html.contains(&format!("href=\"../entries/{}.html\"", e.name)));
    }
    assert!(html.contains("Not in the chart against env steps (the site was not given their run folders): line-random-episodic."));
}
