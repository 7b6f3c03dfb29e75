//! `spp-bench` on Sawyer-Peg end to end (the oracle on every split: `cli_oracles.rs`): rgb
//! rendering of both views, a short reset-free training run, the
//! profile benchmark, the physics adversary, and bad input.

use crate::common;

use std::fs;

use common::{assert_each_fails, bench, stderr, stdout};

#[test]
fn an_rgb_evaluation_renders_both_views_and_succeeds() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().to_str().unwrap();
    let o = bench(&[
        "run",
        "--split",
        "novel-hole",
        "--obs-mode",
        "rgb",
        "--episodes",
        "2",
        "--out",
        out,
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("novel-hole ┆ 1.000 ["), "{}", stdout(&o));
}

#[test]
fn reset_free_random_training_counts_only_the_initial_resets() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().to_str().unwrap();
    let o = bench(&[
        "run",
        "--task",
        "sawyer-peg",
        "--split",
        "in-domain",
        "--agent",
        "random",
        "--regime",
        "agent",
        "--train-steps",
        "24000",
        "--eval-every",
        "24000",
        "--episodes",
        "2",
        "--out",
        out,
        "--run-id",
        "r",
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let s = stdout(&o);
    assert!(s.contains("24000 env steps, 8 resets (8 initial"), "{s}");
    assert!(s.contains("0 fault"), "{s}");
}

#[test]
fn the_adversary_presses_the_peg_everywhere_without_a_fault_or_a_repair() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().to_str().unwrap();
    let o = bench(&[
        "run",
        "--task",
        "sawyer-peg",
        "--split",
        "novel-box",
        "--agent",
        "adversary",
        "--regime",
        "agent",
        "--train-steps",
        "16000",
        "--eval-every",
        "16000",
        "--episodes",
        "2",
        "--out",
        out,
        "--run-id",
        "r",
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let s = stdout(&o);
    assert!(s.contains("16000 env steps, 8 resets (8 initial"), "{s}");
    assert!(s.contains("0 fault") && s.contains(", 0 repairs"), "{s}");
    let run: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(tmp.path().join("r/run.json")).unwrap()).unwrap();
    assert_eq!(run["settings"]["agent"], "adversary");
    // Only Sawyer-Peg has one.
    let o = bench(&["run", "--task", "spp", "--split", "train", "--agent", "adversary", "--quiet"]);
    assert!(!o.status.success() && stderr(&o).contains("sawyer-peg has one"), "{}", stderr(&o));
}

#[test]
fn the_profile_benchmark_reports_resets_and_step_phases() {
    let o = bench(&["bench", "sawyer-peg", "--steps", "2000"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let s = stdout(&o);
    for line in ["reset, same box", "reset, novel box", "physics step", "hand move"] {
        assert!(s.contains(line), "{line}: {s}");
    }
}

#[test]
fn sawyer_peg_bad_input_names_the_bad_value() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().to_str().unwrap();
    let cases: [(&[&str], &str); 3] = [
        (&["run", "--task", "sawyer-peg", "--split", "novel-bx", "--out", out], "novel-box"),
        (&["run", "--split", "novel-box", "--option", "budget=2", "--out", out], "budget"),
        (
            &[
                "run",
                "--task",
                "sawyer-peg",
                "--split",
                "novel-box",
                "--regime",
                "ours-sdt",
                "--out",
                out,
            ],
            "ours-std",
        ),
    ];
    assert_each_fails(&cases, tmp.path());
}
