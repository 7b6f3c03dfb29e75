//! Every CLI writer leaves alone what it did not write: a folder holding a user's file, a
//! regular file, the current folder and its ancestors are refused (naming the path and what
//! is there), with the user's file intact; a folder or file the same command wrote before is
//! replaced. Errors are checked by `common::bench` (each cause once, every OS error with its
//! path).

use std::fs;
use std::path::Path;
use std::process::Output;

use crate::common::{self, bench, bench_in, error_message_faults, line_run, stderr};

/// A complete short line-world run in `dir/r` (600 steps, evaluated at 200, 400 and 600).
fn a_run(dir: &Path) -> String {
    let o = line_run(dir, "r", "600", "2", &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    dir.join("r").display().to_string()
}

/// Every file under `dir` with its bytes (a snapshot to compare before and after).
fn snapshot(dir: &Path) -> Vec<(String, Vec<u8>)> {
    common::read_all(dir)
}

fn refused(o: &Output, words: &[&str]) {
    assert!(!o.status.success(), "succeeded: {}", String::from_utf8_lossy(&o.stdout));
    let e = stderr(o);
    for w in words {
        assert!(e.contains(w), "`{w}` missing from: {e}");
    }
}

#[test]
fn site_and_report_refuse_a_folder_with_a_user_file_and_replace_their_own() {
    let tmp = tempfile::tempdir().unwrap();
    let run = a_run(&tmp.path().join("runs"));
    let mine = tmp.path().join("mydocs");
    fs::create_dir(&mine).unwrap();
    fs::write(mine.join("thesis.tex"), "my thesis").unwrap();
    fs::write(tmp.path().join("afile"), "mine").unwrap();
    let before = snapshot(tmp.path());
    let entries = tmp.path().join("entries");
    fs::create_dir(&entries).unwrap();
    let e = entries.to_str().unwrap();
    let site = |out: &str| {
        bench_in(tmp.path(), &["site", out, "--runs", &run, "--entries", e, "--media", "none"])
    };
    for out in ["mydocs", "afile"] {
        refused(&site(out), &[out]);
        refused(&bench_in(tmp.path(), &["report", &run, "--out", out]), &[out]);
    }
    refused(&site("mydocs"), &["thesis.tex", "nothing was changed"]);
    refused(&site("afile"), &["is a file"]);
    fs::remove_dir(&entries).unwrap();
    assert_eq!(snapshot(tmp.path()), before, "a refused writer changed a file");
    fs::create_dir(&entries).unwrap();
    // their own folders: written, then replaced whole; a file the user adds makes it theirs
    for (cmd, args) in [
        ("site", vec!["site", "web", "--runs", &run, "--entries", e, "--media", "none"]),
        ("report", vec!["report", &run, "--out", "web2"]),
    ] {
        let out = tmp.path().join(args[if cmd == "site" { 1 } else { 3 }]);
        assert!(bench_in(tmp.path(), &args).status.success(), "{cmd}");
        let again = bench_in(tmp.path(), &args);
        assert!(again.status.success(), "{cmd}: {}", stderr(&again));
        fs::write(out.join("notes.txt"), "mine").unwrap();
        refused(&bench_in(tmp.path(), &args), &["notes.txt"]);
        assert_eq!(fs::read_to_string(out.join("notes.txt")).unwrap(), "mine");
        fs::remove_file(out.join("notes.txt")).unwrap();
        // and a site is not a report's folder, nor a report a site's
        let other = if cmd == "site" {
            bench_in(tmp.path(), &["report", &run, "--out", args[1]])
        } else {
            bench_in(
                tmp.path(),
                &["site", args[3], "--runs", &run, "--entries", e, "--media", "none"],
            )
        };
        refused(&other, &["did not write"]);
    }
    let left: Vec<String> = fs::read_dir(tmp.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with('.'))
        .collect();
    assert!(left.is_empty(), "temporary folders left: {left:?}");
}

#[test]
fn site_and_report_refuse_the_current_folder_its_ancestors_and_their_own_inputs() {
    let tmp = tempfile::tempdir().unwrap();
    let run = a_run(&tmp.path().join("runs"));
    let work = tmp.path().join("work");
    fs::create_dir(&work).unwrap();
    fs::write(work.join("notes.txt"), "mine").unwrap();
    let entries = work.join("entries");
    fs::create_dir(&entries).unwrap();
    let e = entries.to_str().unwrap();
    let parent = tmp.path().to_str().unwrap();
    let before = snapshot(tmp.path());
    for out in [".", "..", parent, "/"] {
        let o = bench_in(&work, &["site", out, "--runs", &run, "--entries", e, "--media", "none"]);
        refused(&o, &["refuses this one"]);
        refused(&bench_in(&work, &["report", &run, "--out", out]), &["refuses this one"]);
    }
    // a site over its own entries folder or over the runs it shows
    let runs = tmp.path().join("runs");
    let o =
        bench_in(&work, &["site", "entries", "--runs", &run, "--entries", e, "--media", "none"]);
    refused(&o, &["entries"]);
    let o = bench_in(
        &work,
        &["site", runs.to_str().unwrap(), "--runs", &run, "--entries", e, "--media", "none"],
    );
    refused(&o, &["runs"]);
    assert_eq!(snapshot(tmp.path()), before);
}

#[test]
fn leaderboard_out_replaces_only_a_board_and_names_the_path_of_every_failure() {
    let tmp = tempfile::tempdir().unwrap();
    let entries = tmp.path().join("entries");
    fs::create_dir(&entries).unwrap();
    let e = entries.to_str().unwrap();
    let notes = tmp.path().join("README.md");
    fs::write(&notes, "# my notes\n").unwrap();
    let board =
        |out: &Path| bench(&["leaderboard", "--entries", e, "--out", out.to_str().unwrap()]);
    refused(&board(&notes), &["README.md", "not written by `spp-bench leaderboard`"]);
    assert_eq!(fs::read_to_string(&notes).unwrap(), "# my notes\n");
    refused(&board(tmp.path()), &["is a folder"]);
    refused(&board(&tmp.path().join("no/such/board.md")), &["no/such/board.md"]);
    let ours = tmp.path().join("LEADERBOARD.md");
    assert!(board(&ours).status.success());
    assert!(board(&ours).status.success(), "a board it wrote is replaced");
    // submit: an entries path that is a file is refused, naming it
    let run = a_run(&tmp.path().join("runs"));
    let o = bench(&["submit", &run, "--name", "x", "--entries", notes.to_str().unwrap()]);
    refused(&o, &["README.md"]);
    assert_eq!(fs::read_to_string(&notes).unwrap(), "# my notes\n");
}

#[test]
fn run_refuses_recordings_over_user_files_before_it_trains() {
    let tmp = tempfile::tempdir().unwrap();
    let mine = tmp.path().join("mine.mcap");
    fs::write(&mine, "not a recording").unwrap();
    let out = tmp.path().join("runs");
    let o = line_run(&out, "r", "200", "1", &["--record-mcap", mine.to_str().unwrap()]);
    refused(&o, &["mine.mcap", "not written by"]);
    assert_eq!(fs::read_to_string(&mine).unwrap(), "not a recording");
    assert!(!out.join("r").exists(), "the run started before the recording was checked");
    let o = line_run(&out, "r", "200", "1", &["--record-mcap", tmp.path().to_str().unwrap()]);
    refused(&o, &["is a folder"]);
    let o = line_run(&out, "r", "200", "1", &["--record-mcap", "/no/such/dir/ep.mcap"]);
    refused(&o, &["/no/such/dir/ep.mcap", "does not exist"]);
    // a recording it wrote is replaced by the next run's
    let ep = tmp.path().join("ep.mcap");
    let first = line_run(&out, "a", "200", "1", &["--record-mcap", ep.to_str().unwrap()]);
    assert!(first.status.success(), "{}", stderr(&first));
    let second = line_run(&out, "b", "200", "1", &["--record-mcap", ep.to_str().unwrap()]);
    assert!(second.status.success(), "{}", stderr(&second));
    // --out that is a file: one message, with the path
    let file = tmp.path().join("afile");
    fs::write(&file, "mine").unwrap();
    refused(&line_run(&file, "r", "200", "1", &[]), &["afile"]);
    assert_eq!(fs::read_to_string(&file).unwrap(), "mine");
}

#[test]
fn calibrate_and_measure_write_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    let traj = tmp.path().join("traj.jsonl");
    let lines: Vec<String> = (0..300).map(|i| format!("{{\"agent\": [{}]}}", i % 7)).collect();
    fs::write(&traj, lines.join("\n")).unwrap();
    let before = snapshot(tmp.path());
    let o = bench_in(tmp.path(), &["calibrate", "--task", "line", "--steps", "600", "--envs", "2"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = bench_in(tmp.path(), &["measure", "traj.jsonl", "--measure", "std"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(snapshot(tmp.path()), before);
}

#[test]
fn the_error_checker_finds_repeats_and_pathless_os_errors() {
    let repeated = "error: r/run.json:3: malformed record: EOF while parsing: r/run.json:3: malformed record: EOF while parsing";
    assert!(!error_message_faults(repeated).is_empty());
    assert!(!error_message_faults("error: Is a directory (os error 21)").is_empty());
    let good = "error: cannot write out/table.md: Is a directory (os error 21)";
    assert!(error_message_faults(good).is_empty(), "{:?}", error_message_faults(good));
}
