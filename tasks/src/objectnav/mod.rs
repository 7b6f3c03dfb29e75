//! RM-ObjectNav, the paper's third experiment (Appendix "Initial Results in Reset-Minimization
//! for Object Navigation"), on procedurally generated houses instead of RoboTHOR's scenes.
//!
//! A LoCoBot in a house of 3-6 rooms must find an object of one of the 12 RoboTHOR
//! categories and call End with one visible within 1 m. Actions: MoveAhead 0.25 m,
//! RotateLeft/Right 30 deg, LookUp/Down 30 deg, End; observations: a 224x224 egocentric view,
//! the camera tilt and the goal category (one-hot and a prompt). Training (reset-minimizing)
//! uses a soft End: a wrong End costs 0.05 and the goal stays; the `episodic` regime and
//! evaluation use the hard End. Houses are fixed by the seeds of `splits/objectnav/*.toml`
//! (60 training, 15 validation); env i of training lives in training house i.
//! docs/tasks/objectnav.md lists every choice where the paper is silent.

mod category;
mod category_looks;
mod config;
mod factory;
mod floorplan;
mod frames;
mod furniture;
mod furniture_pieces;
mod house;
mod motion;
mod navgrid;
mod observe;
mod oracle;
mod parts;
mod placed;
mod placement;
mod planner;
mod spec;
mod task_impl;
mod world;

pub use category::{Category, Support, CATEGORY_COUNT};
pub use config::ObjectNavConfig;
pub use factory::ObjectNavFactory;
pub use floorplan::{Floorplan, Rect, RoomKind};
pub use frames::FRAME_CACHE;
pub use furniture::FurnitureKind;
pub use house::{GoalObject, House, HouseError, CAMERA_HEIGHT, OBJECT_ID, VIEW_REACH};
pub use motion::{NavAction, Pose, ACTION_NAMES, STEP};
pub use navgrid::{NavGrid, CELL, ROBOT_RADIUS};
pub use oracle::{ObjectNavOracle, PRIVILEGED_LEN};
pub use planner::expert_action;
pub use spec::{objectnav_id, objectnav_spec, CAMERA, PRIVILEGED_OBS_LEN};
pub use task_impl::{reward, spl};
pub use world::{prompt_for, ObjectNavTask, SUCCESS_DISTANCE};

#[cfg(test)]
mod tests;
