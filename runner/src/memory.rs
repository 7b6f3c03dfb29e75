//! A run's memory estimate: what its observation buffers and (for PPO) its rollout will hold,
//! checked against the memory the machine has free before anything is allocated, so a run
//! that cannot fit is refused with the figures instead of being killed hours in.

use spp_benchmark::TaskSpec;

use crate::agent_config::ppo_config;
use crate::RunnerError;

/// Bytes a run will hold for long (the larger buffers only; the simulation itself is small).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct MemoryEstimate {
    /// Observation buffers of the K training envs and the evaluation batch (frames, features).
    pub observations: u64,
    /// PPO's rollout (features and resized views) and the largest minibatch as f32 tensors.
    pub rollout: u64,
}

impl MemoryEstimate {
    /// Both together.
    pub fn total(&self) -> u64 {
        self.observations.saturating_add(self.rollout)
    }
}

/// The estimate for `num_envs` envs of `spec` (plus `eval_batch` evaluation slots) and agent
/// `agent` with its settings (only `ppo` keeps a rollout).
pub fn estimate(
    spec: &TaskSpec,
    num_envs: usize,
    eval_batch: usize,
    agent: &str,
    settings: Option<&str>,
    train_steps: u64,
    regime: &str,
) -> Result<MemoryEstimate, RunnerError> {
    let space = &spec.observation_space;
    let frame: u64 =
        space.cameras.iter().map(|c| u64::from(c.width) * u64::from(c.height) * 4).sum();
    let state_len = space.proprio.low.len()
        + space.goal.low.len()
        + space.state.as_ref().map_or(0, |p| p.low.len());
    let features = 4 * (state_len as u64 + 64);
    // The current and final observation of every training env, one per evaluation slot.
    let slots = 2 * num_envs as u64 + eval_batch as u64;
    let observations = slots.saturating_mul(frame + features);
    let rollout = if agent == "ppo" {
        let c = ppo_config(spec, settings, train_steps, regime)?;
        let views = space.cameras.len() as u64;
        let image = views * 3 * (c.image_size as u64).pow(2);
        let entry = features + image + 64;
        let entries = (c.rollout as u64 + 1).saturating_mul(num_envs as u64);
        let minibatch = entries / c.minibatches.max(1) as u64;
        // The rollout keeps u8 views; a minibatch's views become f32 tensors (x4) with
        // their activations and gradients (about x4 again).
        entries.saturating_mul(entry).saturating_add(minibatch.saturating_mul(image * 16))
    } else {
        0
    };
    Ok(MemoryEstimate { observations, rollout })
}

/// Free memory (`MemAvailable` of `/proc/meminfo`), where the system tells it.
pub fn available_memory() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kib: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib * 1024)
}

/// Refuses an estimate above 90 % of `available` bytes, naming what to lower.
pub fn check_fits(estimate: &MemoryEstimate, available: Option<u64>) -> Result<(), RunnerError> {
    let Some(free) = available else { return Ok(()) };
    if estimate.total() as f64 > 0.9 * free as f64 {
        return Err(RunnerError::OutOfMemory { needs: *estimate, free });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_run_over_the_free_memory_is_refused_with_its_figures() {
        let e = MemoryEstimate { observations: 3 << 30, rollout: 20 << 30 };
        let err = check_fits(&e, Some(16 << 30)).unwrap_err();
        assert!(matches!(err, RunnerError::OutOfMemory { free, .. } if free == 16 << 30));
        let msg = err.to_string();
        assert!(msg.contains("about 23.0 GiB") && msg.contains("16.0 GiB is free"), "{msg}");
        check_fits(&e, Some(64 << 30)).unwrap();
        check_fits(&e, None).unwrap();
    }
}
