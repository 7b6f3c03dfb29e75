//! PPO update throughput on synthetic rollouts (for `spp-bench bench ppo`): the same networks
//! and update as training, timed over one full update.

use std::time::Instant;

use rand::{Rng, SeedableRng};
use spp_benchmark::StreamRng;

use super::buffer::{Rollout, CONTINUES, TERMINATED};
use super::config::PpoConfig;
use super::net::{Extras, Net};
use super::params::{Adam, Params};
use super::prompt::{push_tokens, PROMPT_TOKENS};
use super::update::Learner;
use super::PpoError;

/// What one update looked like.
#[derive(Clone, Copy, Debug)]
pub struct UpdateRate {
    /// Samples in the rollout (steps x envs).
    pub samples: usize,
    /// Epochs per update.
    pub epochs: usize,
    /// Wall time of the update, in seconds.
    pub seconds: f64,
}

impl UpdateRate {
    /// One sample through one epoch (forward and backward) per second.
    pub fn sample_epochs_per_second(&self) -> f64 {
        (self.samples * self.epochs) as f64 / self.seconds
    }
}

/// Times one update of a network for `inputs` vector features, actions `nvec`, `views` camera
/// views (0: none) and `envs` envs on a random rollout of `config.rollout` steps.
pub fn update_rate(
    config: &PpoConfig,
    inputs: usize,
    nvec: Vec<usize>,
    views: usize,
    envs: usize,
) -> Result<UpdateRate, PpoError> {
    let mut rng = StreamRng::seed_from_u64(config.seed);
    let mut params = Params::default();
    let extras = Extras {
        images: (views > 0).then_some((views, config.image_size, config.cnn)),
        prompt: (config.prompt_dim > 0).then_some((config.prompt_vocab, config.prompt_dim)),
        recurrent: (config.recurrent > 0).then_some(config.recurrent),
        goal: (views > 0).then_some((0, 6.min(inputs))),
    };
    let dims = nvec.len();
    let net = Net::new(&mut params, "", inputs, config.hidden, nvec.clone(), extras, &mut rng)?;
    let mut adam = Adam::new(&params)?;
    let n = config.rollout * envs;
    let mut r = Rollout { steps: config.rollout, ..Default::default() };
    r.feats = (0..n * inputs).map(|_| rng.random_range(-1.0..1.0)).collect();
    r.actions = (0..n * dims).map(|i| rng.random_range(0..nvec[i % dims] as u32)).collect();
    r.logp = vec![-(nvec.iter().map(|&k| k as f32).product::<f32>()).ln(); n];
    r.values = (0..n).map(|_| rng.random_range(-1.0..1.0)).collect();
    r.rewards = (0..n).map(|_| rng.random_range(-0.1..1.0)).collect();
    r.ends = (0..n).map(|i| if i % 97 == 0 { TERMINATED } else { CONTINUES }).collect();
    r.trunc_values = vec![0.0; n];
    r.policy = vec![0; n];
    r.resets = (0..n).map(|i| i % 97 == 0).collect();
    r.hidden0 = vec![0.0; envs * config.recurrent];
    r.images = (0..n * views * 3 * config.image_size.pow(2)).map(|_| rng.random()).collect();
    if config.prompt_dim > 0 {
        for i in 0..n {
            let prompt = ["Put apple into bowl.", "Pick mug."][i % 2];
            push_tokens(prompt, config.prompt_vocab, &mut r.tokens);
        }
        debug_assert_eq!(r.tokens.len(), n * PROMPT_TOKENS);
    }
    let bootstrap = vec![0f32; envs];
    let mut shuffle = StreamRng::seed_from_u64(1);
    let mut learner = Learner {
        config,
        nets: std::slice::from_ref(&net),
        params: &params,
        adam: &mut adam,
        rng: &mut shuffle,
    };
    let start = Instant::now();
    learner.update(&r, envs, inputs, &bootstrap, config.lr)?;
    Ok(UpdateRate { samples: n, epochs: config.epochs, seconds: start.elapsed().as_secs_f64() })
}
