//! The actor-critic: an MLP over the observation's vector features (normalised), the CNN
//! features of the camera views and the mean word embedding of the prompt; separate policy and
//! value trunks of two tanh layers, a categorical head per action dimension.

use candle_core::{Tensor, D};
use spp_benchmark::StreamRng;

use super::params::Params;
use super::PpoError;

type Layer = (Tensor, Tensor);

/// The CNN architectures of the image encoder.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Cnn {
    /// Three ReLU convolutions (16 5x5/2, 32 3x3/2, 32 3x3/2), a tanh projection to 64.
    Small,
    /// Nature-DQN: 32 8x8/4, 64 4x4/2, 64 3x3/1, a tanh projection to 512.
    Nature,
}

impl Cnn {
    /// (channels in, channels out, kernel, stride) per convolution, and features per view.
    fn spec(self) -> (Vec<(usize, usize, usize, usize)>, usize) {
        match self {
            Cnn::Small => (vec![(3, 16, 5, 2), (16, 32, 3, 2), (32, 32, 3, 2)], 64),
            Cnn::Nature => (vec![(3, 32, 8, 4), (32, 64, 4, 2), (64, 64, 3, 1)], 512),
        }
    }
}

/// The CNN over camera views (one encoder for every view): ReLU convolutions and a tanh
/// projection to `features` per view.
pub struct Encoder {
    convs: Vec<(Tensor, Tensor, usize)>,
    proj: Layer,
    /// Views per observation.
    pub views: usize,
    /// Side of the (resized) square views.
    pub size: usize,
    /// Features per view.
    pub features: usize,
}

impl Encoder {
    fn new(
        params: &mut Params,
        prefix: &str,
        (views, size, cnn): (usize, usize, Cnn),
        rng: &mut StreamRng,
    ) -> Result<Self, PpoError> {
        let (spec, features) = cnn.spec();
        let mut convs = Vec::new();
        let mut side = size;
        let mut channels = 3;
        for (i, (cin, cout, k, stride)) in spec.into_iter().enumerate() {
            let (w, b) = params.conv(&format!("{prefix}cnn.{i}"), cin, cout, k, rng)?;
            convs.push((w, b.reshape((1, cout, 1, 1))?, stride));
            if side < k {
                return Err(PpoError::Incompatible(format!("images of {size} px are too small")));
            }
            side = (side - k) / stride + 1;
            channels = cout;
        }
        let flat = channels * side * side;
        let proj = params.linear(&format!("{prefix}cnn.proj"), flat, features, 1.0, rng)?;
        Ok(Self { convs, proj, views, size, features })
    }

    /// `[n, views * features]` from images `[n * views, 3, size, size]`.
    fn forward(&self, img: &Tensor, n: usize) -> Result<Tensor, PpoError> {
        let mut h = img.clone();
        for (w, b, stride) in &self.convs {
            h = h.conv2d(w, 0, *stride, 1, 1)?.broadcast_add(b)?.relu()?;
        }
        let h = h.flatten_from(1)?;
        let e = dense(&h, &self.proj)?.tanh()?;
        Ok(e.reshape((n, self.views * self.features))?)
    }
}

/// One batch of network inputs (rows in the same order).
pub struct Inputs {
    /// Normalised vector features `[N, inputs]`.
    pub feats: Tensor,
    /// Camera views `[N * views, 3, size, size]` (networks with an encoder).
    pub images: Option<Tensor>,
    /// Bag-of-words rows `[N, vocab]` of the prompts (networks with a prompt embedding).
    pub prompts: Option<Tensor>,
    /// The GRU state `[N, recurrent]` before this step (recurrent networks).
    pub hidden: Option<Tensor>,
}

/// What the network computes for a batch.
pub struct Output {
    /// Logits `[N, sum(nvec)]`.
    pub logits: Tensor,
    /// Values `[N]`.
    pub value: Tensor,
    /// The GRU state after this step (recurrent networks).
    pub hidden: Option<Tensor>,
}

/// A GRU cell (Cho et al.): reset and update gates, candidate state.
pub struct Gru {
    input: Layer,
    state: Layer,
    /// State width.
    pub width: usize,
}

impl Gru {
    /// The next state from input `x` `[N, in]` and state `h` `[N, width]`.
    pub fn step(&self, x: &Tensor, h: &Tensor) -> Result<Tensor, PpoError> {
        let w = self.width;
        let gx = dense(x, &self.input)?;
        let gh = dense(h, &self.state)?;
        let part = |t: &Tensor, k: usize| t.narrow(1, k * w, w);
        let r = candle_nn::ops::sigmoid(&(part(&gx, 0)? + part(&gh, 0)?)?)?;
        let z = candle_nn::ops::sigmoid(&(part(&gx, 1)? + part(&gh, 1)?)?)?;
        let n = (part(&gx, 2)? + (r * part(&gh, 2)?)?)?.tanh()?;
        let keep = (&z * h)?;
        Ok(((z.neg()? + 1.0)? * n)?.add(&keep)?)
    }
}

impl Inputs {
    /// The rows `idx` of every input.
    pub fn rows(&self, idx: &Tensor, image_rows: Option<Tensor>) -> Result<Self, PpoError> {
        Ok(Self {
            feats: self.feats.index_select(idx, 0)?,
            images: image_rows,
            prompts: self.prompts.as_ref().map(|p| p.index_select(idx, 0)).transpose()?,
            hidden: None,
        })
    }
}

/// The policy and value networks.
pub struct Net {
    actor: Vec<Layer>,
    critic: Vec<Layer>,
    /// The image encoder (rgb observations), shared by policy and value.
    pub encoder: Option<Encoder>,
    /// The word-embedding table `[vocab, dim]` of the prompt, shared by policy and value.
    prompt: Option<Tensor>,
    /// The GRU over the trunk input (its state joins the trunk input), shared by both.
    pub gru: Option<Gru>,
    /// The goal vector's embedding (rgb networks), shared by both.
    goal: Option<GoalEncoder>,
    /// Choices per action dimension (one entry for a discrete space).
    pub nvec: Vec<usize>,
}

/// The optional parts of a network.
#[derive(Clone, Copy, Debug, Default)]
pub struct Extras {
    /// (views, side, architecture) of the camera views the CNN encoder reads.
    pub images: Option<(usize, usize, Cnn)>,
    /// (vocab, dim) of the prompt's word embedding.
    pub prompt: Option<(usize, usize)>,
    /// Width of the GRU state.
    pub recurrent: Option<usize>,
    /// (offset, length) of the goal vector in the features, embedded through a linear layer
    /// and a layer norm (the paper's goal encoder of its rgb networks).
    pub goal: Option<(usize, usize)>,
}

/// Features of the goal embedding.
pub const GOAL_FEATURES: usize = 32;

/// The goal vector's embedding: a linear layer, then a layer norm with learned gain and bias.
pub struct GoalEncoder {
    offset: usize,
    len: usize,
    linear: Layer,
    gain: Tensor,
    bias: Tensor,
}

impl GoalEncoder {
    fn forward(&self, feats: &Tensor) -> Result<Tensor, PpoError> {
        let g = dense(&feats.narrow(1, self.offset, self.len)?, &self.linear)?;
        let mean = g.mean_keepdim(1)?;
        let centred = g.broadcast_sub(&mean)?;
        let var = centred.sqr()?.mean_keepdim(1)?;
        let normed = centred.broadcast_div(&(var + 1e-5)?.sqrt()?)?;
        Ok(normed.broadcast_mul(&self.gain)?.broadcast_add(&self.bias)?)
    }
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
        extras: Extras,
        rng: &mut StreamRng,
    ) -> Result<Self, PpoError> {
        let outputs: usize = nvec.iter().sum();
        let encoder = match extras.images {
            Some(images) => Some(Encoder::new(params, prefix, images, rng)?),
            None => None,
        };
        let prompt = match extras.prompt {
            Some((vocab, dim)) => {
                Some(params.table(&format!("{prefix}prompt"), vocab, dim, rng)?)
            }
            None => None,
        };
        let goal = match extras.goal {
            Some((offset, len)) if len > 0 => {
                let linear =
                    params.linear(&format!("{prefix}goal"), len, GOAL_FEATURES, 1.0, rng)?;
                let (gain, bias) = params.norm(&format!("{prefix}goal.norm"), GOAL_FEATURES)?;
                Some(GoalEncoder { offset, len, linear, gain, bias })
            }
            _ => None,
        };
        let inputs = inputs
            + encoder.as_ref().map_or(0, |e| e.views * e.features)
            + extras.prompt.map_or(0, |(_, dim)| dim)
            + goal.as_ref().map_or(0, |_| GOAL_FEATURES);
        let gru = match extras.recurrent {
            Some(width) => Some(Gru {
                input: params.linear(&format!("{prefix}gru.input"), inputs, 3 * width, 1.0, rng)?,
                state: params.linear(&format!("{prefix}gru.state"), width, 3 * width, 1.0, rng)?,
                width,
            }),
            None => None,
        };
        let inputs = inputs + extras.recurrent.unwrap_or(0);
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
        Ok(Self { actor, critic, encoder, prompt, gru, goal, nvec })
    }

    /// The trunk input: vector features, then the image features when there is an encoder,
    /// then the prompt's mean word embedding when there is one, then the GRU's new state
    /// (returned too) when there is one.
    fn input(&self, inputs: &Inputs) -> Result<(Tensor, Option<Tensor>), PpoError> {
        let x = &inputs.feats;
        let mut parts = vec![x.clone()];
        match (&self.encoder, &inputs.images) {
            (Some(enc), Some(img)) => parts.push(enc.forward(img, x.dim(0)?)?),
            (Some(_), None) => {
                return Err(PpoError::Incompatible("the network needs images".into()))
            }
            _ => {}
        }
        match (&self.prompt, &inputs.prompts) {
            (Some(table), Some(bag)) => parts.push(bag.matmul(table)?),
            (Some(_), None) => {
                return Err(PpoError::Incompatible("the network needs prompts".into()))
            }
            _ => {}
        }
        if let Some(goal) = &self.goal {
            parts.push(goal.forward(x)?);
        }
        let x = Tensor::cat(&parts, 1)?;
        match (&self.gru, &inputs.hidden) {
            (Some(gru), Some(h)) => {
                let h = gru.step(&x, h)?;
                Ok((Tensor::cat(&[&x, &h], 1)?, Some(h)))
            }
            (Some(_), None) => Err(PpoError::Incompatible("the GRU needs its state".into())),
            _ => Ok((x, None)),
        }
    }

    /// Logits, values and the next GRU state.
    pub fn forward(&self, inputs: &Inputs) -> Result<Output, PpoError> {
        let (x, hidden) = self.input(inputs)?;
        let logits = mlp(&x, &self.actor)?;
        let value = mlp(&x, &self.critic)?.squeeze(D::Minus1)?;
        Ok(Output { logits, value, hidden })
    }

    /// Values `[N]` only.
    pub fn value(&self, inputs: &Inputs) -> Result<Tensor, PpoError> {
        let (x, _) = self.input(inputs)?;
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
    fn the_goal_embedding_is_layer_normalised() {
        let mut params = Params::default();
        let mut rng = StreamRng::seed_from_u64(0);
        let extras = Extras { goal: Some((1, 2)), ..Extras::default() };
        let net = Net::new(&mut params, "", 4, 8, vec![3], extras, &mut rng).unwrap();
        let x = Tensor::new(&[[9f32, 0.5, -2.0, 9.0], [9.0, 3.0, 1.0, 9.0]], &Device::Cpu).unwrap();
        let e = net.goal.as_ref().unwrap().forward(&x).unwrap().to_vec2::<f32>().unwrap();
        for row in e {
            let mean = row.iter().sum::<f32>() / row.len() as f32;
            let var = row.iter().map(|v| (v - mean).powi(2)).sum::<f32>() / row.len() as f32;
            assert!(mean.abs() < 1e-4 && (var - 1.0).abs() < 1e-3, "{mean} {var}");
        }
        let inputs = Inputs { feats: x, images: None, prompts: None, hidden: None };
        assert_eq!(net.forward(&inputs).unwrap().logits.dims(), &[2, 3]);
    }

    #[test]
    fn multi_categorical_heads_sum_log_probs_and_entropies() {
        let mut params = Params::default();
        let mut rng = StreamRng::seed_from_u64(0);
        let extras = Extras::default();
        let net = Net::new(&mut params, "", 4, 8, vec![2, 3], extras, &mut rng).unwrap();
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
        let out =
            net.forward(&Inputs { feats: x, images: None, prompts: None, hidden: None }).unwrap();
        assert_eq!((out.logits.dims(), out.value.dims()), (&[3, 5][..], &[3][..]));
    }
}
