//! `evaluate`: one split's official seeded evaluation of a policy, without training.

use std::collections::BTreeMap;

use pyo3::prelude::*;
use spp_benchmark::harness::{evaluate as run_evaluation, EvalSpec, Workers};
use spp_runner::limits;

use crate::policy::EvalAgent;
use crate::{errors, registry, run_folder};

/// Evaluates `policy` (a callable or a Rust agent name) on `split` of `task`; returns the
/// `eval.jsonl` record as JSON (checkpoint 0, no training steps or resets).
#[pyfunction]
#[pyo3(signature = (policy, task, split, episodes, obs_mode, options, greedy, threads, agent_name))]
#[allow(clippy::too_many_arguments)]
pub fn evaluate(
    py: Python<'_>,
    policy: Bound<'_, PyAny>,
    task: &str,
    split: &str,
    episodes: Option<u32>,
    obs_mode: &str,
    options: BTreeMap<String, String>,
    greedy: bool,
    threads: usize,
    agent_name: &str,
) -> PyResult<String> {
    let factory = registry::factory(task)?;
    let obs_mode = registry::obs_mode(obs_mode)?;
    let spec = registry::spec(factory, obs_mode, &options)?;
    if let Some(e) = episodes {
        limits::check_episodes(e)
            .map_err(|m| errors::value(format!("{m}, or None for the split's")))?;
    }
    limits::check_threads(threads).map_err(errors::value)?;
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
    let summary = summary.map_err(|e| {
        let fallback = errors::harness(e);
        agent.error_or(fallback)
    })?;
    let record = summary.record(&eval_spec, 0, 0, 0);
    serde_json::to_string(&record).map_err(|e| errors::value(e.to_string()))
}
