//! A run's folder `results/<run-id>/`: `run.json`, `train.jsonl`, `eval.jsonl`, `checkpoints/`.

use std::fs::{self, File, OpenOptions};
use std::io::{BufRead, Write};
use std::path::{Path, PathBuf};

use serde::de::DeserializeOwned;
use serde::Serialize;

pub use super::error::ResultsError;

use super::atomic::sync_dir;
use super::atomic::write_atomic;
use super::error::io_err;
use super::lock::RunLock;
use super::packed::open_record;
use super::records::{EvalRecord, NonFinite, PhaseRecord, RunRecord, RESULTS_SCHEMA_VERSION};

/// File names inside a run folder.
pub mod names {
    /// Settings, provenance, final counters.
    pub const RUN: &str = "run.json";
    /// One line per training phase.
    pub const TRAIN: &str = "train.jsonl";
    /// One line per checkpoint and split.
    pub const EVAL: &str = "eval.jsonl";
    /// The phase log summed up per checkpoint, with its SHA-256: a claim record of seed 2 or 3
    /// keeps it in place of the log (`scripts/summarize-log`, docs/claims.md).
    pub const TRAIN_SUMMARY: &str = "train-summary.json";
    /// Prefix of checkpoint folders `ckpt-<total steps>`.
    pub const CHECKPOINT_PREFIX: &str = "ckpt-";
}

/// Where the harness writes its records.
pub trait RunOutput {
    /// Appends one phase record.
    fn phase(&mut self, record: &PhaseRecord) -> Result<(), ResultsError>;
    /// Appends one evaluation record.
    fn eval(&mut self, record: &EvalRecord) -> Result<(), ResultsError>;
    /// Bytes written so far to (train, eval) logs, stored in checkpoints to cut them on resume.
    fn log_sizes(&self) -> (u64, u64);
    /// Folder for checkpoints, if this output keeps them.
    fn checkpoint_dir(&self) -> Option<PathBuf>;
    /// Puts every record written so far on disk (before a checkpoint that covers them).
    fn sync(&mut self) -> Result<(), ResultsError> {
        Ok(())
    }
    /// How many checkpoints to keep (the newest); `None` keeps all.
    fn keep_checkpoints(&self) -> Option<usize> {
        None
    }
}

/// Keeps records in memory (tests, benchmarks); no checkpoints.
#[derive(Debug, Default)]
pub struct MemoryOutput {
    /// Phase records (only when `keep_phases`).
    pub phases: Vec<PhaseRecord>,
    /// Evaluation records.
    pub evals: Vec<EvalRecord>,
    /// Whether to keep phase records (the harness benchmark turns it off).
    pub keep_phases: bool,
    /// Phase records seen, kept or not.
    pub phase_count: u64,
}

impl RunOutput for MemoryOutput {
    fn phase(&mut self, record: &PhaseRecord) -> Result<(), ResultsError> {
        self.phase_count += 1;
        if self.keep_phases {
            self.phases.push(record.clone());
        }
        Ok(())
    }
    fn eval(&mut self, record: &EvalRecord) -> Result<(), ResultsError> {
        self.evals.push(record.clone());
        Ok(())
    }
    fn log_sizes(&self) -> (u64, u64) {
        (self.phase_count, self.evals.len() as u64)
    }
    fn checkpoint_dir(&self) -> Option<PathBuf> {
        None
    }
}

struct JsonlAppender {
    path: PathBuf,
    file: File,
    bytes: u64,
    line: String,
}

impl JsonlAppender {
    fn open(path: PathBuf, truncate_to: Option<u64>) -> Result<Self, ResultsError> {
        let file = OpenOptions::new()
            .create(true)
            .append(true)
            .open(&path)
            .map_err(io_err("open", &path))?;
        let len = file.metadata().map_err(io_err("inspect", &path))?.len();
        let bytes = match truncate_to {
            Some(n) if n > len => {
                return Err(ResultsError::Folder {
                    path,
                    message: format!("log has {len} bytes, the checkpoint recorded {n}: corrupt"),
                })
            }
            Some(n) => {
                file.set_len(n).map_err(io_err("cut back", &path))?;
                n
            }
            None => len,
        };
        Ok(Self { path, file, bytes, line: String::new() })
    }

    /// Writes one whole line with one `write_all` and flushes it; a record with a NaN or
    /// infinite number is refused before anything is written.
    fn append<T: Serialize + NonFinite>(&mut self, record: &T) -> Result<(), ResultsError> {
        if let Some((field, value)) = record.non_finite() {
            return Err(ResultsError::NonFinite { path: self.path.clone(), field, value });
        }
        self.line = serde_json::to_string(record).expect("records always serialise");
        self.line.push('\n');
        self.file.write_all(self.line.as_bytes()).map_err(io_err("write", &self.path))?;
        self.file.flush().map_err(io_err("write", &self.path))?;
        self.bytes += self.line.len() as u64;
        Ok(())
    }

    fn sync(&self) -> Result<(), ResultsError> {
        self.file.sync_data().map_err(io_err("sync", &self.path))
    }
}

/// A run folder opened for writing (its lock held while the value lives).
pub struct RunDir {
    root: PathBuf,
    train: JsonlAppender,
    eval: JsonlAppender,
    keep_checkpoints: Option<usize>,
    _lock: RunLock,
}

impl RunDir {
    /// Creates a new run folder; refuses one that already holds a run, and one that holds
    /// other files (the records or checkpoints of a start that never wrote `run.json`).
    pub fn create(root: &Path) -> Result<Self, ResultsError> {
        if root.join(names::RUN).exists() {
            return Err(ResultsError::Folder {
                path: root.to_path_buf(),
                message: "already holds a run; use --resume to continue it or pick another --out"
                    .into(),
            });
        }
        if let Ok(entries) = fs::read_dir(root) {
            let mut left: Vec<String> = entries
                .filter_map(|e| e.ok())
                .map(|e| e.file_name().to_string_lossy().into())
                .collect();
            left.sort();
            if !left.is_empty() {
                return Err(ResultsError::Folder {
                    path: root.to_path_buf(),
                    message: format!(
                        "is not empty but holds no run.json ({}): files of a start that never \
                         recorded its settings; remove the folder or pick another --run-id",
                        left.join(", ")
                    ),
                });
            }
        }
        fs::create_dir_all(root).map_err(io_err("create", root))?;
        if let Some(parent) = root.parent().filter(|p| !p.as_os_str().is_empty()) {
            sync_dir(parent).map_err(io_err("sync", parent))?;
        }
        Self::open(root, None)
    }

    /// Opens an existing run folder to resume it, cutting the logs back to the checkpoint's sizes.
    pub fn resume(root: &Path, train_bytes: u64, eval_bytes: u64) -> Result<Self, ResultsError> {
        Self::open(root, Some((train_bytes, eval_bytes)))
    }

    fn open(root: &Path, cut: Option<(u64, u64)>) -> Result<Self, ResultsError> {
        let lock = RunLock::acquire(root)?;
        Ok(Self {
            _lock: lock,
            root: root.to_path_buf(),
            train: JsonlAppender::open(root.join(names::TRAIN), cut.map(|c| c.0))?,
            eval: JsonlAppender::open(root.join(names::EVAL), cut.map(|c| c.1))?,
            keep_checkpoints: None,
        })
    }

    /// Keeps only the newest `n` checkpoints (`None`: all), pruning after each new one.
    pub fn set_keep_checkpoints(&mut self, n: Option<usize>) {
        self.keep_checkpoints = n;
    }

    /// The folder.
    pub fn root(&self) -> &Path {
        &self.root
    }

    /// Writes `run.json` atomically.
    pub fn write_run(&self, record: &RunRecord) -> Result<(), ResultsError> {
        write_json_atomic(&self.root.join(names::RUN), record)
    }
}

impl RunOutput for RunDir {
    fn phase(&mut self, record: &PhaseRecord) -> Result<(), ResultsError> {
        self.train.append(record)
    }
    fn eval(&mut self, record: &EvalRecord) -> Result<(), ResultsError> {
        self.eval.append(record)
    }
    fn log_sizes(&self) -> (u64, u64) {
        (self.train.bytes, self.eval.bytes)
    }
    fn checkpoint_dir(&self) -> Option<PathBuf> {
        Some(self.root.clone())
    }
    fn sync(&mut self) -> Result<(), ResultsError> {
        self.train.sync()?;
        self.eval.sync()?;
        sync_dir(&self.root).map_err(io_err("sync", &self.root))
    }
    fn keep_checkpoints(&self) -> Option<usize> {
        self.keep_checkpoints
    }
}

/// Serialises `value` as pretty JSON and writes it atomically.
pub fn write_json_atomic<T: Serialize>(path: &Path, value: &T) -> Result<(), ResultsError> {
    let mut text = serde_json::to_string_pretty(value).expect("records always serialise");
    text.push('\n');
    write_atomic(path, text.as_bytes()).map_err(io_err("write", path))
}

/// Reads a whole-file JSON value.
pub fn read_json<T: DeserializeOwned>(path: &Path) -> Result<T, ResultsError> {
    let text = fs::read_to_string(path).map_err(io_err("read", path))?;
    serde_json::from_str(&text).map_err(|e| ResultsError::Malformed {
        path: path.to_path_buf(),
        line: e.line(),
        message: e.to_string(),
    })
}

/// Reads `run.json` of `root`, refusing another schema or crate version.
pub fn read_run(root: &Path, crate_version: &str) -> Result<RunRecord, ResultsError> {
    let path = root.join(names::RUN);
    if !path.exists() {
        return Err(ResultsError::Folder {
            path: root.to_path_buf(),
            message: "not a run folder (no run.json)".into(),
        });
    }
    let value: serde_json::Value = read_json(&path)?;
    let schema = value.get("schema_version").and_then(|v| v.as_u64());
    if schema != Some(u64::from(RESULTS_SCHEMA_VERSION)) {
        return Err(ResultsError::Version {
            path,
            message: format!(
                "result schema {schema:?}, this spp-bench reads schema {RESULTS_SCHEMA_VERSION}"
            ),
        });
    }
    let run: RunRecord = serde_json::from_value(value).map_err(|e| ResultsError::Malformed {
        path: path.clone(),
        line: 1,
        message: e.to_string(),
    })?;
    if run.provenance.crate_version != crate_version {
        return Err(ResultsError::Version {
            path,
            message: format!(
                "written by spp-bench {}, this is {crate_version}: results of another version are \
                 not comparable; start a new run",
                run.provenance.crate_version
            ),
        });
    }
    Ok(run)
}

/// Reads every line of a JSONL file, or of its packed copy (`<path>.xz` or `<path>.gz`,
/// [`open_record`]) when the file itself is absent; a bad line is an error with its number.
pub fn read_jsonl<T: DeserializeOwned>(path: &Path) -> Result<Vec<T>, ResultsError> {
    let reader = open_record(path)?;
    let mut out = Vec::new();
    for (i, line) in reader.lines().enumerate() {
        let line = line.map_err(io_err("read", path))?;
        if line.trim().is_empty() {
            continue;
        }
        out.push(serde_json::from_str(&line).map_err(|e| ResultsError::Malformed {
            path: path.to_path_buf(),
            line: i + 1,
            message: e.to_string(),
        })?);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn create_refuses_a_folder_that_holds_a_run() {
        let dir = tempfile::tempdir().unwrap();
        let _ = RunDir::create(dir.path()).unwrap();
        fs::write(dir.path().join(names::RUN), "{}").unwrap();
        let err = RunDir::create(dir.path()).err().unwrap();
        assert!(err.to_string().contains("already holds a run"), "{err}");
    }

    #[test]
    fn resume_cuts_logs_to_checkpoint_sizes_and_refuses_short_ones() {
        let dir = tempfile::tempdir().unwrap();
        fs::write(dir.path().join(names::TRAIN), "{\"a\":1}\n{\"a\":2}\n").unwrap();
        fs::write(dir.path().join(names::EVAL), "").unwrap();
        let d = RunDir::resume(dir.path(), 8, 0).unwrap();
        assert_eq!(d.log_sizes(), (8, 0));
        assert_eq!(fs::read_to_string(dir.path().join(names::TRAIN)).unwrap(), "{\"a\":1}\n");
        drop(d);
        let err = RunDir::resume(dir.path(), 100, 0).err().unwrap();
        assert!(err.to_string().contains("corrupt"), "{err}");
    }

    #[test]
    fn a_record_with_a_nan_or_infinite_number_is_refused_and_nothing_is_written() {
        let dir = tempfile::tempdir().unwrap();
        let mut d = RunDir::create(dir.path()).unwrap();
        let eval = EvalRecord {
            checkpoint: 1,
            total_steps: 10,
            total_resets: 1,
            split: "far".into(),
            episodes: 1,
            successes: 0,
            success_rate: 0.0,
            success_ci95: (0.0, 0.8),
            mean_return: f64::NAN,
            mean_length: 1.0,
            metrics: [("spl".to_string(), f64::INFINITY)].into(),
            episode_success: "0".into(),
            faults: 0,
        };
        let err = d.eval(&eval).unwrap_err().to_string();
        assert!(err.contains("`mean_return` is NaN"), "{err}");
        let eval = EvalRecord { mean_return: 0.0, ..eval };
        let err = d.eval(&eval).unwrap_err().to_string();
        assert!(err.contains("`metrics.spl` is inf"), "{err}");
        assert_eq!(fs::read(dir.path().join(names::EVAL)).unwrap(), b"", "nothing written");
        assert_eq!(d.log_sizes(), (0, 0));
    }

    #[test]
    fn malformed_jsonl_names_the_line() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("x.jsonl");
        fs::write(&p, "{\"a\":1}\nnot json\n").unwrap();
        let err = read_jsonl::<serde_json::Value>(&p).unwrap_err();
        assert!(err.to_string().contains("x.jsonl:2"), "{err}");
    }
}
