//! The scripted SPP backward oracle: takes the object out of the container (or wherever it
//! is), puts it down upright where the split's resets start objects, and drives the robot
//! back to its start configuration, through the same ten actions (DESIGN "Backward oracles").
//! Success is the task's own start-state test, [`SppTask::at_start_state`](super::world::SppTask).

use std::collections::BTreeMap;

use glam::Vec3;
use spp_benchmark::{ActInput, Action, Agent, AgentError};

use super::layout::{CANONICAL_START, COUNTERTOP_SPACE, TABLE_TOP};
use super::motion::{LIFT, MOVE_STEP};
use super::oracle::{a, Memory, SppOracle};
use super::oracle_view::{Privileged, PRIVILEGED_LEN};
use super::placement::{object_start_ok, START};
use super::start_test::UPRIGHT_TOLERANCE;

/// The oracle aims this far inside every bound of the start test (the grid places the
/// object within about 2.5 cm).
const AIM_MARGIN: f32 = 0.04;
/// Spacing of the candidate put-down points.
const GRID: f32 = 0.05;

/// What the backward oracle remembers of one env within a drive.
#[derive(Clone, Copy, Debug, Default)]
struct BackMemory {
    /// The forward planner's memory.
    forward: Memory,
    /// Where the object goes (x, y), chosen at the drive's first step.
    target: [f32; 2],
    /// The configuration of the last step, and whether it lowered the lift.
    last_q: Option<[f64; 4]>,
    /// A configuration where lowering was blocked (a link would enter the container): a
    /// PickUp is tried from there, whatever the height rule says.
    lower_blocked_at: Option<[f64; 4]>,
}

/// The scripted backward oracle of SPP.
pub struct SppBackwardOracle {
    forward: SppOracle,
    memory: BTreeMap<usize, BackMemory>,
}

impl SppBackwardOracle {
    /// A backward oracle for the Stretch of SPP.
    pub fn new() -> Result<Self, AgentError> {
        Ok(Self { forward: SppOracle::new()?, memory: BTreeMap::new() })
    }
}

fn radius(half: Vec3) -> f32 {
    half.x.hypot(half.y)
}

/// Whether the object stands (by position) where a reset could have put it, against the
/// container as it stands; the countertop space is inside every split's placement area.
fn object_placed(p: &Privileged, margin: f32) -> bool {
    let upright = (p.object.z - (TABLE_TOP + p.object_half.z)).abs() <= UPRIGHT_TOLERANCE;
    !p.held
        && upright
        && object_start_ok(
            &COUNTERTOP_SPACE,
            [p.object.x, p.object.y],
            [p.container.x, p.container.y],
            radius(p.object_half),
            radius(p.container_half),
            margin,
        )
}

/// The put-down point: the canonical start (the backward goal of FB-RL) where it passes the
/// start test with the aiming margin, else the passing point of a 5 cm grid over the
/// countertop space nearest to it (ties in grid order).
pub fn put_down_target(p: &Privileged) -> [f32; 2] {
    let (ro, rc) = (radius(p.object_half), radius(p.container_half));
    let ok = |at: [f32; 2]| {
        object_start_ok(&COUNTERTOP_SPACE, at, [p.container.x, p.container.y], ro, rc, AIM_MARGIN)
    };
    if ok(CANONICAL_START) {
        return CANONICAL_START;
    }
    let (lo, hi) = (COUNTERTOP_SPACE.min, COUNTERTOP_SPACE.max);
    let steps = |i: usize| ((hi[i] - lo[i]) / GRID).round() as i32;
    let mut best: Option<(f32, [f32; 2])> = None;
    for ix in 0..=steps(0) {
        for iy in 0..=steps(1) {
            let at = [lo[0] + ix as f32 * GRID, lo[1] + iy as f32 * GRID];
            let d = (at[0] - CANONICAL_START[0]).hypot(at[1] - CANONICAL_START[1]);
            if ok(at) && best.is_none_or(|(bd, _)| d < bd) {
                best = Some((d, at));
            }
        }
    }
    best.map_or(CANONICAL_START, |(_, at)| at)
}

/// One step toward the robot's start configuration: up to the start lift first (the hand
/// then clears every object), then yaw, arm and base, then down; RELEASE (nothing held: no
/// effect) once there, while the object settles.
fn go_home(q: &[f64; 4]) -> u32 {
    let half = MOVE_STEP / 2.0;
    if q[LIFT] < START[LIFT] - half {
        return a::plus(LIFT);
    }
    if let Some(step) = SppOracle::horizontal_step(q, &START) {
        return step;
    }
    if q[LIFT] > START[LIFT] + half {
        return a::minus(LIFT);
    }
    a::RELEASE
}

impl SppBackwardOracle {
    fn decide(&self, p: &Privileged, mem: &BackMemory) -> u32 {
        if object_placed(p, 0.0) {
            return go_home(&p.q);
        }
        let blocked_here = mem.lower_blocked_at == Some(p.q);
        if !p.held && blocked_here && mem.forward.failed_pick_at != Some(p.q) {
            // Deep in a container: as low as the robot goes; the grasp may still reach.
            return a::PICK_UP;
        }
        let goal = Vec3::new(mem.target[0], mem.target[1], TABLE_TOP + p.object_half.z);
        let put_down = Privileged { goal_is_container: false, goal, ..*p };
        self.forward.decide(&put_down, &mem.forward)
    }
}

impl Agent for SppBackwardOracle {
    fn name(&self) -> String {
        "backward-oracle".into()
    }

    fn act(&mut self, input: ActInput<'_>) -> Result<Vec<Action>, AgentError> {
        if input.privileged.len() != input.observations.len() {
            return Err(AgentError::Incompatible(
                "the SPP backward oracle needs privileged state (declare uses_privileged_state)"
                    .into(),
            ));
        }
        let mut out = Vec::with_capacity(input.observations.len());
        for (i, v) in input.privileged.iter().enumerate() {
            let p = Privileged::parse(v).ok_or_else(|| {
                AgentError::Incompatible(format!(
                    "the SPP backward oracle needs {PRIVILEGED_LEN} privileged values, got {}",
                    v.len()
                ))
            })?;
            let env = input.envs[i];
            let mut mem = match self.memory.get(&env) {
                Some(m) if !input.phase_start[i] => *m,
                _ => BackMemory {
                    forward: Memory::default(),
                    target: put_down_target(&p),
                    last_q: None,
                    lower_blocked_at: None,
                },
            };
            if mem.forward.last == Some(a::PICK_UP) && !p.held {
                mem.forward.failed_pick_at = Some(p.q);
            }
            if mem.forward.last == Some(a::minus(LIFT)) && mem.last_q == Some(p.q) {
                mem.lower_blocked_at = Some(p.q);
            }
            mem.last_q = Some(p.q);
            let action = self.decide(&p, &mem);
            mem.forward.last = Some(action);
            self.memory.insert(env, mem);
            out.push(Action::Discrete(action));
        }
        Ok(out)
    }

    fn uses_privileged_state(&self) -> bool {
        true
    }
}
