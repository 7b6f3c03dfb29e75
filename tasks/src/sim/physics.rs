//! The rapier world of one env: bodies, a fixed control step with substeps, queries, a guard
//! against invalid states, `settle`, and bit-identical snapshot / restore.

use glam::Vec3;
use rapier3d::prelude::*;
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};
use thiserror::Error;

use super::shapes::Shape;

pub use super::body_spec::{BodyKind, BodySpec};
pub use super::guard::GuardEvent;

/// Stable handle of a body of a [`Physics`] world.
pub type BodyId = RigidBodyHandle;

/// Settings of a world.
#[derive(Clone, Debug, PartialEq)]
pub struct PhysicsConfig {
    /// Seconds per control step (one env step).
    pub control_dt: f32,
    /// Physics substeps per control step.
    pub substeps: u32,
    /// Solver iterations per substep.
    pub solver_iterations: usize,
    /// Gravity.
    pub gravity: Vec3,
    /// Bodies whose centre leaves this box have escaped the scene.
    pub bounds: (Vec3, Vec3),
    /// Whether rapier may recycle a contact pair's features while the pair moves less than
    /// 5 cm (its default, fast): off where a body slides past sharp edges within that, whose
    /// stale contact normals would push it back (a peg entering a hole).
    pub contact_recycling: bool,
}

impl Default for PhysicsConfig {
    fn default() -> Self {
        Self {
            control_dt: 1.0 / 20.0,
            substeps: 3,
            solver_iterations: 4,
            gravity: Vec3::new(0.0, 0.0, -9.81),
            bounds: (Vec3::splat(-20.0), Vec3::splat(20.0)),
            contact_recycling: true,
        }
    }
}

/// The complete simulation state: everything stepping reads, so cloning it is a snapshot.
#[derive(Clone, Serialize, Deserialize)]
pub struct PhysicsState {
    pub(super) islands: IslandManager,
    pub(super) broad_phase: DefaultBroadPhase,
    pub(super) narrow_phase: NarrowPhase,
    pub(super) bodies: RigidBodySet,
    pub(super) colliders: ColliderSet,
    pub(super) impulse_joints: ImpulseJointSet,
    multibody_joints: MultibodyJointSet,
    soft_bodies: SoftBodySet,
    ccd_solver: CCDSolver,
    params: IntegrationParameters,
    gravity: Vec3,
    steps: u64,
}

/// A malformed snapshot.
#[derive(Debug, Error)]
#[error("physics snapshot: {0}")]
pub struct SnapshotError(pub(super) String);

/// A rapier world with a fixed control step.
pub struct Physics {
    pub(super) state: PhysicsState,
    pipeline: PhysicsPipeline,
    config: PhysicsConfig,
    /// Every body's shapes as added (bodies are never removed), for rendering.
    shapes: Vec<(BodyId, Shape, Pose, u32)>,
}

impl Physics {
    /// An empty world.
    pub fn new(config: PhysicsConfig) -> Self {
        let params = IntegrationParameters {
            dt: config.control_dt / config.substeps.max(1) as f32,
            num_solver_iterations: config.solver_iterations.max(1),
            contact_recycling: config.contact_recycling,
            ..Default::default()
        };
        Self {
            state: PhysicsState {
                islands: IslandManager::new(),
                broad_phase: DefaultBroadPhase::default(),
                narrow_phase: NarrowPhase::new(),
                bodies: RigidBodySet::new(),
                colliders: ColliderSet::new(),
                impulse_joints: ImpulseJointSet::new(),
                multibody_joints: MultibodyJointSet::new(),
                soft_bodies: SoftBodySet::new(),
                ccd_solver: CCDSolver::new(),
                params,
                gravity: config.gravity,
                steps: 0,
            },
            pipeline: PhysicsPipeline::new(),
            config,
            shapes: Vec::new(),
        }
    }

    /// The world's settings.
    pub fn config(&self) -> &PhysicsConfig {
        &self.config
    }

    /// Adds a body with its colliders.
    pub fn add(&mut self, spec: &BodySpec) -> BodyId {
        let builder = match spec.kind {
            BodyKind::Fixed => RigidBodyBuilder::fixed(),
            BodyKind::Dynamic => RigidBodyBuilder::dynamic(),
            BodyKind::Kinematic => RigidBodyBuilder::kinematic_position_based(),
        };
        let body = builder
            .pose(spec.pose)
            .linear_damping(spec.damping.0)
            .angular_damping(spec.damping.1)
            .ccd_enabled(spec.ccd)
            .user_data(u128::from(spec.tag))
            .build();
        let s = &mut self.state;
        let handle = s.bodies.insert(body);
        for (shape, local) in &spec.shapes {
            let collider = ColliderBuilder::new(shape.to_shared())
                .position(*local)
                .density(spec.density)
                .friction(spec.friction)
                .restitution(spec.restitution)
                .sensor(spec.sensor)
                .user_data(u128::from(spec.tag))
                .build();
            s.colliders.insert_with_parent(collider, handle, &mut s.bodies);
            if !spec.sensor {
                self.shapes.push((handle, *shape, *local, spec.tag));
            }
        }
        handle
    }

    /// A body's pose.
    pub fn pose(&self, body: BodyId) -> Pose {
        *self.state.bodies[body].position()
    }

    /// A body's tag.
    pub fn tag(&self, body: BodyId) -> u32 {
        self.state.bodies[body].user_data as u32
    }

    /// A body's linear and angular velocity.
    pub fn velocity(&self, body: BodyId) -> (Vec3, Vec3) {
        let b = &self.state.bodies[body];
        (b.linvel(), b.angvel())
    }

    /// Sets the pose a kinematic body reaches at the end of the next control step.
    pub fn set_kinematic_target(&mut self, body: BodyId, pose: Pose) {
        self.state.bodies[body].set_next_kinematic_position(pose);
    }

    /// Teleports a body (resets and grasps), waking and re-enabling it (rapier disables a body
    /// it quarantined for non-finite values).
    pub fn set_pose(&mut self, body: BodyId, pose: Pose) {
        let b = &mut self.state.bodies[body];
        b.set_enabled(true);
        b.set_position(pose, true);
    }

    /// Teleports a body like [`Physics::set_pose`] and moves its colliders at once, so that
    /// queries before the next step (overlaps, distances) see the new pose.
    pub fn set_pose_now(&mut self, body: BodyId, pose: Pose) {
        self.set_pose(body, pose);
        self.sync_colliders();
    }

    /// Moves the colliders of every body teleported since the last step to its body's pose
    /// (a step does this itself; queries before it need it).
    pub fn sync_colliders(&mut self) {
        let s = &mut self.state;
        s.bodies.propagate_modified_body_positions_to_colliders(&mut s.colliders);
    }

    /// Sets a body's velocities (zero them to repair a body in place).
    pub fn set_velocity(&mut self, body: BodyId, linear: Vec3, angular: Vec3) {
        let b = &mut self.state.bodies[body];
        b.set_linvel(linear, true);
        b.set_angvel(angular, true);
    }

    /// Switches a body between dynamic and kinematic (a magic grasp holds an object kinematically).
    pub fn set_kind(&mut self, body: BodyId, kind: BodyKind) {
        let t = match kind {
            BodyKind::Fixed => RigidBodyType::Fixed,
            BodyKind::Dynamic => RigidBodyType::Dynamic,
            BodyKind::Kinematic => RigidBodyType::KinematicPositionBased,
        };
        self.state.bodies[body].set_body_type(t, true);
    }

    /// Control steps taken.
    pub fn steps(&self) -> u64 {
        self.state.steps
    }

    /// One control step (its substeps), then the guard. Kinematic targets are interpolated over
    /// the substeps so contacts see a smooth motion.
    pub fn step(&mut self) -> Vec<GuardEvent> {
        let substeps = self.config.substeps.max(1);
        let targets: Vec<(BodyId, Pose, Pose)> = self
            .state
            .bodies
            .iter()
            .filter(|(_, b)| b.is_kinematic())
            .map(|(h, b)| (h, *b.position(), *b.next_position()))
            .collect();
        let mut quarantined: Vec<BodyId> = Vec::new();
        for i in 1..=substeps {
            let t = i as f32 / substeps as f32;
            for (h, from, to) in &targets {
                self.state.bodies[*h].set_next_kinematic_position(from.lerp(to, t));
            }
            let s = &mut self.state;
            self.pipeline.step(
                s.gravity,
                &s.params,
                &mut s.islands,
                &mut s.broad_phase,
                &mut s.narrow_phase,
                &mut s.bodies,
                &mut s.colliders,
                &mut s.impulse_joints,
                &mut s.multibody_joints,
                &mut s.soft_bodies,
                &mut s.ccd_solver,
                &(),
                &(),
            );
            // Rapier neutralises non-finite bodies (last valid pose, zero velocity, disabled):
            // report them, or the fault would pass silently.
            for &b in self.pipeline.quarantine().bodies() {
                if !quarantined.contains(&b) {
                    quarantined.push(b);
                }
            }
        }
        self.state.steps += 1;
        let mut events: Vec<GuardEvent> = quarantined
            .into_iter()
            .map(|body| GuardEvent::NonFinite {
                body,
                tag: self.state.bodies[body].user_data as u32,
            })
            .collect();
        for e in self.guard() {
            if !events.iter().any(|x| x.body() == e.body()) {
                events.push(e);
            }
        }
        events
    }

    /// Non-finite and escaped dynamic bodies.
    pub fn guard(&self) -> Vec<GuardEvent> {
        let (lo, hi) = self.config.bounds;
        let mut events = Vec::new();
        for (h, b) in self.state.bodies.iter().filter(|(_, b)| !b.is_fixed()) {
            let tag = b.user_data as u32;
            let p = b.translation();
            if !b.position().is_finite() || !b.linvel().is_finite() || !b.angvel().is_finite() {
                events.push(GuardEvent::NonFinite { body: h, tag });
            } else if p.cmplt(lo).any() || p.cmpgt(hi).any() {
                events.push(GuardEvent::Escaped { body: h, tag, position: p.to_array() });
            }
        }
        events
    }

    /// Steps until every dynamic body has been asleep or slower than `speed` m/s for three
    /// consecutive control steps, at most `max_steps`; returns the steps taken and whether the
    /// bodies came to rest (false also when the guard fired).
    pub fn settle(&mut self, speed: f32, max_steps: u32) -> (u32, bool) {
        let s = self.settle_guarded(speed, max_steps);
        (s.steps, s.at_rest)
    }

    /// [`Physics::settle`] that also returns the guard's events of the step that stopped it
    /// (a body rapier quarantined as non-finite is reported here: after the quarantine its
    /// pose is finite again, so a later [`Physics::guard`] would not see it).
    pub fn settle_guarded(&mut self, speed: f32, max_steps: u32) -> Settled {
        let mut calm = 0;
        for n in 1..=max_steps {
            let events = self.step();
            if !events.is_empty() {
                return Settled { steps: n, at_rest: false, events };
            }
            calm = if self.at_rest(speed) { calm + 1 } else { 0 };
            if calm >= 3 {
                return Settled { steps: n, at_rest: true, events };
            }
        }
        Settled { steps: max_steps, at_rest: false, events: Vec::new() }
    }

    /// Whether every dynamic body is asleep or slower than `speed` (linear and angular).
    pub fn at_rest(&self, speed: f32) -> bool {
        self.state.bodies.iter().filter(|(_, b)| b.is_dynamic()).all(|(_, b)| {
            b.is_sleeping() || (b.linvel().length() < speed && b.angvel().length() < speed * 4.0)
        })
    }

    /// The complete state (a clone: a few microseconds for a table scene).
    pub fn snapshot(&self) -> PhysicsState {
        self.state.clone()
    }

    /// Restores a state taken by [`Physics::snapshot`]; stepping afterwards is bit-identical.
    pub fn restore(&mut self, state: &PhysicsState) {
        self.state = state.clone();
    }

    /// The state as bytes (for task snapshots on disk): the SHA-256 of the encoded state,
    /// then the state.
    pub fn to_bytes(&self) -> Vec<u8> {
        let state = bincode::serde::encode_to_vec(&self.state, bincode::config::standard())
            .expect("physics state always serialises");
        let mut out = Sha256::digest(&state).to_vec();
        out.extend(state);
        out
    }

    /// Restores a state written by [`Physics::to_bytes`] of a world built the same way:
    /// the digest must match, and the state must hold the same bodies (with their kinds),
    /// colliders (parents and shapes), joints, integration parameters and gravity as this
    /// world, every body finite. Anything else is refused and this world is left unchanged.
    pub fn restore_bytes(&mut self, bytes: &[u8]) -> Result<(), SnapshotError> {
        let bad = |m: &str| SnapshotError(m.to_string());
        if bytes.len() < 32 {
            return Err(bad("too short to hold its digest"));
        }
        let (digest, encoded) = bytes.split_at(32);
        if Sha256::digest(encoded).as_slice() != digest {
            return Err(bad("its digest does not match its bytes (corrupt or edited)"));
        }
        let (state, _): (PhysicsState, usize) =
            bincode::serde::decode_from_slice(encoded, crate::sim::SNAPSHOT_DECODING)
                .map_err(|e| SnapshotError(e.to_string()))?;
        snapshot_check::compatible(&self.state, &state)?;
        self.state = state;
        Ok(())
    }

    /// Every solid shape with its current world pose and its body's tag (sensors excluded).
    pub fn shapes(&self) -> impl Iterator<Item = (Shape, Pose, u32)> + '_ {
        self.shapes.iter().map(|(b, shape, local, tag)| {
            (*shape, *self.state.bodies[*b].position() * *local, *tag)
        })
    }

    /// Every body handle with its tag.
    pub fn bodies(&self) -> impl Iterator<Item = (BodyId, u32)> + '_ {
        self.state.bodies.iter().map(|(h, b)| (h, b.user_data as u32))
    }
}

mod snapshot_check;

#[cfg(test)]
mod tests;

/// How [`Physics::settle_guarded`] ended.
#[derive(Clone, Debug, PartialEq)]
pub struct Settled {
    /// Control steps taken.
    pub steps: u32,
    /// Whether the bodies came to rest.
    pub at_rest: bool,
    /// The guard's events of the last step (empty unless a body went non-finite or escaped).
    pub events: Vec<GuardEvent>,
}
