//! Task snapshots (the `task-<env>.bin` files of a checkpoint) restored into each task.

use std::sync::Mutex;
use std::sync::OnceLock;

use spp_benchmark::{Task, TaskSnapshot};

use crate::{make_task, registry, step_a_little};

/// The tasks a snapshot can be restored into, by the input's first byte.
pub const SNAPSHOT_TASKS: [&str; 4] = ["spp", "sawyer-peg", "objectnav", "line"];

fn tasks() -> &'static [Mutex<Box<dyn Task>>] {
    static TASKS: OnceLock<Vec<Mutex<Box<dyn Task>>>> = OnceLock::new();
    TASKS.get_or_init(|| {
        SNAPSHOT_TASKS
            .iter()
            .map(|name| {
                let mut task = make_task(registry().task(name).expect("built-in task"));
                task.reset(1).expect("a built-in split resets");
                Mutex::new(task)
            })
            .collect()
    })
}

/// A real snapshot of task `index` of [`SNAPSHOT_TASKS`] after a few steps (seed corpus).
pub fn seed_snapshot(index: usize, steps: usize) -> Vec<u8> {
    let mut task = make_task(registry().task(SNAPSHOT_TASKS[index]).expect("built-in task"));
    task.reset(3).expect("a built-in split resets");
    step_a_little(task.as_mut(), 3, steps);
    let mut out = vec![index as u8];
    out.extend(task.snapshot().expect("snapshots serialise").0);
    out
}

/// The first byte picks the task ([`SNAPSHOT_TASKS`], modulo 4), the rest is restored into it;
/// a restored task is stepped. The harness drops a task whose restore failed, so the fuzzer
/// does too: the next input gets a fresh one.
pub fn task_snapshot(data: &[u8]) {
    let Some((&which, bytes)) = data.split_first() else { return };
    let index = usize::from(which) % SNAPSHOT_TASKS.len();
    let mut task = tasks()[index].lock().unwrap_or_else(|p| p.into_inner());
    match task.restore(&TaskSnapshot(bytes.to_vec())) {
        Ok(()) => step_a_little(task.as_mut(), 5, 3),
        Err(_) => {
            *task = make_task(registry().task(SNAPSHOT_TASKS[index]).expect("built-in task"));
            task.reset(1).expect("a built-in split resets");
        }
    }
}
