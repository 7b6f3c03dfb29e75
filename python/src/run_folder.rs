//! Run folders written from Python: the same `run.json`, `train.jsonl`, `eval.jsonl` and
//! checkpoints as the CLI's (with `"driver": "python"` in `run.json`), through the runner's
//! record lifecycle and the harness's evaluation and checkpoints, so a stopped run resumes bit
//! for bit as a CLI run does.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use serde::{Deserialize, Serialize};
use spp_benchmark::harness::{
    check_split_eval_every, CheckpointSchedule, CheckpointStep, EvalPool, EvalSettings,
    HarnessError,
};
use spp_benchmark::results::{ComponentRecord, RunSettings};
use spp_benchmark::{ObsMode, TaskFactory, TaskOptions};
use spp_runner::{limits, RecordStart};

use crate::env_state::{Autoreset, EnvState};
use crate::errors;
use crate::policy::EvalAgent;
use crate::run_state::RunState;

/// What `spp_bench.Run` asks for (JSON from Python; an unknown field is refused).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunRequest {
    /// The folder that holds run folders.
    pub out: PathBuf,
    /// The run folder's name (`None`: the CLI's default id).
    pub run_id: Option<String>,
    /// The agent's name in results.
    pub agent_name: String,
    /// The agent's hyper-parameters, recorded in `run.json`.
    #[serde(default)]
    pub agent_params: serde_json::Value,
    /// Evaluation splits.
    pub splits: Vec<String>,
    /// Training env steps.
    pub train_steps: u64,
    /// Checkpoint interval in env steps.
    pub eval_every: u64,
    /// Splits evaluated on a longer interval of their own (a multiple of `eval_every`).
    #[serde(default)]
    pub split_eval_every: BTreeMap<String, u64>,
    /// Episodes per split (`None`: each split's own number).
    pub episodes: Option<u32>,
    /// Greedy evaluation (recorded).
    pub greedy: bool,
    /// Whether the agent reads the privileged channel.
    pub privileged_agent: bool,
    /// The Python process's command line.
    pub command_line: Vec<String>,
    /// Keep only the newest N checkpoints (`None`: all; on resume: what the run had).
    pub keep_checkpoints: Option<usize>,
    /// Resume a run last written by a build of another commit.
    #[serde(default)]
    pub allow_commit_change: bool,
}

/// Reads a request sent by `spp_bench.Run` (a `ValueError` naming a bad or unknown field).
pub fn parse_request(json: &str) -> PyResult<RunRequest> {
    serde_json::from_str(json).map_err(|e| errors::value(format!("run request: {e}")))
}

/// The vector env's part of a checkpoint, beyond the harness's.
#[derive(Debug, Serialize, Deserialize)]
pub(crate) struct DriverState {
    /// `next-step` or `same-step`.
    pub autoreset: String,
    /// Envs whose reset request waits for their next phase end.
    pub reset_requests: Vec<usize>,
}

pub(crate) fn autoreset_name(a: Autoreset) -> &'static str {
    match a {
        Autoreset::NextStep => "next-step",
        Autoreset::SameStep => "same-step",
    }
}

pub(crate) fn check_request(req: &RunRequest) -> PyResult<()> {
    if req.train_steps == 0 {
        return Err(errors::value("train_steps = 0; accepted: at least 1 (a Run trains)"));
    }
    limits::check_eval_every(req.eval_every).map_err(errors::value)?;
    if req.splits.is_empty() {
        return Err(errors::value("give at least one evaluation split"));
    }
    limits::check_splits_once(&req.splits).map_err(errors::value)?;
    check_split_eval_every(&req.split_eval_every, &req.splits, req.eval_every)
        .map_err(errors::value)?;
    match req.episodes {
        Some(0) => {
            return Err(errors::value(
                "episodes = 0; accepted: at least 1, or None for the split's",
            ))
        }
        Some(n) => limits::check_episodes(n).map_err(errors::value)?,
        None => {}
    }
    if let Some(n) = req.keep_checkpoints {
        limits::check_keep_checkpoints(n).map_err(errors::value)?;
    }
    Ok(())
}

/// The settings `req` gives a run of the env in `state`.
fn settings_of(state: &EnvState, req: &RunRequest) -> RunSettings {
    let s = &state.settings;
    RunSettings {
        task: state.factory.id(),
        train_split: state.factory.train_split().name.clone(),
        eval_splits: req.splits.clone(),
        split_eval_every: req.split_eval_every.clone(),
        options: s.options.clone(),
        obs_mode: s.obs_mode,
        agent: req.agent_name.clone(),
        agent_config: None,
        regime: s.regime.clone(),
        seed: s.seed,
        num_envs: s.num_envs,
        train_steps: req.train_steps,
        eval_every: req.eval_every,
        eval_episodes: req.episodes,
        greedy: req.greedy,
    }
}

/// The evaluation pools of `splits` (`EVAL_BATCH` tasks each, as the CLI's); an unknown split
/// is a `ValueError` naming the accepted ones.
pub fn build_pools(
    factory: &dyn TaskFactory,
    splits: &[String],
    obs_mode: ObsMode,
    options: &TaskOptions,
) -> PyResult<Vec<EvalPool>> {
    EvalPool::build(factory, splits, obs_mode, options, spp_runner::EVAL_BATCH).map_err(|e| match e
    {
        HarnessError::Config(message) => errors::value(message),
        HarnessError::Task { error, .. } => errors::task(error),
        other => errors::harness(other),
    })
}

pub(crate) fn eval_pools(state: &EnvState, splits: &[String]) -> PyResult<Vec<EvalPool>> {
    let s = &state.settings;
    build_pools(state.factory, splits, s.obs_mode, &s.options)
}

/// Refuses a run folder over an env that departs from the training protocol: resets drawn
/// from another split than the training split, or solved starts (data-collection envs).
fn check_protocol_env(state: &EnvState) -> PyResult<()> {
    let (settings, train) = (&state.settings, &state.factory.train_split().name);
    if let Some(split) = settings.split.as_ref().filter(|s| *s != train) {
        return Err(errors::value(format!(
            "a run trains on the task's training split `{train}`; this env draws resets from \
             `{split}` (a data-collection env); accepted: split=None or '{train}'"
        )));
    }
    if settings.start != spp_benchmark::harness::EpisodeStart::Reset {
        return Err(errors::value(format!(
            "a run trains from the reset's start state; this env starts `{}` (a \
             data-collection env: spp_bench.datasets); accepted: start='reset'",
            settings.start.as_str()
        )));
    }
    Ok(())
}

/// Creates the run folder of a new run (the env reset, not yet stepped) and points the env's
/// phase records at it; `save` fills each checkpoint's agent part.
pub fn attach(state: &mut EnvState, req: RunRequest, save: Option<Py<PyAny>>) -> PyResult<String> {
    if state.run.is_some() {
        return Err(PyRuntimeError::new_err("this env already writes a run folder"));
    }
    check_protocol_env(state)?;
    let core = state.core.as_ref().expect("checked by the caller");
    if core.total_steps() > 0 {
        return Err(PyRuntimeError::new_err(
            "a run must start right after reset(seed): this env has already stepped",
        ));
    }
    check_request(&req)?;
    let pools = eval_pools(state, &req.splits)?;
    let regime = crate::registry::regime(&state.settings.regime, &state.spec)
        .map_err(|e| errors::value(e.to_string()))?;
    let settings = settings_of(state, &req);
    let run_id = req.run_id.clone().unwrap_or_else(|| spp_runner::default_run_id(&settings));
    spp_runner::check_run_id(&run_id).map_err(|e| errors::value(e.to_string()))?;
    let start = RecordStart {
        run_id: run_id.clone(),
        agent: ComponentRecord { name: req.agent_name.clone(), params: req.agent_params.clone() },
        privileged_agent: req.privileged_agent,
        regime: ComponentRecord { name: regime.name(), params: regime.params() },
        simulator: core.simulator_provenance(),
        threads: state.settings.threads,
        command_line: req.command_line.clone(),
        counters: core.totals(),
        driver: Some("python".into()),
        keep_checkpoints: req.keep_checkpoints,
        settings,
    };
    let record = spp_runner::new_record(start, &state.spec);
    let root = req.out.join(&run_id);
    let dir = spp_runner::session::open_new_run(&root, &record).map_err(errors::runner)?;
    state.out = Box::new(dir);
    state.run = Some(RunState {
        root: root.clone(),
        schedule: CheckpointSchedule::new(req.train_steps, req.eval_every),
        record,
        pools,
        save,
    });
    Ok(root.display().to_string())
}

/// Calls the agent's `save(dir)` or `load(dir)` (taking the GIL); a Python exception comes
/// back as itself through the error ([`errors::raised`]).
pub(crate) fn call_agent_io(
    callable: Option<&Py<PyAny>>,
    what: &str,
    dir: &Path,
) -> Result<(), HarnessError> {
    let Some(callable) = callable else { return Ok(()) };
    Python::attach(|py| callable.call1(py, (dir.display().to_string(),)).map(|_| ()))
        .map_err(|e| HarnessError::Agent(errors::raised(format!("the agent's `{what}`"), e)))
}

/// Evaluates `policy` on every split due (all, but a split with its own interval only on it
/// and at the end) and writes a checkpoint when one is due; returns the
/// evaluation records written.
pub fn after_step(
    py: Python<'_>,
    state: &mut EnvState,
    policy: Bound<'_, PyAny>,
) -> PyResult<Vec<String>> {
    let Some(core) = state.core.as_mut() else { return Ok(Vec::new()) };
    let Some(run) = state.run.as_mut() else { return Ok(Vec::new()) };
    let Some(due) = run.schedule.due_checkpoint(core.total_steps()) else {
        return Ok(Vec::new());
    };
    let totals = core.totals();
    let with_state = state.layout.has_state();
    let mut agent = EvalAgent::resolve(
        &policy,
        &run.record.agent.name,
        state.factory,
        &state.spec,
        with_state,
    )?;
    let task = state.factory.id();
    let driver = DriverState {
        autoreset: autoreset_name(state.settings.autoreset).into(),
        reset_requests: (0..state.requests.len()).filter(|&i| state.requests[i]).collect(),
    };
    let driver = serde_json::to_value(driver).map_err(|e| errors::value(e.to_string()))?;
    let settings = EvalSettings {
        episodes: run.record.settings.eval_episodes,
        episode_len: state.spec.defaults.eval_episode_len,
        greedy: run.record.settings.greedy,
        split_eval_every: &run.record.settings.split_eval_every,
    };
    let out = state.out.as_mut();
    let (agent_ref, task_ref) = (&mut agent, &task);
    let (pools, schedule, save) = (&mut run.pools, &run.schedule, run.save.as_ref());
    // `move`: the closure owns the `&mut` borrows, which may cross to the GIL-free thread.
    let result = py.detach(move || {
        let step = CheckpointStep { core, schedule, pools, task: task_ref, settings, out };
        step.take(due, agent_ref.agent(), &mut (), None, Some(driver), |_, dir| {
            call_agent_io(save, "save", dir)
        })
        .map(|(records, _)| records)
    });
    let records = result.map_err(errors::harness)?;
    run.record.threads = state.settings.threads;
    spp_runner::session::record_checkpoint(&run.root, &mut run.record, totals)
        .map_err(errors::runner)?;
    Ok(records.iter().map(|r| serde_json::to_string(r).unwrap_or_default()).collect())
}

/// Writes the final `run.json`: complete when training reached its steps, else still running.
pub fn finish(state: &mut EnvState) -> PyResult<bool> {
    let Some(run) = state.run.as_mut() else { return Ok(false) };
    let steps = state.core.as_ref().map_or(0, |c| c.total_steps());
    let counters = state.core.as_ref().map(|c| c.totals()).unwrap_or_default();
    let complete = run.schedule.finished(steps) && run.schedule.done > 0;
    spp_runner::session::finish_run(&run.root, &mut run.record, counters, complete)
        .map_err(errors::runner)?;
    Ok(complete)
}
