//! The Sawyer-Peg action space's shape: four coordinates of seven bins each (its own module:
//! the spec and the motion both use it without importing each other).

/// Bins per action coordinate.
pub const BINS: u32 = 7;
/// Names of the four coordinates.
pub const ACTION_NAMES: [&str; 4] = ["dx", "dy", "dz", "gripper"];
