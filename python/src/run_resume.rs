//! Continuing a stopped Python-driven run: the settings checked against the run's (every
//! differing field named), the envs rebuilt with its seed, the newest undamaged checkpoint
//! restored (the agent's part through `load`) and the logs cut back to it.

use std::path::{Path, PathBuf};

use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use spp_benchmark::harness::{restore_run_checkpoint, CheckpointSchedule};
use spp_benchmark::results::RunRecord;
use spp_runner::session::Continuation;

use crate::env_state::EnvState;
use crate::errors;
use crate::run_folder::{
    autoreset_name, call_agent_io, check_request, eval_pools, DriverState, RunRequest,
};
use crate::run_state::RunState;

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
    /// The run's seed (the envs were rebuilt with it).
    pub seed: u64,
}

/// Checks that the complete Python-driven run in `dir` is the run this env and `req` ask for
/// (the same settings as a resume checks, every differing field named), so that
/// `resume="auto"` can hand it back as finished; returns the run's seed. Reads only, writes
/// nothing.
pub fn check_complete(
    state: &EnvState,
    dir: &Path,
    req: &RunRequest,
    seed: Option<u64>,
) -> PyResult<u64> {
    check_request(req)?;
    let refuse = |why: String| errors::value(format!("cannot resume {}: {why}", dir.display()));
    let record = spp_benchmark::results::read_run(dir, spp_runner::CRATE_VERSION)
        .map_err(errors::results)?;
    if record.status != spp_benchmark::results::RunStatus::Complete {
        return Err(refuse("it is not a complete run".into()));
    }
    if record.driver.as_deref() != Some("python") {
        return Err(refuse("it was made by `spp-bench run`, not by a Python `Run`".into()));
    }
    let differ = differences(&record, state, req, seed);
    if !differ.is_empty() {
        return Err(refuse(differ.join("; ")));
    }
    Ok(record.settings.seed)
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
    check(
        "split_eval_every",
        format!("{:?}", run.split_eval_every),
        format!("{:?}", req.split_eval_every),
    );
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

/// Restores checkpoint `ckpt` into the started envs (`load(dir)` reads the agent's part) and
/// the vector env's own state (autoreset mode, pending reset requests); returns the log byte
/// lengths to cut back to. On failure the envs are dropped (nothing half-restored is used).
fn restore(
    py: Python<'_>,
    state: &mut EnvState,
    ckpt: &Path,
    schedule: &mut CheckpointSchedule,
    load: Option<&Py<PyAny>>,
    refuse: &dyn Fn(String) -> PyErr,
) -> PyResult<(u64, u64)> {
    let task = state.factory.id();
    let core = state.core.as_mut().expect("started by the caller");
    let restored = py.detach(|| {
        restore_run_checkpoint(ckpt, core, &task, schedule, |agent_dir| {
            call_agent_io(load, "load", agent_dir)
        })
    });
    let restored = match restored {
        Ok(r) => r,
        Err(e) => {
            state.core = None;
            return Err(errors::harness(e));
        }
    };
    let driver: Option<DriverState> = restored.driver.and_then(|v| serde_json::from_value(v).ok());
    let ours = autoreset_name(state.settings.autoreset);
    let driver = match driver {
        Some(d) if d.autoreset == ours => d,
        other => {
            state.core = None;
            return Err(refuse(match other {
                Some(d) => format!("`autoreset_mode` is {} in the run, {ours} here", d.autoreset),
                None => format!("checkpoint {} has no vector-env state", ckpt.display()),
            }));
        }
    };
    state.requests = vec![false; state.settings.num_envs];
    for i in driver.reset_requests {
        if let Some(r) = state.requests.get_mut(i) {
            *r = true;
        }
    }
    Ok((restored.train_log_bytes, restored.eval_log_bytes))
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
    let (latest, skipped) =
        py.detach(|| spp_runner::session::checkpoint_to_resume(&dir)).map_err(errors::runner)?;
    if let Some(ckpt) = &latest {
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
    let logs = match &latest {
        Some(ckpt) => restore(py, state, ckpt, &mut schedule, load.as_ref(), &refuse)?,
        None => (0, 0),
    };
    let continuation = Continuation {
        threads: state.settings.threads,
        command_line: req.command_line.clone(),
        keep_checkpoints: req.keep_checkpoints,
    };
    let run_dir =
        spp_runner::session::reopen_run(&dir, logs, &mut record, continuation).map_err(|e| {
            state.core = None;
            errors::runner(e)
        })?;
    let at_step = state.core.as_ref().map_or(0, |c| c.total_steps());
    state.out = Box::new(run_dir);
    state.run = Some(RunState { root: dir.clone(), record, schedule, pools, save });
    Ok(Resumed { root: dir, at_step, checkpoint: latest, skipped, seed: run_seed })
}
