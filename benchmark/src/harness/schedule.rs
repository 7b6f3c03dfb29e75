//! When checkpoints fall: the first lockstep at or past each multiple of the interval, and
//! the end of training; and which splits a checkpoint evaluates (every split, but a split with
//! its own, longer interval only at the checkpoints on that interval and the last).

use std::collections::BTreeMap;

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

    /// Where the window of the checkpoint that falls next opens: the multiple of the interval
    /// the previous checkpoint was due at (0 before the first). Read it before [`Self::due`].
    pub fn window_start(&self) -> u64 {
        self.next.saturating_sub(self.eval_every)
    }

    /// Whether training is over at `steps` env steps.
    pub fn finished(&self, steps: u64) -> bool {
        steps >= self.train_steps
    }

    /// [`Self::due`] with the window it closes: the checkpoint that falls at `steps`, if one
    /// does (the schedule moves past it).
    pub fn due_checkpoint(&mut self, steps: u64) -> Option<DueCheckpoint> {
        let since = self.window_start();
        self.due(steps).map(|last| DueCheckpoint { since, last })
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

/// A checkpoint that fell due: where its window opened and whether it is the run's last.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct DueCheckpoint {
    /// [`CheckpointSchedule::window_start`] before the checkpoint fell.
    pub since: u64,
    /// It is the final checkpoint.
    pub last: bool,
}

/// Whether a checkpoint at `steps` env steps (`last`: the final one) evaluates a split whose
/// own interval is `every` (`None`: the run's interval, every checkpoint). `since` is where
/// the checkpoint's window opens: the multiple of `eval_every` the previous checkpoint was due
/// at ([`CheckpointSchedule::window_start`]). The split is due when a multiple of `every`
/// lies in `(since, steps]`: its interval was crossed since the previous checkpoint (one
/// lockstep may cross several multiples of `eval_every`; none is missed).
pub fn split_is_due(every: Option<u64>, since: u64, steps: u64, last: bool) -> bool {
    let Some(every) = every else { return true };
    let every = every.max(1);
    last || steps / every * every > since
}

/// Refuses a checkpoint interval of 0 env steps (the one definition of this rule: the CLI, the
/// runner, the Python `Run` and the trainer all call it).
pub fn check_eval_every(eval_every: u64) -> Result<(), String> {
    if eval_every == 0 {
        Err("eval_every = 0; accepted: at least 1 env step".into())
    } else {
        Ok(())
    }
}

/// Checks per-split intervals against a run's splits and interval: each names an evaluated
/// split and is a positive multiple of `eval_every` (the message names the bad entry and what
/// is accepted).
pub fn check_split_eval_every(
    split_eval_every: &BTreeMap<String, u64>,
    eval_splits: &[String],
    eval_every: u64,
) -> Result<(), String> {
    for (split, &every) in split_eval_every {
        if !eval_splits.contains(split) {
            return Err(format!(
                "split_eval_every names split `{split}`, which the run does not evaluate; \
                 accepted: {}",
                eval_splits.join(", ")
            ));
        }
        if every == 0 || eval_every == 0 || !every.is_multiple_of(eval_every) {
            return Err(format!(
                "split_eval_every {split}={every}; accepted: a positive multiple of the \
                 checkpoint interval eval_every = {eval_every}"
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_split_with_its_own_interval_is_evaluated_on_it_and_at_the_end() {
        // checkpoints every 125k (lockstep of 8 envs, so they fall a little past), the split
        // every 500k, training 1.1M steps
        let mut s = CheckpointSchedule::new(1_100_000, 125_000);
        let mut due = Vec::new();
        for t in (1..=137_500u64).map(|l| l * 8) {
            let since = s.window_start();
            if let Some(last) = s.due(t) {
                due.push((t, split_is_due(Some(500_000), since, t, last)));
            }
        }
        let sparse: Vec<u64> = due.iter().filter(|d| d.1).map(|d| d.0).collect();
        assert_eq!(sparse, vec![500_000, 1_000_000, 1_100_000]);
        assert_eq!(due.len(), 9);
        assert!(due.iter().all(|&(t, _)| split_is_due(None, 0, t, false)));
        assert!(split_is_due(Some(500_000), 375_000, 500_007, false), "past the multiple");
        assert!(!split_is_due(Some(500_000), 500_000, 625_000, false));
        // a lockstep (8) longer than the interval (3) crosses several multiples: the split's
        // interval (6) is due at the checkpoint whose window holds a multiple of 6
        let mut s = CheckpointSchedule::new(40, 3);
        let mut at = Vec::new();
        for t in (1..=5u64).map(|l| l * 8) {
            let since = s.window_start();
            if let Some(last) = s.due(t) {
                at.push((t, split_is_due(Some(6), since, t, last)));
            }
        }
        assert_eq!(at, vec![(8, true), (16, true), (24, true), (32, true), (40, true)]);
    }

    #[test]
    fn per_split_intervals_must_name_an_evaluated_split_and_divide_by_the_interval() {
        let splits = vec!["train".to_string(), "vis-ood".to_string()];
        let ok = BTreeMap::from([("vis-ood".to_string(), 500_000)]);
        assert_eq!(check_split_eval_every(&ok, &splits, 125_000), Ok(()));
        let unknown = BTreeMap::from([("obj-ood".to_string(), 500_000)]);
        let e = check_split_eval_every(&unknown, &splits, 125_000).unwrap_err();
        assert!(e.contains("`obj-ood`") && e.contains("train, vis-ood"), "{e}");
        let odd = BTreeMap::from([("vis-ood".to_string(), 300_000)]);
        let e = check_split_eval_every(&odd, &splits, 125_000).unwrap_err();
        assert!(e.contains("vis-ood=300000") && e.contains("eval_every = 125000"), "{e}");
        let zero = BTreeMap::from([("vis-ood".to_string(), 0)]);
        assert!(check_split_eval_every(&zero, &splits, 125_000).is_err());
    }

    #[test]
    fn checkpoints_fall_at_the_first_lockstep_past_each_multiple_and_at_the_end() {
        let mut s = CheckpointSchedule::new(100, 30);
        let due: Vec<(u64, bool)> =
            (1..=13).map(|l| l * 8).filter_map(|t| s.due(t).map(|last| (t, last))).collect();
        assert_eq!(due, vec![(32, false), (64, false), (96, false), (104, true)]);
        assert_eq!(s.done, 4);
    }
}
