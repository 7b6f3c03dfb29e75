//! The RM-ObjectNav factory: split files, the houses (generated once per process and shared
//! by every env), the evaluation-task index and the oracle.

use std::collections::HashMap;
use std::sync::{Arc, Mutex};

use spp_benchmark::{
    check_option_names, eval_task_seed, Agent, ObsMode, SplitDef, SplitError, Task, TaskError,
    TaskFactory, TaskId, TaskMode, TaskRequest, TaskSpec,
};

use super::config::ObjectNavConfig;
use super::house::House;
use super::oracle::ObjectNavOracle;
use super::spec::objectnav_id;
use super::world::{EvalIndex, Locobot, ObjectNavTask};
use crate::sim::render::render_pool;

const SPLIT_FILES: [(&str, &str); 2] = [
    ("splits/objectnav/train.toml", include_str!("../../../splits/objectnav/train.toml")),
    ("splits/objectnav/val.toml", include_str!("../../../splits/objectnav/val.toml")),
];

/// Houses by seed, generated on first use.
#[derive(Default)]
struct HouseCache {
    houses: Mutex<HashMap<u64, Arc<House>>>,
}

impl HouseCache {
    fn get(&self, seed: u64) -> Result<Arc<House>, TaskError> {
        if let Some(h) = self.houses.lock().unwrap_or_else(|p| p.into_inner()).get(&seed) {
            return Ok(h.clone());
        }
        let house = Arc::new(House::generate(seed).map_err(|e| TaskError::Config(e.to_string()))?);
        let mut map = self.houses.lock().unwrap_or_else(|p| p.into_inner());
        Ok(map.entry(seed).or_insert(house).clone())
    }
}

/// Builds RM-ObjectNav envs for its splits.
pub struct ObjectNavFactory {
    splits: Vec<SplitDef>,
    robot: Arc<Locobot>,
    cache: HouseCache,
    eval_indices: Mutex<HashMap<String, Arc<EvalIndex>>>,
}

impl ObjectNavFactory {
    /// Loads the split files (embedded in the binary) and the LoCoBot.
    pub fn new() -> Result<Self, SplitError> {
        Self::with_splits(&SPLIT_FILES)
    }

    /// A factory for split files given as (file name, text); used by tests of bad splits.
    pub fn with_splits(files: &[(&str, &str)]) -> Result<Self, SplitError> {
        let splits = SplitDef::parse_all(files, ObjectNavConfig::validate)?;
        let robot = Locobot::load().map_err(|e| SplitError {
            file: "assets/robots/locobot.urdf".into(),
            message: e.to_string(),
        })?;
        Ok(Self {
            splits,
            robot: Arc::new(robot),
            cache: HouseCache::default(),
            eval_indices: Mutex::default(),
        })
    }

    /// The house of `seed` (generated once per process).
    pub fn house(&self, seed: u64) -> Result<Arc<House>, TaskError> {
        self.cache.get(seed)
    }

    /// Seed -> task index of a split's evaluation tasks.
    fn eval_index(&self, split: &SplitDef) -> Arc<EvalIndex> {
        let mut map = self.eval_indices.lock().unwrap_or_else(|p| p.into_inner());
        map.entry(split.name.clone())
            .or_insert_with(|| {
                let id = objectnav_id();
                Arc::new(
                    (0..u64::from(split.episodes))
                        .map(|i| (eval_task_seed(&id, &split.name, i), i))
                        .collect(),
                )
            })
            .clone()
    }
}

impl TaskFactory for ObjectNavFactory {
    fn id(&self) -> TaskId {
        objectnav_id()
    }

    fn description(&self) -> String {
        "RM-ObjectNav: find one of 12 object categories in procedurally generated houses with a \
         LoCoBot (6 actions, 224x224 egocentric view); soft End in training, hard End in evaluation"
            .into()
    }

    fn splits(&self) -> &[SplitDef] {
        &self.splits
    }

    fn oracle(&self, _spec: &TaskSpec) -> Option<Box<dyn Agent>> {
        Some(Box::new(ObjectNavOracle))
    }

    fn make(&self, request: &TaskRequest<'_>) -> Result<Box<dyn Task>, TaskError> {
        Ok(Box::new(self.make_task(request)?))
    }
}

impl ObjectNavFactory {
    /// Builds one instance as its concrete type (examples and profiling read its pose,
    /// house and frame-cache counters).
    pub fn make_task(&self, request: &TaskRequest<'_>) -> Result<ObjectNavTask, TaskError> {
        check_option_names(request.options, &[])?;
        let config = request
            .split
            .config::<ObjectNavConfig>()
            .map_err(|e| TaskError::Config(e.to_string()))?;
        config.validate()?;
        let seeds = &config.house_seeds;
        let (houses, index) = match request.mode {
            TaskMode::Train => (vec![self.house(seeds[request.env % seeds.len()])?], None),
            TaskMode::Eval => (
                seeds.iter().map(|&s| self.house(s)).collect::<Result<Vec<_>, _>>()?,
                Some(self.eval_index(request.split)),
            ),
        };
        let renderer = match request.obs_mode {
            ObsMode::Rgb => Some(render_pool().map_err(|e| TaskError::Other(e.to_string()))?),
            ObsMode::State => None,
        };
        ObjectNavTask::new(
            config,
            request.mode,
            request.obs_mode,
            houses,
            index,
            self.robot.clone(),
            renderer,
        )
    }
}
