//! A robot in the physics world: one kinematic body per link with collision geometry, moved
//! to the forward-kinematics poses every control step (a task may turn links into dynamic
//! bodies on force-limited drives, which these moves then leave alone).

use glam::{Quat, Vec3};
use nalgebra::Isometry3;
use rapier3d::math::Pose;

use super::model::RobotModel;
use crate::sim::physics::{BodyId, BodyKind, BodySpec, Physics};

/// Converts a nalgebra pose (kinematics) into a rapier pose (physics).
pub fn to_pose(iso: &Isometry3<f64>) -> Pose {
    let t = iso.translation.vector;
    let q = iso.rotation.quaternion();
    Pose::from_parts(
        Vec3::new(t.x as f32, t.y as f32, t.z as f32),
        Quat::from_xyzw(q.i as f32, q.j as f32, q.k as f32, q.w as f32).normalize(),
    )
}

/// The physics bodies of one robot's links.
pub struct RobotBody {
    /// The body of each link with collision geometry (`None` for frames such as cameras).
    pub links: Vec<Option<BodyId>>,
    /// The root's pose in the world.
    pub base: Isometry3<f64>,
}

impl RobotBody {
    /// Adds the robot's links to `physics` at configuration `q`; link `i` gets tag `tag0 + i`.
    pub fn spawn(
        physics: &mut Physics,
        model: &RobotModel,
        base: Isometry3<f64>,
        q: &[f64],
        tag0: u32,
    ) -> Self {
        let poses = model.link_poses(&base, q);
        let links = model
            .links
            .iter()
            .zip(&poses)
            .enumerate()
            .map(|(i, (link, pose))| {
                if link.collisions.is_empty() {
                    return None;
                }
                let mut spec = BodySpec::new(
                    BodyKind::Kinematic,
                    link.collisions[0].0,
                    to_pose(pose),
                    tag0 + i as u32,
                );
                spec.shapes = link.collisions.iter().map(|(s, p)| (*s, to_pose(p))).collect();
                spec.friction = 0.5;
                Some(physics.add(&spec))
            })
            .collect();
        Self { links, base }
    }

    /// Sets every kinematic link's target to its pose at `q` (reached at the end of the next
    /// step); links a task made dynamic follow their drives instead.
    pub fn drive(&self, physics: &mut Physics, model: &RobotModel, q: &[f64]) {
        for (body, pose) in self.links.iter().zip(model.link_poses(&self.base, q)) {
            if let Some(b) = body.filter(|&b| physics.is_kinematic(b)) {
                physics.set_kinematic_target(b, to_pose(&pose));
            }
        }
    }

    /// Teleports every kinematic link to its pose at `q` (resets, undone moves); dynamic links
    /// are left to their drives.
    pub fn place(&self, physics: &mut Physics, model: &RobotModel, q: &[f64]) {
        for (body, pose) in self.links.iter().zip(model.link_poses(&self.base, q)) {
            if let Some(b) = body.filter(|&b| physics.is_kinematic(b)) {
                physics.set_pose(b, to_pose(&pose));
            }
        }
    }
}
