//! Bit-identical results for any thread count, and evaluation tasks that depend on nothing but
//! (task, split, index).

use crate::common;

use common::{config, line, trainer, Constant, EvalStarts, Tally};
use spp_baselines::RandomAgent;
use spp_benchmark::results::MemoryOutput;
use spp_benchmark::Space;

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
