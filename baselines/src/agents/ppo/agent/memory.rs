//! The GRU states of a recurrent PPO agent: one per training env (saved in checkpoints,
//! zeroed when the env is reset) and one per evaluation slot (zeros at an episode's start).

use candle_core::{Device, Tensor};
use spp_benchmark::ActInput;

use super::{PpoAgent, PpoError};

impl PpoAgent {
    /// The GRU state tensor of `rows` (each `recurrent` wide), if the network has a GRU.
    pub(super) fn hidden_tensor(&self, rows: &[f32]) -> Result<Option<Tensor>, PpoError> {
        let w = self.state.config.recurrent;
        if w == 0 {
            return Ok(None);
        }
        Ok(Some(Tensor::from_slice(rows, (rows.len() / w, w), &Device::Cpu)?))
    }

    /// The GRU states before this act: the training envs' (zeros at first), or per evaluation
    /// slot (zeros at an episode's start).
    pub(super) fn hidden_before(&mut self, input: &ActInput<'_>, train: bool) -> Vec<f32> {
        let w = self.state.config.recurrent;
        let n = input.observations.len();
        if w == 0 {
            return Vec::new();
        }
        if train {
            if self.state.hidden.len() != n * w {
                self.state.hidden = vec![0.0; n * w];
            }
            return self.state.hidden.clone();
        }
        let mut out = Vec::with_capacity(n * w);
        for (i, env) in input.envs.iter().enumerate() {
            match self.eval_hidden.get(env) {
                Some(h) if !input.phase_start[i] => out.extend_from_slice(h),
                _ => out.extend(std::iter::repeat_n(0.0, w)),
            }
        }
        out
    }
}
