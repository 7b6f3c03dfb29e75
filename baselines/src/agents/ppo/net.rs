//! The actor-critic: an MLP over the observation's vector features (normalised), separate
//! policy and value trunks of two tanh layers, a categorical head per action dimension.

use candle_core::{Tensor, D};
use spp_benchmark::StreamRng;

use super::params::Params;
use super::PpoError;

type Layer = (Tensor, Tensor);

/// Features per camera view out of the CNN encoder.
pub const VIEW_FEATURES: usize = 64;

/// The CNN over camera views (one encoder for every view): three ReLU convolutions
/// (5x5 stride 2, 3x3 stride 2, 3x3 stride 2) and a tanh projection to [`VIEW_FEATURES`].
pub struct Encoder {
    convs: Vec<(Tensor, Tensor, usize)>,
    proj: Layer,
    /// Views per observation.
    pub views: usize,
    /// Side of the (resized) square views.
    pub size: usize,
}

impl Encoder {
    fn new(
        params: &mut Params,
        prefix: &str,
        views: usize,
        size: usize,
        rng: &mut StreamRng,
    ) -> Result<Self, PpoError> {
        let spec = [(3, 16, 5, 2), (16, 32, 3, 2), (32, 32, 3, 2)];
        let mut convs = Vec::new();
        let mut side = size;
        for (i, (cin, cout, k, stride)) in spec.into_iter().enumerate() {
            let (w, b) = params.conv(&format!("{prefix}cnn.{i}"), cin, cout, k, rng)?;
            convs.push((w, b.reshape((1, cout, 1, 1))?, stride));
            if side < k {
                return Err(PpoError::Incompatible(format!("images of {size} px are too small")));
            }
            side = (side - k) / stride + 1;
        }
        let flat = 32 * side * side;
        let proj = params.linear(&format!("{prefix}cnn.proj"), flat, VIEW_FEATURES, 1.0, rng)?;
        Ok(Self { convs, proj, views, size })
    }

    /// `[n, views * VIEW_FEATURES]` from images `[n * views, 3, size, size]`.
    fn forward(&self, img: &Tensor, n: usize) -> Result<Tensor, PpoError> {
        let mut h = img.clone();
        for (w, b, stride) in &self.convs {
            h = h.conv2d(w, 0, *stride, 1, 1)?.broadcast_add(b)?.relu()?;
        }
        let h = h.flatten_from(1)?;
        let e = dense(&h, &self.proj)?.tanh()?;
        Ok(e.reshape((n, self.views * VIEW_FEATURES))?)
    }
}

/// The policy and value networks.
pub struct Net {
    actor: Vec<Layer>,
    critic: Vec<Layer>,
    /// The image encoder (rgb observations), shared by policy and value.
    pub encoder: Option<Encoder>,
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
        images: Option<(usize, usize)>,
        rng: &mut StreamRng,
    ) -> Result<Self, PpoError> {
        let outputs: usize = nvec.iter().sum();
        let encoder = match images {
            Some((views, size)) => Some(Encoder::new(params, prefix, views, size, rng)?),
            None => None,
        };
        let inputs = inputs + encoder.as_ref().map_or(0, |e| e.views * VIEW_FEATURES);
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
        Ok(Self { actor, critic, encoder, nvec })
    }

    /// The trunk input: vector features, then the image features when there is an encoder.
    fn input(&self, x: &Tensor, img: Option<&Tensor>) -> Result<Tensor, PpoError> {
        match (&self.encoder, img) {
            (Some(enc), Some(img)) => {
                let e = enc.forward(img, x.dim(0)?)?;
                Ok(Tensor::cat(&[x, &e], 1)?)
            }
            (Some(_), None) => Err(PpoError::Incompatible("the network needs images".into())),
            _ => Ok(x.clone()),
        }
    }

    /// Logits `[N, sum(nvec)]` and values `[N]` of features `[N, inputs]` (and images
    /// `[N * views, 3, size, size]` with an encoder).
    pub fn forward(&self, x: &Tensor, img: Option<&Tensor>) -> Result<(Tensor, Tensor), PpoError> {
        let x = self.input(x, img)?;
        let logits = mlp(&x, &self.actor)?;
        let value = mlp(&x, &self.critic)?.squeeze(D::Minus1)?;
        Ok((logits, value))
    }

    /// Values `[N]` only.
    pub fn value(&self, x: &Tensor, img: Option<&Tensor>) -> Result<Tensor, PpoError> {
        let x = self.input(x, img)?;
        Ok(mlp(&x, &self.critic)?.squeeze(D::Minus1)?)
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
        let net = Net::new(&mut params, "", 4, 8, vec![2, 3], None, &mut rng).unwrap();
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
        let x = Tensor::zeros((3, 4), candle_core::DType::F32, &Device::Cpu).unwrap();
        let (l, v) = net.forward(&x, None).unwrap();
        assert_eq!((l.dims(), v.dims()), (&[3, 5][..], &[3][..]));
    }
}
