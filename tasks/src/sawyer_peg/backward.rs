//! The scripted Sawyer-Peg backward oracle: pulls the peg out of the hole along the hole's
//! line, carries it to the centre of the spawn area, lays it down along x and takes the hand
//! back to its start, through the same 4 x 7 actions (DESIGN "Backward oracles"). Success is
//! the task's own start-state test, [`SawyerPegTask::at_start_state`](super::world::SawyerPegTask).

use std::collections::BTreeMap;

use glam::Vec3;
use spp_benchmark::{ActInput, Action, Agent, AgentError};

use super::layout::{BACKWARD_HEAD, HAND_START, PEG_HALF};
use super::oracle::{act, act_per_env, reach_and_close, Memory, CARRY_Z, STANDOFF};
use super::privileged::Privileged;
use super::recipe::BoxLayout;
use super::start_test::peg_lies_at_start;

/// The peg spawn ranges every split shares (x, y of the peg's centre; `splits/sawyer-peg`).
const SPAWN_X: [f32; 2] = [0.0, 0.2];
/// See [`SPAWN_X`].
const SPAWN_Y: [f32; 2] = [0.5, 0.7];
/// The head is let go this high above lying flat (it drops onto the table).
const DROP: f32 = 0.005;
/// The head's distance from its put-down point at which the fingers open.
const RELEASE_WITHIN: f32 = 0.004;
/// The head is in or at the hole while this close to the box's face (and in front of it).
const NEAR_FACE_Y: f32 = 0.15;

/// The scripted backward oracle of Sawyer-Peg.
#[derive(Default)]
pub struct SawyerPegBackwardOracle {
    memory: BTreeMap<usize, Memory>,
}

impl SawyerPegBackwardOracle {
    /// A new backward oracle.
    pub fn new() -> Self {
        Self::default()
    }
}

fn layout_of(p: &Privileged) -> BoxLayout {
    BoxLayout { at: p.box_at.into(), hole: [0.0, 0.0] }
}

fn decide(p: &Privileged, mem: &Memory) -> [u32; 4] {
    if !p.held {
        if peg_lies_at_start(p.peg, p.head, SPAWN_X, SPAWN_Y, &layout_of(p), 0.0) {
            // Hand home: straight up first (clear of the peg), then across, fingers open.
            let to_home = Vec3::from(HAND_START) - p.tcp;
            let up_first = to_home.z > 0.005;
            let delta = if up_first { Vec3::new(0.0, 0.0, to_home.z) } else { to_home };
            return act(delta, -1.0);
        }
        return reach_and_close(p, mem.failed_closes);
    }
    let in_hole = p.head.x < p.face_x + STANDOFF && (p.head.y - p.box_at.y).abs() < NEAR_FACE_Y;
    if in_hole {
        // Out along the hole's line before any other move.
        return act(Vec3::new(STANDOFF, 0.0, 0.0), 1.0);
    }
    let target = Vec3::new(BACKWARD_HEAD[0], BACKWARD_HEAD[1], PEG_HALF[2] + DROP);
    let to_target = target - p.head;
    if to_target.length() <= RELEASE_WITHIN {
        return act(Vec3::ZERO, -1.0);
    }
    let far = to_target.truncate().length() > 0.02;
    let z = if far { target.z.max(CARRY_Z) } else { target.z };
    act(Vec3::new(target.x, target.y, z) - p.head, 1.0)
}

impl Agent for SawyerPegBackwardOracle {
    fn name(&self) -> String {
        "backward-oracle".into()
    }

    fn act(&mut self, input: ActInput<'_>) -> Result<Vec<Action>, AgentError> {
        act_per_env(&mut self.memory, &input, "backward oracle", decide)
    }

    fn uses_privileged_state(&self) -> bool {
        true
    }
}
