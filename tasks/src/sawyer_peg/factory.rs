//! The Sawyer-Peg factory: split files, observation modes and the oracle.

use std::sync::Arc;

use spp_benchmark::{
    check_option_names, Agent, ObsMode, SplitDef, SplitError, Task, TaskError, TaskFactory, TaskId,
    TaskOptionSpec, TaskRequest, TaskSpec,
};

use super::adversary::SawyerPegAdversary;
use super::arm::Arm;
use super::backward::SawyerPegBackwardOracle;
use super::config::SawyerPegConfig;
use super::oracle::SawyerPegOracle;
use super::spec::{sawyer_peg_id, CAMERA_SIDE};
use super::world::SawyerPegTask;
use crate::sim::camera_px::{camera_px_option, parse_camera_px, CAMERA_PX};
use crate::sim::render::render_pool;

const SPLIT_FILES: [(&str, &str); 3] = [
    ("splits/sawyer-peg/in-domain.toml", include_str!("../../../splits/sawyer-peg/in-domain.toml")),
    ("splits/sawyer-peg/novel-box.toml", include_str!("../../../splits/sawyer-peg/novel-box.toml")),
    (
        "splits/sawyer-peg/novel-hole.toml",
        include_str!("../../../splits/sawyer-peg/novel-hole.toml"),
    ),
];

/// Builds Sawyer-Peg envs for its three splits.
pub struct SawyerPegFactory {
    splits: Vec<SplitDef>,
    arm: Arc<Arm>,
}

impl SawyerPegFactory {
    /// Loads the split files (embedded in the binary) and the Sawyer.
    pub fn new() -> Result<Self, SplitError> {
        Self::with_splits(&SPLIT_FILES)
    }

    /// A factory for split files given as (file name, text); used by tests of bad splits.
    pub fn with_splits(files: &[(&str, &str)]) -> Result<Self, SplitError> {
        let splits = SplitDef::parse_all(files, SawyerPegConfig::validate)?;
        let arm = Arm::sawyer().map_err(|e| SplitError {
            file: "assets/robots/sawyer.urdf".into(),
            message: e.to_string(),
        })?;
        Ok(Self { splits, arm: Arc::new(arm) })
    }
}

impl TaskFactory for SawyerPegFactory {
    fn id(&self) -> TaskId {
        sawyer_peg_id()
    }

    fn description(&self) -> String {
        "Sawyer peg insertion into a box's hole (the paper's Sawyer-Peg, after Meta-World): \
         4 x 7 discretised end-effector actions, two 84x84 views"
            .into()
    }

    fn splits(&self) -> &[SplitDef] {
        &self.splits
    }

    fn options(&self) -> Vec<TaskOptionSpec> {
        vec![camera_px_option(CAMERA_SIDE)]
    }

    fn oracle(&self, _spec: &TaskSpec) -> Option<Box<dyn Agent>> {
        Some(Box::new(SawyerPegOracle::new()))
    }

    fn backward_oracle(&self, _spec: &TaskSpec) -> Option<Box<dyn Agent>> {
        Some(Box::new(SawyerPegBackwardOracle::new()))
    }

    fn adversary(&self, _spec: &TaskSpec) -> Option<Box<dyn Agent>> {
        Some(Box::new(SawyerPegAdversary::new()))
    }

    fn make(&self, request: &TaskRequest<'_>) -> Result<Box<dyn Task>, TaskError> {
        check_option_names(request.options, &self.options())?;
        let camera_px = parse_camera_px(request.options.get(CAMERA_PX), CAMERA_SIDE)?;
        let config = request
            .split
            .config::<SawyerPegConfig>()
            .map_err(|e| TaskError::Config(e.to_string()))?;
        let renderer = match request.obs_mode {
            ObsMode::Rgb => Some(render_pool().map_err(|e| TaskError::Other(e.to_string()))?),
            ObsMode::State => None,
        };
        let mut task = SawyerPegTask::new(config, self.arm.clone(), request.obs_mode, renderer)?;
        task.set_camera_px(camera_px);
        Ok(Box::new(task))
    }
}
