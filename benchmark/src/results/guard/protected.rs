//! The folders no command replaces: `.`, `..`, `/`, the home folder and every ancestor of the
//! current folder, however the path spells them (symbolic links and `..` resolved).

use std::fs;
use std::io;
use std::path::{Path, PathBuf};

use super::GuardError;

/// Refuses `.`, `..`, `/`, the home folder and any ancestor of the current folder (the
/// current folder itself included) as a folder to replace.
pub fn check_not_protected(path: &Path, kind: &'static str) -> Result<(), GuardError> {
    let protected = |what| Err(GuardError::Protected { path: path.to_path_buf(), what, kind });
    if path.as_os_str().is_empty() {
        return protected("the current folder");
    }
    let Ok(resolved) = absolute_resolved(path) else { return Ok(()) };
    if resolved.parent().is_none() {
        return protected("the root folder");
    }
    if let Some(home) = std::env::var_os("HOME").map(PathBuf::from) {
        if fs::canonicalize(&home).is_ok_and(|h| h == resolved) {
            return protected("the home folder");
        }
    }
    if let Ok(cwd) = std::env::current_dir().and_then(fs::canonicalize) {
        if cwd == resolved {
            return protected("the current folder");
        }
        if cwd.starts_with(&resolved) {
            return protected("an ancestor of the current folder");
        }
    }
    Ok(())
}

/// `path` made absolute with symlinks and `..` resolved as far as it exists (a missing tail
/// is appended as given).
fn absolute_resolved(path: &Path) -> io::Result<PathBuf> {
    let abs = std::path::absolute(path)?;
    let mut existing = abs.as_path();
    let mut tail = Vec::new();
    loop {
        match fs::canonicalize(existing) {
            Ok(base) => {
                let mut out = base;
                for part in tail.iter().rev() {
                    out.push(part);
                }
                return Ok(normalise(&out));
            }
            Err(_) => {
                let Some(name) = existing.file_name() else { return Ok(normalise(&abs)) };
                tail.push(name.to_os_string());
                existing = existing.parent().unwrap_or(Path::new("/"));
            }
        }
    }
}

/// Removes `.` and resolves `..` lexically.
fn normalise(path: &Path) -> PathBuf {
    let mut out = PathBuf::new();
    for c in path.components() {
        match c {
            std::path::Component::ParentDir => {
                out.pop();
            }
            std::path::Component::CurDir => {}
            other => out.push(other),
        }
    }
    out
}
