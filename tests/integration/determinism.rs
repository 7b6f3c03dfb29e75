//! Bit-identical results for any thread count (the harness's and the learner's), and evaluation
//! tasks that depend on nothing but (task, split, index).

use crate::common;

use common::{config, line, trainer, Constant, EvalStarts, Tally};
use spp_baselines::RandomAgent;
use spp_benchmark::results::MemoryOutput;
use spp_benchmark::Space;
use std::process::Command;

fn run(
    threads: usize,
    regime: &str,
    seed: u64,
) -> (MemoryOutput, spp_benchmark::harness::Counters) {
    let f = line();
    let mut c = config(6, 3000, 1000, &["train", "far"]);
    c.seed = seed;
    c.options.insert("slip".into(), "0.2".into());
    // Force the pool: the line world is too cheap for the adaptive policy to use it.
    c.parallelism = spp_benchmark::harness::Parallelism::Always;
    let mut t = trainer(f.as_ref(), c, threads, regime);
    let mut out = MemoryOutput { keep_phases: true, ..Default::default() };
    let s = t.run(&mut Tally::default(), &mut out, &mut ()).unwrap();
    (out, s.totals)
}

#[test]
fn one_two_and_three_threads_give_bit_identical_records() {
    let (a, ca) = run(1, "periodic-300", 3);
    for threads in [2, 3] {
        let (b, cb) = run(threads, "periodic-300", 3);
        assert_eq!(ca, cb);
        assert_eq!(a.phases, b.phases, "phase records differ with {threads} threads");
        assert_eq!(a.evals, b.evals, "eval records differ with {threads} threads");
    }
    assert!(a.phases.len() > 50 && a.evals.len() == 6);
}

#[test]
fn the_run_seed_changes_training_but_not_the_evaluation_tasks() {
    let (a, _) = run(1, "periodic-300", 3);
    let (b, _) = run(1, "periodic-300", 4);
    assert_ne!(a.phases, b.phases);
}

#[test]
fn evaluation_tasks_do_not_depend_on_agent_regime_seed_or_training() {
    let f = line();
    let starts =
        |regime: &str, seed: u64, train_steps: u64, agent: Box<dyn spp_benchmark::Agent>| {
            let mut c = config(2, train_steps, 400, &["far"]);
            c.seed = seed;
            c.options.insert("slip".into(), "0.2".into());
            let mut t = trainer(f.as_ref(), c, 1, regime);
            let mut a = EvalStarts { inner: agent, starts: Vec::new() };
            t.run(&mut a, &mut MemoryOutput::default(), &mut ()).unwrap();
            a.starts
        };
    let random =
        || Box::new(RandomAgent::new(Space::Discrete { n: 3 })) as Box<dyn spp_benchmark::Agent>;
    let base = starts("episodic", 1, 0, random());
    assert_eq!(base.len(), 12);
    let others = [
        starts("periodic-100", 9, 400, random()),
        starts("fb-rl-gt", 2, 800, Box::new(Constant(0))),
        starts("agent", 5, 400, Box::new(spp_tasks::line::LineOracle)),
    ];
    for other in &others {
        // Every checkpoint evaluates the same 12 tasks.
        for chunk in other.chunks(12) {
            assert!(chunk.iter().zip(&base).all(|(a, b)| a.bit_eq(b)));
        }
    }
    // The tasks differ from each other (the seed hash is used).
    assert!(base.windows(2).any(|w| !w[0].bit_eq(&w[1])));
}

/// A short Sawyer-Peg PPO run whose learner (candle) uses `candle_threads` threads in each of
/// its pools: two rollouts of K = 8 x 1024 steps, so each update multiplies 8,192-row batches
/// (large enough for candle's kernels to split across threads).
fn sawyer_ppo_files(out: &std::path::Path, candle_threads: &str) -> Vec<(String, Vec<u8>)> {
    let o = Command::new(env!("CARGO_BIN_EXE_spp-bench"))
        .env("RAYON_NUM_THREADS", candle_threads)
        .env("CANDLE_NUM_THREADS", candle_threads)
        .args(["run", "--task", "sawyer-peg", "--split", "in-domain", "--agent", "ppo"])
        .args(["--regime", "ours-std", "--agent-option", "epochs=2", "--train-steps", "16384"])
        .args(["--eval-every", "16384", "--episodes", "2", "--seed", "3", "--threads", "1"])
        .args(["--run-id", "r", "--quiet", "--out"])
        .arg(out)
        .output()
        .expect("spp-bench runs");
    assert!(o.status.success(), "{}", common::stderr(&o));
    let root = out.join("r");
    // run.json records the invocation (time, command line): compare what the run computed.
    common::read_all(&root)
        .into_iter()
        .filter(|(path, _)| !path.ends_with("run.json"))
        .map(|(path, bytes)| (path.strip_prefix(root.to_str().unwrap()).unwrap().to_owned(), bytes))
        .collect()
}

#[test]
fn the_learners_thread_count_does_not_change_a_ppo_run() {
    let (a, b) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
    let one = sawyer_ppo_files(a.path(), "1");
    let three = sawyer_ppo_files(b.path(), "3");
    let names: Vec<&str> = one.iter().map(|(p, _)| p.as_str()).collect();
    assert!(names.iter().any(|p| p.ends_with("train.jsonl")), "{names:?}");
    assert!(names.iter().any(|p| p.contains("ckpt-16384")), "{names:?}");
    assert_eq!(names, three.iter().map(|(p, _)| p.as_str()).collect::<Vec<_>>());
    for ((path, x), (_, y)) in one.iter().zip(&three) {
        assert!(x == y, "{path} differs between 1 and 3 candle threads");
    }
}
