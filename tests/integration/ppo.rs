//! PPO learns, and resumes bit-identically: on the line world (fast) it rises well above the
//! random agent within a small budget; a run cut at a checkpoint and resumed repeats the
//! uninterrupted run's records exactly.

use crate::common;

use common::{config, line, trainer};
use spp_baselines::{PpoAgent, PpoConfig, RandomAgent};
use spp_benchmark::results::MemoryOutput;
use spp_benchmark::Agent;

fn small() -> PpoConfig {
    PpoConfig {
        rollout: 64,
        epochs: 4,
        minibatches: 2,
        hidden: 32,
        lr: 1e-3,
        lr_end: 5e-4,
        lr_decay_steps: 24_000,
        ..PpoConfig::spp()
    }
}

fn final_success(agent: &mut dyn Agent, steps: u64) -> f64 {
    let f = line();
    let mut t = trainer(f.as_ref(), config(4, steps, steps, &["train"]), 1, "episodic");
    let mut out = MemoryOutput::default();
    t.run(agent, &mut out, &mut ()).unwrap();
    out.evals.last().unwrap().success_rate
}

#[test]
fn ppo_learns_the_line_world_well_above_random() {
    let f = line();
    let spec = common::spec_of(f.as_ref());
    let random = final_success(&mut RandomAgent::new(spec.action_space.clone()), 4_000);
    let mut ppo = PpoAgent::new(&spec, small()).unwrap();
    let learned = final_success(&mut ppo, 24_000);
    assert!(ppo.updates() > 50, "{} updates", ppo.updates());
    eprintln!("line world: ppo {learned} after 24k steps, random {random}");
    assert!(learned >= 0.8 && learned > random + 0.4, "ppo {learned} vs random {random}");
}

#[test]
fn an_interrupted_ppo_run_resumes_bit_identically() {
    assert_resumes_bit_identically(|| PpoConfig {
        rollout: 32,
        epochs: 2,
        minibatches: 2,
        hidden: 16,
        ..small()
    });
}

#[test]
fn a_recurrent_policy_learns_the_line_world() {
    let f = line();
    let spec = common::spec_of(f.as_ref());
    let mut ppo = PpoAgent::new(&spec, PpoConfig { recurrent: 16, ..small() }).unwrap();
    let learned = final_success(&mut ppo, 24_000);
    eprintln!("line world: recurrent ppo {learned} after 24k steps");
    assert!(learned >= 0.8, "recurrent ppo {learned}");
}

#[test]
fn a_recurrent_policy_resumes_bit_identically() {
    // ours-std resets envs mid-rollout: the GRU state is zeroed and replayed alike.
    assert_resumes_bit_identically(|| PpoConfig {
        rollout: 32,
        epochs: 2,
        minibatches: 2,
        hidden: 16,
        recurrent: 8,
        ..small()
    });
}

/// A run cut at step 2,100 and resumed from its last checkpoint writes the same records and
/// final weights as the uninterrupted run.
fn assert_resumes_bit_identically(cfg: impl Fn() -> PpoConfig) {
    let f = line();
    let spec = common::spec_of(f.as_ref());
    let full_dir = tempfile::tempdir().unwrap();
    let mut t = trainer(f.as_ref(), config(4, 3000, 1000, &["train"]), 1, "ours-std");
    let mut out = spp_benchmark::results::RunDir::create(full_dir.path()).unwrap();
    t.run(&mut PpoAgent::new(&spec, cfg()).unwrap(), &mut out, &mut ()).unwrap();

    let cut_dir = tempfile::tempdir().unwrap();
    let mut c = config(4, 3000, 1000, &["train"]);
    c.interrupt_at_step = Some(2100);
    let mut t = trainer(f.as_ref(), c, 1, "ours-std");
    let mut out = spp_benchmark::results::RunDir::create(cut_dir.path()).unwrap();
    assert!(t.run(&mut PpoAgent::new(&spec, cfg()).unwrap(), &mut out, &mut ()).is_err());
    let (_, ckpt) =
        spp_benchmark::harness::checkpoint::latest_checkpoint(cut_dir.path()).unwrap().unwrap();
    let mut agent = PpoAgent::new(&spec, cfg()).unwrap();
    let mut t = trainer(f.as_ref(), config(4, 3000, 1000, &["train"]), 1, "ours-std");
    let (a, b) = t.restore(&ckpt, &mut agent).unwrap();
    drop(out); // the interrupted writer's lock goes with it
    let mut out = spp_benchmark::results::RunDir::resume(cut_dir.path(), a, b).unwrap();
    t.run(&mut agent, &mut out, &mut ()).unwrap();
    for file in ["train.jsonl", "eval.jsonl"] {
        let full = std::fs::read(full_dir.path().join(file)).unwrap();
        assert!(!full.is_empty());
        assert_eq!(full, std::fs::read(cut_dir.path().join(file)).unwrap(), "{file}");
    }
    let weights =
        |d: &std::path::Path| std::fs::read(d.join("ckpt-3000/agent/weights.safetensors")).unwrap();
    assert_eq!(weights(full_dir.path()), weights(cut_dir.path()), "same final weights");
}

#[test]
fn corrupt_or_mismatched_checkpoints_are_clear_errors() {
    let f = line();
    let spec = common::spec_of(f.as_ref());
    let dir = tempfile::tempdir().unwrap();
    let agent = PpoAgent::new(&spec, small()).unwrap();
    agent.save(dir.path()).unwrap();
    let mut other = PpoAgent::new(&spec, PpoConfig { hidden: 48, ..small() }).unwrap();
    let e = other.load(dir.path()).unwrap_err().to_string();
    assert!(e.contains("= (32, ") && e.contains("has (48, "), "{e}");
    let w = dir.path().join("weights.safetensors");
    let bytes = std::fs::read(&w).unwrap();
    std::fs::write(&w, &bytes[..bytes.len() / 2]).unwrap();
    let mut same = PpoAgent::new(&spec, small()).unwrap();
    let e = same.load(dir.path()).unwrap_err().to_string();
    assert!(e.contains(&dir.path().display().to_string()), "{e}");
    std::fs::write(dir.path().join("ppo.json"), "{").unwrap();
    let e = same.load(dir.path()).unwrap_err().to_string();
    assert!(e.contains("ppo.json"), "{e}");
}

#[test]
fn a_ppo_json_whose_arrays_do_not_fit_the_network_is_refused_naming_the_array() {
    let f = line();
    let spec = common::spec_of(f.as_ref());
    let dir = tempfile::tempdir().unwrap();
    PpoAgent::new(&spec, small()).unwrap().save(dir.path()).unwrap();
    let path = dir.path().join("ppo.json");
    let saved: serde_json::Value = serde_json::from_slice(&std::fs::read(&path).unwrap()).unwrap();
    type Edit = fn(&mut serde_json::Value);
    let edits: [(&str, Edit, &str); 4] = [
        (
            "empty normaliser",
            |v| v["norm"]["mean"] = serde_json::json!([]),
            "the normaliser has 0 means",
        ),
        (
            "negative variance",
            |v| v["norm"]["var"][0] = serde_json::json!(-1.0),
            "negative variance",
        ),
        (
            "ragged rollout",
            |v| {
                v["rollout"]["logp"] = serde_json::json!([0.0]);
                v["rollout"]["steps"] = serde_json::json!(1);
            },
            "`rollout.values` has 0 entries, the rest of the state needs 1",
        ),
        (
            "zero rollout length",
            |v| v["config"]["rollout"] = serde_json::json!(0),
            "must be positive",
        ),
    ];
    for (what, edit, want) in edits {
        let mut v = saved.clone();
        edit(&mut v);
        std::fs::write(&path, serde_json::to_vec(&v).unwrap()).unwrap();
        let mut agent = PpoAgent::new(&spec, small()).unwrap();
        let e = agent.load(dir.path()).unwrap_err().to_string();
        assert!(e.contains(want), "{what}: {e}");
    }
}

#[test]
fn ppo_runs_from_the_cli_with_settings_and_its_checkpoints_evaluate() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().to_str().unwrap();
    let common = ["run", "--split", "train", "--task", "line", "--agent", "ppo"];
    let o = common::bench(
        &[
            &common[..],
            &["--agent-option", "rollout=32", "--agent-option", "hidden=16", "--train-steps"],
            &["2000", "--eval-every", "1000", "--episodes", "4", "--out", out, "--run-id", "p"],
            &["--quiet"],
        ]
        .concat(),
    );
    assert!(o.status.success(), "{}", common::stderr(&o));
    let run: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(tmp.path().join("p/run.json")).unwrap())
            .unwrap();
    assert_eq!(run["agent"]["params"]["rollout"], 32);
    let ckpt = tmp.path().join("p/ckpt-2000");
    let e = common::bench(&[
        "run",
        "--split",
        "far",
        "--agent",
        ckpt.to_str().unwrap(),
        "--episodes",
        "4",
        "--out",
        out,
        "--quiet",
    ]);
    assert!(e.status.success(), "{}", common::stderr(&e));
    assert!(common::stdout(&e).contains("evaluation only"), "{}", common::stdout(&e));
    // The trained checkpoint is also an agent `calibrate` probes (acting, not learning).
    let c = common::bench(&[
        "calibrate",
        "--task",
        "line",
        "--steps",
        "1500",
        "--envs",
        "2",
        "--agent",
        ckpt.to_str().unwrap(),
    ]);
    assert!(c.status.success(), "{}", common::stderr(&c));
    let text = common::stdout(&c);
    assert!(text.contains(&format!("with the {} agent", ckpt.display())), "{text}");
    assert!(text.contains("std/agent") && !text.contains("oracle agent"), "{text}");
    let bad = common::bench(&[&common[..], &["--agent-option", "rollut=3", "--out", out]].concat());
    let msg = common::stderr(&bad);
    assert!(msg.contains("unknown PPO setting `rollut`") && msg.contains("rollout"), "{msg}");
}

#[test]
fn a_checkpoint_agent_acts_in_training_phases_without_learning() {
    let f = line();
    let spec = common::spec_of(f.as_ref());
    let cfg = PpoConfig { rollout: 16, hidden: 16, ..small() };
    let mut agent = PpoAgent::new(&spec, cfg).unwrap();
    let mut t = trainer(f.as_ref(), config(4, 400, 400, &[]), 1, "episodic");
    t.run(&mut agent, &mut MemoryOutput::default(), &mut ()).unwrap();
    let saved = tempfile::tempdir().unwrap();
    agent.save(saved.path()).unwrap();
    // Loaded frozen, it trains on other env counts (2 and 3) through many rollouts' worth of
    // steps: no error, no update, the same weights.
    let mut frozen = PpoAgent::from_checkpoint(&spec, saved.path()).unwrap();
    assert!(!frozen.learns());
    for envs in [2, 3] {
        let mut t = trainer(f.as_ref(), config(envs, 600, 600, &[]), 1, "periodic-200");
        t.run(&mut frozen, &mut MemoryOutput::default(), &mut ()).unwrap();
    }
    assert_eq!(frozen.updates(), agent.updates());
    let after = tempfile::tempdir().unwrap();
    frozen.save(after.path()).unwrap();
    let bytes = |d: &std::path::Path| std::fs::read(d.join("weights.safetensors")).unwrap();
    assert!(bytes(saved.path()) == bytes(after.path()), "a frozen agent's weights changed");
}

#[test]
fn two_policy_trains_a_separate_network_on_backward_goals() {
    let f = line();
    let spec = common::spec_of(f.as_ref());
    let cfg = PpoConfig { two_policy: true, rollout: 32, ..small() };
    let mut agent = PpoAgent::new(&spec, cfg.clone()).unwrap();
    let mut t = trainer(f.as_ref(), config(4, 4000, 4000, &[]), 1, "fb-rl-gt-2000");
    t.run(&mut agent, &mut MemoryOutput::default(), &mut ()).unwrap();
    let dir = tempfile::tempdir().unwrap();
    agent.save(dir.path()).unwrap();
    let fresh_dir = tempfile::tempdir().unwrap();
    PpoAgent::new(&spec, cfg).unwrap().save(fresh_dir.path()).unwrap();
    let tensors = |d: &std::path::Path| {
        candle_core::safetensors::load(d.join("weights.safetensors"), &candle_core::Device::Cpu)
            .unwrap()
    };
    let (trained, fresh) = (tensors(dir.path()), tensors(fresh_dir.path()));
    for name in ["actor.2.weight", "pi1.actor.2.weight"] {
        let a = trained[name].flatten_all().unwrap().to_vec1::<f32>().unwrap();
        let b = fresh[name].flatten_all().unwrap().to_vec1::<f32>().unwrap();
        assert_ne!(a, b, "{name} was trained");
    }
    let mut single = PpoAgent::new(&spec, small()).unwrap();
    let e = single.load(dir.path()).unwrap_err().to_string();
    assert!(e.contains("two_policy") && e.contains("(32, true,"), "{e}");
}

#[test]
fn the_cnn_reads_camera_views_and_its_runs_resume_bit_identically() {
    let f = line();
    let options = spp_benchmark::TaskOptions::new();
    let task = f
        .make(&spp_benchmark::TaskRequest {
            split: f.train_split(),
            mode: spp_benchmark::TaskMode::Train,
            obs_mode: spp_benchmark::ObsMode::Rgb,
            options: &options,
            env: 0,
        })
        .unwrap();
    let spec = task.spec().clone();
    let cfg = || PpoConfig { rollout: 16, epochs: 2, image_size: 32, ..small() };
    let rgb = |steps: u64, cut: Option<u64>| {
        let mut c = config(2, steps, 200, &["train"]);
        c.obs_mode = spp_benchmark::ObsMode::Rgb;
        c.interrupt_at_step = cut;
        c
    };
    let full_dir = tempfile::tempdir().unwrap();
    let mut t = trainer(f.as_ref(), rgb(400, None), 1, "episodic");
    let mut out = spp_benchmark::results::RunDir::create(full_dir.path()).unwrap();
    let mut agent = PpoAgent::new(&spec, cfg()).unwrap();
    t.run(&mut agent, &mut out, &mut ()).unwrap();
    assert!(agent.updates() >= 10);

    let cut_dir = tempfile::tempdir().unwrap();
    let mut t = trainer(f.as_ref(), rgb(400, Some(250)), 1, "episodic");
    let mut out = spp_benchmark::results::RunDir::create(cut_dir.path()).unwrap();
    assert!(t.run(&mut PpoAgent::new(&spec, cfg()).unwrap(), &mut out, &mut ()).is_err());
    let (_, ckpt) =
        spp_benchmark::harness::checkpoint::latest_checkpoint(cut_dir.path()).unwrap().unwrap();
    let mut resumed = PpoAgent::new(&spec, cfg()).unwrap();
    let mut t = trainer(f.as_ref(), rgb(400, None), 1, "episodic");
    let (a, b) = t.restore(&ckpt, &mut resumed).unwrap();
    drop(out); // the interrupted writer's lock goes with it
    let mut out = spp_benchmark::results::RunDir::resume(cut_dir.path(), a, b).unwrap();
    t.run(&mut resumed, &mut out, &mut ()).unwrap();
    let weights =
        |d: &std::path::Path| std::fs::read(d.join("ckpt-400/agent/weights.safetensors")).unwrap();
    assert_eq!(weights(full_dir.path()), weights(cut_dir.path()));
    let w = candle_core::safetensors::load(
        full_dir.path().join("ckpt-400/agent/weights.safetensors"),
        &candle_core::Device::Cpu,
    )
    .unwrap();
    assert!(w.contains_key("cnn.0.weight") && w.contains_key("cnn.proj.weight"));
}
