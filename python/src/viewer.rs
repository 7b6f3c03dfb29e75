//! Frames for Gymnasium's `render_mode="rgb_array"`: one env's scene as an RGB image.
//!
//! In `rgb` mode the frame is the env's first camera (Sawyer-Peg `third_person`, SPP `wrist`,
//! RM-ObjectNav `rgb`, the line's `strip`), already rendered for the observation. In `state`
//! mode a *viewer twin* renders it: an `rgb`-mode instance of the same task, split and options,
//! built at the first `render()` only (an env that never renders pays nothing), into which the
//! env's snapshot is restored before each frame. The twin never steps and shares no stream
//! with the env, so rendering cannot change a number.

use spp_benchmark::harness::HarnessError;
use spp_benchmark::{Image, ObsMode, Observation, Task, TaskMode, TaskRequest};

use crate::env_state::EnvState;

/// The `rgb`-mode twin that renders a `state`-mode env.
pub struct Viewer {
    task: Box<dyn Task>,
    obs: Observation,
}

/// The camera a frame shows: the task's first.
fn first_camera(obs: &Observation, order: &[String]) -> Option<Image> {
    order.iter().find_map(|name| obs.images.get(name)).cloned()
}

/// A frame of env `env` (see the module docs).
pub fn frame(state: &mut EnvState, env: usize) -> Result<Image, HarnessError> {
    let core = state.core.as_ref().ok_or_else(|| {
        HarnessError::Config("call reset() before render(): there is no scene yet".into())
    })?;
    if env >= core.num_envs() {
        return Err(HarnessError::Config(format!(
            "env {env}; accepted: 0..{}",
            core.num_envs().saturating_sub(1)
        )));
    }
    if state.settings.obs_mode == ObsMode::Rgb {
        let order: Vec<String> =
            state.spec.observation_space.cameras.iter().map(|c| c.name.clone()).collect();
        return first_camera(&core.observations()[env], &order)
            .ok_or_else(|| HarnessError::Config("this env's observation has no camera".into()));
    }
    let snapshot = core.snapshot_env(env)?;
    if state.viewer.is_none() {
        let task = state
            .factory
            .make(&TaskRequest {
                split: state.factory.train_split(),
                mode: TaskMode::Train,
                obs_mode: ObsMode::Rgb,
                options: &state.settings.options,
                env,
            })
            .map_err(|e| HarnessError::task(env, e))?;
        state.viewer = Some(Viewer { task, obs: Observation::default() });
    }
    let viewer = state.viewer.as_mut().expect("built above");
    viewer.task.restore(&snapshot).map_err(|e| HarnessError::task(env, e))?;
    viewer.task.observe(&mut viewer.obs).map_err(|e| HarnessError::task(env, e))?;
    let order: Vec<String> =
        viewer.task.spec().observation_space.cameras.iter().map(|c| c.name.clone()).collect();
    first_camera(&viewer.obs, &order)
        .ok_or_else(|| HarnessError::Config("the task's rgb mode has no camera".into()))
}
