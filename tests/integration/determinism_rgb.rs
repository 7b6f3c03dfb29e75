//! Camera observations are bit-identical for any number of harness threads: each thread's envs
//! render on whichever renderer of the pool is free, and every renderer draws the same pixels.

use spp_baselines::RandomAgent;
use spp_benchmark::harness::{Parallelism, TrainConfig, Trainer};
use spp_benchmark::results::MemoryOutput;
use spp_benchmark::{ActInput, Action, Agent, AgentError, ObsMode, Transition};
use spp_runner::Registry;

/// A random agent that keeps a digest of every image it is shown, in order.
struct ImageDigests {
    inner: RandomAgent,
    digests: Vec<u64>,
}

fn fnv(bytes: &[u8]) -> u64 {
    bytes
        .iter()
        .fold(0xcbf2_9ce4_8422_2325, |h, &b| (h ^ u64::from(b)).wrapping_mul(0x100_0000_01b3))
}

impl Agent for ImageDigests {
    fn name(&self) -> String {
        "image-digests".into()
    }
    fn act(&mut self, input: ActInput<'_>) -> Result<Vec<Action>, AgentError> {
        for o in input.observations {
            assert!(!o.images.is_empty(), "rgb mode shows images");
            for (name, image) in &o.images {
                self.digests.push(fnv(name.as_bytes()) ^ fnv(&image.rgb));
            }
        }
        self.inner.act(input)
    }
    fn observe(&mut self, _t: &[Transition]) -> Result<(), AgentError> {
        Ok(())
    }
}

fn digests(task: &str, envs: usize, steps: u64, threads: usize) -> Vec<u64> {
    let registry = Registry::load().unwrap();
    let factory = registry.task(task).unwrap();
    let mut config = TrainConfig::training_only(5, envs, steps);
    config.obs_mode = ObsMode::Rgb;
    config.parallelism = Parallelism::Always;
    let mut trainer =
        Trainer::new(factory, config, threads, &|spec| registry.regime("periodic-20", spec))
            .unwrap();
    let mut agent = ImageDigests {
        inner: RandomAgent::new(trainer.spec().action_space.clone()),
        digests: Vec::new(),
    };
    trainer.run(&mut agent, &mut MemoryOutput::default(), &mut ()).unwrap();
    agent.digests
}

#[test]
fn spp_and_sawyer_peg_frames_are_identical_on_one_and_two_threads() {
    for (task, envs, steps) in [("spp", 4, 96), ("sawyer-peg", 4, 96)] {
        let one = digests(task, envs, steps, 1);
        let two = digests(task, envs, steps, 2);
        assert!(one.len() >= steps as usize, "{task}: every step's frames were seen");
        assert_eq!(one, two, "{task}: frames differ between 1 and 2 threads");
        let distinct: std::collections::BTreeSet<_> = one.iter().collect();
        assert!(distinct.len() > one.len() / 4, "{task}: the frames change as the envs move");
    }
}
