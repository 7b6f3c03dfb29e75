//! `spp-bench` on RM-ObjectNav end to end (the oracle on every split, with its SPL:
//! `cli_oracles.rs`): an rgb evaluation, soft-End training under
//! `ours-std` (the measure's resets) and the episodic regime's hard End, and bad input.

use crate::common;

use common::{assert_each_fails, bench, stderr, stdout};
use spp_benchmark::results::{read_jsonl, PhaseRecord};

#[test]
fn an_rgb_evaluation_renders_the_view_and_succeeds() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().to_str().unwrap();
    let o = bench(&[
        "run",
        "--split",
        "val",
        "--obs-mode",
        "rgb",
        "--episodes",
        "2",
        "--out",
        out,
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("val   ┆ 1.000 ["), "{}", stdout(&o));
}

/// Trains the random agent for `steps` under `regime` with 4 envs; returns stdout and the
/// phase records.
fn train_random(regime: &str, steps: &str) -> (String, Vec<PhaseRecord>) {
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
        regime,
        "--envs",
        "4",
        "--train-steps",
        steps,
        "--eval-every",
        steps,
        "--episodes",
        "2",
        "--out",
        out,
        "--run-id",
        "r",
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    (stdout(&o), read_jsonl(&tmp.path().join("r/train.jsonl")).unwrap())
}

#[test]
fn soft_end_training_lets_the_std_measure_decide_and_episodic_uses_the_hard_end() {
    // Soft End: a random agent's wrong Ends do not end phases, so failed phases run their 300
    // steps. The random walk spreads over more than the paper's 0.1 m, so a raised threshold
    // makes every failed phase "low": ours-std then resets after every second one.
    let (s, phases) = train_random("ours-std:threshold.agent=5", "6000");
    let failed: Vec<&PhaseRecord> = phases.iter().filter(|p| !p.success).collect();
    assert!(!failed.is_empty(), "{s}");
    assert!(failed.iter().all(|p| p.length == 300), "a wrong End ended a soft-End phase: {s}");
    let resets = phases.iter().map(|p| p.total_resets).max().unwrap();
    // Five 300-step phases per env, nearly all failed: about one reset per two.
    assert!(resets >= 4 + 4, "the std measure did not reset: {s}");
    assert!(failed.iter().all(|p| p.measures.iter().any(|m| m.name == "std/agent")), "{s}");
    // Episodic: the hard End ends a phase at the first End, so phases are short.
    let (s, phases) = train_random("episodic", "3000");
    let short = phases.iter().filter(|p| p.length < 300).count();
    assert!(short * 10 >= phases.len() * 9, "episodic training must use the hard End: {s}");
}

#[test]
fn objectnav_bad_input_names_the_bad_value() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().to_str().unwrap();
    let cases: [(&[&str], &str); 3] = [
        (&["run", "--task", "objectnav", "--split", "vall", "--out", out], "val"),
        (
            &["run", "--task", "objectnav", "--split", "val", "--option", "rooms=3", "--out", out],
            "rooms",
        ),
        (
            &[
                "run",
                "--task",
                "objectnav",
                "--split",
                "val",
                "--regime",
                "periodic-forever",
                "--out",
                out,
            ],
            "periodic",
        ),
    ];
    assert_each_fails(&cases, tmp.path());
}
