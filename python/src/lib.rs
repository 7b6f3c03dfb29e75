//! `spp_bench._native`: the Rust core of the `spp_bench` Python package.
//!
//! A thin layer over the spp-bench harness: [`vec_env::NativeVecEnv`] drives the same
//! lockstep core as the CLI's trainer, [`evaluate::evaluate`] runs the official seeded
//! evaluation, and run folders are written by the same result code. The Python package adds
//! Gymnasium's spaces, masks and docstrings on top.

mod actions;
mod env_request;
mod env_state;
mod errors;
mod evaluate;
mod obs;
mod policy;
mod registry;
mod report;
mod run_folder;
mod run_resume;
mod run_state;
mod train;
mod vec_env;
mod viewer;

use pyo3::prelude::*;

/// The registered tasks as JSON: id, description, splits (name, role, episodes), modes,
/// options.
#[pyfunction]
fn tasks_json() -> PyResult<String> {
    let tasks: Vec<serde_json::Value> = registry::registry()?
        .tasks()
        .iter()
        .map(|t| {
            serde_json::json!({
                "id": t.id().to_string(),
                "name": t.id().name,
                "description": t.description(),
                "splits": t.splits().iter().map(|s| serde_json::json!({
                    "name": s.name, "role": s.role, "episodes": s.episodes,
                })).collect::<Vec<_>>(),
                "obs_modes": t.obs_modes().iter().map(|m| m.as_str()).collect::<Vec<_>>(),
                "options": t.options().iter().map(|o| o.name.clone()).collect::<Vec<_>>(),
            })
        })
        .collect();
    Ok(serde_json::Value::Array(tasks).to_string())
}

/// The Rust agents `policy="..."` accepts, as (name, description) pairs.
#[pyfunction]
fn rust_agents() -> Vec<(String, String)> {
    spp_runner::AGENTS.iter().map(|a| (a.name.to_string(), a.description.to_string())).collect()
}

/// Versions and provenance of this build: (crate version, git commit).
#[pyfunction]
fn build_info() -> (String, String) {
    (spp_runner::CRATE_VERSION.to_string(), spp_runner::GIT_COMMIT.to_string())
}

/// Goal kind names in the order of their `goal_kind` codes (Rust's `GoalKind::ALL`).
#[pyfunction]
fn goal_kinds() -> Vec<&'static str> {
    spp_benchmark::GoalKind::ALL.iter().map(|k| k.as_str()).collect()
}

/// Reset cause names in the order of their `info["reset_cause"]` codes (`ResetCause::ALL`).
#[pyfunction]
fn reset_causes() -> Vec<&'static str> {
    spp_benchmark::harness::ResetCause::ALL.iter().map(|c| c.as_str()).collect()
}

/// The bounds of a run's counts (`spp_runner::limits`, the CLI's and the runner's):
/// `(max_envs, max_threads, max_episodes)`.
#[pyfunction]
fn limits() -> (usize, usize, u32) {
    use spp_runner::limits::{MAX_ENVS, MAX_EPISODES, MAX_THREADS};
    (MAX_ENVS, MAX_THREADS, MAX_EPISODES)
}

/// Refuses evaluation splits that name one twice (`spp_runner::limits::check_splits_once`, the
/// rule the CLI and the runner apply): a `ValueError` naming the split.
#[pyfunction]
fn check_splits(splits: Vec<String>) -> PyResult<()> {
    spp_runner::limits::check_splits_once(&splits).map_err(errors::value)
}

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<vec_env::NativeVecEnv>()?;
    m.add_function(wrap_pyfunction!(evaluate::evaluate, m)?)?;
    m.add_function(wrap_pyfunction!(tasks_json, m)?)?;
    m.add_function(wrap_pyfunction!(check_splits, m)?)?;
    m.add_function(wrap_pyfunction!(rust_agents, m)?)?;
    m.add_function(wrap_pyfunction!(build_info, m)?)?;
    m.add_function(wrap_pyfunction!(goal_kinds, m)?)?;
    m.add_function(wrap_pyfunction!(reset_causes, m)?)?;
    m.add_function(wrap_pyfunction!(limits, m)?)?;
    m.add_function(wrap_pyfunction!(train::train_run, m)?)?;
    m.add_function(wrap_pyfunction!(train::check_run, m)?)?;
    m.add_function(wrap_pyfunction!(report::write_report, m)?)?;
    m.add("RunInterrupted", m.py().get_type::<errors::RunInterrupted>())?;
    Ok(())
}
