//! Parameters in regime names: `ours-l2:n_tol=3,history=800,threshold.hand=0.15`.

use std::collections::BTreeMap;

use spp_benchmark::{MeasureThresholds, RegimeError};

use crate::measures::DistanceParams;

/// Parameters of an `ours-*` regime, with their defaults.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct OursParams {
    /// Low checks before a reset (`None`: the measure's default, 2 for std/ent, 1 for the
    /// distance measures).
    pub n_tol: Option<u32>,
    /// History, window and gap of the distance measures.
    pub distance: DistanceParams,
    /// Thresholds overriding the task's, by group name (`hand`, `tcp+peg`).
    pub thresholds: BTreeMap<String, f64>,
}

/// `key=value` pairs of a regime name.
pub type ParamPairs = Vec<(String, String)>;

/// Splits `name:params` into the base name and `key=value` pairs.
pub fn split_params(name: &str) -> Result<(&str, ParamPairs), RegimeError> {
    let Some((base, rest)) = name.split_once(':') else { return Ok((name, Vec::new())) };
    let pairs = rest
        .split(',')
        .map(|kv| {
            kv.split_once('=')
                .map(|(k, v)| (k.trim().to_string(), v.trim().to_string()))
                .ok_or_else(|| {
                    RegimeError::Config(format!(
                        "regime `{name}`: parameter `{kv}` is not key=value"
                    ))
                })
        })
        .collect::<Result<_, _>>()?;
    Ok((base, pairs))
}

impl OursParams {
    /// Reads `pairs`; accepted keys: n_tol, history, window, gap, threshold.<group>.
    pub fn parse(name: &str, pairs: &[(String, String)]) -> Result<Self, RegimeError> {
        let mut p = Self::default();
        for (k, v) in pairs {
            let bad = || {
                RegimeError::Config(format!(
                    "regime `{name}`: `{k}={v}` is not valid; accepted: n_tol, history, window, gap \
                     (positive integers) and threshold.<group> (a number)"
                ))
            };
            let int = || v.parse::<usize>().ok().filter(|&x| x > 0).ok_or_else(bad);
            match k.as_str() {
                "n_tol" => p.n_tol = Some(u32::try_from(int()?).map_err(|_| bad())?),
                "history" => p.distance.history = int()?,
                "window" => p.distance.window = int()?,
                "gap" => p.distance.gap = v.parse().map_err(|_| bad())?,
                _ => match k.strip_prefix("threshold.") {
                    Some(group) if !group.is_empty() => {
                        let t: f64 =
                            v.parse().ok().filter(|t: &f64| t.is_finite()).ok_or_else(bad)?;
                        p.thresholds.insert(group.to_string(), t);
                    }
                    _ => return Err(bad()),
                },
            }
        }
        Ok(p)
    }

    /// The task's thresholds with this regime's overrides applied; an override naming no group
    /// of the measure is an error listing the groups.
    pub fn apply(
        &self,
        measure: &str,
        task: &MeasureThresholds,
    ) -> Result<MeasureThresholds, RegimeError> {
        let mut m = task.clone();
        let groups: Vec<(&mut f64, String)> = match measure {
            "std" => m.std.iter_mut().map(|g| (&mut g.threshold, g.keys.join("+"))).collect(),
            "ent" => m.ent.iter_mut().map(|g| (&mut g.threshold, g.keys.join("+"))).collect(),
            "l2" => m.l2.iter_mut().map(|g| (&mut g.threshold, g.keys.join("+"))).collect(),
            "dtw" => m.dtw.iter_mut().map(|g| (&mut g.threshold, g.keys.join("+"))).collect(),
            _ => m.dtw_window.iter_mut().map(|g| (&mut g.threshold, g.keys.join("+"))).collect(),
        };
        let names: Vec<String> = groups.iter().map(|(_, n)| n.clone()).collect();
        let mut groups = groups;
        for (group, value) in &self.thresholds {
            match groups.iter_mut().find(|(_, n)| n == group) {
                Some((t, _)) => **t = *value,
                None => {
                    return Err(RegimeError::Config(format!(
                        "measure `{measure}` has no key group `{group}`; its groups: {}",
                        names.join(", ")
                    )))
                }
            }
        }
        Ok(m)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parameters_parse_and_bad_ones_name_the_accepted_keys() {
        let (base, pairs) =
            split_params("ours-l2:n_tol=3,history=800,threshold.hand=0.15").unwrap();
        assert_eq!(base, "ours-l2");
        let p = OursParams::parse(base, &pairs).unwrap();
        assert_eq!((p.n_tol, p.distance.history, p.thresholds["hand"]), (Some(3), 800, 0.15));
        let (_, pairs) = split_params("ours-std:ntol=3").unwrap();
        let e = OursParams::parse("ours-std", &pairs).unwrap_err().to_string();
        assert!(e.contains("`ntol=3` is not valid; accepted: n_tol"), "{e}");
        assert!(split_params("ours-std:n_tol").is_err());
    }
}
