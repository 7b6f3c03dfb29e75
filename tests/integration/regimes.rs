//! The measure-triggered regimes on the line world with real dynamics: walking into the pit is
//! detected, staying free is not.

use crate::common;

use common::{config, line, trainer, Constant};
use spp_benchmark::harness::ResetCause;
use spp_benchmark::results::MemoryOutput;

fn run(regime: &str, agent_action: u32, envs: usize, steps: u64) -> MemoryOutput {
    let f = line();
    let mut t = trainer(f.as_ref(), config(envs, steps, steps, &[]), 1, regime);
    let mut out = MemoryOutput { keep_phases: true, ..Default::default() };
    t.run(&mut Constant(agent_action), &mut out, &mut ()).unwrap();
    out
}

#[test]
fn ours_std_resets_after_two_low_phases_in_the_pit() {
    // Phase 1 walks into the pit (its positions vary), phases 2 and 3 sit in it (std 0): the
    // reset comes at the end of phase 3, every 150 steps.
    let out = run("ours-std", 0, 2, 1200);
    let env0: Vec<_> = out.phases.iter().filter(|p| p.env == 0).collect();
    let resets: Vec<u64> = env0.iter().filter(|p| p.reset.is_some()).map(|p| p.env_steps).collect();
    assert_eq!(resets, [150, 300, 450, 600]);
    assert!(env0.iter().all(|p| p.reset.is_none() || p.reset == Some(ResetCause::Regime)));
    assert!(env0[1].measures.iter().any(|m| m.name == "std/agent" && m.value == 0.0));
    assert!(env0[1].measures.iter().any(|m| m.name == "std/low_phases" && m.value == 1.0));
}

#[test]
fn ours_l2_and_dtw_reset_at_the_first_low_check_of_a_full_history() {
    for regime in ["ours-l2", "ours-dtw", "ours-dtw-window", "ours-ent"] {
        let out = run(regime, 0, 1, 1400);
        let resets: Vec<u64> =
            out.phases.iter().filter(|p| p.reset.is_some()).map(|p| p.env_steps).collect();
        assert!(!resets.is_empty(), "{regime} never reset in the pit");
        if regime != "ours-ent" {
            // No n_tol counting for distance measures: the first check (600 states) is low
            // and resets; the reset clears the history, so the next check needs 600 more.
            assert_eq!(resets, [600, 1200], "{regime}");
        }
    }
}

#[test]
fn a_distance_check_that_is_not_low_clears_the_history() {
    // Walking right and staying at the wall: failed phases after 600 states are checked; a
    // check clears the history, low or not, so two checks are at least 600 steps apart (the
    // old semantics checked the overlapping history again one phase later).
    let f = line();
    let mut t = trainer(f.as_ref(), config(1, 2400, 2400, &[]), 1, "ours-l2");
    let mut out = MemoryOutput { keep_phases: true, ..Default::default() };
    t.run(&mut Constant(2), &mut out, &mut ()).unwrap();
    let checks: Vec<u64> = out
        .phases
        .iter()
        .filter(|p| p.measures.iter().any(|m| m.name == "l2/agent"))
        .map(|p| p.env_steps)
        .collect();
    assert!(checks.len() >= 2, "{checks:?}");
    assert!(checks.windows(2).all(|w| w[1] - w[0] >= 600), "checks overlap: {checks:?}");
}

#[test]
fn the_task_decides_how_low_phases_count_and_a_suffix_overrides_it() {
    let factories = spp_tasks::task_factories().unwrap();
    let mode = |task: &str, regime: &str| {
        let f = factories.iter().find(|f| f.id().name == task).unwrap();
        let spec = t_spec(f.as_ref());
        let r = spp_baselines::build_regime(regime, &spec).unwrap();
        (r.params()["n_tol_mode"].as_str().unwrap().to_string(), r.params()["n_tol"].clone())
    };
    assert_eq!(mode("objectnav", "ours-std").0, "consecutive");
    assert_eq!(mode("spp", "ours-std").0, "since-success");
    assert_eq!(mode("sawyer-peg", "ours-ent").0, "since-success");
    assert_eq!(mode("objectnav", "ours-std-since-success").0, "since-success");
    assert_eq!(mode("spp", "ours-std-consecutive").0, "consecutive");
    assert_eq!(mode("spp", "ours-std").1, 2);
    assert_eq!(mode("spp", "ours-l2").1, 1);
    assert_eq!(mode("spp", "ours-dtw:n_tol=3").1, 3, "n_tol stays a parameter");
}

#[test]
fn staying_put_is_low_for_std_and_an_oracle_that_succeeds_never_resets() {
    // Staying put is a near-irreversible behaviour by the measure's definition (nothing moves).
    let out = run("ours-std", 1, 1, 600);
    assert!(out.phases.iter().any(|p| p.reset.is_some()));
    // The oracle reaches every goal: success clears the measure, no reset ever.
    let f = line();
    let mut t = trainer(f.as_ref(), config(2, 2000, 2000, &[]), 1, "ours-std");
    let mut out = MemoryOutput { keep_phases: true, ..Default::default() };
    let s = t.run(&mut spp_tasks::line::LineOracle, &mut out, &mut ()).unwrap();
    assert_eq!(s.totals.resets, 2, "only the initial resets");
}

#[test]
fn ours_regimes_survive_a_checkpoint_round_trip() {
    let tmp = tempfile::tempdir().unwrap();
    let f = line();
    let mut c = config(2, 1000, 500, &[]);
    c.interrupt_at_step = Some(700);
    let mut t = trainer(f.as_ref(), c, 1, "ours-l2");
    let mut out = spp_benchmark::results::RunDir::create(tmp.path()).unwrap();
    assert!(t.run(&mut Constant(0), &mut out, &mut ()).is_err());
    let (_, ckpt) =
        spp_benchmark::harness::checkpoint::latest_checkpoint(tmp.path()).unwrap().unwrap();
    let mut t2 = trainer(f.as_ref(), config(2, 1000, 500, &[]), 1, "ours-l2");
    let (a, b) = t2.restore(&ckpt, &mut Constant(0)).unwrap();
    drop(out); // the interrupted writer's lock goes with it
    let mut out2 = spp_benchmark::results::RunDir::resume(tmp.path(), a, b).unwrap();
    t2.run(&mut Constant(0), &mut out2, &mut ()).unwrap();
    let full = run("ours-l2", 0, 2, 1000);
    let resumed: Vec<spp_benchmark::results::PhaseRecord> =
        spp_benchmark::results::read_jsonl(&tmp.path().join("train.jsonl")).unwrap();
    assert_eq!(full.phases, resumed);
}

#[test]
fn detector_diagnostics_score_resets_against_the_ground_truth() {
    let f = line();
    let totals = |regime: &str, action: u32| {
        let mut t = trainer(f.as_ref(), config(2, 1200, 1200, &[]), 1, regime);
        t.run(&mut Constant(action), &mut MemoryOutput::default(), &mut ()).unwrap().totals
    };
    // In the pit cycle (walk in, two low phases, reset) every reset is right, one in three
    // irreversible phase ends is followed by one.
    let d = totals("ours-std", 0).detector;
    assert_eq!(d.precision(), Some(1.0));
    assert!((d.recall().unwrap() - 1.0 / 3.0).abs() < 1e-12, "{d:?}");
    let mean = d.mean_steps_before_reset().unwrap();
    assert!(mean > 100.0 && mean <= 150.0, "{mean}");
    // FB-RL+GT resets the step the agent falls: perfect precision and recall, one step inside.
    let d = totals("fb-rl-gt-10k", 0).detector;
    assert_eq!(
        (d.precision(), d.recall(), d.mean_steps_before_reset()),
        (Some(1.0), Some(1.0), Some(1.0))
    );
    // Episodic resets without anything irreversible happening: precision 0, no recall to score.
    let d = totals("episodic", 1).detector;
    assert_eq!((d.precision(), d.recall()), (Some(0.0), None));
}

#[test]
fn ours_parameters_in_the_regime_name_change_n_tol_and_thresholds() {
    let resets = |regime: &str| -> Vec<u64> {
        run(regime, 0, 1, 800)
            .phases
            .iter()
            .filter(|p| p.reset.is_some())
            .map(|p| p.env_steps)
            .collect()
    };
    assert_eq!(resets("ours-std:n_tol=3"), [200, 400, 600, 800]);
    // A threshold of 2 cells makes the walk into the pit (std about 1.4) low as well.
    assert_eq!(resets("ours-std:threshold.agent=2")[0], 100);
    let f = line();
    let spec = spp_benchmark::TaskSpec::clone(t_spec(f.as_ref()).as_ref());
    let err =
        spp_baselines::build_regime("ours-std:threshold.agnt=1", &spec).err().unwrap().to_string();
    assert!(err.contains("no key group `agnt`; its groups: agent"), "{err}");
    let err = spp_baselines::build_regime("episodic:n_tol=1", &spec).err().unwrap().to_string();
    assert!(err.contains("takes no"), "{err}");
}

fn t_spec(f: &dyn spp_benchmark::TaskFactory) -> Box<spp_benchmark::TaskSpec> {
    let options = Default::default();
    Box::new(spp_runner::training_spec(f, spp_benchmark::ObsMode::State, &options).unwrap())
}
