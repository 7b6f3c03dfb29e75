//! Every committed seed of every fuzz target, and every input a fuzzer crashed on
//! (`fuzzing/fuzz/regressions/<target>/`), runs through its entry point without a panic.

use std::path::Path;

use spp_fuzzing::TARGETS;

fn inputs(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let Ok(entries) = std::fs::read_dir(dir) else { return Vec::new() };
    let mut out: Vec<(String, Vec<u8>)> = entries
        .filter_map(|e| e.ok())
        .filter(|e| e.path().is_file())
        .map(|e| (e.path().display().to_string(), std::fs::read(e.path()).expect("readable")))
        .collect();
    out.sort();
    out
}

#[test]
fn every_seed_and_regression_input_runs_without_a_panic() {
    let fuzz = Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz");
    let mut seeds = 0;
    for (target, entry) in TARGETS {
        let corpus = inputs(&fuzz.join("corpus").join(target));
        assert!(!corpus.is_empty(), "target {target} has no committed seeds");
        let regressions = inputs(&fuzz.join("regressions").join(target));
        for (path, bytes) in corpus.iter().chain(&regressions) {
            eprintln!("{target}: {path}");
            entry(bytes);
            seeds += 1;
        }
    }
    assert!(seeds >= TARGETS.len());
}
