//! Sawyer-Peg observations: two 84x84 views (rgb mode), the 4-d proprioception (tool centre,
//! finger opening), the 3-d goal, the prompt and (state mode) the stacked low-dim frames of
//! the reference (`frames.rs`).

use std::sync::Arc;

use glam::Vec3;
use spp_benchmark::{ObsMode, Observation, TaskError};

use super::spec::CAMERAS;
use super::world::SawyerPegTask;
use crate::sim::render::{Camera, View};
use crate::sim::robot::to_pose;

/// The third-person camera: front right of the table, looking at the peg's area and the box.
pub const THIRD_PERSON_EYE: [f32; 3] = [0.65, 0.05, 0.55];
/// What the third-person camera looks at.
pub const THIRD_PERSON_TARGET: [f32; 3] = [-0.12, 0.62, 0.02];

impl SawyerPegTask {
    /// The fixed third-person camera.
    pub fn third_person_camera(&self) -> Camera {
        let (_, _, fov) = CAMERAS[0];
        let side = self.camera_px;
        Camera::look_at(
            Vec3::from(THIRD_PERSON_EYE),
            Vec3::from(THIRD_PERSON_TARGET),
            fov,
            side,
            side,
        )
    }

    /// The wrist camera: the hand's camera frame, looking down along the fingers.
    pub fn wrist_camera(&self) -> Camera {
        let (_, _, fov) = CAMERAS[1];
        let side = self.camera_px;
        let frame = to_pose(&self.poses[self.arm.camera]);
        // The URDF frame looks along its +x with +z up: the renderer's convention.
        Camera {
            position: frame.translation,
            rotation: frame.rotation,
            fov_y_deg: fov,
            width: side,
            height: side,
            near: 0.01,
            far: 6.0,
        }
    }

    /// Renders both views into `out` (rgb mode) in one submission; a renderer failure is the
    /// observation's error.
    fn render_views(&mut self, out: &mut Observation) -> Result<(), TaskError> {
        let Some(renderer) = self.renderer else { return Ok(()) };
        let scene = self.bench.scene();
        let views = [
            View { scene: 0, camera: self.third_person_camera() },
            View { scene: 0, camera: self.wrist_camera() },
        ];
        let frames = renderer.render(std::slice::from_ref(&scene), &views, false);
        let frames = crate::sim::render::observed_frames(frames, CAMERAS.len(), "cameras")?;
        for (frame, (name, _, _)) in frames.into_iter().zip(CAMERAS) {
            *out.images.entry(name.into()).or_default() = frame.image;
        }
        Ok(())
    }

    /// Writes the current observation into `out`.
    pub(super) fn write_observation(&mut self, out: &mut Observation) -> Result<(), TaskError> {
        out.proprio.clear();
        out.proprio.extend_from_slice(&self.tcp().to_array());
        out.proprio.push(self.opening() as f32);
        out.goal.clear();
        out.goal.extend_from_slice(&self.goal_position().to_array());
        out.goal_kind = Some(self.state.goal.kind);
        if !Arc::ptr_eq(&out.prompt, &self.prompt) {
            out.prompt = self.prompt.clone();
        }
        match self.spec.obs_mode {
            ObsMode::State => {
                out.images.clear();
                let mut p = out.state.take().unwrap_or_default();
                self.write_state_vector(&mut p);
                out.state = Some(p);
            }
            ObsMode::Rgb => {
                out.state = None;
                self.render_views(out)?;
            }
        }
        Ok(())
    }
}
