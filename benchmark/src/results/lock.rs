//! The exclusive lock of a run folder: `<run>/.lock` holds the writing process's pid while a
//! run writes the folder. A second writer (another process, or a second writer in this one) is
//! refused with the holder's pid; a lock whose process no longer runs (it was killed) is taken
//! over, so a crashed run can be resumed.

use std::fs::{self, OpenOptions};
use std::io::{self, Write};
use std::path::{Path, PathBuf};

use super::error::ResultsError;

/// Name of the lock file inside a run folder.
pub const LOCK: &str = ".lock";

/// A held lock; dropping it removes the lock file.
#[derive(Debug)]
pub struct RunLock {
    path: PathBuf,
}

impl RunLock {
    /// Takes the lock of the run folder `root` (which must exist).
    pub fn acquire(root: &Path) -> Result<Self, ResultsError> {
        let path = root.join(LOCK);
        let io_err =
            |error: io::Error| ResultsError::Io { op: "take the lock", path: path.clone(), error };
        for _ in 0..3 {
            match OpenOptions::new().write(true).create_new(true).open(&path) {
                Ok(mut f) => {
                    write!(f, "{}", std::process::id()).map_err(io_err)?;
                    f.sync_all().map_err(io_err)?;
                    return Ok(Self { path });
                }
                Err(e) if e.kind() == io::ErrorKind::AlreadyExists => {
                    let holder = fs::read_to_string(&path).ok();
                    match holder.as_deref().map(str::trim).and_then(|t| t.parse::<u32>().ok()) {
                        Some(pid) if process_runs(pid) => {
                            return Err(ResultsError::Folder {
                                path: root.to_path_buf(),
                                message: format!(
                                    "is being written by process {pid} (lock file {LOCK}); wait \
                                     for it to finish or stop it (a lock whose process is gone \
                                     is taken over)"
                                ),
                            });
                        }
                        // A lock of a process that is gone, or one cut short while written.
                        _ => match fs::remove_file(&path) {
                            Ok(()) => {}
                            Err(e) if e.kind() == io::ErrorKind::NotFound => {}
                            Err(e) => return Err(io_err(e)),
                        },
                    }
                }
                Err(e) => return Err(io_err(e)),
            }
        }
        Err(ResultsError::Folder {
            path: root.to_path_buf(),
            message: format!("its lock file {LOCK} is contended; try again"),
        })
    }
}

impl Drop for RunLock {
    fn drop(&mut self) {
        let _ = fs::remove_file(&self.path);
    }
}

/// Whether process `pid` runs: this process always does; elsewhere `/proc/<pid>` tells on
/// Linux, and where there is no `/proc` every holder is taken to run (remove a stale lock by
/// hand there).
fn process_runs(pid: u32) -> bool {
    if pid == std::process::id() {
        return true;
    }
    let proc = Path::new("/proc");
    !proc.join("self").exists() || proc.join(pid.to_string()).exists()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_second_writer_is_refused_and_the_lock_goes_with_the_first() {
        let dir = tempfile::tempdir().unwrap();
        let first = RunLock::acquire(dir.path()).unwrap();
        let err = RunLock::acquire(dir.path()).unwrap_err().to_string();
        assert!(err.contains(&format!("process {}", std::process::id())), "{err}");
        drop(first);
        assert!(!dir.path().join(LOCK).exists());
        let _again = RunLock::acquire(dir.path()).unwrap();
    }

    #[test]
    fn a_lock_left_by_a_process_that_is_gone_is_taken_over() {
        let dir = tempfile::tempdir().unwrap();
        // A child that has exited (and been reaped) no longer runs.
        let mut child = std::process::Command::new("true").spawn().unwrap();
        let pid = child.id();
        child.wait().unwrap();
        fs::write(dir.path().join(LOCK), pid.to_string()).unwrap();
        let lock = RunLock::acquire(dir.path()).unwrap();
        assert_eq!(
            fs::read_to_string(dir.path().join(LOCK)).unwrap(),
            std::process::id().to_string()
        );
        drop(lock);
        // A torn lock file (no pid) is taken over too.
        fs::write(dir.path().join(LOCK), "").unwrap();
        assert!(RunLock::acquire(dir.path()).is_ok());
    }
}
