//! What the site is built from ([`SiteInput`]), what it writes, and why it can fail.

use std::path::PathBuf;

use spp_benchmark::results::ResultsError;
use thiserror::Error;

use crate::board::BoardTasks;
use crate::entry::Entry;
use crate::LoadedRun;

/// Why the site could not be built.
#[derive(Debug, Error)]
pub enum SiteError {
    /// A file could not be written or moved.
    #[error("cannot {op} {path}: {error}")]
    Io {
        /// What was being done.
        op: &'static str,
        /// The path.
        path: PathBuf,
        /// The error.
        error: std::io::Error,
    },
    /// A run folder could not be read.
    #[error(transparent)]
    Results(#[from] ResultsError),
    /// The output folder may not be written.
    #[error(transparent)]
    Guard(#[from] spp_benchmark::results::guard::GuardError),
    /// Two runs or entries would get the same page.
    #[error("{0}")]
    Duplicate(String),
    /// The generated pages link to files the site does not hold (a generator bug).
    #[error("the generated site has broken links: {}", .0.join("; "))]
    BrokenLinks(Vec<String>),
}

/// A picture the site shows (a camera view or an animated strip), made by the caller.
#[derive(Clone, Debug, PartialEq)]
pub struct Media {
    /// File name under `media/` (`spp-v2/train-wrist.png`).
    pub file: String,
    /// Alternative text.
    pub alt: String,
    /// The file's bytes (PNG or GIF).
    pub bytes: Vec<u8>,
}

/// One split of a task page.
#[derive(Clone, Debug, PartialEq)]
pub struct SplitInfo {
    /// Split name.
    pub name: String,
    /// `train` or `eval`.
    pub role: String,
    /// Evaluation episodes of the split.
    pub episodes: u32,
    /// One-line description.
    pub description: String,
    /// The prompt of evaluation task 0, if the task has prompts.
    pub prompt: Option<String>,
    /// The agent's camera views at the start of evaluation task 0.
    pub views: Vec<Media>,
    /// The scripted oracle solving evaluation task 0, animated.
    pub strip: Option<Media>,
    /// What the strip shows (`oracle succeeded in 87 steps`).
    pub strip_caption: String,
}

/// A task page: what the task is, its protocol and its splits.
#[derive(Clone, Debug, PartialEq)]
pub struct TaskInfo {
    /// Task ID with version (`spp-v2`).
    pub id: String,
    /// Task name (`spp`).
    pub name: String,
    /// Description.
    pub description: String,
    /// Protocol facts, in order (`training envs K` = `16`, ...).
    pub protocol: Vec<(String, String)>,
    /// The splits.
    pub splits: Vec<SplitInfo>,
}

/// A run folder and its records.
#[derive(Clone, Debug)]
pub struct SiteRun {
    /// Where the folder is (shown, and its records copied from).
    pub dir: PathBuf,
    /// Its records.
    pub loaded: LoadedRun,
}

/// Everything the site shows.
#[derive(Clone, Debug, Default)]
pub struct SiteInput {
    /// Leaderboard entries (checked).
    pub entries: Vec<Entry>,
    /// Run folders.
    pub runs: Vec<SiteRun>,
    /// Task pages.
    pub tasks: Vec<TaskInfo>,
    /// The registered tasks in the board's order (current versions, tutorials).
    pub board_tasks: BoardTasks,
    /// The generator's spp-bench version.
    pub crate_version: String,
}

/// What [`write_site`] wrote: every file with its size in bytes.
#[derive(Clone, Debug, PartialEq)]
pub struct WrittenSite {
    /// Files relative to the site root, sorted, with sizes.
    pub files: Vec<(PathBuf, u64)>,
}

/// A page of the site: its path relative to the root and its HTML.
pub(crate) struct Page {
    /// Path relative to the site root.
    pub path: String,
    /// The page's HTML.
    pub html: String,
}
