//! The SPP room's fixed geometry: table, walls, reach, the random-target box and the
//! canonical start position. World frame: metres, Z up; the Stretch drives along X and its
//! telescoping arm reaches toward -Y, over the table.

/// Height of the table top (the paper: about 0.64 m).
pub const TABLE_TOP: f32 = 0.64;
/// Table top thickness.
pub const TABLE_THICKNESS: f32 = 0.04;
/// Table top footprint, min corner (x, y).
pub const TABLE_MIN: [f32; 2] = [-0.7, -0.8];
/// Table top footprint, max corner (x, y); the near edge faces the robot.
pub const TABLE_MAX: [f32; 2] = [0.7, -0.2];
/// Inner faces of the walls: x min, x max, y min (behind the table), y max (behind the robot).
pub const WALLS: [f32; 4] = [-1.8, 1.8, -1.6, 1.2];
/// Wall height.
pub const WALL_HEIGHT: f32 = 2.5;

/// An axis-aligned box.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Region {
    /// Min corner.
    pub min: [f32; 3],
    /// Max corner.
    pub max: [f32; 3],
}

impl Region {
    /// Whether `p` lies inside (bounds included).
    pub fn contains(&self, p: [f32; 3]) -> bool {
        (0..3).all(|i| (self.min[i]..=self.max[i]).contains(&p[i]))
    }
}

/// The hand-reachable countertop space (the reference's `hand_reachable_space_on_countertop`):
/// the table's length shrunk by 0.3 m at each end, the arm's reach in depth (the arm reaches
/// y = -0.60 at full extension; the far 0.2 m of the table is out of reach), on the table top.
/// The one region of every placement, as in the reference: training draws the object from it
/// (the container fixed at its centre), random targets stand above it, and Pos-OoD draws the
/// container from it too, its rotation unchanged.
pub const COUNTERTOP_SPACE: Region =
    Region { min: [-0.4, -0.56, TABLE_TOP], max: [0.4, -0.28, TABLE_TOP] };
/// The reachable part of the table (the arm reaches y = -0.60; the far 0.2 m is out of reach):
/// where `pos-ood-wide` places object and container, fully on the table.
pub const REACHABLE_TABLE_AREA: Region =
    Region { min: [-0.62, -0.56, TABLE_TOP], max: [0.62, -0.27, TABLE_TOP] };
/// The training container's fixed position: the centre of the countertop space's depth, at
/// the table's centre line.
pub const TRAIN_CONTAINER_AT: [f32; 2] = [0.0, -0.40];

/// The random-target box: the countertop space from 0.05 m to 0.35 m above the table (the
/// 0.6 m of lift above the table, shrunk by 0.3 m from the top as the reference's).
pub const RANDOM_TARGET_BOX: Region = Region {
    min: [COUNTERTOP_SPACE.min[0], COUNTERTOP_SPACE.min[1], TABLE_TOP + 0.05],
    max: [COUNTERTOP_SPACE.max[0], COUNTERTOP_SPACE.max[1], TABLE_TOP + 0.35],
};

/// The canonical start position (x, y) of the object on the table: the backward goal of FB-RL
/// (the reference uses one point).
pub const CANONICAL_START: [f32; 2] = [0.35, -0.40];

/// Smallest distance between the object's and the container's centres at a reset, and between
/// a random point goal and the object.
pub const MIN_SEPARATION: f32 = 0.3;
/// Placement tries before a reset gives up with a typed error.
pub const PLACEMENT_TRIES: u32 = 1000;

/// The occupancy grid of the entropy measure (40 x 20 x 20 cells): the random-goal box, as the
/// reference's grid (states outside it fall into its border cells).
pub const ENTROPY_GRID: Region = RANDOM_TARGET_BOX;

/// Length of the state-mode vector: hand to object (3) and object to goal (3), in the robot's
/// frame.
pub const STATE_LEN: usize = 6;
