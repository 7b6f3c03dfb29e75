//! SPP behaviour with real physics: rewards, success, failed actions, irreversibility, goals,
//! splits, determinism and the oracle.

use std::sync::Arc;

use spp_benchmark::{
    stream, ActInput, ActMode, Agent, ObsMode, Observation, StepOutcome, StreamRng, Task,
    TaskFactory,
};

use super::*;
use crate::sim::assets::Catalogue;

pub(super) fn factory() -> SppFactory {
    SppFactory::new().unwrap()
}

pub(super) fn task(split: &str, budget: usize) -> SppTask {
    let f = factory();
    let config: SppConfig = f.split(split).unwrap().config().unwrap();
    SppTask::new(config, budget, Arc::new(Catalogue::builtin()), ObsMode::State, None).unwrap()
}

/// Runs the oracle on `t` from the current state for at most `steps`; returns the outcomes.
pub(super) fn run_oracle(t: &mut SppTask, steps: usize) -> Vec<StepOutcome> {
    let mut oracle = SppOracle::new().unwrap();
    let mut obs = vec![Observation::default()];
    let mut rngs: Vec<StreamRng> = vec![stream(0, "agent", 0)];
    let mut out = Vec::new();
    for i in 0..steps {
        t.observe(&mut obs[0]).expect("observe");
        let privileged = vec![t.privileged_state()];
        let input = ActInput {
            observations: &obs,
            envs: &[0],
            phase_start: &[i == 0],
            rngs: &mut rngs,
            privileged: &privileged,
            mode: ActMode::Eval { greedy: true },
        };
        let a = oracle.act(input).unwrap().remove(0);
        let o = t.step(&a).unwrap();
        let done = o.success;
        out.push(o);
        if done {
            break;
        }
    }
    out
}

#[test]
fn hand_position_is_linear_in_base_arm_and_lift() {
    let t = task("train", 1);
    let m = &t.kin.model;
    let base = t.room.robot.base;
    let h = |q: [f64; 4]| m.link_poses(&base, &q)[t.kin.grasp].translation.vector;
    let q = [0.3, 0.6, 0.25, 0.4];
    let expect = h([0.0, 0.0, 0.0, 0.4]) + nalgebra::Vector3::new(0.3, -0.25, 0.6);
    assert!((h(q) - expect).norm() < 1e-9, "{:?} vs {:?}", h(q), expect);
    let start = t.hand();
    assert!((start.z - 0.89).abs() < 0.011, "start hand {start:?}");
}

#[test]
fn oracle_solves_train_tasks() {
    let mut t = task("train", 1);
    let mut wins = 0;
    for seed in 0..20 {
        t.reset(seed).unwrap();
        let out = run_oracle(&mut t, 300);
        let ok = out.last().is_some_and(|o| o.success);
        if !ok {
            eprintln!(
                "seed {seed}: failed after {} steps; obj {:?} cont {:?} hand {:?} held {}",
                out.len(),
                t.object(),
                t.container_pose().translation,
                t.hand(),
                t.holding()
            );
        }
        wins += u32::from(ok);
    }
    assert!(wins >= 18, "oracle won {wins}/20");
}
