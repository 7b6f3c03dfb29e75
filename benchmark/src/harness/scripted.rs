//! Driving one task with a scripted agent (an oracle) until a test holds: the way back of the
//! `oracle-reset` regime, the forward drive of a solved start, and the oracles' own checks.

use crate::agent::{ActInput, ActMode, Agent};
use crate::harness::HarnessError;
use crate::observation::Observation;
use crate::rng::stream;
use crate::space::Action;
use crate::task::{SimFault, StepOutcome, Task};

/// What a scripted drive did.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ScriptedDrive {
    /// Env steps taken.
    pub steps: u32,
    /// The test held when the drive stopped.
    pub reached: bool,
    /// Steps spent in a ground-truth irreversible state.
    pub ground_truth_steps: u32,
    /// The fault that stopped the drive, if one did.
    pub fault: Option<SimFault>,
    /// Failed actions among the steps.
    pub failed_actions: u32,
    /// In-place repairs made during the steps.
    pub repairs: u32,
}

/// Steps `task` (env slot `env`) with `agent`'s actions until `done(task)` holds (checked
/// before every step, so a state that already passes takes no step), a step faults, or
/// `budget` steps are spent; `on_step` sees each outcome. The agent gets an empty observation
/// and the task's privileged state (scripted agents read only that) and must draw no random
/// numbers: its stream is a fixed one, the same at every drive.
pub fn drive_scripted(
    task: &mut dyn Task,
    agent: &mut dyn Agent,
    env: usize,
    budget: u32,
    done: &dyn Fn(&dyn Task) -> bool,
    on_step: &mut dyn FnMut(&dyn Task, &Action, &StepOutcome),
) -> Result<ScriptedDrive, HarnessError> {
    let observations = [Observation::default()];
    let mut rngs = [stream(0, "scripted", env as u64)];
    let mut drive = ScriptedDrive::default();
    let space = task.spec().action_space.clone();
    while drive.steps < budget {
        if done(task) {
            drive.reached = true;
            return Ok(drive);
        }
        let privileged = [task.privileged_state()];
        let actions = agent
            .act(ActInput {
                observations: &observations,
                envs: &[env],
                phase_start: &[drive.steps == 0],
                rngs: &mut rngs,
                privileged: &privileged,
                mode: ActMode::Eval { greedy: true },
            })
            .map_err(HarnessError::Agent)?;
        let [action] = <[Action; 1]>::try_from(actions)
            .map_err(|a| HarnessError::ActionCount { got: a.len(), expected: 1 })?;
        space.validate(&action).map_err(|e| HarnessError::invalid_action(env, e, &space))?;
        let out = task.step(&action).map_err(|e| HarnessError::task(env, e))?;
        drive.steps += 1;
        drive.ground_truth_steps += u32::from(task.ground_truth_irreversible());
        drive.failed_actions += u32::from(out.failed_action);
        drive.repairs += out.repairs;
        on_step(task, &action, &out);
        if out.fault.is_some() {
            drive.fault = out.fault;
            return Ok(drive);
        }
    }
    drive.reached = done(task);
    Ok(drive)
}
