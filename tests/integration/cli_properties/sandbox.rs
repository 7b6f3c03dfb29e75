//! The sandbox of one case: the user's files, copies of committed run folders, one of them
//! mutated at random, and a stopped run; and a snapshot of every file under a folder.

use std::collections::BTreeMap;
use std::fs;
use std::path::{Path, PathBuf};

use rand::rngs::StdRng;
use rand::seq::IndexedRandom;
use rand::Rng;

/// The committed runs the sandbox copies.
const RUNS: [&str; 2] = [
    "docs/reference/runs/line-oracle-episodic-short-s1",
    "docs/reference/runs/line-oracle-ours-std-short-s1",
];

/// The sandbox of one case: `outer/sandbox` (the commands' current folder) with the user's
/// files, run folder copies and a stopped run; `outer` holds one user file beside it.
pub struct Sandbox {
    pub outer: tempfile::TempDir,
    pub root: PathBuf,
    pub runs: Vec<PathBuf>,
    pub user_files: Vec<PathBuf>,
}

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn copy_dir(from: &Path, to: &Path) {
    fs::create_dir_all(to).unwrap();
    for e in fs::read_dir(from).unwrap() {
        let e = e.unwrap();
        let target = to.join(e.file_name());
        if e.file_type().unwrap().is_dir() {
            copy_dir(&e.path(), &target);
        } else {
            fs::copy(e.path(), target).unwrap();
        }
    }
}

/// Mutates one file of `run` at random (or removes it).
fn mutate(run: &Path, rng: &mut StdRng) {
    let files: Vec<PathBuf> =
        fs::read_dir(run).unwrap().map(|e| e.unwrap().path()).filter(|p| p.is_file()).collect();
    let Some(file) = files.choose(rng) else { return };
    let mut bytes = fs::read(file).unwrap();
    match rng.random_range(0..6) {
        0 => bytes.truncate(rng.random_range(0..=bytes.len())),
        1 => {
            for _ in 0..rng.random_range(1..8) {
                if !bytes.is_empty() {
                    let i = rng.random_range(0..bytes.len());
                    bytes[i] ^= 1 << rng.random_range(0..8);
                }
            }
        }
        2 => {
            let text = String::from_utf8_lossy(&bytes).into_owned();
            let lines: Vec<&str> = text.lines().collect();
            if let Some(l) = lines.choose(rng) {
                bytes.extend_from_slice(format!("{l}\n").as_bytes());
            }
        }
        3 => {
            let text = String::from_utf8_lossy(&bytes);
            let swapped = match rng.random_range(0..3) {
                0 => text.replacen("0.", "NaN", 1),
                1 => text.replacen('1', "-1", 1),
                _ => text.replacen("\"", "", 1),
            };
            bytes = swapped.into_bytes();
        }
        4 => {
            fs::remove_file(file).unwrap();
            return;
        }
        _ => bytes.extend_from_slice(b"{\"garbage\": true\n"),
    }
    fs::write(file, bytes).unwrap();
}

pub fn sandbox(rng: &mut StdRng, stopped: &Path) -> Sandbox {
    let outer = tempfile::tempdir().unwrap();
    let root = outer.path().join("sandbox");
    fs::create_dir(&root).unwrap();
    fs::write(outer.path().join("outside.txt"), "the user's").unwrap();
    let mydocs = root.join("mydocs");
    fs::create_dir(&mydocs).unwrap();
    let mut user_files = vec![mydocs.join("thesis.tex"), root.join("notes.md")];
    for f in &user_files {
        fs::write(f, "the user's").unwrap();
    }
    let mut runs = Vec::new();
    for (i, r) in RUNS.iter().enumerate() {
        let to = root.join(format!("runs/r{i}"));
        copy_dir(&repo().join(r), &to);
        runs.push(to);
    }
    let bad = root.join("runs/bad");
    copy_dir(&repo().join(RUNS[0]), &bad);
    for _ in 0..rng.random_range(1..3) {
        mutate(&bad, rng);
    }
    runs.push(bad);
    let stopped_copy = root.join("stopped");
    copy_dir(stopped, &stopped_copy);
    runs.push(stopped_copy);
    fs::create_dir(root.join("entries")).unwrap();
    let in_entries = root.join("entries/mine.txt");
    fs::write(&in_entries, "the user's").unwrap();
    user_files.push(in_entries);
    user_files.push(outer.path().join("outside.txt"));
    Sandbox { outer, root, runs, user_files }
}

/// Every file under `dir` with its bytes.
pub fn files(dir: &Path) -> BTreeMap<PathBuf, Vec<u8>> {
    let mut out = BTreeMap::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        let Ok(entries) = fs::read_dir(&d) else { continue };
        for e in entries.flatten() {
            let p = e.path();
            if e.file_type().is_ok_and(|t| t.is_dir()) {
                stack.push(p);
            } else {
                out.insert(p.clone(), fs::read(&p).unwrap_or_default());
            }
        }
    }
    out
}
