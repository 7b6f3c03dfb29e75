//! The PPO agent's checkpoint files: `weights.safetensors`, `optimizer.safetensors` (Adam
//! moments), `ppo.json` (settings, normaliser, the unfinished rollout, streams, counters, GRU
//! states) and `rollout_images.safetensors` (the unfinished rollout's camera views).

use std::path::Path;

use candle_core::{Device, Tensor};
use spp_benchmark::AgentError;

use super::state_check::Shape;
use super::{PpoAgent, PpoConfig, State};

impl PpoAgent {
    pub(super) fn save_checkpoint(&self, dir: &Path) -> Result<(), AgentError> {
        let ck = |e: String| AgentError::Checkpoint { path: dir.display().to_string(), message: e };
        std::fs::create_dir_all(dir).map_err(|e| ck(e.to_string()))?;
        self.params.save(&dir.join("weights.safetensors")).map_err(|e| ck(e.to_string()))?;
        self.adam.save(&dir.join("optimizer.safetensors")).map_err(|e| ck(e.to_string()))?;
        let mut state = self.state.clone();
        state.adam_t = self.adam.t;
        let json = serde_json::to_vec(&state).map_err(|e| ck(e.to_string()))?;
        std::fs::write(dir.join("ppo.json"), json).map_err(|e| ck(e.to_string()))?;
        let mut images = self.state.rollout.images.clone();
        if let Some(p) = &self.state.pending {
            images.extend_from_slice(&p.images);
        }
        let n = images.len();
        let t = Tensor::from_vec(images, n, &Device::Cpu).map_err(|e| ck(e.to_string()))?;
        let map = std::collections::HashMap::from([("images".to_string(), t)]);
        candle_core::safetensors::save(&map, dir.join("rollout_images.safetensors"))
            .map_err(|e| ck(e.to_string()))
    }

    pub(super) fn load_checkpoint(&mut self, dir: &Path) -> Result<(), AgentError> {
        let ck = |e: String| AgentError::Checkpoint { path: dir.display().to_string(), message: e };
        let text = std::fs::read(dir.join("ppo.json")).map_err(|e| ck(e.to_string()))?;
        let state: State =
            serde_json::from_slice(&text).map_err(|e| ck(format!("ppo.json: {e}")))?;
        let (a, b) = (&state.config, &self.state.config);
        let shape = |c: &PpoConfig| {
            (c.hidden, c.two_policy, c.prompt_dim, c.prompt_vocab, c.cnn, c.recurrent)
        };
        if shape(a) != shape(b) {
            return Err(ck(format!(
                "saved with (hidden, two_policy, prompt_dim, prompt_vocab, cnn, recurrent) = {:?}; \
                 this agent has {:?}",
                shape(a),
                shape(b)
            )));
        }
        let nvec = self.nets[0].nvec.clone();
        let shape = Shape { inputs: self.inputs, nvec: &nvec, policies: self.nets.len() };
        state.check(&shape).map_err(|e| ck(format!("ppo.json: {e}")))?;
        self.params.load(&dir.join("weights.safetensors")).map_err(|e| ck(e.to_string()))?;
        self.adam.load(&dir.join("optimizer.safetensors")).map_err(|e| ck(e.to_string()))?;
        self.adam.t = state.adam_t;
        self.state = state;
        let path = dir.join("rollout_images.safetensors");
        let map = candle_core::safetensors::load(&path, &Device::Cpu)
            .map_err(|e| ck(format!("{}: {e}", path.display())))?;
        let mut images = map
            .get("images")
            .ok_or_else(|| ck(format!("{}: no `images`", path.display())))?
            .to_vec1::<u8>()
            .map_err(|e| ck(e.to_string()))?;
        let entry = self.views.len() * 3 * self.state.config.image_size.pow(2);
        let rollout_len = self.state.rollout.logp.len() * entry;
        let pending_len = self.state.pending.as_ref().map_or(0, |p| p.logp.len() * entry);
        if images.len() != rollout_len + pending_len {
            return Err(ck(format!(
                "{}: {} image bytes, the rollout and pending step need {}",
                path.display(),
                images.len(),
                rollout_len + pending_len
            )));
        }
        let pending = images.split_off(rollout_len);
        self.state.rollout.images = images;
        if let Some(p) = &mut self.state.pending {
            p.images = pending;
        }
        Ok(())
    }
}
