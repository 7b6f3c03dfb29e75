//! One training run from start to finish, as `spp-bench run` does it: settings with the task's
//! protocol defaults, the run folder, the trainer, checkpoints, resuming and the final
//! `run.json`. The CLI and the Python package (sweep trials) both call [`execute`], so a run
//! folder is the same whichever started it.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use spp_benchmark::harness::{
    check_split_eval_every, Counters, HarnessError, HarnessEvents, RunSummary, Trainer,
};
use spp_benchmark::record::Recorder;
use spp_benchmark::results::{ComponentRecord, EvalRecord, RunDir, RunRecord, RunSettings};
use spp_benchmark::{ObsMode, TaskFactory, TaskMode, TaskOptions, TaskRequest, TaskSpec};

use crate::new_run::NewRun;
use crate::run_record::{default_run_id, new_record, resumable_record, RecordStart};
use crate::session::{self, Continuation};
use crate::{agent_config, memory, train_config, Registry, ResumeRefusal, RunnerError};

type Result<T, E = RunnerError> = std::result::Result<T, E>;

/// Checks a new run's settings without running it: the counts, the task (or the splits'
/// task) and splits, observation mode, task options, regime, and the agent with its settings
/// must all resolve (a sweep checks every grid point this way before any trial starts).
pub fn check(registry: &Registry, new: &NewRun) -> Result<()> {
    new.check_bounds()?;
    let factory = registry.resolve(new.task.as_deref(), &new.splits)?;
    let spec = training_spec(factory, new.obs_mode, &options_of(new))?;
    registry.regime(&new.regime, &spec)?;
    if let Some(agent) = &new.agent {
        let text = agent_config::settings_text(new.agent_config.as_deref(), &new.agent_options)?;
        let steps = new.train_steps.unwrap_or(spec.defaults.lite_train_steps);
        registry.agent(agent, factory, &spec, text.as_deref(), steps, &new.regime)?;
    }
    Ok(())
}

/// Start a new run, or continue a stopped one from its last checkpoint.
#[derive(Debug, Clone)]
pub enum RunPlan {
    /// A new run folder.
    New(Box<NewRun>),
    /// The run folder to continue.
    Resume(PathBuf),
}

/// What is true of this invocation only (recorded, never part of the results).
#[derive(Debug, Clone, Default)]
pub struct Invocation {
    /// Worker threads (results are bit-identical for any number).
    pub threads: usize,
    /// The command line, recorded in `run.json`.
    pub command_line: Vec<String>,
    /// The test hook that stops the run abruptly at this many env steps.
    pub interrupt_at_step: Option<u64>,
    /// Keep only the newest N checkpoints (`None`: a new run keeps all, a resumed one keeps
    /// what it was started with).
    pub keep_checkpoints: Option<usize>,
    /// Resume a run last written by a build of another git commit (its records may then mix
    /// two versions of the code; the commits are recorded either way).
    pub allow_commit_change: bool,
}

pub use crate::limits::MAX_KEEP_CHECKPOINTS;

/// Evaluation episodes to record (task indices of every split) and the recorder they go to.
pub type Recording = (Vec<u32>, Box<dyn Recorder>);

/// A finished run.
pub struct Finished {
    /// Its folder.
    pub root: PathBuf,
    /// The evaluations of this invocation and the final counters.
    pub summary: RunSummary,
}

/// Runs `plan` to its end: trains and evaluates at checkpoints (or evaluates only), keeps
/// `run.json`'s counters current at each checkpoint and marks it complete at the end.
/// `recording` records the final evaluation's chosen episodes; `events` sees progress.
pub fn execute(
    registry: &Registry,
    plan: RunPlan,
    invocation: Invocation,
    recording: Option<Recording>,
    events: &mut dyn HarnessEvents,
) -> Result<Finished> {
    check_invocation(&invocation)?;
    let (factory, mut settings, start) = match &plan {
        RunPlan::Resume(dir) => {
            let (factory, record) = resumable(registry, dir, invocation.allow_commit_change)?;
            (factory, record.settings.clone(), Start::Resume(dir.clone(), Box::new(record)))
        }
        RunPlan::New(new) => {
            new.check_bounds()?;
            let factory = registry.resolve(new.task.as_deref(), &new.splits)?;
            let spec = training_spec(factory, new.obs_mode, &options_of(new))?;
            (factory, new_settings(new, factory, &spec, false)?, Start::New(new))
        }
    };
    let spec = training_spec(factory, settings.obs_mode, &settings.options)?;
    let steps_hint = match &start {
        Start::New(new) => new.train_steps.unwrap_or(spec.defaults.lite_train_steps),
        Start::Resume(..) => settings.train_steps,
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
    if let Start::New(new) = &start {
        settings = new_settings(new, factory, &spec, agent.learns())?;
    }
    if let Some((episodes, _)) = &recording {
        check_recorded_episodes(factory, &settings, episodes)?;
    }
    check_memory(&spec, &settings)?;
    let regime_probe = registry.regime(&settings.regime, &spec)?;
    let mut trainer = Trainer::new(
        factory,
        train_config(&settings, invocation.interrupt_at_step),
        invocation.threads,
        &|spec| registry.regime(&settings.regime, spec),
    )?;
    if let Some((episodes, recorder)) = recording {
        trainer.record(episodes, recorder);
    }
    let (mut run_dir, mut record) = match start {
        Start::Resume(dir, record) => {
            resume_from_checkpoint(&dir, &mut trainer, agent.as_mut(), *record, invocation)?
        }
        Start::New(new) => {
            let probe =
                ComponentRecord { name: regime_probe.name(), params: regime_probe.params() };
            start_new_record(new, settings, &spec, &trainer, agent.as_ref(), probe, invocation)?
        }
    };
    let root = run_dir.root().to_path_buf();
    let mut keeper = RunJsonKeeper { root: &root, record: record.clone(), inner: events };
    let summary = match trainer.run(agent.as_mut(), &mut run_dir, &mut keeper) {
        Ok(s) => s,
        Err(HarnessError::Interrupted { at_step }) => {
            return Err(RunnerError::Interrupted { at_step, root })
        }
        Err(e) => return Err(e.into()),
    };
    session::finish_run(&root, &mut record, summary.totals.clone(), true)?;
    Ok(Finished { root, summary })
}

/// Refuses a run whose estimated memory (envs, evaluation batch, the agent's buffers) does
/// not fit in this machine's available memory, before anything is built.
fn check_memory(spec: &TaskSpec, settings: &RunSettings) -> Result<()> {
    let needs = memory::estimate(
        spec,
        settings.num_envs,
        crate::EVAL_BATCH,
        &settings.agent,
        settings.agent_config.as_deref(),
        settings.train_steps,
        &settings.regime,
    )?;
    memory::check_fits(&needs, memory::available_memory())
}

/// Creates a new run's folder and its first record (agent, regime, simulator, counters).
fn start_new_record(
    new: &NewRun,
    settings: RunSettings,
    spec: &TaskSpec,
    trainer: &Trainer<'_>,
    agent: &dyn spp_benchmark::Agent,
    regime: ComponentRecord,
    invocation: Invocation,
) -> Result<(RunDir, RunRecord)> {
    let run_id = new.run_id.clone().unwrap_or_else(|| default_run_id(&settings));
    let root = new.out.join(&run_id);
    let start = RecordStart {
        run_id,
        agent: ComponentRecord { name: agent.name(), params: agent.params() },
        privileged_agent: agent.uses_privileged_state(),
        regime,
        simulator: trainer.simulator_provenance(),
        threads: invocation.threads,
        command_line: invocation.command_line,
        counters: trainer.totals(),
        driver: None,
        keep_checkpoints: invocation.keep_checkpoints,
        settings,
    };
    let record = new_record(start, spec);
    Ok((session::open_new_run(&root, &record)?, record))
}

/// Refuses an invocation's bad counts (threads, `keep_checkpoints`), naming the accepted range.
fn check_invocation(invocation: &Invocation) -> Result<()> {
    crate::limits::check_threads(invocation.threads).map_err(RunnerError::Invalid)?;
    match invocation.keep_checkpoints {
        Some(n) => crate::limits::check_keep_checkpoints(n).map_err(RunnerError::Invalid),
        None => Ok(()),
    }
}

/// Restores the stopped run in `dir` from its newest undamaged checkpoint (from the start when
/// it has none; refused when every one is damaged), cuts its logs back to it and adds this
/// invocation to its record.
fn resume_from_checkpoint(
    dir: &Path,
    trainer: &mut Trainer<'_>,
    agent: &mut dyn spp_benchmark::Agent,
    mut record: RunRecord,
    invocation: Invocation,
) -> Result<(RunDir, RunRecord)> {
    let (latest, skipped) = session::checkpoint_to_resume(dir)?;
    for why in &skipped {
        eprintln!("warning: passing over a damaged checkpoint: {why}");
    }
    let logs = match latest {
        Some(ckpt) => trainer.restore(&ckpt, agent)?,
        None => (0, 0),
    };
    let continuation = Continuation {
        threads: invocation.threads,
        command_line: invocation.command_line,
        keep_checkpoints: invocation.keep_checkpoints,
    };
    let run_dir = session::reopen_run(dir, logs, &mut record, continuation)?;
    Ok((run_dir, record))
}

/// Refuses recorded episode indices that some evaluated split does not have (they would be
/// silently never recorded), naming the split and its range.
fn check_recorded_episodes(
    factory: &dyn TaskFactory,
    settings: &RunSettings,
    episodes: &[u32],
) -> Result<()> {
    for name in &settings.eval_splits {
        let split = factory.split(name)?;
        let n = settings.eval_episodes.unwrap_or(split.episodes);
        if let Some(e) = episodes.iter().find(|&&e| e >= n) {
            return Err(RunnerError::Invalid(format!(
                "record episode {e}: split `{name}` evaluates {n} episodes; accepted: 0..={}",
                n.saturating_sub(1)
            )));
        }
    }
    Ok(())
}

/// How a run starts: new, or from a stopped run's folder and record.
enum Start<'p> {
    New(&'p NewRun),
    Resume(PathBuf, Box<RunRecord>),
}

/// The factory and record of a run folder that can be continued.
fn resumable<'r>(
    registry: &'r Registry,
    dir: &Path,
    allow_commit_change: bool,
) -> Result<(&'r dyn TaskFactory, RunRecord)> {
    let record = resumable_record(dir, allow_commit_change)?;
    let factory = registry.task(&record.settings.task.name)?;
    if factory.id() != record.settings.task {
        return Err(RunnerError::CannotResume {
            dir: dir.to_path_buf(),
            why: ResumeRefusal::OtherTask { run: record.settings.task, this: factory.id() },
        });
    }
    Ok((factory, record))
}

/// Forwards the harness events and rewrites `run.json`'s counters at each checkpoint.
struct RunJsonKeeper<'a> {
    root: &'a Path,
    record: RunRecord,
    inner: &'a mut dyn HarnessEvents,
}

impl HarnessEvents for RunJsonKeeper<'_> {
    fn train_started(&mut self, total: u64, done: u64) {
        self.inner.train_started(total, done);
    }
    fn train_progress(&mut self, totals: &Counters) {
        self.inner.train_progress(totals);
    }
    fn train_finished(&mut self) {
        self.inner.train_finished();
    }
    fn eval_started(&mut self, split: &str, episodes: u32) {
        self.inner.eval_started(split, episodes);
    }
    fn eval_progress(&mut self, done: u32) {
        self.inner.eval_progress(done);
    }
    fn eval_finished(&mut self, record: &EvalRecord) {
        self.inner.eval_finished(record);
    }
    fn checkpoint_saved(&mut self, path: &Path, totals: &Counters) {
        if let Err(e) = session::record_checkpoint(self.root, &mut self.record, totals.clone()) {
            eprintln!("warning: could not update run.json: {e}");
        }
        self.inner.checkpoint_saved(path, totals);
    }
}

fn options_of(new: &NewRun) -> TaskOptions {
    new.options.iter().cloned().collect()
}

/// The agent of a run without an agent name: the task's scripted oracle, else `random`.
fn default_agent(factory: &dyn TaskFactory, spec: &TaskSpec) -> String {
    if factory.oracle(spec).is_some() { "oracle" } else { "random" }.to_string()
}

/// The settings of a new run, with the task's protocol defaults (`learns`: whether the agent
/// trains, which decides the default of `train_steps`).
fn new_settings(
    new: &NewRun,
    factory: &dyn TaskFactory,
    spec: &TaskSpec,
    learns: bool,
) -> Result<RunSettings> {
    let d = &spec.defaults;
    let train_steps = new.train_steps.unwrap_or(if learns { d.lite_train_steps } else { 0 });
    let eval_every = new.eval_every.unwrap_or(d.lite_eval_every.min(train_steps.max(1)));
    let split_eval_every: BTreeMap<String, u64> = new.split_eval_every.iter().cloned().collect();
    check_split_eval_every(&split_eval_every, &new.splits, eval_every)
        .map_err(RunnerError::Invalid)?;
    Ok(RunSettings {
        task: factory.id(),
        train_split: factory.train_split().name.clone(),
        eval_splits: new.splits.clone(),
        split_eval_every,
        options: options_of(new),
        obs_mode: new.obs_mode,
        agent: new.agent.clone().unwrap_or_else(|| default_agent(factory, spec)),
        agent_config: agent_config::settings_text(new.agent_config.as_deref(), &new.agent_options)?,
        regime: new.regime.clone(),
        seed: new.seed,
        num_envs: new.envs.unwrap_or(d.num_envs),
        train_steps,
        eval_every,
        eval_episodes: new.episodes,
        greedy: new.greedy,
    })
}

/// The spec of `factory`'s training task in `obs_mode` with `options` (the task checks the
/// options and the mode).
pub fn training_spec(
    factory: &dyn TaskFactory,
    obs_mode: ObsMode,
    options: &TaskOptions,
) -> Result<TaskSpec> {
    if !factory.obs_modes().contains(&obs_mode) {
        return Err(RunnerError::Invalid(format!(
            "task {} has no `{obs_mode}` observation mode; accepted: {}",
            factory.id(),
            factory.obs_modes().iter().map(|m| m.to_string()).collect::<Vec<_>>().join(", ")
        )));
    }
    let task = factory
        .make(&TaskRequest {
            split: factory.train_split(),
            mode: TaskMode::Train,
            obs_mode,
            options,
            env: 0,
        })
        .map_err(|error| RunnerError::Task { task: factory.id(), error })?;
    Ok(task.spec().clone())
}
