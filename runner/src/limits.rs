//! The bounds of a run's counts, in one place for every entry point: the CLI's flags, the
//! runner's checks and the Python package's envs and evaluations all take them from here, so a
//! value accepted by one is accepted by all.

/// Most training envs K.
pub const MAX_ENVS: usize = 4096;
/// Most worker threads (results are bit-identical for any number).
pub const MAX_THREADS: usize = 512;
/// Most evaluation episodes per split a run may ask for (the official protocol uses 200).
pub const MAX_EPISODES: u32 = 100_000;
/// Most checkpoints a run may keep (`keep_checkpoints`; none given: every one is kept).
pub const MAX_KEEP_CHECKPOINTS: usize = 10_000;

pub use spp_benchmark::harness::check_eval_every;

/// `what = value; accepted: 1..=max` unless `value` lies in `1..=max`.
fn within(what: &str, value: u64, max: u64) -> Result<(), String> {
    if (1..=max).contains(&value) {
        Ok(())
    } else {
        Err(format!("{what} = {value}; accepted: 1..={max}"))
    }
}

/// A count as a typed request gives it (JSON from Python, where it may be negative): its value
/// when in `1..=max`, else `what = value; accepted: 1..=max`, the value as given.
pub fn count_from(what: &str, value: i64, max: u64) -> Result<u64, String> {
    u64::try_from(value)
        .ok()
        .filter(|v| (1..=max).contains(v))
        .ok_or_else(|| format!("{what} = {value}; accepted: 1..={max}"))
}

/// Refuses a number of envs outside `1..=MAX_ENVS`, naming the field (`envs`, `num_envs`).
pub fn check_envs(what: &str, envs: usize) -> Result<(), String> {
    within(what, envs as u64, MAX_ENVS as u64)
}

/// Refuses a number of worker threads outside `1..=MAX_THREADS`.
pub fn check_threads(threads: usize) -> Result<(), String> {
    within("threads", threads as u64, MAX_THREADS as u64)
}

/// Refuses a number of evaluation episodes per split outside `1..=MAX_EPISODES`.
pub fn check_episodes(episodes: u32) -> Result<(), String> {
    within("episodes", u64::from(episodes), u64::from(MAX_EPISODES))
        .map_err(|e| format!("{e} per split"))
}

/// Refuses a number of checkpoints to keep outside `1..=MAX_KEEP_CHECKPOINTS`.
pub fn check_keep_checkpoints(keep: usize) -> Result<(), String> {
    within("keep_checkpoints", keep as u64, MAX_KEEP_CHECKPOINTS as u64)
        .map_err(|e| format!("{e}, or none to keep every one"))
}

/// Refuses a list of evaluation splits that names one twice.
pub fn check_splits_once(splits: &[String]) -> Result<(), String> {
    match first_repeat(splits.iter()) {
        Some(split) => Err(format!("split `{split}` is given twice; give each split once")),
        None => Ok(()),
    }
}

/// The first value that appears twice.
pub(crate) fn first_repeat<'a>(items: impl Iterator<Item = &'a String>) -> Option<&'a String> {
    let mut seen = std::collections::BTreeSet::new();
    items.into_iter().find(|item| !seen.insert(*item))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_bound_accepts_its_range_and_names_the_value_outside_it() {
        assert!(check_envs("envs", 1).is_ok() && check_envs("envs", MAX_ENVS).is_ok());
        assert_eq!(check_envs("num_envs", 0).unwrap_err(), "num_envs = 0; accepted: 1..=4096");
        assert_eq!(check_threads(513).unwrap_err(), "threads = 513; accepted: 1..=512");
        assert!(check_threads(512).is_ok());
        assert_eq!(count_from("threads", -2, 512).unwrap_err(), "threads = -2; accepted: 1..=512");
        assert_eq!(count_from("num_envs", 16, 4096), Ok(16));
        assert_eq!(
            check_episodes(100_001).unwrap_err(),
            "episodes = 100001; accepted: 1..=100000 per split"
        );
        assert_eq!(
            check_keep_checkpoints(0).unwrap_err(),
            "keep_checkpoints = 0; accepted: 1..=10000, or none to keep every one"
        );
        assert!(check_keep_checkpoints(3).is_ok());
        assert_eq!(
            check_eval_every(0).unwrap_err(),
            "eval_every = 0; accepted: at least 1 env step"
        );
        let splits = ["train".to_string(), "far".into(), "train".into()];
        assert_eq!(
            check_splits_once(&splits).unwrap_err(),
            "split `train` is given twice; give each split once"
        );
        assert!(check_splits_once(&splits[..2]).is_ok());
    }
}
