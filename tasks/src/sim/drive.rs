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

    /// Keeps `body` awake (a sleeping Sawyer-Peg peg woken inside a step by a closing finger
    /// dropped millimetres into the table, seen with rapier's contact recycling on).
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::{BodyKind, BodySpec, PhysicsConfig, Shape};

    const LIMITS: DriveLimits = DriveLimits { force: 20.0, torque: 1.0, frequency: 150.0 };

    /// A kinematic anchor at (0, 0, 1) and a 1 kg cube on a drive to it (target: `offset`
    /// below the anchor), the cube under gravity.
    fn hanging(force: f32) -> (Physics, BodyId, BodyId, DriveId) {
        let mut p = Physics::new(PhysicsConfig::default());
        let at = Pose::from_translation(Vec3::new(0.0, 0.0, 1.0));
        let anchor =
            p.add(&BodySpec::new(BodyKind::Kinematic, Shape::Box { half: [0.01; 3] }, at, 1));
        let mut spec = BodySpec::new(BodyKind::Dynamic, Shape::Box { half: [0.05; 3] }, at, 2);
        spec.density = 1000.0;
        let cube = p.add(&spec);
        let limits = DriveLimits { force, ..LIMITS };
        let frame = axis_frame(Vec3::new(0.0, 0.0, -0.3), Vec3::X);
        let d = p.add_drive(anchor, cube, frame, axis_frame(Vec3::ZERO, Vec3::X), limits);
        (p, anchor, cube, d)
    }

    #[test]
    fn a_drive_holds_what_its_bound_can_and_lets_go_of_what_it_cannot() {
        // The 1 kg cube weighs 9.8 N: a 20 N drive holds it within 2 mm of its target ...
        let (mut p, _, cube, _) = hanging(20.0);
        for _ in 0..40 {
            assert!(p.step().is_empty());
        }
        let z = p.pose(cube).translation.z;
        assert!((z - 0.7).abs() < 2e-3, "held at {z}");
        // ... a 5 N one cannot: the cube sinks (its drive still pulls up with 5 N).
        let (mut p, _, cube, _) = hanging(5.0);
        for _ in 0..20 {
            p.step();
        }
        let z = p.pose(cube).translation.z;
        assert!(z < 0.3, "falls: {z}");
    }

    #[test]
    fn a_drive_offset_moves_the_target_along_its_axis() {
        let (mut p, _, cube, d) = hanging(20.0);
        p.set_drive_offset(d, 0, 0.1);
        for _ in 0..40 {
            p.step();
        }
        let c = p.pose(cube).translation;
        assert!((c.x - 0.1).abs() < 2e-3 && (c.z - 0.7).abs() < 2e-3, "at {c}");
        p.remove_drive(d);
        for _ in 0..10 {
            p.step();
        }
        assert!(p.pose(cube).translation.z < 0.6, "falls once the drive is removed");
    }

    #[test]
    fn a_bounded_drive_cannot_press_a_body_into_a_fixed_block() {
        // The target (z 0.7) lies inside a fixed block whose top is at 0.75: pulled down with
        // 20 N plus its weight, the cube rests on the block (centre 0.8), not in it.
        let (mut p, _, cube, _) = hanging(20.0);
        let block = Pose::from_translation(Vec3::new(0.0, 0.0, 0.65));
        p.add(&BodySpec::new(BodyKind::Fixed, Shape::Box { half: [1.0, 1.0, 0.1] }, block, 3));
        p.set_pose_now(cube, Pose::from_translation(Vec3::new(0.0, 0.0, 0.81)));
        let kinematic = p.is_kinematic(cube);
        for _ in 0..60 {
            p.step();
        }
        let z = p.pose(cube).translation.z;
        assert!(!kinematic && z > 0.8 - 2e-3, "rests on the block's top: {z}");
    }
}
