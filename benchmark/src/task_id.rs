//! A task's versioned identifier (its own module: the RNG streams' evaluation seeds hash it,
//! and the task trait uses the streams, without the two importing each other).

use std::fmt;

use serde::{Deserialize, Serialize};

/// A versioned task identifier such as `spp-v1` (Gymnasium's `name-vN`).
#[derive(Clone, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct TaskId {
    /// Stable task name (`spp`, `sawyer-peg`, ...).
    pub name: String,
    /// Version; bumped whenever a change could change a published number.
    pub version: u32,
}

impl TaskId {
    /// A task ID from its name and version.
    pub fn new(name: &str, version: u32) -> Self {
        Self { name: name.to_string(), version }
    }
}

impl fmt::Display for TaskId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}-v{}", self.name, self.version)
    }
}
