//! `spp-bench calibrate --task T`: each measure's values in normal play and in ground-truth
//! irreversible states, for the random agent and the task's oracle (or the agents given with
//! `--agent`, a trained checkpoint included), to choose thresholds.

use std::collections::BTreeMap;

use anyhow::Result;
use clap::Args;
use comfy_table::{presets::UTF8_FULL_CONDENSED, Table};
use spp_benchmark::harness::{TrainConfig, Trainer};
use spp_benchmark::results::{MemoryOutput, PhaseRecord};
use spp_benchmark::{MeasureThresholds, ObsMode};

use spp_baselines::measures::{DistanceMeasure, Entropy, LowRule, StdDev};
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
    /// Agents to probe, in order (repeatable): `random`, `oracle`, `adversary` or a trained
    /// checkpoint folder (`results/<id>/ckpt-N`, acting as in training, without learning).
    /// Default: `random`, then the task's oracle if it has one.
    #[arg(long = "agent")]
    agents: Vec<String>,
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

/// The task's threshold of each measure/group name (`std/tcp`, `ent/tcp+peg`, ...), with the
/// rule the measure itself applies (`LowRule`: std and ent strictly below, l2 and dtw at most).
fn thresholds_by_name(m: &MeasureThresholds) -> BTreeMap<String, (f64, LowRule)> {
    let mut out = BTreeMap::new();
    let mut add = |measure: &str, keys: &[String], threshold: f64, rule: LowRule| {
        out.insert(format!("{measure}/{}", keys.join("+")), (threshold, rule));
    };
    for g in &m.std {
        add("std", &g.keys, g.threshold, StdDev::LOW);
    }
    for g in &m.ent {
        add("ent", &g.keys, g.threshold, Entropy::LOW);
    }
    for (measure, groups) in [("l2", &m.l2), ("dtw", &m.dtw), ("dtw-window", &m.dtw_window)] {
        for g in groups {
            add(measure, &g.keys, g.threshold, DistanceMeasure::LOW);
        }
    }
    out
}

fn is_low(value: f64, (threshold, rule): (f64, LowRule)) -> bool {
    rule.is_low(value, threshold)
}

/// `12.5 % of 64` (the share of checks that are low), or `-` without checks.
fn share(low: usize, of: usize) -> String {
    if of == 0 {
        "-".into()
    } else {
        format!("{:.1} % of {of}", 100.0 * low as f64 / of as f64)
    }
}

/// One agent's table: per measure/group the values in normal play and in ground-truth
/// irreversible phases, the share of checks below the task's threshold in each, and per measure
/// of several groups the share of checks where every group is low (what `ours-*` decides on).
fn table(phases: &[PhaseRecord], thresholds: &BTreeMap<String, (f64, LowRule)>) -> Table {
    let mut values: BTreeMap<String, (Vec<f64>, Vec<f64>)> = BTreeMap::new();
    // Per measure: (checks, checks with every group low), normal and irreversible.
    let mut every: BTreeMap<String, ([usize; 2], [usize; 2], usize)> = BTreeMap::new();
    for p in phases {
        let stuck = p.ground_truth_irreversible;
        let mut groups: BTreeMap<&str, (usize, bool)> = BTreeMap::new();
        for m in &p.measures {
            let e = values.entry(m.name.clone()).or_default();
            if stuck {
                e.1.push(m.value)
            } else {
                e.0.push(m.value)
            }
            if let Some(&t) = thresholds.get(&m.name) {
                let measure = m.name.split('/').next().unwrap_or_default();
                let g = groups.entry(measure).or_insert((0, true));
                g.0 += 1;
                g.1 &= is_low(m.value, t);
            }
        }
        for (measure, (n, all_low)) in groups {
            let e = every.entry(measure.to_string()).or_default();
            let side = if stuck { &mut e.1 } else { &mut e.0 };
            side[0] += 1;
            side[1] += usize::from(all_low);
            e.2 = e.2.max(n);
        }
    }
    let mut t = Table::new();
    t.load_preset(UTF8_FULL_CONDENSED).set_header(vec![
        "measure/group",
        "normal play",
        "ground-truth irreversible",
        "low: normal play",
        "low: irreversible",
    ]);
    for (name, (mut normal, mut stuck)) in values {
        let (low_normal, low_stuck) = match thresholds.get(&name) {
            Some(&th) => {
                let count = |v: &[f64]| v.iter().filter(|&&x| is_low(x, th)).count();
                (share(count(&normal), normal.len()), share(count(&stuck), stuck.len()))
            }
            None => ("-".into(), "-".into()),
        };
        t.add_row(vec![name, summary(&mut normal), summary(&mut stuck), low_normal, low_stuck]);
    }
    for (measure, (normal, stuck, groups)) in every {
        if groups > 1 {
            t.add_row(vec![
                format!("{measure}: every group"),
                String::new(),
                String::new(),
                share(normal[1], normal[0]),
                share(stuck[1], stuck[0]),
            ]);
        }
    }
    t
}

/// Runs the calibration and prints one table per agent.
pub fn calibrate(args: CalibrateArgs) -> Result<()> {
    let registry = Registry::load()?;
    let factory = registry.task(&args.task)?;
    let task_thresholds = trainer_thresholds(factory)?;
    let thresholds = thresholds_by_name(&task_thresholds);
    let explicit = !args.agents.is_empty();
    let agents =
        if explicit { args.agents.clone() } else { vec!["random".into(), "oracle".into()] };
    for agent_name in &agents {
        let config = TrainConfig::training_only(args.seed, args.envs as usize, args.steps);
        let interval = args.interval;
        let mut trainer = Trainer::new(factory, config, 1, &|spec| {
            let n = interval.unwrap_or(spec.defaults.periodic_reset_steps.max(1200));
            registry.regime(&format!("probe-{n}"), spec)
        })?;
        let spec = trainer.spec().clone();
        if !explicit && agent_name == "oracle" && factory.oracle(&spec).is_none() {
            continue;
        }
        let mut agent = registry.agent(agent_name, factory, &spec, None, args.steps, "probe")?;
        let mut out = MemoryOutput { keep_phases: true, ..Default::default() };
        trainer.run(agent.as_mut(), &mut out, &mut ())?;
        let t = table(&out.phases, &thresholds);
        let checks = out.phases.iter().filter(|p| !p.measures.is_empty()).count();
        println!(
            "{} with the {agent_name} agent, {} env steps, {checks} failed-phase checks:\n{t}",
            factory.id(),
            args.steps
        );
    }
    println!("the task's thresholds: {}", serde_json::to_string(&task_thresholds)?);
    Ok(())
}

fn trainer_thresholds(factory: &dyn spp_benchmark::TaskFactory) -> Result<MeasureThresholds> {
    let task = factory.make(&spp_benchmark::TaskRequest {
        split: factory.train_split(),
        mode: spp_benchmark::TaskMode::Train,
        obs_mode: ObsMode::State,
        options: &Default::default(),
        env: 0,
    })?;
    Ok(task.spec().measures.clone())
}
