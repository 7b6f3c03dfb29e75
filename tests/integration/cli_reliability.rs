//! `spp-bench` refusing what it cannot do honestly: contradictory `--resume` flags, bad run
//! ids and counts, agent settings an agent would ignore, run folders left by a start without
//! `run.json` or being written by another process, and submissions that would overwrite an
//! entry or count a run twice.

use crate::common;

use std::fs;
use std::path::Path;

use common::{assert_each_fails, bench, stderr};

/// A short line-world run (400 steps) into `out/<id>` with `episodes` evaluation episodes.
fn line_run(out: &Path, id: &str, episodes: &str, extra: &[&str]) -> std::process::Output {
    common::line_run(out, id, "400", episodes, extra)
}

#[test]
fn bad_run_ids_counts_and_resume_flags_are_refused_before_anything_is_written() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().to_str().unwrap();
    let run = |id: &'static str| ["run", "--split", "far", "--train-steps", "400", "--run-id", id];
    let dot = [&run("a.b")[..], &["--out", out]].concat();
    let slash = [&run("a/b")[..], &["--out", out]].concat();
    let empty = [&run("")[..], &["--out", out]].concat();
    let huge = [&run("ok")[..], &["--episodes", "4000000000", "--out", out]].concat();
    assert_each_fails(
        &[
            (&dot, "run id `a.b`; accepted: 1 to 128 ASCII letters"),
            (&slash, "run id `a/b`"),
            (&empty, "run id ``"),
            (&huge, "episodes = 4000000000; accepted: 1..=100000"),
            (
                &[
                    "run",
                    "--split",
                    "far",
                    "--agent",
                    "random",
                    "--agent-option",
                    "lr=1",
                    "--out",
                    out,
                ],
                "agent `random` reads no settings",
            ),
            (&["run", "--resume", out, "--agent", "ppo"], "cannot be used with"),
            (&["run", "--resume", out, "--regime", "ours-std"], "cannot be used with"),
            (&["run", "--resume", out, "--seed", "3"], "cannot be used with"),
            (&["run", "--resume", out, "--obs-mode", "rgb"], "cannot be used with"),
        ],
        tmp.path(),
    );
}

#[test]
fn a_folder_with_stale_files_but_no_run_json_is_not_reused() {
    let tmp = tempfile::tempdir().unwrap();
    let stale = tmp.path().join("r");
    fs::create_dir_all(stale.join("ckpt-200")).unwrap();
    fs::write(stale.join("train.jsonl"), "{\"old\": 1}\n").unwrap();
    let o = line_run(tmp.path(), "r", "4", &[]);
    assert!(!o.status.success());
    let e = stderr(&o);
    assert!(e.contains("not empty but holds no run.json (ckpt-200, train.jsonl)"), "{e}");
    assert_eq!(fs::read_to_string(stale.join("train.jsonl")).unwrap(), "{\"old\": 1}\n");
}

#[test]
fn a_run_folder_being_written_by_a_live_process_is_refused_and_a_dead_ones_lock_taken_over() {
    let tmp = tempfile::tempdir().unwrap();
    let o = line_run(tmp.path(), "r", "4", &["--interrupt-at-step", "200"]);
    assert!(!o.status.success() && stderr(&o).contains("--resume"), "{}", stderr(&o));
    let dir = tmp.path().join("r");
    assert!(!dir.join(".lock").exists(), "an ended process leaves no lock");
    // This test process is alive: its pid in the lock means the folder is in use.
    fs::write(dir.join(".lock"), std::process::id().to_string()).unwrap();
    let train = fs::read(dir.join("train.jsonl")).unwrap();
    let resume = || bench(&["run", "--resume", dir.to_str().unwrap(), "--quiet"]);
    let o = resume();
    assert!(!o.status.success());
    let want = format!("is being written by process {}", std::process::id());
    assert!(stderr(&o).contains(&want), "{}", stderr(&o));
    assert_eq!(fs::read(dir.join("train.jsonl")).unwrap(), train, "nothing was touched");
    // A process that has ended (killed, say) holds nothing: its lock is taken over.
    let mut child = std::process::Command::new("true").spawn().unwrap();
    child.wait().unwrap();
    fs::write(dir.join(".lock"), child.id().to_string()).unwrap();
    let o = resume();
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(!dir.join(".lock").exists());
}

#[test]
fn submit_refuses_to_overwrite_an_entry_or_to_count_a_run_twice() {
    let tmp = tempfile::tempdir().unwrap();
    for (id, seed) in [("a", "1"), ("b", "2")] {
        let o = line_run(tmp.path(), id, "50", &["--seed", seed]);
        assert!(o.status.success(), "{}", stderr(&o));
    }
    let (a, b) = (tmp.path().join("a"), tmp.path().join("b"));
    let a_again = tmp.path().join(".").join("a");
    let entries = tmp.path().join("entries");
    let submit = |runs: &[&Path], extra: &[&str]| {
        let mut args = vec!["submit".to_string()];
        args.extend(runs.iter().map(|p| p.display().to_string()));
        args.extend(["--name", "e", "--entries"].map(String::from));
        args.push(entries.display().to_string());
        args.extend(extra.iter().map(|s| s.to_string()));
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        bench(&args)
    };
    let o = submit(&[&a, &a_again], &[]);
    assert!(!o.status.success() && stderr(&o).contains("is given twice"), "{}", stderr(&o));
    assert!(!entries.exists(), "nothing written");
    // A copy of a run is the same seed twice.
    let copy = tmp.path().join("copy");
    fs::create_dir_all(&copy).unwrap();
    for f in ["run.json", "train.jsonl", "eval.jsonl"] {
        fs::copy(a.join(f), copy.join(f)).unwrap();
    }
    let o = submit(&[&a, &copy], &[]);
    assert!(stderr(&o).contains("seed 1 appears twice"), "{}", stderr(&o));
    let o = submit(&[&a, &b], &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    let first = fs::read(entries.join("e.json")).unwrap();
    let o = submit(&[&a], &[]);
    assert!(!o.status.success() && stderr(&o).contains("pass --force"), "{}", stderr(&o));
    assert_eq!(fs::read(entries.join("e.json")).unwrap(), first, "not overwritten");
    let o = submit(&[&a], &["--force"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_ne!(fs::read(entries.join("e.json")).unwrap(), first, "replaced with --force");
}
