//! The request `spp_bench.VectorEnv` builds its native env from (JSON; every value checked
//! here, in Rust, with the error naming the accepted values).

use std::collections::BTreeMap;

use pyo3::prelude::*;
use spp_benchmark::harness::EpisodeStart;
use spp_benchmark::{TaskFactory, TaskSpec};
use spp_runner::limits;

use crate::env_state::{Autoreset, EnvSettings};
use crate::{errors, registry};

/// What `spp_bench.VectorEnv` asks the native env for (an unknown field is refused).
#[derive(Debug, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct EnvRequest {
    /// Task name or ID.
    task: String,
    /// Any `--regime` value.
    regime: String,
    /// `state` or `rgb`.
    obs_mode: String,
    /// Task options.
    options: BTreeMap<String, String>,
    /// K (signed, so a negative one is named).
    num_envs: i64,
    /// Run seed.
    seed: u64,
    /// Worker threads.
    threads: i64,
    /// `next-step` or `same-step`.
    autoreset: String,
    /// The split resets draw from (absent: the training split).
    #[serde(default)]
    split: Option<String>,
    /// What follows every reset: `reset` (absent) or `solved`.
    #[serde(default)]
    start: Option<String>,
}

/// The task, its spec and the env settings `request_json` asks for, every value checked
/// (the regime is built once to refuse a bad name now, not at the first reset).
pub fn settings_of(
    request_json: &str,
) -> PyResult<(&'static dyn TaskFactory, TaskSpec, EnvSettings)> {
    let request: EnvRequest = serde_json::from_str(request_json)
        .map_err(|e| errors::value(format!("env request: {e}")))?;
    let factory = registry::factory(&request.task)?;
    let obs_mode = registry::obs_mode(&request.obs_mode)?;
    let num_envs = limits::count_from("num_envs", request.num_envs, limits::MAX_ENVS as u64)
        .map_err(errors::value)? as usize;
    let threads = limits::count_from("threads", request.threads, limits::MAX_THREADS as u64)
        .map_err(errors::value)? as usize;
    let autoreset = match request.autoreset.as_str() {
        "next-step" => Autoreset::NextStep,
        "same-step" => Autoreset::SameStep,
        other => {
            return Err(errors::value(format!(
                "autoreset mode `{other}`; accepted: next-step, same-step"
            )))
        }
    };
    if let Some(split) = &request.split {
        factory.split(split).map_err(|e| errors::value(e.to_string()))?;
    }
    let start = match &request.start {
        Some(s) => EpisodeStart::parse(s).map_err(|e| errors::value(e.to_string()))?,
        None => EpisodeStart::Reset,
    };
    let spec = registry::spec(factory, obs_mode, &request.options)?;
    let regime = crate::registry::regime(&request.regime, &spec)
        .map_err(|e| errors::value(e.to_string()))?;
    spp_benchmark::harness::check_scripts(factory, &spec, regime.returns_by_script(), start)
        .map_err(|e| errors::value(e.to_string()))?;
    let settings = EnvSettings {
        regime: request.regime,
        obs_mode,
        options: request.options,
        num_envs,
        seed: request.seed,
        threads,
        autoreset,
        split: request.split,
        start,
    };
    Ok((factory, spec, settings))
}
