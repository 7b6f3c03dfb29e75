//! The scripted oracle solves every split of every registered task through the CLI, as the
//! default agent: one table-driven test over the registry (a task or split added later is
//! covered without a new test). Each run checks what `run.json` records of the protocol.

use crate::common;

use std::fs;

use common::{bench, stderr};
use spp_benchmark::results::{read_jsonl, EvalRecord};
use spp_benchmark::{ObsMode, TaskOptions};
use spp_runner::{training_spec, Registry};

/// Evaluation episodes per split: enough to see the oracle fail, few enough for CI.
const EPISODES: &str = "8";

#[test]
fn the_default_agent_is_the_oracle_and_it_solves_every_split_of_every_task() {
    let registry = Registry::load().unwrap();
    let tmp = tempfile::tempdir().unwrap();
    let mut ran = 0;
    for factory in registry.tasks() {
        let task = factory.id().name;
        let spec = training_spec(factory.as_ref(), ObsMode::State, &TaskOptions::new()).unwrap();
        if factory.oracle(&spec).is_none() {
            continue;
        }
        for split in factory.splits() {
            let id = format!("{task}-{}", split.name);
            let out = tmp.path().to_str().unwrap();
            let o = bench(&[
                "run",
                "--task",
                &task,
                "--split",
                &split.name,
                "--episodes",
                EPISODES,
                "--out",
                out,
                "--run-id",
                &id,
                "--quiet",
            ]);
            assert!(o.status.success(), "{id}: {}", stderr(&o));
            let dir = tmp.path().join(&id);
            let run: serde_json::Value =
                serde_json::from_str(&fs::read_to_string(dir.join("run.json")).unwrap()).unwrap();
            assert_eq!(run["settings"]["agent"], "oracle", "{id}: the default agent");
            assert_eq!(run["provenance"]["task"]["name"], task.as_str(), "{id}");
            assert_eq!(run["settings"]["num_envs"], spec.defaults.num_envs, "{id}: the task's K");
            let evals: Vec<EvalRecord> = read_jsonl(&dir.join("eval.jsonl")).unwrap();
            let e = &evals[0];
            assert!(
                e.success_rate >= 0.875,
                "{id}: the oracle solved {} of {}",
                e.successes,
                e.episodes
            );
            assert!(e.mean_length <= f64::from(spec.defaults.eval_episode_len), "{id}");
            if let Some(spl) = e.metrics.get("spl") {
                assert!(*spl > 0.8, "{id}: SPL {spl}");
            }
            ran += 1;
        }
    }
    assert!(ran >= 10, "every split of the paper's tasks and the line world ran ({ran})");
}
