//! A run's `run.json` through its life, the same for both drivers (the CLI's trainer and a
//! Python training loop): the record a new run starts with, what a resumed invocation adds,
//! the mark of completion, the default run id, and whether a stopped run may be continued.

use std::path::Path;
use std::time::{SystemTime, UNIX_EPOCH};

use spp_benchmark::harness::Counters;
use spp_benchmark::results::{
    read_run, ComponentRecord, RunRecord, RunSettings, RunStatus, RESULTS_SCHEMA_VERSION,
    SEMANTICS_VERSION,
};
use spp_benchmark::TaskSpec;

use crate::{cpu, provenance, track, ResumeRefusal, RunnerError, CRATE_VERSION, GIT_COMMIT};

/// What a new run's record is made of besides its settings.
pub struct RecordStart {
    /// The run's folder name.
    pub run_id: String,
    /// The settings.
    pub settings: RunSettings,
    /// The agent's name and parameters.
    pub agent: ComponentRecord,
    /// Whether the agent reads privileged state.
    pub privileged_agent: bool,
    /// The regime's name and parameters.
    pub regime: ComponentRecord,
    /// The simulator's provenance (from the first task instance).
    pub simulator: std::collections::BTreeMap<String, String>,
    /// Worker threads of this invocation.
    pub threads: usize,
    /// This invocation's command line.
    pub command_line: Vec<String>,
    /// The counters at the start (the K initial resets).
    pub counters: Counters,
    /// `Some("python")` for a run driven from Python, `None` for the CLI's trainer.
    pub driver: Option<String>,
    /// Keep only the newest N checkpoints.
    pub keep_checkpoints: Option<usize>,
}

/// Seconds since the Unix epoch (the records' time stamps).
pub fn now() -> u64 {
    SystemTime::now().duration_since(UNIX_EPOCH).map(|d| d.as_secs()).unwrap_or(0)
}

/// The record of a new run (status running), with this build's provenance, commit and CPU.
pub fn new_record(start: RecordStart, spec: &TaskSpec) -> RunRecord {
    RunRecord {
        schema_version: RESULTS_SCHEMA_VERSION,
        run_id: start.run_id,
        status: RunStatus::Running,
        track: track(&start.settings, spec),
        agent: start.agent,
        privileged_agent: start.privileged_agent,
        regime: start.regime,
        provenance: provenance(start.settings.task.clone(), start.simulator),
        threads: start.threads,
        command_lines: vec![start.command_line],
        counters: start.counters,
        started_at: now(),
        finished_at: None,
        semantics_version: SEMANTICS_VERSION,
        driver: start.driver,
        commits: vec![GIT_COMMIT.to_string()],
        cpus: vec![cpu::cpu_description()],
        keep_checkpoints: start.keep_checkpoints,
        settings: start.settings,
    }
}

/// Adds a resuming invocation to `record`: its command line, this build's commit and CPU (the
/// lists of records written before they existed are filled first), its threads and, when
/// given, a new `keep_checkpoints`.
pub fn continue_record(
    record: &mut RunRecord,
    threads: usize,
    command_line: Vec<String>,
    keep_checkpoints: Option<usize>,
) {
    if record.commits.is_empty() {
        record.commits = vec![record.provenance.git_commit.clone(); record.command_lines.len()];
    }
    if record.cpus.is_empty() {
        record.cpus = vec![cpu::NOT_RECORDED.into(); record.command_lines.len()];
    }
    record.command_lines.push(command_line);
    record.commits.push(GIT_COMMIT.to_string());
    record.cpus.push(cpu::cpu_description());
    record.threads = threads;
    if keep_checkpoints.is_some() {
        record.keep_checkpoints = keep_checkpoints;
    }
}

/// Marks `record` complete with its final counters.
pub fn finish_record(record: &mut RunRecord, counters: Counters) {
    record.counters = counters;
    record.status = RunStatus::Complete;
    record.finished_at = Some(now());
}

/// `<task>-<splits>-<agent>-<regime>-s<seed>-<UTC time>`.
pub fn default_run_id(s: &RunSettings) -> String {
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
        .replace(['.', ' ', ':'], "_");
    format!("{}-{split}-{agent}-{}-s{}-{}", s.task, s.regime, s.seed, stamp.trim_end_matches('Z'))
}

/// The record of run folder `dir` if it can be continued by this build: same semantics
/// version, not complete, last written by this commit (unless `allow_commit_change`).
pub fn resumable_record(dir: &Path, allow_commit_change: bool) -> Result<RunRecord, RunnerError> {
    let record = read_run(dir, CRATE_VERSION)?;
    let refuse = |why| RunnerError::CannotResume { dir: dir.to_path_buf(), why };
    if record.semantics_version != SEMANTICS_VERSION {
        return Err(refuse(ResumeRefusal::OtherSemantics { run: record.semantics_version }));
    }
    if record.status == RunStatus::Complete {
        return Err(refuse(ResumeRefusal::Complete));
    }
    if record.last_commit() != GIT_COMMIT && !allow_commit_change {
        return Err(refuse(ResumeRefusal::OtherCommit { run: record.last_commit().to_string() }));
    }
    Ok(record)
}
