//! RM-ObjectNav observations: the 224x224 egocentric view (rgb mode), the camera tilt, the
//! goal category as a one-hot vector (its index is the hot position) and as a prompt, and
//! (state mode) the privileged pose and goal vector.

use std::sync::Arc;

use spp_benchmark::{ObsMode, Observation, TaskError};

use super::category::CATEGORY_COUNT;
use super::frames::FrameKey;
use super::spec::CAMERA;
use super::world::ObjectNavTask;
use crate::sim::render::View;

/// Largest geodesic distance written into observations (unreachable reads as this).
pub const DISTANCE_CAP: f32 = 30.0;

impl ObjectNavTask {
    /// The state-mode privileged vector (see [`super::spec::PRIVILEGED_OBS_LEN`]).
    pub fn privileged_observation(&self) -> Vec<f32> {
        let p = self.pose();
        let rel = self.nearest_goal_in_robot_frame();
        let d = self.distance_to_goal();
        vec![
            p.x,
            p.y,
            p.yaw().cos(),
            p.yaw().sin(),
            p.tilt_rad(),
            if d.is_finite() { d.min(DISTANCE_CAP) } else { DISTANCE_CAP },
            rel.x.clamp(-15.0, 15.0),
            rel.y.clamp(-15.0, 15.0),
            rel.z.clamp(-3.0, 3.0),
        ]
    }

    /// Renders the camera into `out` (rgb mode), from the frame cache when the pose was seen;
    /// a renderer failure is the observation's error.
    fn render_view(&mut self, out: &mut Observation) -> Result<(), TaskError> {
        let Some(renderer) = self.renderer else { return Ok(()) };
        let (name, _, _) = CAMERA;
        let key = FrameKey::of(self.state.house, &self.pose());
        if let Some(image) = self.frames.get(&key) {
            let slot = out.images.entry(name.into()).or_default();
            slot.clone_from(image);
            return Ok(());
        }
        let camera = self.camera();
        let frames = renderer.render(
            std::slice::from_ref(&self.house().scene),
            &[View { scene: 0, camera }],
            false,
        );
        let image = crate::sim::render::observed_frame(frames, "camera")?.image;
        self.frames.insert(key, image.clone());
        *out.images.entry(name.into()).or_default() = image;
        Ok(())
    }

    /// Writes the current observation into `out`.
    pub(super) fn write_observation(&mut self, out: &mut Observation) -> Result<(), TaskError> {
        out.proprio.clear();
        out.proprio.push(self.pose().tilt_rad());
        out.goal.clear();
        out.goal.resize(CATEGORY_COUNT, 0.0);
        out.goal[self.category().index()] = 1.0;
        out.goal_kind = Some(self.state.goal.kind);
        if !Arc::ptr_eq(&out.prompt, &self.prompt) {
            out.prompt = self.prompt.clone();
        }
        match self.spec.obs_mode {
            ObsMode::State => {
                out.images.clear();
                out.state = Some(self.privileged_observation());
            }
            ObsMode::Rgb => {
                out.state = None;
                self.render_view(out)?;
            }
        }
        Ok(())
    }
}
