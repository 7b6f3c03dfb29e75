//! Sawyer-Peg, the paper's second benchmark (Sec. 4, Appendix "Sawyer Peg"), after
//! Meta-World's `peg-insert-side` and EARL's reset-free variant.
//!
//! A Sawyer arm at a table must grasp a peg (a 20 x 4 x 4 cm bar lying along x) and push its
//! head into the square hole of a box, learning mostly without resets. Actions: (dx, dy, dz,
//! gripper), each in 7 bins; the tool centre moves up to 1 cm per step inside the hand box,
//! through IK that keeps the gripper pointing down. The grasp forms when both fingers touch
//! the peg as they close (the peg then follows the hand; moves that would push it into the
//! table or the box are refused). Observations: two 84x84 views (rgb mode), tool centre,
//! finger opening and the goal; state mode adds the reference's low-dim vector (tool centre,
//! finger opening, peg head, goal; 4 frames stacked). Splits: in-domain, novel-box,
//! novel-hole (`splits/sawyer-peg/*.toml`).
//!
//! Long reset-free runs keep the peg valid: a loose peg found inside the table or the box is
//! repaired in place (velocity zeroed, a counted repair); one that stays invalid becomes a
//! fault, which the harness turns into a counted reset. docs/tasks/sawyer-peg.md lists every
//! choice where the paper is silent.

mod action_space;
mod adversary;
mod arm;
mod backward;
mod config;
mod factory;
mod fingers;
mod frames;
mod goals;
pub mod layout;
mod motion;
mod observe;
mod oracle;
mod privileged;
mod profile;
mod recipe;
mod scene;
mod spec;
mod start_test;
mod step_times;
mod task_impl;
mod world;

pub use adversary::{SawyerPegAdversary, ATTACK_STEPS};
pub use arm::Arm;
pub use backward::SawyerPegBackwardOracle;
pub use config::SawyerPegConfig;
pub use factory::SawyerPegFactory;
pub use frames::{FRAME_LEN, STACK, STATE_LEN};
pub use goals::{inside_or_behind_box, SUCCESS_TOLERANCE};
pub use motion::{
    bin_value, nearest_bin, opening_for, ACTION_NAMES, BINS, PENETRATION_LIMIT, REPAIR_LIMIT,
};
pub use observe::{THIRD_PERSON_EYE, THIRD_PERSON_TARGET};
pub use oracle::SawyerPegOracle;
pub use privileged::{Privileged, PRIVILEGED_LEN};
pub use profile::profile;
pub use recipe::{clearance, draw_recipe, BoxLayout, Recipe};
pub use scene::tags;
pub use spec::{sawyer_peg_id, sawyer_peg_spec, CAMERAS, CAMERA_SIDE};
pub use start_test::{peg_lies_at_start, AXIS_TOLERANCE, FLAT_TOLERANCE, HAND_TOLERANCE};
pub use task_impl::reward;
pub use world::SawyerPegTask;

#[cfg(test)]
mod tests;
#[cfg(test)]
mod tests_forces;
#[cfg(test)]
mod tests_frames;
