//! Task factories: how the registry builds task instances for a split, mode and options.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::agent::Agent;
use crate::names::UnknownName;
use crate::observation::ObsMode;
use crate::split::{SplitDef, SplitRole};
use crate::task::{Task, TaskError, TaskId, TaskMode, TaskSpec};

/// Task options given on the command line (`--option budget=2`), by name.
pub type TaskOptions = BTreeMap<String, String>;

/// One option a task accepts.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TaskOptionSpec {
    /// Option name.
    pub name: String,
    /// What it does.
    pub description: String,
    /// Accepted values, in words (`1, 2, 4`).
    pub accepted: String,
    /// Default value.
    pub default: String,
}

/// What to build: a split, a mode, an observation mode and options.
#[derive(Clone, Debug)]
pub struct TaskRequest<'a> {
    /// The split whose distribution resets draw from.
    pub split: &'a SplitDef,
    /// Training or evaluation behaviour.
    pub mode: TaskMode,
    /// Observation mode.
    pub obs_mode: ObsMode,
    /// Task options (validated by the factory).
    pub options: &'a TaskOptions,
    /// Index of the training env the instance serves (RM-ObjectNav puts env i in training
    /// house i); 0 for evaluation instances and tools.
    pub env: usize,
}

/// Builds instances of one task; one factory per registered task.
pub trait TaskFactory: Send + Sync {
    /// The versioned task ID.
    fn id(&self) -> TaskId;

    /// One-line description for `spp-bench list`.
    fn description(&self) -> String;

    /// The task's splits, loaded from its split files.
    fn splits(&self) -> &[SplitDef];

    /// Whether the task is a tutorial (a toy for tests and first steps) rather than one of
    /// the paper's benchmark tasks; the leaderboard shows tutorial tables after the paper's.
    fn is_tutorial(&self) -> bool {
        false
    }

    /// The options the task accepts.
    fn options(&self) -> Vec<TaskOptionSpec> {
        Vec::new()
    }

    /// Observation modes the task supports.
    fn obs_modes(&self) -> Vec<ObsMode> {
        vec![ObsMode::State, ObsMode::Rgb]
    }

    /// Builds one instance.
    fn make(&self, request: &TaskRequest<'_>) -> Result<Box<dyn Task>, TaskError>;

    /// The task's scripted oracle, if it has one (it reads privileged state; results mark it).
    fn oracle(&self, _spec: &TaskSpec) -> Option<Box<dyn Agent>> {
        None
    }

    /// The task's scripted backward oracle, if it has one: it drives the current state back
    /// into the start-state support that [`Task::start_state_reached`] tests (the way back of
    /// forward-backward demonstrations and of the `oracle-reset` regime). Like the forward
    /// oracle it reads privileged state and draws no random numbers.
    fn backward_oracle(&self, _spec: &TaskSpec) -> Option<Box<dyn Agent>> {
        None
    }

    /// The task's scripted physics stress test, if it has one: a privileged agent that presses
    /// objects into static geometry, to count the faults and repairs the simulation lets
    /// through (not a policy; results mark it as privileged).
    fn adversary(&self, _spec: &TaskSpec) -> Option<Box<dyn Agent>> {
        None
    }

    /// The split with role `train`.
    fn train_split(&self) -> &SplitDef {
        self.splits()
            .iter()
            .find(|s| s.role == SplitRole::Train)
            .expect("every registered task has a training split (checked by the registry tests)")
    }

    /// The split called `name`, or the did-you-mean error.
    fn split(&self, name: &str) -> Result<&SplitDef, UnknownName> {
        self.splits().iter().find(|s| s.name == name).ok_or_else(|| {
            let names: Vec<&str> = self.splits().iter().map(|s| s.name.as_str()).collect();
            UnknownName::new(&format!("split of task `{}`", self.id().name), name, &names)
        })
    }
}

/// Checks that every given option is one of `specs`, naming the bad one and the accepted ones.
pub fn check_option_names(
    options: &TaskOptions,
    specs: &[TaskOptionSpec],
) -> Result<(), TaskError> {
    let names: Vec<&str> = specs.iter().map(|s| s.name.as_str()).collect();
    for key in options.keys() {
        if !names.contains(&key.as_str()) {
            let accepted: Vec<&str> = if names.is_empty() { vec!["(none)"] } else { names.clone() };
            return Err(TaskError::Config(
                UnknownName::new("task option", key, &accepted).to_string(),
            ));
        }
    }
    Ok(())
}

/// Parses option `name` with `FromStr`, or returns `default`; a bad value names the accepted ones.
pub fn parse_option<T: std::str::FromStr>(
    options: &TaskOptions,
    name: &str,
    default: T,
    accepted: &str,
) -> Result<T, TaskError> {
    match options.get(name) {
        None => Ok(default),
        Some(v) => v.parse().map_err(|_| {
            TaskError::Config(format!("option `{name}` has bad value `{v}`; accepted: {accepted}"))
        }),
    }
}
