//! The committed leaderboard: its Markdown is what `spp-bench leaderboard` makes from the
//! committed entries, no table of it mixes semantics versions, entries of older semantics are
//! labelled, and every committed run record an entry may hold is in its entry.

use crate::common;

use std::fs;
use std::path::{Path, PathBuf};

use common::{bench, stderr, stdout};
use spp_benchmark::results::SEMANTICS_VERSION;

fn repo() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn entry_files() -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = fs::read_dir(repo().join("leaderboard/entries"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "json"))
        .collect();
    files.sort();
    files
}

#[test]
fn the_committed_board_is_the_one_its_entries_make() {
    let entries = repo().join("leaderboard/entries");
    let o = bench(&["leaderboard", "--entries", entries.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let committed = fs::read_to_string(repo().join("leaderboard/LEADERBOARD.md")).unwrap();
    assert!(
        stdout(&o) == committed,
        "leaderboard/LEADERBOARD.md is stale: regenerate it with \
         `spp-bench leaderboard --out leaderboard/LEADERBOARD.md`"
    );
}

#[test]
fn no_board_table_mixes_semantics_and_older_entries_are_labelled() {
    let files = entry_files();
    assert!(files.len() >= 20, "only {} entries found", files.len());
    let board = fs::read_to_string(repo().join("leaderboard/LEADERBOARD.md")).unwrap();
    // (task, track, split) -> the semantics versions of its entries.
    let mut tables: std::collections::BTreeMap<(String, String, String), Vec<(u64, String)>> =
        Default::default();
    for p in &files {
        let v: serde_json::Value = serde_json::from_str(&fs::read_to_string(p).unwrap())
            .unwrap_or_else(|e| panic!("{}: {e}", p.display()));
        // Entries made before the field existed are semantics v1.
        let version = v.get("semantics_version").and_then(|x| x.as_u64()).unwrap_or(1);
        let name = v["name"].as_str().unwrap().to_string();
        if version != u64::from(SEMANTICS_VERSION) {
            let label = format!("| {name} | ");
            let row = board.lines().find(|l| l.starts_with(&label)).unwrap_or_else(|| {
                panic!("entry {name} is not on the board");
            });
            assert!(
                row.contains(&format!("[semantics v{version}]")),
                "entry {name} (semantics v{version}) is not labelled on the board: {row}"
            );
        }
        for split in v["splits"].as_object().unwrap().keys() {
            let key = (
                v["task"].as_str().unwrap().to_string(),
                v["track"].as_str().unwrap().to_string(),
                split.clone(),
            );
            tables.entry(key).or_default().push((version, name.clone()));
        }
    }
    for (key, entries) in &tables {
        let first = entries[0].0;
        assert!(
            entries.iter().all(|(v, _)| *v == first),
            "board table {key:?} mixes semantics versions: {entries:?}"
        );
    }
    // The current task versions' tables hold only current-semantics entries.
    for task in ["spp-v2", "sawyer-peg-v3"] {
        for ((t, _, _), entries) in &tables {
            if t == task {
                assert!(entries.iter().all(|(v, _)| *v == u64::from(SEMANTICS_VERSION)));
            }
        }
    }
}

/// The committed run folders under `root` (each with a `run.json`).
fn run_folders(root: &Path) -> Vec<PathBuf> {
    let mut dirs: Vec<PathBuf> = fs::read_dir(root)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.join("run.json").is_file())
        .collect();
    dirs.sort();
    dirs
}

/// The command lines of a run as entries keep them (one string each).
fn command_lines(run: &serde_json::Value) -> Vec<String> {
    run["command_lines"]
        .as_array()
        .map(|cs| {
            cs.iter()
                .map(|c| {
                    let words: Vec<&str> =
                        c.as_array().unwrap().iter().map(|w| w.as_str().unwrap()).collect();
                    words.join(" ")
                })
                .collect()
        })
        .unwrap_or_default()
}

#[test]
fn every_committed_claim_and_reference_record_an_entry_may_hold_is_in_its_entry() {
    let registry = spp_runner::Registry::load().unwrap();
    let entries: Vec<serde_json::Value> = entry_files()
        .iter()
        .map(|p| serde_json::from_str(&fs::read_to_string(p).unwrap()).unwrap())
        .collect();
    let roots = [
        "docs/claims/v3/runs",
        "docs/claims/visual/runs",
        "docs/claims/runs",
        "docs/reference/runs",
        "docs/sawyer-peg/runs",
    ];
    let mut checked = 0;
    let mut missing = Vec::new();
    for root in roots {
        for dir in run_folders(&repo().join(root)) {
            let run: serde_json::Value =
                serde_json::from_str(&fs::read_to_string(dir.join("run.json")).unwrap()).unwrap();
            if run["status"] != "complete" {
                continue;
            }
            // Only runs `submit` takes: the task's official evaluation on every line.
            let task = &run["settings"]["task"];
            let name = task["name"].as_str().unwrap();
            let Ok(factory) = registry.task(name) else { continue };
            let evals = fs::read_to_string(dir.join("eval.jsonl")).unwrap();
            let official = evals.lines().filter(|l| !l.trim().is_empty()).all(|l| {
                let e: serde_json::Value = serde_json::from_str(l).unwrap();
                factory
                    .split(e["split"].as_str().unwrap())
                    .is_ok_and(|s| u64::from(s.episodes) == e["episodes"].as_u64().unwrap())
            });
            if !official {
                continue;
            }
            let id = format!("{name}-v{}", task["version"]);
            let lines = command_lines(&run);
            let holds = |e: &serde_json::Value| {
                e["task"] == id.as_str()
                    && e["track"] == run["track"]
                    && e["agent"] == run["agent"]["name"]
                    && e["regime"] == run["regime"]["name"]
                    && !lines.is_empty()
                    && lines
                        .iter()
                        .all(|l| e["commands"].as_array().unwrap().iter().any(|c| c == l.as_str()))
            };
            checked += 1;
            if !entries.iter().any(holds) {
                missing.push(dir.strip_prefix(repo()).unwrap().display().to_string());
            }
        }
    }
    assert!(checked >= 40, "only {checked} committed runs checked");
    assert!(
        missing.is_empty(),
        "committed runs missing from their leaderboard entry (run scripts/reference-entries): {}",
        missing.join(", ")
    );
}
