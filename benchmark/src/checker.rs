//! The task checker, spp-bench's analogue of Gymnasium's env checker.
//!
//! [`check_task`] builds instances of a registered task for every split and observation mode
//! and checks: seeded determinism (two instances, one seed, one action sequence: bit-identical
//! observations and outcomes), observations inside their space and finite rewards, goals
//! honoured for every goal kind, measure states matching the declared keys, a positive phase
//! budget, and the snapshot/restore round trip (stepping after a restore repeats bit for bit).

use rand::RngCore;
use thiserror::Error;

use crate::goal::GoalKind;
use crate::measure_state::MeasureState;
use crate::observation::{Observation, ObservationSpace};
use crate::rng::{stream, StreamRng};
use crate::space::Action;
use crate::task::{StepOutcome, Task, TaskMode, TaskSpec};
use crate::task_factory::{TaskFactory, TaskOptions, TaskRequest};

/// A failed check.
#[derive(Debug, Error)]
#[error("task {task}, split {split}, {mode}: {check} failed: {detail}")]
pub struct CheckFailure {
    /// Task ID.
    pub task: String,
    /// Split.
    pub split: String,
    /// Observation and task mode.
    pub mode: String,
    /// Which check.
    pub check: &'static str,
    /// What was seen.
    pub detail: String,
}

/// What the checker covered.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct CheckReport {
    /// (split, observation mode, task mode) combinations checked.
    pub combinations: usize,
    /// Steps taken in total.
    pub steps: u64,
}

/// Steps per determinism run (kept small: the checker runs in CI for every task).
const STEPS: usize = 120;

fn outcome_bits(o: &StepOutcome) -> (u32, bool, bool, bool, bool, u32) {
    (o.reward.to_bits(), o.success, o.terminated, o.failed_action, o.fault.is_some(), o.repairs)
}

type Trace = Vec<((u32, bool, bool, bool, bool, u32), Observation)>;

/// Steps `task` with actions from `rng`, switching to a random goal whenever a phase ends.
fn roll(
    task: &mut dyn Task,
    rng: &mut StreamRng,
    goals: &mut StreamRng,
    n: usize,
) -> Result<Trace, String> {
    let space = task.spec().action_space.clone();
    let mut trace = Vec::with_capacity(n);
    for _ in 0..n {
        let action: Action = space.sample(rng);
        let out = task.step(&action).map_err(|e| e.to_string())?;
        if !out.reward.is_finite() {
            return Err(format!("reward {} is not finite", out.reward));
        }
        let mut obs = Observation::default();
        task.observe(&mut obs).map_err(|e| e.to_string())?;
        let ended = out.success || out.terminated;
        trace.push((outcome_bits(&out), obs));
        if out.fault.is_some() {
            task.reset(rng.next_u64()).map_err(|e| e.to_string())?;
        }
        if ended || out.fault.is_some() {
            let g = task.sample_goal(GoalKind::Random, goals);
            task.set_goal(&g).map_err(|e| e.to_string())?;
        }
    }
    Ok(trace)
}

fn same(a: &Trace, b: &Trace) -> Option<usize> {
    a.iter().zip(b).position(|(x, y)| x.0 != y.0 || !x.1.bit_eq(&y.1)).or_else(|| {
        if a.len() == b.len() {
            None
        } else {
            Some(a.len().min(b.len()))
        }
    })
}

/// Runs every check on every split and observation mode of `factory`.
pub fn check_task(
    factory: &dyn TaskFactory,
    options: &TaskOptions,
) -> Result<CheckReport, CheckFailure> {
    let mut report = CheckReport::default();
    let id = factory.id().to_string();
    for split in factory.splits() {
        for obs_mode in factory.obs_modes() {
            for mode in [TaskMode::Train, TaskMode::Eval] {
                let fail = |check: &'static str, detail: String| CheckFailure {
                    task: id.clone(),
                    split: split.name.clone(),
                    mode: format!("{obs_mode} observations, {mode:?} mode"),
                    check,
                    detail,
                };
                let req = TaskRequest { split, mode, obs_mode, options, env: 0 };
                let build = || factory.make(&req).map_err(|e| fail("construction", e.to_string()));
                let (mut a, mut b) = (build()?, build()?);
                report.steps += check_instance(a.as_mut(), b.as_mut(), &fail)?;
                report.combinations += 1;
            }
        }
    }
    Ok(report)
}

fn check_instance(
    a: &mut dyn Task,
    b: &mut dyn Task,
    fail: &dyn Fn(&'static str, String) -> CheckFailure,
) -> Result<u64, CheckFailure> {
    let spec = a.spec().clone();
    if spec.phase_len == 0 || spec.defaults.eval_episode_len == 0 {
        return Err(fail("phase budget", "phase_len and eval_episode_len must be positive".into()));
    }
    let space = spec.observation_space.clone();
    let start = |t: &mut dyn Task, seed: u64| -> Result<Observation, CheckFailure> {
        t.reset(seed).map_err(|e| fail("reset", e.to_string()))?;
        let g = t.sample_goal(GoalKind::Task, &mut stream(seed, "goal", 0));
        t.set_goal(&g).map_err(|e| fail("set_goal", e.to_string()))?;
        let mut o = Observation::default();
        t.observe(&mut o).map_err(|e| fail("observe", e.to_string()))?;
        space.check(&o).map_err(|e| fail("observation space", e.to_string()))?;
        Ok(o)
    };
    // Seeded determinism.
    let (oa, ob) = (start(a, 11)?, start(b, 11)?);
    if !oa.bit_eq(&ob) {
        return Err(fail(
            "seeded determinism",
            "one seed gave two different start observations".into(),
        ));
    }
    let distinct = (12..17).map(|s| start(b, s)).collect::<Result<Vec<_>, _>>()?;
    if distinct.iter().all(|o| o.bit_eq(&oa)) {
        return Err(fail("seed use", "six seeds gave the same start observation".into()));
    }
    start(b, 11)?;
    let run = |t: &mut dyn Task| {
        roll(t, &mut stream(5, "actions", 0), &mut stream(5, "goals", 0), STEPS)
            .map_err(|e| fail("step", e))
    };
    let (ta, tb) = (run(a)?, run(b)?);
    if let Some(i) = same(&ta, &tb) {
        return Err(fail("seeded determinism", format!("trajectories differ at step {i}")));
    }
    for (i, (_, o)) in ta.iter().enumerate() {
        space.check(o).map_err(|e| fail("observation space", format!("step {i}: {e}")))?;
    }
    check_measure_state(a, &spec, fail)?;
    check_goals(a, &space, fail)?;
    // Snapshot / restore round trip.
    let snap = a.snapshot().map_err(|e| fail("snapshot", e.to_string()))?;
    let after = run(a)?;
    a.restore(&snap).map_err(|e| fail("restore", e.to_string()))?;
    let again = run(a)?;
    if let Some(i) = same(&after, &again) {
        return Err(fail(
            "snapshot/restore",
            format!("stepping after a restore differs at step {i}"),
        ));
    }
    b.restore(&snap).map_err(|e| fail("restore", e.to_string()))?;
    let on_other = run(b)?;
    if let Some(i) = same(&after, &on_other) {
        return Err(fail(
            "snapshot/restore",
            format!("restoring into another instance differs at step {i}"),
        ));
    }
    Ok(5 * STEPS as u64)
}

/// Every measure key of `spec` is in the task's measure state, finite, of its dimension.
fn check_measure_state(
    a: &mut dyn Task,
    spec: &TaskSpec,
    fail: &dyn Fn(&'static str, String) -> CheckFailure,
) -> Result<(), CheckFailure> {
    let mut m = MeasureState::default();
    a.measure_state(&mut m);
    for key in &spec.measure_keys {
        match m.get(&key.name) {
            Some(v) if v.len() == key.dim && v.iter().all(|x| x.is_finite()) => {}
            other => {
                return Err(fail(
                    "measure state",
                    format!("key `{}` is {other:?}, dim {}", key.name, key.dim),
                ))
            }
        }
    }
    Ok(())
}

/// Each goal kind asked for is the kind drawn, is taken, and shows in the observation.
fn check_goals(
    a: &mut dyn Task,
    space: &ObservationSpace,
    fail: &dyn Fn(&'static str, String) -> CheckFailure,
) -> Result<(), CheckFailure> {
    for kind in GoalKind::ALL {
        let g = a.sample_goal(kind, &mut stream(3, "goal-check", kind.index() as u64));
        if g.kind != kind {
            return Err(fail("goals", format!("asked for a {kind} goal, got a {} goal", g.kind)));
        }
        a.set_goal(&g).map_err(|e| fail("goals", e.to_string()))?;
        let mut o = Observation::default();
        a.observe(&mut o).map_err(|e| fail("goals", e.to_string()))?;
        if a.goal() != &g || o.goal_kind != Some(kind) {
            return Err(fail(
                "goals",
                format!("set a {kind} goal, the task reports {:?}", o.goal_kind),
            ));
        }
        space.check(&o).map_err(|e| fail("observation space", e.to_string()))?;
    }
    Ok(())
}
