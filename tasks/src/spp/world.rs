//! The SPP task: the room of one env, its robot configuration, the held object and the goal.

use std::sync::Arc;

use glam::Vec3;
use nalgebra::Isometry3;
use rand::SeedableRng;
use rapier3d::math::Pose;
use serde::{Deserialize, Serialize};
use spp_benchmark::{Goal, GoalKind, StreamRng, TaskError, TaskSpec};

use super::config::SppConfig;
use super::placement::{draw_recipe, START};
use super::scene::{Recipe, Room};
use super::spec::{spp_spec, WRIST_CAMERA};
use crate::sim::assets::Catalogue;
use crate::sim::render::RenderPool;
use crate::sim::robot::{robot, RobotModel};

/// The Stretch model and the indices SPP needs from it.
#[derive(Clone)]
pub(super) struct Kinematics {
    pub model: RobotModel,
    pub limits: Vec<(f64, f64)>,
    /// Link index of the grasp centre (the "hand").
    pub grasp: usize,
    /// Link index of the wrist camera.
    pub camera: usize,
    /// Link indices of the palm and fingers (PickUp's reach is measured from them).
    pub gripper_links: Vec<usize>,
}

impl Kinematics {
    pub fn stretch() -> Result<Self, TaskError> {
        let model = robot("stretch_re1").map_err(|e| TaskError::Other(e.to_string()))?;
        let link = |n: &str| model.link(n).map_err(|e| TaskError::Other(e.to_string()));
        let names = ["joint_base_x", "joint_lift", "joint_arm", "joint_wrist_yaw"];
        for (i, n) in names.iter().enumerate() {
            let d = model.dof(n).map_err(|e| TaskError::Other(e.to_string()))?;
            if d != i {
                return Err(TaskError::Other(format!("stretch URDF: `{n}` is dof {d}, not {i}")));
            }
        }
        Ok(Self {
            limits: model.dof_limits(),
            grasp: link("grasp_center")?,
            camera: link("wrist_camera")?,
            gripper_links: vec![link("gripper")?, link("finger_left")?, link("finger_right")?],
            model,
        })
    }
}

/// The mutable state of an env besides the physics world (snapshots store it).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub(super) struct State {
    /// Base x, lift, arm extension, wrist yaw.
    pub q: [f64; 4],
    /// The held object's pose relative to the grasp frame.
    pub held: Option<Pose>,
    /// The current goal.
    pub goal: Goal,
    /// Whether the object has been picked up in this phase (the +1 bonus is paid once).
    pub picked: bool,
    /// Hand-object distance after the last step.
    pub prev_hand_object: f32,
    /// Object-goal distance after the last step.
    pub prev_object_goal: f32,
    /// The reset stream (draws of the current reset).
    pub rng: StreamRng,
}

/// The Stretch pick-and-place task of one env.
pub struct SppTask {
    pub(super) spec: TaskSpec,
    /// The wrist camera's side in pixels (the `camera_px` option; the paper's 224).
    pub(super) camera_px: u32,
    pub(super) config: SppConfig,
    pub(super) budget: usize,
    pub(super) catalogue: Arc<Catalogue>,
    pub(super) kin: Kinematics,
    pub(super) renderer: Option<&'static RenderPool>,
    pub(super) recipe: Recipe,
    pub(super) room: Room,
    pub(super) state: State,
    /// World poses of every robot link at `state.q`.
    pub(super) links: Vec<Isometry3<f64>>,
    pub(super) prompt: Arc<str>,
    /// `Pick {obj}.`, the prompt while the hand is empty.
    pub(super) pick_prompt: Arc<str>,
}

impl SppTask {
    /// An SPP env for a split's `config`, object `budget` and observation mode; `renderer`
    /// is the shared renderer in `rgb` mode.
    pub fn new(
        config: SppConfig,
        budget: usize,
        catalogue: Arc<Catalogue>,
        obs_mode: spp_benchmark::ObsMode,
        renderer: Option<&'static RenderPool>,
    ) -> Result<Self, TaskError> {
        config.validate(&catalogue)?;
        let kin = Kinematics::stretch()?;
        let mut rng = StreamRng::seed_from_u64(0);
        let recipe = draw_recipe(&config, budget, &catalogue, &mut rng, 0)
            .map_err(|e| TaskError::Other(e.to_string()))?;
        let room = Room::build(&recipe, &catalogue, &kin.model).map_err(TaskError::Config)?;
        let goal = Goal { kind: GoalKind::Task, target: Vec::new(), label: String::new() };
        let state = State {
            q: START,
            held: None,
            goal,
            picked: false,
            prev_hand_object: 0.0,
            prev_object_goal: 0.0,
            rng,
        };
        let links = kin.model.link_poses(&room.robot.base, &START);
        let mut task = Self {
            spec: spp_spec(obs_mode, WRIST_CAMERA.1),
            camera_px: WRIST_CAMERA.1,
            config,
            budget,
            catalogue,
            kin,
            renderer,
            recipe,
            room,
            state,
            links,
            prompt: "".into(),
            pick_prompt: "".into(),
        };
        task.pick_prompt = format!("Pick {}.", task.recipe.object.name).into();
        let goal = task.task_goal();
        task.install_goal(goal);
        Ok(task)
    }

    /// Renders the wrist camera at `side` x `side` pixels instead of the paper's 224 (the
    /// `camera_px` option); the spec's camera follows.
    pub fn set_camera_px(&mut self, side: u32) {
        self.spec = spp_spec(self.spec.obs_mode, side);
        self.camera_px = side;
    }

    /// The wrist camera's side in pixels.
    pub fn camera_px(&self) -> u32 {
        self.camera_px
    }

    /// Draws a new recipe from `seed` and rebuilds the room.
    pub(super) fn reset_world(&mut self, seed: u64) -> Result<(), TaskError> {
        let mut rng = StreamRng::seed_from_u64(seed);
        let recipe = draw_recipe(&self.config, self.budget, &self.catalogue, &mut rng, seed)
            .map_err(|e| TaskError::Other(e.to_string()))?;
        self.rebuild(recipe)?;
        self.state.q = START;
        self.state.held = None;
        self.state.rng = rng;
        self.links = self.kin.model.link_poses(&self.room.robot.base, &START);
        let goal = self.task_goal();
        self.install_goal(goal);
        Ok(())
    }

    /// Builds the room of `recipe`.
    pub(super) fn rebuild(&mut self, recipe: Recipe) -> Result<(), TaskError> {
        self.room =
            Room::build(&recipe, &self.catalogue, &self.kin.model).map_err(TaskError::Config)?;
        self.pick_prompt = format!("Pick {}.", recipe.object.name).into();
        self.recipe = recipe;
        Ok(())
    }

    /// The hand (grasp centre) position.
    pub fn hand(&self) -> Vec3 {
        let t = self.links[self.kin.grasp].translation.vector;
        Vec3::new(t.x as f32, t.y as f32, t.z as f32)
    }

    /// The target object's centre.
    pub fn object(&self) -> Vec3 {
        self.room.physics.pose(self.room.object).translation
    }

    /// The container's pose.
    pub fn container_pose(&self) -> Pose {
        self.room.physics.pose(self.room.container)
    }

    /// Whether the object is held.
    pub fn holding(&self) -> bool {
        self.state.held.is_some()
    }

    /// The names of the object and the container of the current reset.
    pub fn props(&self) -> (&str, &str) {
        (&self.recipe.object.name, &self.recipe.container.name)
    }

    /// The render scene of the room as it is now (for third-person pictures).
    pub fn room_scene(&self) -> crate::sim::render::Scene {
        self.room.scene(&self.recipe.looks)
    }

    /// The kind of the current goal.
    pub fn goal_kind(&self) -> GoalKind {
        self.state.goal.kind
    }

    /// The robot's configuration (base x, lift, arm extension, wrist yaw).
    pub fn configuration(&self) -> [f64; 4] {
        self.state.q
    }
}
