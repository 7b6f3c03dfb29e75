//! When checkpoints fall: the first lockstep at or past each multiple of the interval, and
//! the end of training.

use serde::{Deserialize, Serialize};

/// The checkpoint schedule of a training run (saved in checkpoints, so a resume continues it).
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct CheckpointSchedule {
    /// Training env steps of the run.
    pub train_steps: u64,
    /// Interval in env steps.
    pub eval_every: u64,
    /// Env steps at or past which the next checkpoint falls.
    pub next: u64,
    /// Checkpoints taken so far.
    pub done: u64,
}

impl CheckpointSchedule {
    /// A schedule with no checkpoint taken yet (`eval_every` 0 is treated as 1).
    pub fn new(train_steps: u64, eval_every: u64) -> Self {
        let eval_every = eval_every.max(1);
        Self { train_steps, eval_every, next: eval_every, done: 0 }
    }

    /// Whether training is over at `steps` env steps.
    pub fn finished(&self, steps: u64) -> bool {
        steps >= self.train_steps
    }

    /// Called after each lockstep with the env steps so far: `Some(last)` when a checkpoint
    /// falls now (`last`: it is the final one), and the schedule moves past it.
    pub fn due(&mut self, steps: u64) -> Option<bool> {
        if steps < self.next && steps < self.train_steps {
            return None;
        }
        self.done += 1;
        while self.next <= steps {
            self.next = self.next.saturating_add(self.eval_every);
        }
        Some(steps >= self.train_steps)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn checkpoints_fall_at_the_first_lockstep_past_each_multiple_and_at_the_end() {
        let mut s = CheckpointSchedule::new(100, 30);
        let due: Vec<(u64, bool)> =
            (1..=13).map(|l| l * 8).filter_map(|t| s.due(t).map(|last| (t, last))).collect();
        assert_eq!(due, vec![(32, false), (64, false), (96, false), (104, true)]);
        assert_eq!(s.done, 4);
    }
}
