//! The line world's state, dynamics, observations and goals.

use std::sync::Arc;

use rand::{Rng, SeedableRng};
use serde::{Deserialize, Serialize};
use spp_benchmark::{
    Action, BoxSpace, CameraSpec, EntropyKey, Goal, GoalKind, Image, KeyThreshold, LearnerDefaults,
    MeasureKey, MeasureState, MeasureThresholds, ObsMode, Observation, ObservationSpace, Space,
    StepOutcome, StreamRng, Task, TaskDefaults, TaskError, TaskId, TaskSnapshot, TaskSpec,
};

/// Number of cells; the last one is the task goal.
pub const CELLS: u32 = 16;
/// The pit.
pub const PIT: u32 = 0;
/// The task goal cell.
pub const TARGET: u32 = CELLS - 1;
/// The canonical start cell (the backward goal of FB-RL).
pub const CANONICAL_START: u32 = 6;
const SCALE: f32 = (CELLS - 1) as f32;

/// A split's configuration of the line world (the `[config]` table of its split file).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LineConfig {
    /// Smallest start cell.
    pub start_min: u32,
    /// Largest start cell.
    pub start_max: u32,
}

#[derive(Clone, Debug, Serialize, Deserialize)]
struct State {
    position: u32,
    goal: Goal,
    goal_cell: u32,
    rng: StreamRng,
    prev_distance: f32,
}

/// The line world task.
pub struct LineWorld {
    spec: TaskSpec,
    config: LineConfig,
    slip: f32,
    state: State,
    prompt: Arc<str>,
}

impl LineWorld {
    /// The task ID.
    pub fn id() -> TaskId {
        TaskId::new("line", 1)
    }

    /// A line world for `config`, observation mode `obs_mode` and slip probability `slip`.
    pub fn new(config: LineConfig, obs_mode: ObsMode, slip: f32) -> Result<Self, TaskError> {
        if config.start_min < 1 || config.start_max >= TARGET || config.start_min > config.start_max
        {
            return Err(TaskError::Config(format!(
                "start cells {}..={} must lie inside 1..={}",
                config.start_min,
                config.start_max,
                TARGET - 1
            )));
        }
        let cameras = match obs_mode {
            ObsMode::Rgb => vec![CameraSpec { name: "strip".into(), width: CELLS, height: 4 }],
            ObsMode::State => Vec::new(),
        };
        let spec = TaskSpec {
            id: Self::id(),
            obs_mode,
            action_space: Space::Discrete { n: 3 },
            action_names: vec!["left".into(), "stay".into(), "right".into()],
            observation_space: ObservationSpace {
                cameras,
                proprio: BoxSpace::uniform(1, 0.0, 1.0),
                goal: BoxSpace::uniform(1, 0.0, 1.0),
                state: (obs_mode == ObsMode::State).then(|| BoxSpace::uniform(2, 0.0, SCALE)),
            },
            phase_len: 50,
            measure_keys: vec![MeasureKey { name: "agent".into(), dim: 1 }],
            measures: line_measures(),
            defaults: TaskDefaults {
                num_envs: 4,
                periodic_reset_steps: 200,
                fb_reset_steps: 500,
                lite_train_steps: 20_000,
                lite_eval_every: 5_000,
                eval_episode_len: 50,
                learner: LearnerDefaults::default(),
            },
        };
        let goal =
            Goal { kind: GoalKind::Task, target: vec![TARGET as f32], label: prompt(TARGET) };
        let state = State {
            position: CANONICAL_START,
            goal,
            goal_cell: TARGET,
            rng: StreamRng::seed_from_u64(0),
            prev_distance: 0.0,
        };
        Ok(Self { prompt: prompt(TARGET).into(), spec, config, slip, state })
    }

    /// Current cell.
    pub fn position(&self) -> u32 {
        self.state.position
    }

    fn distance(&self) -> f32 {
        (self.state.position as f32 - self.state.goal_cell as f32).abs() / SCALE
    }
}

/// Measure settings of the line world, in cells: a phase whose position varies by less than
/// half a cell (std), visits under two cells' worth of entropy, or never gets more than half a
/// cell away from where it has been (l2, dtw) is "low" (the pit makes all of them 0).
fn line_measures() -> MeasureThresholds {
    let agent = |threshold| vec![KeyThreshold { keys: vec!["agent".into()], threshold }];
    MeasureThresholds {
        std: agent(0.5),
        ent: vec![EntropyKey {
            keys: vec!["agent".into()],
            low: vec![-0.5],
            high: vec![CELLS as f32 - 0.5],
            bins: vec![CELLS],
            threshold: 1.0,
        }],
        l2: agent(0.5),
        dtw: agent(0.5),
        dtw_window: agent(0.5),
        // As SPP (the reference's default).
        n_tol_mode: spp_benchmark::NTolMode::SinceSuccess,
    }
}

fn prompt(cell: u32) -> String {
    format!("Go to cell {cell}.")
}

impl Task for LineWorld {
    fn spec(&self) -> &TaskSpec {
        &self.spec
    }

    fn reset(&mut self, seed: u64) -> Result<(), TaskError> {
        self.state.rng = StreamRng::seed_from_u64(seed);
        self.state.position =
            self.state.rng.random_range(self.config.start_min..=self.config.start_max);
        self.state.prev_distance = self.distance();
        Ok(())
    }

    fn sample_goal(&mut self, kind: GoalKind, rng: &mut StreamRng) -> Goal {
        let cell = match kind {
            GoalKind::Task => TARGET,
            GoalKind::Backward => CANONICAL_START,
            GoalKind::Random => loop {
                let c = rng.random_range(1..=TARGET);
                if c != self.state.position {
                    break c;
                }
            },
        };
        Goal { kind, target: vec![cell as f32], label: prompt(cell) }
    }

    fn set_goal(&mut self, goal: &Goal) -> Result<(), TaskError> {
        let cell = goal.target.first().copied().unwrap_or(-1.0);
        if goal.target.len() != 1 || cell.fract() != 0.0 || !(1.0..=SCALE).contains(&cell) {
            return Err(TaskError::InvalidGoal {
                goal: goal.clone(),
                reason: format!("the target must be one cell index in 1..={TARGET}"),
            });
        }
        self.state.goal = goal.clone();
        self.state.goal_cell = cell as u32;
        self.state.prev_distance = self.distance();
        self.prompt = goal.label.as_str().into();
        Ok(())
    }

    fn goal(&self) -> &Goal {
        &self.state.goal
    }

    fn task_goal_satisfied(&self) -> bool {
        self.state.position == TARGET
    }

    fn observe(&mut self, out: &mut Observation) -> Result<(), TaskError> {
        let s = &self.state;
        out.proprio.clear();
        out.proprio.push(s.position as f32 / SCALE);
        out.goal.clear();
        out.goal.push(s.goal_cell as f32 / SCALE);
        out.goal_kind = Some(s.goal.kind);
        if !Arc::ptr_eq(&out.prompt, &self.prompt) {
            out.prompt = self.prompt.clone();
        }
        match self.spec.obs_mode {
            ObsMode::State => {
                out.images.clear();
                let p = out.state.get_or_insert_with(Vec::new);
                p.clear();
                p.extend_from_slice(&[s.position as f32, s.goal_cell as f32]);
            }
            ObsMode::Rgb => {
                out.state = None;
                let img = out.images.entry("strip".into()).or_default();
                draw_strip(img, s.position, s.goal_cell);
            }
        }
        Ok(())
    }

    fn step(&mut self, action: &Action) -> Result<StepOutcome, TaskError> {
        let Action::Discrete(a) = action else {
            return Err(self.spec.action_space.validate(action).unwrap_err().into());
        };
        self.spec.action_space.validate(action)?;
        let mut delta: i64 = i64::from(*a) - 1;
        if delta != 0 && self.state.rng.random::<f32>() < self.slip {
            delta = -delta;
        }
        let pos = i64::from(self.state.position);
        let failed = delta != 0 && (self.state.position == PIT || pos + delta > i64::from(TARGET));
        if !failed {
            self.state.position = (pos + delta) as u32;
        }
        let distance = self.distance();
        let success = self.state.position == self.state.goal_cell;
        let mut reward = -0.01 + (self.state.prev_distance - distance);
        if failed {
            reward -= 0.03;
        }
        if success {
            reward += 10.0;
        }
        self.state.prev_distance = distance;
        Ok(StepOutcome {
            reward,
            success,
            terminated: success,
            failed_action: failed,
            fault: None,
            repairs: 0,
        })
    }

    fn measure_state(&self, out: &mut MeasureState) {
        out.set("agent", &[self.state.position as f32]);
    }

    fn ground_truth_irreversible(&self) -> bool {
        self.state.position == PIT
    }

    fn start_state_reached(&self) -> Option<bool> {
        Some((self.config.start_min..=self.config.start_max).contains(&self.state.position))
    }

    fn privileged_state(&self) -> Vec<f32> {
        vec![self.state.position as f32, self.state.goal_cell as f32]
    }

    fn episode_metrics(&self) -> std::collections::BTreeMap<String, f64> {
        [("final_distance".to_string(), f64::from(self.distance()))].into()
    }

    fn snapshot(&self) -> Result<TaskSnapshot, TaskError> {
        serde_json::to_vec(&self.state)
            .map(TaskSnapshot)
            .map_err(|e| TaskError::Snapshot(e.to_string()))
    }

    fn restore(&mut self, snapshot: &TaskSnapshot) -> Result<(), TaskError> {
        let state: State = serde_json::from_slice(&snapshot.0)
            .map_err(|e| TaskError::Snapshot(format!("line world: {e}")))?;
        let cell = state.goal.target.first().copied().unwrap_or(-1.0);
        let goal_ok = state.goal.target.len() == 1
            && cell.fract() == 0.0
            && (1.0..=SCALE).contains(&cell)
            && state.goal_cell == cell as u32;
        if state.position >= CELLS || !goal_ok || !state.prev_distance.is_finite() {
            return Err(TaskError::Snapshot(format!(
                "line world: position {} (accepted: 0..{CELLS}), goal cell {} or distance {} out \
                 of range",
                state.position, state.goal_cell, state.prev_distance
            )));
        }
        self.prompt = state.goal.label.as_str().into();
        self.state = state;
        Ok(())
    }
}

/// Draws the line as a 16x4 strip: grey cells, a black pit, the goal green, the agent red.
fn draw_strip(img: &mut Image, position: u32, goal: u32) {
    img.width = CELLS;
    img.height = 4;
    img.rgb.clear();
    for y in 0..4 {
        for x in 0..CELLS {
            let c = if x == position && (y < 2 || x != goal) {
                [220, 30, 30]
            } else if x == goal {
                [30, 200, 60]
            } else if x == PIT {
                [0, 0, 0]
            } else {
                [128, 128, 128]
            };
            img.rgb.extend_from_slice(&c);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn world(slip: f32) -> LineWorld {
        let mut w = LineWorld::new(LineConfig { start_min: 4, start_max: 8 }, ObsMode::State, slip)
            .unwrap();
        w.reset(1).unwrap();
        w
    }

    #[test]
    fn the_pit_is_irreversible() {
        let mut w = world(0.0);
        while w.position() > PIT {
            w.step(&Action::Discrete(0)).unwrap();
        }
        assert!(w.ground_truth_irreversible());
        let out = w.step(&Action::Discrete(2)).unwrap();
        assert!(out.failed_action && w.position() == PIT);
        assert!((out.reward - (-0.04)).abs() < 1e-6);
    }

    #[test]
    fn reaching_the_goal_succeeds_with_the_bonus() {
        let mut w = world(0.0);
        let mut last = StepOutcome::default();
        for _ in 0..20 {
            last = w.step(&Action::Discrete(2)).unwrap();
            if last.success {
                break;
            }
        }
        assert!(last.success && last.terminated && w.task_goal_satisfied());
        assert!(last.reward > 10.0);
    }

    #[test]
    fn out_of_range_action_is_a_typed_error() {
        let mut w = world(0.0);
        let err = w.step(&Action::Discrete(3)).unwrap_err();
        assert!(err.to_string().contains("out of range 0..3"), "{err}");
    }

    #[test]
    fn bad_config_is_refused() {
        let e = LineWorld::new(LineConfig { start_min: 0, start_max: 3 }, ObsMode::State, 0.0)
            .err()
            .unwrap();
        assert!(e.to_string().contains("1..=14"), "{e}");
    }
}
