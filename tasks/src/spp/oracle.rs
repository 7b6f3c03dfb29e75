//! The scripted SPP oracle: reads privileged state and picks and places through the same ten
//! actions an agent has (no teleporting). It plans on the action grid: for every reachable
//! wrist yaw it finds the base and arm steps that put the hand (or the held object) nearest
//! the target, moves there at a safe travel height, then lowers and grasps or releases.

use std::collections::BTreeMap;

use glam::{Quat, Vec3};
use nalgebra::Isometry3;
use spp_benchmark::{ActInput, Action, Agent, AgentError};

use super::layout::TABLE_TOP;
use super::motion::{ARM, BASE, LIFT, MOVE_STEP, YAW, YAW_STEP};
use super::oracle_view::{Privileged, PRIVILEGED_LEN};
use super::world::Kinematics;

/// Lowest hand height for horizontal travel (clears every container and object).
pub(super) const TRAVEL_Z: f32 = TABLE_TOP + 0.22;
/// The palm's bottom lies this far below the grasp centre.
const PALM_BELOW: f32 = 0.02;
/// Yaw steps searched on each side of the current yaw.
const YAW_SEARCH: i32 = 30;

/// Action indices.
pub(super) mod a {
    pub const fn plus(dof: usize) -> u32 {
        (dof * 2) as u32
    }
    pub const fn minus(dof: usize) -> u32 {
        (dof * 2 + 1) as u32
    }
    pub const PICK_UP: u32 = 8;
    pub const RELEASE: u32 = 9;
}

/// What the oracle remembers of one env within a phase.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct Memory {
    /// The configuration of a PickUp that did not grasp.
    pub failed_pick_at: Option<[f64; 4]>,
    /// The last action.
    pub last: Option<u32>,
}

/// The scripted oracle of SPP.
pub struct SppOracle {
    kin: Kinematics,
    base: Isometry3<f64>,
    memory: BTreeMap<usize, Memory>,
}

impl SppOracle {
    /// An oracle for the Stretch of SPP.
    pub fn new() -> Result<Self, AgentError> {
        let kin = Kinematics::stretch().map_err(|e| AgentError::Incompatible(e.to_string()))?;
        let base = Isometry3::translation(0.0, 0.0, 0.002);
        Ok(Self { kin, base, memory: BTreeMap::new() })
    }

    pub(super) fn hand(&self, q: &[f64; 4]) -> Vec3 {
        let t = self.kin.model.link_poses(&self.base, q)[self.kin.grasp].translation.vector;
        Vec3::new(t.x as f32, t.y as f32, t.z as f32)
    }

    /// The grid configuration nearest `target` for the point `hand + offset` (the offset turns
    /// with the wrist), searching yaw and rounding base, arm and (when `use_z`) lift onto
    /// their 5 cm grids; returns it with its error.
    fn plan(&self, q: &[f64; 4], offset: Vec3, target: Vec3, use_z: bool) -> ([f64; 4], f32) {
        let lim = &self.kin.limits;
        let snap = |cur: f64, want: f64, (lo, hi): (f64, f64), step: f64| {
            let k = ((want - cur) / step).round();
            let v = cur + k * step;
            if v < lo - 1e-9 {
                cur + ((lo - cur) / step).ceil() * step
            } else if v > hi + 1e-9 {
                cur + ((hi - cur) / step).floor() * step
            } else {
                v
            }
        };
        let mut best = (*q, f32::INFINITY);
        let mut best_score = f32::INFINITY;
        for k in -YAW_SEARCH..=YAW_SEARCH {
            let yaw = q[YAW] + f64::from(k) * YAW_STEP;
            if yaw < lim[YAW].0 - 1e-9 || yaw > lim[YAW].1 + 1e-9 {
                continue;
            }
            let h0 = self.hand(&[0.0, 0.0, 0.0, yaw]);
            let turned = Quat::from_rotation_z((yaw - q[YAW]) as f32) * offset;
            let want = target - h0 - turned;
            let base = snap(q[BASE], f64::from(want.x), lim[BASE], MOVE_STEP);
            let arm = snap(q[ARM], f64::from(-want.y), lim[ARM], MOVE_STEP);
            let lift = if use_z {
                snap(q[LIFT], f64::from(want.z), lim[LIFT], MOVE_STEP)
            } else {
                q[LIFT]
            };
            let cand = [base, lift, arm, yaw];
            let p = self.hand(&cand) + turned;
            let d = if use_z { p.distance(target) } else { (p - target).truncate().length() };
            let steps = (0..4)
                .map(|i| {
                    ((cand[i] - q[i]).abs() / if i == YAW { YAW_STEP } else { MOVE_STEP }).round()
                })
                .sum::<f64>() as f32;
            let score = d + 0.0005 * steps;
            if score < best_score {
                best_score = score;
                best = (cand, d);
            }
        }
        best
    }

    /// One step toward configuration `goal` horizontally (yaw, then arm, then base).
    pub(super) fn horizontal_step(q: &[f64; 4], goal: &[f64; 4]) -> Option<u32> {
        for (dof, step) in [(YAW, YAW_STEP), (ARM, MOVE_STEP), (BASE, MOVE_STEP)] {
            let d = goal[dof] - q[dof];
            if d.abs() > step / 2.0 {
                return Some(if d > 0.0 { a::plus(dof) } else { a::minus(dof) });
            }
        }
        None
    }

    pub(super) fn decide(&self, p: &Privileged, mem: &Memory) -> u32 {
        let q = p.q;
        let hand = self.hand(&q);
        let container_top = p.container.z + p.container_half.z;
        if !p.held {
            let (goal, _) = self.plan(&q, Vec3::ZERO, p.object, false);
            if let Some(step) = Self::horizontal_step(&q, &goal) {
                return if hand.z < TRAVEL_Z - 1e-3 { a::plus(LIFT) } else { step };
            }
            let top = p.object.z + p.object_half.z;
            let failed_here = mem.failed_pick_at == Some(q);
            if failed_here || hand.z - MOVE_STEP as f32 - PALM_BELOW > top + 0.003 {
                return a::minus(LIFT);
            }
            return a::PICK_UP;
        }
        let offset = p.object - hand;
        let bottom = p.object.z - p.object_half.z;
        let safe = hand.z >= TRAVEL_Z - 1e-3 && bottom >= container_top + 0.03;
        if p.goal_is_container {
            let target = Vec3::new(p.container.x, p.container.y, 0.0);
            let (goal, _) = self.plan(&q, offset, target, false);
            if let Some(step) = Self::horizontal_step(&q, &goal) {
                return if safe { step } else { a::plus(LIFT) };
            }
            if bottom - MOVE_STEP as f32 > container_top + 0.01 {
                return a::minus(LIFT);
            }
            return a::RELEASE;
        }
        let (goal, _) = self.plan(&q, offset, p.goal, true);
        if let Some(step) = Self::horizontal_step(&q, &goal) {
            return if safe { step } else { a::plus(LIFT) };
        }
        let on_table = p.goal.z < TABLE_TOP + p.object_half.z + 0.02;
        if goal[LIFT] > q[LIFT] + MOVE_STEP / 2.0 {
            return a::plus(LIFT);
        }
        if goal[LIFT] < q[LIFT] - MOVE_STEP / 2.0 && bottom - MOVE_STEP as f32 > TABLE_TOP + 0.003 {
            return a::minus(LIFT);
        }
        if on_table {
            return a::RELEASE;
        }
        // The grid cannot get closer: nudge the wrist (the point goal tolerance is 5 cm, so
        // this is rare).
        if mem.last == Some(a::plus(YAW)) {
            a::minus(YAW)
        } else {
            a::plus(YAW)
        }
    }
}

impl Agent for SppOracle {
    fn name(&self) -> String {
        "oracle".into()
    }

    fn act(&mut self, input: ActInput<'_>) -> Result<Vec<Action>, AgentError> {
        if input.privileged.len() != input.observations.len() {
            return Err(AgentError::Incompatible(
                "the SPP oracle needs privileged state (declare uses_privileged_state)".into(),
            ));
        }
        let mut out = Vec::with_capacity(input.observations.len());
        for (i, v) in input.privileged.iter().enumerate() {
            let p = Privileged::parse(v).ok_or_else(|| {
                AgentError::Incompatible(format!(
                    "the SPP oracle needs {PRIVILEGED_LEN} privileged values, got {}",
                    v.len()
                ))
            })?;
            let env = input.envs[i];
            let mut mem = if input.phase_start[i] {
                Memory::default()
            } else {
                self.memory.get(&env).copied().unwrap_or_default()
            };
            if mem.last == Some(a::PICK_UP) && !p.held {
                mem.failed_pick_at = Some(p.q);
            }
            let action = self.decide(&p, &mem);
            mem.last = Some(action);
            self.memory.insert(env, mem);
            out.push(Action::Discrete(action));
        }
        Ok(out)
    }

    fn uses_privileged_state(&self) -> bool {
        true
    }
}
