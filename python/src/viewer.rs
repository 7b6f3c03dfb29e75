//! Frames for Gymnasium's `render_mode="rgb_array"`: one env's scene as an RGB image.
//!
//! In `rgb` mode the frame is the env's first camera (Sawyer-Peg `third_person`, SPP `wrist`,
//! RM-ObjectNav `rgb`, the line's `strip`), already rendered for the observation. In `state`
//! mode a *viewer twin* renders it: an `rgb`-mode instance of the same task, split and options,
//! built at the first `render()` only (an env that never renders pays nothing), into which the
//! env's snapshot is restored before each frame. The twin never steps and shares no stream
//! with the env, so rendering cannot change a number.

use spp_benchmark::harness::{HarnessError, Lockstep};
use spp_benchmark::{
    Image, ObsMode, Observation, Task, TaskFactory, TaskMode, TaskOptions, TaskRequest, TaskSpec,
};

/// The `rgb`-mode twin that renders a `state`-mode env.
pub struct Viewer {
    task: Box<dyn Task>,
    obs: Observation,
}

/// The camera a frame shows: the task's first.
fn first_camera(obs: &Observation, order: &[String]) -> Option<Image> {
    order.iter().find_map(|name| obs.images.get(name)).cloned()
}

/// What a frame is rendered from: the env's envs and how they were built.
pub struct FrameSource<'a> {
    /// The envs (`None` before the first reset).
    pub core: Option<&'a Lockstep>,
    /// Their task's factory.
    pub factory: &'a dyn TaskFactory,
    /// Their spec.
    pub spec: &'a TaskSpec,
    /// Their observation mode.
    pub obs_mode: ObsMode,
    /// Their task options.
    pub options: &'a TaskOptions,
}

/// A frame of env `env` of `source`; `viewer` is the env's twin slot (see the module docs).
pub fn frame(
    viewer: &mut Option<Viewer>,
    source: &FrameSource<'_>,
    env: usize,
) -> Result<Image, HarnessError> {
    let core = source.core.ok_or_else(|| {
        HarnessError::Config("call reset() before render(): there is no scene yet".into())
    })?;
    if env >= core.num_envs() {
        return Err(HarnessError::Config(format!(
            "env {env}; accepted: 0..{}",
            core.num_envs().saturating_sub(1)
        )));
    }
    if source.obs_mode == ObsMode::Rgb {
        let order: Vec<String> =
            source.spec.observation_space.cameras.iter().map(|c| c.name.clone()).collect();
        return first_camera(&core.observations()[env], &order)
            .ok_or_else(|| HarnessError::Config("this env's observation has no camera".into()));
    }
    let snapshot = core.snapshot_env(env)?;
    if viewer.is_none() {
        let task = source
            .factory
            .make(&TaskRequest {
                split: source.factory.train_split(),
                mode: TaskMode::Train,
                obs_mode: ObsMode::Rgb,
                options: source.options,
                env,
            })
            .map_err(|e| HarnessError::task(env, e))?;
        *viewer = Some(Viewer { task, obs: Observation::default() });
    }
    let viewer = viewer.as_mut().expect("built above");
    viewer.task.restore(&snapshot).map_err(|e| HarnessError::task(env, e))?;
    viewer.task.observe(&mut viewer.obs).map_err(|e| HarnessError::task(env, e))?;
    let order: Vec<String> =
        viewer.task.spec().observation_space.cameras.iter().map(|c| c.name.clone()).collect();
    first_camera(&viewer.obs, &order)
        .ok_or_else(|| HarnessError::Config("the task's rgb mode has no camera".into()))
}
