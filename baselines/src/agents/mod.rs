//! Reference agents (task-independent ones; scripted oracles live with their tasks).

pub mod ppo;
mod random;

pub use ppo::{PpoAgent, PpoConfig};
pub use random::RandomAgent;
