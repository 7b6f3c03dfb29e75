//! Writing a folder whole: built in a temporary sibling, marked, swapped in.

use std::fs;
use std::io;
use std::path::{Path, PathBuf};

use thiserror::Error;

use super::marker::{write_marker, MARKER};
use super::{check_folder, FolderState, GuardError};

/// Writes the folder `out` whole for `spp-bench <kind>`: checks it ([`check_folder`]), builds
/// the new contents with `build` in a temporary sibling folder, writes the marker, then swaps
/// it in (the previous folder, one this command wrote, is removed only after the swap). On any
/// error nothing at `out` has changed and the temporary folder is gone.
pub fn replace_folder<E>(
    out: &Path,
    kind: &'static str,
    version: &str,
    build: impl FnOnce(&Path) -> Result<(), E>,
) -> Result<(), ReplaceError<E>> {
    let state = check_folder(out, kind).map_err(ReplaceError::Guard)?;
    let parent = match out.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let io = |path: &Path, op: &'static str| {
        let path = path.to_path_buf();
        move |error| ReplaceError::Io { op, path, error }
    };
    fs::create_dir_all(&parent).map_err(io(&parent, "create"))?;
    let name = out.file_name().map_or("out".into(), |n| n.to_string_lossy().into_owned());
    let tmp = tempfile::Builder::new()
        .prefix(&format!(".{name}.tmp-"))
        .tempdir_in(&parent)
        .map_err(io(&parent, "create a temporary folder in"))?;
    build(tmp.path()).map_err(ReplaceError::Build)?;
    write_marker(tmp.path(), kind, version).map_err(io(&tmp.path().join(MARKER), "write"))?;
    let staged = tmp.keep();
    let cleanup = |e| {
        let _ = fs::remove_dir_all(&staged);
        e
    };
    if state == FolderState::Missing {
        fs::rename(&staged, out).map_err(io(out, "create")).map_err(cleanup)?;
        return Ok(());
    }
    if state == FolderState::Empty {
        // Removed only if still empty (a file written there since stays, and this fails).
        fs::remove_dir(out).map_err(io(out, "replace the empty folder")).map_err(cleanup)?;
        fs::rename(&staged, out).map_err(io(out, "create")).map_err(cleanup)?;
        return Ok(());
    }
    let old = tempfile::Builder::new()
        .prefix(&format!(".{name}.old-"))
        .tempdir_in(&parent)
        .map_err(io(&parent, "create a temporary folder in"))
        .map_err(cleanup)?
        .keep();
    fs::remove_dir(&old).map_err(io(&old, "remove")).map_err(cleanup)?;
    fs::rename(out, &old).map_err(io(out, "move aside")).map_err(cleanup)?;
    if let Err(e) = fs::rename(&staged, out) {
        if fs::rename(&old, out).is_err() {
            // Say where the previous folder is, rather than leave it hidden.
            let op = "replace (the previous folder is kept at the path that follows)";
            let _ = fs::remove_dir_all(&staged);
            return Err(ReplaceError::Io { op, path: old, error: e });
        }
        return Err(cleanup(io(out, "replace")(e)));
    }
    if let Err(e) = fs::remove_dir_all(&old) {
        // The new folder is in place; the old one is only left over.
        eprintln!("warning: could not remove the previous folder {}: {e}", old.display());
    }
    Ok(())
}

/// Why [`replace_folder`] failed.
#[derive(Debug, Error)]
pub enum ReplaceError<E> {
    /// The folder may not be written.
    #[error(transparent)]
    Guard(GuardError),
    /// Building the new contents failed.
    #[error(transparent)]
    Build(E),
    /// A file operation failed.
    #[error("cannot {op} {path}: {error}")]
    Io {
        /// The operation.
        op: &'static str,
        /// The path.
        path: PathBuf,
        /// The OS error.
        error: io::Error,
    },
}
