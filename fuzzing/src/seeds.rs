//! The seed corpus of each target, from the project's own files and real snapshots.

use std::path::Path;

use crate::checkpoint::{base_files, PPO_FILES};
use crate::snapshot::{seed_snapshot, SNAPSHOT_TASKS};

/// (file name, bytes) seeds of one target.
pub type Seeds = Vec<(String, Vec<u8>)>;

fn read_dir_files(dir: &Path, ext: &str) -> std::io::Result<Seeds> {
    let mut out = Vec::new();
    for entry in std::fs::read_dir(dir)? {
        let path = entry?.path();
        if path.extension().is_some_and(|e| e == ext) {
            let name =
                path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
            out.push((name, std::fs::read(&path)?));
        }
    }
    out.sort();
    Ok(out)
}

/// A committed run folder as one results input (`run.json \0 eval.jsonl \0 train.jsonl`),
/// its training log cut to its first lines.
fn run_input(dir: &Path) -> std::io::Result<Vec<u8>> {
    let mut out = std::fs::read(dir.join("run.json"))?;
    out.push(0);
    out.extend(std::fs::read(dir.join("eval.jsonl"))?);
    out.push(0);
    // Committed run records keep their phase log packed (xz, or gzip for older ones).
    let train = spp_benchmark::results::read_record_bytes(&dir.join("train.jsonl"))
        .map_err(|e| std::io::Error::other(e.to_string()))?;
    let train = String::from_utf8_lossy(&train);
    for line in train.lines().take(20) {
        out.extend(line.as_bytes());
        out.push(b'\n');
    }
    Ok(out)
}

/// Every target's seeds, `root` being the repository.
pub fn all(root: &Path) -> std::io::Result<Vec<(&'static str, Seeds)>> {
    let mut splits = Vec::new();
    for task in ["spp", "sawyer-peg", "objectnav"] {
        for (name, bytes) in read_dir_files(&root.join("splits").join(task), "toml")? {
            splits.push((format!("{task}-{name}"), bytes));
        }
    }
    let urdf = read_dir_files(&root.join("tasks/assets/robots"), "urdf")?;
    let agent = vec![
        ("defaults.toml".to_string(), b"gamma = 0.99\nlr = 0.0003\nhidden = 64\n".to_vec()),
        ("recurrent.toml".to_string(), b"recurrent = 32\nrollout = 64\n".to_vec()),
        ("two-policy.toml".to_string(), b"two_policy = true\nprompt_dim = 8\n".to_vec()),
    ];
    let mut measure = Vec::new();
    let mut line = String::new();
    for i in 0..120 {
        let x = (i as f32 * 0.37).sin();
        let end = if i % 40 == 39 { ", \"phase_end\": true" } else { "" };
        line.push_str(&format!("{{\"agent\": [{}]{end}}}\n", 3.0 + x));
    }
    measure.push(("walk.jsonl".to_string(), line.into_bytes()));
    let mut results = Vec::new();
    for run in ["spp-ppo-ours-std-s1", "sawyer-peg-ppo-fb-rl-gt-s1"] {
        let dir = root.join("docs/claims/runs").join(run);
        if dir.exists() {
            results.push((format!("{run}.bin"), run_input(&dir)?));
        }
    }
    let entries =
        read_dir_files(&root.join("leaderboard/entries"), "json")?.into_iter().take(6).collect();
    let snapshots = (0..SNAPSHOT_TASKS.len())
        .map(|i| (format!("{}.bin", SNAPSHOT_TASKS[i]), seed_snapshot(i, 5)))
        .collect();
    let ppo = PPO_FILES
        .iter()
        .enumerate()
        .map(|(i, name)| {
            let mut bytes = vec![i as u8];
            bytes.extend(&base_files()[*name]);
            (format!("{name}.bin"), bytes)
        })
        .collect();
    Ok(vec![
        ("split_toml", splits),
        ("urdf", urdf),
        ("agent_config", agent),
        ("measure_jsonl", measure),
        ("results_folder", results),
        ("leaderboard_entry", entries),
        ("task_snapshot", snapshots),
        ("ppo_checkpoint", ppo),
    ])
}
