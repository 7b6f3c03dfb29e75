//! The committed leaderboard: its Markdown is what `spp-bench leaderboard` makes from the
//! committed entries, and every reference entry was made under the current semantics.

mod common;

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
fn every_committed_entry_is_made_under_the_current_semantics() {
    let files = entry_files();
    assert!(files.len() >= 20, "only {} entries found", files.len());
    let stale: Vec<String> = files
        .iter()
        .filter_map(|p| {
            let v: serde_json::Value = serde_json::from_str(&fs::read_to_string(p).unwrap())
                .unwrap_or_else(|e| panic!("{}: {e}", p.display()));
            // Entries made before the field existed are semantics v1.
            let version = v.get("semantics_version").and_then(|x| x.as_u64()).unwrap_or(1);
            (version != u64::from(SEMANTICS_VERSION))
                .then(|| format!("{} (v{version})", p.file_name().unwrap().to_string_lossy()))
        })
        .collect();
    assert!(
        stale.is_empty(),
        "reference entries of older semantics (re-make them with scripts/reference-runs or \
         scripts/claim-runs, then `spp-bench submit ... --force`): {stale:?}"
    );
}
