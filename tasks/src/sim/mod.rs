//! The simulation layer shared by every task: rapier physics, URDF robots, the renderer and
//! the asset catalogue.

pub mod assets;
pub mod body_spec;
pub mod camera_px;
pub mod drive;
pub mod figure;
pub mod guard;
pub mod physics;
mod primitives;
mod provenance;
mod queries;
pub mod render;
pub mod robot;
pub mod shapes;
mod task_snapshot;

pub use drive::{DriveId, DriveLimits};
/// How snapshots are decoded: bincode's standard format, with at most 256 MiB allocated while
/// decoding, so a corrupt length prefix is an error instead of an allocation that aborts.
pub const SNAPSHOT_DECODING: bincode::config::Configuration<
    bincode::config::LittleEndian,
    bincode::config::Varint,
    bincode::config::Limit<{ 1 << 28 }>,
> = bincode::config::standard().with_limit::<{ 1 << 28 }>();

pub use physics::{
    BodyId, BodyKind, BodySpec, GuardEvent, Physics, PhysicsConfig, PhysicsState, Settled,
};
pub use primitives::color_bytes;
pub use provenance::provenance;
pub use shapes::Shape;
pub use task_snapshot::{decode_snapshot, encode_snapshot};
