//! Sawyer-Peg's fixed geometry (metres, world frame: table top at z = 0, the robot's base at
//! the origin, the arm reaching along +y), after Meta-World's `peg-insert-side` (DESIGN
//! "Sawyer-Peg").

/// Height of the table top.
pub const TABLE_TOP: f32 = 0.0;
/// Table top extent in x and y (min, max): wide enough that the hand box's reachable part
/// lies over it; no barriers at its edges (the paper removes them).
pub const TABLE_X: [f32; 2] = [-0.7, 0.7];
/// See [`TABLE_X`].
pub const TABLE_Y: [f32; 2] = [0.2, 1.2];
/// Table top thickness.
pub const TABLE_THICKNESS: f32 = 0.05;
/// Height of the floor under the table.
pub const FLOOR_Z: f32 = -0.8;

/// Hand (tool-centre) bounds, min and max corners: moves are clipped into this box.
pub const HAND_MIN: [f32; 3] = [-0.6, 0.25, 0.045];
/// See [`HAND_MIN`].
pub const HAND_MAX: [f32; 3] = [0.6, 1.1, 0.3];
/// Where every reset puts the tool centre (Meta-World's `hand_init_pos`).
pub const HAND_START: [f32; 3] = [0.0, 0.6, 0.2];
/// Largest hand displacement per step and axis (action value 1): 1 cm, as Meta-World.
pub const MOVE_SCALE: f32 = 0.01;

/// Half extents of the box (x, y, z); it stands on the table with its centre at (x, y).
pub const BOX_HALF: [f32; 3] = [0.06, 0.12, 0.125];
/// The training box position (x, y) on the table.
pub const BOX_TRAIN: [f32; 2] = [-0.3, 0.6];
/// Half side of the square hole in the box's +x face.
pub const HOLE_HALF: f32 = 0.03;
/// Depth of the (blind) hole from the box's +x face.
pub const HOLE_DEPTH: f32 = 0.08;
/// The hole target relative to the box position at zero hole offset (Meta-World: box + (0.03,
/// 0, 0.13)): 3 cm inside the hole, 13 cm above the table.
pub const HOLE_TARGET: [f32; 3] = [0.03, 0.0, 0.13];

/// Half extents of the peg, a square bar along its local x; its head is the -x end.
pub const PEG_HALF: [f32; 3] = [0.1, 0.02, 0.02];
/// Peg density (kg/m^3; 0.2 x 0.04 x 0.04 m of it weighs 0.16 kg).
pub const PEG_DENSITY: f32 = 500.0;
/// Least horizontal clearance between a spawned peg and the box.
pub const PEG_BOX_CLEARANCE: f32 = 0.1;
/// The backward goal (fb-rl-gt): the peg head at rest at the centre of the training spawn
/// area (one canonical point, as the reference).
pub const BACKWARD_HEAD: [f32; 3] = [0.0, 0.6, PEG_HALF[2]];

/// Random goals (peg-head positions) are drawn in this box (DESIGN).
pub const GOAL_MIN: [f32; 3] = [-0.3, 0.4, 0.02];
/// See [`GOAL_MIN`].
pub const GOAL_MAX: [f32; 3] = [0.15, 0.8, 0.13];
/// Random goals keep this margin from the box (not inside, not behind it).
pub const GOAL_BOX_MARGIN: f32 = 0.03;

/// The tool centre, between the finger pads, in the hand link's frame (the link's +y points
/// along the fingers).
pub const TCP_IN_HAND: [f64; 3] = [0.0, 0.07, 0.0];
/// Finger travel: each finger opens 0 to 4 cm from the closed position.
pub const FINGER_OPEN: f64 = 0.04;
/// Measure-state entropy grid (both `tcp` and `peg`), min and max corners.
pub const ENTROPY_MIN: [f32; 3] = [-0.6, 0.25, 0.0];
/// See [`ENTROPY_MIN`].
pub const ENTROPY_MAX: [f32; 3] = [0.6, 1.1, 0.3];

/// Values of one frame: tool centre (3), finger opening (1, 0 closed to 1 open), peg head
/// (3), goal (3).
pub const FRAME_LEN: usize = 10;
/// Frames stacked in the state vector.
pub const STACK: usize = 4;
/// Length of the state-mode vector.
pub const STATE_LEN: usize = FRAME_LEN * STACK;
