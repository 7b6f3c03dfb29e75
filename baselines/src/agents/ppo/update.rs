//! One PPO update over a full rollout: GAE, then epochs of shuffled minibatches of the
//! clipped surrogate, clipped value loss and entropy bonus, each an Adam step. Feed-forward
//! networks shuffle single samples; a recurrent network shuffles whole env sequences and
//! replays each from its stored GRU state (backpropagation through the rollout).

use candle_core::{Device, Tensor};
use rand::seq::SliceRandom;
use spp_benchmark::StreamRng;

use super::buffer::{gae, Rollout};
use super::config::PpoConfig;
use super::images::{shifted, to_tensor};
use super::net::{Inputs, Net, Output};
use super::params::{Adam, Params};
use super::prompt::bag_of_words;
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

/// The rollout as tensors.
struct Batch {
    all: Inputs,
    actions: Tensor,
    old_logp: Tensor,
    old_values: Tensor,
    adv: Tensor,
    returns: Tensor,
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
        let c = self.config;
        let (adv, returns) = gae(rollout, envs, bootstrap, c.gamma, c.gae_lambda);
        let n = adv.len();
        let dims = self.nets[0].nvec.len();
        let dev = Device::Cpu;
        let batch = Batch {
            all: Inputs {
                feats: Tensor::from_slice(&rollout.feats, (n, inputs), &dev)?,
                images: None,
                prompts: (c.prompt_dim > 0)
                    .then(|| bag_of_words(&rollout.tokens, c.prompt_vocab))
                    .transpose()?,
                hidden: None,
            },
            actions: Tensor::from_slice(&rollout.actions, (n, dims), &dev)?,
            old_logp: Tensor::from_slice(&rollout.logp, n, &dev)?,
            old_values: Tensor::from_slice(&rollout.values, n, &dev)?,
            adv: Tensor::from_vec(adv, n, &dev)?,
            returns: Tensor::from_vec(returns, n, &dev)?,
        };
        let mut stats = UpdateStats::default();
        for (k, net) in self.nets.iter().enumerate() {
            if net.gru.is_some() {
                stats = self.update_sequences(net, rollout, envs, &batch, lr)?;
                continue;
            }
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
                    let img = self.images(net, rollout, chunk)?;
                    let out = net.forward(&batch.all.rows(&idx, img)?)?;
                    stats = self.step(net, &batch, &out, &idx, chunk.len(), lr)?;
                }
            }
        }
        Ok(stats)
    }

    /// The augmented camera views of rollout entries `rows` (networks with an encoder).
    fn images(
        &mut self,
        net: &Net,
        rollout: &Rollout,
        rows: &[u32],
    ) -> Result<Option<Tensor>, PpoError> {
        let Some(e) = &net.encoder else { return Ok(None) };
        let entry = e.views * 3 * e.size * e.size;
        let bytes = shifted(&rollout.images, rows, entry, e.size, self.rng);
        Ok(Some(to_tensor(&bytes, e.size)?))
    }

    /// Recurrent update: minibatches of whole env sequences, each replayed step by step from
    /// the rollout's first GRU state, zeroed after every env reset.
    fn update_sequences(
        &mut self,
        net: &Net,
        rollout: &Rollout,
        envs: usize,
        batch: &Batch,
        lr: f64,
    ) -> Result<UpdateStats, PpoError> {
        let c = self.config;
        let width = net.gru.as_ref().map_or(0, |g| g.width);
        let dev = Device::Cpu;
        let mut env_order: Vec<usize> = (0..envs).collect();
        let per = (envs / c.minibatches).max(1);
        let mut stats = UpdateStats::default();
        for _ in 0..c.epochs {
            env_order.shuffle(self.rng);
            for group in env_order.chunks(per) {
                let h0: Vec<f32> = group
                    .iter()
                    .flat_map(|&e| rollout.hidden0[e * width..(e + 1) * width].iter().copied())
                    .collect();
                let mut h = Tensor::from_vec(h0, (group.len(), width), &dev)?;
                let (mut logits, mut values, mut rows) = (Vec::new(), Vec::new(), Vec::new());
                for t in 0..rollout.steps {
                    let idx_t: Vec<u32> = group.iter().map(|&e| (t * envs + e) as u32).collect();
                    if t > 0 {
                        let keep: Vec<f32> = group
                            .iter()
                            .map(|&e| if rollout.resets[(t - 1) * envs + e] { 0.0 } else { 1.0 })
                            .collect();
                        let keep = Tensor::from_vec(keep, (group.len(), 1), &dev)?;
                        h = h.broadcast_mul(&keep)?;
                    }
                    let idx = Tensor::from_slice(&idx_t, idx_t.len(), &dev)?;
                    let img = self.images(net, rollout, &idx_t)?;
                    let mut inp = batch.all.rows(&idx, img)?;
                    inp.hidden = Some(h);
                    let out = net.forward(&inp)?;
                    h = out.hidden.expect("a recurrent network returns its state");
                    logits.push(out.logits);
                    values.push(out.value);
                    rows.extend(idx_t);
                }
                let out = Output {
                    logits: Tensor::cat(&logits, 0)?,
                    value: Tensor::cat(&values, 0)?,
                    hidden: None,
                };
                let idx = Tensor::from_slice(&rows, rows.len(), &dev)?;
                stats = self.step(net, batch, &out, &idx, rows.len(), lr)?;
            }
        }
        Ok(stats)
    }

    /// The losses of one minibatch (rollout rows `idx`, whose outputs are `out`) and the Adam
    /// step on them.
    fn step(
        &mut self,
        net: &Net,
        batch: &Batch,
        out: &Output,
        idx: &Tensor,
        rows: usize,
        lr: f64,
    ) -> Result<UpdateStats, PpoError> {
        let c = self.config;
        let pick = |t: &Tensor| t.index_select(idx, 0);
        let (logp, entropy) = net.log_prob_entropy(&out.logits, &pick(&batch.actions)?)?;
        let a = pick(&batch.adv)?;
        let a = if rows > 1 {
            let mean = a.mean_all()?;
            let centred = a.broadcast_sub(&mean)?;
            let std = centred.sqr()?.mean_all()?.sqrt()?;
            centred.broadcast_div(&(std + 1e-8)?)?
        } else {
            a
        };
        let ratio = (logp - pick(&batch.old_logp)?)?.exp()?;
        let clipped = ratio.clamp(1.0 - c.clip, 1.0 + c.clip)?;
        let surrogate = (&ratio * &a)?.minimum(&(clipped * &a)?)?;
        let policy_loss = surrogate.mean_all()?.neg()?;
        let (old_v, ret) = (pick(&batch.old_values)?, pick(&batch.returns)?);
        let value = &out.value;
        let v_clipped = (&old_v + (value - &old_v)?.clamp(-c.clip, c.clip)?)?;
        let l1 = (value - &ret)?.sqr()?;
        let l2 = (v_clipped - &ret)?.sqr()?;
        let value_loss = (l1.maximum(&l2)?.mean_all()? * 0.5)?;
        let entropy = entropy.mean_all()?;
        let loss = ((&policy_loss + (&value_loss * f64::from(c.value_coef))?)?
            - (&entropy * f64::from(c.entropy_coef))?)?;
        let grads = loss.backward()?;
        let grad_norm = self.adam.step(self.params, &grads, lr, c.max_grad_norm)?;
        Ok(UpdateStats {
            policy_loss: policy_loss.to_scalar()?,
            value_loss: value_loss.to_scalar()?,
            entropy: entropy.to_scalar()?,
            grad_norm,
        })
    }
}
