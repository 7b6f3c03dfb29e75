//! Force-limited drives: a joint that pulls a dynamic body toward a pose relative to another
//! body on all six axes, each axis with a bounded force or torque. They stand in for MuJoCo's
//! force-limited position actuators (a robot's fingers) and soft welds (a held object): what
//! they move pushes on the world with at most their bound, so the contact solver can always
//! keep it out of static geometry, where a kinematic body pushes with unbounded force.

use glam::{Quat, Vec3};
use rapier3d::prelude::*;

use super::physics::{BodyId, Physics};

/// Stable handle of a drive of a [`Physics`] world.
pub type DriveId = ImpulseJointHandle;

/// The bounds and the servo of a drive.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DriveLimits {
    /// Largest force along each linear axis (N).
    pub force: f32,
    /// Largest torque about each angular axis (N m).
    pub torque: f32,
    /// Natural frequency of the (critically damped) position servo, rad/s.
    pub frequency: f32,
}

const LINEAR: [JointAxis; 3] = [JointAxis::LinX, JointAxis::LinY, JointAxis::LinZ];
const ANGULAR: [JointAxis; 3] = [JointAxis::AngX, JointAxis::AngY, JointAxis::AngZ];

/// The drive frame on the parent whose x axis is `axis` (a unit vector) at `origin`.
pub fn axis_frame(origin: Vec3, axis: Vec3) -> Pose {
    Pose::from_parts(origin, Quat::from_rotation_arc(Vec3::X, axis.normalize()))
}

impl Physics {
    /// Makes `body` dynamic with mass `mass` (kg) and principal inertia `inertia` (kg m^2) on
    /// top of its colliders', weightless (a drive holds it). A drive's servo scales with them, so a thin finger needs more inertia than
    /// its box has to be held square.
    pub fn make_driven(&mut self, body: BodyId, mass: f32, inertia: f32) {
        let b = &mut self.state.bodies[body];
        b.set_body_type(RigidBodyType::Dynamic, true);
        let props = MassProperties::new(Vec3::ZERO, mass, Vec3::splat(inertia));
        b.set_additional_mass_properties(props, true);
        b.set_gravity_scale(0.0, true);
    }

    /// Adds a drive pulling `child` so that its frame `child_frame` meets `parent_frame` of
    /// `parent` (both in the bodies' own frames), each axis bounded by `limits`; the two bodies
    /// do not collide with each other. The drive's targets start at zero offset.
    pub fn add_drive(
        &mut self,
        parent: BodyId,
        child: BodyId,
        parent_frame: Pose,
        child_frame: Pose,
        limits: DriveLimits,
    ) -> DriveId {
        let w = limits.frequency;
        let (stiffness, damping) = (w * w, 2.0 * w);
        let mut joint = GenericJointBuilder::new(JointAxesMask::empty())
            .local_frame1(parent_frame)
            .local_frame2(child_frame)
            .contacts_enabled(false)
            .build();
        for (axes, bound) in [(LINEAR, limits.force), (ANGULAR, limits.torque)] {
            for axis in axes {
                joint.set_motor(axis, 0.0, 0.0, stiffness, damping);
                joint.set_motor_model(axis, MotorModel::AccelerationBased);
                joint.set_motor_max_force(axis, bound);
            }
        }
        let s = &mut self.state;
        s.impulse_joints.insert(parent, child, joint, true)
    }

    /// Sets the offset a drive holds along its linear axis `axis` (0 = x, 1 = y, 2 = z of the
    /// parent's drive frame): a finger's opening.
    pub fn set_drive_offset(&mut self, drive: DriveId, axis: usize, offset: f32) {
        let Some(j) = self.state.impulse_joints.get_mut(drive, true) else { return };
        let m = j.data.motor(LINEAR[axis]).copied();
        if let Some(m) = m {
            j.data.set_motor(LINEAR[axis], offset, 0.0, m.stiffness, m.damping);
        }
    }

    /// Keeps `body` awake: a sleeping body woken inside a step by a new contact misses its
    /// resting contacts for a substep and drops millimetres into what it rests on.
    pub fn keep_awake(&mut self, body: BodyId) {
        let b = &mut self.state.bodies[body];
        *b.activation_mut() = RigidBodyActivation::cannot_sleep();
        b.wake_up(true);
    }

    /// Removes a drive (a released grasp).
    pub fn remove_drive(&mut self, drive: DriveId) {
        self.state.impulse_joints.remove(drive, true);
    }

    /// Whether `body` is moved by kinematic targets (robot links not on a drive).
    pub fn is_kinematic(&self, body: BodyId) -> bool {
        self.state.bodies[body].is_kinematic()
    }
}
