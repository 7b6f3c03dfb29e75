//! Run folders written from Python: the same `run.json`, `train.jsonl` and `eval.jsonl` as
//! the CLI's, with `"driver": "python"` in `run.json`.

use std::path::PathBuf;
use std::time::{SystemTime, UNIX_EPOCH};

use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use spp_benchmark::harness::{evaluate, CheckpointSchedule, EvalSpec};
use spp_benchmark::results::{
    names, write_json_atomic, ComponentRecord, RunDir, RunRecord, RunSettings, RunStatus,
    RESULTS_SCHEMA_VERSION, SEMANTICS_VERSION,
};
use spp_benchmark::{SplitDef, Task, TaskFactory, TaskMode, TaskOptions, TaskRequest};

use crate::env_state::EnvState;
use crate::errors;
use crate::policy::EvalAgent;

/// What `spp_bench.Run` asks for.
pub struct RunRequest {
    pub out: PathBuf,
    pub run_id: Option<String>,
    pub agent_name: String,
    pub agent_params_json: Option<String>,
    pub splits: Vec<String>,
    pub train_steps: u64,
    pub eval_every: u64,
    pub episodes: Option<u32>,
    pub greedy: bool,
    pub privileged_agent: bool,
    pub command_line: Vec<String>,
}

/// One split's evaluation tasks.
pub struct EvalPool {
    split: SplitDef,
    tasks: Vec<Box<dyn Task>>,
}

impl EvalPool {
    /// The split.
    pub fn split(&self) -> &SplitDef {
        &self.split
    }

    /// The task instances.
    pub fn into_tasks(self) -> Vec<Box<dyn Task>> {
        self.tasks
    }
}

/// The run a vector env writes.
pub struct RunState {
    root: PathBuf,
    record: RunRecord,
    schedule: CheckpointSchedule,
    pools: Vec<EvalPool>,
}

fn now() -> u64 {
    SystemTime::now().duration_since(UNIX_EPOCH).map(|d| d.as_secs()).unwrap_or(0)
}

/// Builds `splits`' evaluation pools of `factory` (each split checked by name).
pub fn eval_pools(
    factory: &dyn TaskFactory,
    splits: &[String],
    obs_mode: spp_benchmark::ObsMode,
    options: &TaskOptions,
) -> PyResult<Vec<EvalPool>> {
    let mut pools = Vec::new();
    for name in splits {
        let split = factory.split(name).map_err(|e| errors::value(e.to_string()))?.clone();
        let tasks = (0..spp_runner::EVAL_BATCH)
            .map(|_| {
                factory.make(&TaskRequest {
                    split: &split,
                    mode: TaskMode::Eval,
                    obs_mode,
                    options,
                    env: 0,
                })
            })
            .collect::<Result<Vec<_>, _>>()
            .map_err(errors::task)?;
        pools.push(EvalPool { split, tasks });
    }
    Ok(pools)
}

/// Creates the run folder and points the env's phase records at it.
pub fn attach(state: &mut EnvState, req: RunRequest) -> PyResult<String> {
    if state.run.is_some() {
        return Err(PyRuntimeError::new_err("this env already writes a run folder"));
    }
    let core = state.core.as_ref().expect("checked by the caller");
    if core.total_steps() > 0 {
        return Err(PyRuntimeError::new_err(
            "a run must start right after reset(seed): this env has already stepped",
        ));
    }
    if req.train_steps == 0 || req.eval_every == 0 {
        return Err(errors::value(format!(
            "train_steps = {} and eval_every = {}; both must be at least 1",
            req.train_steps, req.eval_every
        )));
    }
    if req.splits.is_empty() {
        return Err(errors::value("give at least one evaluation split"));
    }
    if req.episodes == Some(0) {
        return Err(errors::value("episodes = 0; accepted: at least 1, or None for the split's"));
    }
    let s = &state.settings;
    let pools = eval_pools(state.factory, &req.splits, s.obs_mode, &s.options)?;
    let params = match &req.agent_params_json {
        Some(text) => serde_json::from_str(text)
            .map_err(|e| errors::value(format!("agent_params is not JSON: {e}")))?,
        None => serde_json::Value::Null,
    };
    let regime = spp_baselines::build_regime(&s.regime, &state.spec)
        .map_err(|e| errors::value(e.to_string()))?;
    let settings = RunSettings {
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
    };
    let run_id = match req.run_id {
        Some(id) => id,
        None => format!(
            "{}-{}-{}-{}-s{}-{}",
            settings.task,
            settings.eval_splits.join("+"),
            req.agent_name,
            settings.regime,
            settings.seed,
            now()
        )
        .replace(['/', ' ', ':', '.'], "_"),
    };
    spp_runner::check_run_id(&run_id).map_err(|e| errors::value(e.to_string()))?;
    let record = RunRecord {
        schema_version: RESULTS_SCHEMA_VERSION,
        run_id: run_id.clone(),
        status: RunStatus::Running,
        track: spp_runner::track(&settings, &state.spec),
        agent: ComponentRecord { name: req.agent_name, params },
        privileged_agent: req.privileged_agent,
        regime: ComponentRecord { name: regime.name(), params: regime.params() },
        provenance: spp_runner::provenance(state.factory.id(), core.simulator_provenance()),
        threads: s.threads,
        command_lines: vec![req.command_line],
        counters: core.totals(),
        started_at: now(),
        finished_at: None,
        semantics_version: SEMANTICS_VERSION,
        driver: Some("python".into()),
        commits: vec![spp_runner::GIT_COMMIT.to_string()],
        cpus: vec![spp_runner::cpu::cpu_description()],
        keep_checkpoints: None,
        settings,
    };
    let root = req.out.join(&run_id);
    let dir = RunDir::create(&root).map_err(errors::results)?;
    dir.write_run(&record).map_err(errors::results)?;
    state.out = Box::new(dir);
    state.run = Some(RunState {
        root: root.clone(),
        schedule: CheckpointSchedule::new(req.train_steps, req.eval_every),
        record,
        pools,
    });
    Ok(root.display().to_string())
}

/// Evaluates `policy` on every split when a checkpoint is due; returns the records written.
pub fn after_step(
    py: Python<'_>,
    state: &mut EnvState,
    policy: Bound<'_, PyAny>,
) -> PyResult<Vec<String>> {
    let Some(core) = state.core.as_ref() else { return Ok(Vec::new()) };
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
    let (episodes, greedy) = (run.record.settings.eval_episodes, run.record.settings.greedy);
    let episode_len = state.spec.defaults.eval_episode_len;
    let checkpoint = run.schedule.done;
    let out = state.out.as_mut();
    let workers = core.workers();
    let pools = &mut run.pools;
    let agent_ref = &mut agent;
    let result = py.detach(|| {
        let mut lines = Vec::new();
        for pool in pools.iter_mut() {
            let spec = EvalSpec {
                task: task.clone(),
                split: pool.split.name.clone(),
                episodes: episodes.unwrap_or(pool.split.episodes),
                episode_len,
                greedy,
            };
            let summary =
                evaluate(&mut pool.tasks, agent_ref.agent(), &spec, workers, &mut (), None)?;
            let record = summary.record(&spec, checkpoint, steps, totals.resets);
            out.eval(&record)?;
            lines.push(serde_json::to_string(&record).unwrap_or_default());
        }
        Ok::<_, spp_benchmark::harness::HarnessError>(lines)
    });
    let lines = result.map_err(|e| {
        let fallback = errors::harness(e);
        agent.error_or(fallback)
    })?;
    run.record.counters = totals;
    write_json_atomic(&run.root.join(names::RUN), &run.record).map_err(errors::results)?;
    Ok(lines)
}

/// Writes the final `run.json`: complete when training reached its steps, else still running.
pub fn finish(state: &mut EnvState) -> PyResult<bool> {
    let Some(run) = state.run.as_mut() else { return Ok(false) };
    let steps = state.core.as_ref().map_or(0, |c| c.total_steps());
    run.record.counters = state.core.as_ref().map(|c| c.totals()).unwrap_or_default();
    let complete = run.schedule.finished(steps) && run.schedule.done > 0;
    if complete {
        run.record.status = RunStatus::Complete;
        run.record.finished_at = Some(now());
    }
    write_json_atomic(&run.root.join(names::RUN), &run.record).map_err(errors::results)?;
    Ok(complete)
}
