//! Command-line parsing and dispatch.

mod bench;
mod bench_ppo;
mod board;
mod calibrate;
mod cli_spec;
mod learner_threads;
mod list;
mod measure;
mod report;
mod run;
mod site;
mod site_media;

use std::path::PathBuf;

use anyhow::Result;
use clap::{Args, Parser, Subcommand};
use spp_runner::limits::{MAX_ENVS, MAX_THREADS};

/// spp-bench: a benchmark for reset-minimizing reinforcement learning.
#[derive(Parser, Debug)]
#[command(name = "spp-bench", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// List tasks, splits, regimes and agents with their parameters.
    List,
    /// Train under a reset regime and evaluate on splits (or only evaluate).
    Run(Box<RunArgs>),
    /// Plots and tables of success versus resets and steps from result folders.
    Report(report::ReportArgs),
    /// Validate result folders of one configuration and write a leaderboard entry.
    Submit(board::SubmitArgs),
    /// Render the leaderboard from its entries.
    Leaderboard(board::LeaderboardArgs),
    /// The leaderboard, run reports and task pages as a static web site.
    Site(site::SiteArgs),
    /// Measure speed (harness, simulation, measures).
    Bench(bench::BenchArgs),
    /// Print each measure's values in normal play and in irreversible states, to choose thresholds.
    Calibrate(calibrate::CalibrateArgs),
    /// Compute a measure on a recorded trajectory (JSONL) with the decisions ours-M would take.
    Measure(measure::MeasureArgs),
    /// Every subcommand's arguments as JSON, from these definitions (for the property tests).
    #[command(name = "cli-spec", hide = true)]
    CliSpec,
}

/// Arguments of `spp-bench run`.
#[derive(Args, Debug, Clone)]
pub struct RunArgs {
    /// Splits to evaluate (repeat or comma-separate); a split unique to one task selects it.
    #[arg(long, value_delimiter = ',', required_unless_present = "resume")]
    pub split: Vec<String>,
    /// Task name (needed when a split name is shared by several tasks).
    #[arg(long)]
    pub task: Option<String>,
    /// Agent name (default: the task's scripted oracle where it has one, else `random`).
    #[arg(long)]
    pub agent: Option<String>,
    /// Agent settings as a TOML file (PPO: gamma, lr, rollout, epochs, minibatches, hidden...).
    #[arg(long, value_name = "FILE.toml")]
    pub agent_config: Option<PathBuf>,
    /// An agent setting `name=value` (repeatable; overrides the file).
    #[arg(long = "agent-option", value_name = "NAME=VALUE", value_parser = parse_key_value)]
    pub agent_options: Vec<(String, String)>,
    /// Reset regime (episodic, periodic-10k, fb-rl-gt, agent, ...).
    #[arg(long, default_value = "episodic")]
    pub regime: String,
    /// Training env steps; 0 evaluates only (default: 0 for agents that do not learn, else the
    /// task's lite protocol).
    #[arg(long)]
    pub train_steps: Option<u64>,
    /// Checkpoint and evaluation interval in env steps (default: the task's lite protocol).
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..))]
    pub eval_every: Option<u64>,
    /// Evaluate a split only every STEPS env steps (a multiple of --eval-every) and at the end,
    /// e.g. `vis-ood=500000` (repeatable): cheap dense curves on some splits, sparse on others.
    #[arg(long = "split-eval-every", value_name = "SPLIT=STEPS", value_parser = parse_split_steps)]
    pub split_eval_every: Vec<(String, u64)>,
    /// Evaluation episodes per split (default: the split's own number, 200 for the paper's tasks).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..))]
    pub episodes: Option<u32>,
    /// Training envs K (default: the task's protocol value).
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..=MAX_ENVS as u64))]
    pub envs: Option<u64>,
    /// Worker threads (results are bit-identical for any number).
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..=MAX_THREADS as u64))]
    pub threads: Option<u64>,
    /// Run seed.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Observation mode.
    #[arg(long, default_value = "state", value_parser = ["state", "rgb"])]
    pub obs_mode: String,
    /// Task option `name=value` (repeatable), validated by the task.
    #[arg(long = "option", value_name = "NAME=VALUE", value_parser = parse_key_value)]
    pub options: Vec<(String, String)>,
    /// Take the most likely action in evaluation instead of sampling.
    #[arg(long)]
    pub greedy: bool,
    /// Folder the run folder is created in.
    #[arg(long, default_value = "results")]
    pub out: PathBuf,
    /// Name of the run folder (default: task, split, agent, regime, seed and time).
    #[arg(long)]
    pub run_id: Option<String>,
    /// Continue a stopped run from its last checkpoint.
    #[arg(long, conflicts_with_all = ["split", "task", "train_steps", "eval_every", "split_eval_every", "episodes", "envs", "options", "run_id", "agent_config", "agent_options", "agent", "regime", "seed", "obs_mode", "greedy", "out"])]
    pub resume: Option<PathBuf>,
    /// Keep only the newest N checkpoints (default: all; on --resume, what the run started
    /// with). Each is a full copy of the run's state: a PPO rgb checkpoint holds its rollout.
    #[arg(long, value_name = "N", value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(1..=10_000))]
    pub keep_checkpoints: Option<usize>,
    /// With --resume: continue a run last written by a build of another git commit.
    #[arg(long)]
    pub allow_commit_change: bool,
    /// No progress bars.
    #[arg(long)]
    pub quiet: bool,
    /// Record evaluation episodes of the final evaluation to this MCAP file.
    #[arg(long, value_name = "FILE.mcap")]
    pub record_mcap: Option<PathBuf>,
    /// Record the final evaluation's chosen episodes and the training curves (per-phase
    /// success, resets, measures, reset events) to this rerun file (`rerun FILE.rrd` shows it).
    /// Needs a build with the `rerun` cargo feature (`cargo build --release --features rerun`).
    #[arg(long, value_name = "FILE.rrd")]
    pub record_rerun: Option<PathBuf>,
    /// Task indices to record (in every evaluated split).
    #[arg(long, value_delimiter = ',', default_value = "0")]
    pub record_episodes: Vec<u32>,
    /// Stop abruptly at this many env steps (to test resuming).
    #[arg(long, hide = true)]
    pub interrupt_at_step: Option<u64>,
}

fn parse_key_value(s: &str) -> Result<(String, String), String> {
    match s.split_once('=') {
        Some((k, v)) if !k.is_empty() => Ok((k.to_string(), v.to_string())),
        _ => Err(format!("`{s}` is not NAME=VALUE")),
    }
}

fn parse_split_steps(s: &str) -> Result<(String, u64), String> {
    let (split, steps) = parse_key_value(s)?;
    match steps.parse::<u64>() {
        Ok(n) if n > 0 => Ok((split, n)),
        _ => Err(format!("`{steps}` in `{s}` is not a positive number of env steps")),
    }
}

/// Parses the command line and runs the command.
pub fn main() -> Result<()> {
    let cli = Cli::parse();
    match cli.command {
        Command::List => list::list(),
        Command::Run(args) => run::run(*args),
        Command::Report(args) => report::report(args),
        Command::Submit(args) => board::submit(args),
        Command::Leaderboard(args) => board::leaderboard(args),
        Command::Site(args) => site::site(args),
        Command::Bench(args) => bench::bench(args),
        Command::Calibrate(args) => calibrate::calibrate(args),
        Command::Measure(args) => measure::measure(args),
        Command::CliSpec => cli_spec::cli_spec(),
    }
}
