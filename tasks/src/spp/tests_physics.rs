//! SPP's reward terms, success tests, failed actions and the ground-truth irreversibility
//! test, with real physics.

use glam::Vec3;
use rand::SeedableRng;
use spp_benchmark::{Action, GoalKind, StreamRng, Task};

use super::layout::{TABLE_TOP, WALLS};
use super::motion::{ARM, BASE, LIFT};
use super::tests::{run_oracle, task};
use super::*;

const MOVE_AHEAD: u32 = 0;
const LIFT_DOWN: u32 = 3;
const ARM_IN: u32 = 5;
const WRIST_PLUS: u32 = 6;
const PICK_UP: u32 = 8;
const RELEASE: u32 = 9;

fn step(t: &mut SppTask, a: u32) -> spp_benchmark::StepOutcome {
    t.step(&Action::Discrete(a)).unwrap()
}

/// Moves configuration entry `dof` to `target` (on its 5 cm grid) one action at a time.
fn drive(t: &mut SppTask, dof: usize, target: f64) {
    for _ in 0..80 {
        let d = target - t.configuration()[dof];
        if d.abs() < MOVE_STEP / 2.0 {
            return;
        }
        let a = (dof * 2) as u32 + u32::from(d < 0.0);
        assert!(!step(t, a).failed_action, "move of dof {dof} toward {target} was blocked");
    }
}

#[test]
fn shaping_terms_are_the_distance_decreases() {
    let mut t = task("train", 1);
    t.reset(3).unwrap();
    let (h0, o0, g0) = (t.hand(), t.object(), t.goal_position());
    let out = step(&mut t, WRIST_PLUS);
    let (h1, o1, g1) = (t.hand(), t.object(), t.goal_position());
    let expect =
        reward::STEP + (h0.distance(o0) - h1.distance(o1)) + (o0.distance(g0) - o1.distance(g1));
    assert!(!out.failed_action && !out.success);
    assert!((out.reward - expect).abs() < 1e-5, "{} vs {expect}", out.reward);
    assert!(h0.distance(h1) > 0.001, "the wrist turned the hand");
}

#[test]
fn failed_actions_cost_the_penalty_and_move_nothing() {
    let mut t = task("train", 1);
    t.reset(4).unwrap();
    let q = t.configuration();
    let out = step(&mut t, RELEASE);
    assert!(out.failed_action, "release with nothing held fails");
    assert!((out.reward - (reward::STEP + reward::FAILED)).abs() < 1e-4, "{}", out.reward);
    assert!(step(&mut t, PICK_UP).failed_action, "nothing within reach of the start pose");
    drive(&mut t, ARM, 0.0);
    assert!(step(&mut t, ARM_IN).failed_action, "the arm's joint limit");
    let q2 = t.configuration();
    assert_eq!(q2[ARM], 0.0);
    assert_eq!((q[LIFT], q[BASE]), (q2[LIFT], q2[BASE]));
}

#[test]
fn the_table_and_the_walls_block_moves() {
    let mut t = task("train", 1);
    t.reset(5).unwrap();
    drive(&mut t, ARM, 0.3);
    // Lower over the table until blocked: the hand stops just above the table top.
    let mut blocked = false;
    for _ in 0..20 {
        if step(&mut t, LIFT_DOWN).failed_action {
            blocked = true;
            break;
        }
    }
    let hand = t.hand();
    assert!(blocked && hand.z > TABLE_TOP && hand.z < TABLE_TOP + 0.1, "hand {hand:?}");
    drive(&mut t, LIFT, 0.75);
    drive(&mut t, ARM, 0.0);
    let mut n = 0;
    while !step(&mut t, MOVE_AHEAD).failed_action {
        n += 1;
        assert!(n < 100, "the wall never blocked the base");
    }
    let x = t.configuration()[BASE] as f32;
    assert!(x + 0.17 <= WALLS[1] && x + 0.17 + 0.05 > WALLS[1], "base stopped at {x}");
}

#[test]
fn the_oracle_puts_the_object_into_the_container_with_every_bonus() {
    let mut t = task("train", 1);
    t.reset(1).unwrap();
    let out = run_oracle(&mut t, 300);
    let last = out.last().unwrap();
    assert!(last.success && last.terminated, "oracle failed in {} steps", out.len());
    assert!(t.object_in_container() && !t.holding() && t.task_goal_satisfied());
    assert!(last.reward > reward::SUCCESS - 0.2, "success step reward {}", last.reward);
    let pickups = out.iter().filter(|o| o.reward > 0.5 && !o.success).count();
    assert_eq!(pickups, 1, "the +1 of the first pickup, once");
    assert!(out.iter().all(|o| o.fault.is_none()));
}

#[test]
fn a_point_goal_succeeds_within_five_centimetres() {
    let mut t = task("train", 1);
    t.reset(2).unwrap();
    let mut rng = StreamRng::seed_from_u64(9);
    let goal = t.sample_goal(GoalKind::Random, &mut rng);
    t.set_goal(&goal).unwrap();
    let out = run_oracle(&mut t, 300);
    assert!(out.last().unwrap().success, "point goal {:?} not reached", goal.target);
    let d = t.object().distance(Vec3::from_slice(&goal.target));
    assert!(d <= POINT_TOLERANCE, "{d}");
    assert!(goal.label.starts_with("Put red apple into ("), "{}", goal.label);
}

#[test]
fn the_backward_goal_puts_the_object_back_at_the_canonical_start() {
    let mut t = task("train", 1);
    t.reset(6).unwrap();
    run_oracle(&mut t, 300);
    let mut rng = StreamRng::seed_from_u64(1);
    let back = t.sample_goal(GoalKind::Backward, &mut rng);
    assert_eq!(Vec3::from_slice(&back.target), t.canonical_start());
    t.set_goal(&back).unwrap();
    let out = run_oracle(&mut t, 300);
    assert!(out.last().unwrap().success, "backward goal not reached in {} steps", out.len());
}

#[test]
fn pushing_the_object_off_the_table_is_ground_truth_irreversible() {
    let mut t = task("train", 1);
    t.reset(0).unwrap();
    assert!(!t.ground_truth_irreversible());
    // Hand beside the object on the robot's side of +x, at the object's height, then drive.
    let o = t.object();
    let h0 =
        t.hand() - Vec3::new(t.configuration()[BASE] as f32, -(t.configuration()[ARM] as f32), 0.0);
    drive(&mut t, ARM, f64::from(h0.y - o.y));
    drive(&mut t, BASE, f64::from(o.x - 0.15 - h0.x));
    for _ in 0..4 {
        step(&mut t, LIFT_DOWN);
    }
    assert!(t.hand().z < o.z + 0.04, "hand {:?} object {o:?}", t.hand());
    for _ in 0..40 {
        step(&mut t, MOVE_AHEAD);
        if t.ground_truth_irreversible() {
            break;
        }
    }
    for _ in 0..40 {
        step(&mut t, RELEASE);
    }
    assert!(t.ground_truth_irreversible(), "object at {:?}", t.object());
    assert!(t.object().z < TABLE_TOP);
}
