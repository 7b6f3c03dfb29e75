//! End-to-end tests of the `spp-bench` command line.

use std::fs;
use std::path::Path;
use std::process::{Command, Output};

fn bench(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_spp-bench")).args(args).output().expect("spp-bench runs")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn read_all(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut files: Vec<_> =
        walk(dir).into_iter().map(|p| (p.display().to_string(), fs::read(&p).unwrap())).collect();
    files.sort();
    files
}

fn walk(dir: &Path) -> Vec<std::path::PathBuf> {
    let mut out = Vec::new();
    for e in fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            out.extend(walk(&p));
        } else {
            out.push(p);
        }
    }
    out
}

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
            "unknown split `fra` (did you mean `far`?); accepted: far, train",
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
    for (args, expected) in cases {
        let o = bench(args);
        assert!(!o.status.success());
        assert!(stderr(&o).contains(expected), "{args:?}: {}", stderr(&o));
    }
    assert_eq!(fs::read_dir(tmp.path()).unwrap().count(), 0, "a failed run left files behind");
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
    assert!(stderr(&bad_ckpt).contains("ckpt-200"), "{}", stderr(&bad_ckpt));
    assert_eq!(before, read_all(&dir));
}

#[test]
fn run_folders_load_and_group_for_reports() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().to_str().unwrap();
    for seed in ["1", "2"] {
        let o = bench(&[
            "run",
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
fn calibrate_prints_each_measure_in_normal_play_and_in_irreversible_states() {
    let o = bench(&["calibrate", "--task", "line", "--steps", "3000", "--envs", "2"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    for word in [
        "random agent",
        "oracle agent",
        "std/agent",
        "ent/agent",
        "l2/agent",
        "dtw/agent",
        "dtw-window/agent",
        "ground-truth irreversible",
    ] {
        assert!(text.contains(word), "`{word}` missing:\n{text}");
    }
}

#[test]
fn measure_replays_a_trajectory_with_the_decisions_of_ours() {
    let tmp = tempfile::tempdir().unwrap();
    let file = tmp.path().join("traj.jsonl");
    // Moving for 700 steps, then stuck at one place: the second low check resets.
    let lines: Vec<String> = (0..1000)
        .map(|i| format!("{{\"agent\": [{}]}}", if i < 700 { (i % 37) as f32 * 0.1 } else { 0.0 }))
        .collect();
    fs::write(&file, lines.join("\n")).unwrap();
    let o = bench(&["measure", file.to_str().unwrap(), "--measure", "std", "--phase-len", "100"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    let decisions: Vec<&str> = text.lines().filter_map(|l| l.split('\t').nth(2)).skip(1).collect();
    assert_eq!(
        decisions,
        [
            "continue", "continue", "continue", "continue", "continue", "continue", "continue",
            "continue", "reset", "continue"
        ]
    );
    let bad = bench(&["measure", file.to_str().unwrap(), "--measure", "stdd"]);
    assert!(stderr(&bad).contains("did you mean `std`?"));
    fs::write(&file, "{\"agent\": \"left\"}\n").unwrap();
    let bad = bench(&["measure", file.to_str().unwrap(), "--measure", "l2"]);
    assert!(
        stderr(&bad).contains("traj.jsonl:1") && stderr(&bad).contains("list of numbers"),
        "{}",
        stderr(&bad)
    );
}

#[test]
fn report_writes_plots_tables_and_an_index_and_refuses_corrupt_folders() {
    let tmp = tempfile::tempdir().unwrap();
    let runs = tmp.path().join("runs");
    for (regime, seed) in [("episodic", "1"), ("episodic", "2"), ("ours-std", "1")] {
        let o = bench(&[
            "run",
            "--split",
            "far",
            "--regime",
            regime,
            "--train-steps",
            "800",
            "--eval-every",
            "400",
            "--episodes",
            "6",
            "--seed",
            seed,
            "--out",
            runs.to_str().unwrap(),
            "--run-id",
            &format!("{regime}-{seed}"),
            "--quiet",
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
    }
    let out = tmp.path().join("report");
    let o = bench(&["report", runs.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let table = fs::read_to_string(out.join("table.md")).unwrap();
    assert!(
        table.contains("| line-v1 | far | episodic | random | 2 |") && table.contains("ours-std"),
        "{table}"
    );
    assert!(fs::read_to_string(out.join("table.csv"))
        .unwrap()
        .starts_with("task,split,regime,agent,seeds,success_at_4"));
    let svg = fs::read_to_string(out.join("success_vs_resets.svg")).unwrap();
    assert!(svg.contains("Success versus resets") && svg.contains("<svg"));
    let png = fs::read(out.join("success_vs_steps.png")).unwrap();
    assert_eq!(&png[1..4], b"PNG");
    let index = fs::read_to_string(out.join("index.md")).unwrap();
    assert!(index.contains("success_vs_resets.png") && index.contains("Detector diagnostics"));
    assert!(
        index.contains("trace_ours-std-1.png") && out.join("trace_ours-std-1.svg").exists(),
        "{index}"
    );
    assert!(!out.join("trace_episodic-1.png").exists(), "episodic logs no measures");
    // A corrupt record is refused with its file and line.
    fs::write(runs.join("episodic-1/eval.jsonl"), "{ broken\n").unwrap();
    let bad = bench(&["report", runs.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert!(!bad.status.success());
    assert!(stderr(&bad).contains("eval.jsonl:1"), "{}", stderr(&bad));
    let missing = bench(&["report", tmp.path().join("nothing").to_str().unwrap()]);
    assert!(stderr(&missing).contains("no such run folder"), "{}", stderr(&missing));
}

#[test]
fn run_records_evaluation_episodes_to_mcap() {
    let tmp = tempfile::tempdir().unwrap();
    let file = tmp.path().join("eval.mcap");
    let o = bench(&[
        "run",
        "--split",
        "far",
        "--obs-mode",
        "rgb",
        "--episodes",
        "4",
        "--record-mcap",
        file.to_str().unwrap(),
        "--record-episodes",
        "1,3",
        "--out",
        tmp.path().to_str().unwrap(),
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let bytes = fs::read(&file).unwrap();
    let topics: Vec<String> = mcap::MessageStream::new(&bytes)
        .unwrap()
        .map(|m| m.unwrap().channel.topic.clone())
        .collect();
    assert_eq!(
        topics.iter().filter(|t| *t == "/episode").count(),
        4,
        "begin and end of two episodes"
    );
    assert!(topics.iter().any(|t| t == "/camera/strip") && topics.iter().any(|t| t == "/step"));
}

#[test]
fn submit_validates_runs_and_leaderboard_ranks_the_entries() {
    let tmp = tempfile::tempdir().unwrap();
    let runs = tmp.path().join("runs");
    let entries = tmp.path().join("entries");
    let run = |agent: &str, regime: &str, seed: &str, episodes: Option<&str>| {
        let id = format!("{agent}-{regime}-{seed}");
        let mut args = vec![
            "run",
            "--split",
            "far",
            "--agent",
            agent,
            "--regime",
            regime,
            "--train-steps",
            "400",
            "--eval-every",
            "200",
            "--seed",
            seed,
            "--out",
            runs.to_str().unwrap(),
            "--run-id",
            &id,
            "--quiet",
        ];
        if let Some(n) = episodes {
            args.extend(["--episodes", n]);
        }
        let o = bench(&args);
        assert!(o.status.success(), "{}", stderr(&o));
        runs.join(&id).to_str().unwrap().to_string()
    };
    let (a1, a2) = (run("oracle", "episodic", "1", None), run("oracle", "episodic", "2", None));
    let b1 = run("random", "episodic", "1", None);
    let short = run("random", "episodic", "9", Some("5"));
    let e = entries.to_str().unwrap();
    let ok = bench(&["submit", &a1, &a2, "--name", "oracle", "--entries", e]);
    assert!(ok.status.success(), "{}", stderr(&ok));
    assert!(bench(&["submit", &b1, "--name", "random", "--entries", e]).status.success());
    let mixed = bench(&["submit", &a1, &b1, "--name", "mixed", "--entries", e]);
    assert!(stderr(&mixed).contains("must match the other runs"), "{}", stderr(&mixed));
    let unofficial = bench(&["submit", &short, "--name", "short", "--entries", e]);
    assert!(
        stderr(&unofficial).contains("used 5 episodes; the official evaluation uses 50"),
        "{}",
        stderr(&unofficial)
    );
    let board = bench(&["leaderboard", "--entries", e]);
    assert!(board.status.success(), "{}", stderr(&board));
    let text = stdout(&board);
    let oracle_at = text.find("| oracle | oracle (privileged) |").expect("oracle row");
    let random_at = text.find("| random | random |").expect("random row");
    assert!(oracle_at < random_at, "the oracle scores higher and comes first:\n{text}");
    assert!(text.contains("| yes |"));
}
