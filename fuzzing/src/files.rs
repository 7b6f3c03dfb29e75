//! Targets over result files: a run folder (`run.json`, `eval.jsonl`, `train.jsonl`) read as
//! `report` and `submit` read it, and a leaderboard entry rendered as `leaderboard` does.

use std::path::PathBuf;
use std::sync::OnceLock;

use spp_benchmark::results::names;
use spp_leaderboard::board::{board, BoardTasks};
use spp_leaderboard::entry::{entry_of, Entry};
use spp_leaderboard::report::{budgets, markdown, rows};
use spp_leaderboard::{group_evals, load_run};

/// A folder of this process's own under the system's temp folder, made once.
pub(crate) fn scratch(name: &str) -> PathBuf {
    static ROOT: OnceLock<PathBuf> = OnceLock::new();
    let root = ROOT.get_or_init(|| {
        let dir = std::env::temp_dir().join(format!("spp-fuzz-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("a scratch folder");
        dir
    });
    let dir = root.join(name);
    std::fs::create_dir_all(&dir).expect("a scratch folder");
    dir
}

/// The sections of an input: split at NUL bytes (`run.json \0 eval.jsonl \0 train.jsonl`).
pub(crate) fn sections(data: &[u8], n: usize) -> Vec<&[u8]> {
    let mut out: Vec<&[u8]> = data.splitn(n, |&b| b == 0).collect();
    out.resize(n, &[]);
    out
}

/// A run folder: `run.json`, `eval.jsonl` and `train.jsonl` separated by NUL bytes, loaded,
/// grouped, tabled at every reset budget and made into a leaderboard entry.
pub fn results_folder(data: &[u8]) {
    let dir = scratch("run");
    let parts = sections(data, 3);
    for (name, bytes) in [names::RUN, names::EVAL, names::TRAIN].iter().zip(&parts) {
        std::fs::write(dir.join(name), bytes).expect("scratch write");
    }
    let Ok(run) = load_run(&dir, spp_runner::CRATE_VERSION) else { return };
    let _ = spp_benchmark::results::read_jsonl::<spp_benchmark::results::PhaseRecord>(
        &dir.join(names::TRAIN),
    );
    let runs = vec![run];
    let groups = group_evals(&runs);
    let k = runs[0].run.counters.resets_by_cause.initial;
    let max = runs[0].evals.iter().map(|e| e.total_resets).max().unwrap_or(0);
    let b = budgets(k, max);
    let _ = markdown(&rows(&groups, &b), &b);
    let _ = entry_of("fuzz", &runs, &|_| Some(200));
}

/// A leaderboard entry (JSON), checked as `leaderboard` checks it and rendered into the board.
pub fn leaderboard_entry(data: &[u8]) {
    let Ok(entry) = serde_json::from_slice::<Entry>(data) else { return };
    if entry.check().is_ok() {
        let _ = board(&[entry], &BoardTasks::default());
    }
}
