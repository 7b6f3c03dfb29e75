//! Submit an agent: implement `Agent` (a name and a batched `act`) and hand it to the harness.
//!
//! Run with `cargo run --example custom_agent`.

use spp_benchmark::harness::{TrainConfig, Trainer};
use spp_benchmark::results::MemoryOutput;
use spp_benchmark::{ActInput, Action, Agent, AgentError, ObsMode};

/// Walks right whenever the goal lies to the right of the agent, else left.
struct TowardGoal;

impl Agent for TowardGoal {
    fn name(&self) -> String {
        "toward-goal".into()
    }

    fn act(&mut self, input: ActInput<'_>) -> Result<Vec<Action>, AgentError> {
        let step = |o: &spp_benchmark::Observation| if o.goal[0] > o.proprio[0] { 2 } else { 0 };
        Ok(input.observations.iter().map(|o| Action::Discrete(step(o))).collect())
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let line = spp_tasks::line::LineWorldFactory::new()?;
    let config = TrainConfig {
        seed: 0,
        num_envs: 4,
        train_steps: 2_000,
        eval_every: 1_000,
        eval_splits: vec!["far".into()],
        split_eval_every: Default::default(),
        eval_episodes: None,
        eval_batch: 16,
        greedy: false,
        obs_mode: ObsMode::State,
        options: Default::default(),
        interrupt_at_step: None,
        parallelism: Default::default(),
    };
    let mut trainer =
        Trainer::new(&line, config, 1, &|spec| spp_baselines::build_regime("periodic-500", spec))?;
    let summary = trainer.run(&mut TowardGoal, &mut MemoryOutput::default(), &mut ())?;
    for e in &summary.evals {
        println!(
            "{} steps, {} resets: {} success {:.2}",
            e.total_steps, e.total_resets, e.split, e.success_rate
        );
    }
    Ok(())
}
