//! Argument vectors: every subcommand's arguments read from `spp-bench cli-spec` (the clap
//! definitions), values drawn for them, and the writers' usual commands aimed at random paths.

use rand::rngs::StdRng;
use rand::seq::IndexedRandom;
use rand::Rng;
use serde_json::Value;

use super::sandbox::Sandbox;
use crate::common::{bench, stderr};

/// One argument of a subcommand, as `cli-spec` describes it.
#[derive(Debug)]
pub struct ArgSpec {
    long: Option<String>,
    id: String,
    positional: bool,
    takes_value: bool,
    required: bool,
    multiple: bool,
    possible: Vec<String>,
}

pub fn cli_spec() -> Vec<(Vec<String>, Vec<ArgSpec>)> {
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

/// The writers' usual commands: `{OUT}` is a random path, `{RUN}` an input run folder.
const WRITER_TEMPLATES: [&str; 8] = [
    "run --task line --split far --train-steps 400 --eval-every 200 --episodes 1 --envs 2 --out {OUT} --run-id r --quiet",
    "run --task line --split far --train-steps 200 --episodes 1 --envs 2 --out new-runs --quiet --record-mcap {OUT}",
    "run --resume {RUN} --quiet",
    "report {RUN} --out {OUT}",
    "site {OUT} --runs {RUN} --entries entries --media none",
    "submit {RUN} --name e --entries {OUT}",
    "leaderboard --entries entries --out {OUT}",
    "measure {OUT} --measure std",
];

/// A vector that mostly parses: a writer's usual command with its output (and inputs) at a
/// random path, one value in three replaced by junk.
fn writer_argv(s: &Sandbox, rng: &mut StdRng) -> Vec<String> {
    let run = s.runs.choose(rng).unwrap().display().to_string();
    let out = a_path(s, rng);
    let template = WRITER_TEMPLATES.choose(rng).unwrap();
    let fill = |word: &str| match word {
        "{OUT}" => out.clone(),
        "{RUN}" => run.clone(),
        w => w.to_string(),
    };
    let mut v: Vec<String> = template.split(' ').map(fill).collect();
    if rng.random_bool(0.25) {
        v.push("--force".into());
    }
    if rng.random_bool(0.33) {
        let i = rng.random_range(1..v.len());
        let junk = ["", "NaN", "-1", "0", "../..", "a=b", "x\ty", "999999999999999999999"];
        v[i] = junk.choose(rng).unwrap().to_string();
    }
    v
}

pub fn argv(spec: &[(Vec<String>, Vec<ArgSpec>)], s: &Sandbox, rng: &mut StdRng) -> Vec<String> {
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
