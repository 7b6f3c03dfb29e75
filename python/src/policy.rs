//! Policies for evaluation: a Python callable as an [`Agent`], or a Rust agent by name.

use numpy::IntoPyArray;
use pyo3::prelude::*;
use rand::RngCore;
use spp_benchmark::{ActInput, Action, Agent, AgentError, Space, TaskFactory, TaskSpec};

use crate::obs::{ObsLayout, PackedObs};
use crate::{actions, errors, registry};

/// A Python callable `policy(obs, seeds, episode_start, prompts) -> actions` acting as an
/// agent (`spp_bench._policy.adapt` makes one of a user's one-, three- or four-argument
/// policy).
///
/// `obs` is the batched observation dict, `seeds` one uint64 per episode drawn from the
/// episode's seeded `agent` stream (for reproducible sampling), `episode_start` a bool per
/// episode, `prompts` each episode's current instruction (a list of str: text, so not in the
/// observation dict, as `info["prompt"]` in training). A Python exception inside the policy
/// crosses Rust inside the error ([`errors::raised`]) and is raised as itself.
pub struct PyPolicy {
    name: String,
    callable: Py<PyAny>,
    layout: ObsLayout,
    space: Space,
}

impl PyPolicy {
    /// Wraps `callable` for `spec`'s observations (`with_state`: include the state vector).
    pub fn new(name: String, callable: Py<PyAny>, spec: &TaskSpec, with_state: bool) -> Self {
        Self {
            name,
            callable,
            layout: ObsLayout::new(spec, with_state),
            space: spec.action_space.clone(),
        }
    }

    fn call(&self, py: Python<'_>, input: &mut ActInput<'_>) -> PyResult<Vec<Action>> {
        let packed = PackedObs::pack(&self.layout, input.observations.iter());
        let obs = packed.into_dict(py, &self.layout, true)?;
        let seeds: Vec<u64> = input.rngs.iter_mut().map(|r| r.next_u64()).collect();
        let first = input.phase_start.to_vec();
        let prompts: Vec<&str> = input.observations.iter().map(|o| &*o.prompt).collect();
        let out = self.callable.bind(py).call1((
            obs,
            seeds.into_pyarray(py),
            first.into_pyarray(py),
            prompts,
        ))?;
        actions::read(&out, &self.space, input.observations.len())
    }
}

impl Agent for PyPolicy {
    fn name(&self) -> String {
        self.name.clone()
    }

    fn act(&mut self, mut input: ActInput<'_>) -> Result<Vec<Action>, AgentError> {
        Python::attach(|py| self.call(py, &mut input))
            .map_err(|e| errors::raised("the Python policy", e))
    }
}

/// The evaluation agent for `policy`: a Rust agent if it is a name (`random`, `oracle`) or a
/// checkpoint path, else the Python callable.
pub enum EvalAgent {
    /// A Rust agent from the registry.
    Rust(Box<dyn Agent>),
    /// A Python callable.
    Python(PyPolicy),
}

impl EvalAgent {
    /// Resolves `policy` for `factory`'s task with `spec`.
    pub fn resolve(
        policy: &Bound<'_, PyAny>,
        name: &str,
        factory: &dyn TaskFactory,
        spec: &TaskSpec,
        with_state: bool,
    ) -> PyResult<Self> {
        if let Ok(agent) = policy.extract::<String>() {
            let agent = registry::registry()?
                .agent(&agent, factory, spec, None, 0, "episodic")
                .map_err(errors::runner)?;
            return Ok(EvalAgent::Rust(agent));
        }
        if !policy.is_callable() {
            return Err(pyo3::exceptions::PyTypeError::new_err(
                "policy must be a callable (obs, seeds, episode_start) -> actions, or a Rust agent \
                 name such as 'random' or 'oracle'",
            ));
        }
        Ok(EvalAgent::Python(PyPolicy::new(
            name.to_string(),
            policy.clone().unbind(),
            spec,
            with_state,
        )))
    }

    /// The agent to hand to the harness.
    pub fn agent(&mut self) -> &mut dyn Agent {
        match self {
            EvalAgent::Rust(a) => a.as_mut(),
            EvalAgent::Python(p) => p,
        }
    }
}
