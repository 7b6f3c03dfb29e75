//! Checks a PPO checkpoint's `ppo.json` against the network it is loaded into, so a file with
//! empty, mismatched or non-finite arrays (a normaliser of another width, a rollout whose
//! arrays disagree, an action out of range) is refused when it is read, not when an update or
//! an action indexes it later.

use super::super::buffer::TRUNCATED;
use super::super::prompt::PROMPT_TOKENS;
use super::{Pending, State};

/// What the loading agent's network needs.
pub(super) struct Shape<'a> {
    /// Features per entry.
    pub inputs: usize,
    /// Choices per action dimension.
    pub nvec: &'a [usize],
    /// Networks (2 under `two_policy`).
    pub policies: usize,
}

fn finite(name: &str, xs: &[f32]) -> Result<(), String> {
    match xs.iter().position(|x| !x.is_finite()) {
        Some(i) => Err(format!("`{name}[{i}]` is {}; accepted: finite numbers", xs[i])),
        None => Ok(()),
    }
}

fn len(name: &str, got: usize, want: usize) -> Result<(), String> {
    if got == want {
        Ok(())
    } else {
        Err(format!("`{name}` has {got} entries, the rest of the state needs {want}"))
    }
}

/// `tokens` and `policy` are empty when unused, else one row per entry.
fn optional_len(name: &str, got: usize, want: usize) -> Result<(), String> {
    if got == 0 {
        Ok(())
    } else {
        len(name, got, want)
    }
}

fn actions_in_range(name: &str, actions: &[u32], nvec: &[usize]) -> Result<(), String> {
    for (i, &a) in actions.iter().enumerate() {
        let n = nvec[i % nvec.len()];
        if a as usize >= n {
            return Err(format!("`{name}[{i}]` = {a}; accepted: 0..{n} for its dimension"));
        }
    }
    Ok(())
}

fn policies_in_range(name: &str, policy: &[u8], policies: usize) -> Result<(), String> {
    match policy.iter().position(|&p| usize::from(p) >= policies) {
        Some(i) => {
            Err(format!("`{name}[{i}]` = {}; this agent has {policies} policies", policy[i]))
        }
        None => Ok(()),
    }
}

impl Pending {
    fn check(&self, shape: &Shape<'_>) -> Result<(), String> {
        let k = self.logp.len();
        len("pending.values", self.values.len(), k)?;
        len("pending.feats", self.feats.len(), k * shape.inputs)?;
        len("pending.actions", self.actions.len(), k * shape.nvec.len())?;
        optional_len("pending.policy", self.policy.len(), k)?;
        optional_len("pending.tokens", self.tokens.len(), k * PROMPT_TOKENS)?;
        finite("pending.feats", &self.feats)?;
        finite("pending.logp", &self.logp)?;
        finite("pending.values", &self.values)?;
        actions_in_range("pending.actions", &self.actions, shape.nvec)?;
        policies_in_range("pending.policy", &self.policy, shape.policies)
    }
}

impl State {
    /// Whether every array agrees with the others and with `shape`.
    pub(super) fn check(&self, shape: &Shape<'_>) -> Result<(), String> {
        self.config.validate()?;
        self.norm.check(shape.inputs)?;
        let r = &self.rollout;
        let n = r.logp.len();
        if (n == 0) != (r.steps == 0) || (r.steps > 0 && !n.is_multiple_of(r.steps)) {
            return Err(format!("the rollout has {n} entries in {} locksteps", r.steps));
        }
        for (name, got) in [
            ("rollout.values", r.values.len()),
            ("rollout.rewards", r.rewards.len()),
            ("rollout.ends", r.ends.len()),
            ("rollout.trunc_values", r.trunc_values.len()),
        ] {
            len(name, got, n)?;
        }
        len("rollout.feats", r.feats.len(), n * shape.inputs)?;
        len("rollout.actions", r.actions.len(), n * shape.nvec.len())?;
        optional_len("rollout.resets", r.resets.len(), n)?;
        optional_len("rollout.policy", r.policy.len(), n)?;
        optional_len("rollout.tokens", r.tokens.len(), n * PROMPT_TOKENS)?;
        for (name, xs) in [
            ("rollout.feats", &r.feats),
            ("rollout.logp", &r.logp),
            ("rollout.values", &r.values),
            ("rollout.rewards", &r.rewards),
            ("rollout.trunc_values", &r.trunc_values),
            ("rollout.hidden0", &r.hidden0),
            ("hidden", &self.hidden),
        ] {
            finite(name, xs)?;
        }
        if let Some(i) = r.ends.iter().position(|&e| e > TRUNCATED) {
            return Err(format!("`rollout.ends[{i}]` = {}; accepted: 0, 1, 2", r.ends[i]));
        }
        actions_in_range("rollout.actions", &r.actions, shape.nvec)?;
        policies_in_range("rollout.policy", &r.policy, shape.policies)?;
        let w = self.config.recurrent;
        for (name, h) in [("hidden", &self.hidden), ("rollout.hidden0", &r.hidden0)] {
            if (w == 0 && !h.is_empty()) || (w > 0 && h.len() % w != 0) {
                return Err(format!("`{name}` has {} values for a GRU of width {w}", h.len()));
            }
        }
        match &self.pending {
            Some(p) => p.check(shape),
            None => Ok(()),
        }
    }
}
