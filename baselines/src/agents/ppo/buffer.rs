//! The rollout of one update: per lockstep and env the normalised features, action, its
//! log-probability and value, the reward, how the step ended, and the bootstrap value of a
//! truncated phase (from the harness's final observation).

use serde::{Deserialize, Serialize};

/// How a step ended.
pub const CONTINUES: u8 = 0;
/// The phase ended by the task's rule: no bootstrap.
pub const TERMINATED: u8 = 1;
/// The phase ended otherwise: bootstrap from the final observation's value.
pub const TRUNCATED: u8 = 2;

/// A rollout, flat in (step, env) order.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Rollout {
    /// Features, `inputs` per entry.
    pub feats: Vec<f32>,
    /// Actions, one index per action dimension.
    pub actions: Vec<u32>,
    /// Log-probabilities at collection.
    pub logp: Vec<f32>,
    /// Values at collection.
    pub values: Vec<f32>,
    /// Rewards.
    pub rewards: Vec<f32>,
    /// [`CONTINUES`], [`TERMINATED`] or [`TRUNCATED`].
    pub ends: Vec<u8>,
    /// Bootstrap value of a truncated step (0 otherwise).
    pub trunc_values: Vec<f32>,
    /// Resized camera views (u8 CHW per entry; empty without cameras); saved beside the JSON
    /// as a safetensors tensor.
    #[serde(skip)]
    pub images: Vec<u8>,
    /// Prompt word buckets, `PROMPT_TOKENS` per entry (empty without a prompt embedding).
    #[serde(default)]
    pub tokens: Vec<u32>,
    /// The env was reset after this step (a recurrent network's state is zeroed).
    #[serde(default)]
    pub resets: Vec<bool>,
    /// GRU state of every env before the rollout's first step (recurrent networks).
    #[serde(default)]
    pub hidden0: Vec<f32>,
    /// Which policy acted (0 unless `two_policy`).
    #[serde(default)]
    pub policy: Vec<u8>,
    /// Locksteps stored.
    pub steps: usize,
}

impl Rollout {
    /// Empties the rollout, keeping its buffers.
    pub fn clear(&mut self) {
        self.feats.clear();
        self.actions.clear();
        self.logp.clear();
        self.values.clear();
        self.rewards.clear();
        self.ends.clear();
        self.trunc_values.clear();
        self.policy.clear();
        self.tokens.clear();
        self.resets.clear();
        self.hidden0.clear();
        self.images.clear();
        self.steps = 0;
    }
}

/// Advantages and returns by GAE over a rollout of `envs` envs; `bootstrap` holds the value of
/// each env's observation after the last step. A phase end cuts the recursion; a truncated one
/// bootstraps from its final observation.
pub fn gae(
    r: &Rollout,
    envs: usize,
    bootstrap: &[f32],
    gamma: f32,
    lambda: f32,
) -> (Vec<f32>, Vec<f32>) {
    let n = r.steps * envs;
    let mut adv = vec![0f32; n];
    for (e, &last) in bootstrap.iter().enumerate().take(envs) {
        let mut next_adv = 0f32;
        let mut next_value = last;
        for t in (0..r.steps).rev() {
            let i = t * envs + e;
            let (nv, na) = match r.ends[i] {
                TERMINATED => (0.0, 0.0),
                TRUNCATED => (r.trunc_values[i], 0.0),
                _ => (next_value, next_adv),
            };
            let delta = r.rewards[i] + gamma * nv - r.values[i];
            adv[i] = delta + gamma * lambda * na;
            next_adv = adv[i];
            next_value = r.values[i];
        }
    }
    let returns = adv.iter().zip(&r.values).map(|(a, v)| a + v).collect();
    (adv, returns)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gae_cuts_at_phase_ends_and_bootstraps_truncations() {
        // One env, three steps: continue, truncated (bootstrap 2.0), terminated.
        let r = Rollout {
            values: vec![1.0, 1.0, 1.0],
            rewards: vec![0.0, 0.0, 1.0],
            ends: vec![CONTINUES, TRUNCATED, TERMINATED],
            trunc_values: vec![0.0, 2.0, 0.0],
            steps: 3,
            ..Default::default()
        };
        let (adv, ret) = gae(&r, 1, &[5.0], 0.5, 1.0);
        // t2: 1 - 1 = 0; t1: 0 + 0.5 * 2 - 1 = 0; t0: 0 + 0.5 * 1 - 1 + 0.5 * 0 = -0.5.
        assert_eq!(adv, [-0.5, 0.0, 0.0]);
        assert_eq!(ret, [0.5, 1.0, 1.0]);
        // Without ends the last step bootstraps from the next observation's value.
        let r2 = Rollout { ends: vec![CONTINUES; 3], ..r };
        let (adv, _) = gae(&r2, 1, &[5.0], 0.5, 1.0);
        assert_eq!(adv[2], 1.0 + 0.5 * 5.0 - 1.0);
    }
}
