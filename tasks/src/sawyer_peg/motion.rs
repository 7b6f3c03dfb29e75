//! One Sawyer-Peg step: decode the four 7-bin action coordinates, move the tool centre
//! (clipped to the hand box, solved by IK, refused when an arm link or the held peg would
//! enter the table or the box), command the fingers' force-limited servos, step the physics
//! (a grasp forms when both closing fingers stop on the peg), undo a motion that a finger or
//! the held peg could not follow, then check the peg and repair it in place when it is
//! invalid.

use std::time::Instant;

use glam::Vec3;
use rapier3d::math::Pose;
use spp_benchmark::SimFault;

pub use super::action_space::{ACTION_NAMES, BINS};
use super::arm::{ARM_DOFS, DOFS};
use super::fingers::{
    lag, ANGLE_LIMIT, FINGER_STEP, GRASP_GAP, GRASP_LIMITS, HOLD_SQUEEZE, LAG_LIMIT, PEG_LAG_LIMIT,
};
use super::layout::{FINGER_OPEN, HAND_MAX, HAND_MIN, MOVE_SCALE};
use super::world::{Grasp, SawyerPegTask};
use crate::sim::robot::to_pose;
use crate::sim::BodyId;

/// A body hanging on the hand before a step: its pose and linear and angular velocity.
type Hung = (BodyId, Pose, Vec3, Vec3);

/// Penetration of the peg into the table or the box beyond which it is invalid (rapier keeps
/// resting contacts within about a millimetre).
pub const PENETRATION_LIMIT: f32 = 0.005;
/// Consecutive invalid steps (each repaired in place) after which the peg is reported as a
/// fault, which the harness turns into a counted reset.
pub const REPAIR_LIMIT: u32 = 20;
/// How far a move may press the peg (held, or pushed by a link) into the table or the box:
/// resting and sliding contacts stay well under it.
pub const PUSH_PENETRATION: f32 = 0.002;
/// A link's push on the loose peg whose normal points down more steeply than this (the z of
/// the unit normal) would press the peg into the table: refused.
pub const PRESS_DOWN: f32 = 0.3;
/// A robot link this close to the peg touches it (resting contacts keep a small gap).
pub const CONTACT_MARGIN: f32 = 0.002;
/// A move the hand box clips to less than this (m) is refused as failed.
const MIN_MOVE: f32 = 1e-3;
/// Opening beyond the grasp's that releases the peg.
const RELEASE_MARGIN: f64 = 0.002;

/// A bin's value in [-1, 1]: bin 0 is -1, bin 3 is 0, bin 6 is 1.
pub fn bin_value(bin: u32) -> f32 {
    (bin as f32 - 3.0) / 3.0
}

/// The bin nearest `value` in [-1, 1] (values outside are clipped).
pub fn nearest_bin(value: f32) -> u32 {
    (value.clamp(-1.0, 1.0) * 3.0 + 3.0).round() as u32
}

/// The finger opening a gripper value asks for: -1 fully open, 1 closed.
pub fn opening_for(gripper: f32) -> f64 {
    FINGER_OPEN * f64::from((1.0 - gripper) / 2.0)
}

/// What a step did.
pub(super) struct Effect {
    /// A requested move was refused (out of reach, or into the table or the box) or clipped
    /// to nothing by the hand box.
    pub failed: bool,
    /// In-place repairs of the peg.
    pub repairs: u32,
    /// An invalid state the task cannot repair in place.
    pub fault: Option<SimFault>,
}

impl SawyerPegTask {
    /// Whether the link poses `poses` (a move of the tool centre by `delta`) put an arm link
    /// (from the upper arm on) or the held peg into the table or the box, or push the loose
    /// peg into them: a link that would enter the peg carries it along `delta`, and the move
    /// is refused when the carried peg would enter the table or the box, or when the peg is
    /// already inside them (kinematic links would otherwise squeeze it into static geometry).
    fn blocked(&self, poses: &[nalgebra::Isometry3<f64>], delta: Vec3) -> bool {
        let b = &self.bench;
        let hits = |body, pose| b.physics.would_overlap(body, pose, &b.blockers);
        // The peg may rest on or slide along a surface; only pressing into it is refused.
        let presses = |pose| b.physics.penetration_at(b.peg, pose, &b.blockers) > PUSH_PENETRATION;
        let links = || {
            b.robot
                .links
                .iter()
                .zip(poses)
                .skip(3)
                .filter_map(|(body, pose)| Some(((*body)?, pose)))
        };
        if links().any(|(body, pose)| hits(body, to_pose(pose))) {
            return true;
        }
        match self.state.grasp {
            Some(g) => presses(to_pose(&poses[self.arm.hand]) * g.rel),
            None => {
                let peg = self.peg_pose();
                // A peg already inside the table or the box is not even touched until the
                // contact solver has it out (the repair zeroes its velocity meanwhile); only
                // lifting the hand off it is allowed.
                if self.state.invalid_steps > 0 {
                    let lifting = delta.z > 0.0 && delta.truncate() == glam::Vec2::ZERO;
                    return !lifting
                        && links().any(|(body, pose)| {
                            b.physics.distance_at(body, to_pose(pose), &[b.peg]) < CONTACT_MARGIN
                        });
                }
                // A kinematic link entering the peg pushes it along the contact normal: refused
                // when that presses it down (into the table) or carries it into the table or the
                // box. The fingers push with bounded force: the physics stops them instead.
                let mut pushes = false;
                for (body, pose) in links().filter(|(body, _)| b.physics.is_kinematic(*body)) {
                    if let Some(n) = b.physics.push_normal(body, to_pose(pose), b.peg) {
                        if n.z < -PRESS_DOWN {
                            return true;
                        }
                        pushes = true;
                    }
                }
                pushes && presses(Pose::from_translation(delta) * peg)
            }
        }
    }

    /// Moves the tool centre by `delta` if it can; returns whether a requested move failed.
    fn move_hand(&mut self, delta: Vec3) -> bool {
        if delta == Vec3::ZERO {
            return false;
        }
        let tcp = self.tcp();
        let target = (tcp + delta).clamp(Vec3::from(HAND_MIN), Vec3::from(HAND_MAX));
        if target.distance(tcp) < MIN_MOVE {
            return true;
        }
        let Some(q) = self.arm.step_to(&self.state.q, target) else { return true };
        let poses = self.arm.poses(&q);
        if self.blocked(&poses, target - tcp) {
            return true;
        }
        self.state.q = q;
        self.poses = poses;
        false
    }

    /// Whether either finger would come within `margin` of the peg at finger opening `o`
    /// (0: overlap).
    fn fingers_near(&self, o: f64, margin: f32) -> [bool; 2] {
        let mut q = self.state.q;
        q[ARM_DOFS] = o;
        q[ARM_DOFS + 1] = o;
        let poses = self.arm.poses(&q);
        let b = &self.bench;
        self.arm.fingers.map(|f| {
            b.robot.links[f].is_some_and(|body| {
                let pose = to_pose(&poses[f]);
                if margin > 0.0 {
                    b.physics.distance_at(body, pose, &[b.peg]) < margin
                } else {
                    b.physics.would_overlap(body, pose, &[b.peg])
                }
            })
        })
    }

    /// Commands the fingers' servos toward `want`, at most [`FINGER_STEP`] per step: asking
    /// for more than the grasp's opening releases the peg; fingers do not move against a peg
    /// stuck in the table or the box.
    fn actuate(&mut self, want: f64) {
        if let Some(g) = self.state.grasp {
            if want > g.opening + RELEASE_MARGIN {
                self.release();
                // Opening starts from where the fingers stand on the peg.
                self.set_opening(self.commanded_opening().max(g.opening));
            }
        } else if self.state.invalid_steps > 0
            && self.fingers_near(want, CONTACT_MARGIN) != [false; 2]
        {
            return;
        }
        let now = self.commanded_opening();
        self.set_opening(now + (want - now).clamp(-FINGER_STEP, FINGER_STEP));
    }

    fn set_opening(&mut self, o: f64) {
        self.state.q[ARM_DOFS] = o;
        self.state.q[ARM_DOFS + 1] = o;
        self.poses = self.arm.poses(&self.state.q);
    }

    /// Lets go of the peg: its hold is removed, it moves on as the physics has it.
    fn release(&mut self) {
        if let Some(g) = self.state.grasp.take() {
            self.bench.physics.remove_drive(g.drive);
        }
    }

    /// After a step: a grasp forms when both closing fingers were stopped short of their
    /// target by the peg they touch; the peg is then held where they stopped on it by a
    /// force-limited drive (it stays a dynamic body).
    fn form_grasp(&mut self) {
        if self.state.grasp.is_some() {
            return;
        }
        let b = &self.bench;
        let target = self.commanded_opening() as f32;
        let readings = b.fingers.readings(&b.physics, b.hand);
        let held_open = readings.iter().all(|r| r.opening > target + GRASP_GAP);
        let touching =
            b.fingers.bodies.iter().all(|&f| b.physics.distance_between(f, b.peg) < CONTACT_MARGIN);
        if !(held_open && touching) {
            return;
        }
        let rel = b.physics.pose(b.hand).inverse() * self.peg_pose();
        let opening = self.opening();
        let drive = self.bench.physics.add_drive(
            self.bench.hand,
            self.bench.peg,
            rel,
            Pose::IDENTITY,
            GRASP_LIMITS,
        );
        self.state.grasp = Some(Grasp { rel, opening, drive });
    }

    /// How far the force-limited parts stand off their targets, as a fraction of what blocks
    /// a motion (1: at the limit): a finger off its servo target ([`LAG_LIMIT`]) or turned
    /// against the hand ([`ANGLE_LIMIT`]), the held peg off its hold ([`PEG_LAG_LIMIT`]).
    fn hold_error(&self) -> f32 {
        let b = &self.bench;
        let target = self.commanded_opening() as f32;
        let fingers = b.fingers.readings(&b.physics, b.hand);
        let finger = fingers
            .iter()
            .map(|r| (lag(r, target) / LAG_LIMIT).max(r.angle / ANGLE_LIMIT))
            .fold(0.0, f32::max);
        let peg = self.state.grasp.map_or(0.0, |g| {
            let want = b.physics.pose(b.hand) * g.rel;
            want.translation.distance(self.peg_centre()) / PEG_LAG_LIMIT
        });
        finger.max(peg)
    }

    /// What hangs on the hand (the fingers, a held peg) with its pose and velocities, so that
    /// an undone motion can put it back exactly (no allocation: this runs every step).
    fn hanging(&self) -> [Option<Hung>; 3] {
        let b = &self.bench;
        let held = self.state.grasp.map(|_| b.peg);
        let [l, r] = b.fingers.bodies;
        [Some(l), Some(r), held].map(|body| {
            body.map(|body| {
                let (v, w) = b.physics.velocity(body);
                (body, b.physics.pose(body), v, w)
            })
        })
    }

    /// Undoes the arm's last motion: the arm joints go back to `before`, the kinematic links
    /// with them, and what hung on the hand back to `hanging` as it was before the step.
    fn undo_motion(&mut self, before: &[f64; DOFS], hanging: &[Option<Hung>; 3]) {
        self.state.q[..ARM_DOFS].copy_from_slice(&before[..ARM_DOFS]);
        self.poses = self.arm.poses(&self.state.q);
        let b = &mut self.bench;
        b.robot.place(&mut b.physics, &self.arm.model, &self.state.q);
        for &(body, pose, v, w) in hanging.iter().flatten() {
            b.physics.set_pose(body, pose);
            b.physics.set_velocity(body, v, w);
        }
        b.physics.sync_colliders();
    }

    /// Applies one decoded action: (dx, dy, dz, gripper), each in [-1, 1].
    pub(super) fn apply(&mut self, a: [f32; 4]) -> Effect {
        let mut clock = self.times.is_some().then(Instant::now);
        let before = self.state.q;
        let hanging = self.hanging();
        let error_before = self.hold_error();
        // The robot yields to a peg stuck in the table under it: instead of the commanded
        // action the hand backs off 1 cm upward, fingers still (compliance, as a real arm
        // stalls against the contact force; the peg itself is never moved).
        let yields = self.state.invalid_steps > 0 && self.robot_touches_peg();
        let (delta, want) = if yields {
            (Vec3::Z * MOVE_SCALE, self.commanded_opening())
        } else {
            (Vec3::new(a[0], a[1], a[2]) * MOVE_SCALE, opening_for(a[3]))
        };
        let refused = self.move_hand(delta) || yields;
        self.lap(&mut clock, 0);
        self.actuate(want);
        self.lap(&mut clock, 1);
        let b = &mut self.bench;
        b.robot.drive(&mut b.physics, &self.arm.model, &self.state.q);
        // Holding, the fingers rest on the peg with a light squeeze; the grasp's drive holds it.
        let servo = match self.state.grasp {
            Some(g) => self.state.q[ARM_DOFS].max(g.opening - HOLD_SQUEEZE),
            None => self.state.q[ARM_DOFS],
        };
        b.fingers.command(&mut b.physics, servo);
        let events = b.physics.step();
        self.lap(&mut clock, 2);
        if let Some(e) = events.first() {
            return Effect { failed: refused, repairs: 0, fault: Some(e.to_fault()) };
        }
        let (repairs, fault) = self.check_peg();
        let moved = self.state.q[..ARM_DOFS] != before[..ARM_DOFS];
        // A motion that, simulated, squeezed the loose peg into the table or the box, or that
        // a finger or the held peg could not follow (held off its target beyond the limit, and
        // further than before), is undone: the arm stands where it stood.
        let blocked = || {
            let error = self.hold_error();
            error > 1.0 && error > error_before
        };
        let undone = moved && ((repairs > 0 && self.robot_touches_peg()) || blocked());
        if undone {
            self.undo_motion(&before, &hanging);
        }
        self.form_grasp();
        self.lap(&mut clock, 3);
        Effect { failed: refused || undone, repairs, fault }
    }

    /// The peg's penetration into the table or the box (0 when it rests on or beside them).
    pub fn peg_penetration(&self) -> f32 {
        let b = &self.bench;
        b.blockers.iter().map(|&o| b.physics.penetration(b.peg, o)).fold(0.0, f32::max)
    }

    /// Repairs an invalid peg in place (zero velocity, same pose: a counted repair, not
    /// a reset); at the [`REPAIR_LIMIT`]-th consecutive invalid step reports a fault instead.
    fn check_peg(&mut self) -> (u32, Option<SimFault>) {
        let depth = self.peg_penetration();
        if depth <= PENETRATION_LIMIT {
            self.state.invalid_steps = 0;
            return (0, None);
        }
        // A held peg pressed into them slips out of the grasp and is repaired as a loose one.
        self.release();
        self.state.invalid_steps += 1;
        let peg = self.bench.peg;
        self.bench.physics.set_velocity(peg, Vec3::ZERO, Vec3::ZERO);
        if self.state.invalid_steps >= REPAIR_LIMIT {
            // The faulting step is a fault, not also a repair (the env is reset for it).
            return (0, Some(self.invalid_peg_fault(depth)));
        }
        (1, None)
    }

    /// Whether a robot link touches the peg (within [`CONTACT_MARGIN`]).
    fn robot_touches_peg(&self) -> bool {
        let b = &self.bench;
        b.robot
            .links
            .iter()
            .flatten()
            .any(|&l| b.physics.distance_between(l, b.peg) < CONTACT_MARGIN)
    }

    /// The fault of a peg that stays invalid: how deep, in what, where, and what touches it.
    fn invalid_peg_fault(&self, depth: f32) -> SimFault {
        let b = &self.bench;
        let names = ["table", "box", "hole back"];
        let inside: Vec<&str> = b
            .blockers
            .iter()
            .zip(names)
            .filter(|(&o, _)| b.physics.penetration(b.peg, o) > PENETRATION_LIMIT)
            .map(|(_, n)| n)
            .collect();
        let touching: Vec<&str> = b
            .robot
            .links
            .iter()
            .zip(&self.arm.model.links)
            .filter(|(body, _)| body.is_some_and(|l| b.physics.penetration(l, b.peg) > 0.0))
            .map(|(_, link)| link.name.as_str())
            .collect();
        let p = self.peg_pose();
        let detail = format!(
            "the peg stayed {depth:.4} m inside the {} for {REPAIR_LIMIT} steps despite in-place \
             repairs (centre {:?}, rotation {:?}, robot links in contact: {touching:?})",
            inside.join(" and "),
            p.translation.to_array(),
            p.rotation.to_array(),
        );
        SimFault { kind: "peg-invalid".into(), detail }
    }
}
