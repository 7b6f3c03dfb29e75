//! Tools around spp-bench's worlds, kept out of the library crates: the simulation layer's
//! speed measurements behind `spp-bench bench sim` (`sim_bench`: physics step, snapshot and
//! restore, batched rendering; `spp_view`: SPP's wrist view alone), and, in `examples/`, the
//! programs that draw the docs' images (robots, SPP, Sawyer-Peg and ObjectNav views) or soak a
//! task. The two profilers that time stages inside a task or learner stay with what they
//! time: `spp_tasks::sawyer_peg::profile` and `spp_baselines::agents::ppo::throughput`.

pub mod sim_bench;
pub mod spp_view;
