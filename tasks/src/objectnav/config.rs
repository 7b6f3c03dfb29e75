//! A split's configuration of RM-ObjectNav (the `[config]` table of `splits/objectnav/*.toml`):
//! the seeds of its houses and the success and task-drawing rules.

use serde::{Deserialize, Serialize};
use spp_benchmark::TaskError;

/// One split's configuration.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObjectNavConfig {
    /// The seed of each house, in order: training env i lives in house `i % len`, evaluation
    /// task i is in house `i % len`.
    pub house_seeds: Vec<u64>,
    /// Pixels of the 224x224 view an instance's ID must cover to count as visible at End.
    pub min_visible_pixels: u32,
    /// Evaluation starts at least this geodesic distance (m) from the goal's viewpoints.
    pub min_start_distance: f32,
}

impl ObjectNavConfig {
    /// Checks the seeds (at least one, no repeats) and the ranges of the rules.
    pub fn validate(&self) -> Result<(), TaskError> {
        if self.house_seeds.is_empty() {
            return Err(TaskError::Config(
                "`house_seeds` is empty; accepted: at least one seed".into(),
            ));
        }
        let mut sorted = self.house_seeds.clone();
        sorted.sort_unstable();
        if let Some(w) = sorted.windows(2).find(|w| w[0] == w[1]) {
            return Err(TaskError::Config(format!(
                "`house_seeds` repeats seed {}; accepted: distinct seeds",
                w[0]
            )));
        }
        if !(1..=10_000).contains(&self.min_visible_pixels) {
            return Err(TaskError::Config(format!(
                "`min_visible_pixels` = {} leaves the accepted range [1, 10000]",
                self.min_visible_pixels
            )));
        }
        if !(self.min_start_distance.is_finite() && (0.0..=5.0).contains(&self.min_start_distance))
        {
            return Err(TaskError::Config(format!(
                "`min_start_distance` = {} leaves the accepted range [0, 5]",
                self.min_start_distance
            )));
        }
        Ok(())
    }
}
