//! # spp-tasks
//!
//! The worlds of spp-bench. Each task lives in its own module with its scene, actions, reward,
//! success test and split files (`splits/<task>/*.toml`, embedded in the binary).
//!
//! - [`line`]: a 1-D world with an irreversible pit, for harness tests and tutorials.

pub mod line;
pub mod sim;

use spp_benchmark::{SplitError, TaskFactory};

/// Every registered task's factory, in a stable order.
pub fn task_factories() -> Result<Vec<Box<dyn TaskFactory>>, SplitError> {
    Ok(vec![Box::new(line::LineWorldFactory::new()?)])
}
