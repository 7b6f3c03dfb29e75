//! Reference agents (task-independent ones; scripted oracles live with their tasks).

mod random;

pub use random::RandomAgent;
