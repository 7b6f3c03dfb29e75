//! A physics world's solid shapes as the contract's [`ScenePrimitive`]s, for recordings.

use spp_benchmark::{PrimitiveShape, ScenePrimitive};

use super::{Physics, Shape};

impl Shape {
    /// The contract's description of this shape.
    pub fn primitive(&self) -> PrimitiveShape {
        match *self {
            Shape::Box { half } => PrimitiveShape::Box { half_extents: half },
            Shape::Sphere { radius } => PrimitiveShape::Sphere { radius },
            Shape::Cylinder { radius, half_length } => {
                PrimitiveShape::Cylinder { radius, half_length }
            }
            Shape::Capsule { radius, half_length } => {
                PrimitiveShape::Capsule { radius, half_length }
            }
        }
    }
}

/// An sRGB byte colour from linear-ish 0..1 channels (clamped).
pub fn color_bytes(c: [f32; 3]) -> [u8; 3] {
    c.map(|v| (v.clamp(0.0, 1.0) * 255.0).round() as u8)
}

impl Physics {
    /// Appends every collider of the world, named and coloured from its body's tag.
    pub fn primitives(
        &self,
        name: impl Fn(u32) -> String,
        color: impl Fn(u32) -> [u8; 3],
        out: &mut Vec<ScenePrimitive>,
    ) {
        for (shape, pose, tag) in self.shapes() {
            out.push(ScenePrimitive {
                name: name(tag),
                shape: shape.primitive(),
                position: pose.translation.to_array(),
                rotation: pose.rotation.to_array(),
                color: color(tag),
            });
        }
    }
}
