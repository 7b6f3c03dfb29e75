//! Agent settings from the command line: a TOML file (`--agent-config`) merged with
//! `--agent-option NAME=VALUE` overrides into one TOML text (kept in the run's settings so a
//! resume rebuilds the same agent), and checkpoint folders given as `--agent`.

use std::path::{Path, PathBuf};

use spp_baselines::PpoConfig;
use spp_benchmark::TaskSpec;

use crate::RunnerError;

type Result<T, E = RunnerError> = std::result::Result<T, E>;

/// The TOML text of the agent settings of `file` with `overrides` applied (None if neither).
pub fn settings_text(
    file: Option<&Path>,
    overrides: &[(String, String)],
) -> Result<Option<String>> {
    if file.is_none() && overrides.is_empty() {
        return Ok(None);
    }
    let mut table = match file {
        Some(f) => {
            let text = std::fs::read_to_string(f).map_err(|e| {
                RunnerError::Invalid(format!("cannot read agent config {}: {e}", f.display()))
            })?;
            toml::from_str::<toml::Table>(&text).map_err(|e| {
                RunnerError::Invalid(format!("agent config {} is not valid TOML: {e}", f.display()))
            })?
        }
        None => toml::Table::new(),
    };
    for (k, v) in overrides {
        let value = toml::from_str::<toml::Table>(&format!("v = {v}"))
            .ok()
            .and_then(|mut t| t.remove("v"))
            .unwrap_or_else(|| toml::Value::String(v.clone()));
        table.insert(k.clone(), value);
    }
    let text = toml::to_string(&table)
        .map_err(|e| RunnerError::Invalid(format!("agent settings: {e}")))?;
    Ok(Some(text))
}

/// PPO's settings for a task under `regime`: the paper's defaults for it, the learning rate
/// decaying over the run's `train_steps`, two policies (forward and backward, as the paper
/// trains FB-RL) under `fb-rl-gt*`, then the given settings (unknown names and bad values are
/// errors that list the accepted ones; `two_policy = false` turns the FB default off).
pub fn ppo_config(
    spec: &TaskSpec,
    settings: Option<&str>,
    train_steps: u64,
    regime: &str,
) -> Result<PpoConfig> {
    let mut config = PpoConfig::for_task(&spec.defaults.learner);
    config.lr_decay_steps = train_steps.max(1);
    config.two_policy = regime.starts_with("fb-rl-gt");
    if let Some(text) = settings {
        let table: toml::Table = toml::from_str(text)
            .map_err(|e| RunnerError::Invalid(format!("agent settings: {e}")))?;
        if table.get("recurrent").is_some_and(|v| v.as_integer().unwrap_or(0) > 0)
            && !table.contains_key("two_policy")
        {
            // A recurrent policy is one network; FB's default of two yields to it.
            config.two_policy = false;
        }
        for (k, v) in &table {
            let value = match v {
                toml::Value::String(s) => s.clone(),
                other => other.to_string(),
            };
            config.apply(k, &value).map_err(|e| RunnerError::Invalid(e.to_string()))?;
        }
    }
    Ok(config)
}

/// The agent folder of a checkpoint given as `--agent` (`results/<id>/ckpt-N` or its
/// `agent/` folder), if `name` is one.
pub fn checkpoint_dir(name: &str) -> Option<PathBuf> {
    let p = Path::new(name);
    [p.join("agent"), p.to_path_buf()].into_iter().find(|d| d.join("ppo.json").is_file())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec() -> TaskSpec {
        let factories = spp_tasks::task_factories().unwrap();
        let f = factories.iter().find(|f| f.id().name == "spp").unwrap();
        crate::training_spec(f.as_ref(), spp_benchmark::ObsMode::State, &Default::default())
            .unwrap()
    }

    #[test]
    fn ppo_trains_two_policies_under_fb_rl_gt_unless_told_otherwise() {
        let s = spec();
        assert!(ppo_config(&s, None, 1000, "fb-rl-gt").unwrap().two_policy);
        assert!(ppo_config(&s, None, 1000, "fb-rl-gt-25k").unwrap().two_policy);
        assert!(!ppo_config(&s, None, 1000, "ours-std").unwrap().two_policy);
        let off = ppo_config(&s, Some("two_policy = false"), 1000, "fb-rl-gt").unwrap();
        assert!(!off.two_policy);
        let gru = ppo_config(&s, Some("recurrent = 64"), 1000, "fb-rl-gt").unwrap();
        assert!(!gru.two_policy && gru.recurrent == 64, "a recurrent policy is one network");
    }
}
