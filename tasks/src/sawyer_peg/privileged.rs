//! The privileged state Sawyer-Peg hands to scripted agents (in either observation mode), as
//! a typed record and its flat vector.

use glam::Vec3;
use spp_benchmark::{AgentError, GoalKind};

use super::world::SawyerPegTask;

/// Length of the flat vector.
pub const PRIVILEGED_LEN: usize = 18;

/// What the oracle reads.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Privileged {
    /// Tool centre.
    pub tcp: Vec3,
    /// Finger opening.
    pub opening: f32,
    /// Whether the peg is held.
    pub held: bool,
    /// Peg centre.
    pub peg: Vec3,
    /// Peg head.
    pub head: Vec3,
    /// The goal position (hole target or point).
    pub goal: Vec3,
    /// Whether the goal is the insertion (else a point).
    pub insertion: bool,
    /// The x of the box's hole face.
    pub face_x: f32,
    /// The box's centre on the table (x, y).
    pub box_at: glam::Vec2,
}

impl Privileged {
    /// The record of `task`'s current state.
    pub fn of(task: &SawyerPegTask) -> Self {
        Self {
            tcp: task.tcp(),
            opening: task.opening() as f32,
            held: task.holding(),
            peg: task.peg_centre(),
            head: task.peg_head(),
            goal: task.goal_position(),
            insertion: task.goal_kind() == GoalKind::Task,
            face_x: task.recipe().layout.face_x(),
            box_at: task.recipe().layout.at.into(),
        }
    }

    /// The flat vector.
    pub fn to_vec(&self) -> Vec<f32> {
        let mut v = Vec::with_capacity(PRIVILEGED_LEN);
        v.extend_from_slice(&self.tcp.to_array());
        v.push(self.opening);
        v.push(f32::from(u8::from(self.held)));
        v.extend_from_slice(&self.peg.to_array());
        v.extend_from_slice(&self.head.to_array());
        v.extend_from_slice(&self.goal.to_array());
        v.push(f32::from(u8::from(self.insertion)));
        v.push(self.face_x);
        v.extend_from_slice(&self.box_at.to_array());
        v
    }

    /// Reads a flat vector of [`PRIVILEGED_LEN`] values.
    pub fn from_slice(v: &[f32]) -> Option<Self> {
        if v.len() != PRIVILEGED_LEN {
            return None;
        }
        let p = |i: usize| Vec3::new(v[i], v[i + 1], v[i + 2]);
        Some(Self {
            tcp: p(0),
            opening: v[3],
            held: v[4] > 0.5,
            peg: p(5),
            head: p(8),
            goal: p(11),
            insertion: v[14] > 0.5,
            face_x: v[15],
            box_at: glam::Vec2::new(v[16], v[17]),
        })
    }
}

/// Every env's record from an agent's privileged input (`privileged`, one vector per env of
/// `envs` observed), or the error naming `agent` and what it lacks.
pub fn records(
    privileged: &[Vec<f32>],
    envs: usize,
    agent: &str,
) -> Result<Vec<Privileged>, AgentError> {
    if privileged.len() != envs {
        return Err(AgentError::Incompatible(format!(
            "the Sawyer-Peg {agent} needs privileged state (declare uses_privileged_state)"
        )));
    }
    privileged
        .iter()
        .map(|v| {
            Privileged::from_slice(v).ok_or_else(|| {
                AgentError::Incompatible(format!(
                    "the Sawyer-Peg {agent} needs {PRIVILEGED_LEN} privileged values, got {}",
                    v.len()
                ))
            })
        })
        .collect()
}
