//! A new run's settings as a user gives them, and the checks they pass before anything is
//! built: counts within bounds, a valid run id, no split or option given twice.

use std::path::PathBuf;

use spp_benchmark::ObsMode;

use crate::limits::first_repeat;
use crate::RunnerError;

type Result<T, E = RunnerError> = std::result::Result<T, E>;

/// The settings of a new run as a user gives them; `None` takes the task's protocol value.
#[derive(Debug, Clone, Default)]
pub struct NewRun {
    /// Task name (needed when a split name is shared by several tasks).
    pub task: Option<String>,
    /// Splits to evaluate.
    pub splits: Vec<String>,
    /// Agent name or checkpoint path (default: the task's oracle, else `random`).
    pub agent: Option<String>,
    /// Agent settings file (TOML).
    pub agent_config: Option<PathBuf>,
    /// Agent settings `name=value`, over the file.
    pub agent_options: Vec<(String, String)>,
    /// Reset regime.
    pub regime: String,
    /// Training env steps (default: 0 for agents that do not learn, else the lite protocol).
    pub train_steps: Option<u64>,
    /// Checkpoint interval (default: the lite protocol's).
    pub eval_every: Option<u64>,
    /// Splits evaluated on a longer interval of their own, `(split, env steps)`: a multiple of
    /// the checkpoint interval; only at the checkpoints on it and at the last.
    pub split_eval_every: Vec<(String, u64)>,
    /// Evaluation episodes per split (default: the split's).
    pub episodes: Option<u32>,
    /// Training envs K (default: the task's).
    pub envs: Option<usize>,
    /// Run seed.
    pub seed: u64,
    /// Observation mode.
    pub obs_mode: ObsMode,
    /// Task options `name=value`.
    pub options: Vec<(String, String)>,
    /// Greedy evaluation.
    pub greedy: bool,
    /// Folder the run folder is created in.
    pub out: PathBuf,
    /// Run folder name (default: task, split, agent, regime, seed and time).
    pub run_id: Option<String>,
}

impl NewRun {
    /// Refuses counts out of range (the CLI's flags have the same bounds): `eval_every` and
    /// `episodes` and `envs` within [`crate::limits`].
    pub fn check_bounds(&self) -> Result<()> {
        let bad = |what: String| Err(RunnerError::Invalid(what));
        if let Some(n) = self.eval_every {
            crate::limits::check_eval_every(n).map_err(RunnerError::Invalid)?;
        }
        if let Some(n) = self.episodes {
            crate::limits::check_episodes(n).map_err(RunnerError::Invalid)?;
        }
        if let Some(id) = &self.run_id {
            check_run_id(id)?;
        }
        crate::limits::check_splits_once(&self.splits).map_err(RunnerError::Invalid)?;
        if let Some(split) = first_repeat(self.split_eval_every.iter().map(|(s, _)| s)) {
            return bad(format!(
                "split_eval_every gives split `{split}` twice; give each split once"
            ));
        }
        for (what, pairs) in [("task option", &self.options), ("agent option", &self.agent_options)]
        {
            if let Some(name) = first_repeat(pairs.iter().map(|(k, _)| k)) {
                return bad(format!("{what} `{name}` is given twice; give each one once"));
            }
        }
        match self.envs {
            Some(k) => crate::limits::check_envs("envs", k).map_err(RunnerError::Invalid),
            None => Ok(()),
        }
    }
}

pub use crate::limits::MAX_EPISODES;
/// Longest run id.
pub const MAX_RUN_ID: usize = 128;

/// A run id names a folder and the files made from it (trace plots, report links): 1 to
/// [`MAX_RUN_ID`] ASCII letters, digits, `-`, `_` or `+`, not starting with `-`.
pub fn check_run_id(id: &str) -> Result<()> {
    let ok = (1..=MAX_RUN_ID).contains(&id.len())
        && !id.starts_with('-')
        && id.chars().all(|c| c.is_ascii_alphanumeric() || "-_+".contains(c));
    if ok {
        return Ok(());
    }
    Err(RunnerError::Invalid(format!(
        "run id `{id}`; accepted: 1 to {MAX_RUN_ID} ASCII letters, digits, `-`, `_` or `+`, \
         not starting with `-` (it names the run folder and the report's files)"
    )))
}
