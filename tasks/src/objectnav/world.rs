//! The RM-ObjectNav task of one env: its house(s), the robot's pose, the goal category, the
//! End rule (soft in reset-minimizing training, hard in evaluation and episodic training) and
//! the success test (the goal's instance ID covers enough pixels of the view, within 1 m).

use std::collections::HashMap;
use std::sync::Arc;

use glam::{Quat, Vec3};
use rand::{Rng, SeedableRng};
use serde::{Deserialize, Serialize};
use spp_benchmark::{Goal, GoalKind, ObsMode, StreamRng, TaskError, TaskMode, TaskSpec};

use super::category::{Category, CATEGORY_COUNT};
use super::config::ObjectNavConfig;
use super::frames::FrameCache;
use super::house::House;
use super::motion::{Pose, HEADINGS};
use super::spec::{objectnav_spec, CAMERA};
use crate::sim::render::{render_pool, Camera, RenderPool, View};
use crate::sim::robot::{to_pose, RobotModel};

/// Success distance: camera to the nearest point of the instance's box (m).
pub const SUCCESS_DISTANCE: f32 = 1.0;

/// The LoCoBot and the indices FK needs.
pub struct Locobot {
    /// The URDF model.
    pub model: RobotModel,
    /// Index of the camera link.
    pub camera: usize,
    /// Index of the tilt joint in the configuration vector.
    pub tilt_dof: usize,
}

impl Locobot {
    /// Loads `assets/robots/locobot.urdf`.
    pub fn load() -> Result<Self, crate::sim::robot::RobotError> {
        let model = crate::sim::robot::robot("locobot")?;
        let camera = model.link("camera")?;
        let tilt_dof = model.dof("head_tilt_joint")?;
        Ok(Self { model, camera, tilt_dof })
    }

    /// The camera of the robot at `pose` (tilt from the URDF's tilt joint).
    pub fn camera(&self, pose: &Pose) -> Camera {
        let base = nalgebra::Isometry3::new(
            nalgebra::Vector3::new(f64::from(pose.x), f64::from(pose.y), 0.0),
            nalgebra::Vector3::z() * f64::from(pose.yaw()),
        );
        let mut q = vec![0.0; self.model.dofs.len()];
        q[self.tilt_dof] = f64::from(pose.tilt_rad());
        let frame = to_pose(&self.model.link_poses(&base, &q)[self.camera]);
        let (_, side, fov) = CAMERA;
        Camera {
            position: frame.translation,
            rotation: frame.rotation,
            fov_y_deg: fov,
            width: side,
            height: side,
            near: 0.05,
            far: 20.0,
        }
    }
}

/// How the evaluation tasks of a split map to houses and categories: task i is in house
/// `i % houses` with category `(i / houses) % 12`; the map goes from each task's seed.
pub type EvalIndex = HashMap<u64, u64>;

/// The mutable state of an env (snapshots store it).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub(super) struct State {
    /// Index of the current house among the task's houses.
    pub house: usize,
    /// The robot.
    pub pose: Pose,
    /// The current goal (target = [category index]).
    pub goal: Goal,
    /// The category an evaluation task asks for (its task goal).
    pub task_category: Category,
    /// Geodesic distance to the goal after the last step.
    pub prev_distance: f32,
    /// Geodesic distance at the start of the phase (SPL's shortest path).
    pub start_distance: f32,
    /// Metres driven since the phase started.
    pub path_length: f32,
    /// The last End succeeded.
    pub ended_success: bool,
}

/// The RM-ObjectNav task of one env.
pub struct ObjectNavTask {
    pub(super) spec: TaskSpec,
    pub(super) config: ObjectNavConfig,
    pub(super) mode: TaskMode,
    /// A wrong End ends the phase (evaluation; episodic training).
    pub(super) hard_end: bool,
    /// The houses this instance may be in: its own (training) or the split's (evaluation).
    pub(super) houses: Vec<Arc<House>>,
    pub(super) eval_index: Option<Arc<EvalIndex>>,
    pub(super) robot: Arc<Locobot>,
    pub(super) renderer: Option<&'static RenderPool>,
    pub(super) state: State,
    pub(super) prompt: Arc<str>,
    /// Recently rendered views (rgb mode).
    pub(super) frames: FrameCache,
}

/// "Find a mug." / "Find an apple."
pub fn prompt_for(category: Category) -> String {
    let name = category.name();
    let article = if name.starts_with(['a', 'e', 'i', 'o', 'u']) { "an" } else { "a" };
    format!("Find {article} {name}.")
}

impl ObjectNavTask {
    /// An env over `houses` (one for a training env, the split's for evaluation).
    pub fn new(
        config: ObjectNavConfig,
        mode: TaskMode,
        obs_mode: ObsMode,
        houses: Vec<Arc<House>>,
        eval_index: Option<Arc<EvalIndex>>,
        robot: Arc<Locobot>,
        renderer: Option<&'static RenderPool>,
    ) -> Result<Self, TaskError> {
        config.validate()?;
        if houses.is_empty() {
            return Err(TaskError::Config("an ObjectNav env needs at least one house".into()));
        }
        let goal =
            Goal { kind: GoalKind::Task, target: vec![0.0], label: Category::ALL[0].name().into() };
        let state = State {
            house: 0,
            pose: Pose { x: 0.0, y: 0.0, heading: 0, tilt: 0 },
            goal,
            task_category: Category::ALL[0],
            prev_distance: 0.0,
            start_distance: 0.0,
            path_length: 0.0,
            ended_success: false,
        };
        let mut task = Self {
            spec: objectnav_spec(obs_mode),
            config,
            mode,
            hard_end: mode == TaskMode::Eval,
            houses,
            eval_index,
            robot,
            renderer,
            state,
            prompt: "".into(),
            frames: FrameCache::default(),
        };
        task.reset_world(0);
        Ok(task)
    }

    /// The current house.
    pub fn house(&self) -> &House {
        &self.houses[self.state.house]
    }

    /// Views served from the frame cache and rendered, so far (rgb mode).
    pub fn frame_cache_stats(&self) -> (u64, u64) {
        self.frames.stats()
    }

    /// The robot's pose.
    pub fn pose(&self) -> Pose {
        self.state.pose
    }

    /// The goal category.
    pub fn category(&self) -> Category {
        Category::from_index(self.state.goal.target[0] as usize).unwrap_or(Category::ALL[0])
    }

    /// Whether a wrong End ends the phase.
    pub fn hard_end(&self) -> bool {
        self.hard_end
    }

    /// The camera at the current pose.
    pub fn camera(&self) -> Camera {
        self.robot.camera(&self.state.pose)
    }

    /// Geodesic distance from the robot to the goal's nearest viewpoint.
    pub fn distance_to_goal(&self) -> f32 {
        let p = self.state.pose;
        self.house().geodesic(self.category(), p.x, p.y)
    }

    /// Moves the robot to a start pose drawn from `seed`: in training anywhere reachable in
    /// the env's house; in evaluation in the task's house, at least `min_start_distance`
    /// from the task's category.
    pub(super) fn reset_world(&mut self, seed: u64) {
        let mut rng = StreamRng::seed_from_u64(seed);
        let n = self.houses.len() as u64;
        let index = self.eval_index.as_ref().and_then(|m| m.get(&seed).copied());
        let (house, category) = match (self.mode, index) {
            (TaskMode::Eval, Some(i)) => {
                (i % n, Category::ALL[((i / n) % CATEGORY_COUNT as u64) as usize])
            }
            (TaskMode::Eval, None) => {
                (rng.random_range(0..n), Category::ALL[rng.random_range(0..CATEGORY_COUNT)])
            }
            (TaskMode::Train, _) => (0, Category::ALL[rng.random_range(0..CATEGORY_COUNT)]),
        };
        self.state.house = house as usize;
        self.state.task_category = category;
        let h = &self.houses[house as usize];
        let field = &h.fields[category.index()];
        let min = if self.mode == TaskMode::Eval { self.config.min_start_distance } else { 0.0 };
        let mut cells: Vec<usize> = (0..h.nav.reachable.len())
            .filter(|&c| h.nav.reachable[c] && field[c].is_finite() && field[c] >= min)
            .collect();
        if cells.is_empty() {
            cells = (0..h.nav.reachable.len()).filter(|&c| h.nav.reachable[c]).collect();
        }
        let [x, y] = h.nav.centre(cells[rng.random_range(0..cells.len())]);
        self.state.pose = Pose { x, y, heading: rng.random_range(0..HEADINGS), tilt: 0 };
        self.state.ended_success = false;
        let goal = self.goal_of(GoalKind::Task, category);
        self.install_goal(goal);
    }

    /// The goal asking for `category`.
    pub(super) fn goal_of(&self, kind: GoalKind, category: Category) -> Goal {
        Goal { kind, target: vec![category.index() as f32], label: prompt_for(category) }
    }

    /// Draws a goal: the evaluation task's category for its task goal; otherwise a category
    /// other than the current one (training: "a new goal category in the same house").
    pub(super) fn draw_goal(&self, kind: GoalKind, rng: &mut StreamRng) -> Goal {
        if self.mode == TaskMode::Eval && kind == GoalKind::Task {
            return self.goal_of(kind, self.state.task_category);
        }
        let current = self.category().index();
        let pick = (current + 1 + rng.random_range(0..CATEGORY_COUNT - 1)) % CATEGORY_COUNT;
        self.goal_of(kind, Category::ALL[pick])
    }

    /// Makes `goal` current and starts the phase's distance bookkeeping.
    pub(super) fn install_goal(&mut self, goal: Goal) {
        self.prompt = goal.label.as_str().into();
        self.state.goal = goal;
        let d = self.distance_to_goal();
        self.state.prev_distance = d;
        self.state.start_distance = d;
        self.state.path_length = 0.0;
        self.state.ended_success = false;
    }

    /// Checks a goal's target (one category index) and installs it.
    pub(super) fn set_goal_checked(&mut self, goal: &Goal) -> Result<(), TaskError> {
        check_goal(goal)?;
        let category = Category::ALL[goal.target[0] as usize];
        let mut g = goal.clone();
        g.label = prompt_for(category);
        self.install_goal(g);
        Ok(())
    }

    /// The renderer: the task's own (rgb mode) or the shared one, opened at the first End in
    /// state mode (the success test always renders).
    fn renderer(&mut self) -> Result<&'static RenderPool, TaskError> {
        if let Some(r) = self.renderer {
            return Ok(r);
        }
        let r =
            render_pool().map_err(|e| TaskError::Other(format!("the End test renders: {e}")))?;
        self.renderer = Some(r);
        Ok(r)
    }

    /// Pixels of the view each goal instance within [`SUCCESS_DISTANCE`] covers (empty when
    /// none is that close; then nothing is rendered).
    pub fn visible_goal_pixels(&mut self) -> Result<Vec<(u32, usize)>, TaskError> {
        let camera = self.camera();
        let category = self.category();
        let near: Vec<u32> = self
            .house()
            .objects
            .iter()
            .filter(|o| {
                o.category == category && o.aabb.distance(camera.position) <= SUCCESS_DISTANCE
            })
            .map(|o| o.id)
            .collect();
        if near.is_empty() {
            return Ok(Vec::new());
        }
        let renderer = self.renderer()?;
        let house = self.houses[self.state.house].clone();
        let frames = renderer
            .render(std::slice::from_ref(&house.scene), &[View { scene: 0, camera }], true)
            .map_err(|e| TaskError::Other(format!("the End test's render: {e}")))?;
        let frame = frames
            .first()
            .ok_or_else(|| TaskError::Other("the renderer returned no frame".into()))?;
        Ok(near.into_iter().map(|id| (id, frame.pixels_of(id))).collect())
    }

    /// The success test of End: an instance of the goal category within 1 m covers at least
    /// `min_visible_pixels` of the view.
    pub fn goal_visible(&mut self) -> Result<bool, TaskError> {
        let min = self.config.min_visible_pixels as usize;
        Ok(self.visible_goal_pixels()?.iter().any(|&(_, px)| px >= min))
    }

    /// The nearest instance of the goal category (straight-line), in the robot's frame
    /// (forward, left, up from the floor).
    pub fn nearest_goal_in_robot_frame(&self) -> Vec3 {
        let p = self.state.pose;
        let here = Vec3::new(p.x, p.y, 0.0);
        let category = self.category();
        let nearest = self
            .house()
            .objects
            .iter()
            .filter(|o| o.category == category)
            .map(|o| o.aabb.centre())
            .min_by(|a, b| a.distance(here).total_cmp(&b.distance(here)))
            .unwrap_or(here);
        Quat::from_rotation_z(-p.yaw()) * (nearest - here)
    }
}

/// Whether `goal` is one RM-ObjectNav can take (one category index); also checked on a
/// restored snapshot's goal.
pub(super) fn check_goal(goal: &Goal) -> Result<(), TaskError> {
    let ok = goal.target.len() == 1
        && goal.target[0].fract() == 0.0
        && (0.0..CATEGORY_COUNT as f32).contains(&goal.target[0]);
    if !ok {
        return Err(TaskError::InvalidGoal {
            goal: goal.clone(),
            reason: format!("target must be one category index in 0..{CATEGORY_COUNT}"),
        });
    }
    Ok(())
}
