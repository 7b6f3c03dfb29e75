//! The parts of a new run that follow from its settings: the harness configuration, the
//! protocol track and the provenance every record carries.

use std::collections::BTreeMap;

use spp_benchmark::harness::TrainConfig;
use spp_benchmark::results::{Provenance, RunSettings};
use spp_benchmark::{ObsMode, TaskId, TaskSpec};

use crate::{CRATE_VERSION, GIT_COMMIT};

/// Evaluation tasks run in lockstep at a time.
pub const EVAL_BATCH: usize = 16;

/// The harness configuration of `settings` (`interrupt_at_step`: the test hook that stops a
/// run there).
pub fn train_config(settings: &RunSettings, interrupt_at_step: Option<u64>) -> TrainConfig {
    TrainConfig {
        seed: settings.seed,
        num_envs: settings.num_envs,
        train_steps: settings.train_steps,
        eval_every: settings.eval_every,
        eval_splits: settings.eval_splits.clone(),
        split_eval_every: settings.split_eval_every.clone(),
        eval_episodes: settings.eval_episodes,
        eval_batch: EVAL_BATCH,
        greedy: settings.greedy,
        obs_mode: settings.obs_mode,
        options: settings.options.clone(),
        interrupt_at_step,
        parallelism: Default::default(),
    }
}

/// The track of a run (`<obs mode>/<protocol>`): `lite` when it follows the task's lite
/// protocol exactly (state mode, K, steps and interval), `eval-only`, else `custom`; a regime
/// that returns by script (`oracle-reset`) adds `+oracle-reset`, a track of its own.
pub fn track(settings: &RunSettings, spec: &TaskSpec) -> String {
    let base = protocol_track(settings, spec);
    if spp_baselines::returns_by_script(&settings.regime) {
        format!("{base}+oracle-reset")
    } else {
        base
    }
}

fn protocol_track(settings: &RunSettings, spec: &TaskSpec) -> String {
    let d = &spec.defaults;
    let protocol = if settings.train_steps == 0 {
        "eval-only"
    } else if settings.train_steps == d.lite_train_steps
        && settings.eval_every == d.lite_eval_every
        && settings.num_envs == d.num_envs
        && settings.obs_mode == ObsMode::State
    {
        "lite"
    } else {
        "custom"
    };
    format!("{}/{protocol}", settings.obs_mode)
}

/// The provenance of a run of `task` whose simulator reports `simulator`.
pub fn provenance(task: TaskId, simulator: BTreeMap<String, String>) -> Provenance {
    Provenance {
        crate_version: CRATE_VERSION.to_string(),
        git_commit: GIT_COMMIT.to_string(),
        task,
        simulator,
        platform: format!("{}-{}", std::env::consts::OS, std::env::consts::ARCH),
    }
}
