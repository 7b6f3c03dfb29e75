//! The per-phase step timings a profiling run accumulates inside the task (their own module:
//! the task holds them and the profiler reads them, without the two importing each other).

/// The phases of a step that [`StepTimes`] times.
pub(super) const PHASES: [&str; 4] = [
    "hand move (IK + collision checks)",
    "fingers (grasp test)",
    "physics step (2 substeps)",
    "peg validity (penetration queries)",
];

/// Accumulated nanoseconds per step phase, while profiling.
#[derive(Clone, Debug, Default)]
pub(super) struct StepTimes {
    /// Nanoseconds per phase of [`PHASES`].
    pub ns: [u64; 4],
}
