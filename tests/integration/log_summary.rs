//! A claim record that keeps `train-summary.json` (`scripts/summarize-log`) in place of its
//! phase log: the summary adds up to the log and names its hash, and `report` reads the record
//! without the log, saying which trace it leaves out.

use std::fs;
use std::path::Path;
use std::process::Command;

use sha2::{Digest, Sha256};

use crate::common::{bench, line_run, stderr};

#[test]
fn a_record_with_a_log_summary_in_place_of_its_log_reports_without_its_trace() {
    let tmp = tempfile::tempdir().unwrap();
    let runs = tmp.path().join("runs");
    // ours-std on the line world: its phase log has measure values.
    let args = ["--agent", "random", "--regime", "ours-std", "--seed", "1"];
    let o = line_run(&runs, "ours-std-1", "600", "4", &args);
    assert!(o.status.success(), "{}", stderr(&o));
    let dir = runs.join("ours-std-1");
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("scripts/summarize-log");
    let o = Command::new("python3").arg(&script).arg(&dir).output().expect("python3 runs");
    assert!(o.status.success(), "{}", stderr(&o));

    let log = fs::read(dir.join("train.jsonl")).unwrap();
    let summary: serde_json::Value =
        serde_json::from_slice(&fs::read(dir.join("train-summary.json")).unwrap()).unwrap();
    let hash: String = Sha256::digest(&log).iter().map(|b| format!("{b:02x}")).collect();
    assert_eq!(summary["log"]["sha256"], hash.as_str());
    let lines = log.iter().filter(|&&b| b == b'\n').count() as u64;
    assert_eq!(summary["log"]["lines"], lines);
    let intervals = summary["intervals"].as_array().unwrap();
    assert_eq!(intervals.len(), 3, "one per checkpoint after the start: {summary}");
    assert_eq!(intervals[2]["steps_to"], 600);
    let sum = |field: &str| -> u64 {
        let kinds = intervals.iter().flat_map(|i| i["phases"].as_object().unwrap().values());
        kinds.map(|k| k[field].as_u64().unwrap()).sum()
    };
    assert_eq!(sum("phases"), lines);
    let text = String::from_utf8(log).unwrap();
    assert_eq!(sum("successes"), text.matches("\"success\":true").count() as u64);
    assert!(intervals.iter().any(|i| !i["measures"].as_object().unwrap().is_empty()));

    fs::remove_file(dir.join("train.jsonl")).unwrap();
    let out = tmp.path().join("report");
    let o = bench(&["report", runs.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let index = fs::read_to_string(out.join("index.md")).unwrap();
    assert!(index.contains("Not traced") && index.contains("`ours-std-1`"), "{index}");
    assert!(!out.join("trace_ours-std-1.png").exists());

    // Without log and summary the record is incomplete: refused, naming the log.
    fs::remove_file(dir.join("train-summary.json")).unwrap();
    let bad = bench(&["report", runs.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert!(!bad.status.success());
    assert!(stderr(&bad).contains("train.jsonl"), "{}", stderr(&bad));
}
