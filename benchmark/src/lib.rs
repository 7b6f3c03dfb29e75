//! # spp-benchmark
//!
//! The contract and the harness of spp-bench, a benchmark for reset-minimizing reinforcement
//! learning: agents learn mostly without resets and are judged on success per reset spent.
//!
//! - [`Task`]: a world with a goal space; [`ResetRegime`]: the baseline that decides goals and
//!   resets; [`Agent`]: what a submission implements.
//! - [`harness`]: the phase loop over K envs with exact reset accounting, checkpoints,
//!   resuming and seeded evaluation; [`results`]: the versioned records it writes.
//! - [`check_task`]: the task checker every registered task passes.
//!
//! This crate depends on no simulator or renderer.

pub mod agent;
pub mod checker;
pub mod goal;
pub mod harness;
pub mod measure_config;
pub mod measure_state;
pub mod names;
pub mod observation;
pub mod record;
pub mod regime;
pub mod results;
pub mod rng;
pub mod scene;
pub mod space;
pub mod split;
pub mod stats;
pub mod step_count;
pub mod task;
pub mod task_factory;
pub mod task_id;

pub use agent::{ActInput, ActMode, Agent, AgentError, Transition};
pub use checker::{check_task, CheckFailure, CheckReport};
pub use goal::{Goal, GoalKind};
pub use measure_config::{EntropyKey, KeyThreshold, MeasureThresholds, NTolMode};
pub use measure_state::MeasureState;
pub use names::UnknownName;
pub use observation::{
    CameraSpec, Image, ObsMode, Observation, ObservationError, ObservationSpace,
};
pub use regime::{
    GoalContext, MeasureValue, PhaseDecision, PhaseSummary, RegimeError, ResetRegime, StepVerdict,
    StepView,
};
pub use rng::{derive_seed, eval_task_seed, stream, SeedPart, StreamRng};
pub use scene::{PrimitiveShape, ScenePrimitive};
pub use space::{Action, ActionError, BoxSpace, Space};
pub use split::{SplitDef, SplitError, SplitRole};
pub use step_count::format_steps;
pub use task::{
    LearnerDefaults, MeasureKey, SimFault, StepOutcome, Task, TaskDefaults, TaskError, TaskId,
    TaskMode, TaskSnapshot, TaskSpec,
};
pub use task_factory::{
    check_option_names, parse_option, TaskFactory, TaskOptionSpec, TaskOptions, TaskRequest,
};
