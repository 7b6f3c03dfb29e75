//! The SPP action names (its own module: the spec and the motion both use them without
//! importing each other).

/// Action names, in action-index order (the paper's Table 7).
pub const ACTION_NAMES: [&str; 10] = [
    "MoveAhead",
    "MoveBack",
    "MoveArmHeightP",
    "MoveArmHeightM",
    "MoveArmP",
    "MoveArmM",
    "MoveWristP",
    "MoveWristM",
    "PickUp",
    "Release",
];
