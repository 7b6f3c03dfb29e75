//! Continuing a stopped Python-driven run: the settings checked against the run's (every
//! differing field named), the envs rebuilt with its seed, the newest undamaged checkpoint
//! restored (the agent's part through `load`) and the logs cut back to it.

use std::path::{Path, PathBuf};

use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use spp_benchmark::harness::checkpoint::latest_valid_checkpoint;
use spp_benchmark::harness::{restore_run_checkpoint, CheckpointSchedule};
use spp_benchmark::results::{RunDir, RunRecord};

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
}

/// Checks that the complete Python-driven run in `dir` is the run this env and `req` ask for
/// (the same settings as a resume checks, every differing field named), so that
/// `resume="auto"` can hand it back as finished; reads only, writes nothing.
pub fn check_complete(
    state: &EnvState,
    dir: &Path,
    req: &RunRequest,
    seed: Option<u64>,
) -> PyResult<()> {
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
    Ok(())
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
