//! Writes the seed corpus of every fuzz target into `fuzzing/fuzz/corpus/<target>/` from the
//! project's own files (split files, URDFs, result folders, leaderboard entries) and from real
//! task snapshots and PPO checkpoint files made on the spot:
//! `cargo run -p spp-fuzzing --bin seed-corpus -- fuzzing/fuzz/corpus`.

use std::path::{Path, PathBuf};

use spp_fuzzing::seeds;

fn main() -> std::io::Result<()> {
    let out: PathBuf =
        std::env::args().nth(1).unwrap_or_else(|| "fuzzing/fuzz/corpus".into()).into();
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    for (target, files) in seeds::all(&root)? {
        let dir = out.join(target);
        std::fs::create_dir_all(&dir)?;
        for (name, bytes) in &files {
            std::fs::write(dir.join(name), bytes)?;
        }
        println!("{target}: {} seeds", files.len());
    }
    Ok(())
}
