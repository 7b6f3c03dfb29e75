//! `spp-bench run`: train under a regime and evaluate at checkpoints, or evaluate only
//! (the run itself is `spp_runner::execute`, shared with the Python package's sweeps).

use anyhow::Result;
use spp_benchmark::record::publish::{is_spp_recording, MCAP_MAGIC, RRD_MAGIC};
use spp_benchmark::record::Recorder;
use spp_benchmark::results::guard::check_file;
use spp_runner::{execute, Invocation, NewRun, Recording, Registry, RunPlan};

use super::RunArgs;
use crate::progress::ProgressEvents;
use crate::summary::summary_table;

pub use spp_runner::CRATE_VERSION;

fn default_threads() -> usize {
    std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1)
}

fn plan(args: &RunArgs) -> RunPlan {
    match &args.resume {
        Some(dir) => RunPlan::Resume(dir.clone()),
        None => RunPlan::New(Box::new(NewRun {
            task: args.task.clone(),
            splits: args.split.clone(),
            agent: args.agent.clone(),
            agent_config: args.agent_config.clone(),
            agent_options: args.agent_options.clone(),
            regime: args.regime.clone(),
            train_steps: args.train_steps,
            eval_every: args.eval_every,
            split_eval_every: args.split_eval_every.clone(),
            episodes: args.episodes,
            envs: args.envs.map(|k| k as usize),
            seed: args.seed,
            obs_mode: args.obs_mode.parse().expect("clap restricts the values"),
            options: args.options.clone(),
            greedy: args.greedy,
            out: args.out.clone(),
            run_id: args.run_id.clone(),
        })),
    }
}

/// Refuses a recording path where the recording could not go, before the run starts: a
/// folder, a missing parent folder, or a file that is not a recording spp-bench wrote (an
/// earlier recording, whose header names spp-bench, is replaced).
fn check_recording_path(path: &std::path::Path, magic: &[u8]) -> Result<()> {
    if let Some(parent) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
        if !parent.is_dir() {
            anyhow::bail!(
                "cannot record to {}: its folder {} does not exist",
                path.display(),
                parent.display()
            );
        }
    }
    check_file(path, "run --record-*", |head| is_spp_recording(head, magic))?;
    Ok(())
}

fn recording(args: &RunArgs) -> Result<Option<Recording>> {
    if let Some(path) = &args.record_mcap {
        check_recording_path(path, MCAP_MAGIC)?;
    }
    if let Some(path) = &args.record_rerun {
        check_recording_path(path, RRD_MAGIC)?;
    }
    let mut recorders: Vec<Box<dyn Recorder>> = Vec::new();
    if let Some(path) = &args.record_mcap {
        recorders.push(Box::new(spp_benchmark::record::mcap::McapRecorder::create(path, false)?));
    }
    if let Some(path) = &args.record_rerun {
        recorders.push(rerun_recorder(path)?);
    }
    if recorders.is_empty() {
        return Ok(None);
    }
    let fanout: Box<dyn Recorder> = Box::new(spp_benchmark::record::Fanout(recorders));
    Ok(Some((args.record_episodes.clone(), fanout)))
}

/// The .rrd recorder (cargo feature `rerun`).
#[cfg(feature = "rerun")]
fn rerun_recorder(path: &std::path::Path) -> Result<Box<dyn Recorder>> {
    Ok(Box::new(spp_benchmark::record::rerun::RerunRecorder::create(path)?))
}

/// Without the `rerun` feature: an error telling how to build it in.
#[cfg(not(feature = "rerun"))]
fn rerun_recorder(path: &std::path::Path) -> Result<Box<dyn Recorder>> {
    Err(anyhow::anyhow!(rerun_missing(path)))
}

/// What `--record-rerun` says in a build without the rerun SDK (unit-tested in every build).
#[cfg_attr(feature = "rerun", allow(dead_code))]
pub fn rerun_missing(path: &std::path::Path) -> String {
    format!(
        "--record-rerun {}: this spp-bench was built without the rerun SDK (cargo feature \
         `rerun`, off by default: it more than doubles the first build); rebuild with \
         `cargo build --release --features rerun` or run `cargo run --release --features rerun \
         -- run ...` (--record-mcap needs no feature)",
        path.display()
    )
}

/// Runs `spp-bench run`.
pub fn run(args: RunArgs) -> Result<()> {
    if args.allow_commit_change && args.resume.is_none() {
        anyhow::bail!("--allow-commit-change continues a stopped run: it needs --resume DIR");
    }
    let threads = args.threads.map(|t| t as usize).unwrap_or_else(default_threads);
    super::learner_threads::give_learner_threads(threads);
    let registry = Registry::load()?;
    let invocation = Invocation {
        threads,
        command_line: std::env::args().collect(),
        interrupt_at_step: args.interrupt_at_step,
        keep_checkpoints: args.keep_checkpoints,
        allow_commit_change: args.allow_commit_change,
    };
    let mut events = ProgressEvents::new(args.quiet);
    let finished = execute(&registry, plan(&args), invocation, recording(&args)?, &mut events)?;
    drop(events);
    println!("{}", summary_table(&finished.summary.evals, &finished.summary.totals));
    println!("results: {}", finished.root.display());
    Ok(())
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_missing_rerun_message_names_the_file_and_the_feature() {
        let m = super::rerun_missing(std::path::Path::new("ep.rrd"));
        assert!(m.contains("ep.rrd") && m.contains("--features rerun"), "{m}");
    }
}
