//! The site's generator over committed records: the pages hold the records' values, every
//! link resolves, and a failed build leaves the previous site as it was.

use std::path::{Path, PathBuf};

use super::*;
use crate::entries_dir::read_entries;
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
