//! Robots from URDF: our own primitive-geometry models of Stretch RE1, Sawyer and a
//! LoCoBot-like base, parsed with `urdf-rs` into a kinematic tree on `nalgebra`.

mod body;
mod kinematics;
mod model;

pub use body::{to_pose, RobotBody};
pub use kinematics::{Unreachable, IK_TOLERANCE};
pub use model::{Joint, JointKind, Link, RobotError, RobotModel};

/// The robots shipped with spp-bench, by name.
pub const ROBOTS: [(&str, &str); 3] = [
    ("stretch_re1", include_str!("../../../assets/robots/stretch_re1.urdf")),
    ("sawyer", include_str!("../../../assets/robots/sawyer.urdf")),
    ("locobot", include_str!("../../../assets/robots/locobot.urdf")),
];

/// Loads one of [`ROBOTS`].
pub fn robot(name: &str) -> Result<RobotModel, RobotError> {
    let (_, text) = ROBOTS
        .iter()
        .find(|(n, _)| *n == name)
        .ok_or_else(|| RobotError::Unknown { what: "robot", name: name.to_string() })?;
    RobotModel::from_urdf(text)
}

#[cfg(test)]
mod tests;
