//! Soaks Sawyer-Peg: one env, uniformly random actions, no resets, a new random goal every
//! 300 steps; counts in-place repairs and faults (by kind, with their details) and how often
//! the peg ended off the table.
//!
//! `cargo run --release -p spp-tools --example sawyer_soak -- [steps] [seed]`

use std::collections::BTreeMap;
use std::time::Instant;

use rand::{Rng, SeedableRng};
use spp_benchmark::{
    Action, GoalKind, ObsMode, SplitDef, StreamRng, TaskFactory, TaskMode, TaskRequest,
};
use spp_tasks::sawyer_peg::SawyerPegFactory;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let steps: u64 = args.next().map_or(Ok(1_000_000), |s| s.parse())?;
    let seed: u64 = args.next().map_or(Ok(0), |s| s.parse())?;
    let factory = SawyerPegFactory::new()?;
    let split: &SplitDef = &factory.splits()[0];
    let options = BTreeMap::new();
    let mut task = factory.make(&TaskRequest {
        split,
        mode: TaskMode::Train,
        obs_mode: ObsMode::State,
        options: &options,
        env: 0,
    })?;
    task.reset(seed)?;
    let mut rng = StreamRng::seed_from_u64(seed);
    let (mut repairs, mut faults, mut off_table, mut successes) =
        (0u64, BTreeMap::new(), 0u64, 0u64);
    let start = Instant::now();
    for i in 0..steps {
        if i % 300 == 0 {
            let g = task.sample_goal(GoalKind::Random, &mut rng);
            task.set_goal(&g)?;
        }
        let a: Vec<u32> = (0..4).map(|_| rng.random_range(0..7)).collect();
        let out = task.step(&Action::MultiDiscrete(a))?;
        repairs += u64::from(out.repairs);
        successes += u64::from(out.success);
        if let Some(f) = out.fault {
            eprintln!("step {i}: {f}");
            *faults.entry(f.kind).or_insert(0u64) += 1;
            task.reset(seed + i)?;
        }
        if task.ground_truth_irreversible() {
            off_table += 1;
            // Put a fallen peg back (a counted reset in the harness) so the soak goes on.
            task.reset(seed + i)?;
        }
    }
    let secs = start.elapsed().as_secs_f64();
    println!(
        "{steps} steps in {secs:.1} s ({:.0} steps/s): {repairs} repairs, faults {faults:?}, \
         peg off the table {off_table} times, {successes} random-goal successes",
        steps as f64 / secs
    );
    Ok(())
}
