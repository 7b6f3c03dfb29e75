//! The SPP factory: split files, the `budget` option, observation modes and the oracle.

use std::sync::Arc;

use spp_benchmark::{
    check_option_names, Agent, ObsMode, SplitDef, SplitError, Task, TaskError, TaskFactory, TaskId,
    TaskOptionSpec, TaskRequest, TaskSpec,
};

use super::backward::SppBackwardOracle;
use super::config::{parse_budget, SppConfig};
use super::oracle::SppOracle;
use super::spec::{spp_id, WRIST_CAMERA};
use super::world::SppTask;
use crate::sim::assets::Catalogue;
use crate::sim::camera_px::{camera_px_option, parse_camera_px, CAMERA_PX};
use crate::sim::render::render_pool;

const SPLIT_FILES: [(&str, &str); 6] = [
    ("splits/spp/train.toml", include_str!("../../../splits/spp/train.toml")),
    ("splits/spp/pos-ood.toml", include_str!("../../../splits/spp/pos-ood.toml")),
    ("splits/spp/pos-ood-wide.toml", include_str!("../../../splits/spp/pos-ood-wide.toml")),
    ("splits/spp/vis-ood.toml", include_str!("../../../splits/spp/vis-ood.toml")),
    ("splits/spp/obj-ood.toml", include_str!("../../../splits/spp/obj-ood.toml")),
    ("splits/spp/all-ood.toml", include_str!("../../../splits/spp/all-ood.toml")),
];

/// A split file whose config does not fit the catalogue.
/// Builds SPP envs for the paper's five splits and `pos-ood-wide`.
pub struct SppFactory {
    splits: Vec<SplitDef>,
    catalogue: Arc<Catalogue>,
}

impl SppFactory {
    /// Loads the split files (embedded in the binary) and checks them against the catalogue.
    pub fn new() -> Result<Self, SplitError> {
        Self::with_splits(&SPLIT_FILES)
    }

    /// A factory for split files given as (file name, text); used by tests of bad splits.
    pub fn with_splits(files: &[(&str, &str)]) -> Result<Self, SplitError> {
        let catalogue = Arc::new(Catalogue::builtin());
        let splits = SplitDef::parse_all(files, |c: &SppConfig| c.validate(&catalogue))?;
        Ok(Self { splits, catalogue })
    }
}

impl TaskFactory for SppFactory {
    fn id(&self) -> TaskId {
        spp_id()
    }

    fn description(&self) -> String {
        "Stretch RE1 pick-and-place at a table (the paper's SPP): 10 discrete actions, \
         224x224 wrist camera (`camera_px` renders another size)"
            .into()
    }

    fn splits(&self) -> &[SplitDef] {
        &self.splits
    }

    fn options(&self) -> Vec<TaskOptionSpec> {
        vec![
            TaskOptionSpec {
                name: "budget".into(),
                description: "object budget: how many objects and containers training sees".into(),
                accepted: "1, 2, 4".into(),
                default: "1".into(),
            },
            camera_px_option(WRIST_CAMERA.1),
        ]
    }

    fn oracle(&self, _spec: &TaskSpec) -> Option<Box<dyn Agent>> {
        SppOracle::new().ok().map(|o| Box::new(o) as Box<dyn Agent>)
    }

    fn backward_oracle(&self, _spec: &TaskSpec) -> Option<Box<dyn Agent>> {
        SppBackwardOracle::new().ok().map(|o| Box::new(o) as Box<dyn Agent>)
    }

    fn make(&self, request: &TaskRequest<'_>) -> Result<Box<dyn Task>, TaskError> {
        check_option_names(request.options, &self.options())?;
        let budget = parse_budget(request.options.get("budget"))?;
        let camera_px = parse_camera_px(request.options.get(CAMERA_PX), WRIST_CAMERA.1)?;
        let config =
            request.split.config::<SppConfig>().map_err(|e| TaskError::Config(e.to_string()))?;
        let renderer = match request.obs_mode {
            ObsMode::Rgb => Some(render_pool().map_err(|e| TaskError::Other(e.to_string()))?),
            ObsMode::State => None,
        };
        let mut task =
            SppTask::new(config, budget, self.catalogue.clone(), request.obs_mode, renderer)?;
        task.set_camera_px(camera_px);
        Ok(Box::new(task))
    }
}
