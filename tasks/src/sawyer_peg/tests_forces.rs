//! Sawyer-Peg's force-limited gripper with real physics: dynamic fingers that stop on the
//! peg, a grasp that holds a dynamic peg through a lift, blocked motions that fail instead of
//! squeezing, and the adversary that provokes no fault.

use glam::Vec3;
use spp_benchmark::Task;

use super::fingers::{GRASP_GAP, PEG_LAG_LIMIT};
use super::layout::{FINGER_OPEN, PEG_HALF};
use super::motion::PENETRATION_LIMIT;
use super::tests::{act, env, in_domain, novel_box, oracle_until_grasp, run_agent};
use super::SawyerPegAdversary;

/// Steps with `bins` (dx, dy, dz in -3..=3) and gripper `grip` until the hand is within 3 mm
/// of `to` (at most `max` steps); returns how many of them failed.
fn go_to(t: &mut super::SawyerPegTask, to: Vec3, grip: f32, max: usize) -> usize {
    let bin = |v: f32| ((v / 0.01 * 3.0).round() as i32).clamp(-3, 3);
    let mut failed = 0;
    for _ in 0..max {
        let d = to - t.tcp();
        if d.length() < 3e-3 {
            break;
        }
        failed +=
            usize::from(t.step(&act([bin(d.x), bin(d.y), bin(d.z)], grip)).unwrap().failed_action);
    }
    failed
}

#[test]
fn closing_fingers_are_dynamic_and_stop_on_the_peg_without_pressing_it_down() {
    for (config, seed) in [(in_domain(), 21), (novel_box(), 22), (in_domain(), 23)] {
        let mut t = env(config, seed);
        let mut deepest: f32 = 0.0;
        let steps = oracle_until_grasp(&mut t, 200, |t| deepest = deepest.max(t.peg_penetration()));
        assert!(steps.is_some(), "seed {seed}: the oracle grasps");
        let b = &t.bench;
        assert!(b.fingers.bodies.iter().all(|&f| !b.physics.is_kinematic(f)));
        assert!(!b.physics.is_kinematic(b.peg), "the held peg stays dynamic");
        // The fingers stand where they met the peg's 4 cm sides (1.5 cm open each).
        let contact = f64::from(PEG_HALF[1]) - 0.005;
        assert!((t.opening() - contact).abs() < 2e-3, "opening {}", t.opening());
        assert!(t.commanded_opening() < t.opening() - f64::from(GRASP_GAP));
        assert!(deepest < 1e-3, "seed {seed}: the peg was pressed {deepest} m into the table");
    }
}

#[test]
fn the_grasp_holds_a_dynamic_peg_through_a_lift_and_opening_drops_it() {
    let mut t = env(in_domain(), 24);
    oracle_until_grasp(&mut t, 200, |_| {}).unwrap();
    let start = t.peg_centre();
    let up = t.tcp() + Vec3::new(0.05, 0.05, 0.15);
    assert_eq!(go_to(&mut t, up, 1.0, 40), 0, "the lift is never blocked");
    let lifted = t.peg_centre() - start;
    assert!(t.holding() && lifted.z > 0.14, "the peg came along: {lifted}");
    let hold = t.bench.physics.pose(t.bench.hand) * t.state.grasp.unwrap().rel;
    assert!(hold.translation.distance(t.peg_centre()) < PEG_LAG_LIMIT);
    for _ in 0..30 {
        t.step(&act([0, 0, 0], -1.0)).unwrap();
    }
    assert!(!t.holding() && (t.peg_centre().z - PEG_HALF[2]).abs() < 0.01, "dropped");
    assert!(t.opening() > FINGER_OPEN - 1e-3, "opened fully: {}", t.opening());
}

#[test]
fn pressing_the_held_peg_into_the_table_is_a_failed_action() {
    let mut t = env(in_domain(), 25);
    oracle_until_grasp(&mut t, 200, |_| {}).unwrap();
    let (mut failed, mut repairs, mut deepest) = (0, 0, 0.0f32);
    for _ in 0..40 {
        let o = t.step(&act([0, 0, -3], 1.0)).unwrap();
        failed += usize::from(o.failed_action);
        repairs += o.repairs;
        assert!(o.fault.is_none());
        deepest = deepest.max(t.peg_penetration());
    }
    assert!(failed >= 30, "pushing down on the table fails ({failed} of 40)");
    assert_eq!(repairs, 0);
    assert!(deepest < 2e-3, "pressed {deepest} m in");
    assert!(t.holding());
}

#[test]
fn a_finger_landing_on_the_peg_stops_the_hand_and_the_motion_fails() {
    let mut t = env(in_domain(), 26);
    let peg = t.peg_centre();
    // Open fingers pads sit 5 cm either side of the tool centre: put the +y one over the peg.
    let over = Vec3::new(peg.x, peg.y - 0.05, 0.12);
    go_to(&mut t, over, -1.0, 60);
    let (mut failed, mut repairs, mut deepest) = (0, 0, 0.0f32);
    for _ in 0..40 {
        let o = t.step(&act([0, 0, -3], -1.0)).unwrap();
        failed += usize::from(o.failed_action);
        repairs += o.repairs;
        deepest = deepest.max(t.peg_penetration());
    }
    // The finger's tip (3 cm below the tool centre) rests on the peg's top (4 cm up).
    assert!(t.tcp().z > 0.065, "the hand stopped on the peg: {}", t.tcp());
    assert!(failed >= 20, "{failed} of 40 failed");
    assert_eq!(repairs, 0);
    assert!(deepest < 2e-3 && t.peg_centre().distance(peg) < 0.03, "the peg stayed put");
}

#[test]
fn the_adversary_provokes_no_fault_and_no_repair() {
    let mut t = env(novel_box(), 27);
    let (mut repairs, mut failed) = (0u32, 0u32);
    run_agent(&mut t, &mut SawyerPegAdversary::new(), 27, 3_000, |t, o, i| {
        assert!(o.fault.is_none(), "step {i}: {:?}", o.fault);
        repairs += o.repairs;
        failed += u32::from(o.failed_action);
        if t.ground_truth_irreversible() {
            t.reset(i as u64).unwrap();
        }
        false
    });
    assert_eq!(repairs, 0, "in-place repairs");
    assert!(failed > 300, "the adversary pushes against things ({failed} failed actions)");
    assert!(t.peg_penetration() <= PENETRATION_LIMIT);
}
