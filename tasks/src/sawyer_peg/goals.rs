//! Sawyer-Peg goals: the insertion goal (the peg head at the hole target), random peg-head
//! goals in the goal box (not inside or behind the box), the backward goal (the canonical
//! spawn point), their prompts, and the success test.

use glam::Vec3;
use rand::Rng;
use spp_benchmark::{Goal, GoalKind, StreamRng, TaskError};

use super::layout::{BACKWARD_HEAD, BOX_HALF, GOAL_BOX_MARGIN, GOAL_MAX, GOAL_MIN};
use super::recipe::BoxLayout;
use super::world::SawyerPegTask;

/// Success: the peg head within this distance of the goal (the paper and Meta-World's EARL
/// variant: 0.05).
pub const SUCCESS_TOLERANCE: f32 = 0.05;
/// Random goal draws before the last candidate is taken as it is (never reached in practice:
/// the box covers a small part of the goal box).
const GOAL_TRIES: usize = 1000;

/// Whether `p` lies inside the box or behind it (seen from the hole side), with the margin.
pub fn inside_or_behind_box(layout: &BoxLayout, p: Vec3) -> bool {
    let m = GOAL_BOX_MARGIN;
    p.x <= layout.face_x() + m && (p.y - layout.at[1]).abs() <= BOX_HALF[1] + m
}

impl SawyerPegTask {
    /// The task goal: the peg head at the hole target.
    pub(super) fn task_goal(&self) -> Goal {
        Goal {
            kind: GoalKind::Task,
            target: self.recipe.layout.hole_target().to_vec(),
            label: "Insert the peg into the hole of the box.".into(),
        }
    }

    fn point_goal(kind: GoalKind, p: Vec3) -> Goal {
        let label = match kind {
            GoalKind::Backward => "Put the peg back at its start.".to_string(),
            _ => format!("Move the peg head to ({:.2}, {:.2}, {:.2}).", p.x, p.y, p.z),
        };
        Goal { kind, target: p.to_array().to_vec(), label }
    }

    /// Draws a goal of `kind`; random goals are uniform in the goal box, rejecting points
    /// inside or behind the box (the regime supplies the 30 % task goals).
    pub(super) fn draw_goal(&self, kind: GoalKind, rng: &mut StreamRng) -> Goal {
        match kind {
            GoalKind::Task => self.task_goal(),
            GoalKind::Backward => Self::point_goal(kind, Vec3::from(BACKWARD_HEAD)),
            GoalKind::Random => {
                let mut p = Vec3::from(GOAL_MAX);
                for _ in 0..GOAL_TRIES {
                    p = Vec3::new(
                        rng.random_range(GOAL_MIN[0]..=GOAL_MAX[0]),
                        rng.random_range(GOAL_MIN[1]..=GOAL_MAX[1]),
                        rng.random_range(GOAL_MIN[2]..=GOAL_MAX[2]),
                    );
                    if !inside_or_behind_box(&self.recipe.layout, p) {
                        break;
                    }
                }
                Self::point_goal(kind, p)
            }
        }
    }

    /// Checks and installs `goal`.
    pub(super) fn set_goal_checked(&mut self, goal: &Goal) -> Result<(), TaskError> {
        check_goal(goal)?;
        self.install_goal(goal.clone());
        Ok(())
    }

    /// Installs `goal` without checks and restarts the reward's distance terms.
    pub(super) fn install_goal(&mut self, goal: Goal) {
        self.prompt = goal.label.as_str().into();
        self.state.goal = goal;
        self.state.prev_tcp_peg = self.tcp().distance(self.peg_centre());
        self.state.prev_peg_goal = self.peg_head().distance(self.goal_position());
    }

    /// Where the goal is: the hole target for the task goal, else the point.
    pub fn goal_position(&self) -> Vec3 {
        match self.state.goal.kind {
            GoalKind::Task => Vec3::from(self.recipe.layout.hole_target()),
            _ => Vec3::from_slice(&self.state.goal.target),
        }
    }

    /// Whether the peg head is within [`SUCCESS_TOLERANCE`] of the hole target.
    pub fn peg_inserted(&self) -> bool {
        let target = Vec3::from(self.recipe.layout.hole_target());
        self.peg_head().distance(target) <= SUCCESS_TOLERANCE
    }

    /// Whether the current goal holds.
    pub(super) fn goal_reached(&self) -> bool {
        self.peg_head().distance(self.goal_position()) <= SUCCESS_TOLERANCE
    }
}

/// Whether `goal` is one this task can take; also checked on a restored snapshot's goal.
pub(super) fn check_goal(goal: &Goal) -> Result<(), TaskError> {
    goal.check_point_target("peg-head position")
}
