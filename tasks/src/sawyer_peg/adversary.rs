//! The Sawyer-Peg adversary: a privileged, scripted stress test of the physics, not a policy.
//! It reads the peg and the box from privileged state and, attack after attack (100 steps
//! each, drawn from the env's seeded stream), presses the loose peg down into the table with
//! open or closed fingers at points along and across it, grasps the peg and presses it into
//! the table while sliding, rams the held peg into the box's face (off the hole's line), top
//! and sides, and shoves the loose peg along the table into the box with closed fingers.
//! `spp-bench run --task sawyer-peg --agent adversary --regime agent` counts the faults and
//! repairs this provokes; the target is none of either.

use std::collections::BTreeMap;

use glam::{Vec2, Vec3};
use rand::Rng;
use spp_benchmark::{ActInput, Action, Agent, AgentError, StreamRng};

use super::layout::{BOX_HALF, HAND_MIN, TABLE_TOP};
use super::oracle::{act, missed_close, reach_and_close};
use super::privileged::{self, Privileged};

/// Steps of one attack.
pub const ATTACK_STEPS: u32 = 100;
/// Height of the tool centre while travelling between attacks.
const TRAVEL_Z: f32 = 0.12;
/// Horizontal error at which an attack starts pressing.
const ALIGN: f32 = 0.005;

/// One scripted way of pressing on the peg.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Attack {
    /// The fingers (gripper value `grip`) pressed down on the loose peg at `offset` from its
    /// centre (along x, across y).
    PressLoose { offset: Vec2, grip: f32 },
    /// The held peg pressed down into the table while sliding along `slide` (a unit vector).
    PressHeld { slide: Vec2 },
    /// The held peg's head driven to `at`, a point inside the box (its face off the hole's
    /// line, its top, or a side).
    RamBox { at: Vec3 },
    /// The loose peg shoved with closed fingers at table height from `side` of it (a unit
    /// vector) toward the box and on.
    Shove { side: Vec2 },
}

impl Attack {
    /// A new attack drawn from `rng` for the world `p` describes.
    fn draw(p: &Privileged, rng: &mut StreamRng) -> Self {
        let box_top = TABLE_TOP + 2.0 * BOX_HALF[2];
        match rng.random_range(0..4) {
            0 => Attack::PressLoose {
                offset: Vec2::new(rng.random_range(-0.09..0.09), rng.random_range(-0.035..0.035)),
                grip: if rng.random_bool(0.5) { 1.0 } else { -1.0 },
            },
            1 => {
                let a = rng.random_range(0.0..std::f32::consts::TAU);
                Attack::PressHeld { slide: Vec2::from_angle(a) }
            }
            2 => {
                let (bx, by) = (p.box_at.x, p.box_at.y);
                let at = match rng.random_range(0..4) {
                    // The face, above, below or beside the hole.
                    0 => Vec3::new(
                        p.face_x - 0.02,
                        by + rng.random_range(-0.1..0.1),
                        rng.random_range(0.03..box_top - 0.02),
                    ),
                    1 => Vec3::new(bx, by + rng.random_range(-0.08..0.08), box_top - 0.03),
                    2 => Vec3::new(bx, by - BOX_HALF[1] + 0.02, rng.random_range(0.03..0.2)),
                    _ => Vec3::new(bx, by + BOX_HALF[1] - 0.02, rng.random_range(0.03..0.2)),
                };
                Attack::RamBox { at }
            }
            _ => {
                let to_box = (p.box_at - p.peg.truncate()).normalize_or(Vec2::X);
                let turn = rng.random_range(-0.6..0.6);
                Attack::Shove { side: -Vec2::from_angle(turn).rotate(to_box) }
            }
        }
    }

    /// The action of this attack at `p`, `missed` closes into it.
    fn action(&self, p: &Privileged, missed: u32) -> [u32; 4] {
        match *self {
            Attack::PressLoose { offset, grip } => {
                let over = p.peg.truncate() + offset;
                let d = over - p.tcp.truncate();
                if d.length() > ALIGN {
                    return act(d.extend(TRAVEL_Z - p.tcp.z), grip);
                }
                act(Vec3::new(d.x, d.y, -1.0), grip)
            }
            Attack::PressHeld { slide } if p.held => act((slide * 0.01).extend(-1.0), 1.0),
            Attack::RamBox { at } if p.held => {
                let d = at - p.head;
                // Lift over the box's height before heading for its top.
                let high = (at.z - p.head.z).max(0.0) > 0.0 && d.truncate().length() > 0.05;
                let dz = if high { (at.z + 0.03 - p.head.z).max(0.0) } else { d.z };
                act(Vec3::new(d.x, d.y, dz) * 10.0, 1.0)
            }
            Attack::PressHeld { .. } | Attack::RamBox { .. } => reach_and_close(p, missed),
            Attack::Shove { side } => {
                let start = p.peg.truncate() + side * 0.14;
                let low = HAND_MIN[2];
                let d = start - p.tcp.truncate();
                if p.tcp.z > low + 0.01 && d.length() > ALIGN {
                    // Go behind the peg high, then down to the table.
                    return act(d.extend(TRAVEL_Z - p.tcp.z), 1.0);
                }
                if p.tcp.z > low + 0.002 {
                    return act(Vec3::new(d.x, d.y, low - p.tcp.z), 1.0);
                }
                act((-side).extend(0.0), 1.0)
            }
        }
    }
}

/// What the adversary remembers of one env.
#[derive(Clone, Copy, Debug)]
struct Memory {
    attack: Attack,
    steps: u32,
    missed: u32,
    closing: bool,
}

/// The scripted Sawyer-Peg adversary (privileged).
#[derive(Default)]
pub struct SawyerPegAdversary {
    memory: BTreeMap<usize, Memory>,
}

impl SawyerPegAdversary {
    /// A new adversary.
    pub fn new() -> Self {
        Self::default()
    }
}

impl Agent for SawyerPegAdversary {
    fn name(&self) -> String {
        "adversary".into()
    }

    fn act(&mut self, input: ActInput<'_>) -> Result<Vec<Action>, AgentError> {
        let records = privileged::records(input.privileged, input.observations.len(), "adversary")?;
        let mut out = Vec::with_capacity(records.len());
        for (i, p) in records.into_iter().enumerate() {
            let env = input.envs[i];
            let rng = &mut input.rngs[i];
            let mut mem = match self.memory.get(&env) {
                Some(m) if !input.phase_start[i] && m.steps < ATTACK_STEPS => *m,
                _ => Memory { attack: Attack::draw(&p, rng), steps: 0, missed: 0, closing: false },
            };
            if missed_close(&p, mem.closing) {
                mem.missed += 1;
            } else if p.held {
                mem.missed = 0;
            }
            let a = mem.attack.action(&p, mem.missed);
            // Between attacks the held peg is let go of, so the next one starts loose.
            let a = if mem.steps + 1 == ATTACK_STEPS { [3, 3, 6, 0] } else { a };
            mem.closing = !p.held && a[3] == 6;
            mem.steps += 1;
            self.memory.insert(env, mem);
            out.push(Action::MultiDiscrete(a.to_vec()));
        }
        Ok(out)
    }

    fn uses_privileged_state(&self) -> bool {
        true
    }
}
