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

/// Where the training split places the object (centre, on the table top): a band the arm
/// reaches without stretching, left and right of the container.
pub const TRAIN_OBJECT_AREA: Region =
    Region { min: [-0.45, -0.50, TABLE_TOP], max: [0.45, -0.30, TABLE_TOP] };
/// The training container's fixed position: the centre of the table's reachable band.
pub const TRAIN_CONTAINER_AT: [f32; 2] = [0.0, -0.40];
/// Pos-OoD places object and container anywhere on the table the hand can reach
/// (the arm reaches y = -0.60 at full extension; the far 0.2 m of the table is out of reach).
pub const REACHABLE_TABLE_AREA: Region =
    Region { min: [-0.62, -0.56, TABLE_TOP], max: [0.62, -0.27, TABLE_TOP] };

/// The random-target box: the hand-reachable volume above the table, shrunk by 0.3 m (at each
/// end of the table's length, and from the top of the 0.6 m of lift above the table). Its
/// depth (y) is the arm's reach, already narrower than the table.
pub const RANDOM_TARGET_BOX: Region =
    Region { min: [-0.4, -0.56, TABLE_TOP + 0.05], max: [0.4, -0.28, TABLE_TOP + 0.35] };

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
