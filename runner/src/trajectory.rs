//! Replaying a recorded trajectory (JSONL, one object per step) through an `ours-M` regime:
//! what `spp-bench measure` prints, and what the fuzzing harness feeds with arbitrary bytes.
//!
//! Each line holds named measure-state vectors (`{"hand": [x, y, z], ...}`) and optionally
//! `"phase_end": true` and `"success": true` on a phase's last step. The first line fixes the
//! keys and their lengths: every later line gives the same keys with the same lengths, and the
//! keys the measure reads must be among them.

use std::collections::BTreeMap;
use std::io::BufRead;

use spp_baselines::regimes::Ours;
use spp_benchmark::{
    GoalKind, MeasureState, MeasureValue, PhaseDecision, PhaseSummary, ResetRegime, StepView,
};

use crate::RunnerError;

/// Most keys one trajectory line may hold.
pub const MAX_KEYS: usize = 64;
/// Most values one key may hold (task keys hold 1-7; DTW costs grow with the square).
pub const MAX_KEY_LEN: usize = 64;

/// One check of the measure: the step (1-based line) it came at, the values and the decision.
#[derive(Clone, Debug, PartialEq)]
pub struct Check {
    /// 1-based line of the phase's last step.
    pub line: usize,
    /// The measure's values at the check.
    pub values: Vec<MeasureValue>,
    /// Whether the regime resets.
    pub reset: bool,
}

/// The keys and lengths every line must give.
#[derive(Default)]
struct Layout {
    keys: BTreeMap<String, (&'static str, usize)>,
}

fn bad(at: &str, message: impl std::fmt::Display) -> RunnerError {
    RunnerError::Invalid(format!("{at}: {message}"))
}

/// Feeds every line of `reader` (named `name` in errors) to `regime` and calls `on_check` at
/// each phase end (a `phase_end` or `success` marker, else every `phase_len` steps); `needed`
/// are the keys the measure reads. Returns the number of checks.
pub fn replay(
    reader: impl BufRead,
    name: &str,
    needed: &[String],
    regime: &mut Ours,
    phase_len: u64,
    mut on_check: impl FnMut(Check),
) -> Result<u64, RunnerError> {
    if phase_len == 0 {
        return Err(RunnerError::Invalid("phase length 0; accepted: at least 1".into()));
    }
    let mut layout = Layout::default();
    let mut state = MeasureState::default();
    let (mut in_phase, mut since_reset, mut checks) = (0u64, 0u64, 0u64);
    for (n, line) in reader.lines().enumerate() {
        let at = format!("{name}:{}", n + 1);
        let line = line.map_err(|e| bad(&at, format!("cannot read it: {e}")))?;
        if line.trim().is_empty() {
            continue;
        }
        let obj: serde_json::Map<String, serde_json::Value> =
            serde_json::from_str(&line).map_err(|e| bad(&at, format!("not a JSON object: {e}")))?;
        let (phase_end, success) = read_step(&obj, &at, &mut layout, &mut state)?;
        if layout.keys.is_empty() {
            return Err(bad(&at, "no measure-state vectors (`{\"hand\": [x, y, z]}`)"));
        }
        if let Some(missing) = needed.iter().find(|k| !layout.keys.contains_key(*k)) {
            let given: Vec<&str> = layout.keys.keys().map(String::as_str).collect();
            return Err(bad(
                &at,
                format!(
                    "the measure reads key `{missing}`, which the trajectory does not give; it \
                     gives: {}",
                    given.join(", ")
                ),
            ));
        }
        in_phase += 1;
        since_reset += 1;
        regime.on_step(&StepView {
            measure: &state,
            ground_truth_irreversible: false,
            success,
            steps_since_reset: since_reset,
        });
        if phase_end || success || in_phase >= phase_len {
            let decision = regime.on_phase_end(&PhaseSummary {
                goal_kind: GoalKind::Random,
                success,
                length: u32::try_from(in_phase).unwrap_or(u32::MAX),
                steps_since_reset: since_reset,
                ground_truth_irreversible: false,
                agent_requested_reset: false,
            });
            let reset = decision == PhaseDecision::Reset;
            on_check(Check { line: n + 1, values: regime.last_values(), reset });
            checks += 1;
            in_phase = 0;
            if reset {
                regime.on_reset();
                since_reset = 0;
            }
        }
    }
    Ok(checks)
}

/// Reads one step's markers and vectors into `state`, holding it to the first line's layout.
fn read_step(
    obj: &serde_json::Map<String, serde_json::Value>,
    at: &str,
    layout: &mut Layout,
    state: &mut MeasureState,
) -> Result<(bool, bool), RunnerError> {
    let first = layout.keys.is_empty();
    let (mut phase_end, mut success) = (false, false);
    let mut seen = 0;
    for (k, v) in obj {
        match (k.as_str(), v) {
            ("phase_end", serde_json::Value::Bool(b)) => phase_end = *b,
            ("success", serde_json::Value::Bool(b)) => success = *b,
            (key, serde_json::Value::Array(xs)) => {
                let vals: Option<Vec<f32>> = xs
                    .iter()
                    .map(|x| x.as_f64().map(|f| f as f32).filter(|f| f.is_finite()))
                    .collect();
                let vals = vals.ok_or_else(|| {
                    bad(at, format!("`{key}` must be a list of finite (f32) numbers"))
                })?;
                if vals.is_empty() || vals.len() > MAX_KEY_LEN {
                    return Err(bad(
                        at,
                        format!("`{key}` has {} values; accepted: 1..={MAX_KEY_LEN}", vals.len()),
                    ));
                }
                let slot = match layout.keys.get(key) {
                    Some(&(name, len)) if len == vals.len() => name,
                    Some(&(_, len)) => {
                        return Err(bad(
                            at,
                            format!(
                                "`{key}` has {} values, the first line gave it {len}: every \
                                 line gives each key the same number of values",
                                vals.len()
                            ),
                        ))
                    }
                    None if first && layout.keys.len() < MAX_KEYS => {
                        // Keys live as long as the process; at most MAX_KEYS are leaked.
                        let name: &'static str = Box::leak(key.to_string().into_boxed_str());
                        layout.keys.insert(key.to_string(), (name, vals.len()));
                        name
                    }
                    None if first => {
                        return Err(bad(at, format!("more than {MAX_KEYS} keys")));
                    }
                    None => {
                        return Err(bad(
                            at,
                            format!(
                            "key `{key}` is not on the first line; every line gives the same keys"
                        ),
                        ))
                    }
                };
                state.set(slot, &vals);
                seen += 1;
            }
            (key, _) => {
                return Err(bad(
                    at,
                    format!(
                        "field `{key}` must be a list of numbers (or phase_end / success booleans)"
                    ),
                ))
            }
        }
    }
    if !first && seen != layout.keys.len() {
        let missing: Vec<&str> =
            layout.keys.keys().filter(|k| !obj.contains_key(*k)).map(String::as_str).collect();
        return Err(bad(
            at,
            format!("missing key(s) {} given on the first line", missing.join(", ")),
        ));
    }
    Ok((phase_end, success))
}

#[cfg(test)]
mod tests {
    use spp_baselines::measures::{NearIrreversibility, StdDev};
    use spp_baselines::regimes::NTolMode;
    use spp_benchmark::KeyThreshold;

    use super::*;

    fn regime() -> Ours {
        let keys = vec![KeyThreshold { keys: vec!["hand".into()], threshold: 0.1 }];
        let m: Box<dyn NearIrreversibility> = Box::new(StdDev::new(&keys).unwrap());
        Ours::new(m, 2, NTolMode::SinceSuccess)
    }

    fn run(text: &str) -> Result<(u64, Vec<Check>), RunnerError> {
        let mut checks = Vec::new();
        let n = replay(text.as_bytes(), "t.jsonl", &["hand".into()], &mut regime(), 2, |c| {
            checks.push(c)
        })?;
        Ok((n, checks))
    }

    #[test]
    fn a_still_hand_resets_after_two_low_phases() {
        let line = "{\"hand\": [0.5, 0.5, 0.5]}\n";
        let (n, checks) = run(&line.repeat(4)).unwrap();
        assert_eq!(n, 2);
        assert_eq!(checks.iter().map(|c| c.reset).collect::<Vec<_>>(), [false, true]);
        assert_eq!(checks[1].line, 4);
    }

    #[test]
    fn ragged_missing_extra_and_non_finite_lines_are_errors_naming_the_line() {
        let cases = [
            ("{\"hand\": [1, 2, 3]}\n{\"hand\": [1, 2]}\n", "t.jsonl:2: `hand` has 2 values, the first line gave it 3"),
            ("{\"hand\": [1, 2, 3]}\n{\"obj\": [1, 2, 3]}\n", "t.jsonl:2: key `obj` is not on the first line"),
            ("{\"hand\": [1], \"obj\": [2]}\n{\"hand\": [1]}\n", "t.jsonl:2: missing key(s) obj"),
            ("{\"obj\": [1, 2, 3]}\n", "t.jsonl:1: the measure reads key `hand`, which the trajectory does not give; it gives: obj"),
            ("{\"hand\": [1e39]}\n", "t.jsonl:1: `hand` must be a list of finite (f32) numbers"),
            ("{\"hand\": []}\n", "t.jsonl:1: `hand` has 0 values"),
            ("[1, 2]\n", "t.jsonl:1: not a JSON object"),
            ("{\"hand\": \"x\"}\n", "t.jsonl:1: field `hand` must be a list of numbers"),
        ];
        for (text, want) in cases {
            let e = run(text).unwrap_err().to_string();
            assert!(e.starts_with(want), "{text:?}: {e}");
        }
    }
}
