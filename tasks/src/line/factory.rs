//! The line world's factory and its split files.

use spp_benchmark::{
    check_option_names, parse_option, Agent, SplitDef, SplitError, Task, TaskError, TaskFactory,
    TaskId, TaskOptionSpec, TaskRequest, TaskSpec,
};

use super::oracle::{LineBackwardOracle, LineOracle};
use super::world::{LineConfig, LineWorld};

const SPLIT_FILES: [(&str, &str); 2] = [
    ("splits/line/train.toml", include_str!("../../../splits/line/train.toml")),
    ("splits/line/far.toml", include_str!("../../../splits/line/far.toml")),
];

/// Builds line worlds for the `train` and `far` splits.
pub struct LineWorldFactory {
    splits: Vec<SplitDef>,
}

impl LineWorldFactory {
    /// Loads the split files (embedded in the binary).
    pub fn new() -> Result<Self, SplitError> {
        let splits = SplitDef::parse_all(&SPLIT_FILES, |_: &LineConfig| Ok::<(), SplitError>(()))?;
        Ok(Self { splits })
    }
}

impl TaskFactory for LineWorldFactory {
    fn id(&self) -> TaskId {
        LineWorld::id()
    }

    fn description(&self) -> String {
        "1-D toy world with an irreversible pit, for harness tests and tutorials".into()
    }

    fn splits(&self) -> &[SplitDef] {
        &self.splits
    }

    fn is_tutorial(&self) -> bool {
        true
    }

    fn options(&self) -> Vec<TaskOptionSpec> {
        vec![TaskOptionSpec {
            name: "slip".into(),
            description: "probability that a move goes the other way".into(),
            accepted: "a number in [0, 1]".into(),
            default: "0.1".into(),
        }]
    }

    fn oracle(&self, _spec: &TaskSpec) -> Option<Box<dyn Agent>> {
        Some(Box::new(LineOracle))
    }

    fn backward_oracle(&self, _spec: &TaskSpec) -> Option<Box<dyn Agent>> {
        Some(Box::new(LineBackwardOracle))
    }

    fn make(&self, request: &TaskRequest<'_>) -> Result<Box<dyn Task>, TaskError> {
        check_option_names(request.options, &self.options())?;
        let slip: f32 = parse_option(request.options, "slip", 0.1, "a number in [0, 1]")?;
        if !(0.0..=1.0).contains(&slip) {
            return Err(TaskError::Config(format!("option `slip` = {slip} is outside [0, 1]")));
        }
        let config =
            request.split.config::<LineConfig>().map_err(|e| TaskError::Config(e.to_string()))?;
        Ok(Box::new(LineWorld::new(config, request.obs_mode, slip)?))
    }
}
