//! `spp-bench measure FILE --measure M`: a measure on a recorded trajectory, with the exact
//! decisions `ours-M` would take, to study measures offline.
//!
//! FILE is JSONL, one object per step: named measure-state vectors (`{"hand": [x, y, z], ...}`,
//! the same keys and lengths on every line) and optionally `"phase_end": true` and
//! `"success": true` on a phase's last step; without markers, phases are cut every
//! `--phase-len` steps (see `spp_runner::trajectory`).

use std::path::PathBuf;

use anyhow::{bail, Context, Result};
use clap::Args;
use spp_baselines::regimes::{build_measure, default_n_tol, NTolMode, Ours, MEASURES};
use spp_benchmark::{KeyThreshold, UnknownName};

use spp_runner::trajectory::replay;
use spp_runner::Registry;

/// Arguments of `spp-bench measure`.
#[derive(Args, Debug)]
pub struct MeasureArgs {
    /// The trajectory (JSONL).
    file: PathBuf,
    /// Measure: std, ent, l2, dtw, dtw-window.
    #[arg(long)]
    measure: String,
    /// Task whose thresholds and key groups to use.
    #[arg(long, default_value = "line")]
    task: String,
    /// Own key groups instead of the task's, `keys=threshold` with keys joined by `+`
    /// (`--group hand=0.1 --group obj=0.02`); not for `ent`, whose grid comes from the task.
    #[arg(long = "group", value_name = "KEYS=THRESHOLD")]
    groups: Vec<String>,
    /// Phase length when the file has no `phase_end` markers.
    #[arg(long, default_value_t = 300, value_parser = clap::value_parser!(u64).range(1..))]
    phase_len: u64,
    /// Count low phases consecutively instead of since the last success.
    #[arg(long)]
    consecutive: bool,
}

fn parse_group(s: &str) -> Result<KeyThreshold> {
    let (keys, t) =
        s.split_once('=').with_context(|| format!("group `{s}` is not KEYS=THRESHOLD"))?;
    let threshold: f64 =
        t.parse().with_context(|| format!("group `{s}`: `{t}` is not a number"))?;
    Ok(KeyThreshold { keys: keys.split('+').map(str::to_string).collect(), threshold })
}

/// Prints the measure at each check and the decision it leads to.
pub fn measure(args: MeasureArgs) -> Result<()> {
    if !MEASURES.contains(&args.measure.as_str()) {
        bail!(UnknownName::new("measure", &args.measure, &MEASURES));
    }
    let registry = Registry::load()?;
    let factory = registry.task(&args.task)?;
    let mut spec = factory
        .make(&spp_benchmark::TaskRequest {
            split: factory.train_split(),
            mode: spp_benchmark::TaskMode::Train,
            obs_mode: spp_benchmark::ObsMode::State,
            options: &Default::default(),
            env: 0,
        })?
        .spec()
        .clone();
    if !args.groups.is_empty() {
        let groups = args.groups.iter().map(|g| parse_group(g)).collect::<Result<Vec<_>>>()?;
        match args.measure.as_str() {
            "std" => spec.measures.std = groups,
            "l2" => spec.measures.l2 = groups,
            "dtw" => spec.measures.dtw = groups,
            "dtw-window" => spec.measures.dtw_window = groups,
            _ => bail!("--group is not available for `ent` (its grid comes from the task)"),
        }
    }
    let m = build_measure(&args.measure, &spec)?.expect("checked above");
    let mode = if args.consecutive { NTolMode::Consecutive } else { spec.measures.n_tol_mode };
    let mut regime = Ours::new(m, default_n_tol(&args.measure), mode);
    let needed: Vec<String> = match args.measure.as_str() {
        "std" => keys_of(&spec.measures.std),
        "ent" => spec.measures.ent.iter().flat_map(|g| g.keys.clone()).collect(),
        "l2" => keys_of(&spec.measures.l2),
        "dtw" => keys_of(&spec.measures.dtw),
        _ => keys_of(&spec.measures.dtw_window),
    };
    if args.file.is_dir() {
        anyhow::bail!("{} is a folder; give a trajectory file (JSONL)", args.file.display());
    }
    let file = std::fs::File::open(&args.file)
        .with_context(|| format!("cannot open {}", args.file.display()))?;
    println!("step\tvalues\tdecision");
    let name = args.file.display().to_string();
    let reader = std::io::BufReader::new(file);
    let checks = replay(reader, &name, &needed, &mut regime, args.phase_len, |check| {
        let values: Vec<String> =
            check.values.iter().map(|v| format!("{}={:.5}", v.name, v.value)).collect();
        let d = if check.reset { "reset" } else { "continue" };
        println!("{}\t{}\t{d}", check.line, values.join(" "));
    })?;
    println!("{checks} checks");
    Ok(())
}

fn keys_of(groups: &[KeyThreshold]) -> Vec<String> {
    groups.iter().flat_map(|g| g.keys.clone()).collect()
}
