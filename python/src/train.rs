//! `spp-bench run` in-process: a Rust agent trained by the Rust trainer with the GIL released,
//! writing the CLI's run folder (sweep trials call it). Also the check a sweep makes of every
//! grid point before any trial starts.

use std::path::PathBuf;

use pyo3::prelude::*;
use serde::Deserialize;
use spp_benchmark::harness::HarnessEvents;
use spp_benchmark::results::EvalRecord;
use spp_benchmark::ObsMode;
use spp_runner::{execute, Invocation, NewRun, RunPlan, RunnerError};

use crate::errors;
use crate::registry::registry;

/// A new run's settings as `spp_bench.sweep` sends them (JSON; absent keys take the task's
/// protocol values).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct PlanJson {
    task: Option<String>,
    splits: Vec<String>,
    agent: Option<String>,
    #[serde(default)]
    agent_options: Vec<(String, String)>,
    #[serde(default = "episodic")]
    regime: String,
    train_steps: Option<u64>,
    eval_every: Option<u64>,
    #[serde(default)]
    split_eval_every: Vec<(String, u64)>,
    episodes: Option<u32>,
    envs: Option<usize>,
    #[serde(default)]
    seed: u64,
    #[serde(default)]
    obs_mode: Option<String>,
    #[serde(default)]
    options: Vec<(String, String)>,
    #[serde(default)]
    greedy: bool,
    out: PathBuf,
    run_id: Option<String>,
}

fn episodic() -> String {
    "episodic".into()
}

fn new_run(plan_json: &str) -> PyResult<NewRun> {
    let p: PlanJson =
        serde_json::from_str(plan_json).map_err(|e| errors::value(format!("run settings: {e}")))?;
    let obs_mode = match p.obs_mode.as_deref() {
        None => ObsMode::State,
        Some(m) => m.parse::<ObsMode>().map_err(errors::value)?,
    };
    Ok(NewRun {
        task: p.task,
        splits: p.splits,
        agent: p.agent,
        agent_config: None,
        agent_options: p.agent_options,
        regime: p.regime,
        train_steps: p.train_steps,
        eval_every: p.eval_every,
        split_eval_every: p.split_eval_every,
        episodes: p.episodes,
        envs: p.envs,
        seed: p.seed,
        obs_mode,
        options: p.options,
        greedy: p.greedy,
        out: p.out,
        run_id: p.run_id,
    })
}

/// Checks a new run's settings without running it (`spp_runner::execute::check`): counts,
/// task, splits, observation mode, options, regime, agent and its settings. Raises
/// `ValueError` naming what is wrong and what is accepted.
#[pyfunction]
pub fn check_run(py: Python<'_>, plan_json: &str) -> PyResult<()> {
    let new = new_run(plan_json)?;
    let registry = registry()?;
    py.detach(|| spp_runner::execute::check(registry, &new)).map_err(errors::runner)
}

/// Calls a Python callable with each evaluation record (JSON) as it is written.
struct EvalCallback {
    callback: Option<Py<PyAny>>,
    error: Option<PyErr>,
}

impl HarnessEvents for EvalCallback {
    fn eval_finished(&mut self, record: &EvalRecord) {
        let (Some(callback), None) = (&self.callback, &self.error) else { return };
        let line = serde_json::to_string(record).unwrap_or_default();
        Python::attach(|py| {
            if let Err(e) = callback.call1(py, (line,)) {
                self.error = Some(e);
            }
        });
    }
}

/// Trains (or evaluates) a Rust agent as `spp-bench run` would, writing the run folder; the
/// GIL is released while Rust works. `plan_json` holds a new run's settings, or `resume` names
/// a stopped run folder to continue from its last checkpoint. `on_eval(record_json)` is called
/// with each evaluation record as it is written (an exception there is raised after the run).
///
/// `keep_checkpoints` keeps only the newest N checkpoints; `allow_commit_change` resumes a run
/// last written by a build of another git commit (refused otherwise).
///
/// Returns the run folder's path. Raises `RunInterrupted` at the test hook
/// `interrupt_at_step`, `ValueError` for bad settings, `OSError` for file problems.
#[pyfunction]
#[pyo3(signature = (plan_json=None, *, resume=None, threads=1, command_line=Vec::new(), interrupt_at_step=None, on_eval=None, keep_checkpoints=None, allow_commit_change=false))]
#[allow(clippy::too_many_arguments)]
pub fn train_run(
    py: Python<'_>,
    plan_json: Option<&str>,
    resume: Option<PathBuf>,
    threads: usize,
    command_line: Vec<String>,
    interrupt_at_step: Option<u64>,
    on_eval: Option<Py<PyAny>>,
    keep_checkpoints: Option<usize>,
    allow_commit_change: bool,
) -> PyResult<String> {
    let plan = match (plan_json, resume) {
        (Some(text), None) => RunPlan::New(Box::new(new_run(text)?)),
        (None, Some(dir)) => RunPlan::Resume(dir),
        _ => {
            return Err(errors::value("give either plan_json (a new run) or resume (a run folder)"))
        }
    };
    let invocation = Invocation {
        threads,
        command_line,
        interrupt_at_step,
        keep_checkpoints,
        allow_commit_change,
    };
    let registry = registry()?;
    let mut events = EvalCallback { callback: on_eval, error: None };
    let outcome = py.detach(|| execute(registry, plan, invocation, None, &mut events));
    if let Some(e) = events.error.take() {
        return Err(e);
    }
    match outcome {
        Ok(finished) => Ok(finished.root.display().to_string()),
        Err(RunnerError::Interrupted { at_step, root }) => Err(errors::RunInterrupted::new_err((
            format!("run interrupted at {at_step} env steps: {}", root.display()),
            at_step,
            root.display().to_string(),
        ))),
        Err(e) => Err(errors::runner(e)),
    }
}
