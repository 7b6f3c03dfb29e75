//! The Sawyer-Peg task of one env: its world, the arm's configuration, the grasp, the goal,
//! and fast resets (a restore of the built world plus the peg's spawn).

use std::sync::Arc;

use glam::Vec3;
use nalgebra::Isometry3;
use rand::SeedableRng;
use rapier3d::math::Pose;
use serde::{Deserialize, Serialize};
use spp_benchmark::{Goal, GoalKind, ObsMode, StreamRng, TaskError, TaskSpec};

use super::arm::{Arm, ARM_DOFS, DOFS};
use super::config::SawyerPegConfig;
use super::layout::{FINGER_OPEN, PEG_HALF};
use super::recipe::{draw_recipe, Recipe};
use super::scene::{peg_rest_pose, Bench};
use super::spec::{sawyer_peg_spec, CAMERA_SIDE};
use super::step_times::StepTimes;
use crate::sim::render::RenderPool;
use crate::sim::PhysicsState;

/// The grasp: the peg's pose in the hand frame, the finger opening that holds it and the
/// force-limited drive holding it there.
#[derive(Clone, Copy, Debug, Serialize, Deserialize)]
pub(super) struct Grasp {
    /// Peg pose relative to the hand link.
    pub rel: Pose,
    /// Finger opening at contact.
    pub opening: f64,
    /// The drive from the hand to the peg.
    pub drive: crate::sim::DriveId,
}

/// The mutable state of an env besides the physics world (snapshots store it).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub(super) struct State {
    /// Arm joints and the fingers' commanded openings (their servo targets).
    pub q: [f64; DOFS],
    /// The grasp, while the peg is held.
    pub grasp: Option<Grasp>,
    /// The current goal.
    pub goal: Goal,
    /// Tool centre to peg centre after the last step.
    pub prev_tcp_peg: f32,
    /// Peg head to goal after the last step.
    pub prev_peg_goal: f32,
    /// Consecutive steps the peg has been invalid (inside the box or the table) despite
    /// in-place repairs.
    pub invalid_steps: u32,
    /// The frames of the state vector seen before the last steps since the reset, newest
    /// first (at most `STACK - 1`; see `frames.rs`).
    pub frames: Vec<[f32; super::layout::FRAME_LEN]>,
}

/// The Sawyer-Peg task of one env.
pub struct SawyerPegTask {
    pub(super) spec: TaskSpec,
    pub(super) config: SawyerPegConfig,
    pub(super) arm: Arc<Arm>,
    /// Both cameras' side in pixels (the `camera_px` option; the paper's 84).
    pub(super) camera_px: u32,
    pub(super) renderer: Option<&'static RenderPool>,
    pub(super) recipe: Recipe,
    pub(super) bench: Bench,
    /// The world of the current box layout as built (robot at its start), restored by resets.
    fresh: PhysicsState,
    pub(super) state: State,
    /// World poses of every robot link at `state.q`.
    pub(super) poses: Vec<Isometry3<f64>>,
    pub(super) prompt: Arc<str>,
    /// Step phase timings, while `spp-bench bench sawyer-peg` profiles.
    pub(super) times: Option<StepTimes>,
}

impl SawyerPegTask {
    /// A Sawyer-Peg env for a split's `config` in `obs_mode`; `renderer` is the shared
    /// renderer in `rgb` mode.
    pub fn new(
        config: SawyerPegConfig,
        arm: Arc<Arm>,
        obs_mode: ObsMode,
        renderer: Option<&'static RenderPool>,
    ) -> Result<Self, TaskError> {
        config.validate()?;
        let recipe = draw_recipe(&config, &mut StreamRng::seed_from_u64(0));
        let bench = Bench::build(&recipe.layout, &arm, recipe.peg);
        let fresh = bench.physics.snapshot();
        let goal = Goal { kind: GoalKind::Task, target: Vec::new(), label: String::new() };
        let state = State {
            q: arm.start,
            grasp: None,
            goal,
            prev_tcp_peg: 0.0,
            prev_peg_goal: 0.0,
            invalid_steps: 0,
            frames: Vec::new(),
        };
        let poses = arm.poses(&arm.start);
        let mut task = Self {
            spec: sawyer_peg_spec(obs_mode, CAMERA_SIDE),
            camera_px: CAMERA_SIDE,
            config,
            arm,
            renderer,
            recipe,
            bench,
            fresh,
            state,
            poses,
            prompt: "".into(),
            times: None,
        };
        let goal = task.task_goal();
        task.install_goal(goal);
        Ok(task)
    }

    /// Renders both cameras at `side` x `side` pixels instead of the paper's 84 (the
    /// `camera_px` option); the spec's cameras follow.
    pub fn set_camera_px(&mut self, side: u32) {
        self.spec = sawyer_peg_spec(self.spec.obs_mode, side);
        self.camera_px = side;
    }

    /// Both cameras' side in pixels.
    pub fn camera_px(&self) -> u32 {
        self.camera_px
    }

    /// Draws a recipe from `seed` and resets to it: the built world of its box layout is
    /// restored (rebuilt only when the layout changes), then the peg is spawned.
    pub(super) fn reset_world(&mut self, seed: u64) {
        let recipe = draw_recipe(&self.config, &mut StreamRng::seed_from_u64(seed));
        self.go_to_layout(&recipe, true);
        let pose = peg_rest_pose(recipe.peg);
        let p = &mut self.bench.physics;
        p.set_pose_now(self.bench.peg, pose);
        p.set_velocity(self.bench.peg, Vec3::ZERO, Vec3::ZERO);
        self.recipe = recipe;
        self.state.q = self.arm.start;
        self.state.grasp = None;
        self.state.invalid_steps = 0;
        self.state.frames.clear();
        self.poses = self.arm.poses(&self.arm.start);
        let goal = self.task_goal();
        self.install_goal(goal);
    }

    /// Makes the built world the one of `recipe`'s box layout: rebuilt when the layout
    /// changes (then it is fresh), else restored to the fresh state when `fresh` is asked.
    pub(super) fn go_to_layout(&mut self, recipe: &Recipe, fresh: bool) {
        if recipe.layout != self.recipe.layout {
            self.bench = Bench::build(&recipe.layout, &self.arm, recipe.peg);
            self.fresh = self.bench.physics.snapshot();
        } else if fresh {
            self.bench.physics.restore(&self.fresh);
        }
    }

    /// The tool centre (between the finger pads).
    pub fn tcp(&self) -> Vec3 {
        self.arm.tcp(&self.poses)
    }

    /// The finger opening as the fingers stand (the mean of both; 0 closed, 0.04 open).
    pub fn opening(&self) -> f64 {
        let b = &self.bench;
        let [l, r] = b.fingers.readings(&b.physics, b.hand);
        f64::from(((l.opening + r.opening) / 2.0).clamp(0.0, FINGER_OPEN as f32))
    }

    /// The opening the fingers' servos are commanded to.
    pub fn commanded_opening(&self) -> f64 {
        self.state.q[ARM_DOFS]
    }

    /// The peg's pose.
    pub fn peg_pose(&self) -> Pose {
        self.bench.physics.pose(self.bench.peg)
    }

    /// The peg's centre.
    pub fn peg_centre(&self) -> Vec3 {
        self.peg_pose().translation
    }

    /// The peg's head (the centre of its -x end face).
    pub fn peg_head(&self) -> Vec3 {
        self.peg_pose() * Vec3::new(-PEG_HALF[0], 0.0, 0.0)
    }

    /// Whether the peg is held.
    pub fn holding(&self) -> bool {
        self.state.grasp.is_some()
    }

    /// The recipe of the current reset.
    pub fn recipe(&self) -> &Recipe {
        &self.recipe
    }

    /// The kind of the current goal.
    pub fn goal_kind(&self) -> GoalKind {
        self.state.goal.kind
    }

    /// The render scene of the world as it is now (for pictures).
    pub fn world_scene(&self) -> crate::sim::render::Scene {
        self.bench.scene()
    }
}
