//! The privileged state SPP hands to scripted agents (in either observation mode), as a
//! typed record and its flat vector.

use glam::Vec3;
use spp_benchmark::GoalKind;

use super::world::SppTask;

/// Length of the flat vector.
pub const PRIVILEGED_LEN: usize = 21;

/// What the oracle reads.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Privileged {
    /// Base x, lift, arm extension, wrist yaw.
    pub q: [f64; 4],
    /// Whether the object is in the hand.
    pub held: bool,
    /// Object centre.
    pub object: Vec3,
    /// Object bounding half extents (as placed; objects are nearly round in plan).
    pub object_half: Vec3,
    /// Container centre.
    pub container: Vec3,
    /// Container bounding half extents.
    pub container_half: Vec3,
    /// Whether the goal is the container (else a point).
    pub goal_is_container: bool,
    /// The goal position (container rim centre, or the point).
    pub goal: Vec3,
}

impl Privileged {
    /// The record of `task`'s current state.
    pub fn of(task: &SppTask) -> Self {
        let goal_is_container = task.goal_kind() == GoalKind::Task;
        Self {
            q: task.configuration(),
            held: task.holding(),
            object: task.object(),
            object_half: Vec3::from(task.room.object_prop.half_extents()),
            container: task.container_pose().translation,
            container_half: Vec3::from(task.room.container_prop.half_extents()),
            goal_is_container,
            goal: task.goal_position(),
        }
    }

    /// The flat vector.
    pub fn to_vec(&self) -> Vec<f32> {
        let mut v: Vec<f32> = self.q.iter().map(|x| *x as f32).collect();
        v.push(f32::from(u8::from(self.held)));
        for p in [self.object, self.object_half, self.container, self.container_half] {
            v.extend_from_slice(&p.to_array());
        }
        v.push(f32::from(u8::from(self.goal_is_container)));
        v.extend_from_slice(&self.goal.to_array());
        v
    }

    /// Parses a vector written by [`Privileged::to_vec`].
    pub fn parse(v: &[f32]) -> Option<Self> {
        if v.len() != PRIVILEGED_LEN {
            return None;
        }
        let p = |i: usize| Vec3::new(v[i], v[i + 1], v[i + 2]);
        Some(Self {
            q: [v[0], v[1], v[2], v[3]].map(f64::from),
            held: v[4] > 0.5,
            object: p(5),
            object_half: p(8),
            container: p(11),
            container_half: p(14),
            goal_is_container: v[17] > 0.5,
            goal: p(18),
        })
    }
}
