//! `spp-bench bench`: speed measurements (never asserted in tests).

use std::time::Instant;

use anyhow::Result;
use clap::{Args, ValueEnum};
use spp_baselines::RandomAgent;
use spp_benchmark::harness::{TrainConfig, Trainer};
use spp_benchmark::results::MemoryOutput;

use spp_runner::limits::{MAX_ENVS, MAX_THREADS};
use spp_runner::Registry;

/// What to measure.
#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum BenchTarget {
    /// Env steps per second of a task (`--task`, default the line world: harness overhead) with a
    /// random agent: simulation, rendering (`--obs-mode rgb`), reward, everything but learning.
    Harness,
    /// The simulation layer: physics step, snapshot/restore, rendering on the current adapter.
    Sim,
    /// The near-irreversibility measures: per-step feed and per-check cost on 3-d states.
    Measures,
    /// Sawyer-Peg: where a step's time goes (resets, IK, collision checks, physics, peg
    /// checks, observations; the two rendered views with `--obs-mode rgb`).
    SawyerPeg,
    /// PPO: update throughput of the MLP and CNN networks, end-to-end SPP training speed.
    Ppo,
}

/// Arguments of `spp-bench bench`.
#[derive(Args, Debug)]
pub struct BenchArgs {
    /// What to measure.
    #[arg(value_enum, default_value = "harness")]
    target: BenchTarget,
    /// Envs K.
    #[arg(long, default_value_t = 16, value_parser = clap::value_parser!(u64).range(1..=MAX_ENVS as u64))]
    envs: u64,
    /// Env steps per measurement.
    #[arg(long, default_value_t = 4_000_000, value_parser = clap::value_parser!(u64).range(1..))]
    steps: u64,
    /// Worker threads (comma-separated list to compare).
    #[arg(long, value_delimiter = ',', default_value = "1", value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(1..=MAX_THREADS as u64))]
    threads: Vec<usize>,
    /// Regime.
    #[arg(long, default_value = "periodic-10k")]
    regime: String,
    /// Task of the `harness` target.
    #[arg(long, default_value = "line")]
    task: String,
    /// Observation mode of the `harness` target.
    #[arg(long, default_value = "state", value_parser = ["state", "rgb"])]
    obs_mode: String,
    /// Repetitions (the best is reported with the median).
    #[arg(long, default_value_t = 3, value_parser = clap::value_parser!(u32).range(1..=1000))]
    repeat: u32,
}

/// Runs the benchmark and prints steps per second.
pub fn bench(args: BenchArgs) -> Result<()> {
    match args.target {
        BenchTarget::Harness => harness(&args),
        BenchTarget::Sim => sim(&args),
        BenchTarget::SawyerPeg => sawyer_peg(&args),
        BenchTarget::Measures => measures(&args),
        BenchTarget::Ppo => super::bench_ppo::bench_ppo(args.repeat, args.steps, &args.threads),
    }
}

fn measures(args: &BenchArgs) -> Result<()> {
    use spp_baselines::measures::{
        DistanceMeasure, DistanceParams, Entropy, NearIrreversibility, PointDistance, StdDev,
    };
    use spp_benchmark::{EntropyKey, KeyThreshold, MeasureState};
    let keys = vec![KeyThreshold { keys: vec!["hand".into()], threshold: 0.1 }];
    let grid = vec![EntropyKey {
        keys: vec!["hand".into()],
        low: vec![-1.0; 3],
        high: vec![1.0; 3],
        bins: vec![40, 20, 20],
        threshold: 4.0,
    }];
    let distance = |kind| -> Box<dyn NearIrreversibility> {
        Box::new(DistanceMeasure::new(kind, &keys, DistanceParams::default()).expect("valid"))
    };
    let measures: Vec<(&str, Box<dyn NearIrreversibility>, usize)> = vec![
        ("std (300-step phase)", Box::new(StdDev::new(&keys)?), 300),
        ("ent (300-step phase, 40x20x20 grid)", Box::new(Entropy::new(&grid)?), 300),
        ("l2 (600-step history)", distance(PointDistance::L2), 600),
        ("dtw (600-step history)", distance(PointDistance::DtwCoordinates), 600),
        ("dtw-window (600-step history)", distance(PointDistance::DtwWindow), 600),
    ];
    println!("near-irreversibility measures on one 3-d key ({} repetitions)", args.repeat);
    let mut state = MeasureState::default();
    for (name, mut m, steps) in measures {
        let reps = args.repeat.max(1) * 10;
        let mut feed_ns = 0.0;
        let mut check_ms = 0.0;
        for r in 0..reps {
            let t = Instant::now();
            for i in 0..steps {
                let x = ((i as u32 * 7919 + r * 104_729) % 1000) as f32 / 500.0 - 1.0;
                state.set("hand", &[x, (x * 3.1).sin(), (x * 1.7).cos()]);
                m.feed(&state);
            }
            feed_ns += t.elapsed().as_secs_f64() * 1e9 / steps as f64;
            let t = Instant::now();
            std::hint::black_box(m.evaluate());
            check_ms += t.elapsed().as_secs_f64() * 1e3;
        }
        let n = f64::from(reps);
        println!("  {name:<36} feed {:>7.1} ns/step   check {:>8.3} ms", feed_ns / n, check_ms / n);
    }
    Ok(())
}

fn sawyer_peg(args: &BenchArgs) -> Result<()> {
    use spp_benchmark::TaskFactory;
    use spp_tasks::sawyer_peg::{profile, SawyerPegConfig, SawyerPegFactory};
    let factory = SawyerPegFactory::new()?;
    let config = |name: &str| -> Result<SawyerPegConfig> {
        let split = factory.splits().iter().find(|s| s.name == name).expect("built-in split");
        Ok(split.config::<SawyerPegConfig>()?)
    };
    let steps = args.steps.min(200_000);
    let frames = if args.obs_mode == "rgb" { 400 } else { 0 };
    println!(
        "Sawyer-Peg, one env, random actions, {steps} steps (in-domain; resets also novel-box)"
    );
    let figures = profile(&config("in-domain")?, &config("novel-box")?, steps, frames)?;
    for f in figures {
        println!("  {:<64} {:>10.2} {}", f.name, f.value, f.unit);
    }
    Ok(())
}

fn sim(args: &BenchArgs) -> Result<()> {
    let (figures, adapter) = spp_tools::sim_bench::run(args.repeat.max(1))?;
    println!("simulation layer: 60-body table scene; adapter {adapter}");
    for f in figures {
        println!("  {:<62} {:>12.1} {}", f.name, f.value, f.unit);
    }
    for split in ["train", "all-ood"] {
        let rate =
            spp_tools::spp_view::wrist_view_frames_per_second(split, 100 * args.repeat.max(1))?;
        let name = format!("one SPP 224x224 wrist view + readback ({split})");
        println!("  {name:<62} {rate:>12.1} frames/s");
    }
    Ok(())
}

fn harness(args: &BenchArgs) -> Result<()> {
    let registry = Registry::load()?;
    let factory = registry.task(&args.task)?;
    println!(
        "env steps/s: task {}, {} observations, random agent, regime {}, K = {}, {} env steps, phase records counted not kept",
        factory.id(), args.obs_mode, args.regime, args.envs, args.steps
    );
    for &threads in &args.threads {
        let mut rates = Vec::new();
        for rep in 0..args.repeat {
            let mut config =
                TrainConfig::training_only(u64::from(rep), args.envs as usize, args.steps);
            config.obs_mode = args.obs_mode.parse().expect("clap restricts the values");
            let mut trainer = Trainer::new(factory, config, threads, &|spec| {
                registry.regime(&args.regime, spec)
            })?;
            let mut agent = RandomAgent::new(trainer.spec().action_space.clone());
            let mut out = MemoryOutput::default();
            let t = Instant::now();
            let summary = trainer.run(&mut agent, &mut out, &mut ())?;
            let secs = t.elapsed().as_secs_f64();
            rates.push(summary.totals.env_steps as f64 / secs);
        }
        rates.sort_by(f64::total_cmp);
        let median = rates[rates.len() / 2];
        let best = rates[rates.len() - 1];
        println!(
            "threads {threads}: median {:.0} env steps/s ({:.0} ns/step), best {:.0} env steps/s",
            median,
            1e9 / median,
            best
        );
    }
    Ok(())
}
