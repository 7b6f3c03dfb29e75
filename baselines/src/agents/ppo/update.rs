//! One PPO update over a full rollout: GAE, then epochs of shuffled minibatches of the
//! clipped surrogate, clipped value loss and entropy bonus, each an Adam step.

use candle_core::{Device, Tensor};
use rand::seq::SliceRandom;
use spp_benchmark::StreamRng;

use super::buffer::{gae, Rollout};
use super::config::PpoConfig;
use super::images::{shifted, to_tensor};
use super::net::Net;
use super::params::{Adam, Params};
use super::PpoError;

/// Losses of the last minibatch of an update, for the run's records.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct UpdateStats {
    /// Surrogate loss.
    pub policy_loss: f32,
    /// Value loss.
    pub value_loss: f32,
    /// Mean entropy.
    pub entropy: f32,
    /// Gradient norm before clipping.
    pub grad_norm: f32,
}

/// Everything an update reads and changes.
pub struct Learner<'a> {
    /// Settings.
    pub config: &'a PpoConfig,
    /// The networks (one, or one per goal kind).
    pub nets: &'a [Net],
    /// Its parameters.
    pub params: &'a Params,
    /// The optimiser.
    pub adam: &'a mut Adam,
    /// Minibatch shuffling stream.
    pub rng: &'a mut StreamRng,
}

impl Learner<'_> {
    /// Runs the update on `rollout` of `envs` envs at learning rate `lr`.
    pub fn update(
        &mut self,
        rollout: &Rollout,
        envs: usize,
        inputs: usize,
        bootstrap: &[f32],
        lr: f64,
    ) -> Result<UpdateStats, PpoError> {
        let image = self.nets[0].encoder.as_ref().map(|e| (e.views * 3 * e.size * e.size, e.size));
        let c = self.config;
        let (adv, returns) = gae(rollout, envs, bootstrap, c.gamma, c.gae_lambda);
        let n = adv.len();
        let dims = self.nets[0].nvec.len();
        let dev = Device::Cpu;
        let feats = Tensor::from_slice(&rollout.feats, (n, inputs), &dev)?;
        let actions = Tensor::from_slice(&rollout.actions, (n, dims), &dev)?;
        let old_logp = Tensor::from_slice(&rollout.logp, n, &dev)?;
        let old_values = Tensor::from_slice(&rollout.values, n, &dev)?;
        let adv = Tensor::from_vec(adv, n, &dev)?;
        let returns = Tensor::from_vec(returns, n, &dev)?;
        let mut stats = UpdateStats::default();
        for (k, net) in self.nets.iter().enumerate() {
            let mut order: Vec<u32> = (0..n as u32)
                .filter(|&i| usize::from(rollout.policy.get(i as usize).copied().unwrap_or(0)) == k)
                .collect();
            if order.is_empty() {
                continue;
            }
            let mb = (order.len() / c.minibatches).max(1);
            for _ in 0..c.epochs {
                order.shuffle(self.rng);
                for chunk in order.chunks(mb) {
                    let idx = Tensor::from_slice(chunk, chunk.len(), &dev)?;
                    let pick = |t: &Tensor| t.index_select(&idx, 0);
                    let img = match image {
                        Some((entry, size)) => {
                            let bytes = shifted(&rollout.images, chunk, entry, size, self.rng);
                            Some(to_tensor(&bytes, size)?)
                        }
                        None => None,
                    };
                    let (logits, value) = net.forward(&pick(&feats)?, img.as_ref())?;
                    let (logp, entropy) = net.log_prob_entropy(&logits, &pick(&actions)?)?;
                    let a = pick(&adv)?;
                    let a = if chunk.len() > 1 {
                        let mean = a.mean_all()?;
                        let centred = a.broadcast_sub(&mean)?;
                        let std = centred.sqr()?.mean_all()?.sqrt()?;
                        centred.broadcast_div(&(std + 1e-8)?)?
                    } else {
                        a
                    };
                    let ratio = (logp - pick(&old_logp)?)?.exp()?;
                    let clipped = ratio.clamp(1.0 - c.clip, 1.0 + c.clip)?;
                    let surrogate = (&ratio * &a)?.minimum(&(clipped * &a)?)?;
                    let policy_loss = surrogate.mean_all()?.neg()?;
                    let (old_v, ret) = (pick(&old_values)?, pick(&returns)?);
                    let v_clipped = (&old_v + (&value - &old_v)?.clamp(-c.clip, c.clip)?)?;
                    let l1 = (&value - &ret)?.sqr()?;
                    let l2 = (v_clipped - &ret)?.sqr()?;
                    let value_loss = (l1.maximum(&l2)?.mean_all()? * 0.5)?;
                    let entropy = entropy.mean_all()?;
                    let loss = ((&policy_loss + (&value_loss * f64::from(c.value_coef))?)?
                        - (&entropy * f64::from(c.entropy_coef))?)?;
                    let grads = loss.backward()?;
                    let grad_norm = self.adam.step(self.params, &grads, lr, c.max_grad_norm)?;
                    stats = UpdateStats {
                        policy_loss: policy_loss.to_scalar()?,
                        value_loss: value_loss.to_scalar()?,
                        entropy: entropy.to_scalar()?,
                        grad_norm,
                    };
                }
            }
        }
        Ok(stats)
    }
}
