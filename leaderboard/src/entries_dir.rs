//! Reading a folder of leaderboard entries (`leaderboard/entries/*.json`), each checked: what
//! `spp-bench leaderboard` and `spp-bench site` both read, with the same errors.

use std::path::{Path, PathBuf};

use spp_benchmark::results::{read_json, ResultsError};
use thiserror::Error;

use crate::entry::Entry;

/// Why a folder of entries could not be read.
#[derive(Debug, Error)]
pub enum EntriesError {
    /// The folder could not be listed.
    #[error("cannot read the entries folder {path}: {error}")]
    Folder {
        /// The folder.
        path: PathBuf,
        /// The error.
        error: std::io::Error,
    },
    /// An entry file is not valid JSON of the entry format.
    #[error(transparent)]
    Read(#[from] ResultsError),
    /// An entry fails [`Entry::check`].
    #[error("{path}: {why}")]
    Invalid {
        /// The entry file.
        path: PathBuf,
        /// What is wrong.
        why: String,
    },
}

/// Every `*.json` entry in `dir`, in file-name order, each checked.
pub fn read_entries(dir: &Path) -> Result<Vec<Entry>, EntriesError> {
    let folder = |error| EntriesError::Folder { path: dir.to_path_buf(), error };
    let mut paths: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(folder)?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "json"))
        .collect();
    paths.sort();
    let mut entries = Vec::with_capacity(paths.len());
    for path in paths {
        let e: Entry = read_json(&path)?;
        e.check().map_err(|why| EntriesError::Invalid { path: path.clone(), why })?;
        entries.push(e);
    }
    Ok(entries)
}
