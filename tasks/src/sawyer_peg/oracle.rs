//! The scripted Sawyer-Peg oracle: reads privileged state and acts through the same 4 x 7
//! discretised actions an agent has. It hovers over the peg's centre with the fingers open,
//! lowers, closes (the grasp forms when both closing fingers stop on the peg), lifts the peg to the hole's
//! height and line, and pushes it in along -x; point goals are reached by carrying the peg
//! head to the point above the table.

use std::collections::BTreeMap;

use glam::Vec3;
use spp_benchmark::{ActInput, Action, Agent, AgentError};

use super::layout::{HAND_MIN, MOVE_SCALE};
use super::motion::nearest_bin;
use super::privileged::{self, Privileged};

/// Horizontal error at which the hand starts lowering onto the peg.
const ALIGN_XY: f32 = 0.004;
/// Height of the tool centre while travelling to the peg (the open fingers clear it).
pub(super) const HOVER_Z: f32 = 0.1;
/// Tool centre height over the peg's centre at which the fingers close.
const GRASP_ABOVE_CENTRE: f32 = 0.025;
/// A finger opening below this after closing means the fingers closed on nothing (a held
/// peg keeps them 1.5 cm open).
const CLOSED_EMPTY: f32 = 0.005;
/// The peg head's line (y, z) error at which the peg may enter the hole.
const ALIGN_HOLE: f32 = 0.003;
/// How far in front of the face the head waits until it is on the hole's line.
pub(super) const STANDOFF: f32 = 0.04;
/// The peg head's least height while carried to a point goal.
pub(super) const CARRY_Z: f32 = 0.06;

/// What the oracle remembers of one env within a phase.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct Memory {
    /// Consecutive closes that shut the fingers without grasping.
    pub failed_closes: u32,
    /// Whether the last action closed the fingers without holding.
    pub closing: bool,
}

impl Memory {
    /// Counts a close that shut on nothing (cleared while holding or high above the table).
    pub fn see(&mut self, p: &Privileged) {
        if p.held || p.tcp.z >= HOVER_Z - 0.011 {
            self.failed_closes = 0;
        } else if missed_close(p, self.closing) {
            self.failed_closes += 1;
        }
    }

    /// Remembers whether `action` closes the fingers on nothing held.
    pub fn acted(&mut self, p: &Privileged, action: &[u32; 4]) {
        self.closing = !p.held && action[3] == nearest_bin(1.0);
    }
}

/// The scripted oracle of Sawyer-Peg.
#[derive(Default)]
pub struct SawyerPegOracle {
    memory: BTreeMap<usize, Memory>,
}

impl SawyerPegOracle {
    /// A new oracle.
    pub fn new() -> Self {
        Self::default()
    }
}

/// The action moving the tool centre by `delta` (m, clipped to one step per axis) with
/// gripper value `grip` (-1 open, 1 closed).
pub(super) fn act(delta: Vec3, grip: f32) -> [u32; 4] {
    let b = |v: f32| nearest_bin(v / MOVE_SCALE);
    [b(delta.x), b(delta.y), b(delta.z), nearest_bin(grip)]
}

/// The action that brings the open hand over the loose peg's centre, lowers it and closes;
/// after `failed_closes` closes that shut on nothing it opens and goes back up first.
pub(super) fn reach_and_close(p: &Privileged, failed_closes: u32) -> [u32; 4] {
    let grasp_z = (p.peg.z + GRASP_ABOVE_CENTRE).max(HAND_MIN[2]);
    let to_peg = p.peg - p.tcp;
    let xy = to_peg.truncate().length();
    if failed_closes > 0 && p.tcp.z < HOVER_Z - 0.01 {
        // A close that missed: open and go back up before trying again.
        return act(Vec3::new(0.0, 0.0, HOVER_Z - p.tcp.z), -1.0);
    }
    if xy > ALIGN_XY {
        // Travel high while far, correcting height only once nearly above the peg.
        let dz = if xy > 0.03 { HOVER_Z - p.tcp.z } else { 0.0 };
        return act(Vec3::new(to_peg.x, to_peg.y, dz), -1.0);
    }
    if p.tcp.z > grasp_z + 0.002 {
        return act(Vec3::new(to_peg.x, to_peg.y, grasp_z - p.tcp.z), -1.0);
    }
    act(Vec3::ZERO, 1.0)
}

/// Whether a close that shut the fingers on nothing just happened (the oracle's and the
/// adversary's miss counter).
pub(super) fn missed_close(p: &Privileged, closing: bool) -> bool {
    closing && !p.held && p.tcp.z < HOVER_Z - 0.011 && p.opening < CLOSED_EMPTY
}

fn decide(p: &Privileged, mem: &Memory) -> [u32; 4] {
    if !p.held {
        return reach_and_close(p, mem.failed_closes);
    }
    let want_head = if p.insertion {
        let outside = p.head.x > p.face_x + 0.005;
        let off_line =
            (p.head.y - p.goal.y).abs() > ALIGN_HOLE || (p.head.z - p.goal.z).abs() > ALIGN_HOLE;
        if outside && off_line {
            // Get on the hole's line in front of the face, then go in.
            Vec3::new(p.face_x + STANDOFF, p.goal.y, p.goal.z)
        } else {
            p.goal
        }
    } else {
        let far = (p.goal - p.head).truncate().length() > 0.02;
        let z = if far { p.goal.z.max(CARRY_Z) } else { p.goal.z };
        Vec3::new(p.goal.x, p.goal.y, z)
    };
    let mut delta = want_head - p.head;
    if p.insertion && p.head.x > p.face_x + STANDOFF && delta.x > 0.0 {
        delta.x = 0.0;
    }
    act(delta, 1.0)
}

/// The batched `act` of a Sawyer-Peg scripted agent: each env's privileged record and memory
/// (cleared at a phase start, updated around `decide`), one action per env. `who` names the
/// agent in errors.
pub(super) fn act_per_env(
    memory: &mut BTreeMap<usize, Memory>,
    input: &ActInput<'_>,
    who: &str,
    decide: fn(&Privileged, &Memory) -> [u32; 4],
) -> Result<Vec<Action>, AgentError> {
    let records = privileged::records(input.privileged, input.observations.len(), who)?;
    let mut out = Vec::with_capacity(records.len());
    for (i, p) in records.into_iter().enumerate() {
        let env = input.envs[i];
        let mut mem = if input.phase_start[i] {
            Memory::default()
        } else {
            memory.get(&env).copied().unwrap_or_default()
        };
        mem.see(&p);
        let a = decide(&p, &mem);
        mem.acted(&p, &a);
        memory.insert(env, mem);
        out.push(Action::MultiDiscrete(a.to_vec()));
    }
    Ok(out)
}

impl Agent for SawyerPegOracle {
    fn name(&self) -> String {
        "oracle".into()
    }

    fn act(&mut self, input: ActInput<'_>) -> Result<Vec<Action>, AgentError> {
        act_per_env(&mut self.memory, &input, "oracle", decide)
    }

    fn uses_privileged_state(&self) -> bool {
        true
    }
}
