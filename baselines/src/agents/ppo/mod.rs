//! PPO on candle (CPU): the reference learner behind every baseline, so that only the reset
//! regime differs between them (the paper's setup). Clipped surrogate, GAE, normalised
//! advantages, clipped value loss, entropy bonus, global-norm gradient clipping, linear
//! learning-rate decay, minibatches and epochs over the harness's batch of K envs, with
//! bootstrapping at truncations and goal switches from the final observation.
//!
//! Not the paper's network: its frozen CLIP encoder is not available offline. An MLP reads the
//! vector observations (proprio, goal vector, the task's state vector in `state` mode, goal kind); in
//! `rgb` mode a small CNN, one for every camera view, trained from scratch with random-shift
//! augmentation, adds its features; the prompt enters as the mean of learned word embeddings
//! (hashed words, `prompt_dim` wide; 0 turns it off).

mod agent;
mod buffer;
mod config;
mod features;
mod images;
mod net;
mod params;
mod prompt;
pub mod throughput;
mod update;

pub use agent::PpoAgent;
pub use buffer::{gae, Rollout};
pub use config::{Cnn, PpoConfig};
pub use features::feature_len;

use thiserror::Error;

/// PPO failures.
#[derive(Debug, Error)]
pub enum PpoError {
    /// A tensor operation failed.
    #[error("tensor: {0}")]
    Tensor(candle_core::Error),
    /// A corrupt or mismatched checkpoint.
    #[error("checkpoint: {0}")]
    Checkpoint(String),
    /// The task's spaces do not fit.
    #[error("{0}")]
    Incompatible(String),
}

impl From<candle_core::Error> for PpoError {
    /// A tensor error (in the message, not behind `source()`).
    fn from(e: candle_core::Error) -> Self {
        PpoError::Tensor(e)
    }
}
