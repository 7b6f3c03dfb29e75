//! A checkpoint's `manifest.json`: the SHA-256 of every file in the checkpoint folder, written
//! last (after every file is synced to disk) and checked before anything is restored, so a
//! torn, truncated, edited or mixed-up checkpoint is refused instead of being half-loaded.

use std::collections::BTreeMap;
use std::fs;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

use crate::harness::HarnessError;
use crate::results::atomic::{sync_dir, sync_file};
use crate::results::write_json_atomic;

/// File name of the manifest inside a checkpoint folder.
pub const MANIFEST_FILE: &str = "manifest.json";

/// Relative path (with `/`) to the hex SHA-256 of its bytes.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
struct Manifest {
    files: BTreeMap<String, String>,
}

fn err(path: &Path, message: impl std::fmt::Display) -> HarnessError {
    HarnessError::Checkpoint { path: path.to_path_buf(), message: message.to_string() }
}

/// Files (relative path with `/`, full path) and sub-folders under a folder.
type Listing = (Vec<(String, PathBuf)>, Vec<PathBuf>);

/// Every file under `dir` (recursively, sorted), with its path relative to `dir`; the
/// manifest itself is left out. Sub-folders are returned second.
fn walk(dir: &Path) -> Result<Listing, HarnessError> {
    let mut files = Vec::new();
    let mut dirs = Vec::new();
    let mut stack = vec![(String::new(), dir.to_path_buf())];
    while let Some((prefix, d)) = stack.pop() {
        for entry in fs::read_dir(&d).map_err(|e| err(&d, e))? {
            let entry = entry.map_err(|e| err(&d, e))?;
            let path = entry.path();
            let name = entry.file_name().to_string_lossy().into_owned();
            let rel = if prefix.is_empty() { name } else { format!("{prefix}/{name}") };
            let kind = entry.file_type().map_err(|e| err(&path, e))?;
            if kind.is_dir() {
                dirs.push(path.clone());
                stack.push((rel, path));
            } else if rel != MANIFEST_FILE {
                files.push((rel, path));
            }
        }
    }
    files.sort();
    Ok((files, dirs))
}

fn digest(path: &Path) -> Result<String, HarnessError> {
    let bytes = fs::read(path).map_err(|e| err(path, e))?;
    Ok(format!("{:x}", Sha256::digest(&bytes)))
}

/// Syncs every file and folder under `dir` to disk and writes the manifest of their digests.
pub fn seal(dir: &Path) -> Result<(), HarnessError> {
    let (files, dirs) = walk(dir)?;
    let mut manifest = Manifest::default();
    for (rel, path) in files {
        sync_file(&path).map_err(|e| err(&path, e))?;
        manifest.files.insert(rel, digest(&path)?);
    }
    write_json_atomic(&dir.join(MANIFEST_FILE), &manifest).map_err(|e| err(dir, e.to_string()))?;
    for d in dirs.iter().chain(std::iter::once(&dir.to_path_buf())) {
        sync_dir(d).map_err(|e| err(d, e))?;
    }
    Ok(())
}

/// Checks that `dir` holds exactly the files its manifest lists, each with its digest.
pub fn verify(dir: &Path) -> Result<(), HarnessError> {
    let path = dir.join(MANIFEST_FILE);
    if !path.exists() && dir.join("harness.json").exists() {
        return Err(err(
            dir,
            format!(
                "has no {MANIFEST_FILE}: written by an older spp-bench (checkpoint format 1); \
                 resume the run with that build"
            ),
        ));
    }
    let text = fs::read_to_string(&path).map_err(|e| {
        err(dir, format!("no readable {MANIFEST_FILE} ({e}): not a complete checkpoint"))
    })?;
    let manifest: Manifest =
        serde_json::from_str(&text).map_err(|e| err(&path, format!("malformed manifest: {e}")))?;
    let (files, _) = walk(dir)?;
    for (rel, file) in &files {
        match manifest.files.get(rel) {
            None => return Err(err(file, "is not in the checkpoint's manifest")),
            Some(want) if *want != digest(file)? => {
                return Err(err(file, "differs from the digest its manifest recorded: corrupt"))
            }
            Some(_) => {}
        }
    }
    if let Some(missing) = manifest.files.keys().find(|k| !files.iter().any(|(rel, _)| rel == *k)) {
        return Err(err(dir, format!("`{missing}` is in the manifest but missing")));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sealed() -> tempfile::TempDir {
        let dir = tempfile::tempdir().unwrap();
        fs::create_dir_all(dir.path().join("agent")).unwrap();
        fs::write(dir.path().join("task-0.bin"), b"snapshot").unwrap();
        fs::write(dir.path().join("agent/ppo.json"), b"{}").unwrap();
        seal(dir.path()).unwrap();
        dir
    }

    #[test]
    fn a_sealed_folder_verifies_and_any_change_is_refused() {
        let dir = sealed();
        verify(dir.path()).unwrap();
        fs::write(dir.path().join("agent/ppo.json"), b"{ }").unwrap();
        assert!(verify(dir.path()).unwrap_err().to_string().contains("corrupt"));

        let dir = sealed();
        fs::remove_file(dir.path().join("task-0.bin")).unwrap();
        assert!(verify(dir.path()).unwrap_err().to_string().contains("missing"));

        let dir = sealed();
        fs::write(dir.path().join("agent/extra.bin"), b"x").unwrap();
        assert!(verify(dir.path()).unwrap_err().to_string().contains("not in the"));

        let dir = sealed();
        fs::remove_file(dir.path().join(MANIFEST_FILE)).unwrap();
        assert!(verify(dir.path()).unwrap_err().to_string().contains("not a complete"));
        // A checkpoint of the format before manifests: refused by name, never skipped silently.
        fs::write(dir.path().join("harness.json"), b"{}").unwrap();
        assert!(verify(dir.path()).unwrap_err().to_string().contains("older spp-bench"));
    }
}
