//! Primitive shapes shared by physics (colliders) and rendering (meshes).

use rapier3d::prelude::SharedShape;
use serde::{Deserialize, Serialize};

/// A primitive shape, centred on its origin; cylinders and capsules stand along +Z.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "shape", rename_all = "kebab-case")]
pub enum Shape {
    /// A box with these half extents.
    Box {
        /// Half extents (x, y, z).
        half: [f32; 3],
    },
    /// A sphere.
    Sphere {
        /// Radius.
        radius: f32,
    },
    /// A cylinder along Z.
    Cylinder {
        /// Radius.
        radius: f32,
        /// Half of its length.
        half_length: f32,
    },
    /// A capsule along Z (half_length excludes the caps).
    Capsule {
        /// Radius.
        radius: f32,
        /// Half of the cylinder part's length.
        half_length: f32,
    },
}

impl Shape {
    /// The rapier collider shape. Rapier's cylinders and capsules stand along Y, ours along Z:
    /// the conversion rotates them in [`Shape::collider_rotation`], applied by callers.
    pub fn to_shared(self) -> SharedShape {
        match self {
            Shape::Box { half } => SharedShape::cuboid(half[0], half[1], half[2]),
            Shape::Sphere { radius } => SharedShape::ball(radius),
            Shape::Cylinder { radius, half_length } => {
                SharedShape::compound(vec![(z_up(), SharedShape::cylinder(half_length, radius))])
            }
            Shape::Capsule { radius, half_length } => {
                SharedShape::compound(vec![(z_up(), SharedShape::capsule_y(half_length, radius))])
            }
        }
    }

    /// Half extents of the shape's bounding box.
    pub fn half_extents(self) -> [f32; 3] {
        match self {
            Shape::Box { half } => half,
            Shape::Sphere { radius } => [radius; 3],
            Shape::Cylinder { radius, half_length } => [radius, radius, half_length],
            Shape::Capsule { radius, half_length } => [radius, radius, half_length + radius],
        }
    }

    /// The shape's volume in m^3.
    pub fn volume(self) -> f32 {
        use std::f32::consts::PI;
        match self {
            Shape::Box { half } => 8.0 * half[0] * half[1] * half[2],
            Shape::Sphere { radius } => 4.0 / 3.0 * PI * radius.powi(3),
            Shape::Cylinder { radius, half_length } => PI * radius * radius * 2.0 * half_length,
            Shape::Capsule { radius, half_length } => {
                PI * radius * radius * 2.0 * half_length + 4.0 / 3.0 * PI * radius.powi(3)
            }
        }
    }

    /// Checks that every dimension is finite and positive.
    pub fn validate(self) -> Result<(), String> {
        let dims: Vec<f32> = match self {
            Shape::Box { half } => half.to_vec(),
            Shape::Sphere { radius } => vec![radius],
            Shape::Cylinder { radius, half_length } | Shape::Capsule { radius, half_length } => {
                vec![radius, half_length]
            }
        };
        if dims.iter().all(|d| d.is_finite() && *d > 0.0) {
            Ok(())
        } else {
            Err(format!("shape {self:?} needs finite, positive dimensions"))
        }
    }
}

/// Rotates rapier's Y-axis primitives onto Z.
fn z_up() -> rapier3d::math::Pose {
    rapier3d::math::Pose::from_rotation(glam::Quat::from_rotation_x(std::f32::consts::FRAC_PI_2))
}
