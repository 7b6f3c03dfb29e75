//! SPP, the Stretch pick-and-place benchmark of the paper (Sec. 3, Appendix A.1).
//!
//! A Stretch RE1 stands beside a table (top 0.64 m) with one target object and one container on
//! it and must put the object into the container, learning mostly without resets. Ten discrete
//! actions move the base along x, the lift, the telescoping arm and the wrist yaw in 5 cm / 2
//! degree steps, grasp (magic grasp within 6 cm of the gripper) and release (the object falls
//! and is simulated until it rests). Observations: the 224x224 wrist image (rgb mode), the goal
//! vector (polar hand and goal positions with their heights), proprioception (the arm, no base
//! position) and the prompt; state mode swaps the image for egocentric relative vectors (hand
//! to object, object to goal) in the robot's frame. Splits: train, pos-ood,
//! vis-ood, obj-ood, all-ood (`splits/spp/*.toml`); object budgets 1, 2, 4 (`--option budget=N`).
//!
//! Choices where the paper is silent are documented on the items they concern (layout, goal
//! vector, trigger box, blocked moves) and in docs/tasks/spp.md.

mod action_space;
mod backward;
mod config;
mod factory;
mod goals;
pub mod layout;
mod looks;
mod motion;
mod observe;
mod oracle;
mod oracle_view;
mod placement;
mod scene;
mod spec;
mod start_test;
mod task_impl;
mod world;

pub use backward::SppBackwardOracle;
pub use config::{parse_budget, Placement, SppConfig, BUDGETS};
pub use factory::SppFactory;
pub use goals::{CONTAINER_TOLERANCE, POINT_TOLERANCE, TRIGGER_ABOVE_RIM};
pub use looks::Looks;
pub use motion::{decode, Act, ACTION_NAMES, GRASP_RADIUS, MOVE_STEP, YAW_STEP};
pub use observe::polar;
pub use oracle::SppOracle;
pub use oracle_view::{Privileged, PRIVILEGED_LEN};
pub use placement::{draw_recipe, object_start_ok, placement_area, PlacementError, START};
pub use scene::{tags, Placed, Recipe, Room};
pub use spec::{spp_id, spp_spec, WRIST_CAMERA};
pub use start_test::UPRIGHT_TOLERANCE;
pub use task_impl::reward;
pub use world::SppTask;

#[cfg(test)]
mod tests;
#[cfg(test)]
mod tests_physics;
#[cfg(test)]
mod tests_splits;
