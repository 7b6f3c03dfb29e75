//! The random-goal rule shared by `periodic-N`, `agent` and (later) `ours-*`.

use rand::Rng;
use spp_benchmark::{GoalContext, GoalKind, StreamRng};

/// Probability that a new goal is the task goal under random goals (DESIGN "ours").
pub const TASK_GOAL_PROBABILITY: f64 = 0.3;

/// Each new goal is the task goal with probability 0.3, else a random goal; never the task goal
/// while it already holds (SPP: the object sits in the container).
///
/// One draw is taken from `rng` every time, so the stream advances the same way whatever the
/// state of the world.
pub fn random_goal_kind(context: &GoalContext, rng: &mut StreamRng) -> GoalKind {
    let draw: f64 = rng.random();
    if draw < TASK_GOAL_PROBABILITY && !context.task_goal_satisfied {
        GoalKind::Task
    } else {
        GoalKind::Random
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use spp_benchmark::stream;

    fn ctx(satisfied: bool) -> GoalContext {
        GoalContext {
            previous_kind: GoalKind::Task,
            task_goal_satisfied: satisfied,
            phases_since_reset: 1,
        }
    }

    #[test]
    fn about_thirty_percent_task_goals() {
        let mut rng = stream(1, "regime", 0);
        let n = 20_000;
        let task =
            (0..n).filter(|_| random_goal_kind(&ctx(false), &mut rng) == GoalKind::Task).count();
        let p = task as f64 / n as f64;
        assert!((p - 0.3).abs() < 0.015, "{p}");
    }

    #[test]
    fn never_the_task_goal_while_it_holds() {
        let mut rng = stream(1, "regime", 0);
        assert!((0..1000).all(|_| random_goal_kind(&ctx(true), &mut rng) == GoalKind::Random));
    }
}
