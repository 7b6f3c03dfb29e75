//! The regimes on SPP with real physics: an agent that pushes the object off the table gets an
//! `fb-rl-gt` reset the step the object falls, and an `ours-std` reset after n_tol = 2 low
//! phases (its hand then sits still against the wall).

use crate::common;

use common::{config, trainer};
use spp_benchmark::harness::ResetCause;
use spp_benchmark::results::MemoryOutput;
use spp_benchmark::{ActInput, Action, Agent, AgentError};
use spp_tasks::spp::{Privileged, SppFactory};

/// Lines the hand up behind the object (seen from the nearer table end), lowers it to the
/// object's height and drives the base toward that end until the object is off the table;
/// uses privileged state.
struct Pusher;

impl Agent for Pusher {
    fn name(&self) -> String {
        "pusher".into()
    }

    fn act(&mut self, input: ActInput<'_>) -> Result<Vec<Action>, AgentError> {
        Ok(input
            .privileged
            .iter()
            .map(|v| {
                let p = Privileged::parse(v).expect("SPP privileged state");
                // At wrist yaw 0 the hand is at (base + 0.01, -0.08 - arm, 0.14 + lift).
                let hand = [p.q[0] as f32 + 0.01, -0.08 - p.q[2] as f32, 0.14 + p.q[1] as f32];
                // Push toward the nearer end of the table (the container stands at the centre):
                // `ahead` drives the base that way, `back` the other.
                let (ahead, back, dir) = if p.object.x >= 0.0 { (0, 1, 1.0) } else { (1, 0, -1.0) };
                let a = if p.object.z < 0.6 {
                    ahead // the object fell: keep driving (the wall stops the base)
                } else if (hand[1] - p.object.y).abs() > 0.03 && hand[2] > p.object.z + 0.1 {
                    if hand[1] > p.object.y {
                        4
                    } else {
                        5
                    }
                } else if dir * (hand[0] - p.object.x) > -0.14 && hand[2] > p.object.z + 0.1 {
                    back
                } else if hand[2] > p.object.z + 0.03 {
                    3
                } else {
                    ahead
                };
                Action::Discrete(a)
            })
            .collect())
    }

    fn uses_privileged_state(&self) -> bool {
        true
    }
}

fn run(regime: &str, steps: u64) -> MemoryOutput {
    let f = SppFactory::new().unwrap();
    let mut c = config(1, steps, steps, &[]);
    c.options.clear();
    let mut t = trainer(&f, c, 1, regime);
    let mut out = MemoryOutput { keep_phases: true, ..Default::default() };
    t.run(&mut Pusher, &mut out, &mut ()).unwrap();
    out
}

#[test]
fn pushing_the_object_off_the_table_triggers_the_gt_reset_at_once() {
    let out = run("fb-rl-gt", 600);
    let first = out.phases.iter().find(|p| p.reset.is_some()).expect("a reset");
    assert_eq!(first.reset, Some(ResetCause::GroundTruth), "{first:?}");
    assert!(first.ground_truth_irreversible && first.ground_truth_steps == 1, "{first:?}");
    assert!(first.length < 100, "the push takes tens of steps, not the phase budget: {first:?}");
}

#[test]
fn pushing_the_object_off_the_table_triggers_ours_std_after_two_low_phases() {
    let out = run("ours-std", 1500);
    let phases: Vec<_> = out.phases.iter().collect();
    let first = phases.iter().position(|p| p.reset.is_some()).expect("an ours-std reset");
    assert_eq!(phases[first].reset, Some(ResetCause::Regime));
    assert!(phases[first].ground_truth_irreversible, "reset while the object lies on the floor");
    let low = |p: &spp_benchmark::results::PhaseRecord| {
        p.measures.iter().find(|m| m.name == "std/low_phases").map(|m| m.value)
    };
    assert_eq!(low(phases[first]), Some(2.0), "{:?}", phases[first].measures);
    assert!(first >= 1 && low(phases[first - 1]) == Some(1.0), "one low phase before");
}
