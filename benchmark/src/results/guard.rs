//! What a command may write over: the checks every writer of a user-given path makes first, so
//! that nothing it did not write is deleted or replaced.
//!
//! - A folder a command fills or replaces (`site`, `report`) must be missing, empty, or one the
//!   same command wrote before: it leaves a marker file [`MARKER`] naming itself and every
//!   top-level entry it wrote; a folder holding anything else (an entry the marker does not
//!   list, or no marker) is refused, naming the folder and what is in it. A folder an older
//!   version wrote, before markers, is recognised by its layout ([`legacy_layout`]).
//! - A regular file is never replaced by a folder; a file a command writes (`leaderboard
//!   --out`, recordings) is replaced only when it is one the command wrote (its caller decides
//!   by the file's contents), or never.
//! - `.`, `..`, `/`, the home folder and every ancestor of the current folder are refused as
//!   folders to replace: replacing one would take the caller's own files with it.

use std::fmt;
use std::fs;
use std::io;
use std::path::{Path, PathBuf};

use thiserror::Error;

/// The marker file a command leaves in each folder it writes (`site`, `report`): its first
/// line is `spp-bench <kind>`.
pub const MARKER: &str = ".spp-bench-output";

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

/// The top-level names a folder of `spp-bench <kind>` written before markers existed may hold
/// (`report`: its tables, index and plots; `site`: its pages and folders), with a check of
/// its index page, so such a folder is replaced and not refused.
pub fn legacy_layout(dir: &Path, kind: &str, names: &[String]) -> bool {
    let (index, heading) = match kind {
        "report" => ("index.md", "# spp-bench report"),
        "site" => ("index.html", "spp-bench"),
        _ => return false,
    };
    let allowed = |n: &str| match kind {
        "report" => {
            matches!(n, "index.md" | "table.md" | "table.csv")
                || ((n.starts_with("success_vs_") || n.starts_with("trace_"))
                    && (n.ends_with(".svg") || n.ends_with(".png")))
        }
        _ => {
            matches!(n, "assets" | "media" | "raw" | "runs" | "tasks" | "entries")
                || n.ends_with(".html")
        }
    };
    names.iter().all(|n| allowed(n))
        && fs::read_to_string(dir.join(index)).is_ok_and(|t| t.contains(heading))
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
    if let Some(listed) = marker(path).filter(|m| m.kind == kind).map(|m| m.entries) {
        let foreign: Vec<String> =
            names.iter().filter(|n| *n != MARKER && !listed.contains(n)).cloned().collect();
        if foreign.is_empty() {
            return Ok(FolderState::Ours);
        }
        names = foreign; // what the user put there since
    } else if legacy_layout(path, kind, &names) {
        return Ok(FolderState::Ours);
    }
    let total = names.len();
    names.truncate(LISTED);
    Err(GuardError::Foreign { path: path.to_path_buf(), kind, listing: Listing { names, total } })
}

/// What a marker file says: the command, and the top-level entries it wrote.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Marker {
    /// The command (`site`, `report`).
    pub kind: String,
    /// The top-level entries it wrote (`entry NAME` lines).
    pub entries: Vec<String>,
}

/// The marker in `dir`, if it has one.
pub fn marker(dir: &Path) -> Option<Marker> {
    let text = fs::read_to_string(dir.join(MARKER)).ok()?;
    let mut lines = text.lines();
    let kind = lines.next()?.strip_prefix("spp-bench ")?.to_string();
    let entries = lines.filter_map(|l| l.strip_prefix("entry ")).map(str::to_string).collect();
    Some(Marker { kind, entries })
}

/// The command named by the marker in `dir`, if it has one.
pub fn marker_kind(dir: &Path) -> Option<String> {
    marker(dir).map(|m| m.kind)
}

/// Writes the marker of `spp-bench <kind>` into `dir`: the command, the crate version and every
/// top-level entry `dir` holds now (what the command wrote).
pub fn write_marker(dir: &Path, kind: &str, version: &str) -> io::Result<()> {
    let mut names: Vec<String> = fs::read_dir(dir)?
        .map(|e| e.map(|e| e.file_name().to_string_lossy().into_owned()))
        .collect::<Result<_, _>>()?;
    names.retain(|n| n != MARKER);
    names.sort();
    let mut text = format!(
        "spp-bench {kind}\nversion {version}\n# Written by `spp-bench {kind}`, which replaces this \
         folder whole when asked to write here again, as long as it holds only these entries:\n"
    );
    for n in names {
        text.push_str(&format!("entry {n}\n"));
    }
    fs::write(dir.join(MARKER), text)
}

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

/// Checks that nothing is at `path` (a file a command creates and never replaces, such as a
/// recording): a folder or an existing file is refused.
pub fn check_new_file(path: &Path, kind: &'static str) -> Result<(), GuardError> {
    check_file(path, kind, |_| false)
}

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

#[cfg(test)]
mod tests {
    use super::*;

    fn build_ok(dir: &Path) -> Result<(), io::Error> {
        fs::write(dir.join("index.html"), "site")
    }

    #[test]
    fn a_folder_with_a_user_file_is_refused_and_left_as_it_was() {
        let tmp = tempfile::tempdir().unwrap();
        let out = tmp.path().join("mydocs");
        fs::create_dir(&out).unwrap();
        fs::write(out.join("thesis.tex"), "mine").unwrap();
        let e = replace_folder(&out, "site", "0", build_ok).unwrap_err().to_string();
        assert!(e.contains("thesis.tex") && e.contains("mydocs"), "{e}");
        assert_eq!(fs::read_to_string(out.join("thesis.tex")).unwrap(), "mine");
        assert_eq!(fs::read_dir(tmp.path()).unwrap().count(), 1, "no temporary folder left");
    }

    #[test]
    fn a_folder_it_wrote_is_replaced_whole_and_a_file_is_never_replaced() {
        let tmp = tempfile::tempdir().unwrap();
        let out = tmp.path().join("site");
        let two = |dir: &Path| -> Result<(), io::Error> {
            fs::write(dir.join("index.html"), "site")?;
            fs::write(dir.join("old-page.html"), "page")
        };
        replace_folder(&out, "site", "0", two).unwrap();
        assert_eq!(marker(&out).unwrap().entries, ["index.html", "old-page.html"]);
        replace_folder(&out, "site", "0", build_ok).unwrap();
        assert!(out.join("index.html").exists() && !out.join("old-page.html").exists());
        assert_eq!(marker_kind(&out).as_deref(), Some("site"));
        // an entry the user added since is not the command's: refused, and kept
        fs::write(out.join("notes.txt"), "mine").unwrap();
        let e = replace_folder(&out, "site", "0", build_ok).unwrap_err().to_string();
        assert!(e.contains("notes.txt"), "{e}");
        assert_eq!(fs::read_to_string(out.join("notes.txt")).unwrap(), "mine");
        fs::remove_file(out.join("notes.txt")).unwrap();
        // another command's folder is foreign
        let e = replace_folder(&out, "report", "0", build_ok).unwrap_err().to_string();
        assert!(e.contains("`spp-bench report` did not write"), "{e}");
        let file = tmp.path().join("afile");
        fs::write(&file, "mine").unwrap();
        let e = replace_folder(&file, "site", "0", build_ok).unwrap_err().to_string();
        assert!(e.contains("is a file"), "{e}");
        assert_eq!(fs::read_to_string(&file).unwrap(), "mine");
        assert_eq!(fs::read_dir(tmp.path()).unwrap().count(), 2, "no temporary folder left");
    }

    #[test]
    fn a_report_written_before_markers_is_recognised_by_its_layout() {
        let tmp = tempfile::tempdir().unwrap();
        let old = tmp.path().join("report");
        fs::create_dir(&old).unwrap();
        fs::write(old.join("index.md"), "# spp-bench report\n").unwrap();
        for f in ["table.md", "table.csv", "success_vs_resets_line-v1_far.png", "trace_r.svg"] {
            fs::write(old.join(f), "x").unwrap();
        }
        assert_eq!(check_folder(&old, "report").unwrap(), FolderState::Ours);
        assert!(check_folder(&old, "site").is_err(), "a report is not a site");
        fs::write(old.join("thesis.tex"), "mine").unwrap();
        assert!(check_folder(&old, "report").is_err(), "another file makes it foreign");
    }

    #[test]
    fn a_link_is_not_replaced_through() {
        let tmp = tempfile::tempdir().unwrap();
        let real = tmp.path().join("real");
        replace_folder(&real, "site", "0", build_ok).unwrap();
        let link = tmp.path().join("link");
        std::os::unix::fs::symlink(&real, &link).unwrap();
        let e = replace_folder(&link, "site", "0", build_ok).unwrap_err().to_string();
        assert!(e.contains("symbolic link"), "{e}");
        assert!(real.join("index.html").exists());
    }

    #[test]
    fn a_failed_build_changes_nothing() {
        let tmp = tempfile::tempdir().unwrap();
        let out = tmp.path().join("site");
        replace_folder(&out, "site", "0", build_ok).unwrap();
        let failed = replace_folder(&out, "site", "0", |_| Err::<(), _>("boom"));
        assert!(matches!(failed, Err(ReplaceError::Build("boom"))));
        assert!(out.join("index.html").exists());
        assert_eq!(fs::read_dir(tmp.path()).unwrap().count(), 1);
    }

    #[test]
    fn the_current_folder_its_ancestors_root_and_home_are_protected() {
        let cwd = std::env::current_dir().unwrap();
        for p in [Path::new("."), Path::new(".."), Path::new("/"), Path::new(""), &cwd] {
            assert!(
                matches!(check_folder(p, "site"), Err(GuardError::Protected { .. })),
                "{p:?} is not refused"
            );
        }
        let ancestor = cwd.parent().unwrap();
        assert!(matches!(check_not_protected(ancestor, "site"), Err(GuardError::Protected { .. })));
        assert!(check_not_protected(&cwd.join("new-site"), "site").is_ok());
        if let Some(home) = std::env::var_os("HOME") {
            assert!(check_not_protected(Path::new(&home), "site").is_err());
        }
    }

    #[test]
    fn a_file_is_replaced_only_when_its_writer_recognises_it() {
        let tmp = tempfile::tempdir().unwrap();
        let f = tmp.path().join("LEADERBOARD.md");
        assert!(check_file(&f, "leaderboard", |_| false).is_ok(), "a missing file");
        fs::write(&f, "<!-- spp-bench leaderboard -->\n").unwrap();
        assert!(check_file(&f, "leaderboard", |h| h.starts_with(b"<!-- spp-bench")).is_ok());
        fs::write(&f, "my notes").unwrap();
        let e = check_file(&f, "leaderboard", |h| h.starts_with(b"<!-- spp-bench")).unwrap_err();
        assert!(e.to_string().contains("LEADERBOARD.md exists"), "{e}");
        assert!(matches!(check_new_file(tmp.path(), "run"), Err(GuardError::IsAFolder { .. })));
    }
}
