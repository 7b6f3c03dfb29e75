//! The errors of reading and writing result files (their own module, so the folder lock and
//! the run folder both use them without importing each other).

use std::io;
use std::path::{Path, PathBuf};

use thiserror::Error;

/// Errors reading or writing result files.
#[derive(Debug, Error)]
pub enum ResultsError {
    /// A file could not be read or written (the message is whole: the OS error is in it,
    /// not behind `source()`, so a printed chain says it once).
    #[error("cannot {op} {path}: {error}")]
    Io {
        /// What was being done (`read`, `write`, `create`, ...).
        op: &'static str,
        /// The file.
        path: PathBuf,
        /// The OS error.
        error: io::Error,
    },
    /// A record does not parse.
    #[error("{path}:{line}: malformed record: {message}")]
    Malformed {
        /// The file.
        path: PathBuf,
        /// 1-based line (1 for whole-file JSON).
        line: usize,
        /// The parser's message.
        message: String,
    },
    /// Records of another format or crate version.
    #[error("{path}: {message}")]
    Version {
        /// The file.
        path: PathBuf,
        /// What differs.
        message: String,
    },
    /// A record holds a number JSON cannot hold (NaN or infinite): nothing was written.
    #[error("{path}: refusing to write a record whose `{field}` is {value} (NaN or infinite numbers cannot be read back); the run stops at its last checkpoint")]
    NonFinite {
        /// The log.
        path: PathBuf,
        /// The field.
        field: String,
        /// Its value.
        value: f64,
    },
    /// The folder is not usable (missing, not a run, would be overwritten, inconsistent).
    #[error("{path}: {message}")]
    Folder {
        /// The folder.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
}

/// Wraps an I/O error with the operation and the path it happened on.
pub(crate) fn io_err<'p>(
    op: &'static str,
    path: &'p Path,
) -> impl FnOnce(io::Error) -> ResultsError + 'p {
    move |error| ResultsError::Io { op, path: path.to_path_buf(), error }
}
