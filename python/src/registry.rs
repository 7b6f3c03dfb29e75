//! The process-wide registry (loaded once) and the specs of its tasks.

use std::sync::OnceLock;

use pyo3::prelude::*;
use spp_benchmark::{ObsMode, RegimeError, ResetRegime, TaskFactory, TaskOptions, TaskSpec};
use spp_runner::Registry;

use crate::errors;

static REGISTRY: OnceLock<Registry> = OnceLock::new();

/// The registry of tasks (split files are embedded, so loading cannot depend on the cwd).
pub fn registry() -> PyResult<&'static Registry> {
    if let Some(r) = REGISTRY.get() {
        return Ok(r);
    }
    let loaded = Registry::load().map_err(errors::runner)?;
    Ok(REGISTRY.get_or_init(|| loaded))
}

/// The task called `name` (`spp` or `spp-v1`).
pub fn factory(name: &str) -> PyResult<&'static dyn TaskFactory> {
    registry()?.task(name).map_err(|e| errors::value(e.to_string()))
}

/// Parses an observation mode name.
pub fn obs_mode(name: &str) -> PyResult<ObsMode> {
    name.parse().map_err(errors::value)
}

/// The spec of a training instance of `factory` in `obs_mode` with `options` (this also
/// checks the options).
pub fn spec(
    factory: &dyn TaskFactory,
    obs_mode: ObsMode,
    options: &TaskOptions,
) -> PyResult<TaskSpec> {
    spp_runner::training_spec(factory, obs_mode, options).map_err(errors::runner)
}

/// The regime called `name` for `spec`, built by the registry (the one the CLI uses).
pub fn regime(name: &str, spec: &TaskSpec) -> Result<Box<dyn ResetRegime>, RegimeError> {
    match registry() {
        Ok(r) => r.regime(name, spec),
        Err(e) => Err(RegimeError::Config(e.to_string())),
    }
}
