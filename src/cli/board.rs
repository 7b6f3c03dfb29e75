//! `spp-bench submit` (result folders -> a validated entry) and `spp-bench leaderboard`
//! (entries -> the Markdown board).

use std::path::PathBuf;

use anyhow::{Context, Result};
use clap::Args;
use spp_benchmark::results::guard::check_file;
use spp_benchmark::results::{write_atomic, write_json_atomic};
use spp_leaderboard::board::{board, BoardTask, BoardTasks, BOARD_HEADING};
use spp_leaderboard::entries_dir::read_entries;
use spp_leaderboard::entry::entry_of;
use spp_leaderboard::{load_run, LoadedRun};

use super::run::CRATE_VERSION;
use spp_runner::Registry;

/// Arguments of `spp-bench submit`.
#[derive(Args, Debug)]
pub struct SubmitArgs {
    /// Run folders of one configuration (several seeds).
    #[arg(required = true)]
    results: Vec<PathBuf>,
    /// Entry name (the file is `<entries>/<name>.json`).
    #[arg(long)]
    name: String,
    /// Entries folder.
    #[arg(long, default_value = "leaderboard/entries")]
    entries: PathBuf,
    /// Replace an entry of the same name.
    #[arg(long)]
    force: bool,
}

/// Arguments of `spp-bench leaderboard`.
#[derive(Args, Debug)]
pub struct LeaderboardArgs {
    /// Entries folder.
    #[arg(long, default_value = "leaderboard/entries")]
    entries: PathBuf,
    /// Write the board here (Markdown) instead of printing it: a new file, or a board an earlier
    /// `spp-bench leaderboard` wrote (any other file is refused).
    #[arg(long)]
    out: Option<PathBuf>,
}

/// Validates the runs and writes the entry.
pub fn submit(args: SubmitArgs) -> Result<()> {
    if args.name.is_empty()
        || !args.name.chars().all(|c| c.is_ascii_alphanumeric() || "-_.".contains(c))
    {
        anyhow::bail!("entry name `{}` must be letters, digits, `-`, `_` or `.`", args.name);
    }
    if args.entries.exists() && !args.entries.is_dir() {
        anyhow::bail!("the entries folder {} is a file; give a folder", args.entries.display());
    }
    let path = args.entries.join(format!("{}.json", args.name));
    if path.is_dir() {
        anyhow::bail!("{} is a folder, not an entry file; nothing was changed", path.display());
    }
    if path.exists() && !args.force {
        anyhow::bail!(
            "entry `{}` exists ({}); pass --force to replace it, or pick another --name",
            args.name,
            path.display()
        );
    }
    check_distinct(&args.results)?;
    let registry = Registry::load()?;
    let runs: Vec<LoadedRun> = args
        .results
        .iter()
        .map(|d| {
            load_run(d, CRATE_VERSION).with_context(|| format!("cannot submit {}", d.display()))
        })
        .collect::<Result<_>>()?;
    let task = &runs[0].run.settings.task.name;
    let factory = registry.task(task)?;
    let official = |split: &str| factory.split(split).ok().map(|s| s.episodes);
    let entry = entry_of(&args.name, &runs, &official).map_err(anyhow::Error::msg)?;
    let mut seeds: Vec<(u64, &PathBuf)> = Vec::new();
    for (run, dir) in runs.iter().zip(&args.results) {
        let seed = run.run.settings.seed;
        if let Some((_, other)) = seeds.iter().find(|(s, _)| *s == seed) {
            anyhow::bail!(
                "seed {seed} appears twice ({} and {}): an entry's runs are distinct seeds",
                other.display(),
                dir.display()
            );
        }
        seeds.push((seed, dir));
    }
    std::fs::create_dir_all(&args.entries)
        .with_context(|| format!("cannot create the entries folder {}", args.entries.display()))?;
    write_json_atomic(&path, &entry)?;
    println!("wrote {}", path.display());
    Ok(())
}

/// Refuses a run folder given twice (by any spelling of its path).
fn check_distinct(dirs: &[PathBuf]) -> Result<()> {
    let mut seen: Vec<(PathBuf, &PathBuf)> = Vec::new();
    for d in dirs {
        let real = d.canonicalize().with_context(|| format!("cannot submit {}", d.display()))?;
        if let Some((_, first)) = seen.iter().find(|(r, _)| *r == real) {
            anyhow::bail!(
                "run folder {} is given twice ({} and {}): each run counts once",
                real.display(),
                first.display(),
                d.display()
            );
        }
        seen.push((real, d));
    }
    Ok(())
}

/// The registered tasks in the board's order, with their splits and whether each is a
/// tutorial.
pub fn board_tasks(registry: &Registry) -> BoardTasks {
    BoardTasks(
        registry
            .tasks()
            .iter()
            .map(|f| BoardTask {
                id: f.id().to_string(),
                name: f.id().name,
                tutorial: f.is_tutorial(),
                splits: f.splits().iter().map(|s| s.name.clone()).collect(),
            })
            .collect(),
    )
}

/// Renders the board from the entries.
pub fn leaderboard(args: LeaderboardArgs) -> Result<()> {
    let entries = read_entries(&args.entries)?;
    let md = board(&entries, &board_tasks(&Registry::load()?));
    match args.out {
        Some(path) => {
            // Replaces only a board it wrote (a user's file of that name is refused).
            check_file(&path, "leaderboard", |head| head.starts_with(BOARD_HEADING.as_bytes()))?;
            write_atomic(&path, md.as_bytes())
                .with_context(|| format!("cannot write {}", path.display()))?;
            println!("wrote {}", path.display());
        }
        None => print!("{md}"),
    }
    Ok(())
}
