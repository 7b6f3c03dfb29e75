//! `spp-bench measure FILE --measure M`: a measure on a recorded trajectory, with the exact
//! decisions `ours-M` would take, to study measures offline.
//!
//! FILE is JSONL, one object per step: named measure-state vectors (`{"hand": [x, y, z], ...}`)
//! and optionally `"phase_end": true` and `"success": true` on a phase's last step; without
//! markers, phases are cut every `--phase-len` steps.

use std::io::BufRead;
use std::path::PathBuf;

use anyhow::{bail, Context, Result};
use clap::Args;
use spp_baselines::regimes::{build_measure, default_n_tol, NTolMode, Ours, MEASURES};
use spp_benchmark::{
    GoalKind, KeyThreshold, MeasureState, PhaseDecision, PhaseSummary, ResetRegime, StepView,
    UnknownName,
};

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
    let file = std::fs::File::open(&args.file)
        .with_context(|| format!("cannot open {}", args.file.display()))?;
    let mut state = MeasureState::default();
    let (mut in_phase, mut since_reset, mut checks) = (0u64, 0u64, 0u64);
    println!("step\tvalues\tdecision");
    for (n, line) in std::io::BufReader::new(file).lines().enumerate() {
        let line = line?;
        if line.trim().is_empty() {
            continue;
        }
        let at = || format!("{}:{}", args.file.display(), n + 1);
        let obj: serde_json::Map<String, serde_json::Value> =
            serde_json::from_str(&line).with_context(|| format!("{}: not a JSON object", at()))?;
        let (mut phase_end, mut success) = (false, false);
        for (k, v) in &obj {
            match (k.as_str(), v) {
                ("phase_end", serde_json::Value::Bool(b)) => phase_end = *b,
                ("success", serde_json::Value::Bool(b)) => success = *b,
                (key, serde_json::Value::Array(xs)) => {
                    let vals: Option<Vec<f32>> =
                        xs.iter().map(|x| x.as_f64().map(|f| f as f32)).collect();
                    let vals = vals
                        .with_context(|| format!("{}: `{key}` must be a list of numbers", at()))?;
                    // Keys live as long as the command; leaking the few distinct names is fine.
                    let name: &'static str = Box::leak(key.to_string().into_boxed_str());
                    state.set(name, &vals);
                }
                (key, _) => bail!(
                    "{}: field `{key}` must be a list of numbers (or phase_end / success booleans)",
                    at()
                ),
            }
        }
        in_phase += 1;
        since_reset += 1;
        regime.on_step(&StepView {
            measure: &state,
            ground_truth_irreversible: false,
            success,
            steps_since_reset: since_reset,
        });
        if phase_end || success || in_phase >= args.phase_len {
            let decision = regime.on_phase_end(&PhaseSummary {
                goal_kind: GoalKind::Random,
                success,
                length: in_phase as u32,
                steps_since_reset: since_reset,
                ground_truth_irreversible: false,
                agent_requested_reset: false,
            });
            let values: Vec<String> =
                regime.last_values().iter().map(|v| format!("{}={:.5}", v.name, v.value)).collect();
            let d = if decision == PhaseDecision::Reset { "reset" } else { "continue" };
            println!("{}\t{}\t{d}", n + 1, values.join(" "));
            checks += 1;
            in_phase = 0;
            if decision == PhaseDecision::Reset {
                regime.on_reset();
                since_reset = 0;
            }
        }
    }
    println!("{checks} checks");
    Ok(())
}
