//! Versioned result records: `run.json`, the lines of `train.jsonl` and `eval.jsonl`.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::goal::GoalKind;
use crate::harness::counters::{Counters, ResetCause};
use crate::observation::ObsMode;
use crate::regime::MeasureValue;
use crate::task::TaskId;

/// Version of the record format; a reader refuses records of another version.
pub const RESULTS_SCHEMA_VERSION: u32 = 1;

/// Version of the semantics that decide the numbers (regimes, measures, reference agents'
/// protocol defaults), recorded in every `run.json`. Runs of different versions are never
/// grouped together, and `submit` takes only the current one.
///
/// - 1: up to the fidelity audit (run.json without the field).
/// - 2: distance measures check once per 600 new states and reset at the first low check
///   (n_tol 1); RM-ObjectNav counts consecutive low phases; SPP's entropy grid covers the
///   random-goal box; PPO under `fb-rl-gt` trains two policies.
/// - 3: state-mode vectors the paper's agent could recognise (`spp-v2`: egocentric hand to
///   object and object to goal, no base position in proprio; `sawyer-peg-v3`: the reference's
///   low-dim keys, 4 frames stacked); SPP's Pos-OoD draws the container from the countertop
///   space training draws objects from, rotation unchanged; PPO's input normaliser divides by
///   at least 0.05 (a feature constant in training no longer saturates at evaluation).
pub const SEMANTICS_VERSION: u32 = 3;

fn semantics_v1() -> u32 {
    1
}

/// The first number of a record that JSON cannot hold (NaN or infinite), named by its field;
/// checked where records are written, so a run never writes a line it cannot read back.
pub trait NonFinite {
    /// `Some((field, value))` for the first NaN or infinite value.
    fn non_finite(&self) -> Option<(String, f64)>;
}

fn first_bad(values: impl IntoIterator<Item = (String, f64)>) -> Option<(String, f64)> {
    values.into_iter().find(|(_, v)| !v.is_finite())
}

impl NonFinite for PhaseRecord {
    fn non_finite(&self) -> Option<(String, f64)> {
        let measures = self.measures.iter().map(|m| (format!("measures.{}", m.name), m.value));
        first_bad(std::iter::once(("return".to_string(), self.return_)).chain(measures))
    }
}

impl NonFinite for EvalRecord {
    fn non_finite(&self) -> Option<(String, f64)> {
        let fixed = [
            ("success_rate", self.success_rate),
            ("success_ci95.low", self.success_ci95.0),
            ("success_ci95.high", self.success_ci95.1),
            ("mean_return", self.mean_return),
            ("mean_length", self.mean_length),
        ]
        .map(|(n, v)| (n.to_string(), v));
        let metrics = self.metrics.iter().map(|(k, v)| (format!("metrics.{k}"), *v));
        first_bad(fixed.into_iter().chain(metrics))
    }
}

/// Why a phase ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PhaseEnd {
    /// Success or a hard End (Gymnasium's `terminated`).
    Terminated,
    /// The phase budget ran out (`truncated`).
    Budget,
    /// The regime ended it at once on the ground-truth test.
    GroundTruth,
    /// A simulation fault.
    Fault,
}

/// One line of `train.jsonl`: a phase that ended, with the decision that followed.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PhaseRecord {
    /// Env slot.
    pub env: usize,
    /// The env's phase index (0-based).
    pub phase: u64,
    /// Env steps over all envs when the phase ended (lockstep count times K).
    pub total_steps: u64,
    /// Resets over all envs after this decision (envs are resolved in index order).
    pub total_resets: u64,
    /// This env's steps so far.
    pub env_steps: u64,
    /// This env's resets after this decision.
    pub env_resets: u64,
    /// Goal kind of the phase.
    pub goal_kind: GoalKind,
    /// Steps in the phase.
    pub length: u32,
    /// Sum of rewards in the phase.
    #[serde(rename = "return")]
    pub return_: f64,
    /// The goal was achieved.
    pub success: bool,
    /// Why the phase ended.
    pub end: PhaseEnd,
    /// The ground-truth test at the phase end (logged for every regime).
    pub ground_truth_irreversible: bool,
    /// Steps of the phase spent in a ground-truth irreversible state.
    pub ground_truth_steps: u32,
    /// The agent asked for a reset.
    pub agent_requested_reset: bool,
    /// The reset that followed, if any.
    pub reset: Option<ResetCause>,
    /// Measure values the regime computed at this phase end.
    pub measures: Vec<MeasureValue>,
    /// The simulation fault that ended the phase (kind and what happened), if one did.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fault: Option<crate::task::SimFault>,
    /// The scripted return that followed the phase instead of a reset (`oracle-reset`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub scripted_return: Option<ScriptedReturn>,
}

/// A scripted return after a phase (the `oracle-reset` regime): the backward oracle's drive.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct ScriptedReturn {
    /// Env steps it took (counted in `env_steps`; `total_steps` includes them).
    pub steps: u32,
    /// It passed the task's start-state test (else a reset followed, in `reset`).
    pub reached: bool,
}

/// One line of `eval.jsonl`: one split evaluated at one checkpoint.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EvalRecord {
    /// Checkpoint index (0 = before training, or the only one of an eval-only run).
    pub checkpoint: u64,
    /// Training env steps at the checkpoint.
    pub total_steps: u64,
    /// Training resets at the checkpoint.
    pub total_resets: u64,
    /// Split name.
    pub split: String,
    /// Evaluation episodes.
    pub episodes: u32,
    /// Successful episodes.
    pub successes: u32,
    /// `successes / episodes`.
    pub success_rate: f64,
    /// 95 % Wilson interval of the success rate.
    pub success_ci95: (f64, f64),
    /// Mean episode return.
    pub mean_return: f64,
    /// Mean episode length.
    pub mean_length: f64,
    /// Means of task metrics (SPL...).
    pub metrics: BTreeMap<String, f64>,
    /// Per-episode success, in task order (`1`/`0`), for bootstrap statistics.
    pub episode_success: String,
    /// Episodes that ended in a simulation fault (counted as failures); absent when none.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub faults: u32,
}

fn is_zero(n: &u32) -> bool {
    *n == 0
}

/// Name and parameters of the agent or regime of a run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ComponentRecord {
    /// Stable name.
    pub name: String,
    /// Parameters.
    pub params: serde_json::Value,
}

/// Where a number came from (DESIGN "Provenance").
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Provenance {
    /// spp-bench crate version.
    pub crate_version: String,
    /// Git commit the binary was built from (`unknown` outside a checkout).
    pub git_commit: String,
    /// Task ID with version.
    pub task: TaskId,
    /// Simulator stack facts from the task (physics engine version, render adapter, driver).
    pub simulator: BTreeMap<String, String>,
    /// Operating system and architecture.
    pub platform: String,
}

/// Lifecycle of a run folder.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum RunStatus {
    /// Started, not finished (or stopped: resume it).
    Running,
    /// Finished.
    Complete,
}

/// What `run` was asked to do: enough to resume it exactly.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunSettings {
    /// Task ID with version.
    pub task: TaskId,
    /// The split training draws from.
    pub train_split: String,
    /// Splits evaluated at each checkpoint.
    pub eval_splits: Vec<String>,
    /// Splits evaluated on a longer interval of their own (env steps, a multiple of
    /// `eval_every`): only at the checkpoints on it and at the last (absent: none).
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub split_eval_every: BTreeMap<String, u64>,
    /// Task options.
    pub options: BTreeMap<String, String>,
    /// Observation mode.
    pub obs_mode: ObsMode,
    /// Agent registry name (or checkpoint path) as given.
    pub agent: String,
    /// Agent settings as TOML text (the `--agent-config` file with `--agent-option`
    /// overrides), if any.
    pub agent_config: Option<String>,
    /// Regime registry name.
    pub regime: String,
    /// Run seed.
    pub seed: u64,
    /// Training envs K.
    pub num_envs: usize,
    /// Training env steps (0: evaluation only).
    pub train_steps: u64,
    /// Checkpoint interval in env steps.
    pub eval_every: u64,
    /// Episodes per split (`None`: the split's own number).
    pub eval_episodes: Option<u32>,
    /// Greedy evaluation actions.
    pub greedy: bool,
}

/// `run.json`: settings, provenance and the final counters of a run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunRecord {
    /// [`RESULTS_SCHEMA_VERSION`].
    pub schema_version: u32,
    /// The run folder's name.
    pub run_id: String,
    /// Running or complete.
    pub status: RunStatus,
    /// The protocol track (`lite`, `official` or `custom`) and observation mode.
    pub track: String,
    /// What was asked.
    pub settings: RunSettings,
    /// The agent's name and parameters.
    pub agent: ComponentRecord,
    /// The agent reads privileged state (scripted oracles): marked in every table.
    pub privileged_agent: bool,
    /// The regime's name and parameters.
    pub regime: ComponentRecord,
    /// Provenance.
    pub provenance: Provenance,
    /// Worker threads of the last session (results do not depend on it).
    pub threads: usize,
    /// Command lines that produced this folder (one per session, resumes included).
    pub command_lines: Vec<Vec<String>>,
    /// Final (or, while running, last checkpoint's) counters over all envs.
    pub counters: Counters,
    /// Seconds since the Unix epoch when the run started.
    pub started_at: u64,
    /// Seconds since the Unix epoch when it finished.
    pub finished_at: Option<u64>,
    /// [`SEMANTICS_VERSION`] of the build that started the run (1 when absent: older runs).
    #[serde(default = "semantics_v1")]
    pub semantics_version: u32,
    /// What drove the harness when it was not the CLI's trainer (`python`: the Python
    /// package's vector env with a Python agent); absent for CLI runs.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub driver: Option<String>,
    /// The git commit of the build of each invocation, in the order of `command_lines`
    /// (empty in runs made before it was recorded: `provenance.git_commit` is the first).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub commits: Vec<String>,
    /// The CPU of each invocation (model and SIMD features, `spp_runner::cpu`), in the order
    /// of `command_lines`; runs are bit-identical on one machine, not always across CPUs
    /// (docs/protocol.md). Empty in runs made before it was recorded; an entry `not recorded`
    /// stands for such an invocation in a run resumed since.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub cpus: Vec<String>,
    /// How many checkpoints the run keeps (the newest); absent: all.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub keep_checkpoints: Option<usize>,
}

impl RunRecord {
    /// The commit of the build that last wrote to the run.
    pub fn last_commit(&self) -> &str {
        self.commits.last().unwrap_or(&self.provenance.git_commit)
    }
}
