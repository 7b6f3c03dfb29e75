//! SPP as a [`Task`]: reset, goals, the step's reward and success, measure states, the
//! ground-truth irreversibility test, privileged state and snapshots.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};
use spp_benchmark::{
    Action, Goal, GoalKind, MeasureState, Observation, PrimitiveShape, ScenePrimitive, StepOutcome,
    StreamRng, Task, TaskError, TaskSnapshot, TaskSpec,
};

use super::layout::TABLE_TOP;
use super::motion::decode;
use super::oracle_view::Privileged;
use super::scene::Recipe;
use super::world::{SppTask, State};

/// Reward terms (DESIGN "SPP"): per step, per failed action, first pickup, success.
pub mod reward {
    /// Every step.
    pub const STEP: f32 = -0.01;
    /// A failed action.
    pub const FAILED: f32 = -0.03;
    /// The first pickup of the object in a phase.
    pub const PICKUP: f32 = 1.0;
    /// Reaching the goal.
    pub const SUCCESS: f32 = 10.0;
    /// Weight of the decrease of the hand-object distance.
    pub const HAND_OBJECT: f32 = 1.0;
    /// Weight of the decrease of the object-goal distance.
    pub const OBJECT_GOAL: f32 = 1.0;
}

#[derive(Serialize, Deserialize)]
struct Snapshot {
    recipe: Recipe,
    state: State,
    physics: Vec<u8>,
}

impl Task for SppTask {
    fn spec(&self) -> &TaskSpec {
        &self.spec
    }

    fn reset(&mut self, seed: u64) -> Result<(), TaskError> {
        self.reset_world(seed)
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

    fn task_goal_satisfied(&self) -> bool {
        self.object_in_container()
    }

    fn observe(&mut self, out: &mut Observation) -> Result<(), TaskError> {
        self.write_observation(out)
    }

    fn step(&mut self, action: &Action) -> Result<StepOutcome, TaskError> {
        self.spec.action_space.validate(action)?;
        let Action::Discrete(a) = action else { unreachable!("validated as discrete") };
        let effect = self.apply(decode(*a));
        let hand_object = self.hand().distance(self.object());
        let object_goal = self.object().distance(self.goal_position());
        let success = self.goal_reached();
        let mut r = reward::STEP
            + reward::HAND_OBJECT * (self.state.prev_hand_object - hand_object)
            + reward::OBJECT_GOAL * (self.state.prev_object_goal - object_goal);
        if effect.failed {
            r += reward::FAILED;
        }
        if effect.picked && !self.state.picked {
            self.state.picked = true;
            r += reward::PICKUP;
        }
        if success {
            r += reward::SUCCESS;
        }
        self.state.prev_hand_object = hand_object;
        self.state.prev_object_goal = object_goal;
        Ok(StepOutcome {
            reward: r,
            success,
            terminated: success,
            failed_action: effect.failed,
            fault: effect.events.first().map(|e| e.to_fault()),
            repairs: 0,
        })
    }

    fn measure_state(&self, out: &mut MeasureState) {
        out.set("hand", &self.hand().to_array());
        out.set("obj", &self.object().to_array());
    }

    fn ground_truth_irreversible(&self) -> bool {
        self.object().z < TABLE_TOP
    }

    fn privileged_state(&self) -> Vec<f32> {
        Privileged::of(self).to_vec()
    }

    fn start_state_reached(&self) -> Option<bool> {
        Some(self.at_start_state())
    }

    fn episode_metrics(&self) -> BTreeMap<String, f64> {
        let d = self.object().distance(self.goal_position());
        [
            ("final_object_goal_distance".to_string(), f64::from(d)),
            ("object_fell".to_string(), f64::from(u8::from(self.ground_truth_irreversible()))),
        ]
        .into()
    }

    fn snapshot(&self) -> Result<TaskSnapshot, TaskError> {
        let s = Snapshot {
            recipe: self.recipe.clone(),
            state: self.state.clone(),
            physics: self.room.physics.to_bytes(),
        };
        crate::sim::encode_snapshot(&s)
    }

    fn restore(&mut self, snapshot: &TaskSnapshot) -> Result<(), TaskError> {
        let s: Snapshot = crate::sim::decode_snapshot(snapshot, "spp")?;
        super::goals::check_goal(&s.state.goal)
            .map_err(|e| TaskError::Snapshot(format!("spp: {e}")))?;
        let within = s
            .state
            .q
            .iter()
            .zip(&self.kin.limits)
            .all(|(v, (lo, hi))| v.is_finite() && *v >= lo - 1e-6 && *v <= hi + 1e-6);
        let held_ok =
            s.state.held.is_none_or(|p| p.translation.is_finite() && p.rotation.is_finite());
        if !within || !held_ok {
            return Err(TaskError::Snapshot(format!(
                "spp: joint positions {:?} outside the robot's limits, or a non-finite grasp",
                s.state.q
            )));
        }
        self.rebuild(s.recipe)?;
        self.room
            .physics
            .restore_bytes(&s.physics)
            .map_err(|e| TaskError::Snapshot(e.to_string()))?;
        self.prompt = s.state.goal.label.as_str().into();
        self.links = self.kin.model.link_poses(&self.room.robot.base, &s.state.q);
        self.state = s.state;
        Ok(())
    }

    fn scene_primitives(&self, out: &mut Vec<ScenePrimitive>) {
        let links: Vec<String> = self.kin.model.links.iter().map(|l| l.name.clone()).collect();
        self.room.primitives(&links, out);
        // The goal: the success ball of a point goal, the container's rim centre of the task.
        let radius = match self.state.goal.kind {
            GoalKind::Task => 0.02,
            _ => super::goals::POINT_TOLERANCE,
        };
        out.push(ScenePrimitive {
            name: "goal".into(),
            shape: PrimitiveShape::Sphere { radius },
            position: self.goal_position().to_array(),
            rotation: [0.0, 0.0, 0.0, 1.0],
            color: [40, 220, 60],
        });
    }

    fn provenance(&self) -> BTreeMap<String, String> {
        crate::sim::provenance(self.renderer)
    }
}
