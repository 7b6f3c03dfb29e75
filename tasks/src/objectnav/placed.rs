//! What a generated house holds: its furniture pieces and goal objects, with their instance IDs
//! in renders (their own module: the house and the placement that fills it both use them
//! without importing each other).

use super::category::Category;
use super::floorplan::Rect;
use super::furniture::{FurnitureKind, Surface};
use super::parts::{Aabb, Part};

/// Instance ID of furniture piece 0 (piece i is this + i).
pub const FURNITURE_ID: u32 = 100;
/// Instance ID of goal object 0 (object i is this + i).
pub const OBJECT_ID: u32 = 1000;
/// A piece of furniture placed in a room.
#[derive(Clone, Debug)]
pub struct Furniture {
    /// What it is.
    pub kind: FurnitureKind,
    /// Its parts in the world.
    pub parts: Vec<Part>,
    /// Its footprint.
    pub footprint: Rect,
    /// Surfaces goal objects may stand on, in the world (with the piece's yaw).
    pub surfaces: Vec<(Surface, f32)>,
}

/// One goal-object instance.
#[derive(Clone, Debug)]
pub struct GoalObject {
    /// Its category.
    pub category: Category,
    /// Its parts in the world.
    pub parts: Vec<Part>,
    /// The box around it.
    pub aabb: Aabb,
    /// Its instance ID in renders.
    pub id: u32,
    /// Cells from which the camera sees it within [`VIEW_REACH`](super::house::VIEW_REACH).
    pub viewpoints: Vec<usize>,
}
