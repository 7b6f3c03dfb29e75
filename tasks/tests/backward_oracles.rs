//! The backward oracles with real physics: after the forward oracle solves a reset's task,
//! the backward oracle brings the state back into the split's start-state support (the
//! task's own `start_state_reached` test), and the test it meets is the reset's own.

use std::collections::BTreeMap;

use rand::SeedableRng;
use spp_benchmark::harness::drive_scripted;
use spp_benchmark::{GoalKind, ObsMode, StreamRng, Task, TaskFactory, TaskMode, TaskRequest};

fn factory(name: &str) -> Box<dyn TaskFactory> {
    spp_tasks::task_factories().unwrap().into_iter().find(|f| f.id().name == name).unwrap()
}

fn make(f: &dyn TaskFactory, split: &str) -> Box<dyn Task> {
    let options = BTreeMap::new();
    f.make(&TaskRequest {
        split: f.split(split).unwrap(),
        mode: TaskMode::Eval,
        obs_mode: ObsMode::State,
        options: &options,
        env: 0,
    })
    .unwrap()
}

fn start_ok(t: &dyn Task) -> bool {
    t.start_state_reached() == Some(true)
}

/// Resets with `seed`, solves the task goal with the forward oracle, then drives back with the
/// backward oracle; returns (forward steps, backward steps, back reached).
fn round_trip(name: &str, split: &str, seed: u64) -> (u32, u32, bool) {
    let f = factory(name);
    let mut t = make(f.as_ref(), split);
    t.reset(seed).unwrap();
    let mut rng = StreamRng::seed_from_u64(seed);
    let goal = t.sample_goal(GoalKind::Task, &mut rng);
    t.set_goal(&goal).unwrap();
    let spec = t.spec().clone();
    let mut fwd = f.oracle(&spec).unwrap();
    let solved = |t: &dyn Task| t.task_goal_satisfied();
    let forward =
        drive_scripted(t.as_mut(), fwd.as_mut(), 0, 600, &solved, &mut |_, _, _| {}).unwrap();
    assert!(forward.reached, "{name}/{split} seed {seed}: forward oracle failed");
    assert!(!start_ok(t.as_ref()), "{name}/{split} seed {seed}: a solved task is no start state");
    let back_goal = t.sample_goal(GoalKind::Backward, &mut rng);
    t.set_goal(&back_goal).unwrap();
    let mut back = f.backward_oracle(&spec).unwrap();
    let backward =
        drive_scripted(t.as_mut(), back.as_mut(), 0, 900, &start_ok, &mut |_, _, _| {}).unwrap();
    assert!(backward.fault.is_none(), "{name}/{split} seed {seed}: {:?}", backward.fault);
    (forward.steps, backward.steps, backward.reached)
}

#[test]
fn every_reset_is_a_start_state_by_the_tasks_own_test() {
    for (name, splits) in [
        ("spp", &["train", "pos-ood", "pos-ood-wide"][..]),
        ("sawyer-peg", &["in-domain", "novel-box"][..]),
        ("line", &["train", "far"][..]),
    ] {
        let f = factory(name);
        for split in splits {
            let mut t = make(f.as_ref(), split);
            for seed in 0..6 {
                t.reset(seed).unwrap();
                assert!(start_ok(t.as_ref()), "{name}/{split}: reset {seed} fails the start test");
            }
        }
    }
}

#[test]
fn the_spp_backward_oracle_takes_the_object_out_and_the_robot_home() {
    for (split, seed) in [("train", 0), ("train", 3), ("pos-ood", 1), ("pos-ood", 4)] {
        let (fwd, back, reached) = round_trip("spp", split, seed);
        eprintln!("spp/{split} seed {seed}: forward {fwd}, back {back}");
        assert!(reached, "spp/{split} seed {seed}: not back after {back} steps (forward {fwd})");
    }
}

#[test]
fn the_sawyer_peg_backward_oracle_pulls_the_peg_out_and_lays_it_down() {
    for (split, seed) in [("in-domain", 0), ("in-domain", 5), ("novel-box", 2)] {
        let (fwd, back, reached) = round_trip("sawyer-peg", split, seed);
        eprintln!("sawyer-peg/{split} seed {seed}: forward {fwd}, back {back}");
        assert!(reached, "sawyer-peg/{split} seed {seed}: not back after {back} steps ({fwd})");
    }
}

#[test]
fn objectnav_has_no_backward_oracle_and_no_start_test() {
    let f = factory("objectnav");
    let t = make(f.as_ref(), "train");
    assert!(f.backward_oracle(t.spec()).is_none());
    assert_eq!(t.start_state_reached(), None);
}
