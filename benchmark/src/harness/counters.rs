//! Exact step, reset, phase and success counters, per env and in total.

use serde::{Deserialize, Serialize};

use crate::goal::GoalKind;
use crate::harness::scripted::ScriptedCounts;

/// Why a reset happened.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ResetCause {
    /// The env's first reset at the start of training (it counts: DESIGN "Counting resets").
    Initial,
    /// The regime decided at a phase end (episodic, periodic, a measure firing).
    Regime,
    /// The agent requested it at a phase end.
    Agent,
    /// The regime ended the phase at once on the task's ground-truth test (FB-RL+GT).
    GroundTruth,
    /// The simulation became physically invalid.
    Fault,
}

impl ResetCause {
    /// All causes, in a fixed order (their codes in the Python package's `info`).
    pub const ALL: [ResetCause; 5] = [
        ResetCause::Initial,
        ResetCause::Regime,
        ResetCause::Agent,
        ResetCause::GroundTruth,
        ResetCause::Fault,
    ];

    /// Stable name used in records (`ground-truth`).
    pub fn as_str(self) -> &'static str {
        match self {
            ResetCause::Initial => "initial",
            ResetCause::Regime => "regime",
            ResetCause::Agent => "agent",
            ResetCause::GroundTruth => "ground-truth",
            ResetCause::Fault => "fault",
        }
    }

    /// Position in [`ResetCause::ALL`].
    pub fn index(self) -> usize {
        Self::ALL.iter().position(|&c| c == self).unwrap_or(0)
    }
}

/// Resets by cause.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct ResetCounts {
    /// Initial resets (K per run).
    pub initial: u64,
    /// Regime decisions.
    pub regime: u64,
    /// Agent requests.
    pub agent: u64,
    /// Ground-truth resets.
    pub ground_truth: u64,
    /// Fault resets.
    pub fault: u64,
}

impl ResetCounts {
    fn slot(&mut self, cause: ResetCause) -> &mut u64 {
        match cause {
            ResetCause::Initial => &mut self.initial,
            ResetCause::Regime => &mut self.regime,
            ResetCause::Agent => &mut self.agent,
            ResetCause::GroundTruth => &mut self.ground_truth,
            ResetCause::Fault => &mut self.fault,
        }
    }
}

/// A count per goal kind.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct PerGoalKind {
    /// Task goals.
    pub task: u64,
    /// Random goals.
    pub random: u64,
    /// Backward goals.
    pub backward: u64,
}

impl PerGoalKind {
    /// Adds one to `kind`'s count.
    pub fn bump(&mut self, kind: GoalKind) {
        match kind {
            GoalKind::Task => self.task += 1,
            GoalKind::Random => self.random += 1,
            GoalKind::Backward => self.backward += 1,
        }
    }

    /// Sum over kinds.
    pub fn total(&self) -> u64 {
        self.task + self.random + self.backward
    }

    fn add(&mut self, o: &PerGoalKind) {
        self.task += o.task;
        self.random += o.random;
        self.backward += o.backward;
    }
}

/// How the regime's resets line up with the task's ground-truth irreversibility test
/// (detector diagnostics: no baseline of the paper reports them).
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct DetectorCounts {
    /// Resets the regime decided (at a phase end or at once on the ground truth).
    pub regime_resets: u64,
    /// Of those, resets at a phase end in a ground-truth irreversible state.
    pub regime_resets_in_ground_truth: u64,
    /// Phases that ended in a ground-truth irreversible state.
    pub ground_truth_phase_ends: u64,
    /// Ground-truth irreversible phase ends followed by a reset (any cause).
    pub ground_truth_phase_ends_reset: u64,
    /// Env steps spent in ground-truth irreversible states before the reset that ended them.
    pub ground_truth_steps_before_reset: u64,
    /// Resets that ended a stay in ground-truth irreversible states.
    pub ground_truth_stays_reset: u64,
}

impl DetectorCounts {
    /// Fraction of the regime's resets that came in a ground-truth irreversible state.
    pub fn precision(&self) -> Option<f64> {
        (self.regime_resets > 0)
            .then(|| self.regime_resets_in_ground_truth as f64 / self.regime_resets as f64)
    }

    /// Fraction of ground-truth irreversible phase ends that were followed by a reset.
    pub fn recall(&self) -> Option<f64> {
        (self.ground_truth_phase_ends > 0).then(|| {
            self.ground_truth_phase_ends_reset as f64 / self.ground_truth_phase_ends as f64
        })
    }

    /// Mean env steps spent in ground-truth irreversible states before a reset ended the stay.
    pub fn mean_steps_before_reset(&self) -> Option<f64> {
        (self.ground_truth_stays_reset > 0).then(|| {
            self.ground_truth_steps_before_reset as f64 / self.ground_truth_stays_reset as f64
        })
    }

    fn add(&mut self, o: &DetectorCounts) {
        self.regime_resets += o.regime_resets;
        self.regime_resets_in_ground_truth += o.regime_resets_in_ground_truth;
        self.ground_truth_phase_ends += o.ground_truth_phase_ends;
        self.ground_truth_phase_ends_reset += o.ground_truth_phase_ends_reset;
        self.ground_truth_steps_before_reset += o.ground_truth_steps_before_reset;
        self.ground_truth_stays_reset += o.ground_truth_stays_reset;
    }
}

/// The exact counters of one env, or of a whole run (their sum).
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Counters {
    /// Env steps taken.
    pub env_steps: u64,
    /// Resets spent, all causes.
    pub resets: u64,
    /// Resets by cause.
    pub resets_by_cause: ResetCounts,
    /// Phases completed.
    pub phases: u64,
    /// Phases completed, by goal kind.
    pub phases_by_goal_kind: PerGoalKind,
    /// Successful phases, by goal kind.
    pub successes: PerGoalKind,
    /// Failed (blocked or ineffective) actions.
    pub failed_actions: u64,
    /// Simulation faults (each also caused a fault reset).
    pub faults: u64,
    /// In-place repairs of invalid objects (not resets).
    pub repairs: u64,
    /// Env steps spent in a ground-truth irreversible state.
    pub ground_truth_irreversible_steps: u64,
    /// Detector diagnostics.
    pub detector: DetectorCounts,
    /// Scripted drives (`oracle-reset` returns, solved starts); left out of records when
    /// nothing was scripted.
    #[serde(default, skip_serializing_if = "ScriptedCounts::is_zero")]
    pub scripted: ScriptedCounts,
}

impl Counters {
    /// Counts one reset of `cause`.
    pub fn count_reset(&mut self, cause: ResetCause) {
        self.resets += 1;
        *self.resets_by_cause.slot(cause) += 1;
    }

    /// Adds `other` into `self` (totals over envs).
    pub fn add(&mut self, other: &Counters) {
        self.env_steps += other.env_steps;
        self.resets += other.resets;
        let (a, b) = (&mut self.resets_by_cause, &other.resets_by_cause);
        a.initial += b.initial;
        a.regime += b.regime;
        a.agent += b.agent;
        a.ground_truth += b.ground_truth;
        a.fault += b.fault;
        self.phases += other.phases;
        self.phases_by_goal_kind.add(&other.phases_by_goal_kind);
        self.successes.add(&other.successes);
        self.failed_actions += other.failed_actions;
        self.faults += other.faults;
        self.repairs += other.repairs;
        self.ground_truth_irreversible_steps += other.ground_truth_irreversible_steps;
        self.detector.add(&other.detector);
        self.scripted.add(&other.scripted);
    }

    /// The sum of `parts`.
    pub fn sum<'a>(parts: impl IntoIterator<Item = &'a Counters>) -> Counters {
        let mut total = Counters::default();
        for p in parts {
            total.add(p);
        }
        total
    }
}
