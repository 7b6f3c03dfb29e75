//! Run folders written from Python: the same `run.json`, `train.jsonl`, `eval.jsonl` and
//! checkpoints as the CLI's (with `"driver": "python"` in `run.json`), through the runner's
//! record lifecycle and the harness's evaluation and checkpoints, so a stopped run resumes bit
//! for bit as a CLI run does.

use std::path::{Path, PathBuf};

use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use serde::{Deserialize, Serialize};
use spp_benchmark::harness::checkpoint::latest_valid_checkpoint;
use spp_benchmark::harness::{
    evaluate_at_checkpoint, restore_run_checkpoint, save_run_checkpoint, CheckpointEval,
    CheckpointSchedule, EvalPool, HarnessError,
};
use spp_benchmark::results::{ComponentRecord, RunDir, RunRecord, RunSettings};
use spp_benchmark::{ObsMode, TaskFactory, TaskOptions};
use spp_runner::{limits, RecordStart, MAX_KEEP_CHECKPOINTS};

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
struct DriverState {
    /// `next-step` or `same-step`.
    autoreset: String,
    /// Envs whose reset request waits for their next phase end.
    reset_requests: Vec<usize>,
}

/// What resuming gave back.
pub struct Resumed {
    /// The run folder.
    pub root: PathBuf,
    /// Env steps the run continues from (0: no checkpoint, a fresh start in the same folder).
    pub at_step: u64,
    /// The checkpoint restored, if one was.
    pub checkpoint: Option<PathBuf>,
    /// Why newer checkpoints were passed over (torn or damaged).
    pub skipped: Vec<String>,
}

fn autoreset_name(a: Autoreset) -> &'static str {
    match a {
        Autoreset::NextStep => "next-step",
        Autoreset::SameStep => "same-step",
    }
}

fn check_request(req: &RunRequest) -> PyResult<()> {
    if req.train_steps == 0 || req.eval_every == 0 {
        return Err(errors::value(format!(
            "train_steps = {} and eval_every = {}; both must be at least 1",
            req.train_steps, req.eval_every
        )));
    }
    if req.splits.is_empty() {
        return Err(errors::value("give at least one evaluation split"));
    }
    match req.episodes {
        Some(0) => {
            return Err(errors::value(
                "episodes = 0; accepted: at least 1, or None for the split's",
            ))
        }
        Some(n) => limits::check_episodes(n).map_err(errors::value)?,
        None => {}
    }
    if let Some(n) = req.keep_checkpoints.filter(|n| !(1..=MAX_KEEP_CHECKPOINTS).contains(n)) {
        return Err(errors::value(format!(
            "keep_checkpoints = {n}; accepted: 1..={MAX_KEEP_CHECKPOINTS}, or None for all"
        )));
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
        HarnessError::Task { source, .. } => errors::task(source),
        other => errors::harness(other),
    })
}

fn eval_pools(state: &EnvState, splits: &[String]) -> PyResult<Vec<EvalPool>> {
    let s = &state.settings;
    build_pools(state.factory, splits, s.obs_mode, &s.options)
}

/// Creates the run folder of a new run (the env reset, not yet stepped) and points the env's
/// phase records at it; `save` fills each checkpoint's agent part.
pub fn attach(state: &mut EnvState, req: RunRequest, save: Option<Py<PyAny>>) -> PyResult<String> {
    if state.run.is_some() {
        return Err(PyRuntimeError::new_err("this env already writes a run folder"));
    }
    let core = state.core.as_ref().expect("checked by the caller");
    if core.total_steps() > 0 {
        return Err(PyRuntimeError::new_err(
            "a run must start right after reset(seed): this env has already stepped",
        ));
    }
    check_request(&req)?;
    let pools = eval_pools(state, &req.splits)?;
    let regime = spp_baselines::build_regime(&state.settings.regime, &state.spec)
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
    let mut dir = RunDir::create(&root).map_err(errors::results)?;
    dir.set_keep_checkpoints(record.keep_checkpoints);
    dir.write_run(&record).map_err(errors::results)?;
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

/// Every setting in which the stopped run `record` differs from what this env and `req` ask
/// for, as `field: the run's value, asked value`.
fn differences(
    record: &RunRecord,
    state: &EnvState,
    req: &RunRequest,
    seed: Option<u64>,
) -> Vec<String> {
    let run = &record.settings;
    let s = &state.settings;
    let mut out = Vec::new();
    let mut check = |field: &str, theirs: String, ours: String| {
        if theirs != ours {
            out.push(format!("`{field}` is {theirs} in the run, {ours} here"));
        }
    };
    check("task", run.task.to_string(), state.factory.id().to_string());
    check("agent_name", record.agent.name.clone(), req.agent_name.clone());
    check("regime", run.regime.clone(), s.regime.clone());
    if let Some(seed) = seed {
        check("seed", run.seed.to_string(), seed.to_string());
    }
    check("num_envs", run.num_envs.to_string(), s.num_envs.to_string());
    check("obs_mode", run.obs_mode.to_string(), s.obs_mode.to_string());
    check("options", format!("{:?}", run.options), format!("{:?}", s.options));
    check("splits", format!("{:?}", run.eval_splits), format!("{:?}", req.splits));
    check("train_steps", run.train_steps.to_string(), req.train_steps.to_string());
    check("eval_every", run.eval_every.to_string(), req.eval_every.to_string());
    check("episodes", format!("{:?}", run.eval_episodes), format!("{:?}", req.episodes));
    check("greedy", run.greedy.to_string(), req.greedy.to_string());
    check(
        "privileged_agent",
        record.privileged_agent.to_string(),
        req.privileged_agent.to_string(),
    );
    out
}

fn has_files(dir: &Path) -> bool {
    std::fs::read_dir(dir).is_ok_and(|mut entries| entries.next().is_some())
}

/// Continues the stopped Python-driven run in `dir`: checks that this env and `req` are the
/// run's settings (naming every field that differs), rebuilds the envs with the run's seed,
/// restores the newest undamaged checkpoint (passing over damaged ones; `load` reads its agent
/// part) and cuts the logs back to it. With no checkpoint yet, the run starts over in its
/// folder. Nothing on disk changes unless the whole restore succeeds.
pub fn resume(
    py: Python<'_>,
    state: &mut EnvState,
    dir: PathBuf,
    req: RunRequest,
    seed: Option<u64>,
    save: Option<Py<PyAny>>,
    load: Option<Py<PyAny>>,
) -> PyResult<Resumed> {
    if state.run.is_some() {
        return Err(PyRuntimeError::new_err("this env already writes a run folder"));
    }
    check_request(&req)?;
    let refuse = |why: String| errors::value(format!("cannot resume {}: {why}", dir.display()));
    let mut record = py
        .detach(|| spp_runner::resumable_record(&dir, req.allow_commit_change))
        .map_err(errors::runner)?;
    if record.driver.as_deref() != Some("python") {
        return Err(refuse(
            "it was started by `spp-bench run`; continue it with `spp-bench run --resume`".into(),
        ));
    }
    let differ = differences(&record, state, &req, seed);
    if !differ.is_empty() {
        return Err(refuse(differ.join("; ")));
    }
    let (latest, skipped) = py.detach(|| latest_valid_checkpoint(&dir)).map_err(errors::harness)?;
    if latest.is_none() && !skipped.is_empty() {
        return Err(refuse(format!(
            "no undamaged checkpoint ({}); nothing was changed",
            skipped.join("; ")
        )));
    }
    if let Some((_, ckpt)) = &latest {
        if has_files(&ckpt.join("agent")) && load.is_none() {
            return Err(refuse(format!(
                "its checkpoint {} holds the agent's state (written by `save`); give `load` to \
                 restore it (resuming without it would not continue the same run)",
                ckpt.display()
            )));
        }
    }
    let pools = eval_pools(state, &req.splits)?;
    let run_seed = record.settings.seed;
    py.detach(|| state.start(run_seed)).map_err(errors::harness)?;
    let mut schedule = CheckpointSchedule::new(req.train_steps, req.eval_every);
    let mut logs = (0, 0);
    if let Some((_, ckpt)) = &latest {
        let task = state.factory.id();
        let core = state.core.as_mut().expect("started above");
        let mut failure: Option<PyErr> = None;
        let restored = py.detach(|| {
            restore_run_checkpoint(ckpt, core, &task, &mut schedule, |agent_dir| {
                call_agent_io(load.as_ref(), "load", agent_dir, &mut failure)
            })
        });
        let restored = match restored {
            Ok(r) => r,
            Err(e) => {
                state.core = None;
                return Err(failure.take().unwrap_or_else(|| errors::harness(e)));
            }
        };
        let driver: DriverState =
            restored.driver.and_then(|v| serde_json::from_value(v).ok()).ok_or_else(|| {
                refuse(format!("checkpoint {} has no vector-env state", ckpt.display()))
            })?;
        let ours = autoreset_name(state.settings.autoreset);
        if driver.autoreset != ours {
            state.core = None;
            return Err(refuse(format!(
                "`autoreset_mode` is {} in the run, {ours} here",
                driver.autoreset
            )));
        }
        state.requests = vec![false; state.settings.num_envs];
        for i in driver.reset_requests {
            if let Some(r) = state.requests.get_mut(i) {
                *r = true;
            }
        }
        logs = (restored.train_log_bytes, restored.eval_log_bytes);
    }
    let mut run_dir = RunDir::resume(&dir, logs.0, logs.1).map_err(|e| {
        state.core = None;
        errors::results(e)
    })?;
    spp_runner::continue_record(
        &mut record,
        state.settings.threads,
        req.command_line.clone(),
        req.keep_checkpoints,
    );
    run_dir.set_keep_checkpoints(record.keep_checkpoints);
    run_dir.write_run(&record).map_err(errors::results)?;
    let at_step = state.core.as_ref().map_or(0, |c| c.total_steps());
    state.out = Box::new(run_dir);
    state.run = Some(RunState { root: dir.clone(), record, schedule, pools, save });
    Ok(Resumed { root: dir, at_step, checkpoint: latest.map(|(_, p)| p), skipped })
}

/// Calls the agent's `save(dir)` or `load(dir)` (taking the GIL); a Python exception is kept
/// in `failure` and raised as itself.
fn call_agent_io(
    callable: Option<&Py<PyAny>>,
    what: &str,
    dir: &Path,
    failure: &mut Option<PyErr>,
) -> Result<(), HarnessError> {
    let Some(callable) = callable else { return Ok(()) };
    Python::attach(|py| callable.call1(py, (dir.display().to_string(),)).map(|_| ())).map_err(|e| {
        let message = format!("the agent's `{what}` raised: {e}");
        *failure = Some(e);
        HarnessError::Config(message)
    })
}

/// Evaluates `policy` on every split and writes a checkpoint when one is due; returns the
/// evaluation records written.
pub fn after_step(
    py: Python<'_>,
    state: &mut EnvState,
    policy: Bound<'_, PyAny>,
) -> PyResult<Vec<String>> {
    let Some(core) = state.core.as_mut() else { return Ok(Vec::new()) };
    let Some(run) = state.run.as_mut() else { return Ok(Vec::new()) };
    let steps = core.total_steps();
    if run.schedule.due(steps).is_none() {
        return Ok(Vec::new());
    }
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
    let at = CheckpointEval {
        task: &task,
        episodes: run.record.settings.eval_episodes,
        episode_len: state.spec.defaults.eval_episode_len,
        greedy: run.record.settings.greedy,
        checkpoint: run.schedule.done,
        total_steps: steps,
        resets: totals.resets,
    };
    let driver = DriverState {
        autoreset: autoreset_name(state.settings.autoreset).into(),
        reset_requests: (0..state.requests.len()).filter(|&i| state.requests[i]).collect(),
    };
    let driver = serde_json::to_value(driver).map_err(|e| errors::value(e.to_string()))?;
    let out = state.out.as_mut();
    let agent_ref = &mut agent;
    let mut failure: Option<PyErr> = None;
    let failure_ref = &mut failure;
    let task_ref = &task;
    let (pools, schedule, save) = (&mut run.pools, &run.schedule, run.save.as_ref());
    // `move`: the closure owns the `&mut` borrows, which may cross to the GIL-free thread.
    let result = py.detach(move || {
        let records = evaluate_at_checkpoint(
            pools,
            agent_ref.agent(),
            &at,
            core.workers(),
            out,
            &mut (),
            None,
        )?;
        save_run_checkpoint(core, task_ref, schedule, Some(driver), out, |dir| {
            call_agent_io(save, "save", dir, failure_ref)
        })?;
        Ok::<_, HarnessError>(records)
    });
    let records = result.map_err(|e| match failure.take() {
        Some(raised) => raised,
        None => agent.error_or(errors::harness(e)),
    })?;
    run.record.counters = totals;
    run.record.threads = state.settings.threads;
    spp_benchmark::results::write_json_atomic(
        &run.root.join(spp_benchmark::results::names::RUN),
        &run.record,
    )
    .map_err(errors::results)?;
    Ok(records.iter().map(|r| serde_json::to_string(r).unwrap_or_default()).collect())
}

/// Writes the final `run.json`: complete when training reached its steps, else still running.
pub fn finish(state: &mut EnvState) -> PyResult<bool> {
    let Some(run) = state.run.as_mut() else { return Ok(false) };
    let steps = state.core.as_ref().map_or(0, |c| c.total_steps());
    let counters = state.core.as_ref().map(|c| c.totals()).unwrap_or_default();
    let complete = run.schedule.finished(steps) && run.schedule.done > 0;
    if complete {
        spp_runner::finish_record(&mut run.record, counters);
    } else {
        run.record.counters = counters;
    }
    spp_benchmark::results::write_json_atomic(
        &run.root.join(spp_benchmark::results::names::RUN),
        &run.record,
    )
    .map_err(errors::results)?;
    Ok(complete)
}
