//! The ten SPP actions: base, lift, arm and wrist moves that are blocked by joint limits and
//! static geometry, the magic-grasp PickUp and the settling Release.

use nalgebra::Isometry3;
use rapier3d::math::Pose;

pub use super::action_space::ACTION_NAMES;
use super::world::SppTask;
use crate::sim::robot::to_pose;
use crate::sim::{BodyKind, GuardEvent};

/// Base and arm step (metres).
pub const MOVE_STEP: f64 = 0.05;
/// Wrist yaw step (radians): 2 degrees.
pub const YAW_STEP: f64 = 2.0 * std::f64::consts::PI / 180.0;
/// PickUp reaches an object within this distance of the gripper (palm or fingers).
pub const GRASP_RADIUS: f32 = 0.06;
/// Release simulates at most this many control steps for the object to come to rest.
pub const RELEASE_SETTLE_STEPS: u32 = 60;
/// Speed below which a body counts as at rest (m/s).
pub const REST_SPEED: f32 = 0.02;

/// Configuration indices: base x, lift, arm extension, wrist yaw.
pub const BASE: usize = 0;
/// Lift.
pub const LIFT: usize = 1;
/// Arm extension.
pub const ARM: usize = 2;
/// Wrist yaw.
pub const YAW: usize = 3;

/// One decoded action.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Act {
    /// Change configuration entry `dof` by `delta`.
    Move {
        /// Index into the configuration.
        dof: usize,
        /// Change.
        delta: f64,
    },
    /// Grasp the target object if it is within reach.
    PickUp,
    /// Drop the held object and let it come to rest.
    Release,
}

/// Decodes action index `a` (validated by the caller).
pub fn decode(a: u32) -> Act {
    let moves = [(BASE, MOVE_STEP), (LIFT, MOVE_STEP), (ARM, MOVE_STEP), (YAW, YAW_STEP)];
    match a {
        8 => Act::PickUp,
        9 => Act::Release,
        _ => {
            let (dof, step) = moves[(a / 2) as usize];
            Act::Move { dof, delta: if a.is_multiple_of(2) { step } else { -step } }
        }
    }
}

/// What an action did to the world besides the configuration.
#[derive(Debug, Default)]
pub struct Effect {
    /// The action was blocked or had nothing to act on.
    pub failed: bool,
    /// The object was grasped by this action.
    pub picked: bool,
    /// Guard events of the physics steps taken.
    pub events: Vec<GuardEvent>,
}

impl SppTask {
    /// Applies `act`, stepping the physics (one control step; Release until the object rests).
    pub(super) fn apply(&mut self, act: Act) -> Effect {
        let mut effect = Effect::default();
        match act {
            Act::Move { dof, delta } => {
                let mut q = self.state.q;
                q[dof] += delta;
                if self.blocked(&q, dof == LIFT && delta < 0.0) {
                    effect.failed = true;
                } else {
                    self.set_configuration(q);
                }
                effect.events = self.room.physics.step();
            }
            Act::PickUp => {
                if self.state.held.is_some() || !self.in_reach() {
                    effect.failed = true;
                } else {
                    let grasp = to_pose(&self.links[self.kin.grasp]);
                    let rel = grasp.inverse() * self.room.physics.pose(self.room.object);
                    self.room.physics.set_kind(self.room.object, BodyKind::Kinematic);
                    self.state.held = Some(rel);
                    effect.picked = true;
                }
                effect.events = self.room.physics.step();
            }
            Act::Release => {
                if self.state.held.take().is_none() {
                    effect.failed = true;
                    effect.events = self.room.physics.step();
                } else {
                    let p = &mut self.room.physics;
                    p.set_kind(self.room.object, BodyKind::Dynamic);
                    p.set_velocity(self.room.object, Default::default(), Default::default());
                    // Events of the settling steps are kept: a body rapier quarantined there
                    // is finite again by the end, and a guard check then would miss the fault.
                    let settled = p.settle_guarded(REST_SPEED, RELEASE_SETTLE_STEPS);
                    effect.events = settled.events;
                    for e in p.guard() {
                        if !effect.events.iter().any(|x| x.body() == e.body()) {
                            effect.events.push(e);
                        }
                    }
                }
            }
        }
        effect
    }

    /// Whether the target object is within [`GRASP_RADIUS`] of the gripper's palm or fingers.
    pub(super) fn in_reach(&self) -> bool {
        self.kin
            .gripper_links
            .iter()
            .filter_map(|&l| self.room.robot.links[l])
            .any(|b| self.room.physics.distance_between(b, self.room.object) <= GRASP_RADIUS)
    }

    /// Whether configuration `q` breaks a joint limit or puts a link (or the held object) into
    /// static geometry; `lowering` also counts loose props (an object cannot be pressed
    /// into the table).
    fn blocked(&self, q: &[f64; 4], lowering: bool) -> bool {
        if q.iter().zip(&self.kin.limits).any(|(v, (lo, hi))| *v < lo - 1e-9 || *v > hi + 1e-9) {
            return true;
        }
        let poses = self.kin.model.link_poses(&self.room.robot.base, q);
        let others = self.room.obstacles(lowering, self.state.held.is_some());
        if let Some(rel) = self.state.held {
            let at = held_pose(&poses[self.kin.grasp], rel);
            if self.room.physics.would_overlap(self.room.object, at, others) {
                return true;
            }
        }
        self.room.robot.links.iter().zip(&poses).any(|(body, pose)| {
            body.is_some_and(|b| self.room.physics.would_overlap(b, to_pose(pose), others))
        })
    }

    /// Drives the robot (and the held object) toward configuration `q` over the next step.
    pub(super) fn set_configuration(&mut self, q: [f64; 4]) {
        self.state.q = q;
        self.links = self.kin.model.link_poses(&self.room.robot.base, &q);
        self.room.robot.drive(&mut self.room.physics, &self.kin.model, &q);
        if let Some(rel) = self.state.held {
            let at = held_pose(&self.links[self.kin.grasp], rel);
            self.room.physics.set_kinematic_target(self.room.object, at);
        }
    }
}

/// The held object's pose for a grasp frame and the grasp-relative pose.
fn held_pose(grasp: &Isometry3<f64>, rel: Pose) -> Pose {
    to_pose(grasp) * rel
}
