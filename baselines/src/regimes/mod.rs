//! Reset regimes (the baselines) and the registry that builds them from their names.

mod agent_decides;
mod episodic;
mod fb_rl_gt;
pub mod goals;
mod oracle_reset;
mod ours;
pub mod params;
mod periodic;
mod probe;
mod registry;
pub mod steps;

pub use agent_decides::AgentDecides;
pub use episodic::Episodic;
pub use fb_rl_gt::FbRlGt;
pub use oracle_reset::OracleReset;
pub use ours::{NTolMode, Ours};
pub use periodic::Periodic;
pub use probe::Probe;
pub use registry::{
    build_measure, build_regime, default_n_tol, regime_catalog, returns_by_script, RegimeInfo,
    MEASURES,
};
