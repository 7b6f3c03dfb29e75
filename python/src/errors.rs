//! Rust errors as Python exceptions: bad requests are `ValueError`, file problems `OSError`,
//! simulator failures `RuntimeError`, each with the Rust message (which names the bad value
//! and the accepted ones).

use pyo3::exceptions::{PyOSError, PyRuntimeError, PyValueError};
use pyo3::PyErr;
use spp_benchmark::harness::HarnessError;
use spp_benchmark::results::ResultsError;
use spp_benchmark::{AgentError, TaskError};
use spp_runner::RunnerError;

/// A Python exception raised in a callback Rust called (a policy, an agent's `save` or
/// `load`), carried through the Rust error path as itself (no side channel).
#[derive(Debug)]
pub struct Raised {
    /// What raised it (`the agent's \`save\``, `the Python policy`).
    pub context: String,
    /// The exception.
    pub error: PyErr,
}

impl std::fmt::Display for Raised {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} raised: {}", self.context, self.error)
    }
}

impl std::error::Error for Raised {}

/// `error`, raised by `context`, as an agent error that keeps it.
pub fn raised(context: impl Into<String>, error: PyErr) -> AgentError {
    AgentError::External(Box::new(Raised { context: context.into(), error }))
}

/// The Python exception inside an agent error made by [`raised`], or the error back.
fn unwrap_raised(e: AgentError) -> Result<PyErr, AgentError> {
    match e {
        AgentError::External(b) => match b.downcast::<Raised>() {
            Ok(r) => Ok(r.error),
            Err(b) => Err(AgentError::External(b)),
        },
        other => Err(other),
    }
}

/// A harness error as the Python exception a user can act on (a Python exception that
/// crossed Rust comes back as itself).
pub fn harness(e: HarnessError) -> PyErr {
    let e = match e {
        HarnessError::Agent(a) => match unwrap_raised(a) {
            Ok(py_err) => return py_err,
            Err(a) => HarnessError::Agent(a),
        },
        other => other,
    };
    match &e {
        HarnessError::InvalidAction { .. }
        | HarnessError::ActionCount { .. }
        | HarnessError::Config(_)
        | HarnessError::Regime(_) => PyValueError::new_err(e.to_string()),
        HarnessError::Task {
            error: TaskError::Config(_) | TaskError::InvalidAction(_), ..
        } => PyValueError::new_err(e.to_string()),
        HarnessError::Results(_) | HarnessError::Checkpoint { .. } => {
            PyOSError::new_err(e.to_string())
        }
        _ => PyRuntimeError::new_err(e.to_string()),
    }
}

/// A result-file error.
pub fn results(e: ResultsError) -> PyErr {
    match &e {
        ResultsError::Io { .. } => PyOSError::new_err(e.to_string()),
        _ => PyValueError::new_err(e.to_string()),
    }
}

pyo3::create_exception!(
    _native,
    RunInterrupted,
    PyRuntimeError,
    "A run stopped at its test hook `interrupt_at_step`; args: (message, env steps, run folder)."
);

/// A runner error: unknown names and bad settings are `ValueError`; training and result-file
/// errors as [`harness`] and [`results`] map them.
pub fn runner(e: RunnerError) -> PyErr {
    let e = match e {
        RunnerError::Agent(a) => match unwrap_raised(a) {
            Ok(py_err) => return py_err,
            Err(a) => RunnerError::Agent(a),
        },
        other => other,
    };
    match e {
        RunnerError::Harness(h) => harness(h),
        RunnerError::Results(r) => results(r),
        e @ RunnerError::Task { error: TaskError::Config(_), .. } => {
            PyValueError::new_err(e.to_string())
        }
        e @ RunnerError::Task { .. } => PyRuntimeError::new_err(e.to_string()),
        other => PyValueError::new_err(other.to_string()),
    }
}

/// A task that could not be built.
pub fn task(e: TaskError) -> PyErr {
    match &e {
        TaskError::Config(_) => PyValueError::new_err(e.to_string()),
        _ => PyRuntimeError::new_err(e.to_string()),
    }
}

/// An output path a writer refuses: `FileExistsError` for what is there and may not be
/// replaced, `OSError` when it could not be inspected, `ValueError` for a protected folder.
pub fn guard(e: spp_benchmark::results::guard::GuardError) -> PyErr {
    use spp_benchmark::results::guard::GuardError as G;
    match &e {
        G::Io { .. } => PyOSError::new_err(e.to_string()),
        G::Protected { .. } => PyValueError::new_err(e.to_string()),
        _ => pyo3::exceptions::PyFileExistsError::new_err(e.to_string()),
    }
}

/// A `ValueError` with `message`.
pub fn value(message: impl Into<String>) -> PyErr {
    PyValueError::new_err(message.into())
}
