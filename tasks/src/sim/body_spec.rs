//! What to add to a physics world: a body's kind, pose, shapes and surface.

use rapier3d::math::Pose;

use super::shapes::Shape;

/// How a body moves.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BodyKind {
    /// Never moves (floor, walls, table).
    Fixed,
    /// Simulated (loose objects).
    Dynamic,
    /// Moved by position targets (robot links).
    Kinematic,
}

/// A body to add: its kind, pose, shapes and surface parameters.
#[derive(Clone, Debug)]
pub struct BodySpec {
    /// How it moves.
    pub kind: BodyKind,
    /// Initial pose.
    pub pose: Pose,
    /// Shapes with their poses relative to the body.
    pub shapes: Vec<(Shape, Pose)>,
    /// Density in kg/m^3 (dynamic bodies).
    pub density: f32,
    /// Friction coefficient.
    pub friction: f32,
    /// Restitution.
    pub restitution: f32,
    /// The shapes are triggers (no contact forces), for success volumes.
    pub sensor: bool,
    /// Linear and angular damping (loose objects roll forever without some).
    pub damping: (f32, f32),
    /// An application tag (the render instance ID) stored in the body's user data.
    pub tag: u32,
    /// Continuous collision detection (fast small dynamic bodies that must not tunnel).
    pub ccd: bool,
}

impl BodySpec {
    /// A body of one shape at `pose`, with common defaults (density 500, friction 0.7).
    pub fn new(kind: BodyKind, shape: Shape, pose: Pose, tag: u32) -> Self {
        Self {
            kind,
            pose,
            shapes: vec![(shape, Pose::IDENTITY)],
            density: 500.0,
            friction: 0.7,
            restitution: 0.0,
            sensor: false,
            damping: (0.1, 0.5),
            tag,
            ccd: false,
        }
    }
}
