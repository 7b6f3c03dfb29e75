//! `spp-bench site OUT`: the leaderboard, run reports and task pages as a static web site
//! (`spp_leaderboard::site` writes it; this gathers the entries, runs and task facts).

use std::path::PathBuf;
use std::time::Instant;

use anyhow::{Context, Result};
use clap::Args;
use spp_benchmark::results::guard::check_folder;
use spp_benchmark::{ObsMode, TaskFactory, TaskOptions};
use spp_leaderboard::entries_dir::read_entries;
use spp_leaderboard::load_run;
use spp_leaderboard::report_files::collect_runs;
use spp_leaderboard::site::{thousands, write_site, SiteInput, SiteRun, TaskInfo};
use spp_leaderboard::training_success::training_records;
use spp_runner::{training_spec, Registry};

use super::run::CRATE_VERSION;
use super::site_media;

/// Arguments of `spp-bench site`.
#[derive(Args, Debug)]
pub struct SiteArgs {
    /// Folder the site is written to: a new or empty folder, or a site an earlier `spp-bench
    /// site` wrote (replaced as a whole once the new site is complete); any other folder, a
    /// file, `.` or an ancestor of the current folder is refused.
    out: PathBuf,
    /// Entries folder.
    #[arg(long, default_value = "leaderboard/entries")]
    entries: PathBuf,
    /// Run folders, or folders holding run folders (repeatable).
    #[arg(long, num_args = 1..)]
    runs: Vec<PathBuf>,
    /// Tasks whose pages get camera views and the oracle's strips (rendered, a few seconds per
    /// split): `all`, `none`, or task names.
    #[arg(long, value_delimiter = ',', default_value = "all")]
    media: Vec<String>,
}

fn protocol(factory: &dyn TaskFactory) -> Result<Vec<(String, String)>> {
    let spec = training_spec(factory, ObsMode::State, &TaskOptions::new())?;
    let d = &spec.defaults;
    let modes: Vec<String> = factory.obs_modes().iter().map(ToString::to_string).collect();
    let mut rows = vec![
        ("task version".to_string(), spec.id.to_string()),
        ("training split".into(), factory.train_split().name.clone()),
        ("training envs K (each initial reset counts)".into(), d.num_envs.to_string()),
        ("phase length (steps)".into(), spec.phase_len.to_string()),
        ("evaluation episode length (steps)".into(), thousands(u64::from(d.eval_episode_len))),
        ("lite protocol: train steps".into(), thousands(d.lite_train_steps)),
        ("lite protocol: evaluate every".into(), thousands(d.lite_eval_every)),
        ("periodic regime: reset every (steps)".into(), thousands(d.periodic_reset_steps)),
        ("fb-rl-gt regime: reset every (steps)".into(), thousands(d.fb_reset_steps)),
        ("observation modes".into(), modes.join(", ")),
    ];
    if factory.obs_modes().contains(&ObsMode::Rgb) {
        let rgb = training_spec(factory, ObsMode::Rgb, &TaskOptions::new())?;
        let cams: Vec<String> = rgb
            .observation_space
            .cameras
            .iter()
            .map(|c| format!("{} {}x{}", c.name, c.width, c.height))
            .collect();
        rows.push(("cameras".into(), cams.join(", ")));
    }
    for o in factory.options() {
        rows.push((
            format!("option {}", o.name),
            format!("{} (accepted {}; default {})", o.description, o.accepted, o.default),
        ));
    }
    Ok(rows)
}

/// Which tasks get pictures: `all`, `none` or registered task names (others refused).
fn media_of(registry: &Registry, media: &[String]) -> Result<Vec<String>> {
    let names: Vec<String> = registry.tasks().iter().map(|f| f.id().name).collect();
    match media {
        [one] if one == "all" => Ok(names),
        [one] if one == "none" => Ok(Vec::new()),
        _ => {
            for m in media {
                registry.task(m)?;
            }
            Ok(media.to_vec())
        }
    }
}

fn tasks(registry: &Registry, media: &[String]) -> Result<Vec<TaskInfo>> {
    registry
        .tasks()
        .iter()
        .map(|f| {
            let id = f.id();
            let media = media.contains(&id.name);
            Ok(TaskInfo {
                id: id.to_string(),
                name: id.name.clone(),
                description: f.description(),
                protocol: protocol(f.as_ref())?,
                splits: site_media::splits(registry, f.as_ref(), media)?,
            })
        })
        .collect()
}

/// Builds the site and prints its pages and weight.
pub fn site(args: SiteArgs) -> Result<()> {
    let started = Instant::now();
    // The folder is checked before anything is read or rendered (seconds), and again when the
    // site is swapped in.
    check_folder(&args.out, "site")?;
    if let (Ok(out), Ok(entries)) = (args.out.canonicalize(), args.entries.canonicalize()) {
        if entries.starts_with(&out) {
            anyhow::bail!(
                "{} holds the entries folder {}; writing the site there would replace it: \
                 give another path",
                args.out.display(),
                args.entries.display()
            );
        }
    }
    let entries = read_entries(&args.entries)?;
    let dirs = collect_runs(&args.runs)?;
    let runs: Vec<SiteRun> = dirs
        .into_iter()
        .map(|dir| {
            let mut loaded = load_run(&dir, CRATE_VERSION)
                .with_context(|| format!("cannot show {}", dir.display()))?;
            // Training success (task-goal phases between checkpoints) as one more split.
            let training = training_records(&dir, &loaded)
                .with_context(|| format!("cannot show {}", dir.display()))?;
            loaded.evals.extend(training);
            Ok(SiteRun { dir, loaded })
        })
        .collect::<Result<_>>()?;
    let registry = Registry::load()?;
    let media = media_of(&registry, &args.media)?;
    let tasks = tasks(&registry, &media)?;
    let board_tasks = super::board::board_tasks(&registry);
    let input =
        SiteInput { entries, runs, tasks, board_tasks, crate_version: CRATE_VERSION.into() };
    let written = write_site(&input, &args.out)?;
    let html: Vec<_> =
        written.files.iter().filter(|(p, _)| p.extension().is_some_and(|x| x == "html")).collect();
    let total: u64 = written.files.iter().map(|(_, n)| n).sum();
    let biggest = html.iter().map(|(_, n)| *n).max().unwrap_or(0);
    println!(
        "wrote {} ({} pages, {} files, {:.0} KB; largest page {:.0} KB) in {:.1} s",
        args.out.join("index.html").display(),
        html.len(),
        written.files.len(),
        total as f64 / 1024.0,
        biggest as f64 / 1024.0,
        started.elapsed().as_secs_f64()
    );
    Ok(())
}
