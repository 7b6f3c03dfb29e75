//! `spp-bench run` on SPP end to end: the README's main command (default agent: the scripted
//! oracle), a short training run of a learning-free agent under a regime, and SPP's bad input.

use crate::common;

use std::fs;

use common::{assert_each_fails, bench, stderr, stdout};

#[test]
fn the_main_command_evaluates_obj_ood_with_the_oracle() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().to_str().unwrap();
    let o = bench(&[
        "run",
        "--split",
        "obj-ood",
        "--episodes",
        "16",
        "--out",
        out,
        "--run-id",
        "r",
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("obj-ood ┆ 1.000 ["), "{}", stdout(&o));
    let run: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(tmp.path().join("r/run.json")).unwrap()).unwrap();
    assert_eq!(run["settings"]["agent"], "oracle");
    assert_eq!(run["provenance"]["task"]["name"], "spp");
}

#[test]
fn an_rgb_evaluation_renders_and_succeeds() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().to_str().unwrap();
    let o = bench(&[
        "run",
        "--split",
        "vis-ood",
        "--obs-mode",
        "rgb",
        "--episodes",
        "2",
        "--out",
        out,
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("vis-ood ┆ 1.000 ["), "{}", stdout(&o));
}

#[test]
fn random_agent_training_under_ours_counts_resets() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().to_str().unwrap();
    let o = bench(&[
        "run",
        "--task",
        "spp",
        "--split",
        "train",
        "--agent",
        "random",
        "--regime",
        "ours-std",
        "--train-steps",
        "1600",
        "--eval-every",
        "1600",
        "--episodes",
        "4",
        "--envs",
        "4",
        "--out",
        out,
        "--run-id",
        "r",
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stdout(&o).contains("1600 env steps") && stdout(&o).contains("(4 initial"),
        "{}",
        stdout(&o)
    );
    let train = fs::read_to_string(tmp.path().join("r/train.jsonl")).unwrap();
    assert!(train.lines().count() >= 4 && train.contains("std/hand"), "{train}");
}

#[test]
fn spp_bad_input_names_the_bad_value() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().to_str().unwrap();
    let cases: [(&[&str], &str); 3] = [
        (&["run", "--split", "train", "--out", out], "choose one with --task"),
        (&["run", "--split", "obj-ood", "--option", "budget=3", "--out", out], "accepted: 1, 2, 4"),
        (
            &["run", "--split", "obj-ood", "--option", "budgte=2", "--out", out],
            "did you mean `budget`?",
        ),
    ];
    assert_each_fails(&cases, tmp.path());
}
