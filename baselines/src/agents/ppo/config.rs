//! PPO hyperparameters: the paper's per-task defaults (Appendix "Training Hyperparameters"),
//! which each task's protocol holds (`TaskDefaults::learner`), overridable from a TOML file
//! (`--agent-config`) or `--agent-option name=value`.

use serde::{Deserialize, Serialize};
use spp_benchmark::LearnerDefaults;

pub use super::net::Cnn;

/// Every PPO setting.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PpoConfig {
    /// Discount.
    pub gamma: f32,
    /// GAE lambda.
    pub gae_lambda: f32,
    /// Value-loss coefficient.
    pub value_coef: f32,
    /// Entropy bonus coefficient.
    pub entropy_coef: f32,
    /// Global gradient-norm clip.
    pub max_grad_norm: f32,
    /// Surrogate (and value) clip range.
    pub clip: f32,
    /// Learning rate at the start; decays linearly to `lr_end`.
    pub lr: f64,
    /// Learning rate at `lr_decay_steps` env steps.
    pub lr_end: f64,
    /// Env steps over which the learning rate decays (the run's training steps by default).
    pub lr_decay_steps: u64,
    /// Steps per env per rollout.
    pub rollout: usize,
    /// Epochs per update.
    pub epochs: usize,
    /// Minibatches per epoch.
    pub minibatches: usize,
    /// Hidden layer width of the MLP encoder and heads.
    pub hidden: usize,
    /// Seed of the weight initialisation and minibatch shuffling.
    pub seed: u64,
    /// Side the camera views are resized to before the CNN encoder (rgb observations).
    pub image_size: usize,
    /// The image encoder: `small` (default) or `nature` (Nature-DQN size).
    pub cnn: Cnn,
    /// Width of the prompt's learned word embedding (0: the network does not read the prompt).
    pub prompt_dim: usize,
    /// Hash buckets of the prompt's words.
    pub prompt_vocab: usize,
    /// Width of a GRU over the trunk input whose state joins it (0: feed-forward). Its state
    /// is zeroed when the env is reset, not at goal switches (memory of the same world).
    pub recurrent: usize,
    /// One actor-critic per goal kind, as the paper trains FB-RL: backward goals get their own
    /// network (`pi1.`), task and random goals share the first.
    pub two_policy: bool,
    /// The smallest spread the input normaliser divides a feature by (`features::MIN_SPREAD`,
    /// 0.05, since semantics v3; 0 gives semantics v2's `sqrt(var + 1e-8)` alone: an ablation
    /// setting, docs/claims.md "What the SPP jump is due to").
    pub input_min_spread: f64,
}

impl Default for PpoConfig {
    fn default() -> Self {
        Self::spp()
    }
}

impl PpoConfig {
    /// SPP: lr 3e-4 to 2e-4, rollout 200, 10 epochs, 4 minibatches, clip 0.1 (the task
    /// protocol's [`LearnerDefaults::default`]).
    pub fn spp() -> Self {
        Self {
            gamma: 0.99,
            gae_lambda: 0.95,
            value_coef: 0.5,
            entropy_coef: 0.01,
            max_grad_norm: 0.5,
            clip: 0.1,
            lr: 3e-4,
            lr_end: 2e-4,
            lr_decay_steps: 500_000,
            rollout: 200,
            epochs: 10,
            minibatches: 4,
            hidden: 128,
            seed: 0,
            two_policy: false,
            image_size: 64,
            cnn: Cnn::Small,
            prompt_dim: 16,
            prompt_vocab: 256,
            recurrent: 0,
            input_min_spread: super::features::MIN_SPREAD,
        }
    }

    /// The settings a task's protocol gives ([`LearnerDefaults`], the paper's per-task
    /// hyper-parameters: learning rate, rollout, epochs, minibatches, clip, recurrence) over
    /// SPP's for everything else.
    pub fn for_task(defaults: &LearnerDefaults) -> Self {
        let d = defaults;
        Self {
            lr: d.lr,
            lr_end: d.lr_end,
            rollout: d.rollout,
            epochs: d.epochs,
            minibatches: d.minibatches,
            clip: d.clip,
            recurrent: d.recurrent,
            ..Self::spp()
        }
    }

    /// Applies `name=value` overrides (the field names above), naming a bad one.
    pub fn apply(&mut self, name: &str, value: &str) -> Result<(), String> {
        let mut table = toml::Table::try_from(&*self).map_err(|e| e.to_string())?;
        let old = table.get(name).cloned().ok_or_else(|| {
            let names: Vec<&str> = table.keys().map(|k| k.as_str()).collect();
            format!("unknown PPO setting `{name}`; accepted: {}", names.join(", "))
        })?;
        let parsed = match old {
            toml::Value::Integer(_) => value.parse::<i64>().map(toml::Value::Integer).ok(),
            toml::Value::Float(_) => {
                value.parse::<f64>().ok().filter(|v| v.is_finite()).map(toml::Value::Float)
            }
            toml::Value::Boolean(_) => value.parse::<bool>().map(toml::Value::Boolean).ok(),
            toml::Value::String(_) => Some(toml::Value::String(value.into())),
            _ => None,
        }
        .ok_or_else(|| format!("PPO setting `{name}` has bad value `{value}`"))?;
        table.insert(name.into(), parsed);
        *self = table
            .try_into()
            .map_err(|e: toml::de::Error| format!("PPO setting `{name}` = `{value}`: {e}"))?;
        self.validate()
    }

    /// Checks ranges.
    pub fn validate(&self) -> Result<(), String> {
        let unit = |v: f32| (0.0..=1.0).contains(&v);
        if !unit(self.gamma) || !unit(self.gae_lambda) {
            return Err(format!(
                "gamma {} and gae_lambda {} must lie in [0, 1]",
                self.gamma, self.gae_lambda
            ));
        }
        if self.rollout == 0 || self.epochs == 0 || self.minibatches == 0 || self.hidden == 0 {
            return Err("rollout, epochs, minibatches and hidden must be positive".into());
        }
        if self.recurrent > 0 && self.two_policy {
            return Err("recurrent and two_policy cannot be combined".into());
        }
        if self.prompt_dim > 0 && self.prompt_vocab == 0 {
            return Err("prompt_vocab must be positive when prompt_dim is".into());
        }
        if self.image_size < 32 {
            return Err(format!("image_size {} must be at least 32", self.image_size));
        }
        let positive = |v: f64| v > 0.0 && v.is_finite();
        let (clip, norm) = (f64::from(self.clip), f64::from(self.max_grad_norm));
        if !(positive(self.lr) && positive(self.lr_end) && positive(clip) && positive(norm)) {
            return Err("lr, lr_end, clip and max_grad_norm must be positive and finite".into());
        }
        if !(0.0..=10.0).contains(&self.input_min_spread) {
            return Err(format!("input_min_spread {} must lie in [0, 10]", self.input_min_spread));
        }
        if !(self.value_coef.is_finite() && self.entropy_coef.is_finite()) {
            return Err("value_coef and entropy_coef must be finite".into());
        }
        for (name, value, max) in [
            ("rollout", self.rollout, 100_000),
            ("epochs", self.epochs, 1_000),
            ("minibatches", self.minibatches, 100_000),
            ("hidden", self.hidden, 8_192),
            ("image_size", self.image_size, 512),
            ("prompt_dim", self.prompt_dim, 4_096),
            ("prompt_vocab", self.prompt_vocab, 1 << 20),
            ("recurrent", self.recurrent, 8_192),
        ] {
            if value > max {
                return Err(format!("{name} = {value}; accepted: at most {max}"));
            }
        }
        Ok(())
    }

    /// The learning rate after `steps` env steps.
    pub fn lr_at(&self, steps: u64) -> f64 {
        let f = (steps as f64 / self.lr_decay_steps.max(1) as f64).min(1.0);
        self.lr + (self.lr_end - self.lr) * f
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_task_protocol_gives_the_settings_and_its_default_is_spps() {
        assert_eq!(PpoConfig::for_task(&LearnerDefaults::default()), PpoConfig::spp());
        let gru = LearnerDefaults { rollout: 128, recurrent: 128, ..LearnerDefaults::default() };
        let c = PpoConfig::for_task(&gru);
        assert_eq!((c.rollout, c.recurrent, c.hidden), (128, 128, PpoConfig::spp().hidden));
    }
}
