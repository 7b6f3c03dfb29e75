//! Leaderboard entries: validated summaries of result folders, and the board computed from them.
//!
//! The reset-efficiency score of a curve is the area under success-at-budget versus log10 of the
//! budget between `K` and `10^4 K` resets (K = the protocol's envs), divided by that width: 1
//! means full success from the very first resets, 0 never any success within `10^4 K`.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::report::success_at_budget;
use crate::LoadedRun;

/// Version of the entry format.
pub const ENTRY_SCHEMA_VERSION: u32 = 1;
/// The score's budget range spans this many decades above K.
pub const SCORE_DECADES: f64 = 4.0;

/// One split of an entry: the seeds' mean curve and final numbers.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SplitResult {
    /// Seeds.
    pub seeds: usize,
    /// (mean resets, mean success) per checkpoint.
    pub curve: Vec<(f64, f64)>,
    /// Mean success at the final checkpoint.
    pub final_success: f64,
    /// Mean resets at the final checkpoint.
    pub final_resets: f64,
    /// Reset-efficiency score (see the module docs).
    pub score: f64,
}

/// A leaderboard entry.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Entry {
    /// [`ENTRY_SCHEMA_VERSION`].
    pub schema_version: u32,
    /// Entry name.
    pub name: String,
    /// Task ID with version.
    pub task: String,
    /// Track (`state/lite`, `rgb/custom`, ...).
    pub track: String,
    /// Agent name.
    pub agent: String,
    /// Regime name.
    pub regime: String,
    /// The agent read privileged state.
    pub privileged: bool,
    /// Training envs K.
    pub num_envs: usize,
    /// spp-bench version and git commit of the runs.
    pub produced_by: String,
    /// The command lines that produced the runs.
    pub commands: Vec<String>,
    /// Results per split.
    pub splits: BTreeMap<String, SplitResult>,
    /// Semantics version of the runs (1 for entries made before the field existed); the board
    /// marks entries of older semantics.
    #[serde(default = "semantics_v1")]
    pub semantics_version: u32,
}

fn semantics_v1() -> u32 {
    1
}

impl Entry {
    /// Whether the entry can be shown: this schema, a plain name, text fields without table
    /// syntax, at least one seed per split, successes and scores in [0, 1], resets >= 0.
    pub fn check(&self) -> Result<(), String> {
        if self.schema_version != ENTRY_SCHEMA_VERSION {
            return Err(format!(
                "entry schema {}, this spp-bench reads {ENTRY_SCHEMA_VERSION}",
                self.schema_version
            ));
        }
        let plain = |s: &str| !s.is_empty() && !s.chars().any(|c| c == '|' || c.is_control());
        for (field, value) in [
            ("name", &self.name),
            ("task", &self.task),
            ("track", &self.track),
            ("agent", &self.agent),
            ("regime", &self.regime),
        ] {
            if !plain(value) {
                return Err(format!(
                    "{field} `{value}` is empty or holds `|` or control characters"
                ));
            }
        }
        let unit = |v: f64| (0.0..=1.0).contains(&v);
        let count = |v: f64| v.is_finite() && v >= 0.0;
        for (split, r) in &self.splits {
            let curve_ok = r.curve.iter().all(|&(resets, success)| count(resets) && unit(success));
            if !plain(split)
                || r.seeds == 0
                || !curve_ok
                || !unit(r.final_success)
                || !count(r.final_resets)
                || !unit(r.score)
            {
                return Err(format!(
                    "split `{split}`: needs at least one seed, successes and the score in [0, 1] \
                     and resets >= 0"
                ));
            }
        }
        Ok(())
    }
}

/// The reset-efficiency score of runs' eval records of one split.
pub fn score(runs: &[Vec<spp_benchmark::results::EvalRecord>], k: u64) -> f64 {
    let samples = 200;
    let lo = (k.max(1) as f64).log10();
    let total: f64 = (0..samples)
        .map(|i| {
            let b = 10f64.powf(lo + SCORE_DECADES * (i as f64 + 0.5) / samples as f64);
            let v: Vec<f64> =
                runs.iter().map(|r| success_at_budget(r, b as u64).unwrap_or(0.0)).collect();
            v.iter().sum::<f64>() / v.len().max(1) as f64
        })
        .sum();
    total / samples as f64
}

/// Checks that runs may form one entry and builds it; the error names the run and the field.
pub fn entry_of(
    name: &str,
    runs: &[LoadedRun],
    official_episodes: &dyn Fn(&str) -> Option<u32>,
) -> Result<Entry, String> {
    let first = runs.first().ok_or("no runs given")?;
    for r in runs {
        check_run(r, first, official_episodes)?;
    }
    let mut splits = BTreeMap::new();
    let by_split = crate::group_evals(runs);
    for (gk, per_run) in by_split {
        let n = per_run.iter().map(Vec::len).min().unwrap_or(0);
        let mean = |f: &dyn Fn(&spp_benchmark::results::EvalRecord) -> f64, c: usize| {
            per_run.iter().map(|r| f(&r[c])).sum::<f64>() / per_run.len() as f64
        };
        let curve: Vec<(f64, f64)> = (0..n)
            .map(|c| (mean(&|e| e.total_resets as f64, c), mean(&|e| e.success_rate, c)))
            .collect();
        let (final_resets, final_success) = curve.last().copied().unwrap_or((0.0, 0.0));
        let score = score(&per_run, first.run.settings.num_envs as u64);
        splits.insert(
            gk.split,
            SplitResult { seeds: per_run.len(), curve, final_success, final_resets, score },
        );
    }
    Ok(Entry {
        schema_version: ENTRY_SCHEMA_VERSION,
        name: name.to_string(),
        task: first.run.settings.task.to_string(),
        track: first.run.track.clone(),
        agent: first.run.agent.name.clone(),
        regime: first.run.regime.name.clone(),
        privileged: first.run.privileged_agent,
        num_envs: first.run.settings.num_envs,
        produced_by: format!(
            "spp-bench {} ({})",
            first.run.provenance.crate_version, first.run.provenance.git_commit
        ),
        commands: runs
            .iter()
            .flat_map(|r| r.run.command_lines.iter().map(|c| c.join(" ")))
            .collect(),
        splits,
        semantics_version: first.run.semantics_version,
    })
}

/// What makes runs one entry's seeds: task, track, agent and regime.
fn entry_key(r: &LoadedRun) -> (String, String, String, String) {
    (
        r.run.settings.task.to_string(),
        r.run.track.clone(),
        r.run.agent.name.clone(),
        r.run.regime.name.clone(),
    )
}

/// Refuses run `r` as a seed of the entry whose first run is `first`: another key or
/// protocol, other semantics, unfinished, an invalid or unofficial evaluation, counters that
/// disagree with its evaluations.
fn check_run(
    r: &LoadedRun,
    first: &LoadedRun,
    official_episodes: &dyn Fn(&str) -> Option<u32>,
) -> Result<(), String> {
    let id = &r.run.run_id;
    let (theirs, ours) = (entry_key(r), entry_key(first));
    if theirs != ours {
        return Err(format!(
            "run {id}: task, track, agent and regime must match the other runs ({theirs:?} vs \
             {ours:?})"
        ));
    }
    let (a, b) = (protocol(r), protocol(first));
    if a != b {
        return Err(format!(
            "run {id}: its protocol differs from run {}'s (task options, obs mode, K, train \
             steps, eval interval, eval episodes, greedy, agent settings): {a:?} vs {b:?}; \
             an entry's seeds must share every setting but the seed",
            first.run.run_id
        ));
    }
    if r.run.semantics_version != spp_benchmark::results::SEMANTICS_VERSION {
        return Err(format!(
            "run {id}: made under semantics version {} (this spp-bench has {}): re-run it; \
             results of other semantics are not comparable",
            r.run.semantics_version,
            spp_benchmark::results::SEMANTICS_VERSION
        ));
    }
    if r.run.status != spp_benchmark::results::RunStatus::Complete {
        return Err(format!("run {id}: status is not complete (resume or finish it first)"));
    }
    for e in &r.evals {
        check_eval(e).map_err(|why| {
            format!("run {id}: eval.jsonl split {} at {} steps: {why}", e.split, e.total_steps)
        })?;
        match official_episodes(&e.split) {
            Some(n) if n == e.episodes => {}
            Some(n) => {
                return Err(format!(
                "run {id}: eval.jsonl split {} used {} episodes; the official evaluation uses {n}",
                e.split, e.episodes
            ))
            }
            None => return Err(format!("run {id}: eval.jsonl names unknown split {}", e.split)),
        }
    }
    let resets: Vec<u64> = r.evals.iter().map(|e| e.total_resets).collect();
    if resets.windows(2).any(|w| w[1] < w[0])
        || resets.last().is_some_and(|&l| l > r.run.counters.resets)
    {
        return Err(format!(
            "run {id}: eval.jsonl total_resets are inconsistent with run.json counters.resets"
        ));
    }
    if r.run.settings.train_steps > 0
        && r.run.counters.resets_by_cause.initial != r.run.settings.num_envs as u64
    {
        return Err(format!("run {id}: counters.resets_by_cause.initial differs from the envs K"));
    }
    Ok(())
}

/// The settings every seed of an entry must share (all but the seed and the run id).
fn protocol(r: &LoadedRun) -> String {
    let s = &r.run.settings;
    format!(
        "options {:?}, {} obs, K {}, {} train steps, eval every {}, episodes {:?}, greedy {}, \
         agent settings {:?}, eval splits {:?}",
        s.options,
        s.obs_mode,
        s.num_envs,
        s.train_steps,
        s.eval_every,
        s.eval_episodes,
        s.greedy,
        s.agent_config,
        s.eval_splits
    )
}

/// An evaluation record agrees with itself: successes within episodes, the rate their ratio,
/// the per-episode string one character per episode with as many successes.
pub fn check_eval(e: &spp_benchmark::results::EvalRecord) -> Result<(), String> {
    if e.episodes == 0 || e.successes > e.episodes {
        return Err(format!("{} successes of {} episodes", e.successes, e.episodes));
    }
    let rate = f64::from(e.successes) / f64::from(e.episodes);
    if (e.success_rate - rate).abs() > 1e-9 {
        return Err(format!(
            "success_rate {} is not successes / episodes = {}/{}",
            e.success_rate, e.successes, e.episodes
        ));
    }
    let (lo, hi) = e.success_ci95;
    if !(0.0..=1.0).contains(&lo) || !(lo..=1.0).contains(&hi) {
        return Err(format!("success_ci95 ({lo}, {hi}) is not an interval within [0, 1]"));
    }
    if !e.episode_success.is_empty() {
        let ones = e.episode_success.bytes().filter(|&c| c == b'1').count();
        let valid = e.episode_success.bytes().all(|c| c == b'0' || c == b'1');
        if !valid || e.episode_success.len() != e.episodes as usize || ones != e.successes as usize
        {
            return Err(format!(
                "episode_success has {} characters with {ones} successes; the record says {} of {}",
                e.episode_success.len(),
                e.successes,
                e.episodes
            ));
        }
    }
    Ok(())
}

/// The regime as the board shows it: marked when the entry was made under older semantics.
pub fn regime_label(e: &Entry) -> String {
    if e.semantics_version == spp_benchmark::results::SEMANTICS_VERSION {
        e.regime.clone()
    } else {
        format!("{} [semantics v{}]", e.regime, e.semantics_version)
    }
}

/// The agent as the board shows it: marked when it reads privileged state.
pub fn agent_label(e: &Entry) -> String {
    if e.privileged {
        format!("{} (privileged)", e.agent)
    } else {
        e.agent.clone()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn eval(resets: u64, success: f64) -> spp_benchmark::results::EvalRecord {
        crate::test_eval(resets * 10, resets, success)
    }

    #[test]
    fn the_score_is_the_normalised_area_under_success_versus_log_resets() {
        assert!((score(&[vec![eval(4, 1.0)]], 4) - 1.0).abs() < 1e-9);
        // Success 1 only from 400 resets: two of the four decades above K = 4.
        assert!((score(&[vec![eval(400, 1.0)]], 4) - 0.5).abs() < 0.01);
        assert_eq!(score(&[vec![eval(400_000, 1.0)]], 4), 0.0);
    }

    #[test]
    fn committed_entries_pass_the_check_and_broken_ones_name_the_problem() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("entries");
        let mut any = None;
        for f in std::fs::read_dir(dir).unwrap() {
            let path = f.unwrap().path();
            if path.extension().is_none_or(|x| x != "json") {
                continue;
            }
            let text = std::fs::read_to_string(path).unwrap();
            let e: Entry = serde_json::from_str(&text).unwrap();
            e.check().unwrap();
            any = Some(e);
        }
        let good = any.expect("committed entries");
        let mut e = good.clone();
        e.name = "a | b".into();
        assert!(e.check().unwrap_err().contains("name `a | b`"));
        let mut e = good.clone();
        e.splits.values_mut().next().unwrap().final_success = 1.5;
        assert!(e.check().unwrap_err().contains("in [0, 1]"));
        let mut e = good;
        e.schema_version += 1;
        assert!(e.check().unwrap_err().contains("entry schema"));
    }
}
