//! `spp-bench run`: train under a regime and evaluate at checkpoints, or evaluate only.

use std::cell::RefCell;
use std::path::{Path, PathBuf};
use std::time::{SystemTime, UNIX_EPOCH};

use anyhow::{bail, Context, Result};
use spp_benchmark::harness::checkpoint::latest_checkpoint;
use spp_benchmark::harness::{HarnessError, Trainer};
use spp_benchmark::results::{
    read_run, ComponentRecord, RunDir, RunRecord, RunSettings, RunStatus, RESULTS_SCHEMA_VERSION,
    SEMANTICS_VERSION,
};
use spp_benchmark::{ObsMode, TaskFactory, TaskSpec};
use spp_runner::{provenance, track, train_config, Registry};

use super::RunArgs;
use crate::progress::ProgressEvents;
use crate::summary::summary_table;

pub use spp_runner::CRATE_VERSION;

fn now() -> u64 {
    SystemTime::now().duration_since(UNIX_EPOCH).map(|d| d.as_secs()).unwrap_or(0)
}

fn default_threads() -> usize {
    std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1)
}

/// The agent of a run without `--agent`: the task's scripted oracle, else `random`.
fn default_agent(factory: &dyn TaskFactory, spec: &TaskSpec) -> String {
    if factory.oracle(spec).is_some() { "oracle" } else { "random" }.to_string()
}

/// Builds the settings of a new run from the arguments, with the task's protocol defaults.
fn new_settings(
    args: &RunArgs,
    factory: &dyn TaskFactory,
    spec: &TaskSpec,
    learns: bool,
) -> Result<RunSettings> {
    let d = &spec.defaults;
    let train_steps = args.train_steps.unwrap_or(if learns { d.lite_train_steps } else { 0 });
    Ok(RunSettings {
        task: factory.id(),
        train_split: factory.train_split().name.clone(),
        eval_splits: args.split.clone(),
        options: args.options.iter().cloned().collect(),
        obs_mode: args.obs_mode.parse().expect("clap restricts the values"),
        agent: args.agent.clone().unwrap_or_else(|| default_agent(factory, spec)),
        agent_config: spp_runner::agent_config::settings_text(
            args.agent_config.as_deref(),
            &args.agent_options,
        )?,
        regime: args.regime.clone(),
        seed: args.seed,
        num_envs: args.envs.map(|k| k as usize).unwrap_or(d.num_envs),
        train_steps,
        eval_every: args.eval_every.unwrap_or(d.lite_eval_every.min(train_steps.max(1))),
        eval_episodes: args.episodes,
        greedy: args.greedy,
    })
}

fn default_run_id(s: &RunSettings) -> String {
    let stamp =
        humantime::format_rfc3339_seconds(SystemTime::now()).to_string().replace([':', '-'], "");
    let split = s.eval_splits.join("+");
    // An agent given as a checkpoint path is named by its last components, without slashes.
    let agent: String = s
        .agent
        .trim_end_matches('/')
        .rsplit('/')
        .take(2)
        .collect::<Vec<_>>()
        .into_iter()
        .rev()
        .collect::<Vec<_>>()
        .join("_")
        .replace(['.', ' '], "_");
    format!("{}-{split}-{agent}-{}-s{}-{}", s.task, s.regime, s.seed, stamp.trim_end_matches('Z'))
}

/// Runs `spp-bench run`.
pub fn run(args: RunArgs) -> Result<()> {
    let registry = Registry::load()?;
    let threads = args.threads.map(|t| t as usize).unwrap_or_else(default_threads);
    let command_line: Vec<String> = std::env::args().collect();
    let (factory, mut settings, resume_from) = match &args.resume {
        Some(dir) => {
            let record = read_run(dir, CRATE_VERSION)
                .with_context(|| format!("cannot resume {}", dir.display()))?;
            if record.semantics_version != SEMANTICS_VERSION {
                bail!(
                    "{} was run under semantics version {}; this spp-bench has {} and cannot \
                     continue it with the same meaning: start a new run",
                    dir.display(),
                    record.semantics_version,
                    SEMANTICS_VERSION
                );
            }
            if record.status == RunStatus::Complete {
                bail!("{} is a complete run; nothing to resume", dir.display());
            }
            let factory = registry.task(&record.settings.task.name)?;
            if factory.id() != record.settings.task {
                bail!(
                    "{} was run on {}, this spp-bench has {}",
                    dir.display(),
                    record.settings.task,
                    factory.id()
                );
            }
            (factory, record.settings.clone(), Some((dir.clone(), record)))
        }
        None => {
            let factory = registry.resolve(args.task.as_deref(), &args.split)?;
            let placeholder = new_settings(&args, factory, &probe_spec(factory, &args)?, false)?;
            (factory, placeholder, None)
        }
    };
    let spec = probe_spec_for(factory, &settings)?;
    let steps_hint = match resume_from {
        Some(_) => settings.train_steps,
        None => args.train_steps.unwrap_or(spec.defaults.lite_train_steps),
    };
    let agent_settings = settings.agent_config.clone();
    let mut agent = registry.agent(
        &settings.agent,
        factory,
        &spec,
        agent_settings.as_deref(),
        steps_hint,
        &settings.regime,
    )?;
    if resume_from.is_none() {
        settings = new_settings(&args, factory, &spec, agent.learns())?;
    }
    let regime_probe = registry.regime(&settings.regime, &spec)?;
    let mut recorders: Vec<Box<dyn spp_benchmark::record::Recorder>> = Vec::new();
    if let Some(path) = &args.record_mcap {
        recorders.push(Box::new(spp_benchmark::record::mcap::McapRecorder::create(path, false)?));
    }
    if let Some(path) = &args.record_rerun {
        recorders.push(Box::new(spp_benchmark::record::rerun::RerunRecorder::create(path)?));
    }
    let mut trainer =
        Trainer::new(factory, train_config(&settings, args.interrupt_at_step), threads, &|spec| {
            registry.regime(&settings.regime, spec)
        })?;

    if !recorders.is_empty() {
        let fanout = spp_benchmark::record::Fanout(recorders);
        trainer.record(args.record_episodes.clone(), Box::new(fanout));
    }
    let (run_dir, mut record) = match resume_from {
        Some((dir, mut record)) => {
            let (train_bytes, eval_bytes) = match latest_checkpoint(&dir)? {
                Some((_, ckpt)) => trainer
                    .restore(&ckpt, agent.as_mut())
                    .with_context(|| format!("cannot resume from {}", ckpt.display()))?,
                None => (0, 0),
            };
            let run_dir = RunDir::resume(&dir, train_bytes, eval_bytes)?;
            record.command_lines.push(command_line);
            record.threads = threads;
            (run_dir, record)
        }
        None => {
            let run_id = args.run_id.clone().unwrap_or_else(|| default_run_id(&settings));
            let root = args.out.join(&run_id);
            let run_dir = RunDir::create(&root)?;
            let record = RunRecord {
                schema_version: RESULTS_SCHEMA_VERSION,
                run_id,
                status: RunStatus::Running,
                track: track(&settings, &spec),
                agent: ComponentRecord { name: agent.name(), params: agent.params() },
                privileged_agent: agent.uses_privileged_state(),
                regime: ComponentRecord {
                    name: regime_probe.name(),
                    params: regime_probe.params(),
                },
                provenance: provenance(factory.id(), trainer.simulator_provenance()),
                threads,
                command_lines: vec![command_line],
                counters: trainer.totals(),
                started_at: now(),
                finished_at: None,
                semantics_version: SEMANTICS_VERSION,
                driver: None,
                settings,
            };
            (run_dir, record)
        }
    };
    run_dir.write_run(&record)?;
    let root: PathBuf = run_dir.root().to_path_buf();
    let shared = RefCell::new(record.clone());
    let on_checkpoint = |totals: &spp_benchmark::harness::Counters| {
        let mut r = shared.borrow_mut();
        r.counters = totals.clone();
        if let Err(e) = write_run_json(&root, &r) {
            eprintln!("warning: could not update run.json: {e:#}");
        }
    };
    let mut events = ProgressEvents::new(args.quiet, Box::new(on_checkpoint));
    let mut run_dir = run_dir;
    let outcome = trainer.run(agent.as_mut(), &mut run_dir, &mut events);
    drop(events);
    let summary = match outcome {
        Ok(s) => s,
        Err(HarnessError::Interrupted { at_step }) => {
            bail!(
                "run interrupted at {at_step} env steps; continue it with --resume {}",
                root.display()
            )
        }
        Err(e) => return Err(e.into()),
    };
    record.counters = summary.totals.clone();
    record.status = RunStatus::Complete;
    record.finished_at = Some(now());
    run_dir.write_run(&record)?;
    println!("{}", summary_table(&summary.evals, &summary.totals));
    println!("results: {}", root.display());
    Ok(())
}

fn write_run_json(root: &Path, record: &RunRecord) -> Result<()> {
    spp_benchmark::results::write_json_atomic(&root.join("run.json"), record)?;
    Ok(())
}

fn probe_spec(factory: &dyn TaskFactory, args: &RunArgs) -> Result<TaskSpec> {
    let obs_mode: ObsMode = args.obs_mode.parse().expect("clap restricts the values");
    let options = args.options.iter().cloned().collect();
    spec_of(factory, obs_mode, &options)
}

fn probe_spec_for(factory: &dyn TaskFactory, s: &RunSettings) -> Result<TaskSpec> {
    spec_of(factory, s.obs_mode, &s.options)
}

fn spec_of(
    factory: &dyn TaskFactory,
    obs_mode: ObsMode,
    options: &spp_benchmark::TaskOptions,
) -> Result<TaskSpec> {
    if !factory.obs_modes().contains(&obs_mode) {
        bail!("task {} has no `{obs_mode}` observation mode", factory.id());
    }
    let task = factory
        .make(&spp_benchmark::TaskRequest {
            split: factory.train_split(),
            mode: spp_benchmark::TaskMode::Train,
            obs_mode,
            options,
            env: 0,
        })
        .with_context(|| format!("task {}", factory.id()))?;
    Ok(task.spec().clone())
}
