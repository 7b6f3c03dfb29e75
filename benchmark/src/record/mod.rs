//! Episode recording: a `Recorder` trait the harness feeds with chosen evaluation episodes, and
//! its MCAP (feature `mcap`) and rerun (feature `rerun`) implementations, both on by default.
//! Recorders also receive the training run's phase and evaluation records as they are written.

#[cfg(feature = "mcap")]
pub mod foxglove;
#[cfg(feature = "mcap")]
pub mod mcap;
pub mod publish;
#[cfg(feature = "rerun")]
pub mod rerun;

use thiserror::Error;

use crate::observation::Observation;
use crate::results::{EvalRecord, PhaseRecord};
use crate::scene::ScenePrimitive;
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
    /// The scene before the action (empty for tasks without a 3-D scene).
    pub scene: &'a [ScenePrimitive],
}

/// Receives recorded episodes. Every method but `step` has a no-op default.
pub trait Recorder {
    /// The episodes that follow are recorded at the checkpoint of `env_steps` training steps
    /// (called once per checkpoint that records episodes, before its first episode).
    fn checkpoint(&mut self, _env_steps: u64) -> Result<(), RecordError> {
        Ok(())
    }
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
    /// A training phase ended (its line of `train.jsonl`).
    fn training_phase(&mut self, _record: &PhaseRecord) -> Result<(), RecordError> {
        Ok(())
    }
    /// A split was evaluated at a checkpoint (its line of `eval.jsonl`).
    fn evaluation(&mut self, _record: &EvalRecord) -> Result<(), RecordError> {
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

/// Several recorders fed the same episodes and records (`--record-rerun` with `--record-mcap`).
pub struct Fanout(pub Vec<Box<dyn Recorder>>);

impl Recorder for Fanout {
    fn checkpoint(&mut self, env_steps: u64) -> Result<(), RecordError> {
        self.0.iter_mut().try_for_each(|r| r.checkpoint(env_steps))
    }
    fn begin_episode(&mut self, split: &str, index: u32, seed: u64) -> Result<(), RecordError> {
        self.0.iter_mut().try_for_each(|r| r.begin_episode(split, index, seed))
    }
    fn step(&mut self, step: &RecordedStep<'_>) -> Result<(), RecordError> {
        self.0.iter_mut().try_for_each(|r| r.step(step))
    }
    fn end_episode(&mut self, success: bool, return_: f64, length: u32) -> Result<(), RecordError> {
        self.0.iter_mut().try_for_each(|r| r.end_episode(success, return_, length))
    }
    fn training_phase(&mut self, record: &PhaseRecord) -> Result<(), RecordError> {
        self.0.iter_mut().try_for_each(|r| r.training_phase(record))
    }
    fn evaluation(&mut self, record: &EvalRecord) -> Result<(), RecordError> {
        self.0.iter_mut().try_for_each(|r| r.evaluation(record))
    }
    fn finish(&mut self) -> Result<(), RecordError> {
        self.0.iter_mut().try_for_each(|r| r.finish())
    }
}
