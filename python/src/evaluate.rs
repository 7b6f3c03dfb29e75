//! `evaluate`: one split's official seeded evaluation of a policy, without training.

use std::collections::BTreeMap;

use pyo3::prelude::*;
use spp_benchmark::harness::{evaluate as run_evaluation, EvalSpec, Workers};
use spp_runner::limits;

use crate::policy::EvalAgent;
use crate::{errors, registry, run_folder};

/// What `spp_bench.evaluate` asks for (JSON; an unknown field is refused).
#[derive(Debug, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct EvalRequest {
    /// Task name or ID.
    task: String,
    /// The split.
    split: String,
    /// Episodes (`None`: the split's own number; signed, so a negative one is named).
    episodes: Option<i64>,
    /// `state` or `rgb`.
    obs_mode: String,
    /// Task options.
    options: BTreeMap<String, String>,
    /// Greedy evaluation.
    greedy: bool,
    /// Worker threads.
    threads: i64,
    /// The policy's name in the record.
    agent_name: String,
}

/// Evaluates `policy` (a callable or a Rust agent name) as `request_json` (an `EvalRequest`)
/// asks; returns the `eval.jsonl` record as JSON (checkpoint 0, no training steps or resets).
#[pyfunction]
pub fn evaluate(py: Python<'_>, policy: Bound<'_, PyAny>, request_json: &str) -> PyResult<String> {
    let request: EvalRequest = serde_json::from_str(request_json)
        .map_err(|e| errors::value(format!("evaluation request: {e}")))?;
    let EvalRequest { task, split, episodes, obs_mode, options, greedy, threads, agent_name } =
        request;
    let (task, split, obs_mode, agent_name) =
        (task.as_str(), split.as_str(), obs_mode.as_str(), agent_name.as_str());
    let factory = registry::factory(task)?;
    let obs_mode = registry::obs_mode(obs_mode)?;
    let spec = registry::spec(factory, obs_mode, &options)?;
    let episodes = episodes
        .map(|e| limits::count_from("episodes", e, u64::from(limits::MAX_EPISODES)))
        .transpose()
        .map_err(|m| errors::value(format!("{m} per split, or None for the split's")))?
        .map(|e| e as u32);
    let threads = limits::count_from("threads", threads, limits::MAX_THREADS as u64)
        .map_err(errors::value)? as usize;
    let mut pools = run_folder::build_pools(factory, &[split.to_string()], obs_mode, &options)?;
    let pool = pools.remove(0);
    let mut agent = EvalAgent::resolve(&policy, agent_name, factory, &spec, true)?;
    let eval_spec = EvalSpec {
        task: factory.id(),
        split: split.to_string(),
        episodes: episodes.unwrap_or(pool.split().episodes),
        episode_len: spec.defaults.eval_episode_len,
        greedy,
    };
    let workers = Workers::new(threads).map_err(|e| errors::value(format!("threads: {e}")))?;
    let mut tasks = pool.into_tasks();
    let agent_ref = &mut agent;
    let summary = py.detach(|| {
        run_evaluation(&mut tasks, agent_ref.agent(), &eval_spec, &workers, &mut (), None)
    });
    let summary = summary.map_err(errors::harness)?;
    let record = summary.record(&eval_spec, 0, 0, 0);
    serde_json::to_string(&record).map_err(|e| errors::value(e.to_string()))
}
