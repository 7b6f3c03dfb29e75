//! RM-ObjectNav as a [`Task`]: reset, goals, the step's reward and End rule, measure state,
//! privileged state (with the shortest-path expert's next action), SPL and snapshots.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};
use spp_benchmark::{
    Action, Goal, GoalKind, MeasureState, Observation, PrimitiveShape, ScenePrimitive, StepOutcome,
    StreamRng, Task, TaskError, TaskSnapshot, TaskSpec,
};

use super::motion::{NavAction, STEP};
use super::navgrid::ROBOT_RADIUS;
use super::planner::expert_action;
use super::world::{ObjectNavTask, State};
use crate::sim::color_bytes;

/// Reward terms (DESIGN "RM-ObjectNav"; AllenAct's ObjectNav reward).
pub mod reward {
    /// Every step.
    pub const STEP: f32 = -0.01;
    /// A successful End.
    pub const SUCCESS: f32 = 10.0;
    /// A wrong End under the soft End rule (the goal stays).
    pub const WRONG_END: f32 = -0.05;
    /// Weight of the decrease of the geodesic distance to the goal.
    pub const SHAPING: f32 = 1.0;
}

#[derive(Serialize, Deserialize)]
struct Snapshot {
    house_seed: u64,
    hard_end: bool,
    state: State,
}

impl Task for ObjectNavTask {
    fn spec(&self) -> &TaskSpec {
        &self.spec
    }

    fn reset(&mut self, seed: u64) -> Result<(), TaskError> {
        self.reset_world(seed);
        Ok(())
    }

    fn use_episodic_rules(&mut self, episodic: bool) {
        self.hard_end = episodic || self.mode == spp_benchmark::TaskMode::Eval;
    }

    fn sample_goal(&mut self, kind: GoalKind, rng: &mut StreamRng) -> Goal {
        self.draw_goal(kind, rng)
    }

    fn set_goal(&mut self, goal: &Goal) -> Result<(), TaskError> {
        self.set_goal_checked(goal)
    }

    fn goal(&self) -> &Goal {
        &self.state.goal
    }

    fn observe(&mut self, out: &mut Observation) -> Result<(), TaskError> {
        self.write_observation(out)
    }

    fn step(&mut self, action: &Action) -> Result<StepOutcome, TaskError> {
        self.spec.action_space.validate(action)?;
        let Action::Discrete(i) = action else { unreachable!("validated") };
        let action = NavAction::ALL[*i as usize];
        let mut out = StepOutcome { reward: reward::STEP, ..StepOutcome::default() };
        if action == NavAction::End {
            let success = self.goal_visible()?;
            self.state.ended_success = success;
            if success {
                out.reward += reward::SUCCESS;
                out.success = true;
                out.terminated = true;
            } else if self.hard_end {
                out.terminated = true;
            } else {
                out.reward += reward::WRONG_END;
            }
            return Ok(out);
        }
        match self.state.pose.apply(action, &self.house().nav) {
            Some(next) => {
                if action == NavAction::MoveAhead {
                    self.state.path_length += STEP;
                }
                self.state.pose = next;
            }
            None => out.failed_action = true,
        }
        let d = self.distance_to_goal();
        if d.is_finite() && self.state.prev_distance.is_finite() {
            out.reward += reward::SHAPING * (self.state.prev_distance - d);
        }
        self.state.prev_distance = d;
        Ok(out)
    }

    fn measure_state(&self, out: &mut MeasureState) {
        let p = self.pose();
        out.set("agent", &[p.x, p.y]);
    }

    fn ground_truth_irreversible(&self) -> bool {
        false
    }

    fn privileged_state(&self) -> Vec<f32> {
        let mut v = self.privileged_observation();
        let expert = expert_action(self.house(), self.category(), &self.pose());
        v.push(expert.index() as f32);
        v
    }

    fn episode_metrics(&self) -> BTreeMap<String, f64> {
        let shortest = f64::from(self.state.start_distance);
        let path = f64::from(self.state.path_length);
        let spl = if self.state.ended_success { spl(shortest, path) } else { 0.0 };
        [
            ("spl".to_string(), spl),
            ("shortest_path".to_string(), shortest),
            ("path_length".to_string(), path),
            ("final_distance".to_string(), f64::from(self.distance_to_goal().min(30.0))),
        ]
        .into()
    }

    fn snapshot(&self) -> Result<TaskSnapshot, TaskError> {
        let s = Snapshot {
            house_seed: self.house().seed,
            hard_end: self.hard_end,
            state: self.state.clone(),
        };
        crate::sim::encode_snapshot(&s)
    }

    fn restore(&mut self, snapshot: &TaskSnapshot) -> Result<(), TaskError> {
        let s: Snapshot = crate::sim::decode_snapshot(snapshot, "objectnav")?;
        super::world::check_goal(&s.state.goal)
            .map_err(|e| TaskError::Snapshot(format!("objectnav: {e}")))?;
        let house =
            self.houses.get(s.state.house).filter(|h| h.seed == s.house_seed).ok_or_else(|| {
                TaskError::Snapshot(format!(
                    "objectnav: house seed {} is not this env's house",
                    s.house_seed
                ))
            })?;
        let (x, y) = (s.state.pose.x, s.state.pose.y);
        if !(s.state.pose.is_valid() && house.nav.outline.contains(x, y)) {
            return Err(TaskError::Snapshot(format!(
                "objectnav: the robot's pose {:?} is not a pose in its house",
                s.state.pose
            )));
        }
        self.prompt = s.state.goal.label.as_str().into();
        self.hard_end = s.hard_end;
        self.state = s.state;
        Ok(())
    }

    fn scene_primitives(&self, out: &mut Vec<ScenePrimitive>) {
        let house = self.house();
        let name_of = |id: u32| match id {
            super::house::WALL_ID => "house/walls".to_string(),
            super::house::FLOOR_ID => "house/floor".to_string(),
            super::house::CEILING_ID => "house/ceiling".to_string(),
            id if id >= super::house::OBJECT_ID => {
                house.object_by_id(id).map_or("object".into(), |o| {
                    format!("objects/{}/{}", o.category.name().replace(' ', "_"), id)
                })
            }
            id => format!("furniture/{}", id - super::house::FURNITURE_ID),
        };
        for inst in &house.scene.instances {
            if inst.id == super::house::CEILING_ID {
                continue;
            }
            let (_, rotation, position) = inst.transform.to_scale_rotation_translation();
            let s = inst.scale;
            let shape = match inst.mesh {
                crate::sim::render::MeshKind::Box | crate::sim::render::MeshKind::Plane => {
                    PrimitiveShape::Box { half_extents: s.to_array() }
                }
                crate::sim::render::MeshKind::Sphere => PrimitiveShape::Sphere { radius: s.x },
                crate::sim::render::MeshKind::Cylinder => {
                    PrimitiveShape::Cylinder { radius: s.x, half_length: s.z }
                }
            };
            out.push(ScenePrimitive {
                name: name_of(inst.id),
                shape,
                position: position.to_array(),
                rotation: rotation.to_array(),
                color: color_bytes(inst.material.color),
            });
        }
        let p = self.pose();
        out.push(ScenePrimitive {
            name: "robot/base".into(),
            shape: PrimitiveShape::Cylinder { radius: ROBOT_RADIUS, half_length: 0.05 },
            position: [p.x, p.y, 0.06],
            rotation: glam::Quat::from_rotation_z(p.yaw()).to_array(),
            color: [40, 40, 45],
        });
        let cam = self.camera();
        out.push(ScenePrimitive {
            name: "robot/camera".into(),
            shape: PrimitiveShape::Box { half_extents: [0.03, 0.05, 0.02] },
            position: cam.position.to_array(),
            rotation: cam.rotation.to_array(),
            color: [200, 60, 40],
        });
    }

    fn provenance(&self) -> BTreeMap<String, String> {
        crate::sim::provenance(self.renderer)
    }
}

/// Success weighted by path length for one successful episode: shortest / max(path,
/// shortest) (Anderson et al. 2018); 1 when the start already was a viewpoint.
pub fn spl(shortest: f64, path: f64) -> f64 {
    if shortest <= 0.0 {
        1.0
    } else {
        shortest / path.max(shortest)
    }
}
