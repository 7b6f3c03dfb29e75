//! Sawyer-Peg unit tests with real physics: reward terms, success, grasping, insertion,
//! split ranges, goals, repairs, determinism and snapshots.

use std::sync::Arc;

use glam::Vec3;
use rand::SeedableRng;
use rapier3d::math::Pose;
use spp_benchmark::{Action, GoalKind, ObsMode, Observation, StreamRng, Task};

use super::arm::Arm;
use super::config::SawyerPegConfig;
use super::layout::{BOX_TRAIN, FINGER_OPEN, HAND_MAX, HOLE_DEPTH, HOLE_HALF, PEG_HALF};
use super::motion::{nearest_bin, PENETRATION_LIMIT, REPAIR_LIMIT};
use super::recipe::{clearance, draw_recipe};
use super::world::SawyerPegTask;
use super::{inside_or_behind_box, SawyerPegOracle, SUCCESS_TOLERANCE};

pub(super) fn in_domain() -> SawyerPegConfig {
    SawyerPegConfig {
        box_x: [BOX_TRAIN[0]; 2],
        box_y: [BOX_TRAIN[1]; 2],
        hole_dy: [0.0; 2],
        hole_dz: [0.0; 2],
        peg_x: [0.0, 0.2],
        peg_y: [0.5, 0.7],
    }
}

pub(super) fn novel_box() -> SawyerPegConfig {
    SawyerPegConfig {
        box_x: [-0.35, -0.25],
        box_y: [0.5, 0.7],
        hole_dy: [-0.03, 0.03],
        hole_dz: [-0.015, 0.05],
        ..in_domain()
    }
}

pub(super) fn env(config: SawyerPegConfig, seed: u64) -> SawyerPegTask {
    let mut t =
        SawyerPegTask::new(config, Arc::new(Arm::sawyer().unwrap()), ObsMode::State, None).unwrap();
    t.reset(seed).unwrap();
    t
}

/// The action moving by (dx, dy, dz) bins in -3..=3 with the gripper value `grip`.
pub(super) fn act(d: [i32; 3], grip: f32) -> Action {
    let b = |v: i32| (v + 3) as u32;
    Action::MultiDiscrete(vec![b(d[0]), b(d[1]), b(d[2]), nearest_bin(grip)])
}

/// Runs the privileged `agent` (seeded with `seed`) until `done(task, outcome)` holds after a
/// step (at most `max` steps); returns the steps taken.
pub(super) fn run_agent(
    t: &mut SawyerPegTask,
    agent: &mut dyn spp_benchmark::Agent,
    seed: u64,
    max: usize,
    mut done: impl FnMut(&mut SawyerPegTask, &spp_benchmark::StepOutcome, usize) -> bool,
) -> Option<usize> {
    use spp_benchmark::{ActInput, ActMode};
    let mut obs = vec![Observation::default()];
    let mut rngs = vec![StreamRng::seed_from_u64(seed)];
    for i in 0..max {
        t.observe(&mut obs[0]).expect("observe");
        let privileged = vec![t.privileged_state()];
        let a = agent
            .act(ActInput {
                observations: &obs,
                envs: &[0],
                phase_start: &[i == 0],
                rngs: &mut rngs,
                privileged: &privileged,
                mode: ActMode::Eval { greedy: true },
            })
            .unwrap();
        let outcome = t.step(&a[0]).unwrap();
        if done(t, &outcome, i) {
            return Some(i + 1);
        }
    }
    None
}

/// Runs the oracle until `done(task, success)` holds after a step (at most `max` steps);
/// returns the steps taken.
pub(super) fn run_oracle(
    t: &mut SawyerPegTask,
    max: usize,
    mut done: impl FnMut(&SawyerPegTask, bool) -> bool,
) -> Option<usize> {
    run_agent(t, &mut SawyerPegOracle::new(), 0, max, |t, o, _| done(t, o.success))
}

/// Runs the oracle until success or `max` steps; returns the steps taken on success.
pub(super) fn oracle_until_success(t: &mut SawyerPegTask, max: usize) -> Option<usize> {
    run_oracle(t, max, |_, success| success)
}

/// Runs the oracle until it holds the peg (at most `max` steps), calling `each` after every
/// step; returns the steps taken.
pub(super) fn oracle_until_grasp(
    t: &mut SawyerPegTask,
    max: usize,
    mut each: impl FnMut(&SawyerPegTask),
) -> Option<usize> {
    run_oracle(t, max, |t, _| {
        each(t);
        t.holding()
    })
}

#[test]
fn moving_toward_the_peg_pays_100_times_the_distance_gained() {
    let mut t = env(in_domain(), 1);
    let before = t.tcp().distance(t.peg_centre());
    let (peg0, goal0) = (t.peg_centre(), t.peg_head().distance(t.goal_position()));
    let toward = (t.peg_centre() - t.tcp()).signum();
    let d = [toward.x as i32 * 3, toward.y as i32 * 3, toward.z as i32 * 3];
    let out = t.step(&act(d, -1.0)).unwrap();
    let after = t.tcp().distance(t.peg_centre());
    assert!(after < before - 0.005, "the hand moved toward the peg: {before} -> {after}");
    let goal1 = t.peg_head().distance(t.goal_position());
    let want = 100.0 * (before - after) + 100.0 * (goal0 - goal1);
    assert!((out.reward - want).abs() < 1e-4, "{} vs {want}", out.reward);
    // The peg only settles (well under a millimetre), so the tcp-peg term pays nearly all.
    assert!(t.peg_centre().distance(peg0) < 1e-3);
    assert!((out.reward - 100.0 * (before - after)).abs() < 0.05, "{}", out.reward);
    assert!(!out.success && !out.failed_action);
    let still = t.step(&act([0, 0, 0], -1.0)).unwrap();
    assert!(still.reward.abs() < 0.01, "standing still earns (nearly) nothing: {}", still.reward);
}

#[test]
fn the_oracle_inserts_the_peg_and_success_pays_ten() {
    for (config, seed) in [(in_domain(), 3), (novel_box(), 4), (novel_box(), 5)] {
        let mut t = env(config, seed);
        let steps = oracle_until_success(&mut t, 300).expect("the oracle succeeds");
        assert!(steps < 150, "{steps} steps");
        assert!(t.holding());
        let target = Vec3::from(t.recipe().layout.hole_target());
        assert!(t.peg_head().distance(target) <= SUCCESS_TOLERANCE);
        assert!(t.task_goal_satisfied());
    }
}

#[test]
fn the_peg_slides_deep_into_the_hole_and_never_through_its_back() {
    let mut t = env(novel_box(), 7);
    oracle_until_success(&mut t, 300).expect("the oracle succeeds");
    let layout = t.recipe().layout;
    let mut blocked = 0;
    for _ in 0..30 {
        if t.step(&act([-3, 0, 0], 1.0)).unwrap().failed_action {
            blocked += 1;
        }
    }
    let head = t.peg_head();
    let target = Vec3::from(layout.hole_target());
    let back = layout.face_x() - HOLE_DEPTH;
    assert!(head.x < layout.face_x() - 0.045, "the head went deep into the hole: {head}");
    // The palm reaches the face before the head reaches the back: the hand stops it.
    assert!(head.x >= back - 1e-3, "never through the back: {head}");
    assert!(blocked > 10, "pushing on is refused ({blocked} of 30)");
    let slack = HOLE_HALF - PEG_HALF[1] + 1e-3;
    assert!((head.y - target.y).abs() <= slack && (head.z - target.z).abs() <= slack);
    assert!(t.peg_penetration() <= PENETRATION_LIMIT);
}

#[test]
fn a_peg_off_the_hole_line_is_stopped_at_the_face() {
    let mut t = env(in_domain(), 8);
    oracle_until_success(&mut t, 300).expect("the oracle succeeds");
    // Pull the peg out, move it 2 cm sideways (the clearance is 1 cm) and push again.
    for _ in 0..12 {
        t.step(&act([3, 0, 0], 1.0)).unwrap();
    }
    for _ in 0..6 {
        t.step(&act([0, 1, 0], 1.0)).unwrap();
    }
    let face = t.recipe().layout.face_x();
    assert!(t.peg_head().x > face, "{}", t.peg_head());
    let mut refused = 0;
    for _ in 0..20 {
        if t.step(&act([-3, 0, 0], 1.0)).unwrap().failed_action {
            refused += 1;
        }
    }
    assert!(t.peg_head().x > face - 1e-3, "the head stays outside: {}", t.peg_head());
    assert!(refused >= 5, "{refused}");
}

#[test]
fn closing_grasps_only_a_peg_between_the_fingers_and_opening_drops_it() {
    let mut t = env(in_domain(), 9);
    // Closing high above the peg grasps nothing; the fingers close at 2 cm per step.
    t.step(&act([0, 0, 0], 1.0)).unwrap();
    let one_step = FINGER_OPEN - super::fingers::FINGER_STEP;
    assert!((t.opening() - one_step).abs() < 1e-3, "{}", t.opening());
    for _ in 0..4 {
        t.step(&act([0, 0, 0], 1.0)).unwrap();
    }
    assert!(!t.holding());
    assert!(t.opening() < 1e-3, "{}", t.opening());
    oracle_until_success(&mut t, 300).unwrap();
    assert!(t.holding() && t.opening() > 0.005, "held at contact, not closed");
    for _ in 0..10 {
        t.step(&act([3, 0, 3], 1.0)).unwrap();
    }
    let held_at = t.peg_centre();
    t.step(&act([0, 0, 0], -1.0)).unwrap();
    assert!(!t.holding());
    for _ in 0..40 {
        t.step(&act([0, 0, 0], -1.0)).unwrap();
    }
    let c = t.peg_centre();
    assert!(c.z < held_at.z - 0.05 && (c.z - PEG_HALF[2]).abs() < 0.01, "fell to the table: {c}");
}

#[test]
fn the_hand_stays_inside_its_box_and_a_clipped_move_fails() {
    let mut t = env(in_domain(), 2);
    let mut failed = 0;
    for _ in 0..40 {
        if t.step(&act([0, 0, 3], -1.0)).unwrap().failed_action {
            failed += 1;
        }
    }
    assert!((t.tcp().z - HAND_MAX[2]).abs() < 2e-3, "{}", t.tcp());
    assert!(failed >= 25, "{failed}");
}

#[test]
fn novel_box_draws_span_the_documented_ranges_and_in_domain_is_fixed() {
    let mut rng = StreamRng::seed_from_u64(11);
    let (mut lo, mut hi) = ([f32::MAX; 4], [f32::MIN; 4]);
    for _ in 0..500 {
        let r = draw_recipe(&novel_box(), &mut rng);
        let v = [r.layout.at[0], r.layout.at[1], r.layout.hole[0], r.layout.hole[1]];
        for i in 0..4 {
            lo[i] = lo[i].min(v[i]);
            hi[i] = hi[i].max(v[i]);
        }
        assert!(clearance(&r.layout, r.peg) >= 0.1);
    }
    let want = [[-0.35, -0.25], [0.5, 0.7], [-0.03, 0.03], [-0.015, 0.05]];
    for i in 0..4 {
        assert!(lo[i] >= want[i][0] && hi[i] <= want[i][1], "{i}: {lo:?} {hi:?}");
        let span = want[i][1] - want[i][0];
        assert!(lo[i] < want[i][0] + 0.05 * span && hi[i] > want[i][1] - 0.05 * span);
    }
    let r = draw_recipe(&in_domain(), &mut rng);
    assert_eq!(r.layout.at, BOX_TRAIN);
    assert_eq!(r.layout.hole_target(), [-0.27, 0.6, 0.13]);
}

#[test]
fn goals_random_in_the_goal_box_never_in_or_behind_the_box() {
    let mut t = env(in_domain(), 12);
    let mut rng = StreamRng::seed_from_u64(5);
    for _ in 0..500 {
        let g = t.sample_goal(GoalKind::Random, &mut rng);
        let p = Vec3::from_slice(&g.target);
        assert!(!inside_or_behind_box(&t.recipe().layout, p), "{p}");
        assert!(p.x >= -0.3 && p.x <= 0.15 && p.y >= 0.4 && p.y <= 0.8);
        assert!(p.z >= 0.02 && p.z <= 0.13);
    }
    let b = t.sample_goal(GoalKind::Backward, &mut rng);
    assert_eq!(b.target, vec![0.0, 0.6, PEG_HALF[2]]);
    let task = t.sample_goal(GoalKind::Task, &mut rng);
    assert_eq!(task.target, vec![-0.27, 0.6, 0.13]);
    let mut bad = b.clone();
    bad.target = vec![f32::NAN, 0.0, 0.0];
    let e = t.set_goal(&bad).unwrap_err().to_string();
    assert!(e.contains("finite 3-d"), "{e}");
}

#[test]
fn an_embedded_peg_is_repaired_in_place_and_counted() {
    let mut t = env(in_domain(), 13);
    // Sink the peg halfway into the table top, spinning.
    let sunk = Pose::from_translation(Vec3::new(0.1, 0.6, 0.0));
    let peg = t.bench.peg;
    t.bench.physics.set_pose_now(peg, sunk);
    t.bench.physics.set_velocity(peg, Vec3::new(0.0, 0.0, -1.0), Vec3::new(3.0, 0.0, 0.0));
    let out = t.step(&act([0, 0, 0], -1.0)).unwrap();
    assert_eq!(out.repairs, 1, "{out:?}");
    let (v, w) = t.bench.physics.velocity(peg);
    assert_eq!((v, w), (Vec3::ZERO, Vec3::ZERO), "repaired: zero velocity");
    assert!((t.peg_centre().x - 0.1).abs() < 0.01, "in place: {}", t.peg_centre());
    // Either contact resolution lifts it out within the limit or the fault is reported.
    let mut fault = None;
    let mut repairs = out.repairs;
    for _ in 0..REPAIR_LIMIT {
        let o = t.step(&act([0, 0, 0], -1.0)).unwrap();
        repairs += o.repairs;
        if o.fault.is_some() {
            fault = o.fault;
            break;
        }
    }
    let valid = t.peg_penetration() <= PENETRATION_LIMIT;
    assert!(valid || fault.as_ref().is_some_and(|f| f.kind == "peg-invalid"), "{fault:?}");
    assert!((1..REPAIR_LIMIT).contains(&repairs));
    if fault.is_some() {
        // Every invalid step before the faulting one is a repair; the faulting one is not.
        assert_eq!(repairs, REPAIR_LIMIT - 1);
    }
}

#[test]
fn a_peg_pushed_off_the_table_is_ground_truth_irreversible() {
    let mut t = env(in_domain(), 14);
    assert!(!t.ground_truth_irreversible());
    let peg = t.bench.peg;
    t.bench.physics.set_pose_now(peg, Pose::from_translation(Vec3::new(0.8, 0.6, 0.05)));
    for _ in 0..30 {
        let f = t.step(&act([0, 0, 0], -1.0)).unwrap().fault;
        assert!(f.is_none(), "{f:?}");
    }
    assert!(t.ground_truth_irreversible(), "{}", t.peg_centre());
}

fn random_rollout(seed: u64, steps: usize) -> Vec<Observation> {
    use rand::Rng;
    let mut t = env(novel_box(), seed);
    let mut rng = StreamRng::seed_from_u64(seed);
    let mut out = Vec::new();
    for _ in 0..steps {
        let a: Vec<u32> = (0..4).map(|_| rng.random_range(0..7)).collect();
        t.step(&Action::MultiDiscrete(a)).unwrap();
        let mut o = Observation::default();
        t.observe(&mut o).expect("observe");
        out.push(o);
    }
    out
}

#[test]
fn the_same_seed_gives_the_same_trajectory_bit_for_bit() {
    let (a, b) = (random_rollout(21, 200), random_rollout(21, 200));
    assert!(a.iter().zip(&b).all(|(x, y)| x.bit_eq(y)));
    let c = random_rollout(22, 200);
    assert!(!a.iter().zip(&c).all(|(x, y)| x.bit_eq(y)));
}

#[test]
fn a_snapshot_with_a_held_peg_resumes_bit_identically() {
    let mut t = env(novel_box(), 23);
    oracle_until_success(&mut t, 300).unwrap();
    t.step(&act([3, 0, 1], 1.0)).unwrap();
    let snap = t.snapshot().unwrap();
    let mut u = env(in_domain(), 99);
    u.restore(&snap).unwrap();
    for i in 0..40 {
        let a = act([(i % 7) - 3, 1, -1], if i < 20 { 1.0 } else { -1.0 });
        let (x, y) = (t.step(&a).unwrap(), u.step(&a).unwrap());
        assert_eq!(x, y);
        let (mut ox, mut oy) = (Observation::default(), Observation::default());
        t.observe(&mut ox).expect("observe");
        u.observe(&mut oy).expect("observe");
        assert!(ox.bit_eq(&oy), "step {i}");
    }
    assert!(u.restore(&spp_benchmark::TaskSnapshot(vec![1, 2, 3])).is_err());
}

#[test]
fn both_views_render_the_peg_and_the_box() {
    use super::scene::tags;
    use crate::sim::render::{render_pool, View};
    let renderer = render_pool().expect("a Vulkan adapter (lavapipe on CI)");
    let mut t = SawyerPegTask::new(
        in_domain(),
        Arc::new(Arm::sawyer().unwrap()),
        ObsMode::Rgb,
        Some(renderer),
    )
    .unwrap();
    t.reset(3).unwrap();
    let mut o = Observation::default();
    t.observe(&mut o).expect("observe");
    for (name, side, _) in super::CAMERAS {
        let img = &o.images[name];
        assert_eq!(
            (img.width, img.height, img.rgb.len()),
            (side, side, (side * side * 3) as usize)
        );
        assert!(img.rgb.iter().any(|&v| v != img.rgb[0]), "{name} is not blank");
    }
    assert_ne!(o.images["third_person"], o.images["wrist"]);
    assert!(o.state.is_none(), "rgb mode exposes no peg position");
    // Hover over the peg: the wrist camera sees it; the third-person camera sees peg and box.
    for _ in 0..40 {
        let d = t.peg_centre() - t.tcp();
        let bin = |v: f32| ((v / 0.01 * 3.0).round() as i32).clamp(-3, 3);
        t.step(&act([bin(d.x), bin(d.y), bin(0.1 - t.tcp().z)], -1.0)).unwrap();
    }
    let scene = t.bench.scene();
    let views = [
        View { scene: 0, camera: t.third_person_camera() },
        View { scene: 0, camera: t.wrist_camera() },
    ];
    let frames = renderer.render(&[scene], &views, true).unwrap();
    assert!(frames[0].pixels_of(tags::PEG) > 20 && frames[0].pixels_of(tags::BOX) > 100);
    assert!(frames[1].pixels_of(tags::PEG) > 100, "the wrist camera looks at the peg");
}

#[test]
fn a_bad_split_range_is_refused_with_its_name() {
    let text = "task = \"sawyer-peg\"\nname = \"x\"\nrole = \"eval\"\ndescription = \"d\"\n\
                episodes = 1\n[config]\nbox_x = [-0.2, -0.3]\nbox_y = [0.6, 0.6]\n\
                hole_dy = [0.0, 0.0]\nhole_dz = [0.0, 0.0]\npeg_x = [0.0, 0.2]\npeg_y = [0.5, 0.7]\n";
    let e = super::SawyerPegFactory::with_splits(&[("x.toml", text)]).err().unwrap().to_string();
    assert!(e.contains("box_x") && e.contains("min <= max"), "{e}");
    let good = text.replace("box_x = [-0.2, -0.3]", "box_x = [-0.3, -0.2]");
    assert!(super::SawyerPegFactory::with_splits(&[("x.toml", &good)]).is_ok());
    let far = good.replace("hole_dz = [0.0, 0.0]", "hole_dz = [0.0, 0.5]");
    let e = super::SawyerPegFactory::with_splits(&[("x.toml", &far)]).err().unwrap().to_string();
    assert!(e.contains("hole_dz") && e.contains("accepted range"), "{e}");
    let unknown = good.replace("peg_y", "peg_z");
    assert!(super::SawyerPegFactory::with_splits(&[("x.toml", &unknown)]).is_err());
}

#[test]
fn closed_fingers_push_the_loose_peg_along_the_table() {
    let mut t = env(in_domain(), 15);
    let start = t.peg_centre();
    let bin = |v: f32| ((v / 0.01 * 3.0).round() as i32).clamp(-3, 3);
    // Closed fingers down to table height, 4 cm behind the peg's -x end, then push along +x.
    let behind = Vec3::new(start.x - PEG_HALF[0] - 0.04, start.y, 0.045);
    for _ in 0..60 {
        let d = behind - t.tcp();
        t.step(&act([bin(d.x), bin(d.y), bin(d.z)], 1.0)).unwrap();
    }
    assert!(t.tcp().distance(behind) < 3e-3, "{}", t.tcp());
    for _ in 0..12 {
        t.step(&act([3, 0, 0], 1.0)).unwrap();
    }
    let moved = t.peg_centre() - start;
    assert!(moved.x > 0.05, "pushed along x: {moved}");
    assert!(t.peg_penetration() <= PENETRATION_LIMIT && !t.holding());
}
