//! PPO checkpoint files (`ppo.json`, `weights.safetensors`, `optimizer.safetensors`,
//! `rollout_images.safetensors`) loaded into a PPO agent, one file replaced by the input.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use spp_benchmark::{ActInput, ActMode, Observation};
use spp_runner::{execute, Invocation, NewRun, RunPlan};

use crate::files::scratch;
use crate::{make_task, registry};

/// The files of a PPO checkpoint, in the order the input's first byte picks them.
pub const PPO_FILES: [&str; 4] =
    ["ppo.json", "weights.safetensors", "optimizer.safetensors", "rollout_images.safetensors"];

/// The agent settings of the base checkpoint (small, so a load is fast).
const SETTINGS: &str = "hidden = 8\nrollout = 8\nminibatches = 2\nepochs = 1\n";

/// The files of a real checkpoint: a PPO agent trained 100 steps on the line task, stopped
/// mid-rollout (so the saved rollout and pending step are not empty).
pub fn base_files() -> &'static BTreeMap<String, Vec<u8>> {
    static FILES: OnceLock<BTreeMap<String, Vec<u8>>> = OnceLock::new();
    FILES.get_or_init(|| {
        let out = scratch("ppo-base");
        let _ = std::fs::remove_dir_all(out.join("base"));
        let new = NewRun {
            task: Some("line".into()),
            splits: vec!["far".into()],
            agent: Some("ppo".into()),
            agent_options: SETTINGS
                .lines()
                .filter_map(|l| l.split_once(" = "))
                .map(|(k, v)| (k.to_string(), v.to_string()))
                .collect(),
            regime: "episodic".into(),
            train_steps: Some(100),
            eval_every: Some(50),
            episodes: Some(1),
            out: out.clone(),
            run_id: Some("base".into()),
            ..Default::default()
        };
        let invocation = Invocation { threads: 1, ..Default::default() };
        let mut quiet = ();
        let finished =
            execute(registry(), RunPlan::New(Box::new(new)), invocation, None, &mut quiet)
                .expect("the base run trains");
        let ckpt = spp_benchmark::harness::checkpoint::latest_checkpoint(&finished.root)
            .expect("readable")
            .expect("a checkpoint")
            .1
            .join("agent");
        PPO_FILES
            .iter()
            .map(|f| (f.to_string(), std::fs::read(ckpt.join(f)).expect("a saved file")))
            .collect()
    })
}

fn write_files(dir: &Path, replaced: usize, bytes: &[u8]) {
    for (i, name) in PPO_FILES.iter().enumerate() {
        let content = if i == replaced { bytes } else { &base_files()[*name][..] };
        std::fs::write(dir.join(name), content).expect("scratch write");
    }
}

/// The first byte picks the file of [`PPO_FILES`] (modulo 4) the rest replaces; the agent is
/// loaded from the checkpoint and, if that works, acts once in training and once in evaluation.
pub fn ppo_checkpoint(data: &[u8]) {
    let Some((&which, bytes)) = data.split_first() else { return };
    base_files();
    let dir: PathBuf = scratch("ppo");
    write_files(&dir, usize::from(which) % PPO_FILES.len(), bytes);
    let factory = registry().task("line").expect("built-in task");
    let mut task = make_task(factory);
    let spec = task.spec().clone();
    let Ok(mut agent) = registry().agent("ppo", factory, &spec, Some(SETTINGS), 100, "episodic")
    else {
        return;
    };
    if agent.load(&dir).is_err() {
        return;
    }
    let _ = task.reset(2);
    let mut obs = Observation::default();
    if task.observe(&mut obs).is_err() {
        return;
    }
    let observations = vec![obs; spec.defaults.num_envs];
    let envs: Vec<usize> = (0..observations.len()).collect();
    let starts = vec![false; observations.len()];
    for mode in [ActMode::Train, ActMode::Eval { greedy: true }] {
        let mut rngs: Vec<_> =
            envs.iter().map(|&i| spp_benchmark::stream(1, "fuzz-act", i as u64)).collect();
        let _ = agent.act(ActInput {
            observations: &observations,
            envs: &envs,
            phase_start: &starts,
            rngs: &mut rngs,
            privileged: &[],
            mode,
        });
    }
}
