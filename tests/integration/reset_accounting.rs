//! Exact step, reset and phase accounting of the phase loop, with real line-world dynamics.

use crate::common;

use common::{config, line, trainer, AlwaysReset, Constant};
use spp_benchmark::harness::ResetCause;
use spp_benchmark::results::{MemoryOutput, PhaseEnd};
use spp_benchmark::GoalKind;

fn out() -> MemoryOutput {
    MemoryOutput { keep_phases: true, ..Default::default() }
}

#[test]
fn episodic_resets_after_every_phase_and_counts_the_initial_resets() {
    // Staying put never succeeds: every phase runs its 50-step budget. 4 envs x 200 steps.
    let f = line();
    let mut t = trainer(f.as_ref(), config(4, 800, 800, &[]), 1, "episodic");
    let mut o = out();
    let s = t.run(&mut Constant(1), &mut o, &mut ()).unwrap();
    assert_eq!(s.totals.env_steps, 800);
    assert_eq!(s.totals.phases, 16);
    assert_eq!(s.totals.resets, 4 + 16);
    assert_eq!(s.totals.resets_by_cause.initial, 4);
    assert_eq!(s.totals.resets_by_cause.regime, 16);
    assert_eq!(o.phases.len(), 16);
    assert!(o
        .phases
        .iter()
        .all(|p| p.length == 50 && p.end == PhaseEnd::Budget && p.goal_kind == GoalKind::Task));
    for c in t.env_counters() {
        assert_eq!((c.env_steps, c.resets, c.phases), (200, 5, 4));
    }
    // total_resets in records is the running total in env order.
    let last = o.phases.last().unwrap();
    assert_eq!((last.total_steps, last.total_resets), (800, 20));
}

#[test]
fn periodic_resets_at_the_first_phase_end_after_n_steps() {
    // Phase ends at 50, 100, 150 (150 >= 120: reset), 200 (50 since the reset: continue).
    let f = line();
    let mut t = trainer(f.as_ref(), config(3, 600, 600, &[]), 1, "periodic-120");
    let mut o = out();
    let s = t.run(&mut Constant(1), &mut o, &mut ()).unwrap();
    assert_eq!(s.totals.resets, 3 + 3);
    let resets: Vec<u64> =
        o.phases.iter().filter(|p| p.env == 0).map(|p| u64::from(p.reset.is_some())).collect();
    assert_eq!(resets, [0, 0, 1, 0]);
    // The first goal after a reset is the task goal.
    let env0: Vec<_> = o.phases.iter().filter(|p| p.env == 0).collect();
    assert_eq!(env0[3].goal_kind, GoalKind::Task);
}

#[test]
fn fb_rl_gt_resets_the_step_the_object_falls_and_alternates_goals() {
    // Walking left from cells 4..=8 with no slip falls into the pit within 8 steps.
    let f = line();
    let mut t = trainer(f.as_ref(), config(2, 200, 200, &[]), 1, "fb-rl-gt-10k");
    let mut o = out();
    let s = t.run(&mut Constant(0), &mut o, &mut ()).unwrap();
    assert!(s.totals.resets_by_cause.ground_truth > 0);
    for p in &o.phases {
        assert_eq!(p.end, PhaseEnd::GroundTruth);
        assert_eq!(p.reset, Some(ResetCause::GroundTruth));
        assert_eq!(p.ground_truth_steps, 1, "the phase ends on the first step in the pit");
        assert!(p.length <= 8);
    }
    assert_eq!(s.totals.resets, 2 + o.phases.len() as u64);

    // Staying put: phases end by budget and alternate forward and backward goals.
    let mut t = trainer(f.as_ref(), config(1, 200, 200, &[]), 1, "fb-rl-gt-10k");
    let mut o = out();
    t.run(&mut Constant(1), &mut o, &mut ()).unwrap();
    let kinds: Vec<GoalKind> = o.phases.iter().map(|p| p.goal_kind).collect();
    assert_eq!(kinds, [GoalKind::Task, GoalKind::Backward, GoalKind::Task, GoalKind::Backward]);
}

#[test]
fn agent_requested_resets_are_counted_like_any_other() {
    let f = line();
    let mut t = trainer(f.as_ref(), config(2, 400, 400, &[]), 1, "agent");
    let s = t.run(&mut AlwaysReset, &mut out(), &mut ()).unwrap();
    assert_eq!(s.totals.phases, 8);
    assert_eq!(s.totals.resets_by_cause.agent, 8);
    assert_eq!(s.totals.resets, 2 + 8);
    // Under `agent` an agent that never asks never resets.
    let mut t = trainer(f.as_ref(), config(2, 400, 400, &[]), 1, "agent");
    let s = t.run(&mut Constant(1), &mut out(), &mut ()).unwrap();
    assert_eq!(s.totals.resets, 2);
}

#[test]
fn successes_end_phases_and_are_counted_by_goal_kind() {
    let f = line();
    let mut t = trainer(f.as_ref(), config(2, 2000, 2000, &[]), 1, "periodic-10k");
    let mut oracle = spp_tasks::line::LineOracle;
    let mut o = out();
    let s = t.run(&mut oracle, &mut o, &mut ()).unwrap();
    assert_eq!(s.totals.phases, o.phases.len() as u64);
    assert!(o.phases.iter().all(|p| p.success && p.end == PhaseEnd::Terminated && p.length <= 15));
    assert_eq!(s.totals.successes.total(), s.totals.phases);
    assert!(s.totals.successes.task > 0 && s.totals.successes.random > 0);
    assert_eq!(s.totals.resets, 2);
}

#[test]
fn training_stops_at_the_first_lockstep_reaching_train_steps() {
    let f = line();
    let mut t = trainer(f.as_ref(), config(3, 100, 40, &["far"]), 1, "episodic");
    let mut o = out();
    let s = t.run(&mut Constant(1), &mut o, &mut ()).unwrap();
    assert_eq!(s.totals.env_steps, 102, "34 locksteps of 3 envs");
    let at: Vec<u64> = o.evals.iter().map(|e| e.total_steps).collect();
    assert_eq!(at, [42, 81, 102], "checkpoints at the first lockstep past 40, 80 and at the end");
}

#[test]
fn invalid_agent_actions_are_typed_errors_naming_value_and_space() {
    let f = line();
    let mut t = trainer(f.as_ref(), config(2, 100, 100, &[]), 1, "episodic");
    let err = t.run(&mut Constant(7), &mut out(), &mut ()).unwrap_err().to_string();
    assert!(err.contains("index 7") && err.contains("Discrete(3)"), "{err}");
}
