//! `spp-bench bench ppo`: PPO update throughput (sample-epochs/s) of the state-mode MLP and of
//! the CNN encoders on synthetic rollouts, then end-to-end SPP state-mode training (env steps/s
//! with the updates).

use std::time::Instant;

use anyhow::Result;
use spp_baselines::agents::ppo::throughput::update_rate;
use spp_baselines::agents::ppo::{feature_len, Cnn};
use spp_baselines::{PpoAgent, PpoConfig};
use spp_benchmark::harness::{TrainConfig, Trainer};
use spp_benchmark::results::MemoryOutput;
use spp_benchmark::{ObsMode, Space};

use spp_runner::Registry;

/// Runs the PPO measurements: `repeat` updates per network, `steps` env steps of training
/// (at most 64,000) on `threads` harness threads.
pub fn bench_ppo(repeat: u32, steps: u64, threads: &[usize]) -> Result<()> {
    let registry = Registry::load()?;
    let factory = registry.task("spp")?;
    let episodic = |spec: &_| registry.regime("episodic", spec);
    let trainer = |t: usize, steps: u64| {
        let mut config = TrainConfig::training_only(0, 16, steps);
        config.obs_mode = ObsMode::State;
        Trainer::new(factory, config, t, &episodic)
    };
    let spec = trainer(1, 1)?.spec().clone();
    let inputs = feature_len(&spec.observation_space);
    let nvec = match &spec.action_space {
        Space::Discrete { n } => vec![*n as usize],
        other => anyhow::bail!("SPP's action space changed: {other:?}"),
    };
    let mlp = PpoConfig::spp();
    let gru = PpoConfig { recurrent: 128, ..PpoConfig::spp() };
    let cnn = |cnn, image_size| PpoConfig {
        cnn,
        image_size,
        rollout: 16,
        epochs: 2,
        minibatches: 1,
        ..PpoConfig::spp()
    };
    let cases = [
        ("state MLP (SPP, 2x128, K=16, rollout 200, 10 epochs, 4 minibatches)", mlp, 0),
        ("state MLP + 128-wide GRU (sequences of 200 steps, 4 env minibatches)", gru, 0),
        ("CNN small, one 64x64 view (batch 256)", cnn(Cnn::Small, 64), 1),
        ("CNN Nature-DQN, one 84x84 view (batch 256)", cnn(Cnn::Nature, 84), 1),
        ("CNN Nature-DQN, two 84x84 views (batch 256)", cnn(Cnn::Nature, 84), 2),
    ];
    println!(
        "PPO update throughput, sample-epochs/s (forward + backward + Adam), best of {repeat}"
    );
    for (name, config, views) in cases {
        let mut best = 0f64;
        for _ in 0..repeat.max(1) {
            let rate = update_rate(&config, inputs, nvec.clone(), views, 16)?;
            best = best.max(rate.sample_epochs_per_second());
        }
        println!("  {name:<72} {best:>10.0}");
    }
    let steps = steps.min(64_000);
    println!("end-to-end SPP state-mode training, PPO defaults, K = 16, {steps} env steps");
    for &t in threads {
        let mut trainer = trainer(t, steps)?;
        let mut agent = PpoAgent::new(trainer.spec(), PpoConfig::spp())?;
        let mut out = MemoryOutput::default();
        let start = Instant::now();
        let summary = trainer.run(&mut agent, &mut out, &mut ())?;
        let secs = start.elapsed().as_secs_f64();
        println!(
            "  threads {t}: {:.0} env steps/s ({} updates in {secs:.1} s)",
            summary.totals.env_steps as f64 / secs,
            agent.updates()
        );
    }
    Ok(())
}
