//! SPP's goal sampling, split contents, bad split files and options, and bit-identical
//! determinism in both observation modes.

use std::collections::BTreeSet;

use glam::Vec3;
use rand::{Rng, SeedableRng};
use spp_benchmark::{
    Action, GoalKind, ObsMode, Observation, StreamRng, Task, TaskFactory, TaskMode, TaskOptions,
    TaskRequest,
};

use super::layout::{COUNTERTOP_SPACE, MIN_SEPARATION, RANDOM_TARGET_BOX, TABLE_TOP};
use super::tests::{factory, task};
use super::*;
use crate::sim::assets::Catalogue;

#[test]
fn random_goals_respect_the_box_the_separation_and_the_container() {
    let mut t = task("pos-ood", 1);
    for seed in 0..20 {
        t.reset(seed).unwrap();
        let mut rng = StreamRng::seed_from_u64(seed);
        for _ in 0..25 {
            let g = t.sample_goal(GoalKind::Random, &mut rng);
            let p = Vec3::from_slice(&g.target);
            assert_eq!(g.kind, GoalKind::Random);
            assert!(RANDOM_TARGET_BOX.contains(p.to_array()), "{p:?} outside the box");
            assert!(p.distance(t.object()) >= MIN_SEPARATION, "{p:?} too near the object");
            assert!(!t.in_container_volume(p), "{p:?} inside the container");
        }
        let task_goal = t.sample_goal(GoalKind::Task, &mut rng);
        let (obj, container) = t.props();
        assert_eq!(task_goal.label, format!("Put {obj} into {container}."));
    }
}

#[test]
fn budgets_and_splits_draw_their_own_objects() {
    let seen = |split: &str, budget: usize| {
        let mut t = task(split, budget);
        let mut pairs = BTreeSet::new();
        for seed in 0..120 {
            t.reset(seed).unwrap();
            let (o, c) = t.props();
            pairs.insert((o.to_string(), c.to_string()));
        }
        pairs
    };
    let one = seen("train", 1);
    assert_eq!(one.len(), 1);
    assert!(one.contains(&("red apple".into(), "striped plate".into())));
    let two = seen("train", 2);
    let objects: BTreeSet<_> = two.iter().map(|p| p.0.as_str()).collect();
    let containers: BTreeSet<_> = two.iter().map(|p| p.1.as_str()).collect();
    assert_eq!(objects, ["bread", "red apple"].into());
    assert_eq!(containers, ["baking pan", "striped plate"].into());
    assert_eq!(seen("train", 4).len(), 16);
    let unseen = seen("obj-ood", 1);
    assert_eq!(unseen.len(), 16, "obj-ood uses every unseen pair, whatever the budget");
    let trained: BTreeSet<String> =
        seen("train", 4).into_iter().flat_map(|(o, c)| [o, c]).collect();
    assert!(unseen.iter().all(|(o, c)| !trained.contains(o) && !trained.contains(c)));
}

#[test]
fn looks_positions_and_furniture_follow_the_split() {
    let mut train = task("train", 1);
    let mut vis = task("vis-ood", 1);
    let mut pos = task("pos-ood", 1);
    let mut all = task("all-ood", 1);
    let mut looks = BTreeSet::new();
    let mut containers = BTreeSet::new();
    for seed in 0..10 {
        train.reset(seed).unwrap();
        assert_eq!(train.recipe.looks, Looks::training());
        assert!(train.recipe.distractors.is_empty());
        let c = train.container_pose().translation;
        assert!((c.x - 0.0).abs() < 0.01 && (c.y + 0.4).abs() < 0.01, "train container at {c:?}");
        vis.reset(seed).unwrap();
        looks.insert(format!("{:?}", vis.recipe.looks));
        pos.reset(seed).unwrap();
        let c = pos.container_pose().translation;
        containers.insert(((c.x * 100.0) as i32, (c.y * 100.0) as i32));
        all.reset(seed).unwrap();
        assert_eq!(all.recipe.distractors.len(), 3);
        assert_ne!(all.recipe.looks, Looks::training());
    }
    assert_eq!(looks.len(), 10, "Vis-OoD draws new looks per task");
    assert!(containers.len() >= 8, "Pos-OoD moves the container: {containers:?}");
    let l = vis.recipe.looks;
    assert!((0.5..=2.0).contains(&l.light_intensity));
}

#[test]
fn pos_ood_moves_the_container_within_the_space_training_draws_objects_from() {
    // The reference's Pos-OoD (`fixed_container = False`): the container is drawn from the
    // very countertop space training draws objects and random targets from, its rotation
    // unchanged; nothing at Pos-OoD stands where training never put anything.
    let inside = |p: Vec3| COUNTERTOP_SPACE.contains([p.x, p.y, TABLE_TOP]);
    let (mut train, mut pos) = (task("train", 4), task("pos-ood", 4));
    let mut xs = Vec::new();
    for seed in 0..200 {
        train.reset(seed).unwrap();
        assert!(inside(train.object()), "train object at {:?}", train.object());
        pos.reset(seed).unwrap();
        let c = pos.container_pose();
        assert!(inside(c.translation), "pos-ood container at {:?}", c.translation);
        assert!(inside(pos.object()), "pos-ood object at {:?}", pos.object());
        let train_rotation = train.container_pose().rotation;
        assert!(c.rotation.angle_between(train_rotation) < 1e-4, "container turned");
        xs.push(c.translation.x);
    }
    let spread = xs.iter().fold(f32::NEG_INFINITY, |a, &b| a.max(b))
        - xs.iter().fold(f32::INFINITY, |a, &b| a.min(b));
    assert!(spread > 0.5, "Pos-OoD containers span only {spread} m of the space");
    // `pos-ood-wide` keeps semantics v2's Pos-OoD: most of its tasks leave the space.
    let mut wide = task("pos-ood-wide", 4);
    let outside = (0..200)
        .filter(|&seed| {
            wide.reset(seed).unwrap();
            !inside(wide.container_pose().translation) || !inside(wide.object())
        })
        .count();
    assert!(outside > 100, "only {outside} of 200 wide tasks leave the countertop space");
    assert_eq!(RANDOM_TARGET_BOX.min[..2], COUNTERTOP_SPACE.min[..2]);
    assert_eq!(RANDOM_TARGET_BOX.max[..2], COUNTERTOP_SPACE.max[..2]);
}

#[test]
fn state_mode_shows_relative_vectors_and_no_base_position() {
    let mut t = task("pos-ood", 1);
    t.reset(3).unwrap();
    let mut before = Observation::default();
    t.observe(&mut before).expect("observe");
    let state = before.state.clone().expect("state mode has a state vector");
    let (hand, object, goal) = (t.hand(), t.object(), t.goal_position());
    let want = [object - hand, goal - object].map(|v| v.to_array()).concat();
    assert_eq!(state, want, "hand to object, object to goal");
    assert_eq!(before.proprio.len(), 4, "lift, arm, wrist yaw, holding");
    // Driving the base moves the hand but changes no proprioceptive value: the base's world
    // position is not observed.
    let o = t.step(&Action::Discrete(0)).unwrap();
    assert!(!o.failed_action);
    let mut after = Observation::default();
    t.observe(&mut after).expect("observe");
    assert_eq!(after.proprio, before.proprio);
    let moved = after.state.unwrap()[0] - state[0];
    assert!((moved + 0.05).abs() < 1e-4, "hand to object changed by {moved} in x");
}

#[test]
fn bad_split_files_and_options_are_named_errors() {
    let good = include_str!("../../../splits/spp/train.toml");
    let cases = [
        (good.replace("\"bread\"", "\"breadd\""), "did you mean `bread`?"),
        (good.replace("\"sponge\"", "\"fridge\""), "`fridge` in `objects`"),
        (
            good.replace(
                "objects = [\"red apple\", \"bread\", \"sponge\", \"blue cube\"]",
                "objects = []",
            ),
            "`objects` list is empty",
        ),
        (good.replace("placement = \"train\"", "placement = \"everywhere\""), "everywhere"),
    ];
    for (text, word) in cases {
        let e = SppFactory::with_splits(&[("bad.toml", &text)]).err().expect(word).to_string();
        assert!(e.contains("bad.toml") && e.contains(word), "`{e}` lacks `{word}`");
    }
    let f = factory();
    for (value, word) in [("-1", "`-1`"), ("3", "`3`"), ("two", "`two`")] {
        let options: TaskOptions = [("budget".to_string(), value.to_string())].into();
        let request = TaskRequest {
            split: f.train_split(),
            mode: TaskMode::Train,
            obs_mode: ObsMode::State,
            options: &options,
            env: 0,
        };
        let e = f.make(&request).err().expect(value).to_string();
        assert!(e.contains(word) && e.contains("1, 2, 4"), "{e}");
    }
}

#[test]
fn an_unplaceable_object_is_a_typed_error_with_the_seed() {
    let text = include_str!("../../assets/objects.toml").to_string()
        + "\n[[prop]]\nname = \"giant ball\"\ncategory = \"ball\"\nrole = \"pickable\"\n\
           mass = 1.0\nmaterial = { color = [0.5, 0.5, 0.5] }\n\
           parts = [{ shape = \"sphere\", radius = 0.5 }]\n";
    let catalogue = Catalogue::parse("big.toml", &text).unwrap();
    let mut config: SppConfig = factory().split("obj-ood").unwrap().config().unwrap();
    config.objects = vec!["giant ball".into()];
    let mut rng = StreamRng::seed_from_u64(0);
    let e = draw_recipe(&config, 1, &catalogue, &mut rng, 77).unwrap_err();
    assert_eq!(e.seed, 77);
    assert!(e.to_string().contains("giant ball") && e.to_string().contains("1000 tries"), "{e}");
}

fn rollout(obs_mode: ObsMode, steps: usize) -> (Vec<Observation>, Vec<f32>, Vec<u8>) {
    let f = factory();
    let options = TaskOptions::new();
    let split = f.split("all-ood").unwrap();
    let request = TaskRequest { split, mode: TaskMode::Train, obs_mode, options: &options, env: 0 };
    let mut t = f.make(&request).unwrap();
    t.reset(1234).unwrap();
    let mut rng = StreamRng::seed_from_u64(5);
    let mut obs = Vec::new();
    let mut rewards = Vec::new();
    for _ in 0..steps {
        let mut o = Observation::default();
        t.observe(&mut o).expect("observe");
        obs.push(o);
        let out = t.step(&Action::Discrete(rng.random_range(0..10))).unwrap();
        rewards.push(out.reward);
    }
    (obs, rewards, t.snapshot().unwrap().0)
}

#[test]
fn the_same_seed_gives_bit_identical_rollouts_in_state_mode() {
    let (a, ra, sa) = rollout(ObsMode::State, 200);
    let (b, rb, sb) = rollout(ObsMode::State, 200);
    assert!(a.iter().zip(&b).all(|(x, y)| x.bit_eq(y)));
    assert_eq!(
        ra.iter().map(|r| r.to_bits()).collect::<Vec<_>>(),
        rb.iter().map(|r| r.to_bits()).collect::<Vec<_>>()
    );
    assert_eq!(sa, sb);
}

#[test]
fn the_same_seed_gives_bit_identical_rollouts_in_rgb_mode() {
    let (a, ra, _) = rollout(ObsMode::Rgb, 12);
    let (b, rb, _) = rollout(ObsMode::Rgb, 12);
    assert!(a.iter().zip(&b).all(|(x, y)| x.bit_eq(y)));
    assert_eq!(ra, rb);
    let img = &a[0].images["wrist"];
    assert_eq!((img.width, img.height), (224, 224));
    let distinct: BTreeSet<[u8; 3]> = img.rgb.chunks(3).map(|c| [c[0], c[1], c[2]]).collect();
    assert!(distinct.len() > 50, "the wrist image shows a scene ({} colours)", distinct.len());
    let (s, _, _) = rollout(ObsMode::State, 12);
    assert!(
        a.iter().zip(&s).all(|(x, y)| x.proprio == y.proprio && x.goal == y.goal),
        "one simulation for both modes"
    );
}

/// The first observation of an rgb SPP env of the train split with task `options`.
fn first_rgb_frame(options: &TaskOptions) -> (spp_benchmark::TaskSpec, Observation) {
    let f = factory();
    let split = f.split("train").unwrap();
    let request =
        TaskRequest { split, mode: TaskMode::Train, obs_mode: ObsMode::Rgb, options, env: 0 };
    let mut t = f.make(&request).unwrap();
    t.reset(7).unwrap();
    let mut o = Observation::default();
    t.observe(&mut o).expect("observe");
    (t.spec().clone(), o)
}

#[test]
fn camera_px_renders_the_wrist_view_natively_at_that_size() {
    let mut options = TaskOptions::new();
    let (spec, paper) = first_rgb_frame(&options);
    assert_eq!(spec.observation_space.cameras[0].width, 224);
    options.insert("camera_px".into(), "56".into());
    let (spec, small) = first_rgb_frame(&options);
    let cam = &spec.observation_space.cameras[0];
    assert_eq!((cam.name.as_str(), cam.width, cam.height), ("wrist", 56, 56));
    let img = &small.images["wrist"];
    assert_eq!((img.width, img.height, img.rgb.len()), (56, 56, 56 * 56 * 3));
    // The same view: each 4 x 4 block of the 224 px frame averages to about the 56 px pixel.
    let big = &paper.images["wrist"];
    let mut diff = 0.0f64;
    for y in 0..56 {
        for x in 0..56 {
            for c in 0..3 {
                let mut sum = 0.0f64;
                for dy in 0..4 {
                    for dx in 0..4 {
                        sum += f64::from(big.rgb[((y * 4 + dy) * 224 + x * 4 + dx) * 3 + c]);
                    }
                }
                diff += (sum / 16.0 - f64::from(img.rgb[(y * 56 + x) * 3 + c])).abs();
            }
        }
    }
    let mean = diff / (56.0 * 56.0 * 3.0);
    assert!(mean < 12.0, "mean absolute difference {mean} from the shrunk 224 px frame");
    // Proprioception and goal do not depend on the camera.
    assert_eq!((paper.proprio.clone(), paper.goal.clone()), (small.proprio, small.goal));
}

#[test]
fn a_bad_camera_px_is_a_config_error_naming_it() {
    let f = factory();
    let split = f.split("train").unwrap();
    let mut options = TaskOptions::new();
    options.insert("camera_px".into(), "4096".into());
    let request = TaskRequest {
        split,
        mode: TaskMode::Train,
        obs_mode: ObsMode::Rgb,
        options: &options,
        env: 0,
    };
    let e = f.make(&request).err().expect("refused").to_string();
    assert!(e.contains("`4096`") && e.contains("16..=512"), "{e}");
}
