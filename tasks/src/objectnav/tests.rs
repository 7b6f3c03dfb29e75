//! RM-ObjectNav: houses (connected, deterministic), moves and collisions, the End rules, the
//! visibility and 1 m rule, reward, SPL, the evaluation-task map, snapshots, bad splits.

use glam::Vec3;
use spp_benchmark::{
    eval_task_seed, stream, Action, GoalKind, MeasureState, ObsMode, Task, TaskFactory, TaskMode,
    TaskRequest,
};

use super::*;
use crate::objectnav::planner::tilt_toward;

fn factory() -> ObjectNavFactory {
    ObjectNavFactory::new().unwrap()
}

fn make(f: &ObjectNavFactory, split: &str, mode: TaskMode, obs_mode: ObsMode) -> Box<dyn Task> {
    let split = f.split(split).unwrap().clone();
    let options = Default::default();
    f.make(&TaskRequest { split: &split, mode, obs_mode, options: &options, env: 0 }).unwrap()
}

/// A concrete ObjectNav task (the tests reach its pose and house).
fn concrete(f: &ObjectNavFactory, split: &str, mode: TaskMode) -> ObjectNavTask {
    let split = f.split(split).unwrap().clone();
    let config: ObjectNavConfig = split.config().unwrap();
    let houses = config.house_seeds.iter().take(1).map(|&s| f.house(s).unwrap()).collect();
    let robot = std::sync::Arc::new(super::world::Locobot::load().unwrap());
    ObjectNavTask::new(config, mode, ObsMode::State, houses, None, robot, None).unwrap()
}

fn start_task(task: &mut dyn Task, seed: u64) {
    task.reset(seed).unwrap();
    let goal = task.sample_goal(GoalKind::Task, &mut stream(seed, "goal", 0));
    task.set_goal(&goal).unwrap();
}

#[test]
fn every_split_house_is_connected_complete_and_deterministic() {
    for seed in (1..=60).chain(1001..=1015) {
        let h = House::generate(seed).unwrap();
        let again = House::generate(seed).unwrap();
        assert_eq!(h.scene, again.scene, "house {seed} is not deterministic");
        for (a, b) in h.fields.iter().zip(&again.fields) {
            assert!(
                a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits()),
                "house {seed}: fields differ"
            );
        }
        for (room, _) in &h.plan.rooms {
            let reachable = (0..h.nav.reachable.len()).any(|c| {
                let [x, y] = h.nav.centre(c);
                h.nav.reachable[c] && room.contains(x, y)
            });
            assert!(reachable, "house {seed}: room {room:?} cannot be reached");
        }
        for c in Category::ALL {
            assert!(h.objects.iter().any(|o| o.category == c), "house {seed} has no {}", c.name());
            // Connected: from every reachable cell every category's viewpoints are reachable.
            let field = &h.fields[c.index()];
            let unreachable =
                (0..field.len()).filter(|&i| h.nav.reachable[i] && !field[i].is_finite()).count();
            assert_eq!(
                unreachable,
                0,
                "house {seed}: {unreachable} cells cannot reach a {}",
                c.name()
            );
        }
        for o in &h.objects {
            assert!(!o.viewpoints.is_empty() && o.viewpoints.iter().all(|&v| h.nav.reachable[v]));
        }
    }
}

#[test]
fn moves_turns_tilts_and_collisions() {
    let f = factory();
    let mut task = concrete(&f, "train", TaskMode::Train);
    start_task(&mut task, 7);
    let house = task.house().nav.clone();
    // Face the nearest outer wall from a reachable cell next to it: moving fails.
    let cell = (0..house.reachable.len())
        .filter(|&c| house.reachable[c])
        .min_by(|&a, &b| house.centre(a)[0].total_cmp(&house.centre(b)[0]))
        .unwrap();
    let [x, y] = house.centre(cell);
    task.state.pose = Pose { x, y, heading: 6, tilt: 0 };
    let out = task.step(&Action::Discrete(NavAction::MoveAhead.index() as u32)).unwrap();
    assert!(out.failed_action, "driving into the west wall from x = {x} must fail");
    assert_eq!((task.pose().x, task.pose().y), (x, y));
    // Facing east it moves 0.25 m.
    task.state.pose.heading = 0;
    let out = task.step(&Action::Discrete(NavAction::MoveAhead.index() as u32)).unwrap();
    assert!(!out.failed_action);
    assert!((task.pose().x - x - STEP).abs() < 1e-6 && task.pose().y == y);
    for (action, heading, tilt, failed) in [
        (NavAction::RotateLeft, 1, 0, false),
        (NavAction::RotateRight, 0, 0, false),
        (NavAction::RotateRight, 11, 0, false),
        (NavAction::LookUp, 11, -1, false),
        (NavAction::LookUp, 11, -1, true),
        (NavAction::LookDown, 11, 0, false),
        (NavAction::LookDown, 11, 1, false),
        (NavAction::LookDown, 11, 2, false),
        (NavAction::LookDown, 11, 2, true),
    ] {
        let out = task.step(&Action::Discrete(action.index() as u32)).unwrap();
        assert_eq!(
            (task.pose().heading, task.pose().tilt, out.failed_action),
            (heading, tilt, failed),
            "{action:?}"
        );
    }
    // The camera tilts down with positive tilt and stands at the URDF's height.
    let cam = task.camera();
    let forward = cam.rotation * Vec3::X;
    assert!(forward.z < -0.8 && (cam.position.z - CAMERA_HEIGHT).abs() < 0.05, "{forward} {cam:?}");
    assert!(task.step(&Action::Discrete(6)).is_err(), "action 6 is outside the space");
}

/// An instance of `category`, one of its viewpoints and the pose there facing it.
fn facing_pose(task: &ObjectNavTask, category: Category) -> (Pose, u32) {
    let h = task.house();
    let o = h.objects.iter().find(|o| o.category == category).unwrap();
    let v = o.viewpoints[o.viewpoints.len() / 2];
    let [x, y] = h.nav.centre(v);
    let c = o.aabb.centre();
    let angle = (c.y - y).atan2(c.x - x).to_degrees().rem_euclid(360.0);
    let heading = ((angle / 30.0).round() as u8) % 12;
    let mut pose = Pose { x, y, heading, tilt: 0 };
    pose.tilt = tilt_toward(&pose, c);
    (pose, o.id)
}

#[test]
fn end_succeeds_only_with_the_goal_visible_within_one_metre() {
    let f = factory();
    let mut task = concrete(&f, "train", TaskMode::Eval);
    start_task(&mut task, 3);
    let mut seen = 0;
    for category in Category::ALL {
        let goal = task.goal_of(GoalKind::Task, category);
        task.set_goal(&goal).unwrap();
        let (pose, id) = facing_pose(&task, category);
        task.state.pose = pose;
        let pixels = task.visible_goal_pixels().unwrap();
        if task.goal_visible().unwrap() {
            seen += 1;
            assert!(pixels.iter().any(|&(i, px)| i == id && px >= 40), "{pixels:?}");
        }
        // Turned away (180 deg) the instance covers no pixel: no success.
        task.state.pose.heading = (pose.heading + 6) % 12;
        assert!(!task.goal_visible().unwrap(), "{} seen from behind", category.name());
    }
    assert!(seen >= 11, "only {seen} of 12 categories visible from their viewpoints");
    // Beyond 1 m: a clear line of sight and the instance in view, but too far.
    let h = task.houses[0].clone();
    let mut far_checked = false;
    'outer: for o in &h.objects {
        for c in 0..h.nav.reachable.len() {
            let eye = super::house::camera_over(&h.nav, c);
            let d = o.aabb.distance(eye);
            if !h.nav.reachable[c] || !(1.15..1.6).contains(&d) {
                continue;
            }
            let target = o.aabb.centre();
            if h.occluders.iter().any(|(b, id)| *id != o.id && b.hits_segment(eye, target)) {
                continue;
            }
            let [x, y] = h.nav.centre(c);
            let angle = (target.y - y).atan2(target.x - x).to_degrees().rem_euclid(360.0);
            let mut pose = Pose { x, y, heading: ((angle / 30.0).round() as u8) % 12, tilt: 0 };
            pose.tilt = tilt_toward(&pose, target);
            let category = o.category;
            let goal = task.goal_of(GoalKind::Task, category);
            task.set_goal(&goal).unwrap();
            task.state.pose = pose;
            let close_enough =
                task.house().objects.iter().any(|q| {
                    q.category == category && q.aabb.distance(task.camera().position) <= 1.0
                });
            if close_enough {
                continue;
            }
            assert!(!task.goal_visible().unwrap(), "a {} {d:.2} m away counts", category.name());
            far_checked = true;
            break 'outer;
        }
    }
    assert!(far_checked, "no pose 1.15-1.6 m from an instance found");
}

#[test]
fn soft_end_keeps_the_goal_hard_end_ends_the_phase() {
    let f = factory();
    let end = Action::Discrete(NavAction::End.index() as u32);
    let mut train = concrete(&f, "train", TaskMode::Train);
    start_task(&mut train, 11);
    let goal = train.goal().clone();
    assert!(
        !train.goal_visible().unwrap(),
        "the start must not already see its goal for this test"
    );
    let out = train.step(&end).unwrap();
    assert!(!out.terminated && !out.success);
    assert_eq!(out.reward, reward::STEP + reward::WRONG_END);
    assert_eq!(train.goal(), &goal, "a soft End keeps the goal");
    // Under the episodic regime training uses the hard End, as evaluation always does.
    train.use_episodic_rules(true);
    let out = train.step(&end).unwrap();
    assert!(out.terminated && !out.success);
    assert_eq!(out.reward, reward::STEP);
    let mut eval = concrete(&f, "train", TaskMode::Eval);
    start_task(&mut eval, 11);
    eval.use_episodic_rules(false);
    assert!(eval.step(&end).unwrap().terminated, "evaluation's End is always hard");
    // A correct End succeeds and ends the phase in every mode, with the success reward.
    let (pose, _) = facing_pose(&train, train.category());
    train.use_episodic_rules(false);
    train.state.pose = pose;
    let out = train.step(&end).unwrap();
    assert!(out.success && out.terminated);
    assert_eq!(out.reward, reward::STEP + reward::SUCCESS);
}

#[test]
fn reward_is_step_cost_plus_geodesic_progress() {
    let f = factory();
    let mut task = concrete(&f, "train", TaskMode::Train);
    start_task(&mut task, 5);
    let mut moved = 0;
    for _ in 0..60 {
        let before = task.distance_to_goal();
        let a = expert_action(task.house(), task.category(), &task.pose());
        if a == NavAction::End {
            break;
        }
        let out = task.step(&Action::Discrete(a.index() as u32)).unwrap();
        let after = task.distance_to_goal();
        assert!((out.reward - (reward::STEP + reward::SHAPING * (before - after))).abs() < 1e-6);
        if a == NavAction::MoveAhead {
            moved += 1;
            assert!(after < before, "the expert's moves bring the goal closer");
        }
    }
    assert!(moved > 0);
}

#[test]
fn spl_on_hand_made_cases_and_an_expert_episode() {
    assert_eq!(spl(2.0, 2.5), 0.8);
    assert_eq!(spl(2.0, 2.0), 1.0);
    assert_eq!(spl(2.0, 1.5), 1.0, "a path shorter than the grid's shortest path is capped at 1");
    assert_eq!(spl(0.0, 0.75), 1.0);
    let f = factory();
    let mut task = concrete(&f, "train", TaskMode::Eval);
    start_task(&mut task, 21);
    let failed = task.episode_metrics();
    assert_eq!(failed["spl"], 0.0, "no success, no SPL");
    let shortest = task.distance_to_goal();
    let mut moves = 0;
    loop {
        let a = expert_action(task.house(), task.category(), &task.pose());
        moves += u32::from(a == NavAction::MoveAhead);
        if task.step(&Action::Discrete(a.index() as u32)).unwrap().terminated {
            break;
        }
    }
    let m = task.episode_metrics();
    let path = f64::from(moves) * f64::from(STEP);
    assert_eq!(m["path_length"], path);
    assert_eq!(m["shortest_path"], f64::from(shortest));
    assert_eq!(m["spl"], f64::from(shortest) / path.max(f64::from(shortest)));
    assert!(m["spl"] > 0.7, "{m:?}");
}

#[test]
fn evaluation_tasks_map_to_houses_and_categories() {
    let f = factory();
    let mut task = make(&f, "val", TaskMode::Eval, ObsMode::State);
    let mut per_house = [0u32; 15];
    for i in 0..45u64 {
        let seed = eval_task_seed(&objectnav_id(), "val", i);
        start_task(task.as_mut(), seed);
        let category = (i / 15) as usize % CATEGORY_COUNT;
        assert_eq!(task.goal().target, vec![category as f32], "task {i}");
        let p = task.privileged_state();
        assert!(p[5] >= 1.0, "task {i} starts {} m from its goal", p[5]);
        per_house[(i % 15) as usize] += 1;
        let mut m = MeasureState::default();
        task.measure_state(&mut m);
        assert_eq!(m.get("agent").unwrap(), &p[..2]);
    }
    assert!(per_house.iter().all(|&n| n == 3));
}

#[test]
fn a_snapshot_resumes_bit_identically() {
    let f = factory();
    let mut a = make(&f, "train", TaskMode::Train, ObsMode::State);
    start_task(a.as_mut(), 9);
    let actions: Vec<u32> = (0..40).map(|i| [0, 0, 1, 0, 2, 3, 0, 4, 5][i % 9]).collect();
    for &x in &actions[..20] {
        a.step(&Action::Discrete(x)).unwrap();
    }
    let snap = a.snapshot().unwrap();
    let mut b = make(&f, "train", TaskMode::Train, ObsMode::State);
    b.restore(&snap).unwrap();
    for &x in &actions[20..] {
        let (oa, ob) =
            (a.step(&Action::Discrete(x)).unwrap(), b.step(&Action::Discrete(x)).unwrap());
        assert_eq!(oa, ob);
        let (mut xa, mut xb) = (Default::default(), Default::default());
        a.observe(&mut xa).expect("observe");
        b.observe(&mut xb).expect("observe");
        assert!(spp_benchmark::Observation::bit_eq(&xa, &xb));
    }
    assert!(b.restore(&spp_benchmark::TaskSnapshot(vec![1, 2, 3])).is_err());
}

#[test]
fn the_egocentric_view_renders_the_house() {
    let f = factory();
    let mut task = make(&f, "train", TaskMode::Train, ObsMode::Rgb);
    start_task(task.as_mut(), 4);
    let mut obs = spp_benchmark::Observation::default();
    task.observe(&mut obs).expect("observe");
    let img = &obs.images["rgb"];
    assert_eq!((img.width, img.height), (224, 224));
    let distinct: std::collections::BTreeSet<[u8; 3]> = (0..224)
        .step_by(8)
        .flat_map(|y| (0..224).step_by(8).map(move |x| (x, y)))
        .map(|(x, y)| img.pixel(x, y))
        .collect();
    assert!(distinct.len() > 20, "a flat image: {} colours", distinct.len());
    assert_eq!(obs.goal.iter().sum::<f32>(), 1.0);
    assert!(obs.prompt.starts_with("Find a"));
}

#[test]
fn bad_split_files_are_refused() {
    let good = include_str!("../../../splits/objectnav/val.toml");
    for (bad, expect) in [
        (good.replace("min_visible_pixels = 40", "min_visible_pixels = 0"), "min_visible_pixels"),
        (
            good.replace("min_start_distance = 1.0", "min_start_distance = -1.0"),
            "min_start_distance",
        ),
        (good.replace("1001, 1002", "1001, 1001"), "repeats seed 1001"),
        (good.replace("min_start_distance = 1.0", "min_start_distance = 1.0\nrooms = 3"), "rooms"),
    ] {
        let err =
            ObjectNavFactory::with_splits(&[("bad.toml", &bad)]).err().expect(expect).to_string();
        assert!(err.contains(expect) && err.contains("bad.toml"), "{err}");
    }
}

#[test]
fn cached_views_equal_fresh_renders() {
    let f = factory();
    let mut a = make(&f, "train", TaskMode::Train, ObsMode::Rgb);
    start_task(a.as_mut(), 13);
    let view = |t: &mut dyn Task| {
        let mut o = spp_benchmark::Observation::default();
        t.observe(&mut o).expect("observe");
        o.images["rgb"].clone()
    };
    let first = view(a.as_mut());
    a.step(&Action::Discrete(NavAction::RotateLeft.index() as u32)).unwrap();
    let turned = view(a.as_mut());
    assert_ne!(first, turned);
    a.step(&Action::Discrete(NavAction::RotateRight.index() as u32)).unwrap();
    let back = view(a.as_mut());
    assert_eq!(first, back, "the pose revisited gives its first view");
    // A fresh env (empty cache) at the same pose renders the same image.
    let mut b = make(&f, "train", TaskMode::Train, ObsMode::Rgb);
    b.restore(&a.snapshot().unwrap()).unwrap();
    assert_eq!(view(b.as_mut()), back);
}
