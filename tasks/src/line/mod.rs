//! The line world: a 1-D toy task with an irreversible pit, for harness tests and tutorials.
//!
//! Cells `0..=15`; cell 0 is a pit the agent can fall into and never leave (the ground-truth
//! irreversible state). Actions: 0 = left, 1 = stay, 2 = right; a move slips the other way with
//! probability `slip` (an option, default 0.1). The task goal is cell 15, the backward goal the
//! canonical start cell 6, random goals any other cell of `1..=15`. Reward as in SPP: -0.01 per
//! step, -0.03 per failed action (a wall, or any move in the pit), +10 on success, plus the
//! decrease of the distance to the goal in units of the line's length.

mod factory;
mod oracle;
mod world;

pub use factory::LineWorldFactory;
pub use oracle::{LineBackwardOracle, LineOracle};
pub use world::{LineConfig, LineWorld};
