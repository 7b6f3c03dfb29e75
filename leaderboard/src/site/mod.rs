//! The results as a static web site (`spp-bench site`): the leaderboard with sortable,
//! filterable tables, a page per entry and per run with hoverable curves, and a page per task
//! with the agent's view of each split. Plain HTML, CSS and a few lines of JavaScript, no
//! server and no network at view time.
//!
//! The site is written into a temporary folder beside `OUT`, its links checked, and only then
//! moved into place: a failed build leaves the previous site (or nothing), never half a site.

mod assets;
mod board_page;
mod chart;
mod curves;
mod entry_page;
mod html;
mod links;
mod run_page;
mod task_page;

use std::path::{Path, PathBuf};

use spp_benchmark::results::guard::{replace_folder, ReplaceError};
use spp_benchmark::results::ResultsError;
use thiserror::Error;

use crate::entry::Entry;
use crate::LoadedRun;

pub use crate::axis_ticks::thousands;
pub use links::broken_links;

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
    pub path: String,
    pub html: String,
}

/// The page of each run (`runs/<slug>.html`), unique per run.
pub(crate) fn run_slugs(runs: &[SiteRun]) -> Vec<String> {
    let mut slugs: Vec<String> = Vec::with_capacity(runs.len());
    for r in runs {
        let base = html::slug(&r.loaded.run.run_id);
        let mut slug = base.clone();
        let mut n = 2;
        while slugs.contains(&slug) {
            slug = format!("{base}-{n}");
            n += 1;
        }
        slugs.push(slug);
    }
    slugs
}

fn io<'p>(op: &'static str, path: &'p Path) -> impl FnOnce(std::io::Error) -> SiteError + 'p {
    move |error| SiteError::Io { op, path: path.to_path_buf(), error }
}

fn write_file(root: &Path, rel: &str, bytes: &[u8]) -> Result<(), SiteError> {
    let path = root.join(rel);
    if let Some(parent) = path.parent() {
        std::fs::create_dir_all(parent).map_err(io("create", parent))?;
    }
    std::fs::write(&path, bytes).map_err(io("write", &path))
}

/// Every page of the site, in a fixed order.
fn pages(input: &SiteInput) -> Result<Vec<Page>, SiteError> {
    let slugs = run_slugs(&input.runs);
    let mut names: Vec<&str> = Vec::new();
    for e in &input.entries {
        if names.contains(&e.name.as_str()) {
            return Err(SiteError::Duplicate(format!("entry name `{}` appears twice", e.name)));
        }
        names.push(&e.name);
    }
    let mut out = vec![board_page::page(input), run_page::index(input, &slugs)];
    out.extend(task_page::pages(input));
    for e in &input.entries {
        out.push(entry_page::page(e, input, &slugs));
    }
    for (r, slug) in input.runs.iter().zip(&slugs) {
        out.push(run_page::page(r, slug, input));
    }
    Ok(out)
}

/// Writes the site for `input` into `out` and returns its files. Records of the runs
/// (`run.json`, `eval.jsonl`) are copied under `raw/`. `out` must be missing, empty or a site
/// an earlier `spp-bench site` wrote (its marker file says so), which is then replaced whole;
/// anything else (a folder with other files, a file, `.`, an ancestor of the current folder,
/// a folder holding one of the runs) is refused with nothing changed.
pub fn write_site(input: &SiteInput, out: &Path) -> Result<WrittenSite, SiteError> {
    if let Ok(resolved) = std::fs::canonicalize(out) {
        for r in &input.runs {
            if std::fs::canonicalize(&r.dir).is_ok_and(|d| d.starts_with(&resolved)) {
                return Err(SiteError::Duplicate(format!(
                    "{} holds the run {} that the site shows; writing the site there would \
                     replace it: give another path",
                    out.display(),
                    r.dir.display()
                )));
            }
        }
    }
    replace_folder(out, "site", env!("CARGO_PKG_VERSION"), |tmp| build_into(input, tmp)).map_err(
        |e| match e {
            ReplaceError::Guard(g) => SiteError::Guard(g),
            ReplaceError::Build(b) => b,
            ReplaceError::Io { op, path, error } => SiteError::Io { op, path, error },
        },
    )?;
    let mut files = Vec::new();
    list_files(out, out, &mut files)?;
    files.sort();
    Ok(WrittenSite { files })
}

fn build_into(input: &SiteInput, root: &Path) -> Result<(), SiteError> {
    for page in pages(input)? {
        write_file(root, &page.path, page.html.as_bytes())?;
    }
    write_file(root, "assets/site.css", assets::CSS.as_bytes())?;
    write_file(root, "assets/site.js", assets::JS.as_bytes())?;
    for task in &input.tasks {
        for split in &task.splits {
            for m in split.views.iter().chain(&split.strip) {
                write_file(root, &format!("media/{}", m.file), &m.bytes)?;
            }
        }
    }
    let slugs = run_slugs(&input.runs);
    for (r, slug) in input.runs.iter().zip(&slugs) {
        for file in [spp_benchmark::results::names::RUN, spp_benchmark::results::names::EVAL] {
            let bytes = spp_benchmark::results::read_record_bytes(&r.dir.join(file))?;
            write_file(root, &format!("raw/{slug}/{file}"), &bytes)?;
        }
    }
    let broken = broken_links(root).map_err(io("check the links of", root))?;
    if !broken.is_empty() {
        return Err(SiteError::BrokenLinks(broken));
    }
    Ok(())
}

fn list_files(root: &Path, dir: &Path, out: &mut Vec<(PathBuf, u64)>) -> Result<(), SiteError> {
    for e in std::fs::read_dir(dir).map_err(io("list", dir))? {
        let e = e.map_err(io("list", dir))?;
        let path = e.path();
        if path.is_dir() {
            list_files(root, &path, out)?;
        } else {
            let size = e.metadata().map_err(io("inspect", &path))?.len();
            out.push((path.strip_prefix(root).unwrap_or(&path).to_path_buf(), size));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests;
