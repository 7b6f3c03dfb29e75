//! The actor-critic: an MLP over the observation's vector features (normalised), separate
//! policy and value trunks of two tanh layers, a categorical head per action dimension.

use candle_core::{Tensor, D};
use spp_benchmark::StreamRng;

use super::params::Params;
use super::PpoError;

type Layer = (Tensor, Tensor);

/// The policy and value networks.
pub struct Net {
    actor: Vec<Layer>,
    critic: Vec<Layer>,
    /// Choices per action dimension (one entry for a discrete space).
    pub nvec: Vec<usize>,
}

fn dense(x: &Tensor, (w, b): &Layer) -> Result<Tensor, PpoError> {
    Ok(x.matmul(&w.t()?)?.broadcast_add(b)?)
}

fn mlp(x: &Tensor, layers: &[Layer]) -> Result<Tensor, PpoError> {
    let mut h = x.clone();
    for (i, l) in layers.iter().enumerate() {
        h = dense(&h, l)?;
        if i + 1 < layers.len() {
            h = h.tanh()?;
        }
    }
    Ok(h)
}

impl Net {
    /// A network for `inputs` features and action dimensions `nvec`, registered in `params`.
    pub fn new(
        params: &mut Params,
        inputs: usize,
        hidden: usize,
        nvec: Vec<usize>,
        rng: &mut StreamRng,
    ) -> Result<Self, PpoError> {
        let outputs: usize = nvec.iter().sum();
        let actor = vec![
            params.linear("actor.0", inputs, hidden, 1.0, rng)?,
            params.linear("actor.1", hidden, hidden, 1.0, rng)?,
            params.linear("actor.2", hidden, outputs, 0.01, rng)?,
        ];
        let critic = vec![
            params.linear("critic.0", inputs, hidden, 1.0, rng)?,
            params.linear("critic.1", hidden, hidden, 1.0, rng)?,
            params.linear("critic.2", hidden, 1, 1.0, rng)?,
        ];
        Ok(Self { actor, critic, nvec })
    }

    /// Logits `[N, sum(nvec)]` and values `[N]` of features `[N, inputs]`.
    pub fn forward(&self, x: &Tensor) -> Result<(Tensor, Tensor), PpoError> {
        let logits = mlp(x, &self.actor)?;
        let value = mlp(x, &self.critic)?.squeeze(D::Minus1)?;
        Ok((logits, value))
    }

    /// Values `[N]` only.
    pub fn value(&self, x: &Tensor) -> Result<Tensor, PpoError> {
        Ok(mlp(x, &self.critic)?.squeeze(D::Minus1)?)
    }

    /// Log-probabilities `[N]` of `actions` (`[N, dims]`, u32) and entropies `[N]`, summed over
    /// the action dimensions.
    pub fn log_prob_entropy(
        &self,
        logits: &Tensor,
        actions: &Tensor,
    ) -> Result<(Tensor, Tensor), PpoError> {
        let mut offset = 0;
        let mut logp: Option<Tensor> = None;
        let mut ent: Option<Tensor> = None;
        for (d, &n) in self.nvec.iter().enumerate() {
            let l = candle_nn::ops::log_softmax(&logits.narrow(1, offset, n)?, D::Minus1)?;
            let a = actions.narrow(1, d, 1)?.contiguous()?;
            let lp = l.gather(&a, 1)?.squeeze(1)?;
            let e = (l.exp()? * &l)?.sum(1)?.neg()?;
            logp = Some(match logp {
                Some(t) => (t + lp)?,
                None => lp,
            });
            ent = Some(match ent {
                Some(t) => (t + e)?,
                None => e,
            });
            offset += n;
        }
        Ok((logp.expect("at least one dimension"), ent.expect("at least one dimension")))
    }
}
