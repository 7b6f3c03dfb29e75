//! # spp-tasks
//!
//! The worlds of spp-bench. Each task lives in its own module with its scene, actions, reward,
//! success test and split files (`splits/<task>/*.toml`, embedded in the binary).
//!
//! - [`line`]: a 1-D world with an irreversible pit, for harness tests and tutorials.
//! - [`spp`]: Stretch pick-and-place at a table, the paper's flagship benchmark.
//! - [`sawyer_peg`]: Sawyer peg insertion, in-domain and with a novel box.
//! - [`objectnav`]: RM-ObjectNav, object navigation in procedurally generated houses.

pub mod line;
pub mod objectnav;
pub mod sawyer_peg;
pub mod sim;
pub mod spp;

use spp_benchmark::{SplitError, TaskFactory};

/// Every registered task's factory, in a stable order.
pub fn task_factories() -> Result<Vec<Box<dyn TaskFactory>>, SplitError> {
    Ok(vec![
        Box::new(spp::SppFactory::new()?),
        Box::new(sawyer_peg::SawyerPegFactory::new()?),
        Box::new(objectnav::ObjectNavFactory::new()?),
        Box::new(line::LineWorldFactory::new()?),
    ])
}
