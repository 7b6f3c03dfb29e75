//! Sawyer-Peg as a [`Task`]: reset, goals, the step's reward and success, measure states,
//! the ground-truth irreversibility test, privileged state and snapshots.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};
use spp_benchmark::{
    Action, Goal, GoalKind, MeasureState, Observation, PrimitiveShape, ScenePrimitive, StepOutcome,
    StreamRng, Task, TaskError, TaskSnapshot, TaskSpec,
};

use super::goals::SUCCESS_TOLERANCE;
use super::layout::TABLE_TOP;
use super::motion::bin_value;
use super::privileged::Privileged;
use super::recipe::Recipe;
use super::world::{SawyerPegTask, State};

/// Reward terms (DESIGN "Sawyer-Peg").
pub mod reward {
    /// Weight of the decrease of the tool-centre to peg-centre distance.
    pub const TCP_PEG: f32 = 100.0;
    /// Weight of the decrease of the peg-head to goal distance.
    pub const PEG_GOAL: f32 = 100.0;
    /// Reaching the goal.
    pub const SUCCESS: f32 = 10.0;
}

#[derive(Serialize, Deserialize)]
struct Snapshot {
    recipe: Recipe,
    state: State,
    physics: Vec<u8>,
}

impl Task for SawyerPegTask {
    fn spec(&self) -> &TaskSpec {
        &self.spec
    }

    fn reset(&mut self, seed: u64) -> Result<(), TaskError> {
        self.reset_world(seed);
        Ok(())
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
        self.peg_inserted()
    }

    fn observe(&mut self, out: &mut Observation) -> Result<(), TaskError> {
        self.write_observation(out)
    }

    fn step(&mut self, action: &Action) -> Result<StepOutcome, TaskError> {
        self.spec.action_space.validate(action)?;
        let Action::MultiDiscrete(bins) = action else { unreachable!("validated") };
        self.remember_frame();
        let effect = self.apply([0, 1, 2, 3].map(|i| bin_value(bins[i])));
        let tcp_peg = self.tcp().distance(self.peg_centre());
        let peg_goal = self.peg_head().distance(self.goal_position());
        let success = self.goal_reached();
        let mut r = reward::TCP_PEG * (self.state.prev_tcp_peg - tcp_peg)
            + reward::PEG_GOAL * (self.state.prev_peg_goal - peg_goal);
        if success {
            r += reward::SUCCESS;
        }
        self.state.prev_tcp_peg = tcp_peg;
        self.state.prev_peg_goal = peg_goal;
        Ok(StepOutcome {
            reward: r,
            success,
            terminated: success,
            failed_action: effect.failed,
            fault: effect.fault,
            repairs: effect.repairs,
        })
    }

    fn measure_state(&self, out: &mut MeasureState) {
        out.set("tcp", &self.tcp().to_array());
        out.set("peg", &self.peg_head().to_array());
    }

    fn ground_truth_irreversible(&self) -> bool {
        self.peg_centre().z < TABLE_TOP
    }

    fn privileged_state(&self) -> Vec<f32> {
        Privileged::of(self).to_vec()
    }

    fn start_state_reached(&self) -> Option<bool> {
        Some(self.at_start_state())
    }

    fn episode_metrics(&self) -> BTreeMap<String, f64> {
        let d = self.peg_head().distance(self.goal_position());
        [
            ("final_peg_goal_distance".to_string(), f64::from(d)),
            ("peg_fell".to_string(), f64::from(u8::from(self.ground_truth_irreversible()))),
            ("peg_grasped".to_string(), f64::from(u8::from(self.holding()))),
        ]
        .into()
    }

    fn snapshot(&self) -> Result<TaskSnapshot, TaskError> {
        let s = Snapshot {
            recipe: self.recipe,
            state: self.state.clone(),
            physics: self.bench.physics.to_bytes(),
        };
        crate::sim::encode_snapshot(&s)
    }

    fn restore(&mut self, snapshot: &TaskSnapshot) -> Result<(), TaskError> {
        let s: Snapshot = crate::sim::decode_snapshot(snapshot, "sawyer-peg")?;
        super::goals::check_goal(&s.state.goal)
            .map_err(|e| TaskError::Snapshot(format!("sawyer-peg: {e}")))?;
        s.state
            .q
            .iter()
            .all(|v| v.is_finite())
            .then_some(())
            .ok_or_else(|| TaskError::Snapshot("sawyer-peg: non-finite joint positions".into()))?;
        // The snapshot's bytes replace the whole physics state: only a new layout's bodies
        // (and their render shapes) must be built first.
        self.go_to_layout(&s.recipe, false);
        self.recipe = s.recipe;
        self.bench
            .physics
            .restore_bytes(&s.physics)
            .map_err(|e| TaskError::Snapshot(e.to_string()))?;
        self.poses = self.arm.poses(&s.state.q);
        self.prompt = s.state.goal.label.as_str().into();
        self.state = s.state;
        Ok(())
    }

    fn scene_primitives(&self, out: &mut Vec<ScenePrimitive>) {
        let links: Vec<String> = self.arm.model.links.iter().map(|l| l.name.clone()).collect();
        self.bench.primitives(&links, out);
        out.push(ScenePrimitive {
            name: "goal".into(),
            shape: PrimitiveShape::Sphere { radius: SUCCESS_TOLERANCE },
            position: self.goal_position().to_array(),
            rotation: [0.0, 0.0, 0.0, 1.0],
            color: [40, 220, 60],
        });
    }

    fn provenance(&self) -> BTreeMap<String, String> {
        crate::sim::provenance(self.renderer)
    }
}
