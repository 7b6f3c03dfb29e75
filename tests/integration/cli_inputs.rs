//! Inputs `spp-bench` must refuse with a clear error (never a panic): zero counts in `bench`,
//! ragged `measure` trajectories, regime parameters whose arithmetic would overflow, repeated
//! splits and options, a run that cannot fit in memory; and run folders that must survive:
//! a damaged newest checkpoint, pruned checkpoints, a resume from another commit, unfinished
//! runs in a report, submissions mixing protocols.

use crate::common;

use std::fs;
use std::path::Path;

use common::{assert_each_fails, bench, stderr, stdout};

/// A line-world run of the random agent (600 steps, 50 episodes) into `out/<id>`.
fn line_run(out: &Path, id: &str, extra: &[&str]) -> std::process::Output {
    common::line_run(out, id, "600", "50", &[&["--agent", "random"][..], extra].concat())
}

#[test]
fn bad_counts_trajectories_regime_parameters_and_repeats_are_errors_naming_the_value() {
    let tmp = tempfile::tempdir().unwrap();
    let files = tempfile::tempdir().unwrap();
    let ragged = files.path().join("ragged.jsonl");
    fs::write(&ragged, "{\"agent\": [1.0]}\n{\"agent\": [1.0, 2.0]}\n").unwrap();
    let ragged = ragged.to_str().unwrap();
    let out = tmp.path().to_str().unwrap();
    let run = |regime: &'static str| {
        ["run", "--split", "far", "--agent", "random", "--regime", regime, "--out", out]
    };
    assert_each_fails(
        &[
            (&["bench", "harness", "--repeat", "0"], "0 is not in 1..=1000"),
            (&["bench", "harness", "--threads", "0"], "0 is not in 1..=512"),
            (&["bench", "harness", "--steps", "0"], "0 is not in 1.."),
            (
                &["measure", ragged, "--measure", "std"],
                "ragged.jsonl:2: `agent` has 2 values, the first line gave it 1",
            ),
            (
                &run("ours-l2:window=18446744073709551615"),
                "history >= 2 x window + gap and history <= 20000; got history = 600, window = \
                 18446744073709551615",
            ),
            (&run("ours-dtw:history=100000000"), "got history = 100000000"),
            (&run("ours-l2:gap=18446744073709551615"), "gap = 18446744073709551615"),
            (
                &["run", "--split", "far,far", "--agent", "random", "--out", out],
                "split `far` is given twice",
            ),
            (
                &[
                    "run", "--task", "spp", "--split", "train", "--option", "budget=1", "--option",
                    "budget=2", "--out", out,
                ],
                "task option `budget` is given twice",
            ),
            (&["run", "--split", "far", "--keep-checkpoints", "0", "--out", out], "0 is not in"),
            (&["run", "--split", "far", "--allow-commit-change", "--out", out], "--resume"),
        ],
        tmp.path(),
    );
}

#[test]
fn a_run_that_cannot_fit_in_memory_is_refused_with_its_estimate() {
    let tmp = tempfile::tempdir().unwrap();
    let o = bench(&[
        "run",
        "--task",
        "spp",
        "--split",
        "train",
        "--agent",
        "ppo",
        "--obs-mode",
        "rgb",
        "--envs",
        "4096",
        "--agent-option",
        "rollout=100000",
        "--train-steps",
        "1000",
        "--out",
        tmp.path().to_str().unwrap(),
        "--run-id",
        "huge",
    ]);
    assert!(!o.status.success());
    let e = stderr(&o);
    assert!(e.contains("this run needs about") && e.contains("lower --envs"), "{e}");
    assert!(!tmp.path().join("huge").exists(), "nothing written");
}

#[test]
fn a_damaged_newest_checkpoint_is_passed_over_and_the_resumed_run_matches() {
    let tmp = tempfile::tempdir().unwrap();
    let whole = line_run(tmp.path(), "whole", &[]);
    assert!(whole.status.success(), "{}", stderr(&whole));
    let o = line_run(tmp.path(), "cut", &["--interrupt-at-step", "500"]);
    assert!(!o.status.success());
    let cut = tmp.path().join("cut");
    // A bit flipped in the newest checkpoint's snapshot: its manifest no longer matches.
    let snap = cut.join("ckpt-400/task-0.bin");
    let mut bytes = fs::read(&snap).unwrap();
    bytes[40] ^= 1;
    fs::write(&snap, bytes).unwrap();
    let o = bench(&["run", "--resume", cut.to_str().unwrap(), "--quiet"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(e.contains("passing over a damaged checkpoint") && e.contains("ckpt-400"), "{e}");
    for f in ["train.jsonl", "eval.jsonl"] {
        let (a, b) = (fs::read(tmp.path().join("whole").join(f)), fs::read(cut.join(f)));
        assert!(a.unwrap() == b.unwrap(), "{f} differs from the uninterrupted run");
    }
}

#[test]
fn keep_checkpoints_prunes_old_ones_and_the_run_records_it() {
    let tmp = tempfile::tempdir().unwrap();
    let o = line_run(tmp.path(), "r", &["--keep-checkpoints", "1", "--interrupt-at-step", "500"]);
    assert!(!o.status.success());
    let dir = tmp.path().join("r");
    let ckpts = |dir: &Path| -> Vec<String> {
        let mut v: Vec<String> = fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .filter(|n| n.starts_with("ckpt-"))
            .collect();
        v.sort();
        v
    };
    assert_eq!(ckpts(&dir), ["ckpt-400"]);
    let o = bench(&["run", "--resume", dir.to_str().unwrap(), "--quiet"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(ckpts(&dir), ["ckpt-600"], "the resumed run keeps the setting");
    let run: serde_json::Value =
        serde_json::from_slice(&fs::read(dir.join("run.json")).unwrap()).unwrap();
    assert_eq!(run["keep_checkpoints"], 1);
}

#[test]
fn a_resume_from_another_commit_is_refused_unless_allowed_and_both_commits_and_cpus_are_recorded() {
    let tmp = tempfile::tempdir().unwrap();
    let o = line_run(tmp.path(), "r", &["--interrupt-at-step", "300"]);
    assert!(!o.status.success());
    let dir = tmp.path().join("r");
    let path = dir.join("run.json");
    let mut run: serde_json::Value = serde_json::from_slice(&fs::read(&path).unwrap()).unwrap();
    run["commits"] = serde_json::json!(["0123456789abcdef"]);
    assert!(run["cpus"][0].as_str().is_some_and(|c| !c.is_empty()), "{}", run["cpus"]);
    // A record made before CPUs were recorded.
    run.as_object_mut().unwrap().remove("cpus");
    fs::write(&path, serde_json::to_vec_pretty(&run).unwrap()).unwrap();
    let before = fs::read(dir.join("train.jsonl")).unwrap();
    let resume = |extra: &[&str]| {
        bench(&[&["run", "--resume", dir.to_str().unwrap(), "--quiet"][..], extra].concat())
    };
    let o = resume(&[]);
    assert!(!o.status.success());
    let e = stderr(&o);
    assert!(e.contains("last written by the build of commit 0123456789abcdef"), "{e}");
    assert!(e.contains("--allow-commit-change"), "{e}");
    assert_eq!(fs::read(dir.join("train.jsonl")).unwrap(), before, "nothing was touched");
    let o = resume(&["--allow-commit-change"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let run: serde_json::Value = serde_json::from_slice(&fs::read(&path).unwrap()).unwrap();
    let commits = run["commits"].as_array().unwrap();
    assert_eq!(commits.len(), 2);
    assert_eq!(commits[0], "0123456789abcdef");
    assert_ne!(commits[1], "0123456789abcdef");
    let cpus = run["cpus"].as_array().unwrap();
    assert_eq!(cpus.len(), 2, "{cpus:?}");
    assert_eq!(cpus[0], "not recorded");
    assert_eq!(cpus[1].as_str().unwrap(), spp_runner::cpu::cpu_description());
}

#[test]
fn reports_mark_unfinished_runs_and_submit_refuses_mixed_protocols() {
    let tmp = tempfile::tempdir().unwrap();
    let o = line_run(tmp.path(), "cut", &["--interrupt-at-step", "300", "--seed", "1"]);
    assert!(!o.status.success());
    for (id, extra) in [("a", &["--seed", "2"][..]), ("b", &["--seed", "3", "--greedy"])] {
        let o = line_run(tmp.path(), id, extra);
        assert!(o.status.success(), "{}", stderr(&o));
    }
    let p = |id: &str| tmp.path().join(id).display().to_string();
    let report = tmp.path().join("report").display().to_string();
    let o = bench(&["report", &p("cut"), &p("a"), "--out", &report]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("episodic [unfinished]"), "{}", stdout(&o));
    let entries = tmp.path().join("entries").display().to_string();
    let o = bench(&["submit", &p("a"), &p("b"), "--name", "e", "--entries", &entries]);
    assert!(!o.status.success());
    let e = stderr(&o);
    assert!(e.contains("its protocol differs") && e.contains("greedy true"), "{e}");
}

#[test]
fn a_recorded_episode_the_split_does_not_have_is_refused_naming_its_range() {
    let tmp = tempfile::tempdir().unwrap();
    let mcap = tmp.path().join("x.mcap");
    let o = bench(&[
        "run",
        "--split",
        "far",
        "--episodes",
        "5",
        "--record-mcap",
        mcap.to_str().unwrap(),
        "--record-episodes",
        "2,7",
        "--out",
        tmp.path().join("r").to_str().unwrap(),
        "--quiet",
    ]);
    assert!(!o.status.success());
    let e = stderr(&o);
    assert!(
        e.contains("record episode 7: split `far` evaluates 5 episodes; accepted: 0..=4"),
        "{e}"
    );
    assert!(!tmp.path().join("r").exists(), "nothing was run");
    let left: Vec<_> = fs::read_dir(tmp.path()).unwrap().map(|e| e.unwrap().file_name()).collect();
    assert!(left.is_empty(), "a refused run leaves no recording behind: {left:?}");
}
