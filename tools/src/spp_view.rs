//! Speed of one SPP wrist view (`spp-bench bench sim`): the 224x224 frame a training step of
//! SPP renders, drawn alone on one renderer, with readback.

use std::sync::Arc;
use std::time::Instant;

use spp_benchmark::{eval_task_seed, ObsMode, Task, TaskError, TaskFactory};

use spp_tasks::sim::assets::Catalogue;
use spp_tasks::sim::render::{Renderer, Scene, View};
use spp_tasks::spp::{SppConfig, SppFactory, SppTask};

/// Frames per second of SPP's wrist view over the starts of the first 8 evaluation tasks of
/// `split` (each view in turn), `frames` frames timed after one warm-up round.
pub fn wrist_view_frames_per_second(split: &str, frames: u32) -> Result<f64, TaskError> {
    let factory = SppFactory::new().map_err(|e| TaskError::Config(e.to_string()))?;
    let def = factory
        .splits()
        .iter()
        .find(|s| s.name == split)
        .ok_or_else(|| TaskError::Config(format!("no SPP split `{split}`")))?;
    let config: SppConfig = def.config().map_err(|e| TaskError::Config(e.to_string()))?;
    let mut task = SppTask::new(config, 1, Arc::new(Catalogue::builtin()), ObsMode::State, None)?;
    let mut shots: Vec<(Scene, View)> = Vec::new();
    for index in 0..8 {
        task.reset(eval_task_seed(&factory.id(), split, index))?;
        shots.push((task.room_scene(), View { scene: 0, camera: task.wrist_camera() }));
    }
    let mut renderer = Renderer::new().map_err(|e| TaskError::Other(e.to_string()))?;
    let mut draw = |i: usize| -> Result<(), TaskError> {
        let (scene, view) = &shots[i % shots.len()];
        renderer
            .render(std::slice::from_ref(scene), std::slice::from_ref(view), false)
            .map(drop)
            .map_err(|e| TaskError::Other(e.to_string()))
    };
    for i in 0..shots.len() {
        draw(i)?;
    }
    let t = Instant::now();
    for i in 0..frames.max(1) as usize {
        draw(i)?;
    }
    Ok(f64::from(frames.max(1)) / t.elapsed().as_secs_f64())
}
