//! End-to-end tests of the `spp-bench` command line: list, run, evaluation, resuming and bad input.

use crate::common;

use std::fs;

use common::{assert_each_fails, bench, read_all, stderr, stdout, walk};

#[test]
fn list_prints_tasks_splits_regimes_and_agents() {
    let o = bench(&["list"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    for word in [
        "line-v1",
        "far",
        "train",
        "episodic",
        "periodic-N",
        "fb-rl-gt",
        "agent",
        "random",
        "oracle",
        "slip",
    ] {
        assert!(text.contains(word), "`{word}` missing from list:\n{text}");
    }
}

#[test]
fn unknown_names_fail_with_did_you_mean_and_the_accepted_names() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().to_str().unwrap();
    let cases: [(&[&str], &str); 4] = [
        (
            &["run", "--split", "fra", "--out", out],
            "unknown split `fra` (did you mean `far`?); accepted: all-ood, far, in-domain, novel-box, novel-hole, obj-ood, pos-ood, pos-ood-wide, train, val, vis-ood",
        ),
        (
            &["run", "--split", "far", "--task", "lien", "--out", out],
            "unknown task `lien` (did you mean `line`?)",
        ),
        (
            &["run", "--split", "far", "--agent", "oracel", "--out", out],
            "unknown agent `oracel` (did you mean `oracle`?)",
        ),
        (
            &["run", "--split", "far", "--regime", "episodc", "--out", out],
            "unknown regime `episodc` (did you mean `episodic`?)",
        ),
    ];
    assert_each_fails(&cases, tmp.path());
}

#[test]
fn bad_numbers_and_options_are_rejected() {
    for (args, expected) in [
        (vec!["run", "--split", "far", "--envs", "0"], "0 is not in 1..=4096"),
        (vec!["run", "--split", "far", "--episodes", "0"], "--episodes"),
        (vec!["run", "--split", "far", "--train-steps", "ten"], "invalid digit"),
        (vec!["run", "--split", "far", "--option", "slip"], "is not NAME=VALUE"),
        (
            vec!["run", "--split", "far", "--option", "slip=lots"],
            "option `slip` has bad value `lots`",
        ),
        (vec!["run", "--split", "far", "--option", "slap=0.1"], "did you mean `slip`?"),
        (vec!["run", "--split", "far", "--obs-mode", "depth"], "possible values: state, rgb"),
        (vec!["run", "--resume", "x", "--split", "far"], "cannot be used with"),
    ] {
        let o = bench(&args);
        assert!(!o.status.success(), "{args:?}");
        assert!(stderr(&o).contains(expected), "{args:?}: {}", stderr(&o));
    }
}

#[test]
fn evaluation_only_run_writes_complete_records_with_provenance() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().to_str().unwrap();
    let o = bench(&[
        "run",
        "--split",
        "far",
        "--agent",
        "oracle",
        "--episodes",
        "10",
        "--out",
        out,
        "--run-id",
        "r",
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("1.000 ["), "the oracle solves every task:\n{}", stdout(&o));
    let run: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(tmp.path().join("r/run.json")).unwrap()).unwrap();
    assert_eq!(run["status"], "complete");
    assert_eq!(run["privileged_agent"], true);
    assert_eq!(run["provenance"]["task"]["name"], "line");
    assert_eq!(run["track"], "state/eval-only");
    assert!(run["provenance"]["git_commit"].as_str().unwrap().len() >= 7);
    let again = bench(&["run", "--split", "far", "--out", out, "--run-id", "r", "--quiet"]);
    assert!(stderr(&again).contains("already holds a run"), "{}", stderr(&again));
}

#[test]
fn an_interrupted_cli_run_resumes_without_loss_or_duplication() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().to_str().unwrap();
    let common = [
        "run",
        "--split",
        "far",
        "--regime",
        "periodic-200",
        "--train-steps",
        "3000",
        "--eval-every",
        "1000",
        "--episodes",
        "8",
        "--envs",
        "4",
        "--seed",
        "3",
        "--out",
        out,
        "--quiet",
    ];
    let full = bench(&[&common[..], &["--run-id", "full", "--threads", "2"]].concat());
    assert!(full.status.success(), "{}", stderr(&full));
    let cut = bench(&[&common[..], &["--run-id", "cut", "--interrupt-at-step", "1500"]].concat());
    assert!(!cut.status.success());
    assert!(stderr(&cut).contains("--resume"), "{}", stderr(&cut));
    let cut_dir = tmp.path().join("cut");
    let resumed =
        bench(&["run", "--resume", cut_dir.to_str().unwrap(), "--quiet", "--threads", "1"]);
    assert!(resumed.status.success(), "{}", stderr(&resumed));
    for f in ["train.jsonl", "eval.jsonl"] {
        assert_eq!(
            fs::read(tmp.path().join("full").join(f)).unwrap(),
            fs::read(cut_dir.join(f)).unwrap(),
            "{f}"
        );
    }
    let a: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(tmp.path().join("full/run.json")).unwrap())
            .unwrap();
    let b: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(cut_dir.join("run.json")).unwrap()).unwrap();
    assert_eq!(a["counters"], b["counters"]);
    assert_eq!(b["status"], "complete");
    assert_eq!(b["command_lines"].as_array().unwrap().len(), 2);
    // A complete run is not resumed again.
    let again = bench(&["run", "--resume", cut_dir.to_str().unwrap()]);
    assert!(stderr(&again).contains("complete run"), "{}", stderr(&again));
    // No temporary files are left anywhere.
    assert!(walk(tmp.path()).iter().all(|p| !p.to_string_lossy().contains(".tmp-")));
}

#[test]
fn unusable_resume_folders_are_clear_errors_and_nothing_is_overwritten() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().to_str().unwrap();
    let missing = bench(&["run", "--resume", tmp.path().join("nope").to_str().unwrap()]);
    assert!(stderr(&missing).contains("not a run folder"), "{}", stderr(&missing));

    let o = bench(&[
        "run",
        "--split",
        "far",
        "--train-steps",
        "400",
        "--eval-every",
        "200",
        "--episodes",
        "4",
        "--out",
        out,
        "--run-id",
        "r",
        "--interrupt-at-step",
        "300",
        "--quiet",
    ]);
    assert!(!o.status.success());
    let dir = tmp.path().join("r");
    let run_json = fs::read_to_string(dir.join("run.json")).unwrap();

    fs::write(
        dir.join("run.json"),
        run_json.replace("\"crate_version\": \"0.1.0\"", "\"crate_version\": \"0.0.9\""),
    )
    .unwrap();
    let before = read_all(&dir);
    let other = bench(&["run", "--resume", dir.to_str().unwrap()]);
    assert!(stderr(&other).contains("written by spp-bench 0.0.9"), "{}", stderr(&other));
    assert_eq!(before, read_all(&dir), "a refused resume changed files");

    fs::write(dir.join("run.json"), "{ not json").unwrap();
    let before = read_all(&dir);
    let corrupt = bench(&["run", "--resume", dir.to_str().unwrap()]);
    assert!(
        stderr(&corrupt).contains("run.json") && stderr(&corrupt).contains("malformed"),
        "{}",
        stderr(&corrupt)
    );
    assert_eq!(before, read_all(&dir));

    fs::write(dir.join("run.json"), &run_json).unwrap();
    fs::write(dir.join("ckpt-200/harness.json"), "{\"version\": 1}").unwrap();
    let before = read_all(&dir);
    let bad_ckpt = bench(&["run", "--resume", dir.to_str().unwrap()]);
    let e = stderr(&bad_ckpt);
    assert!(e.contains("no undamaged checkpoint") && e.contains("ckpt-200"), "{e}");
    assert_eq!(before, read_all(&dir));
}

#[test]
fn run_folders_load_and_group_for_reports() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().to_str().unwrap();
    for seed in ["1", "2"] {
        let o = bench(&[
            "run",
            "--agent",
            "random",
            "--split",
            "far,train",
            "--train-steps",
            "200",
            "--eval-every",
            "100",
            "--episodes",
            "4",
            "--seed",
            seed,
            "--out",
            out,
            "--run-id",
            seed,
            "--quiet",
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
    }
    let runs: Vec<_> = ["1", "2"]
        .iter()
        .map(|id| {
            spp_leaderboard::load_run(&tmp.path().join(id), env!("CARGO_PKG_VERSION")).unwrap()
        })
        .collect();
    let groups = spp_leaderboard::group_evals(&runs);
    assert_eq!(groups.len(), 2, "{:?}", groups.keys().collect::<Vec<_>>());
    for (key, per_run) in &groups {
        assert_eq!(
            (key.task.as_str(), key.regime.as_str(), key.agent.as_str()),
            ("line-v1", "episodic", "random")
        );
        assert_eq!(per_run.len(), 2);
        assert!(per_run
            .iter()
            .all(|evals| evals.iter().map(|e| e.checkpoint).collect::<Vec<_>>() == [1, 2]));
    }
}

#[test]
fn a_split_with_its_own_interval_is_evaluated_on_it_and_at_the_end_across_a_resume() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().to_str().unwrap();
    let common = [
        "run",
        "--task",
        "line",
        "--split",
        "train,far",
        "--train-steps",
        "1100",
        "--eval-every",
        "200",
        "--split-eval-every",
        "far=400",
        "--episodes",
        "2",
        "--envs",
        "2",
        "--out",
        out,
        "--quiet",
    ];
    let cut = bench(&[&common[..], &["--run-id", "cut", "--interrupt-at-step", "500"]].concat());
    assert!(!cut.status.success());
    let cut_dir = tmp.path().join("cut");
    let resumed = bench(&["run", "--resume", cut_dir.to_str().unwrap(), "--quiet"]);
    assert!(resumed.status.success(), "{}", stderr(&resumed));
    let evaluated: Vec<(u64, String)> = fs::read_to_string(cut_dir.join("eval.jsonl"))
        .unwrap()
        .lines()
        .map(|l| {
            let r: serde_json::Value = serde_json::from_str(l).unwrap();
            (r["checkpoint"].as_u64().unwrap(), r["split"].as_str().unwrap().to_string())
        })
        .collect();
    let far: Vec<u64> = evaluated.iter().filter(|e| e.1 == "far").map(|e| e.0).collect();
    let train: Vec<u64> = evaluated.iter().filter(|e| e.1 == "train").map(|e| e.0).collect();
    // checkpoints at 200, 400, ..., 1000 and 1100: far at 400, 800 and the last
    assert_eq!(train, vec![1, 2, 3, 4, 5, 6]);
    assert_eq!(far, vec![2, 4, 6]);
    let run: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(cut_dir.join("run.json")).unwrap()).unwrap();
    assert_eq!(run["settings"]["split_eval_every"]["far"], 400);
    // `report` reads a run whose splits have different checkpoints.
    let rep = tmp.path().join("rep");
    let report = bench(&["report", cut_dir.to_str().unwrap(), "--out", rep.to_str().unwrap()]);
    assert!(report.status.success(), "{}", stderr(&report));
    // Bad intervals are refused before any run folder.
    let empty = tempfile::tempdir().unwrap();
    let e = empty.path().to_str().unwrap();
    let base = ["run", "--task", "line", "--split", "train,far", "--eval-every", "200"];
    assert_each_fails(
        &[
            (&[&base[..], &["--split-eval-every", "far=300", "--out", e]].concat(), "far=300"),
            (&[&base[..], &["--split-eval-every", "near=400", "--out", e]].concat(), "`near`"),
            (&[&base[..], &["--split-eval-every", "far=x", "--out", e]].concat(), "`x`"),
        ],
        empty.path(),
    );
}
