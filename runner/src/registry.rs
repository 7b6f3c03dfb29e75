//! The registry: tasks, splits, regimes and agents by their stable names.

use spp_baselines::{build_regime, PpoAgent, RandomAgent};
use spp_benchmark::{Agent, RegimeError, ResetRegime, TaskFactory, TaskSpec, UnknownName};

use crate::RunnerError;

type Result<T, E = RunnerError> = std::result::Result<T, E>;

/// A registered agent, for `spp-bench list`.
pub struct AgentInfo {
    /// Registry name.
    pub name: &'static str,
    /// What it is.
    pub description: &'static str,
}

/// Every agent name `--agent` accepts.
pub const AGENTS: [AgentInfo; 4] = [
    AgentInfo { name: "random", description: "uniform random actions; learns nothing" },
    AgentInfo {
        name: "ppo",
        description: "PPO on candle (CPU), MLP actor-critic; the paper's per-task settings, \
                      overridable with --agent-config / --agent-option; or a checkpoint path \
                      (results/<id>/ckpt-N) to evaluate a trained agent",
    },
    AgentInfo {
        name: "oracle",
        description: "the task's scripted oracle; reads privileged state (marked in results)",
    },
    AgentInfo {
        name: "adversary",
        description: "the task's scripted physics stress test (Sawyer-Peg): presses the peg into \
                      the table and the box; reads privileged state; not a policy",
    },
];

/// Names to tasks, splits, regimes and agents.
pub struct Registry {
    tasks: Vec<Box<dyn TaskFactory>>,
}

impl Registry {
    /// Loads every task and its split files.
    pub fn load() -> Result<Self> {
        let tasks = spp_tasks::task_factories()
            .map_err(|e| RunnerError::Invalid(format!("loading the task registry: {e}")))?;
        Ok(Self { tasks })
    }

    /// Every task factory, in a stable order.
    pub fn tasks(&self) -> &[Box<dyn TaskFactory>] {
        &self.tasks
    }

    /// The task called `name` (`line` or `line-v1`).
    pub fn task(&self, name: &str) -> Result<&dyn TaskFactory, UnknownName> {
        self.tasks
            .iter()
            .find(|t| t.id().name == name || t.id().to_string() == name)
            .map(|t| t.as_ref())
            .ok_or_else(|| {
                let names: Vec<String> = self.tasks.iter().map(|t| t.id().name.clone()).collect();
                UnknownName::new("task", name, &names)
            })
    }

    /// Resolves `--split` names (and an optional `--task`) to one task: the one task that has
    /// every named split; names several tasks share (`train`) need `--task`.
    pub fn resolve(&self, task: Option<&str>, splits: &[String]) -> Result<&dyn TaskFactory> {
        if let Some(name) = task {
            let factory = self.task(name)?;
            for s in splits {
                factory.split(s)?;
            }
            return Ok(factory);
        }
        if splits.is_empty() {
            return Err(RunnerError::Invalid("give at least one --split".into()));
        }
        let has = |t: &dyn TaskFactory, s: &str| t.splits().iter().any(|sp| sp.name == s);
        for s in splits {
            if !self.tasks.iter().any(|t| has(t.as_ref(), s)) {
                let mut all: Vec<String> = self
                    .tasks
                    .iter()
                    .flat_map(|t| t.splits().iter().map(|sp| sp.name.clone()))
                    .collect();
                all.sort();
                all.dedup();
                return Err(UnknownName::new("split", s, &all).into());
            }
        }
        let owners: Vec<&dyn TaskFactory> = self
            .tasks
            .iter()
            .map(|t| t.as_ref())
            .filter(|t| splits.iter().all(|s| has(*t, s)))
            .collect();
        match owners.as_slice() {
            [one] => Ok(*one),
            [] => Err(RunnerError::Invalid(format!(
                "splits {splits:?} belong to different tasks; evaluate one task per run"
            ))),
            many => {
                let names: Vec<String> = many.iter().map(|t| t.id().name.clone()).collect();
                Err(RunnerError::Invalid(format!(
                    "split{} {} belong{} to several tasks ({}); choose one with --task",
                    if splits.len() > 1 { "s" } else { "" },
                    splits.iter().map(|s| format!("`{s}`")).collect::<Vec<_>>().join(", "),
                    if splits.len() > 1 { "" } else { "s" },
                    names.join(", ")
                )))
            }
        }
    }

    /// Builds the agent called `name` (or saved in the checkpoint folder `name`) for
    /// `factory`'s task with `spec`; `settings` is TOML of agent settings (PPO's),
    /// `train_steps` the run's training length (PPO's learning-rate decay) and `regime` the
    /// run's regime (PPO trains two policies under FB-RL+GT).
    pub fn agent(
        &self,
        name: &str,
        factory: &dyn TaskFactory,
        spec: &TaskSpec,
        settings: Option<&str>,
        train_steps: u64,
        regime: &str,
    ) -> Result<Box<dyn Agent>> {
        if settings.is_some() && name != "ppo" {
            return Err(RunnerError::Invalid(format!(
                "agent `{name}` reads no settings (--agent-config / --agent-option); only `ppo` \
                 does (a checkpoint's come from the checkpoint)"
            )));
        }
        if let Some(dir) = crate::agent_config::checkpoint_dir(name) {
            return Ok(Box::new(PpoAgent::from_checkpoint(spec, &dir)?));
        }
        match name {
            "random" => Ok(Box::new(RandomAgent::new(spec.action_space.clone()))),
            "ppo" => {
                let config = crate::agent_config::ppo_config(spec, settings, train_steps, regime)?;
                let agent = PpoAgent::new(spec, config)
                    .map_err(|e| RunnerError::Invalid(format!("ppo: {e}")))?;
                Ok(Box::new(agent))
            }
            "oracle" => factory.oracle(spec).ok_or_else(|| {
                RunnerError::Invalid(format!("task `{}` has no scripted oracle", factory.id()))
            }),
            "adversary" => factory.adversary(spec).ok_or_else(|| {
                RunnerError::Invalid(format!(
                    "task `{}` has no scripted adversary (sawyer-peg has one)",
                    factory.id()
                ))
            }),
            other => {
                let names: Vec<&str> = AGENTS.iter().map(|a| a.name).collect();
                Err(UnknownName::new("agent", other, &names).into())
            }
        }
    }

    /// Builds the regime called `name` for a task with `spec`.
    pub fn regime(&self, name: &str, spec: &TaskSpec) -> Result<Box<dyn ResetRegime>, RegimeError> {
        build_regime(name, spec)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unknown_split_suggests_the_closest() {
        let r = Registry::load().unwrap();
        let err = r.resolve(None, &["fra".into()]).err().unwrap().to_string();
        assert!(
            err.contains("unknown split `fra`") && err.contains("did you mean `far`?"),
            "{err}"
        );
    }

    #[test]
    fn unknown_task_and_agent_list_the_accepted_names() {
        let r = Registry::load().unwrap();
        let err = r.task("lin").err().unwrap().to_string();
        assert!(
            err.contains("did you mean `line`?")
                && err.contains("accepted: spp, sawyer-peg, objectnav, line"),
            "{err}"
        );
        let f = r.task("line-v1").unwrap();
        let spec = spp_benchmark::TaskSpec::clone(
            f.make(&spp_benchmark::TaskRequest {
                split: f.train_split(),
                mode: spp_benchmark::TaskMode::Train,
                obs_mode: spp_benchmark::ObsMode::State,
                options: &Default::default(),
                env: 0,
            })
            .unwrap()
            .spec(),
        );
        let err = r.agent("randon", f, &spec, None, 0, "episodic").err().unwrap().to_string();
        assert!(err.contains("did you mean `random`?") && err.contains("oracle"), "{err}");
    }
}
