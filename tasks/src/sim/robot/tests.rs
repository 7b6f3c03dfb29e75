//! Tests of URDF loading, forward and inverse kinematics, and links in the physics world.

use nalgebra::{Isometry3, Point3, Vector3};
use rand::{Rng, SeedableRng};

use super::*;
use crate::sim::physics::{BodyKind, BodySpec, Physics, PhysicsConfig};
use crate::sim::shapes::Shape;

#[test]
fn the_shipped_robots_load_with_their_degrees_of_freedom() {
    let dofs = |n: &str| {
        let m = robot(n).unwrap();
        m.dofs.iter().map(|&j| m.joints[j].name.clone()).collect::<Vec<_>>()
    };
    assert_eq!(dofs("stretch_re1"), ["joint_base_x", "joint_lift", "joint_arm", "joint_wrist_yaw"]);
    assert_eq!(dofs("sawyer").len(), 9);
    assert_eq!(dofs("locobot"), ["head_pan_joint", "head_tilt_joint"]);
    for n in ["stretch_re1", "sawyer", "locobot"] {
        let m = robot(n).unwrap();
        let camera =
            ["wrist_camera", "right_hand_camera", "camera"].iter().find_map(|c| m.link(c).ok());
        assert!(camera.is_some(), "{n} has a camera frame");
    }
}

#[test]
fn stretch_forward_kinematics_follows_its_cartesian_joints() {
    let m = robot("stretch_re1").unwrap();
    let tip = m.link("grasp_center").unwrap();
    let at = |q: [f64; 4]| m.link_poses(&Isometry3::identity(), &q)[tip].translation.vector;
    let p0 = at([0.0, 0.0, 0.0, 0.0]);
    let d = at([0.1, 0.2, 0.3, 0.0]) - p0;
    assert!((d - Vector3::new(0.1, -0.3, 0.2)).norm() < 1e-12, "{d}");
}

#[test]
fn stretch_ik_is_exact_for_reachable_targets_and_reports_unreachable_ones() {
    let m = robot("stretch_re1").unwrap();
    let tip = m.link("grasp_center").unwrap();
    let base = Isometry3::identity();
    let home = [0.0, 0.3, 0.1, 0.0];
    let p0 = m.link_poses(&base, &home)[tip].translation.vector;
    let target = p0 + Vector3::new(0.25, -0.2, 0.4);
    let q = m.inverse_kinematics(&base, tip, &Point3::origin(), &target, &home).unwrap();
    let reached = m.link_poses(&base, &q)[tip].translation.vector;
    assert!((reached - target).norm() < 1e-3);
    let far = p0 + Vector3::new(0.0, 0.0, 3.0);
    let err = m.inverse_kinematics(&base, tip, &Point3::origin(), &far, &home).unwrap_err();
    assert!(err.distance > 1.0, "{err}");
}

#[test]
fn sawyer_ik_reaches_random_reachable_targets_within_a_millimetre() {
    let m = robot("sawyer").unwrap();
    let tip = m.link("right_tcp").unwrap();
    let base = Isometry3::identity();
    let limits = m.dof_limits();
    let home = vec![0.0; m.dofs.len()];
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
    for _ in 0..20 {
        let q: Vec<f64> =
            limits.iter().map(|&(lo, hi)| rng.random_range(lo.max(-1.2)..hi.min(1.2))).collect();
        let target = m.link_poses(&base, &q)[tip].translation.vector;
        let sol = m.inverse_kinematics(&base, tip, &Point3::origin(), &target, &home).unwrap();
        let reached = m.link_poses(&base, &sol)[tip].translation.vector;
        assert!(
            (reached - target).norm() < 1e-3,
            "missed {target} by {}",
            (reached - target).norm()
        );
        assert!(
            sol.iter().zip(&limits).all(|(v, (lo, hi))| v >= lo && v <= hi),
            "limits respected"
        );
    }
    let err = m
        .inverse_kinematics(&base, tip, &Point3::origin(), &Vector3::new(0.0, 3.0, 0.3), &home)
        .unwrap_err();
    assert!(err.distance > 1.5, "{err}");
}

fn urdf(body: &str) -> String {
    format!("<?xml version=\"1.0\"?><robot name=\"r\">{body}</robot>")
}

const BOX: &str = "<collision><geometry><box size=\"0.1 0.1 0.1\"/></geometry></collision>";

#[test]
fn malformed_urdfs_are_typed_errors_naming_the_joint_or_link() {
    let a = format!("<link name=\"a\">{BOX}</link>");
    let joint = |name: &str, kind: &str, parent: &str, child: &str, limit: &str| {
        format!("<joint name=\"{name}\" type=\"{kind}\"><parent link=\"{parent}\"/><child link=\"{child}\"/>{limit}</joint>")
    };
    let limit = "<limit lower=\"0\" upper=\"1\" effort=\"1\" velocity=\"1\"/>";
    let cases = [
        (urdf(&format!("{a}<link name=\"b\"/>{}", joint("j", "fixed", "nope", "b", ""))), "joint `j` names unknown parent link `nope`"),
        (
            urdf(&format!("{a}<link name=\"b\"/><link name=\"c\"/>{}{}{}", joint("j1", "fixed", "a", "b", ""), joint("j2", "fixed", "b", "c", ""), joint("j3", "fixed", "c", "b", ""))),
            "link `b` has more than one parent",
        ),
        (urdf("<link name=\"m\"><collision><geometry><mesh filename=\"x.stl\"/></geometry></collision></link>"), "link `m`: unsupported geometry `mesh`"),
        (urdf(&format!("{a}<link name=\"b\"/>{}", joint("slide", "prismatic", "a", "b", ""))), "joint `slide` needs <limit"),
        (urdf(&format!("{a}<link name=\"b\"/>{}", joint("free", "floating", "a", "b", limit))), "joint `free`: unsupported type `floating`"),
        ("<robot name=\"r\"><link name=\"a\">".to_string(), "URDF does not parse"),
    ];
    for (text, expected) in cases {
        let err = RobotModel::from_urdf(&text).unwrap_err().to_string();
        assert!(err.contains(expected), "expected `{expected}`, got `{err}`");
    }
}

#[test]
fn robot_links_move_in_the_physics_world_and_push_objects() {
    let m = robot("stretch_re1").unwrap();
    let mut p = Physics::new(PhysicsConfig { gravity: glam::Vec3::ZERO, ..Default::default() });
    let mut q = vec![0.0, 0.5, 0.0, 0.0];
    let body = RobotBody::spawn(&mut p, &m, Isometry3::identity(), &q, 100);
    let gripper = body.links[m.link("gripper").unwrap()].unwrap();
    // A light box right in the path of the extending arm, floating (no gravity needed).
    let start = to_pose(
        &m.link_poses(&Isometry3::identity(), &[0.0, 0.5, 0.25, 0.0])[m.link("gripper").unwrap()],
    );
    let mut spec =
        BodySpec::new(BodyKind::Dynamic, Shape::Box { half: [0.03, 0.03, 0.03] }, start, 7);
    spec.density = 50.0;
    let obj = p.add(&spec);
    p.set_velocity(obj, glam::Vec3::ZERO, glam::Vec3::ZERO);
    let before = p.pose(obj).translation;
    for _ in 0..12 {
        q[2] += 0.05;
        body.drive(&mut p, &m, &q);
        p.step();
    }
    let want =
        to_pose(&m.link_poses(&Isometry3::identity(), &q)[m.link("gripper").unwrap()]).translation;
    assert!(
        (p.pose(gripper).translation - want).length() < 1e-4,
        "links follow forward kinematics"
    );
    let moved = p.pose(obj).translation - before;
    assert!(moved.y < -0.05, "the arm pushed the box along -y: {moved:?}");
}
