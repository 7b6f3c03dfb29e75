//! Bad input by property: random argument vectors built from the CLI's own clap definitions
//! (`spp-bench cli-spec`), over a sandbox holding a user's files, copies of committed run
//! folders (some mutated at random: cut short, bytes flipped, lines duplicated, files removed)
//! and a stopped run. For every vector: no panic; no temporary file left; the user's files and
//! everything outside the sandbox untouched; the input run folders untouched unless the vector
//! resumes one; an exit 0 leaves only whole outputs (every JSON file parses, every run folder it
//! made is complete); every error line names its path and says each cause once.
//!
//! CI runs a bounded number of cases from a fixed seed; `SPP_PROPERTY_CASES` (count) or
//! `SPP_PROPERTY_SECONDS` (time) and `SPP_PROPERTY_SEED` run longer or other draws (a failure
//! prints the seed and case to replay).

use std::collections::BTreeMap;
use std::fs;
use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use rand::rngs::StdRng;
use rand::seq::IndexedRandom;
use rand::{Rng, SeedableRng};
use serde_json::Value;

use crate::common::{bench, error_message_faults, line_run, stderr};

/// Cases CI runs (about a minute on two cores).
const CI_CASES: usize = 60;
/// A process that takes longer is stopped (a long training run is not a finding).
const CASE_TIMEOUT: Duration = Duration::from_secs(20);
/// The committed runs the sandbox copies.
const RUNS: [&str; 2] = [
    "docs/reference/runs/line-oracle-episodic-short-s1",
    "docs/reference/runs/line-oracle-ours-std-short-s1",
];

#[derive(Debug)]
struct ArgSpec {
    long: Option<String>,
    id: String,
    positional: bool,
    takes_value: bool,
    required: bool,
    multiple: bool,
    possible: Vec<String>,
}

fn cli_spec() -> Vec<(Vec<String>, Vec<ArgSpec>)> {
    let o = bench(&["cli-spec"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: Value = serde_json::from_slice(&o.stdout).unwrap();
    v.as_array()
        .unwrap()
        .iter()
        .map(|c| {
            let command = c["command"]
                .as_array()
                .unwrap()
                .iter()
                .map(|s| s.as_str().unwrap().into())
                .collect();
            let args = c["args"]
                .as_array()
                .unwrap()
                .iter()
                .map(|a| ArgSpec {
                    long: a["long"].as_str().map(String::from),
                    id: a["id"].as_str().unwrap().into(),
                    positional: a["positional"].as_bool().unwrap(),
                    takes_value: a["takes_value"].as_bool().unwrap(),
                    required: a["required"].as_bool().unwrap(),
                    multiple: a["multiple"].as_bool().unwrap(),
                    possible: a["possible_values"]
                        .as_array()
                        .unwrap()
                        .iter()
                        .map(|s| s.as_str().unwrap().into())
                        .collect(),
                })
                .collect();
            (command, args)
        })
        .collect()
}

/// The sandbox of one case: `outer/sandbox` (the commands' current folder) with the user's
/// files, run folder copies and a stopped run; `outer` holds one user file beside it.
struct Sandbox {
    outer: tempfile::TempDir,
    root: PathBuf,
    runs: Vec<PathBuf>,
    user_files: Vec<PathBuf>,
}

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn copy_dir(from: &Path, to: &Path) {
    fs::create_dir_all(to).unwrap();
    for e in fs::read_dir(from).unwrap() {
        let e = e.unwrap();
        let target = to.join(e.file_name());
        if e.file_type().unwrap().is_dir() {
            copy_dir(&e.path(), &target);
        } else {
            fs::copy(e.path(), target).unwrap();
        }
    }
}

/// Mutates one file of `run` at random (or removes it).
fn mutate(run: &Path, rng: &mut StdRng) {
    let files: Vec<PathBuf> =
        fs::read_dir(run).unwrap().map(|e| e.unwrap().path()).filter(|p| p.is_file()).collect();
    let Some(file) = files.choose(rng) else { return };
    let mut bytes = fs::read(file).unwrap();
    match rng.random_range(0..6) {
        0 => bytes.truncate(rng.random_range(0..=bytes.len())),
        1 => {
            for _ in 0..rng.random_range(1..8) {
                if !bytes.is_empty() {
                    let i = rng.random_range(0..bytes.len());
                    bytes[i] ^= 1 << rng.random_range(0..8);
                }
            }
        }
        2 => {
            let text = String::from_utf8_lossy(&bytes).into_owned();
            let lines: Vec<&str> = text.lines().collect();
            if let Some(l) = lines.choose(rng) {
                bytes.extend_from_slice(format!("{l}\n").as_bytes());
            }
        }
        3 => {
            let text = String::from_utf8_lossy(&bytes);
            let swapped = match rng.random_range(0..3) {
                0 => text.replacen("0.", "NaN", 1),
                1 => text.replacen('1', "-1", 1),
                _ => text.replacen("\"", "", 1),
            };
            bytes = swapped.into_bytes();
        }
        4 => {
            fs::remove_file(file).unwrap();
            return;
        }
        _ => bytes.extend_from_slice(b"{\"garbage\": true\n"),
    }
    fs::write(file, bytes).unwrap();
}

fn sandbox(rng: &mut StdRng, stopped: &Path) -> Sandbox {
    let outer = tempfile::tempdir().unwrap();
    let root = outer.path().join("sandbox");
    fs::create_dir(&root).unwrap();
    fs::write(outer.path().join("outside.txt"), "the user's").unwrap();
    let mydocs = root.join("mydocs");
    fs::create_dir(&mydocs).unwrap();
    let mut user_files = vec![mydocs.join("thesis.tex"), root.join("notes.md")];
    for f in &user_files {
        fs::write(f, "the user's").unwrap();
    }
    let mut runs = Vec::new();
    for (i, r) in RUNS.iter().enumerate() {
        let to = root.join(format!("runs/r{i}"));
        copy_dir(&repo().join(r), &to);
        runs.push(to);
    }
    let bad = root.join("runs/bad");
    copy_dir(&repo().join(RUNS[0]), &bad);
    for _ in 0..rng.random_range(1..3) {
        mutate(&bad, rng);
    }
    runs.push(bad);
    let stopped_copy = root.join("stopped");
    copy_dir(stopped, &stopped_copy);
    runs.push(stopped_copy);
    fs::create_dir(root.join("entries")).unwrap();
    let in_entries = root.join("entries/mine.txt");
    fs::write(&in_entries, "the user's").unwrap();
    user_files.push(in_entries);
    user_files.push(outer.path().join("outside.txt"));
    Sandbox { outer, root, runs, user_files }
}

/// A value for the argument `a` of `command`.
fn value(a: &ArgSpec, s: &Sandbox, rng: &mut StdRng) -> String {
    if !a.possible.is_empty() && rng.random_bool(0.85) {
        return a.possible.choose(rng).unwrap().clone();
    }
    let path = |rng: &mut StdRng| a_path(s, rng);
    let id = a.id.as_str();
    let numbers = [
        "0",
        "1",
        "2",
        "3",
        "50",
        "200",
        "400",
        "-1",
        "abc",
        "1e99",
        "NaN",
        "18446744073709551616",
    ];
    let names = [
        "far",
        "train",
        "obj-ood",
        "pos-ood",
        "in-domain",
        "line",
        "spp",
        "sawyer-peg",
        "episodic",
        "ours-std",
        "periodic-200",
        "random",
        "oracle",
        "ppo",
        "std",
        "nope",
        "",
    ];
    match id {
        "out" | "entries" | "runs" | "results" | "resume" | "record_mcap" | "record_rerun"
        | "agent_config" | "trajectory" | "file" | "path" => path(rng),
        "train_steps" | "eval_every" | "episodes" | "envs" | "threads" | "seed" | "steps"
        | "repeat" | "keep_checkpoints" | "interrupt_at_step" | "phase_len" => {
            numbers.choose(rng).unwrap().to_string()
        }
        "options" | "agent_options" => {
            let kv = ["slip=0.2", "slip=NaN", "slip=2", "bogus=1", "=", "camera_px=16", "budget=2"];
            kv.choose(rng).unwrap().to_string()
        }
        "split_eval_every" => {
            ["far=400", "far=300", "x=1", "far=0"].choose(rng).unwrap().to_string()
        }
        "name" => ["entry-a", "bad name", "", "../x"].choose(rng).unwrap().to_string(),
        _ if rng.random_bool(0.3) => path(rng),
        _ if rng.random_bool(0.3) => numbers.choose(rng).unwrap().to_string(),
        _ => names.choose(rng).unwrap().to_string(),
    }
}

/// A path argument: new, the user's, the sandbox itself or its parent, an input run folder.
fn a_path(s: &Sandbox, rng: &mut StdRng) -> String {
    let mut options: Vec<String> = [
        "new-out",
        "mydocs",
        "notes.md",
        ".",
        "..",
        "entries",
        "runs",
        "deep/new/dir",
        "",
        "mydocs/thesis.tex",
    ]
    .iter()
    .map(|p| p.to_string())
    .collect();
    options.extend(s.runs.iter().map(|r| r.display().to_string()));
    options.choose(rng).unwrap().clone()
}

/// A vector that mostly parses: a writer's usual command with its output (and inputs) at a
/// random path, one value in three replaced by junk.
fn writer_argv(s: &Sandbox, rng: &mut StdRng) -> Vec<String> {
    let run = s.runs.choose(rng).unwrap().display().to_string();
    let p = a_path(s, rng);
    let mut v: Vec<String> = match rng.random_range(0..8) {
        0 => vec![
            "run",
            "--task",
            "line",
            "--split",
            "far",
            "--train-steps",
            "400",
            "--eval-every",
            "200",
            "--episodes",
            "1",
            "--envs",
            "2",
            "--out",
            &p,
            "--run-id",
            "r",
            "--quiet",
        ]
        .into_iter()
        .map(String::from)
        .collect(),
        1 => {
            let mut v: Vec<String> = [
                "run",
                "--task",
                "line",
                "--split",
                "far",
                "--train-steps",
                "200",
                "--episodes",
                "1",
                "--envs",
                "2",
                "--out",
                "new-runs",
                "--quiet",
                "--record-mcap",
            ]
            .into_iter()
            .map(String::from)
            .collect();
            v.push(p.clone());
            v
        }
        2 => vec!["run".into(), "--resume".into(), run.clone(), "--quiet".into()],
        3 => vec!["report".into(), run.clone(), "--out".into(), p.clone()],
        4 => vec![
            "site".into(),
            p.clone(),
            "--runs".into(),
            run.clone(),
            "--entries".into(),
            "entries".into(),
            "--media".into(),
            "none".into(),
        ],
        5 => vec![
            "submit".into(),
            run.clone(),
            "--name".into(),
            "e".into(),
            "--entries".into(),
            p.clone(),
        ],
        6 => vec![
            "leaderboard".into(),
            "--entries".into(),
            "entries".into(),
            "--out".into(),
            p.clone(),
        ],
        _ => vec!["measure".into(), p.clone(), "--measure".into(), "std".into()],
    };
    if rng.random_bool(0.25) {
        v.push("--force".into());
    }
    if rng.random_bool(0.33) && v.len() > 1 {
        let i = rng.random_range(1..v.len());
        let junk = ["", "NaN", "-1", "0", "../..", "a=b", "x\ty", "999999999999999999999"];
        v[i] = junk.choose(rng).unwrap().to_string();
    }
    v
}

fn argv(spec: &[(Vec<String>, Vec<ArgSpec>)], s: &Sandbox, rng: &mut StdRng) -> Vec<String> {
    if rng.random_bool(0.6) {
        return writer_argv(s, rng);
    }
    let (command, args) = spec.choose(rng).unwrap();
    let mut v = command.clone();
    for a in args {
        let include = if a.required { rng.random_bool(0.9) } else { rng.random_bool(0.35) };
        if !include {
            continue;
        }
        let count = if a.multiple { rng.random_range(1..3) } else { 1 };
        for _ in 0..count {
            if a.positional {
                v.push(value(a, s, rng));
                continue;
            }
            let Some(long) = &a.long else { continue };
            v.push(format!("--{long}"));
            if a.takes_value {
                v.push(value(a, s, rng));
            }
        }
    }
    // keep training runs short enough to finish (a timeout is not a finding)
    if command[0] == "run" && !v.iter().any(|a| a == "--train-steps") && rng.random_bool(0.8) {
        v.extend(["--train-steps".into(), "400".into()]);
    }
    if command[0] == "run" && !v.iter().any(|a| a == "--task") && rng.random_bool(0.6) {
        v.extend(["--task".into(), "line".into()]);
    }
    if command[0] == "site" && !v.iter().any(|a| a == "--media") {
        v.extend(["--media".into(), "none".into()]);
    }
    v
}

/// Every file under `dir` with its bytes.
fn files(dir: &Path) -> BTreeMap<PathBuf, Vec<u8>> {
    let mut out = BTreeMap::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        let Ok(entries) = fs::read_dir(&d) else { continue };
        for e in entries.flatten() {
            let p = e.path();
            if e.file_type().is_ok_and(|t| t.is_dir()) {
                stack.push(p);
            } else {
                out.insert(p.clone(), fs::read(&p).unwrap_or_default());
            }
        }
    }
    out
}

/// How a case ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Ending {
    Success,
    Refused,
    Stopped,
}

/// Runs one vector in its sandbox; returns how it ended and what is wrong (empty: nothing).
fn check_case(argv: &[String], s: &Sandbox) -> (Ending, Vec<String>) {
    let before = files(s.outer.path());
    let mut child = Command::new(env!("CARGO_BIN_EXE_spp-bench"))
        .current_dir(&s.root)
        .args(argv)
        .env("SPP_BENCH_NO_PROGRESS", "1")
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spp-bench starts");
    let started = Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break Some(status);
        }
        if started.elapsed() > CASE_TIMEOUT {
            let _ = child.kill();
            let _ = child.wait();
            break None;
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    let mut err = String::new();
    child.stderr.take().unwrap().read_to_string(&mut err).unwrap();
    let mut faults = Vec::new();
    let Some(status) = status else { return (Ending::Stopped, faults) }; // nothing to judge
    if status.code() == Some(101) || err.contains("panicked at") {
        faults.push(format!("panicked: {err}"));
    }
    for line in err.lines().filter(|l| l.starts_with("error: ")) {
        faults.extend(error_message_faults(line).into_iter().map(|f| format!("{line}: {f}")));
    }
    let after = files(s.outer.path());
    for p in after.keys() {
        let name = p.file_name().unwrap().to_string_lossy();
        if name.contains(".tmp-") || name.contains(".old-") {
            faults.push(format!("left a temporary file {}", p.display()));
        }
    }
    for f in &s.user_files {
        if before.get(f) != after.get(f) {
            faults.push(format!("changed or removed the user's {}", f.display()));
        }
    }
    let resumes = argv.iter().any(|a| a == "--resume");
    for run in &s.runs {
        let changed =
            before.iter().filter(|(p, _)| p.starts_with(run)).any(|(p, b)| after.get(p) != Some(b));
        if changed && !resumes {
            faults.push(format!("changed the input run folder {}", run.display()));
        }
    }
    // `..` (the sandbox's parent) is an output path a vector may name; nothing else outside
    let parent_named = argv.iter().any(|a| a == "..");
    let outside: Vec<&PathBuf> = after
        .keys()
        .filter(|p| !p.starts_with(&s.root) && !before.contains_key(*p))
        .filter(|_| !parent_named)
        .collect();
    if !outside.is_empty() {
        faults.push(format!("wrote outside its sandbox: {outside:?}"));
    }
    if status.success() {
        for (p, bytes) in &after {
            if before.get(p) == Some(bytes) {
                continue;
            }
            if p.extension().is_some_and(|e| e == "json")
                && serde_json::from_slice::<Value>(bytes).is_err()
            {
                faults.push(format!("exit 0 with a half-written {}", p.display()));
            }
            // a run folder `run` made (a site's raw/ copies a stopped run's record as it is)
            if argv[0] == "run" && p.file_name().is_some_and(|n| n == "run.json") && !resumes {
                let v: Value = serde_json::from_slice(bytes).unwrap_or_default();
                if v["status"] != "complete" {
                    faults.push(format!("exit 0 with an unfinished run {}", p.display()));
                }
            }
        }
    }
    (if status.success() { Ending::Success } else { Ending::Refused }, faults)
}

/// A stopped line-world run (checkpoint at 200, stopped at 300) the sandboxes copy.
fn stopped_run(dir: &Path) -> PathBuf {
    let o = line_run(dir, "stopped", "600", "2", &["--interrupt-at-step", "300"]);
    assert!(!o.status.success());
    dir.join("stopped")
}

#[test]
fn random_argument_vectors_over_a_users_files_and_mutated_runs_never_do_harm() {
    let spec = cli_spec();
    assert!(spec.len() >= 9, "cli-spec lists {} commands", spec.len());
    let seed: u64 =
        std::env::var("SPP_PROPERTY_SEED").ok().and_then(|s| s.parse().ok()).unwrap_or(7);
    let cases: Option<usize> =
        std::env::var("SPP_PROPERTY_CASES").ok().and_then(|s| s.parse().ok());
    let seconds: Option<u64> =
        std::env::var("SPP_PROPERTY_SECONDS").ok().and_then(|s| s.parse().ok());
    let cases = cases.unwrap_or(if seconds.is_some() { usize::MAX } else { CI_CASES });
    let deadline = seconds.map(|s| Instant::now() + Duration::from_secs(s));
    let base = tempfile::tempdir().unwrap();
    let stopped = stopped_run(base.path());
    let mut rng = StdRng::seed_from_u64(seed);
    let mut findings = Vec::new();
    let mut done = 0;
    let mut endings: BTreeMap<(String, Ending), usize> = BTreeMap::new();
    while done < cases && deadline.is_none_or(|d| Instant::now() < d) {
        let s = sandbox(&mut rng, &stopped);
        let v = argv(&spec, &s, &mut rng);
        let (ending, faults) = check_case(&v, &s);
        if !faults.is_empty() {
            findings.push(format!("seed {seed} case {done}: spp-bench {v:?}: {faults:?}"));
        }
        *endings.entry((v[0].clone(), ending)).or_default() += 1;
        done += 1;
    }
    eprintln!(
        "property cases: {done} (seed {seed}), {} findings; by command and ending:",
        findings.len()
    );
    for ((command, ending), n) in &endings {
        eprintln!("  {command:12} {ending:?}: {n}");
    }
    assert!(findings.is_empty(), "{} of {done} cases:\n{}", findings.len(), findings.join("\n"));
}
