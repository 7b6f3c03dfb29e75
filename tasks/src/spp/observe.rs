//! SPP observations: the wrist image (rgb mode), the goal vector, proprioception (the arm, no
//! base position), the prompt and (state mode) the egocentric state vector: what the wrist
//! camera shows, as relative vectors in the robot's frame (no absolute pose of anything).

use std::sync::Arc;

use glam::Vec3;
use spp_benchmark::{ObsMode, Observation, TaskError};

use super::layout::STATE_LEN;
use super::spec::WRIST_CAMERA;
use super::world::SppTask;
use crate::sim::render::{Camera, View};
use crate::sim::robot::to_pose;

/// Horizontal polar coordinates (r, theta) and height of `p` in the robot's base frame
/// (origin at the base's floor point, x along the driving direction).
pub fn polar(base_x: f32, p: Vec3) -> [f32; 3] {
    let (dx, dy) = (p.x - base_x, p.y);
    [dx.hypot(dy), dy.atan2(dx), p.z]
}

impl SppTask {
    /// The goal vector: the 4-d polar (hand, goal) vector of the paper, each point extended by
    /// its height so that a point goal's height is observable: (r_hand, theta_hand, z_hand,
    /// r_goal, theta_goal, z_goal).
    pub fn goal_vector(&self) -> [f32; 6] {
        let bx = self.state.q[0] as f32;
        let [a, b, c] = polar(bx, self.hand());
        let [d, e, f] = polar(bx, self.goal_position());
        [a, b, c, d, e, f]
    }

    /// The state-mode vector: hand to object and object to goal (the container's rim centre
    /// for the task goal, the point otherwise), metres in the robot's base frame. The base
    /// never turns, so its axes are the world's; only differences of positions enter, so a
    /// container or object moved elsewhere on the table (Pos-OoD) shows no value training
    /// could not show.
    pub fn state_vector(&self) -> [f32; STATE_LEN] {
        let (hand, object, goal) = (self.hand(), self.object(), self.goal_position());
        let (a, b) = (object - hand, goal - object);
        [a.x, a.y, a.z, b.x, b.y, b.z]
    }

    /// The prompt: the goal's (`Put {obj} into {container}.`, `Put {obj} into (r, theta).`),
    /// or `Pick {obj}.` while the object is not in the hand and the goal needs it moved.
    fn current_prompt(&self) -> Arc<str> {
        if self.holding() {
            self.prompt.clone()
        } else {
            self.pick_prompt.clone()
        }
    }

    /// The wrist camera of the current configuration.
    pub fn wrist_camera(&self) -> Camera {
        let (_, _, fov) = WRIST_CAMERA;
        let side = self.camera_px;
        let pose = to_pose(&self.links[self.kin.camera]);
        Camera {
            position: pose.translation,
            rotation: pose.rotation,
            fov_y_deg: fov,
            width: side,
            height: side,
            near: 0.01,
            far: 12.0,
        }
    }

    /// Renders the wrist image into `out` (rgb mode); a renderer failure (a device lost
    /// mid-run) is the observation's error, so no number is computed on a missing frame.
    fn render_wrist(&mut self, out: &mut Observation) -> Result<(), TaskError> {
        let Some(renderer) = self.renderer else { return Ok(()) };
        let scene = self.room.scene(&self.recipe.looks);
        let view = View { scene: 0, camera: self.wrist_camera() };
        let frame = renderer.render(std::slice::from_ref(&scene), &[view], false);
        let frame = crate::sim::render::observed_frame(frame, "wrist camera")?;
        *out.images.entry(WRIST_CAMERA.0.into()).or_default() = frame.image;
        Ok(())
    }

    /// Writes the current observation into `out`.
    pub(super) fn write_observation(&mut self, out: &mut Observation) -> Result<(), TaskError> {
        let q = self.state.q;
        out.proprio.clear();
        // Lift, arm extension and wrist yaw: the arm's position; the base's x is a world
        // position (the paper's agent has no GPS), so it is not observed.
        out.proprio.extend(q[1..].iter().map(|v| *v as f32));
        out.proprio.push(if self.holding() { 1.0 } else { 0.0 });
        out.goal.clear();
        out.goal.extend_from_slice(&self.goal_vector());
        out.goal_kind = Some(self.state.goal.kind);
        let prompt = self.current_prompt();
        if !Arc::ptr_eq(&out.prompt, &prompt) {
            out.prompt = prompt;
        }
        match self.spec.obs_mode {
            ObsMode::State => {
                out.images.clear();
                let p = out.state.get_or_insert_with(Vec::new);
                p.clear();
                p.extend_from_slice(&self.state_vector());
            }
            ObsMode::Rgb => {
                out.state = None;
                self.render_wrist(out)?;
            }
        }
        Ok(())
    }
}
