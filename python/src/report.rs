//! `spp-bench report` from Python: the same report folder (plots, tables, index.md).

use std::path::PathBuf;

use pyo3::prelude::*;
use spp_leaderboard::report_files::{write_report as write, ReportError};

use crate::errors;

/// Writes the report of the run folders `runs` (or folders of run folders) into `out`;
/// returns the path of its `index.md`. Raises `ValueError` for paths that hold no runs or
/// runs without evaluations, `OSError` for files that cannot be read or written.
#[pyfunction]
pub fn write_report(py: Python<'_>, runs: Vec<PathBuf>, out: PathBuf) -> PyResult<String> {
    let written = py.detach(|| write(&runs, &out, spp_runner::CRATE_VERSION));
    match written {
        Ok(w) => Ok(w.index.display().to_string()),
        Err(ReportError::Results(e)) => Err(errors::results(e)),
        Err(ReportError::Guard(e)) => Err(errors::guard(e)),
        Err(e) => Err(errors::value(e.to_string())),
    }
}
