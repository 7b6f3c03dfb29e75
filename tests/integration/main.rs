//! The end-to-end tests of the CLI and of behaviour across crates, in one test binary: one
//! link of the whole stack instead of one per file, and cargo's test threads share every test
//! of them at once (a file with one long test no longer leaves a core idle). Each module is
//! one topic; run one with `cargo test --test integration MODULE::`.

mod common;

mod cli;
mod cli_golden;
mod cli_inputs;
mod cli_objectnav;
mod cli_oracles;
mod cli_properties;
mod cli_reliability;
mod cli_results;
mod cli_sawyer_peg;
mod cli_spp;
mod cli_writers;
mod committed_board;
mod determinism;
mod determinism_rgb;
mod docs_layout;
mod docs_links;
mod log_summary;
mod oracle_reset;
mod ppo;
mod record;
// The recording test reads .rrd files back: it needs the recorder (cargo feature `rerun`).
#[cfg(feature = "rerun")]
mod record_spp;
mod regimes;
mod regimes_spp;
mod reset_accounting;
mod resume;
mod task_checker;
