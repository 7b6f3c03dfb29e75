//! A robot model from URDF: links with their collision shapes, and joints forming a tree.

use std::collections::BTreeMap;

use nalgebra::{Isometry3, Translation3, Unit, UnitQuaternion, Vector3};
use thiserror::Error;

use crate::sim::shapes::Shape;

/// A malformed or unsupported URDF, naming the joint or link at fault.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum RobotError {
    /// The XML does not parse as URDF.
    #[error("URDF does not parse: {0}")]
    Parse(String),
    /// A joint names a link that does not exist.
    #[error("joint `{joint}` names unknown {role} link `{link}`")]
    UnknownLink {
        /// The joint.
        joint: String,
        /// `parent` or `child`.
        role: &'static str,
        /// The missing link.
        link: String,
    },
    /// A link is the child of two joints, or the joints form a cycle.
    #[error("link `{0}` has more than one parent joint or lies on a cycle")]
    NotATree(String),
    /// No link or several links have no parent.
    #[error("the robot must have exactly one root link, found {0:?}")]
    Roots(Vec<String>),
    /// A geometry type we do not simulate.
    #[error("link `{link}`: unsupported geometry `{kind}` (use box, cylinder, sphere or capsule)")]
    UnsupportedGeometry {
        /// The link.
        link: String,
        /// The geometry kind.
        kind: String,
    },
    /// A joint type we do not simulate.
    #[error(
        "joint `{joint}`: unsupported type `{kind}` (use fixed, revolute, continuous or prismatic)"
    )]
    UnsupportedJoint {
        /// The joint.
        joint: String,
        /// Its type.
        kind: String,
    },
    /// A revolute or prismatic joint without usable limits.
    #[error("joint `{0}` needs <limit lower=.. upper=..> with lower < upper")]
    MissingLimits(String),
    /// A name that is not in the model.
    #[error("no {what} named `{name}`")]
    Unknown {
        /// `link` or `joint`.
        what: &'static str,
        /// The name.
        name: String,
    },
}

/// How a joint moves.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum JointKind {
    /// Rigid.
    Fixed,
    /// Rotation about the axis within limits.
    Revolute,
    /// Rotation about the axis without limits.
    Continuous,
    /// Translation along the axis within limits.
    Prismatic,
}

/// One joint.
#[derive(Clone, Debug, PartialEq)]
pub struct Joint {
    /// Name.
    pub name: String,
    /// Kind.
    pub kind: JointKind,
    /// Parent link index.
    pub parent: usize,
    /// Child link index.
    pub child: usize,
    /// Child frame relative to the parent frame at zero motion.
    pub origin: Isometry3<f64>,
    /// Motion axis in the joint frame.
    pub axis: Unit<Vector3<f64>>,
    /// Limits (lower, upper); infinite for continuous joints.
    pub limits: (f64, f64),
}

/// One link: its name and collision shapes (with poses in the link frame).
#[derive(Clone, Debug, PartialEq)]
pub struct Link {
    /// Name.
    pub name: String,
    /// Collision shapes.
    pub collisions: Vec<(Shape, Isometry3<f64>)>,
}

/// A robot as a tree of links and joints.
#[derive(Clone, Debug, PartialEq)]
pub struct RobotModel {
    /// Robot name.
    pub name: String,
    /// Links; index 0 is the root.
    pub links: Vec<Link>,
    /// Joints, ordered so that a parent link's joint comes before its children's.
    pub joints: Vec<Joint>,
    /// Indices into `joints` of the movable joints, in order: the configuration vector.
    pub dofs: Vec<usize>,
}

fn pose(p: &urdf_rs::Pose) -> Isometry3<f64> {
    let [x, y, z] = p.xyz.0;
    let [r, pi, ya] = p.rpy.0;
    Isometry3::from_parts(Translation3::new(x, y, z), UnitQuaternion::from_euler_angles(r, pi, ya))
}

fn shape(link: &str, g: &urdf_rs::Geometry) -> Result<Shape, RobotError> {
    let s = match g {
        urdf_rs::Geometry::Box { size } => Shape::Box {
            half: [size.0[0] as f32 / 2.0, size.0[1] as f32 / 2.0, size.0[2] as f32 / 2.0],
        },
        urdf_rs::Geometry::Cylinder { radius, length } => {
            Shape::Cylinder { radius: *radius as f32, half_length: *length as f32 / 2.0 }
        }
        urdf_rs::Geometry::Capsule { radius, length } => {
            Shape::Capsule { radius: *radius as f32, half_length: *length as f32 / 2.0 }
        }
        urdf_rs::Geometry::Sphere { radius } => Shape::Sphere { radius: *radius as f32 },
        urdf_rs::Geometry::Mesh { .. } => {
            return Err(RobotError::UnsupportedGeometry { link: link.into(), kind: "mesh".into() })
        }
    };
    s.validate().map_err(|_| RobotError::UnsupportedGeometry {
        link: link.into(),
        kind: format!("{s:?}"),
    })?;
    Ok(s)
}

/// A URDF joint's kind and limits: revolute and prismatic joints need finite limits
/// (lower < upper), continuous ones have none, fixed ones none to speak of.
fn kind_and_limits(j: &urdf_rs::Joint) -> Result<(JointKind, (f64, f64)), RobotError> {
    let kind = match j.joint_type {
        urdf_rs::JointType::Fixed => JointKind::Fixed,
        urdf_rs::JointType::Revolute => JointKind::Revolute,
        urdf_rs::JointType::Continuous => JointKind::Continuous,
        urdf_rs::JointType::Prismatic => JointKind::Prismatic,
        ref other => {
            return Err(RobotError::UnsupportedJoint {
                joint: j.name.clone(),
                kind: format!("{other:?}").to_lowercase(),
            })
        }
    };
    let limits = match kind {
        JointKind::Revolute | JointKind::Prismatic => {
            let (lo, hi) = (j.limit.lower, j.limit.upper);
            if !(lo.is_finite() && hi.is_finite() && lo < hi) {
                return Err(RobotError::MissingLimits(j.name.clone()));
            }
            (lo, hi)
        }
        JointKind::Continuous => (f64::NEG_INFINITY, f64::INFINITY),
        JointKind::Fixed => (0.0, 0.0),
    };
    Ok((kind, limits))
}

impl RobotModel {
    /// Parses and checks a URDF document.
    pub fn from_urdf(text: &str) -> Result<Self, RobotError> {
        let robot =
            urdf_rs::read_from_string(text).map_err(|e| RobotError::Parse(e.to_string()))?;
        let index: BTreeMap<&str, usize> =
            robot.links.iter().enumerate().map(|(i, l)| (l.name.as_str(), i)).collect();
        let mut parent_of: Vec<Option<usize>> = vec![None; robot.links.len()];
        for (j, joint) in robot.joints.iter().enumerate() {
            let find = |role, link: &str| {
                index.get(link).copied().ok_or_else(|| RobotError::UnknownLink {
                    joint: joint.name.clone(),
                    role,
                    link: link.to_string(),
                })
            };
            find("parent", &joint.parent.link)?;
            let child = find("child", &joint.child.link)?;
            if parent_of[child].replace(j).is_some() {
                return Err(RobotError::NotATree(joint.child.link.clone()));
            }
        }
        let roots: Vec<usize> =
            (0..robot.links.len()).filter(|&i| parent_of[i].is_none()).collect();
        if roots.len() != 1 {
            return Err(RobotError::Roots(
                roots.iter().map(|&i| robot.links[i].name.clone()).collect(),
            ));
        }
        // Order links breadth-first from the root; links never reached lie on a cycle.
        let mut order = vec![roots[0]];
        let mut k = 0;
        while k < order.len() {
            let l = order[k];
            for (j, joint) in robot.joints.iter().enumerate() {
                if index[joint.parent.link.as_str()] == l {
                    let c = index[joint.child.link.as_str()];
                    debug_assert_eq!(parent_of[c], Some(j));
                    order.push(c);
                }
            }
            k += 1;
        }
        if let Some(lost) = (0..robot.links.len()).find(|i| !order.contains(i)) {
            return Err(RobotError::NotATree(robot.links[lost].name.clone()));
        }
        let new_index: BTreeMap<usize, usize> =
            order.iter().enumerate().map(|(n, &o)| (o, n)).collect();
        let mut links = Vec::with_capacity(order.len());
        for &o in &order {
            let l = &robot.links[o];
            let collisions = l
                .collision
                .iter()
                .map(|c| Ok((shape(&l.name, &c.geometry)?, pose(&c.origin))))
                .collect::<Result<Vec<_>, RobotError>>()?;
            links.push(Link { name: l.name.clone(), collisions });
        }
        let mut joints = Vec::new();
        for &o in order.iter().skip(1) {
            let j = &robot.joints[parent_of[o].expect("non-root links have a parent")];
            let (kind, limits) = kind_and_limits(j)?;
            let axis = Vector3::from(j.axis.xyz.0);
            let axis = Unit::try_new(axis, 1e-9).unwrap_or(Vector3::x_axis());
            joints.push(Joint {
                name: j.name.clone(),
                kind,
                parent: new_index[&index[j.parent.link.as_str()]],
                child: new_index[&o],
                origin: pose(&j.origin),
                axis,
                limits,
            });
        }
        let dofs = (0..joints.len()).filter(|&i| joints[i].kind != JointKind::Fixed).collect();
        Ok(Self { name: robot.name, links, joints, dofs })
    }

    /// Index of the link called `name`.
    pub fn link(&self, name: &str) -> Result<usize, RobotError> {
        self.links
            .iter()
            .position(|l| l.name == name)
            .ok_or_else(|| RobotError::Unknown { what: "link", name: name.into() })
    }

    /// Position in the configuration vector of the joint called `name`.
    pub fn dof(&self, name: &str) -> Result<usize, RobotError> {
        self.dofs
            .iter()
            .position(|&j| self.joints[j].name == name)
            .ok_or_else(|| RobotError::Unknown { what: "movable joint", name: name.into() })
    }

    /// Limits of each degree of freedom.
    pub fn dof_limits(&self) -> Vec<(f64, f64)> {
        self.dofs.iter().map(|&j| self.joints[j].limits).collect()
    }
}
