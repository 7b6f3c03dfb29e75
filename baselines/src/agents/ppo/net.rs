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
    /// A network for `inputs` features and action dimensions `nvec`, registered in `params`
    /// with names starting with `prefix`.
    pub fn new(
        params: &mut Params,
        prefix: &str,
        inputs: usize,
        hidden: usize,
        nvec: Vec<usize>,
        rng: &mut StreamRng,
    ) -> Result<Self, PpoError> {
        let outputs: usize = nvec.iter().sum();
        let actor = vec![
            params.linear(&format!("{prefix}actor.0"), inputs, hidden, 1.0, rng)?,
            params.linear(&format!("{prefix}actor.1"), hidden, hidden, 1.0, rng)?,
            params.linear(&format!("{prefix}actor.2"), hidden, outputs, 0.01, rng)?,
        ];
        let critic = vec![
            params.linear(&format!("{prefix}critic.0"), inputs, hidden, 1.0, rng)?,
            params.linear(&format!("{prefix}critic.1"), hidden, hidden, 1.0, rng)?,
            params.linear(&format!("{prefix}critic.2"), hidden, 1, 1.0, rng)?,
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

#[cfg(test)]
mod tests {
    use candle_core::{Device, Tensor};
    use rand::SeedableRng;

    use super::*;

    #[test]
    fn multi_categorical_heads_sum_log_probs_and_entropies() {
        let mut params = Params::default();
        let mut rng = StreamRng::seed_from_u64(0);
        let net = Net::new(&mut params, "", 4, 8, vec![2, 3], &mut rng).unwrap();
        let logits =
            Tensor::new(&[[0f32, 0.0, 0.0, 0.0, 0.0], [10.0, 0.0, 0.0, 0.0, 0.0]], &Device::Cpu)
                .unwrap();
        let actions = Tensor::new(&[[1u32, 2], [0, 1]], &Device::Cpu).unwrap();
        let (logp, ent) = net.log_prob_entropy(&logits, &actions).unwrap();
        let (logp, ent) = (logp.to_vec1::<f32>().unwrap(), ent.to_vec1::<f32>().unwrap());
        let uniform = (0.5f32).ln() + (1.0f32 / 3.0).ln();
        assert!((logp[0] - uniform).abs() < 1e-5, "{logp:?}");
        assert!((ent[0] + uniform).abs() < 1e-5, "{ent:?}");
        assert!(logp[1] > -0.001 + (1.0f32 / 3.0).ln() && ent[1] < ent[0]);
        let (l, v) = net
            .forward(&Tensor::zeros((3, 4), candle_core::DType::F32, &Device::Cpu).unwrap())
            .unwrap();
        assert_eq!((l.dims(), v.dims()), (&[3, 5][..], &[3][..]));
    }
}
