//! The 3-D scene of a task at one step, as solid primitives: what recordings (rerun, MCAP
//! `/poses`) show of robot links, objects, furniture and the goal.

use serde::{Deserialize, Serialize};

/// The shape of a primitive, in its own frame (cylinders and capsules along local z).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "kebab-case")]
pub enum PrimitiveShape {
    /// A box.
    Box {
        /// Half extents along x, y, z.
        half_extents: [f32; 3],
    },
    /// A sphere.
    Sphere {
        /// Radius.
        radius: f32,
    },
    /// A cylinder along local z.
    Cylinder {
        /// Radius.
        radius: f32,
        /// Half of its length.
        half_length: f32,
    },
    /// A capsule along local z (`half_length` between the centres of its end caps).
    Capsule {
        /// Radius.
        radius: f32,
        /// Half the distance between the cap centres.
        half_length: f32,
    },
}

/// One primitive of the scene, placed in the world frame (z up, metres).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ScenePrimitive {
    /// Which part it belongs to, as a path: `robot/<link>`, `object`, `container`, `table`,
    /// `goal`... (several primitives may share one).
    pub name: String,
    /// Shape.
    pub shape: PrimitiveShape,
    /// Centre.
    pub position: [f32; 3],
    /// Orientation as a unit quaternion (x, y, z, w).
    pub rotation: [f32; 4],
    /// Display colour (sRGB).
    pub color: [u8; 3],
}
