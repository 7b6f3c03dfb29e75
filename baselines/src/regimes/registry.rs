//! The regime registry: every regime family's name, what it does and its parameters, and
//! the one function that builds a regime from its name (the CLI, the sweeps and the Python
//! envs all build regimes through it).

use super::params;
use super::{AgentDecides, Episodic, FbRlGt, NTolMode, OracleReset, Ours, Periodic, Probe};
use spp_benchmark::{RegimeError, ResetRegime, TaskSpec, UnknownName};

use crate::measures::{
    DistanceMeasure, DistanceParams, Entropy, NearIrreversibility, PointDistance, StdDev,
};

use super::steps::{format_steps, parse_steps};

/// A registered regime family, for `spp-bench list`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RegimeInfo {
    /// Name or name pattern.
    pub name: &'static str,
    /// What it does.
    pub description: &'static str,
    /// Its parameters, in words.
    pub params: &'static str,
}

/// Every regime family.
pub fn regime_catalog() -> Vec<RegimeInfo> {
    vec![
        RegimeInfo {
            name: "episodic",
            description: "reset after every phase; task goals only",
            params: "none",
        },
        RegimeInfo {
            name: "periodic-N",
            description: "random goals; reset at the first phase end after N env steps since the last reset",
            params: "N: steps (10k, 2.5k, 1m, 1500) or inf (reset-free: only the initial resets, the paper's N = infinity); `periodic` alone takes the task's default",
        },
        RegimeInfo {
            name: "fb-rl-gt",
            description: "forward/backward goals, periodic resets, GT reset the step the task's irreversibility test fires",
            params: "optional -N (fb-rl-gt-25k); default: the task's FB interval",
        },
        RegimeInfo {
            name: "ours-{std,ent,l2,dtw,dtw-window}",
            description: "random goals; a reset only when the near-irreversibility measure is low at n_tol failed-phase checks (std/ent: 2 phases; l2/dtw: 1 check of a 600-step history, cleared by every check)",
            params: "suffix -consecutive / -since-success sets how low phases are counted (default: the task's); `:n_tol=N,history=600,window=100,gap=100,threshold.<group>=x` override the defaults and the task's thresholds",
        },
        RegimeInfo {
            name: "probe-N",
            description: "periodic-N resets and random goals; every measure logged at every failed phase (for calibrate)",
            params: "N: steps",
        },
        RegimeInfo {
            name: "oracle-reset",
            description: "after every phase the task's backward oracle drives the env back (env steps, counted apart; not a reset); a failed return spends a reset. A reference, its own track",
            params: "none",
        },
        RegimeInfo {
            name: "agent",
            description: "random goals; resets only when the agent requests one",
            params: "none",
        },
    ]
}

/// Concrete names offered in did-you-mean suggestions.
fn suggestions(spec: &TaskSpec) -> Vec<String> {
    vec![
        "episodic".into(),
        format!("periodic-{}", format_steps(spec.defaults.periodic_reset_steps)),
        "periodic-1k".into(),
        "periodic-10k".into(),
        "periodic-inf".into(),
        format!("fb-rl-gt-{}", format_steps(spec.defaults.fb_reset_steps)),
        "fb-rl-gt".into(),
        "agent".into(),
        "oracle-reset".into(),
        "ours-std".into(),
        "ours-ent".into(),
        "ours-l2".into(),
        "ours-dtw".into(),
        "ours-dtw-window".into(),
    ]
}

/// Whether the regime called `name` replaces resets by scripted returns (its runs form a
/// track of their own: `<obs mode>/oracle-reset`).
pub fn returns_by_script(name: &str) -> bool {
    params::split_params(name).is_ok_and(|(n, _)| n == "oracle-reset")
}

/// Every measure's name.
pub const MEASURES: [&str; 5] = ["std", "ent", "l2", "dtw", "dtw-window"];

/// Low checks before `ours-{measure}` resets: 2 phases for the dispersion measures (std,
/// ent); 1 check for the distance measures, which the paper runs "without the consecutive
/// phases check" (each check already spans 600 steps).
pub fn default_n_tol(measure: &str) -> u32 {
    match measure {
        "std" | "ent" => 2,
        _ => 1,
    }
}

/// The measure called `name` with the task's thresholds.
pub fn build_measure(
    name: &str,
    spec: &TaskSpec,
) -> Result<Option<Box<dyn NearIrreversibility>>, RegimeError> {
    build_measure_with(name, &spec.measures, DistanceParams::default())
}

/// The measure called `name` with thresholds `m` and distance parameters `params`.
fn build_measure_with(
    name: &str,
    m: &spp_benchmark::MeasureThresholds,
    params: DistanceParams,
) -> Result<Option<Box<dyn NearIrreversibility>>, RegimeError> {
    let distance = |kind, groups| -> Result<Box<dyn NearIrreversibility>, RegimeError> {
        Ok(Box::new(DistanceMeasure::new(kind, groups, params)?))
    };
    Ok(Some(match name {
        "std" => Box::new(StdDev::new(&m.std)?),
        "ent" => Box::new(Entropy::new(&m.ent)?),
        "l2" => distance(PointDistance::L2, &m.l2)?,
        "dtw" => distance(PointDistance::DtwCoordinates, &m.dtw)?,
        "dtw-window" => distance(PointDistance::DtwWindow, &m.dtw_window)?,
        _ => return Ok(None),
    }))
}

/// Builds the regime called `name` for a task with `spec`.
pub fn build_regime(full_name: &str, spec: &TaskSpec) -> Result<Box<dyn ResetRegime>, RegimeError> {
    let (name, pairs) = params::split_params(full_name)?;
    if !pairs.is_empty() && !name.starts_with("ours-") {
        return Err(RegimeError::Config(format!(
            "regime `{name}` takes no `:key=value` parameters (only ours-* do)"
        )));
    }
    let steps = |rest: &str| {
        parse_steps(rest).ok_or_else(|| {
            RegimeError::Config(format!(
                "regime `{name}`: `{rest}` is not a step count; accepted: a positive integer with an \
                 optional k or m suffix (periodic-10k, periodic-1500)"
            ))
        })
    };
    Ok(match name {
        "episodic" => Box::new(Episodic),
        "agent" => Box::new(AgentDecides),
        "oracle-reset" => Box::new(OracleReset),
        "periodic" => Box::new(Periodic { interval: spec.defaults.periodic_reset_steps }),
        "fb-rl-gt" => Box::new(FbRlGt { interval: spec.defaults.fb_reset_steps }),
        _ => {
            if let Some(rest) = name.strip_prefix("periodic-") {
                Box::new(Periodic { interval: steps(rest)? })
            } else if let Some(rest) = name.strip_prefix("fb-rl-gt-") {
                Box::new(FbRlGt { interval: steps(rest)? })
            } else if let Some(rest) = name.strip_prefix("probe-") {
                let measures = MEASURES
                    .iter()
                    .filter_map(|m| build_measure(m, spec).transpose())
                    .collect::<Result<Vec<_>, _>>()?;
                Box::new(Probe::new(measures, steps(rest)?))
            } else if let Some(rest) = name.strip_prefix("ours-") {
                let (measure, mode) = if let Some(m) = rest.strip_suffix("-consecutive") {
                    (m, NTolMode::Consecutive)
                } else if let Some(m) = rest.strip_suffix("-since-success") {
                    (m, NTolMode::SinceSuccess)
                } else {
                    (rest, spec.measures.n_tol_mode)
                };
                let p = params::OursParams::parse(name, &pairs)?;
                let known = MEASURES.contains(&measure);
                let thresholds =
                    if known { p.apply(measure, &spec.measures)? } else { spec.measures.clone() };
                match build_measure_with(measure, &thresholds, p.distance)? {
                    Some(m) => {
                        let n_tol = p.n_tol.unwrap_or(default_n_tol(measure));
                        Box::new(Ours::new(m, n_tol, mode))
                    }
                    None => {
                        return Err(RegimeError::Config(
                            UnknownName::new("regime", name, &suggestions(spec)).to_string(),
                        ))
                    }
                }
            } else {
                return Err(RegimeError::Config(
                    UnknownName::new("regime", name, &suggestions(spec)).to_string(),
                ));
            }
        }
    })
}
