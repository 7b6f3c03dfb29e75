//! The frame cache's hit rate under a random agent (rgb mode, one env, hard-coded seed).
//!
//! `cargo run --release -p spp-tools --example objectnav_cache -- 3000`

use rand::{Rng, SeedableRng};
use spp_benchmark::{
    stream, Action, GoalKind, ObsMode, StreamRng, Task, TaskFactory, TaskMode, TaskRequest,
};
use spp_tasks::objectnav::ObjectNavFactory;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let steps: u64 = std::env::args().nth(1).map_or(Ok(3000), |s| s.parse())?;
    let factory = ObjectNavFactory::new()?;
    let split = factory.split("train")?.clone();
    let options = Default::default();
    let request = TaskRequest {
        split: &split,
        mode: TaskMode::Train,
        obs_mode: ObsMode::Rgb,
        options: &options,
        env: 0,
    };
    let mut task = factory.make_task(&request)?;
    task.reset(1)?;
    let goal = task.sample_goal(GoalKind::Task, &mut stream(1, "goal", 0));
    task.set_goal(&goal)?;
    let mut rng = StreamRng::seed_from_u64(7);
    let mut obs = Default::default();
    let t = std::time::Instant::now();
    for _ in 0..steps {
        task.observe(&mut obs).expect("observe");
        task.step(&Action::Discrete(rng.random_range(0..6)))?;
    }
    let (hits, misses) = task.frame_cache_stats();
    println!(
        "{steps} random steps: {hits} cached views, {misses} renders ({:.1} % hits), {:.0} steps/s",
        100.0 * hits as f64 / (hits + misses) as f64,
        steps as f64 / t.elapsed().as_secs_f64()
    );
    Ok(())
}
