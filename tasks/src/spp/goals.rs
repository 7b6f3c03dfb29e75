//! SPP goals: the task goal (object into the container), random point goals in the
//! random-target box, the backward goal (the canonical start position), their prompts, and
//! the success tests of DESIGN "Success".

use glam::Vec3;
use rand::Rng;
use spp_benchmark::{Goal, GoalKind, StreamRng, TaskError};

use super::layout::{
    CANONICAL_START, MIN_SEPARATION, PLACEMENT_TRIES, RANDOM_TARGET_BOX, TABLE_TOP,
};
use super::motion::REST_SPEED;
use super::world::SppTask;

/// A point goal is reached when the object's centre is within this distance of the point.
pub const POINT_TOLERANCE: f32 = 0.05;
/// An object goal needs the object within this horizontal distance (x and y, each) of the
/// container's centre.
pub const CONTAINER_TOLERANCE: f32 = 0.1;
/// The container's trigger box reaches this far above its rim.
pub const TRIGGER_ABOVE_RIM: f32 = 0.1;

impl SppTask {
    /// The task goal of the current reset: the object into the container. Its target is the
    /// container's centre when the goal was made (the container can be pushed: success and
    /// observations follow the container, not this number).
    pub(super) fn task_goal(&self) -> Goal {
        let c = self.container_pose().translation;
        let (obj, container) = self.props();
        Goal {
            kind: GoalKind::Task,
            target: c.to_array().to_vec(),
            label: format!("Put {obj} into {container}."),
        }
    }

    /// A point goal at `p` of `kind`, its prompt giving (r, theta) from the gripper.
    fn point_goal(&self, kind: GoalKind, p: Vec3) -> Goal {
        let d = p - self.hand();
        let (r, theta) = (d.x.hypot(d.y), d.y.atan2(d.x));
        Goal {
            kind,
            target: p.to_array().to_vec(),
            label: format!("Put {} into ({r:.2}, {theta:.2}).", self.props().0),
        }
    }

    /// The backward goal's point: the object resting at the canonical start position.
    pub fn canonical_start(&self) -> Vec3 {
        let h = self.room.object_prop.half_extents()[2];
        Vec3::new(CANONICAL_START[0], CANONICAL_START[1], TABLE_TOP + h)
    }

    /// Draws a goal of `kind`. Random goals are point goals (the regime supplies the 30 %
    /// task goals): uniform in the random-target box, at least 0.3 m from the object and not
    /// inside the container's trigger box; after 1000 rejected draws, the farthest candidate.
    pub(super) fn draw_goal(&self, kind: GoalKind, rng: &mut StreamRng) -> Goal {
        match kind {
            GoalKind::Task => self.task_goal(),
            GoalKind::Backward => self.point_goal(kind, self.canonical_start()),
            GoalKind::Random => {
                let obj = self.object();
                let (lo, hi) = (RANDOM_TARGET_BOX.min, RANDOM_TARGET_BOX.max);
                let mut best = (f32::NEG_INFINITY, Vec3::from(lo));
                for _ in 0..PLACEMENT_TRIES {
                    let p = Vec3::new(
                        rng.random_range(lo[0]..=hi[0]),
                        rng.random_range(lo[1]..=hi[1]),
                        rng.random_range(lo[2]..=hi[2]),
                    );
                    let d = p.distance(obj);
                    if d >= MIN_SEPARATION && !self.in_container_volume(p) {
                        return self.point_goal(kind, p);
                    }
                    if d > best.0 {
                        best = (d, p);
                    }
                }
                self.point_goal(kind, best.1)
            }
        }
    }

    /// Checks and installs `goal`, restarting the phase's shaping and pickup bonus.
    pub(super) fn set_goal_checked(&mut self, goal: &Goal) -> Result<(), TaskError> {
        check_goal(goal)?;
        self.install_goal(goal.clone());
        Ok(())
    }

    /// Installs `goal` without checks.
    pub(super) fn install_goal(&mut self, goal: Goal) {
        self.prompt = goal.label.as_str().into();
        self.state.goal = goal;
        self.state.picked = false;
        self.state.prev_hand_object = self.hand().distance(self.object());
        self.state.prev_object_goal = self.object().distance(self.goal_position());
    }

    /// Where the goal is now: the container's centre at its rim for the task goal, else the
    /// point.
    pub fn goal_position(&self) -> Vec3 {
        match self.state.goal.kind {
            GoalKind::Task => {
                let c = self.container_pose().translation;
                c + Vec3::Z * self.room.container_prop.half_extents()[2]
            }
            _ => Vec3::from_slice(&self.state.goal.target),
        }
    }

    /// Whether `p` lies in the container's trigger box: its footprint, from its bottom to
    /// 0.1 m above its rim.
    pub fn in_container_volume(&self, p: Vec3) -> bool {
        let pose = self.container_pose();
        let local = pose.inverse() * p;
        let h = self.room.container_prop.half_extents();
        local.x.abs() <= h[0]
            && local.y.abs() <= h[1]
            && (-h[2]..=h[2] + TRIGGER_ABOVE_RIM).contains(&local.z)
    }

    /// The object is released, at rest, inside the container's trigger box and within 0.1 m
    /// (x and y) of its centre.
    pub fn object_in_container(&self) -> bool {
        let obj = self.object();
        let c = self.container_pose().translation;
        let (v, w) = self.room.physics.velocity(self.room.object);
        !self.holding()
            && (obj.x - c.x).abs() <= CONTAINER_TOLERANCE
            && (obj.y - c.y).abs() <= CONTAINER_TOLERANCE
            && self.in_container_volume(obj)
            && v.length() < REST_SPEED
            && w.length() < REST_SPEED * 10.0
    }

    /// Whether the current goal holds.
    pub(super) fn goal_reached(&self) -> bool {
        match self.state.goal.kind {
            GoalKind::Task => self.object_in_container(),
            _ => self.object().distance(self.goal_position()) <= POINT_TOLERANCE,
        }
    }
}

/// Whether `goal` is one this task can take; also checked on a restored snapshot's goal.
pub(super) fn check_goal(goal: &Goal) -> Result<(), TaskError> {
    goal.check_point_target("point")
}
