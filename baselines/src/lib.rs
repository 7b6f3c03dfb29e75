//! # spp-baselines
//!
//! The reference reset regimes of spp-bench (episodic, periodic-N, FB-RL+GT, ours with the
//! near-irreversibility measures, agent-decided) and its task-independent reference agents. Nothing here names a concrete task.

pub mod agents;
pub mod measures;
pub mod regimes;

pub use agents::{PpoAgent, PpoConfig, RandomAgent};
pub use regimes::{build_regime, regime_catalog, returns_by_script, RegimeInfo};
