//! The checks themselves: what a path is now (missing, an empty folder, a folder this
//! command wrote, a file it wrote) and why it may not be written.

use std::fmt;
use std::fs;
use std::io;
use std::path::{Path, PathBuf};

use thiserror::Error;

use super::marker::{legacy_layout, marker, MARKER};
use super::protected::check_not_protected;

/// How many entries of a refused folder its error lists.
const LISTED: usize = 5;

/// Why a path may not be written.
#[derive(Debug, Error)]
pub enum GuardError {
    /// The folder holds files this command did not write.
    #[error(
        "{path} holds files `spp-bench {kind}` did not write ({listing}); nothing was changed: \
         give another path, an empty folder, or a folder an earlier `spp-bench {kind}` wrote"
    )]
    Foreign {
        /// The folder.
        path: PathBuf,
        /// The command (`site`, `report`).
        kind: &'static str,
        /// Its first entries, and how many there are.
        listing: Listing,
    },
    /// The path is a symbolic link (the folder it points to is not replaced through it).
    #[error("{path} is a symbolic link; `spp-bench {kind}` does not replace a folder through a link: give the folder's own path or another one")]
    Link {
        /// The path.
        path: PathBuf,
        /// The command.
        kind: &'static str,
    },
    /// The path is a regular file (or another non-folder) where a folder would go.
    #[error("{path} is a file, not a folder; `spp-bench {kind}` writes a folder there only where none is: give another path")]
    NotAFolder {
        /// The path.
        path: PathBuf,
        /// The command.
        kind: &'static str,
    },
    /// The path is a folder where a file would go.
    #[error("{path} is a folder; give a file path")]
    IsAFolder {
        /// The path.
        path: PathBuf,
    },
    /// A file exists that this command did not write.
    #[error("{path} exists and was not written by `spp-bench {kind}`; nothing was changed: give another path, or remove it first")]
    ForeignFile {
        /// The file.
        path: PathBuf,
        /// The command.
        kind: &'static str,
    },
    /// The folder is `.`, `..`, `/`, the home folder or an ancestor of the current folder.
    #[error("{path} is {what}; `spp-bench {kind}` replaces the folder it writes, so it refuses this one: give a new folder's path")]
    Protected {
        /// The path as given.
        path: PathBuf,
        /// What it is (`the current folder`, `an ancestor of the current folder`, ...).
        what: &'static str,
        /// The command.
        kind: &'static str,
    },
    /// The path could not be inspected.
    #[error("cannot inspect {path}: {error}")]
    Io {
        /// The path.
        path: PathBuf,
        /// The OS error.
        error: io::Error,
    },
}

/// The first entries of a folder and their count, for messages.
#[derive(Debug)]
pub struct Listing {
    names: Vec<String>,
    total: usize,
}

impl fmt::Display for Listing {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.names.join(", "))?;
        if self.total > self.names.len() {
            write!(f, " and {} more", self.total - self.names.len())?;
        }
        Ok(())
    }
}

/// What a folder to write is now.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FolderState {
    /// Nothing is there.
    Missing,
    /// An empty folder.
    Empty,
    /// A folder the same command wrote before (its marker says so, and lists every entry).
    Ours,
}

fn inspect(path: &Path) -> impl FnOnce(io::Error) -> GuardError + '_ {
    move |error| GuardError::Io { path: path.to_path_buf(), error }
}

/// Checks that `path` may be (re)written whole by `spp-bench <kind>`: missing, an empty
/// folder, or a folder with its marker; not a file, not a protected folder.
pub fn check_folder(path: &Path, kind: &'static str) -> Result<FolderState, GuardError> {
    check_not_protected(path, kind)?;
    let meta = match fs::symlink_metadata(path) {
        Ok(m) => m,
        Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(FolderState::Missing),
        Err(e) => return Err(inspect(path)(e)),
    };
    if meta.file_type().is_symlink() {
        return Err(GuardError::Link { path: path.to_path_buf(), kind });
    }
    if !meta.is_dir() {
        return Err(GuardError::NotAFolder { path: path.to_path_buf(), kind });
    }
    let mut names: Vec<String> = fs::read_dir(path)
        .map_err(inspect(path))?
        .map(|e| e.map(|e| e.file_name().to_string_lossy().into_owned()))
        .collect::<Result<_, _>>()
        .map_err(inspect(path))?;
    if names.is_empty() {
        return Ok(FolderState::Empty);
    }
    names.sort();
    // A marker that lists no entries (the first version of the marker) counts as none.
    let listed = marker(path).filter(|m| m.kind == kind && !m.entries.is_empty());
    if let Some(listed) = listed.map(|m| m.entries) {
        let foreign: Vec<String> =
            names.iter().filter(|n| *n != MARKER && !listed.contains(n)).cloned().collect();
        if foreign.is_empty() {
            return Ok(FolderState::Ours);
        }
        names = foreign; // what the user put there since
    } else if legacy_layout(
        path,
        kind,
        &names.iter().filter(|n| *n != MARKER).cloned().collect::<Vec<_>>(),
    ) {
        return Ok(FolderState::Ours);
    }
    let total = names.len();
    names.truncate(LISTED);
    Err(GuardError::Foreign { path: path.to_path_buf(), kind, listing: Listing { names, total } })
}

/// Checks that the file `path` may be written by `spp-bench <kind>`: missing, or a regular
/// file for which `ours` (given its first bytes) says the command wrote it.
pub fn check_file(
    path: &Path,
    kind: &'static str,
    ours: impl FnOnce(&[u8]) -> bool,
) -> Result<(), GuardError> {
    let meta = match fs::metadata(path) {
        Ok(m) => m,
        Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(()),
        Err(e) => return Err(inspect(path)(e)),
    };
    if meta.is_dir() {
        return Err(GuardError::IsAFolder { path: path.to_path_buf() });
    }
    let mut head = Vec::new();
    {
        use std::io::Read;
        let f = fs::File::open(path).map_err(inspect(path))?;
        f.take(4096).read_to_end(&mut head).map_err(inspect(path))?;
    }
    if ours(&head) {
        Ok(())
    } else {
        Err(GuardError::ForeignFile { path: path.to_path_buf(), kind })
    }
}
