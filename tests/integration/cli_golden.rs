//! The CLI's results do not change when the harness is refactored: each command in
//! `tests/golden/<run>/command.txt` must reproduce the committed `train.jsonl` and
//! `eval.jsonl` byte for byte, and `run.json` except its time stamps, command lines and git
//! commit. The records were made by the trainer before its lockstep core was factored out.

use crate::common;

use std::fs;
use std::path::Path;

use common::{bench, stderr};

fn normalised_run_json(path: &Path) -> serde_json::Value {
    let mut v: serde_json::Value = serde_json::from_slice(&fs::read(path).unwrap()).unwrap();
    let o = v.as_object_mut().unwrap();
    for key in ["started_at", "finished_at", "command_lines", "commits", "cpus"] {
        o.remove(key);
    }
    o["provenance"].as_object_mut().unwrap().remove("git_commit");
    v
}

fn check(run: &str) {
    let golden = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden").join(run);
    let command = fs::read_to_string(golden.join("command.txt")).unwrap();
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    let args: Vec<String> = command
        .split_whitespace()
        .map(|a| if a == "out" { out.display().to_string() } else { a.to_string() })
        .collect();
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let o = bench(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    let made = out.join(run);
    for file in ["train.jsonl", "eval.jsonl"] {
        let want = fs::read(golden.join(file)).unwrap();
        let got = fs::read(made.join(file)).unwrap();
        assert!(want == got, "{run}/{file} differs from the golden record");
    }
    assert_eq!(
        normalised_run_json(&made.join("run.json")),
        normalised_run_json(&golden.join("run.json")),
        "{run}/run.json differs"
    );
}

#[test]
fn line_world_ours_std_records_are_unchanged() {
    check("line-ours-std");
}

#[test]
fn line_world_periodic_records_are_unchanged_with_two_threads() {
    check("line-periodic");
}

#[test]
fn spp_ours_std_records_are_unchanged() {
    check("spp-ours-std");
}

#[test]
fn sawyer_peg_fb_rl_gt_records_are_unchanged() {
    check("peg-fb");
}
