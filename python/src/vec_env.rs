//! `NativeVecEnv`: K envs of one task in lockstep under a reset regime, driven from Python.
//!
//! The Python class `spp_bench.VectorEnv` wraps it with Gymnasium's spaces and info masks.
//! Every method releases the GIL while Rust steps, renders or writes.

use std::sync::{Mutex, MutexGuard, TryLockError};

use numpy::IntoPyArray;
use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};
use spp_benchmark::harness::ResetCause;
use spp_benchmark::harness::ResolvedEnd;
use spp_benchmark::results::MemoryOutput;

use crate::env_state::{Autoreset, Direction, EnvState};
use crate::obs::{ObsLayout, PackedObs};
use crate::{actions, env_request, errors, run_folder};

/// The code of a reset cause in `info["reset_cause"]`: its position in `ResetCause::ALL`
/// (Python reads the order from `reset_causes()`), -1 for no reset.
fn cause_code(cause: Option<ResetCause>) -> i64 {
    cause.map_or(-1, |c| c.index() as i64)
}

/// K envs of one task in lockstep (see the module docs).
#[pyclass(module = "spp_bench._native")]
pub struct NativeVecEnv {
    state: Mutex<EnvState>,
}

impl NativeVecEnv {
    /// The state, or an error if another thread is using the env right now (waiting for the
    /// lock while holding the GIL could deadlock).
    pub(crate) fn lock(&self) -> PyResult<MutexGuard<'_, EnvState>> {
        let guard = self.state.try_lock().map_err(|e| match e {
            TryLockError::WouldBlock => PyRuntimeError::new_err(
                "this env is in use by another thread; an env is not shared between threads",
            ),
            TryLockError::Poisoned(_) => PyRuntimeError::new_err(
                "this env failed inside Rust (a panic, reported when it happened) and cannot \
                 be used any more; make a new one",
            ),
        })?;
        if guard.closed {
            return Err(PyRuntimeError::new_err("this env is closed"));
        }
        Ok(guard)
    }

    fn started(state: &EnvState) -> PyResult<()> {
        if state.core.is_none() {
            return Err(PyRuntimeError::new_err("call reset() before step()"));
        }
        Ok(())
    }
}

fn pack_current(state: &EnvState) -> PackedObs {
    let core = state.core.as_ref().expect("started");
    PackedObs::pack(&state.layout, core.observations().iter())
}

fn prompts(state: &EnvState, only: &[bool]) -> Vec<Option<String>> {
    let core = state.core.as_ref().expect("started");
    core.observations()
        .iter()
        .zip(only)
        .map(|(o, &take)| take.then(|| o.prompt.to_string()))
        .collect()
}

fn final_observations<'py>(
    py: Python<'py>,
    layout: &ObsLayout,
    resolved: Vec<ResolvedEnd>,
) -> PyResult<Bound<'py, PyDict>> {
    let dict = PyDict::new(py);
    for end in resolved {
        let packed = PackedObs::pack(layout, std::iter::once(&end.final_observation));
        dict.set_item(end.env, packed.into_dict(py, layout, false)?)?;
    }
    Ok(dict)
}

#[pymethods]
impl NativeVecEnv {
    /// Builds (without resetting) the envs `request_json` asks for (an `EnvRequest` as JSON).
    #[new]
    fn new(request_json: &str) -> PyResult<Self> {
        let (factory, spec, settings) = env_request::settings_of(request_json)?;
        // The task's state vector is part of every state-mode observation.
        let layout = ObsLayout::new(&spec, true);
        let num_envs = settings.num_envs;
        Ok(Self {
            state: Mutex::new(EnvState {
                factory,
                settings,
                spec,
                layout,
                core: None,
                requests: vec![false; num_envs],
                out: Box::new(MemoryOutput::default()),
                run: None,
                viewer: None,
                oracles: Default::default(),
                closed: false,
            }),
        })
    }

    /// The task spec as JSON (spaces, phase budget, protocol defaults).
    fn spec_json(&self) -> PyResult<String> {
        let state = self.lock()?;
        serde_json::to_string(&state.spec).map_err(|e| errors::value(e.to_string()))
    }

    /// The bounds of each vector field: `{name: (low, high)}` as float32 arrays.
    fn bounds<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let state = self.lock()?;
        let space = &state.spec.observation_space;
        let dict = PyDict::new(py);
        let mut fields = vec![("proprio", &space.proprio), ("goal", &space.goal)];
        if let Some(p) = &space.state {
            fields.push(("state", p));
        }
        for (name, b) in fields {
            let pair = (b.low.clone().into_pyarray(py), b.high.clone().into_pyarray(py));
            dict.set_item(name, pair)?;
        }
        Ok(dict)
    }

    /// Starts a new run with `seed` (K initial, counted resets); returns `(obs, prompts)`.
    fn reset<'py>(&self, py: Python<'py>, seed: u64) -> PyResult<Bound<'py, PyTuple>> {
        let mut guard = self.lock()?;
        if guard.run.is_some() {
            return Err(PyRuntimeError::new_err(
                "this env writes a run folder: it cannot be re-seeded (make a new env)",
            ));
        }
        let state: &mut EnvState = &mut guard;
        let packed = py.detach(|| {
            state.start(seed)?;
            Ok::<_, spp_benchmark::harness::HarnessError>(pack_current(state))
        });
        let packed = packed.map_err(errors::harness)?;
        let all = vec![true; state.settings.num_envs];
        let obs = packed.into_dict(py, &state.layout, true)?;
        PyTuple::new(py, [obs.into_any(), prompts(state, &all).into_pyobject(py)?.into_any()])
    }

    /// Asks for a reset of each env in `env_ids` at its next phase end (counted as agent
    /// resets; an env asked twice before its phase ends resets once).
    fn request_reset(&self, env_ids: Vec<i64>) -> PyResult<()> {
        let mut state = self.lock()?;
        Self::started(&state)?;
        let k = state.settings.num_envs;
        for &i in &env_ids {
            let i = usize::try_from(i).ok().filter(|&i| i < k).ok_or_else(|| {
                errors::value(format!("env id {i} is out of range; accepted: 0..{}", k - 1))
            })?;
            state.requests[i] = true;
        }
        Ok(())
    }

    /// One lockstep: `(obs, rewards, terminated, truncated, info)` with per-env arrays.
    fn step<'py>(
        &self,
        py: Python<'py>,
        actions: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyTuple>> {
        let mut guard = self.lock()?;
        Self::started(&guard)?;
        let k = guard.settings.num_envs;
        let parsed = actions::read(actions, &guard.spec.action_space, k)?;
        let state: &mut EnvState = &mut guard;
        let result = py.detach(|| {
            let out = state.step(parsed)?;
            Ok::<_, spp_benchmark::harness::HarnessError>((out, pack_current(state)))
        });
        let (out, packed) = result.map_err(errors::harness)?;
        let mut reward = vec![0.0f64; k];
        let mut terminated = vec![false; k];
        let mut truncated = vec![false; k];
        let mut success = vec![false; k];
        let mut failed = vec![false; k];
        let mut stepped = vec![false; k];
        for t in &out.transitions {
            reward[t.env] = f64::from(t.reward);
            terminated[t.env] = t.terminated;
            truncated[t.env] = t.truncated;
            success[t.env] = t.success;
            failed[t.env] = t.failed_action;
            stepped[t.env] = true;
        }
        let mut resolved = vec![false; k];
        let mut cause = vec![-1i64; k];
        for end in &out.resolved {
            resolved[end.env] = true;
            cause[end.env] = cause_code(end.reset());
        }
        let core = state.core.as_ref().expect("started");
        let goal_kind: Vec<i64> =
            (0..k).map(|i| crate::obs::goal_kind_code(core.observations()[i].goal_kind)).collect();
        let info = PyDict::new(py);
        info.set_item("stepped", stepped.into_pyarray(py))?;
        info.set_item("success", success.into_pyarray(py))?;
        info.set_item("failed_action", failed.into_pyarray(py))?;
        info.set_item("resolved", resolved.clone().into_pyarray(py))?;
        info.set_item("reset_cause", cause.into_pyarray(py))?;
        info.set_item("goal_kind", goal_kind.into_pyarray(py))?;
        info.set_item("prompt", prompts(state, &resolved))?;
        info.set_item(
            "pending",
            (0..k).map(|i| core.is_pending(i)).collect::<Vec<_>>().into_pyarray(py),
        )?;
        if state.settings.autoreset == Autoreset::SameStep {
            info.set_item("final_obs", final_observations(py, &state.layout, out.resolved)?)?;
        }
        let obs = packed.into_dict(py, &state.layout, true)?;
        PyTuple::new(
            py,
            [
                obs.into_any(),
                reward.into_pyarray(py).into_any(),
                terminated.into_pyarray(py).into_any(),
                truncated.into_pyarray(py).into_any(),
                info.into_any(),
            ],
        )
    }

    /// Resolves every pending phase end without stepping; returns `(obs, resolved, reset_cause,
    /// prompts)` (the single env's `reset()` after a phase end).
    fn resolve<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        let mut guard = self.lock()?;
        Self::started(&guard)?;
        let k = guard.settings.num_envs;
        let state: &mut EnvState = &mut guard;
        let result = py.detach(|| {
            let ends = state.resolve()?;
            Ok::<_, spp_benchmark::harness::HarnessError>((ends, pack_current(state)))
        });
        let (ends, packed) = result.map_err(errors::harness)?;
        let mut resolved = vec![false; k];
        let mut cause = vec![-1i64; k];
        for end in &ends {
            resolved[end.env] = true;
            cause[end.env] = cause_code(end.reset());
        }
        let prompts = prompts(state, &resolved);
        PyTuple::new(
            py,
            [
                packed.into_dict(py, &state.layout, true)?.into_any(),
                resolved.into_pyarray(py).into_any(),
                cause.into_pyarray(py).into_any(),
                prompts.into_pyobject(py)?.into_any(),
            ],
        )
    }

    /// Actions drawn exactly as the Rust `random` agent draws them in training (from each
    /// env's seeded `agent` stream): replaying them reproduces `spp-bench run --agent random`.
    fn sample_agent_actions<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let mut guard = self.lock()?;
        Self::started(&guard)?;
        let space = guard.spec.action_space.clone();
        let core = guard.core.as_mut().expect("started");
        let (_, _, _, rngs) = core.act_view();
        let sampled: Vec<_> = rngs.iter_mut().map(|r| space.sample(r)).collect();
        actions::write(py, &sampled, &space)
    }

    /// The task's scripted oracle's actions for the current observations (it reads each env's
    /// privileged state; draws come from per-env `oracle` streams of the run seed): for
    /// demonstrations and encoder pretraining data, never a scored agent's input.
    /// `direction`: `forward` (the task) or `backward` (back into the start-state support).
    #[pyo3(signature = (direction = "forward"))]
    fn oracle_actions<'py>(&self, py: Python<'py>, direction: &str) -> PyResult<Bound<'py, PyAny>> {
        let direction = Direction::parse(direction).map_err(errors::value)?;
        let mut guard = self.lock()?;
        Self::started(&guard)?;
        let state: &mut EnvState = &mut guard;
        let actions = state.oracle_actions(direction).map_err(errors::value)?;
        actions::write(py, &actions, &state.spec.action_space)
    }

    /// A frame of env `env`'s scene, `uint8 (H, W, 3)` (`render_mode="rgb_array"`; see
    /// `viewer`): the env's first camera in rgb mode, a viewer twin's in state mode.
    fn render<'py>(&self, py: Python<'py>, env: usize) -> PyResult<Bound<'py, PyAny>> {
        let mut guard = self.lock()?;
        let state: &mut EnvState = &mut guard;
        let image = py
            .detach(|| {
                // The whole state crosses as one `&mut` (Send), not field by field.
                let EnvState { core, factory, spec, settings, viewer, .. } = &mut *state;
                let source = crate::viewer::FrameSource {
                    core: core.as_ref(),
                    factory: *factory,
                    spec,
                    obs_mode: settings.obs_mode,
                    options: &settings.options,
                };
                crate::viewer::frame(viewer, &source, env)
            })
            .map_err(errors::harness)?;
        let (h, w) = (image.height as usize, image.width as usize);
        let array = image.rgb.into_pyarray(py);
        Ok(numpy::PyArrayMethods::reshape(&array, [h, w, 3])?.into_any())
    }

    /// Counters over all envs, as JSON (the same fields as `run.json`'s `counters`).
    fn counters_json(&self) -> PyResult<String> {
        let state = self.lock()?;
        let totals = state.core.as_ref().map(|c| c.totals()).unwrap_or_default();
        serde_json::to_string(&totals).map_err(|e| errors::value(e.to_string()))
    }

    /// Per-env counters, as a JSON list.
    fn env_counters_json(&self) -> PyResult<String> {
        let state = self.lock()?;
        let per = state.core.as_ref().map(|c| c.env_counters()).unwrap_or_default();
        serde_json::to_string(&per).map_err(|e| errors::value(e.to_string()))
    }

    /// Env steps over all envs since the last `reset(seed)`.
    fn total_steps(&self) -> PyResult<u64> {
        let state = self.lock()?;
        Ok(state.core.as_ref().map_or(0, |c| c.total_steps()))
    }

    /// Privileged state of every env (float32, `(K, D)`), for scripted agents.
    fn privileged_states<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let state = self.lock()?;
        Self::started(&state)?;
        let rows = state.core.as_ref().expect("started").privileged_states();
        let d = rows.first().map_or(0, Vec::len);
        let flat: Vec<f32> = rows.iter().flat_map(|r| r.iter().copied()).collect();
        Ok(numpy::PyArrayMethods::reshape(&flat.into_pyarray(py), [rows.len(), d])?.into_any())
    }

    /// Attaches the run folder of a new run (see `spp_bench.Run`): `request_json` is the
    /// run's request (`run_folder::RunRequest` as JSON), `save(dir)` writes the agent's part
    /// of each checkpoint. Returns the folder's path.
    #[pyo3(signature = (request_json, save=None))]
    fn attach_run(
        &self,
        py: Python<'_>,
        request_json: &str,
        save: Option<Py<PyAny>>,
    ) -> PyResult<String> {
        let request = run_folder::parse_request(request_json)?;
        let mut guard = self.lock()?;
        Self::started(&guard)?;
        let state: &mut EnvState = &mut guard;
        py.detach(|| run_folder::attach(state, request, save))
    }

    /// Continues the stopped run in `dir` (see `spp_bench.Run`): rebuilds the envs with the
    /// run's seed (`seed`, when given, must be it), restores the newest undamaged checkpoint
    /// (`load(dir)` reads the agent's part) and cuts the logs back to it. Returns
    /// `(path, obs, prompts, at_step, checkpoint or None, skipped, the run's seed)`.
    #[pyo3(signature = (dir, request_json, seed=None, save=None, load=None))]
    fn resume_run<'py>(
        &self,
        py: Python<'py>,
        dir: std::path::PathBuf,
        request_json: &str,
        seed: Option<u64>,
        save: Option<Py<PyAny>>,
        load: Option<Py<PyAny>>,
    ) -> PyResult<Bound<'py, PyTuple>> {
        let request = run_folder::parse_request(request_json)?;
        let mut guard = self.lock()?;
        let state: &mut EnvState = &mut guard;
        let resumed = crate::run_resume::resume(py, state, dir, request, seed, save, load)?;
        let packed = pack_current(state);
        let all = vec![true; state.settings.num_envs];
        let obs = packed.into_dict(py, &state.layout, true)?;
        let checkpoint = resumed.checkpoint.map(|p| p.display().to_string());
        PyTuple::new(
            py,
            [
                resumed.root.display().to_string().into_pyobject(py)?.into_any(),
                obs.into_any(),
                prompts(state, &all).into_pyobject(py)?.into_any(),
                resumed.at_step.into_pyobject(py)?.into_any(),
                checkpoint.into_pyobject(py)?.into_any(),
                resumed.skipped.into_pyobject(py)?.into_any(),
                resumed.seed.into_pyobject(py)?.into_any(),
            ],
        )
    }

    /// Checks that the complete run in `dir` has the settings of `request_json` (and `seed`,
    /// when given): a `ValueError` naming each difference; returns the run's seed. Writes
    /// nothing.
    #[pyo3(signature = (dir, request_json, seed=None))]
    fn check_complete_run(
        &self,
        dir: std::path::PathBuf,
        request_json: &str,
        seed: Option<u64>,
    ) -> PyResult<u64> {
        let request = run_folder::parse_request(request_json)?;
        let guard = self.lock()?;
        crate::run_resume::check_complete(&guard, &dir, &request, seed)
    }

    /// After a step: evaluates `policy` when a checkpoint is due; returns the evaluation
    /// records written (JSON lines; empty when none was due).
    fn run_after_step(&self, py: Python<'_>, policy: Bound<'_, PyAny>) -> PyResult<Vec<String>> {
        let mut guard = self.lock()?;
        let state: &mut EnvState = &mut guard;
        run_folder::after_step(py, state, policy)
    }

    /// Writes the final `run.json` (complete when training reached its steps).
    fn finish_run(&self, py: Python<'_>) -> PyResult<bool> {
        let mut guard = self.lock()?;
        let state: &mut EnvState = &mut guard;
        py.detach(|| run_folder::finish(state))
    }

    /// Closes the env: later calls raise; an attached run keeps its last `run.json` and
    /// checkpoint, and its folder's lock is released (it can be resumed).
    fn close(&self) -> PyResult<()> {
        let mut state = match self.state.try_lock() {
            Ok(guard) => guard,
            Err(TryLockError::Poisoned(poisoned)) => poisoned.into_inner(),
            Err(TryLockError::WouldBlock) => {
                return Err(PyRuntimeError::new_err("this env is in use by another thread"))
            }
        };
        state.core = None;
        // Dropping the run folder's writer releases its lock: the run can be resumed.
        state.run = None;
        state.out = Box::new(MemoryOutput::default());
        state.closed = true;
        Ok(())
    }
}
