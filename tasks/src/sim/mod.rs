//! The simulation layer shared by every task: rapier physics, URDF robots, the renderer and
//! the asset catalogue.

pub mod assets;
pub mod bench;
pub mod body_spec;
pub mod drive;
pub mod guard;
pub mod physics;
mod primitives;
mod provenance;
mod queries;
pub mod render;
pub mod robot;
pub mod shapes;

pub use drive::{DriveId, DriveLimits};
pub use physics::{
    BodyId, BodyKind, BodySpec, GuardEvent, Physics, PhysicsConfig, PhysicsState, Settled,
};
pub use primitives::color_bytes;
pub use provenance::provenance;
pub use shapes::Shape;
