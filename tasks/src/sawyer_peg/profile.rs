//! Where a Sawyer-Peg step's time goes (`spp-bench bench sawyer-peg`): resets, the phases of a
//! step (hand move with IK and collision checks, fingers, physics, peg validity), IK alone,
//! state observations and the two rendered views.

use std::sync::Arc;
use std::time::Instant;

use glam::Vec3;
use rand::{Rng, SeedableRng};
use spp_benchmark::{Action, ObsMode, Observation, StreamRng, Task, TaskError};

use super::arm::Arm;
use super::config::SawyerPegConfig;
use super::step_times::{StepTimes, PHASES};
use super::world::SawyerPegTask;
use crate::sim::figure::Figure;
use crate::sim::render::{render_pool, View};

impl SawyerPegTask {
    /// Adds the time since `clock` to phase `phase` and restarts it (no-op unless profiling).
    pub(super) fn lap(&mut self, clock: &mut Option<Instant>, phase: usize) {
        if let (Some(t), Some(times)) = (clock.as_mut(), self.times.as_mut()) {
            times.ns[phase] += t.elapsed().as_nanos() as u64;
            *t = Instant::now();
        }
    }
}

fn per_call(n: u64, f: impl FnMut()) -> f64 {
    let mut f = f;
    let t = Instant::now();
    for _ in 0..n {
        f();
    }
    t.elapsed().as_secs_f64() / n as f64
}

fn random_action(rng: &mut StreamRng) -> Action {
    Action::MultiDiscrete((0..4).map(|_| rng.random_range(0..7)).collect())
}

/// Measures `steps` random-action steps of one state-mode env of `config` and the pieces
/// around them; `rgb_frames` observations in rgb mode (0 skips rendering).
pub fn profile(
    config: &SawyerPegConfig,
    novel: &SawyerPegConfig,
    steps: u64,
    rgb_frames: u64,
) -> Result<Vec<Figure>, TaskError> {
    let arm = Arc::new(Arm::sawyer()?);
    let mut out = Vec::new();
    let mut fig =
        |name: &str, value: f64, unit| out.push(Figure { name: name.into(), value, unit });
    let mut task = SawyerPegTask::new(config.clone(), arm.clone(), ObsMode::State, None)?;
    let mut seed = 0;
    let reset = per_call(20_000, || {
        seed += 1;
        task.reset_world(seed);
    });
    fig("reset, same box (restore the built world + spawn the peg)", reset * 1e6, "us");
    let mut other = SawyerPegTask::new(novel.clone(), arm.clone(), ObsMode::State, None)?;
    let rebuild = per_call(2_000, || {
        seed += 1;
        other.reset_world(seed);
    });
    fig("reset, novel box (rebuild the world)", rebuild * 1e6, "us");
    let mut rng = StreamRng::seed_from_u64(1);
    task.times = Some(StepTimes::default());
    let step = per_call(steps, || {
        let a = random_action(&mut rng);
        task.step(&a).expect("valid action");
    });
    fig("step, random actions (total)", step * 1e6, "us");
    let times = task.times.take().unwrap_or_default();
    for (name, ns) in PHASES.iter().zip(times.ns) {
        fig(&format!("  {name}"), ns as f64 / steps as f64 / 1e3, "us");
    }
    let start = task.tcp();
    let q = task.state.q;
    let mut k = 0u32;
    let ik = per_call(steps.min(100_000), || {
        k += 1;
        let d = Vec3::new((k % 3) as f32 - 1.0, (k % 5 % 3) as f32 - 1.0, 0.0) * 0.01;
        std::hint::black_box(arm.step_to(&q, start + d));
    });
    fig("  of which IK (warm-started 1 cm move)", ik * 1e6, "us");
    let mut obs = Observation::default();
    let observe = per_call(steps, || task.observe(&mut obs).expect("state mode renders nothing"));
    fig("observe, state mode", observe * 1e6, "us");
    if rgb_frames > 0 {
        profile_rgb(config, arm, rgb_frames, &mut rng, &mut out)?;
    }
    Ok(out)
}

/// The rgb-mode figures of [`profile`]: `frames` observed steps of one env, the render scene
/// and batched renders of 1 and 8 envs' views.
fn profile_rgb(
    config: &SawyerPegConfig,
    arm: Arc<Arm>,
    rgb_frames: u64,
    rng: &mut StreamRng,
    out: &mut Vec<Figure>,
) -> Result<(), TaskError> {
    let mut fig =
        |name: &str, value: f64, unit| out.push(Figure { name: name.into(), value, unit });
    let mut obs = Observation::default();
    let renderer = render_pool().map_err(|e| TaskError::Other(e.to_string()))?;
    let mut rgb = SawyerPegTask::new(config.clone(), arm, ObsMode::Rgb, Some(renderer))?;
    rgb.reset(3)?;
    rgb.observe(&mut obs)?;
    let render = per_call(rgb_frames, || {
        let a = random_action(rng);
        rgb.step(&a).expect("valid action");
        rgb.observe(&mut obs).expect("a frame");
    });
    fig("step + observe, rgb mode (two 84x84 views, one submission)", render * 1e3, "ms");
    let scene = rgb.bench.scene();
    let build = per_call(rgb_frames, || {
        std::hint::black_box(rgb.bench.scene());
    });
    fig("  of which the render scene (instances from the physics)", build * 1e3, "ms");
    let views = [
        View { scene: 0, camera: rgb.third_person_camera() },
        View { scene: 0, camera: rgb.wrist_camera() },
    ];
    for envs in [1usize, 8] {
        let scenes = vec![scene.clone(); envs];
        let batch: Vec<View> = (0..envs)
            .flat_map(|e| views.iter().map(move |v| View { scene: e, camera: v.camera }))
            .collect();
        let mut r = renderer.acquire().map_err(|e| TaskError::Other(e.to_string()))?;
        let t = per_call(rgb_frames / envs as u64 + 1, || {
            r.render(&scenes, &batch, false).expect("render");
        });
        fig(
            &format!("  render {} views of {envs} env(s) in one submission", batch.len()),
            t * 1e3,
            "ms",
        );
    }
    Ok(())
}
