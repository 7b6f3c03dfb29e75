//! # spp-fuzzing
//!
//! The entry points of spp-bench's fuzzing harness: each takes arbitrary bytes as one input a
//! user could hand spp-bench (a split file, a URDF, agent settings, a `measure` trajectory, a
//! run folder, a leaderboard entry, a task snapshot, a PPO checkpoint file) and runs it
//! through the same code the CLI runs. An entry point may return early on an error (that is
//! the point: bad input is an error) but must never panic, abort or exhaust memory.
//!
//! `fuzz/` (cargo-fuzz, nightly; a crate of its own inside this one) drives them with
//! libFuzzer; `tests/regressions.rs` runs every committed seed and every input a fuzzer ever
//! crashed on through them on stable, in CI.

mod checkpoint;
mod files;
pub mod seeds;
mod snapshot;

use std::sync::OnceLock;

use spp_benchmark::{Action, ObsMode, Task, TaskFactory, TaskMode, TaskOptions, TaskRequest};
use spp_runner::Registry;

pub use checkpoint::ppo_checkpoint;
pub use files::{leaderboard_entry, results_folder};
pub use snapshot::task_snapshot;

/// A fuzz target's entry point.
pub type EntryPoint = fn(&[u8]);

/// Every target: its name (the folder of its corpus and regressions) and its entry point.
pub const TARGETS: [(&str, EntryPoint); 8] = [
    ("split_toml", split_toml),
    ("urdf", urdf),
    ("agent_config", agent_config),
    ("measure_jsonl", measure_jsonl),
    ("results_folder", results_folder),
    ("leaderboard_entry", leaderboard_entry),
    ("task_snapshot", task_snapshot),
    ("ppo_checkpoint", ppo_checkpoint),
];

/// The registry, built once per process.
pub(crate) fn registry() -> &'static Registry {
    static REGISTRY: OnceLock<Registry> = OnceLock::new();
    REGISTRY.get_or_init(|| Registry::load().expect("the built-in registry loads"))
}

/// A training instance of `factory`'s first split, state observations, default options.
pub(crate) fn make_task(factory: &dyn TaskFactory) -> Box<dyn Task> {
    let options = TaskOptions::default();
    factory
        .make(&TaskRequest {
            split: &factory.splits()[0],
            mode: TaskMode::Train,
            obs_mode: ObsMode::State,
            options: &options,
            env: 0,
        })
        .expect("built-in splits build")
}

/// A few steps from the task's current state with actions drawn from `seed`; errors are fine.
pub(crate) fn step_a_little(task: &mut dyn Task, seed: u64, steps: usize) {
    let mut rng = spp_benchmark::stream(seed, "fuzz", 0);
    let space = task.spec().action_space.clone();
    let mut obs = spp_benchmark::Observation::default();
    for _ in 0..steps {
        let action: Action = space.sample(&mut rng);
        if task.step(&action).is_err() {
            return;
        }
        if task.observe(&mut obs).is_err() {
            return;
        }
    }
}

/// A split file for each task with splits: parsed and checked by the task's factory; a split
/// that passes is built, reset and stepped.
pub fn split_toml(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else { return };
    let files = [("fuzz.toml", text)];
    type Build = fn(&[(&str, &str)]) -> Option<Box<dyn TaskFactory>>;
    let builders: [Build; 3] = [
        |f| spp_tasks::spp::SppFactory::with_splits(f).ok().map(|x| Box::new(x) as _),
        |f| spp_tasks::sawyer_peg::SawyerPegFactory::with_splits(f).ok().map(|x| Box::new(x) as _),
        |f| spp_tasks::objectnav::ObjectNavFactory::with_splits(f).ok().map(|x| Box::new(x) as _),
    ];
    for build in builders {
        let Some(factory) = build(&files) else { continue };
        for mode in [TaskMode::Train, TaskMode::Eval] {
            let options = TaskOptions::default();
            let request = TaskRequest {
                split: &factory.splits()[0],
                mode,
                obs_mode: ObsMode::State,
                options: &options,
                env: 0,
            };
            let Ok(mut task) = factory.make(&request) else { continue };
            if task.reset(7).is_ok() {
                step_a_little(task.as_mut(), 7, 3);
            }
        }
    }
}

/// A URDF document: parsed and checked as a robot model.
pub fn urdf(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else { return };
    if let Ok(model) = spp_tasks::sim::robot::RobotModel::from_urdf(text) {
        let _ = model.dof_limits();
        for link in &model.links {
            let _ = model.link(&link.name);
        }
    }
}

/// Agent settings (the TOML of `--agent-config`) for PPO on each task's state observations.
pub fn agent_config(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else { return };
    let registry = registry();
    for name in ["line", "spp"] {
        let factory = registry.task(name).expect("built-in task");
        let task = make_task(factory);
        let spec = task.spec();
        let _ = registry.agent("ppo", factory, spec, Some(text), 10_000, "episodic");
    }
}

/// A `measure` trajectory (JSONL) replayed through every `ours-M` regime of the line task.
pub fn measure_jsonl(data: &[u8]) {
    use spp_baselines::regimes::{build_measure, default_n_tol, Ours, MEASURES};
    let registry = registry();
    let factory = registry.task("line").expect("built-in task");
    let task = make_task(factory);
    let spec = task.spec();
    for measure in MEASURES {
        let Ok(Some(m)) = build_measure(measure, spec) else { continue };
        let needed: Vec<String> = spec.measures.std.iter().flat_map(|g| g.keys.clone()).collect();
        let mut regime = Ours::new(m, default_n_tol(measure), spec.measures.n_tol_mode);
        let _ =
            spp_runner::trajectory::replay(data, "fuzz.jsonl", &needed, &mut regime, 50, |_| {});
    }
}
