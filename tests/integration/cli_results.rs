//! End-to-end tests of the `spp-bench` command line: calibrate, measure, MCAP, report, submit and leaderboard.

use crate::common;

use std::fs;

use common::{bench, stderr, stdout};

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
fn calibrate_probes_the_agents_it_is_given_and_names_an_unknown_one() {
    let args = ["calibrate", "--task", "line", "--steps", "1500", "--envs", "2"];
    let o = bench(&[&args[..], &["--agent", "oracle"]].concat());
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    assert!(text.contains("oracle agent") && !text.contains("random agent"), "{text}");
    let bad = bench(&[&args[..], &["--agent", "oracel"]].concat());
    assert!(!bad.status.success());
    assert!(
        stderr(&bad).contains("`oracel`") && stderr(&bad).contains("oracle"),
        "{}",
        stderr(&bad)
    );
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
            "--agent",
            "random",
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
    let svg = fs::read_to_string(out.join("success_vs_resets_line-v1_far.svg")).unwrap();
    assert!(svg.contains("line-v1 far: success versus resets") && svg.contains("<svg"));
    let png = fs::read(out.join("success_vs_steps_line-v1_far.png")).unwrap();
    assert_eq!(&png[1..4], b"PNG");
    let index = fs::read_to_string(out.join("index.md")).unwrap();
    assert!(
        index.contains("success_vs_resets_line-v1_far.png")
            && index.contains("Detector diagnostics"),
        "{index}"
    );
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
fn report_never_averages_runs_of_different_training_lengths() {
    let tmp = tempfile::tempdir().unwrap();
    let runs = tmp.path().join("runs");
    for (id, steps) in [("short-1", "400"), ("short-2", "400"), ("long-1", "1000")] {
        let o = common::line_run(&runs, id, steps, "4", &[]);
        assert!(o.status.success(), "{}", stderr(&o));
    }
    let out = tmp.path().join("report");
    let o = bench(&["report", runs.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let table = fs::read_to_string(out.join("table.md")).unwrap();
    let row = |label: &str| table.lines().find(|l| l.contains(label)).map(str::to_string);
    let (short, long) = (row("| episodic [400 steps] |"), row("| episodic [1k steps] |"));
    assert!(short.is_some_and(|r| r.contains("| 2 |")), "two seeds at 400 steps:\n{table}");
    assert!(long.is_some_and(|r| r.contains("| 1 |")), "one seed at 1k steps:\n{table}");
    // One length only: no label.
    let same = tmp.path().join("same");
    let o = bench(&[
        "report",
        runs.join("short-1").to_str().unwrap(),
        runs.join("short-2").to_str().unwrap(),
        "--out",
        same.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let table = fs::read_to_string(same.join("table.md")).unwrap();
    assert!(table.contains("| line-v1 | far | episodic |") && !table.contains("steps]"), "{table}");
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

#[test]
fn runs_of_older_semantics_are_labelled_refused_by_submit_and_not_resumed() {
    let tmp = tempfile::tempdir().unwrap();
    let runs = tmp.path().join("runs");
    let make = |id: &str, steps: &str| {
        let o = bench(&[
            "run",
            "--split",
            "far",
            "--agent",
            "random",
            "--regime",
            "ours-std",
            "--train-steps",
            steps,
            "--eval-every",
            "200",
            "--out",
            runs.to_str().unwrap(),
            "--run-id",
            id,
            "--quiet",
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        runs.join(id)
    };
    let dir = make("old", "400");
    let path = dir.join("run.json");
    let mut record: serde_json::Value = serde_json::from_slice(&fs::read(&path).unwrap()).unwrap();
    assert_eq!(record["semantics_version"], u64::from(spp_benchmark::results::SEMANTICS_VERSION));
    // A run.json from before the field existed reads as semantics version 1.
    record.as_object_mut().unwrap().remove("semantics_version");
    fs::write(&path, serde_json::to_vec_pretty(&record).unwrap()).unwrap();
    let dir_s = dir.to_str().unwrap();
    let entries = tmp.path().join("entries");
    let submit = bench(&["submit", dir_s, "--name", "old", "--entries", entries.to_str().unwrap()]);
    assert!(
        !submit.status.success() && stderr(&submit).contains("semantics version 1"),
        "{}",
        stderr(&submit)
    );
    let new = make("new", "400");
    let report_dir = tmp.path().join("report");
    let report =
        bench(&["report", dir_s, new.to_str().unwrap(), "--out", report_dir.to_str().unwrap()]);
    assert!(report.status.success(), "{}", stderr(&report));
    let index = fs::read_to_string(report_dir.join("index.md")).unwrap();
    assert!(index.contains("ours-std [semantics v1]"), "old runs are labelled:\n{index}");
    record["status"] = "running".into();
    fs::write(&path, serde_json::to_vec_pretty(&record).unwrap()).unwrap();
    let resume = bench(&["run", "--resume", dir_s, "--quiet"]);
    assert!(stderr(&resume).contains("semantics version 1"), "{}", stderr(&resume));
}

#[test]
fn site_builds_from_records_and_refuses_what_report_and_leaderboard_refuse() {
    let tmp = tempfile::tempdir().unwrap();
    let runs = tmp.path().join("runs");
    let entries = tmp.path().join("entries");
    let run = runs.join("oracle-1");
    let o = bench(&[
        "run",
        "--split",
        "far",
        "--agent",
        "oracle",
        "--train-steps",
        "400",
        "--eval-every",
        "200",
        "--seed",
        "1",
        "--out",
        runs.to_str().unwrap(),
        "--run-id",
        "oracle-1",
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let e = entries.to_str().unwrap();
    let ok = bench(&["submit", run.to_str().unwrap(), "--name", "oracle", "--entries", e]);
    assert!(ok.status.success(), "{}", stderr(&ok));
    let site = tmp.path().join("site");
    let build = || {
        bench(&[
            "site",
            site.to_str().unwrap(),
            "--entries",
            e,
            "--runs",
            runs.to_str().unwrap(),
            "--media",
            "none",
        ])
    };
    let o = build();
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("pages"), "{}", stdout(&o));
    let entry: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(entries.join("oracle.json")).unwrap()).unwrap();
    let score = entry["splits"]["far"]["score"].as_f64().unwrap();
    let index = fs::read_to_string(site.join("index.html")).unwrap();
    assert!(index.contains(&format!("{score:.3}")) && index.contains("entries/oracle.html"));
    let page = fs::read_to_string(site.join("runs/oracle-1.html")).unwrap();
    assert!(page.contains("<svg") && page.contains("../raw/oracle-1/eval.jsonl"));
    assert!(site.join("tasks/spp.html").exists() && site.join("raw/oracle-1/run.json").exists());
    // A malformed entry: the leaderboard's error, and the previous site stays as it was.
    fs::write(entries.join("broken.json"), "{ not json").unwrap();
    let board = bench(&["leaderboard", "--entries", e]);
    let bad = build();
    assert!(!bad.status.success() && !board.status.success());
    let why = stderr(&board);
    assert!(
        why.contains("broken.json") && stderr(&bad).contains(why.trim()),
        "{why} / {}",
        stderr(&bad)
    );
    assert_eq!(fs::read_to_string(site.join("index.html")).unwrap(), index);
    fs::remove_file(entries.join("broken.json")).unwrap();
    // A corrupt run record: the report's error.
    fs::write(run.join("eval.jsonl"), "{ broken\n").unwrap();
    let report =
        bench(&["report", run.to_str().unwrap(), "--out", tmp.path().join("r").to_str().unwrap()]);
    let bad = build();
    assert!(
        stderr(&report).contains("eval.jsonl:1") && stderr(&bad).contains("eval.jsonl:1"),
        "{}",
        stderr(&bad)
    );
    let unknown = bench(&["site", site.to_str().unwrap(), "--media", "nosuch"]);
    assert!(
        stderr(&unknown).contains("nosuch") && stderr(&unknown).contains("spp"),
        "{}",
        stderr(&unknown)
    );
    let left: Vec<String> = fs::read_dir(tmp.path())
        .unwrap()
        .map(|d| d.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with('.'))
        .collect();
    assert!(left.is_empty(), "temporary folders left: {left:?}");
}
