//! The `oracle-reset` regime end to end: the backward oracle drives each env back after every
//! phase (env steps, counted apart), a failed return spends a real reset, the run is a track
//! of its own, and the same seed gives the same records.

use crate::common;

use std::fs;

use common::{bench, line_run, stderr, stdout};
use serde_json::Value;

fn records(dir: &std::path::Path) -> (Value, Vec<Value>) {
    let run: Value =
        serde_json::from_str(&fs::read_to_string(dir.join("run.json")).unwrap()).unwrap();
    let phases = fs::read_to_string(dir.join("train.jsonl"))
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    (run, phases)
}

#[test]
fn every_phase_ends_in_a_scripted_return_and_only_failed_returns_reset() {
    let tmp = tempfile::tempdir().unwrap();
    let o = line_run(
        tmp.path(),
        "orr",
        "3000",
        "5",
        &["--agent", "random", "--regime", "oracle-reset"],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("scripted returns (oracle-reset): "), "{}", stdout(&o));
    let (run, phases) = records(&tmp.path().join("orr"));
    assert_eq!(run["track"], "state/custom+oracle-reset");
    let c = &run["counters"];
    let s = &c["scripted"];
    assert_eq!(s["returns"], c["phases"], "one return per phase end");
    let failed = s["returns"].as_u64().unwrap() - s["returns_reached"].as_u64().unwrap();
    assert_eq!(c["resets_by_cause"]["regime"].as_u64().unwrap(), failed);
    assert!(s["return_steps"].as_u64().unwrap() > 0);
    let mut return_steps = 0;
    for p in &phases {
        let r = &p["scripted_return"];
        return_steps += r["steps"].as_u64().unwrap();
        let reached = r["reached"].as_bool().unwrap();
        match p["reset"].as_str() {
            None => assert!(reached, "{p}"),
            Some(cause) => assert!(!reached && cause == "regime" || cause == "fault", "{p}"),
        }
    }
    assert_eq!(return_steps, s["return_steps"].as_u64().unwrap());
    // The returns' steps are env steps: the run stops at its budget counting them.
    assert!(c["env_steps"].as_u64().unwrap() >= 3000);
}

#[test]
fn the_same_seed_gives_the_same_oracle_reset_records() {
    let tmp = tempfile::tempdir().unwrap();
    let args = ["--agent", "random", "--regime", "oracle-reset", "--seed", "4"];
    for id in ["a", "b"] {
        let o = line_run(tmp.path(), id, "1600", "3", &args);
        assert!(o.status.success(), "{}", stderr(&o));
    }
    let read = |id: &str| fs::read(tmp.path().join(id).join("train.jsonl")).unwrap();
    assert_eq!(read("a"), read("b"));
}

#[test]
fn spp_returns_by_the_backward_oracle_with_real_physics() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().to_str().unwrap();
    let o = bench(&[
        "run",
        "--task",
        "spp",
        "--split",
        "train",
        "--agent",
        "oracle",
        "--regime",
        "oracle-reset",
        "--train-steps",
        "1200",
        "--eval-every",
        "1200",
        "--episodes",
        "2",
        "--envs",
        "2",
        "--out",
        out,
        "--run-id",
        "spp",
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let (run, phases) = records(&tmp.path().join("spp"));
    let s = &run["counters"]["scripted"];
    assert!(s["returns"].as_u64().unwrap() >= 4, "{s}");
    assert_eq!(
        s["returns"], s["returns_reached"],
        "the SPP backward oracle brings every solved phase back: {s}"
    );
    assert_eq!(run["counters"]["resets"], 2, "the initial resets only");
    assert!(phases.iter().all(|p| p["success"] == true && p["reset"].is_null()));
}

#[test]
fn a_task_without_a_backward_oracle_is_refused_by_name() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().to_str().unwrap();
    let o = bench(&[
        "run",
        "--task",
        "objectnav",
        "--split",
        "val",
        "--agent",
        "random",
        "--regime",
        "oracle-reset",
        "--train-steps",
        "100",
        "--eval-every",
        "100",
        "--episodes",
        "1",
        "--envs",
        "1",
        "--out",
        out,
        "--quiet",
    ]);
    assert!(!o.status.success());
    let err = stderr(&o);
    assert!(err.contains("oracle-reset") && err.contains("backward oracle"), "{err}");
    assert_eq!(fs::read_dir(tmp.path()).unwrap().count(), 0, "nothing written");
}
