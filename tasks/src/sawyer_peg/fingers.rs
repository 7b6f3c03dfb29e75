//! The Sawyer's fingers and grasp as force-limited physics (MuJoCo's position actuators with a
//! force range, as Meta-World drives them). Each finger is a dynamic body on a drive to the
//! hand: its prismatic joint's position servo, bounded by the URDF's effort (20 N), and bounded
//! holds on the other five axes. Closing fingers stop where they meet the peg; a grasp is a
//! force-limited drive that holds the peg where they stopped on it. Nothing the gripper
//! touches is pushed with more than these bounds, so the contact solver keeps the peg out of
//! the table and the box.

use glam::{Quat, Vec3};

use super::arm::{Arm, ARM_DOFS};
use crate::sim::drive::axis_frame;
use crate::sim::robot::{to_pose, RobotBody};
use crate::sim::{BodyId, DriveId, DriveLimits, Physics};

/// Largest force of a finger's servo along its travel (the URDF's effort) and across it (N).
pub const FINGER_FORCE: f32 = 20.0;
/// Largest torque holding a finger square to the hand (N m).
pub const FINGER_TORQUE: f32 = 1.0;
/// Mass of a finger body (kg).
pub const FINGER_MASS: f32 = 0.05;
/// Principal inertia of a finger body (kg m^2): its servo holds it square with about
/// 20 N m/rad.
pub const FINGER_INERTIA: f32 = 1e-3;
/// Largest finger speed, 0.4 m/s: the servo target moves at most this far per control step
/// (m), so the fingers close from fully open to the peg in two steps. A target that jumps
/// all the way (the servo's 20 N alone limiting the speed) slams them 6 mm into the peg.
pub const FINGER_STEP: f64 = 0.02;
/// Largest force (N) and torque (N m) with which a grasp holds the peg to the hand: about 13
/// times its weight, the hold two 20 N fingers give by friction 1.0 on a 0.16 kg peg.
pub const GRASP_FORCE: f32 = 20.0;
/// See [`GRASP_FORCE`].
pub const GRASP_TORQUE: f32 = 1.0;
/// Natural frequency of every drive's servo (rad/s): a finger settles within one substep.
pub const DRIVE_FREQUENCY: f32 = 150.0;
/// A finger held this far (m) off its servo's target, or [`ANGLE_LIMIT`] turned against the
/// hand, or the held peg [`PEG_LAG_LIMIT`] off its hold, is blocked: the motion that did it
/// is undone and fails.
pub const LAG_LIMIT: f32 = 0.003;
/// See [`LAG_LIMIT`] (rad).
pub const ANGLE_LIMIT: f32 = 0.1;
/// See [`LAG_LIMIT`] (m).
pub const PEG_LAG_LIMIT: f32 = 0.005;
/// While a grasp holds the peg, the fingers' servos aim this far (m) inside the grasp's
/// opening: a light squeeze (about 1 N), the grasp's drive does the holding.
pub const HOLD_SQUEEZE: f64 = 0.001;
/// Closing fingers held at least this far (m) open of their target by the peg grasp it.
pub const GRASP_GAP: f32 = 0.002;

const FINGER_LIMITS: DriveLimits =
    DriveLimits { force: FINGER_FORCE, torque: FINGER_TORQUE, frequency: DRIVE_FREQUENCY };
/// The limits of the drive that holds a grasped peg.
pub const GRASP_LIMITS: DriveLimits =
    DriveLimits { force: GRASP_FORCE, torque: GRASP_TORQUE, frequency: DRIVE_FREQUENCY };

/// Where one finger is relative to the hand.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FingerReading {
    /// Displacement along its travel (its opening, m).
    pub opening: f32,
    /// Distance off its travel axis (m).
    pub off_axis: f32,
    /// Angle against the hand (rad).
    pub angle: f32,
}

/// The two finger bodies, their drives and their travel axes in the hand frame.
#[derive(Clone, Debug)]
pub struct Fingers {
    /// Left and right finger bodies.
    pub bodies: [BodyId; 2],
    drives: [DriveId; 2],
    /// Each finger's closed position in the hand frame.
    origins: [Vec3; 2],
    /// Each finger's opening direction in the hand frame.
    axes: [Vec3; 2],
}

impl Fingers {
    /// Turns the robot's finger links into driven bodies on their prismatic joints.
    pub fn install(p: &mut Physics, robot: &RobotBody, arm: &Arm, hand: BodyId) -> Self {
        let mut bodies = [hand; 2];
        let mut drives = Vec::with_capacity(2);
        let mut origins = [Vec3::ZERO; 2];
        let mut axes = [Vec3::X; 2];
        for i in 0..2 {
            let joint = &arm.model.joints[arm.model.dofs[ARM_DOFS + i]];
            let body = robot.links[arm.fingers[i]].expect("Sawyer fingers have collision boxes");
            let origin = to_pose(&joint.origin);
            let a = joint.axis.into_inner();
            let axis = Vec3::new(a.x as f32, a.y as f32, a.z as f32);
            let frame = axis_frame(Vec3::ZERO, axis);
            p.make_driven(body, FINGER_MASS, FINGER_INERTIA);
            drives.push(p.add_drive(hand, body, origin * frame, frame, FINGER_LIMITS));
            bodies[i] = body;
            origins[i] = origin.translation;
            axes[i] = origin.rotation * axis;
        }
        Self { bodies, drives: [drives[0], drives[1]], origins, axes }
    }

    /// Sets both fingers' servo targets to `opening`.
    pub fn command(&self, p: &mut Physics, opening: f64) {
        for d in self.drives {
            p.set_drive_offset(d, 0, opening as f32);
        }
    }

    /// Where each finger is relative to the hand body.
    pub fn readings(&self, p: &Physics, hand: BodyId) -> [FingerReading; 2] {
        let hand = p.pose(hand);
        [0, 1].map(|i| {
            let rel = hand.inverse() * p.pose(self.bodies[i]);
            let d = rel.translation - self.origins[i];
            let along = d.dot(self.axes[i]);
            let angle = rel.rotation.angle_between(Quat::IDENTITY);
            FingerReading { opening: along, off_axis: (d - along * self.axes[i]).length(), angle }
        })
    }
}

/// How far a finger is held off the servo target `target` (the opening commanded): off its
/// axis, or pushed closed of the target by something outside; held open by the peg between
/// the fingers is a grasp, not a block.
pub fn lag(r: &FingerReading, target: f32) -> f32 {
    r.off_axis.hypot((target - r.opening).max(0.0))
}
