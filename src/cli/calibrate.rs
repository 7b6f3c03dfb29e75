//! `spp-bench calibrate --task T`: each measure's values in normal play and in ground-truth
//! irreversible states, for the random agent and the task's oracle, to choose thresholds.

use std::collections::BTreeMap;

use anyhow::Result;
use clap::Args;
use comfy_table::{presets::UTF8_FULL_CONDENSED, Table};
use spp_baselines::RandomAgent;
use spp_benchmark::harness::{TrainConfig, Trainer};
use spp_benchmark::results::MemoryOutput;
use spp_benchmark::{Agent, ObsMode};

use spp_runner::Registry;

/// Arguments of `spp-bench calibrate`.
#[derive(Args, Debug)]
pub struct CalibrateArgs {
    /// Task name.
    #[arg(long)]
    task: String,
    /// Env steps per agent.
    #[arg(long, default_value_t = 20_000, value_parser = clap::value_parser!(u64).range(1..))]
    steps: u64,
    /// Envs.
    #[arg(long, default_value_t = 4, value_parser = clap::value_parser!(u64).range(1..=256))]
    envs: u64,
    /// Seed.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Reset interval of the probe (default: the task's periodic interval, at least 1200 steps so
    /// the distance measures' 600-state history fills).
    #[arg(long)]
    interval: Option<u64>,
}

fn quantile(sorted: &[f64], q: f64) -> f64 {
    sorted[((sorted.len() - 1) as f64 * q).round() as usize]
}

fn summary(v: &mut [f64]) -> String {
    if v.is_empty() {
        return "-".into();
    }
    v.sort_by(f64::total_cmp);
    format!(
        "n={} p10={:.4} median={:.4} p90={:.4}",
        v.len(),
        quantile(v, 0.1),
        quantile(v, 0.5),
        quantile(v, 0.9)
    )
}

/// Runs the calibration and prints one table per agent.
pub fn calibrate(args: CalibrateArgs) -> Result<()> {
    let registry = Registry::load()?;
    let factory = registry.task(&args.task)?;
    for agent_name in ["random", "oracle"] {
        let config = TrainConfig::training_only(args.seed, args.envs as usize, args.steps);
        let interval = args.interval;
        let mut trainer = Trainer::new(factory, config, 1, &|spec| {
            let n = interval.unwrap_or(spec.defaults.periodic_reset_steps.max(1200));
            registry.regime(&format!("probe-{n}"), spec)
        })?;
        let spec = trainer.spec().clone();
        let mut agent: Box<dyn Agent> = match agent_name {
            "random" => Box::new(RandomAgent::new(spec.action_space.clone())),
            _ => match factory.oracle(&spec) {
                Some(o) => o,
                None => continue,
            },
        };
        let mut out = MemoryOutput { keep_phases: true, ..Default::default() };
        trainer.run(agent.as_mut(), &mut out, &mut ())?;
        let mut values: BTreeMap<String, (Vec<f64>, Vec<f64>)> = BTreeMap::new();
        for p in &out.phases {
            for m in &p.measures {
                let e = values.entry(m.name.clone()).or_default();
                if p.ground_truth_irreversible {
                    e.1.push(m.value)
                } else {
                    e.0.push(m.value)
                }
            }
        }
        let mut t = Table::new();
        t.load_preset(UTF8_FULL_CONDENSED).set_header(vec![
            "measure/group",
            "normal play",
            "ground-truth irreversible",
        ]);
        for (name, (mut normal, mut stuck)) in values {
            t.add_row(vec![name, summary(&mut normal), summary(&mut stuck)]);
        }
        let checks = out.phases.iter().filter(|p| !p.measures.is_empty()).count();
        println!(
            "{} with the {agent_name} agent, {} env steps, {checks} failed-phase checks:\n{t}",
            factory.id(),
            args.steps
        );
    }
    println!("the task's thresholds: {}", serde_json::to_string(&trainer_thresholds(factory)?)?);
    Ok(())
}

fn trainer_thresholds(
    factory: &dyn spp_benchmark::TaskFactory,
) -> Result<spp_benchmark::MeasureThresholds> {
    let task = factory.make(&spp_benchmark::TaskRequest {
        split: factory.train_split(),
        mode: spp_benchmark::TaskMode::Train,
        obs_mode: ObsMode::State,
        options: &Default::default(),
        env: 0,
    })?;
    Ok(task.spec().measures.clone())
}
