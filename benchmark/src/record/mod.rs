//! Episode recording: a `Recorder` trait the harness feeds with chosen evaluation episodes, and
//! its MCAP implementation (feature `mcap`, on by default).

#[cfg(feature = "mcap")]
pub mod mcap;

use thiserror::Error;

use crate::observation::Observation;
use crate::space::Action;

/// A recording failure.
#[derive(Debug, Error)]
#[error("recording: {0}")]
pub struct RecordError(pub String);

/// One recorded step: the observation the agent acted on, its action and what followed.
#[derive(Clone, Copy, Debug)]
pub struct RecordedStep<'a> {
    /// Step index in the episode (0-based).
    pub step: u32,
    /// The observation before the action.
    pub observation: &'a Observation,
    /// The action.
    pub action: &'a Action,
    /// Its reward.
    pub reward: f32,
    /// The goal was achieved at this step.
    pub success: bool,
}

/// Receives recorded episodes. Every method but `step` has a no-op default.
pub trait Recorder {
    /// An episode of `split` (task index `index`, reset seed `seed`) begins.
    fn begin_episode(&mut self, _split: &str, _index: u32, _seed: u64) -> Result<(), RecordError> {
        Ok(())
    }
    /// One step of the current episode.
    fn step(&mut self, step: &RecordedStep<'_>) -> Result<(), RecordError>;
    /// The current episode ended.
    fn end_episode(
        &mut self,
        _success: bool,
        _return: f64,
        _length: u32,
    ) -> Result<(), RecordError> {
        Ok(())
    }
    /// Everything is recorded: write any index or footer.
    fn finish(&mut self) -> Result<(), RecordError> {
        Ok(())
    }
}

/// Which evaluation episodes to record, and where.
pub struct Recording<'a> {
    /// Task indices (in every recorded split) to record.
    pub episodes: Vec<u32>,
    /// The recorder.
    pub recorder: &'a mut dyn Recorder,
}
