//! Resuming a stopped run from its last checkpoint: no record lost or duplicated, bit-identical
//! to an uninterrupted run, and nothing overwritten when the folder is unusable.

use crate::common;

use std::fs;
use std::path::Path;

use common::{config, line, trainer, Tally};
use spp_benchmark::harness::checkpoint::latest_checkpoint;
use spp_benchmark::harness::HarnessError;
use spp_benchmark::results::{names, read_jsonl, EvalRecord, PhaseRecord, RunDir};

fn cfg(interrupt: Option<u64>) -> spp_benchmark::harness::TrainConfig {
    let mut c = config(4, 4000, 1000, &["far"]);
    c.options.insert("slip".into(), "0.2".into());
    c.interrupt_at_step = interrupt;
    c
}

fn uninterrupted(dir: &Path) {
    let f = line();
    let mut t = trainer(f.as_ref(), cfg(None), 1, "periodic-300");
    let mut out = RunDir::create(dir).unwrap();
    t.run(&mut Tally::default(), &mut out, &mut ()).unwrap();
}

#[test]
fn an_interrupted_run_resumes_to_the_same_records_bit_for_bit() {
    let tmp = tempfile::tempdir().unwrap();
    let (full, cut) = (tmp.path().join("full"), tmp.path().join("cut"));
    uninterrupted(&full);

    let f = line();
    // Stop 700 steps past the second checkpoint: those phase records must not survive.
    let mut t = trainer(f.as_ref(), cfg(Some(2700)), 2, "periodic-300");
    let mut out = RunDir::create(&cut).unwrap();
    let err = t.run(&mut Tally::default(), &mut out, &mut ()).unwrap_err();
    assert!(matches!(err, HarnessError::Interrupted { at_step: 2700 }), "{err}");
    let phases_before: Vec<PhaseRecord> = read_jsonl(&cut.join(names::TRAIN)).unwrap();
    assert!(
        phases_before.iter().any(|p| p.total_steps > 2000),
        "records past the checkpoint exist"
    );

    // Resume in a new "process": new trainer, new agent, state from the checkpoint.
    let (steps, ckpt) = latest_checkpoint(&cut).unwrap().unwrap();
    assert_eq!(steps, 2000);
    let mut t = trainer(f.as_ref(), cfg(None), 1, "periodic-300");
    let mut agent = Tally::default();
    let (train_bytes, eval_bytes) = t.restore(&ckpt, &mut agent).unwrap();
    assert!(agent.steps > 0, "the agent's state was loaded");
    drop(out); // the interrupted writer's lock goes with it, as with its process
    let mut out = RunDir::resume(&cut, train_bytes, eval_bytes).unwrap();
    t.run(&mut agent, &mut out, &mut ()).unwrap();

    for file in [names::TRAIN, names::EVAL] {
        let a = fs::read(full.join(file)).unwrap();
        let b = fs::read(cut.join(file)).unwrap();
        assert!(!a.is_empty());
        assert!(a == b, "{file} differs between the uninterrupted and the resumed run");
    }
    let evals: Vec<EvalRecord> = read_jsonl(&cut.join(names::EVAL)).unwrap();
    assert_eq!(evals.iter().map(|e| e.checkpoint).collect::<Vec<_>>(), [1, 2, 3, 4]);
}

#[test]
fn a_checkpoint_of_another_configuration_is_refused() {
    let tmp = tempfile::tempdir().unwrap();
    uninterrupted(tmp.path());
    let (_, ckpt) = latest_checkpoint(tmp.path()).unwrap().unwrap();
    let f = line();
    let mut c = cfg(None);
    c.num_envs = 3;
    let mut t = trainer(f.as_ref(), c, 1, "periodic-300");
    let err = t.restore(&ckpt, &mut Tally::default()).unwrap_err().to_string();
    assert!(err.contains("has 4 envs, this run has 3"), "{err}");
}

#[test]
fn a_corrupt_task_snapshot_is_a_clear_error() {
    let tmp = tempfile::tempdir().unwrap();
    uninterrupted(tmp.path());
    let (_, ckpt) = latest_checkpoint(tmp.path()).unwrap().unwrap();
    fs::write(ckpt.join("task-2.bin"), b"garbage").unwrap();
    let f = line();
    let mut t = trainer(f.as_ref(), cfg(None), 1, "periodic-300");
    let err = t.restore(&ckpt, &mut Tally::default()).unwrap_err().to_string();
    assert!(
        err.contains("task-2.bin: differs from the digest") && err.contains("corrupt"),
        "{err}"
    );
    // Sealed again (as if the manifest were made after the damage), the task itself refuses it.
    spp_benchmark::harness::checkpoint_manifest::seal(&ckpt).unwrap();
    let mut t = trainer(f.as_ref(), cfg(None), 1, "periodic-300");
    let err = t.restore(&ckpt, &mut Tally::default()).unwrap_err().to_string();
    assert!(err.contains("env 2") && err.contains("snapshot"), "{err}");
}

#[test]
fn a_refused_resume_says_why_in_a_type_a_caller_can_match() {
    let tmp = tempfile::tempdir().unwrap();
    let o = common::line_run(tmp.path(), "done", "400", "2", &["--agent", "random"]);
    assert!(o.status.success(), "{}", common::stderr(&o));
    let dir = tmp.path().join("done");
    let err = spp_runner::resumable_record(&dir, false).unwrap_err();
    assert!(
        matches!(&err, spp_runner::RunnerError::CannotResume { why: spp_runner::ResumeRefusal::Complete, dir: d } if *d == dir),
        "{err}"
    );
    assert_eq!(
        err.to_string(),
        format!("cannot resume {}: it is a complete run; nothing to resume", dir.display())
    );
}
