//! One training env: its task, regime instance, named RNG streams, counters and phase state.

use rand::RngCore;
use serde::{Deserialize, Serialize};

use crate::goal::GoalKind;
use crate::harness::counters::{Counters, ResetCause};
use crate::harness::scripted::{at_start, drive_scripted, solved, EpisodeStart, Scripts};
use crate::harness::HarnessError;
use crate::measure_state::MeasureState;
use crate::observation::Observation;
use crate::regime::{GoalContext, PhaseDecision, PhaseSummary, ResetRegime, StepVerdict, StepView};
use crate::results::{PhaseEnd, PhaseRecord, ScriptedReturn};
use crate::rng::{stream, StreamRng};
use crate::space::Action;
use crate::task::Task;

/// The state of the phase in progress.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PhaseState {
    /// The env's phase index.
    pub index: u64,
    /// Goal kind.
    pub goal_kind: GoalKind,
    /// Steps taken in the phase.
    pub length: u32,
    /// Sum of rewards.
    pub return_: f64,
    /// Steps spent in a ground-truth irreversible state.
    pub ground_truth_steps: u32,
    /// Env steps since the last reset.
    pub steps_since_reset: u64,
    /// Phases since the last reset (this one excluded).
    pub phases_since_reset: u64,
    /// Env steps in ground-truth irreversible states since the last reset.
    #[serde(default)]
    pub ground_truth_steps_since_reset: u64,
}

/// The RNG streams of one env (checkpointed with it).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EnvStreams {
    /// Seeds of `Task::reset`.
    pub reset: StreamRng,
    /// Goal sampling.
    pub goal: StreamRng,
    /// The regime's goal-kind choices.
    pub regime: StreamRng,
}

impl EnvStreams {
    /// The streams of env `index` under run seed `seed`.
    pub fn new(seed: u64, index: usize) -> Self {
        let i = index as u64;
        Self {
            reset: stream(seed, "reset", i),
            goal: stream(seed, "goal", i),
            regime: stream(seed, "regime", i),
        }
    }
}

/// A phase that ended at this lockstep, waiting for the agent's reset request and the decision.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PendingEnd {
    /// How the phase ended.
    pub end: PhaseEnd,
    /// Whether it reached its goal.
    pub success: bool,
    /// Whether it ended in a ground-truth irreversible state.
    pub ground_truth: bool,
    /// The fault that ended the phase, if one did.
    pub fault: Option<crate::task::SimFault>,
}

/// What one step of one env produced.
#[derive(Clone, Debug)]
pub(crate) struct StepResult {
    pub reward: f32,
    pub success: bool,
    pub terminated: bool,
    pub truncated: bool,
    pub failed_action: bool,
}

/// What resolving a phase end produced.
pub(crate) struct PhaseOutcome {
    pub record: PhaseRecord,
    pub final_observation: Observation,
}

/// One training env.
pub(crate) struct EnvSlot {
    pub index: usize,
    pub task: Box<dyn Task>,
    pub regime: Box<dyn ResetRegime>,
    pub streams: EnvStreams,
    pub counters: Counters,
    pub phase: PhaseState,
    pub measure: MeasureState,
    pub pending: Option<PendingEnd>,
    /// The oracles of scripted returns and solved starts (none for the protocol's regimes).
    pub scripts: Scripts,
    /// What follows every reset.
    pub start: EpisodeStart,
}

/// Most tries of a solved start (resets whose task the forward oracle could not solve).
const SOLVE_TRIES: u32 = 10;

impl EnvSlot {
    /// A new env, not yet reset.
    pub fn new(index: usize, seed: u64, task: Box<dyn Task>, regime: Box<dyn ResetRegime>) -> Self {
        Self {
            index,
            task,
            regime,
            streams: EnvStreams::new(seed, index),
            counters: Counters::default(),
            phase: PhaseState {
                index: 0,
                goal_kind: GoalKind::Task,
                length: 0,
                return_: 0.0,
                ground_truth_steps: 0,
                steps_since_reset: 0,
                phases_since_reset: 0,
                ground_truth_steps_since_reset: 0,
            },
            measure: MeasureState::default(),
            pending: None,
            scripts: Scripts::default(),
            start: EpisodeStart::Reset,
        }
    }

    /// Gives the env its scripted oracles and episode start.
    pub fn with_scripts(mut self, scripts: Scripts, start: EpisodeStart) -> Self {
        self.scripts = scripts;
        self.start = start;
        self
    }

    /// The goal kind after a reset (or a scripted return): the task goal, or the backward
    /// goal from a solved start.
    fn first_kind(&self) -> GoalKind {
        match self.start {
            EpisodeStart::Reset => GoalKind::Task,
            EpisodeStart::Solved => GoalKind::Backward,
        }
    }

    /// The env's initial reset (counted) and first task goal.
    pub fn start(&mut self, obs: &mut Observation) -> Result<(), HarnessError> {
        self.reset(ResetCause::Initial)?;
        self.begin_phase(self.first_kind())?;
        self.task.observe(obs).map_err(|e| HarnessError::task(self.index, e))?;
        Ok(())
    }

    fn reset(&mut self, cause: ResetCause) -> Result<(), HarnessError> {
        self.reset_once(cause)?;
        if self.start == EpisodeStart::Solved {
            self.solve_start(cause)?;
        }
        Ok(())
    }

    /// A solved start: the forward oracle drives the task from the reset until its goal holds
    /// (under the task goal), resetting again (a counted reset of the same cause) when it
    /// cannot within two phases.
    fn solve_start(&mut self, cause: ResetCause) -> Result<(), HarnessError> {
        let budget = 2 * self.task.spec().phase_len;
        for _ in 0..SOLVE_TRIES {
            let goal = self.task.sample_goal(GoalKind::Task, &mut self.streams.goal);
            self.task.set_goal(&goal).map_err(|e| HarnessError::task(self.index, e))?;
            let oracle = self.scripts.forward.as_mut().expect("built for solved starts");
            let drive = drive_scripted(
                self.task.as_mut(),
                oracle.as_mut(),
                self.index,
                budget,
                &solved,
                &mut |_, _, _| {},
            )?;
            self.count_scripted_steps(&drive);
            self.counters.scripted.solved_starts += 1;
            self.counters.scripted.solve_steps += u64::from(drive.steps);
            if drive.reached {
                return Ok(());
            }
            self.counters.scripted.unsolved_starts += 1;
            self.reset_once(cause)?;
        }
        Err(HarnessError::Config(format!(
            "env {}: the forward oracle solved none of {SOLVE_TRIES} resets in a row",
            self.index
        )))
    }

    /// Counts a scripted drive's steps as env steps (with their failed actions, repairs and
    /// ground-truth steps).
    fn count_scripted_steps(&mut self, drive: &crate::harness::ScriptedDrive) {
        let c = &mut self.counters;
        c.env_steps += u64::from(drive.steps);
        c.failed_actions += u64::from(drive.failed_actions);
        c.repairs += u64::from(drive.repairs);
        c.ground_truth_irreversible_steps += u64::from(drive.ground_truth_steps);
        c.faults += u64::from(drive.fault.is_some());
        self.phase.steps_since_reset += u64::from(drive.steps);
        self.phase.ground_truth_steps_since_reset += u64::from(drive.ground_truth_steps);
    }

    /// The `oracle-reset` return: the backward oracle drives the env until the task's
    /// start-state test holds, for at most two phases' steps.
    fn scripted_return(&mut self) -> Result<ScriptedReturn, HarnessError> {
        let budget = 2 * self.task.spec().phase_len;
        let oracle = self.scripts.backward.as_mut().expect("built for returning regimes");
        let drive = drive_scripted(
            self.task.as_mut(),
            oracle.as_mut(),
            self.index,
            budget,
            &at_start,
            &mut |_, _, _| {},
        )?;
        self.count_scripted_steps(&drive);
        let s = &mut self.counters.scripted;
        s.returns += 1;
        s.returns_reached += u64::from(drive.reached);
        s.return_steps += u64::from(drive.steps);
        Ok(ScriptedReturn { steps: drive.steps, reached: drive.reached })
    }

    fn reset_once(&mut self, cause: ResetCause) -> Result<(), HarnessError> {
        let seed = self.streams.reset.next_u64();
        self.task.reset(seed).map_err(|e| HarnessError::task(self.index, e))?;
        self.counters.count_reset(cause);
        if self.phase.ground_truth_steps_since_reset > 0 {
            self.counters.detector.ground_truth_stays_reset += 1;
            self.counters.detector.ground_truth_steps_before_reset +=
                self.phase.ground_truth_steps_since_reset;
        }
        self.phase.ground_truth_steps_since_reset = 0;
        self.phase.steps_since_reset = 0;
        self.phase.phases_since_reset = 0;
        self.regime.on_reset();
        Ok(())
    }

    fn begin_phase(&mut self, kind: GoalKind) -> Result<(), HarnessError> {
        let goal = self.task.sample_goal(kind, &mut self.streams.goal);
        self.task.set_goal(&goal).map_err(|e| HarnessError::task(self.index, e))?;
        self.phase.goal_kind = kind;
        self.phase.length = 0;
        self.phase.return_ = 0.0;
        self.phase.ground_truth_steps = 0;
        Ok(())
    }

    /// Applies one validated action and checks every phase-end condition.
    pub fn step(
        &mut self,
        action: &Action,
        obs: &mut Observation,
        phase_len: u32,
    ) -> Result<StepResult, HarnessError> {
        let out = self.task.step(action).map_err(|e| HarnessError::task(self.index, e))?;
        self.counters.env_steps += 1;
        self.counters.failed_actions += u64::from(out.failed_action);
        self.counters.repairs += u64::from(out.repairs);
        self.phase.length += 1;
        self.phase.return_ += f64::from(out.reward);
        self.phase.steps_since_reset += 1;
        self.task.measure_state(&mut self.measure);
        let ground_truth = self.task.ground_truth_irreversible();
        if ground_truth {
            self.counters.ground_truth_irreversible_steps += 1;
            self.phase.ground_truth_steps += 1;
            self.phase.ground_truth_steps_since_reset += 1;
        }
        let verdict = self.regime.on_step(&StepView {
            measure: &self.measure,
            ground_truth_irreversible: ground_truth,
            success: out.success,
            steps_since_reset: self.phase.steps_since_reset,
        });
        let mut out = out;
        if self.start == EpisodeStart::Solved && self.phase.goal_kind == GoalKind::Backward {
            // A backward phase from a solved start succeeds (and ends) by the start-state test,
            // not by the backward point goal (its reward terms stay the task's).
            let reached = at_start(self.task.as_ref());
            out.terminated = reached || (out.terminated && !out.success);
            out.success = reached;
        }
        let terminated = out.fault.is_none() && (out.success || out.terminated);
        let end = if out.fault.is_some() {
            self.counters.faults += 1;
            Some(PhaseEnd::Fault)
        } else if terminated {
            Some(PhaseEnd::Terminated)
        } else if verdict == StepVerdict::ResetNow {
            Some(PhaseEnd::GroundTruth)
        } else if self.phase.length >= phase_len {
            Some(PhaseEnd::Budget)
        } else {
            None
        };
        self.task.observe(obs).map_err(|e| HarnessError::task(self.index, e))?;
        let success = out.success && out.fault.is_none();
        if let Some(end) = end {
            self.pending =
                Some(PendingEnd { end, success, ground_truth, fault: out.fault.clone() });
        }
        Ok(StepResult {
            reward: out.reward,
            success,
            terminated,
            truncated: end.is_some() && !terminated,
            failed_action: out.failed_action,
        })
    }

    /// Counts a phase end of goal `kind` followed by `cause`'s reset (or none): phases,
    /// successes and the detector diagnostics.
    fn count_phase_end(&mut self, kind: GoalKind, pending: &PendingEnd, cause: Option<ResetCause>) {
        self.counters.phases += 1;
        self.counters.phases_by_goal_kind.bump(kind);
        let d = &mut self.counters.detector;
        if matches!(cause, Some(ResetCause::Regime | ResetCause::GroundTruth)) {
            d.regime_resets += 1;
            d.regime_resets_in_ground_truth += u64::from(pending.ground_truth);
        }
        if pending.ground_truth {
            d.ground_truth_phase_ends += 1;
            d.ground_truth_phase_ends_reset += u64::from(cause.is_some());
        }
        if pending.success {
            self.counters.successes.bump(kind);
        }
    }

    /// The goal kind after a phase end followed by `cause`'s reset, a scripted return
    /// (`returned`) or neither (the regime's choice).
    fn next_kind(
        &mut self,
        previous: GoalKind,
        cause: Option<ResetCause>,
        returned: bool,
    ) -> Result<GoalKind, HarnessError> {
        if let Some(cause) = cause {
            self.reset(cause)?;
            return Ok(self.first_kind());
        }
        self.phase.phases_since_reset += 1;
        if returned {
            return Ok(self.first_kind());
        }
        let context = GoalContext {
            previous_kind: previous,
            task_goal_satisfied: self.task.task_goal_satisfied(),
            phases_since_reset: self.phase.phases_since_reset,
        };
        Ok(self.regime.goal_kind(&context, &mut self.streams.regime))
    }

    /// Resolves a pending phase end: regime decision, optional reset, next goal, new observation.
    pub fn finish_phase(
        &mut self,
        agent_requested_reset: bool,
        obs: &mut Observation,
    ) -> Result<Option<PhaseOutcome>, HarnessError> {
        let Some(pending) = self.pending.take() else { return Ok(None) };
        let kind = self.phase.goal_kind;
        let decision = self.regime.on_phase_end(&PhaseSummary {
            goal_kind: kind,
            success: pending.success,
            length: self.phase.length,
            steps_since_reset: self.phase.steps_since_reset,
            ground_truth_irreversible: pending.ground_truth,
            agent_requested_reset,
        });
        let mut cause = match pending.end {
            PhaseEnd::Fault => Some(ResetCause::Fault),
            PhaseEnd::GroundTruth => Some(ResetCause::GroundTruth),
            _ if decision == PhaseDecision::Reset => Some(ResetCause::Regime),
            _ if agent_requested_reset => Some(ResetCause::Agent),
            _ => None,
        };
        let final_observation = std::mem::take(obs);
        let scripted_return =
            if cause == Some(ResetCause::Regime) && self.regime.returns_by_script() {
                let r = self.scripted_return()?;
                if r.reached {
                    cause = None;
                }
                Some(r)
            } else {
                None
            };
        self.count_phase_end(kind, &pending, cause);
        let mut record = PhaseRecord {
            env: self.index,
            phase: self.phase.index,
            total_steps: 0,
            total_resets: 0,
            env_steps: self.counters.env_steps,
            env_resets: 0,
            goal_kind: kind,
            length: self.phase.length,
            return_: self.phase.return_,
            success: pending.success,
            end: pending.end,
            ground_truth_irreversible: pending.ground_truth,
            ground_truth_steps: self.phase.ground_truth_steps,
            agent_requested_reset,
            reset: cause,
            fault: pending.fault,
            measures: self.regime.last_values(),
            scripted_return,
        };
        self.phase.index += 1;
        let next_kind = self.next_kind(kind, cause, scripted_return.is_some())?;
        self.begin_phase(next_kind)?;
        record.env_resets = self.counters.resets;
        self.task.observe(obs).map_err(|e| HarnessError::task(self.index, e))?;
        Ok(Some(PhaseOutcome { record, final_observation }))
    }
}
