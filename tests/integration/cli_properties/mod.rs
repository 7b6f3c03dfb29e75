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
use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use rand::rngs::StdRng;
use rand::SeedableRng;
use serde_json::Value;

use crate::common::{error_message_faults, line_run};

/// Cases CI runs (about a minute on two cores).
const CI_CASES: usize = 60;
/// A process that takes longer is stopped (a long training run is not a finding).
const CASE_TIMEOUT: Duration = Duration::from_secs(20);

mod argv;
mod sandbox;

use argv::{argv, cli_spec};
use sandbox::{files, sandbox, Sandbox};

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
