//! Engine errors as Python exceptions: `trackride.InputError` (a
//! `ValueError`) for the user's error, `trackride.SimulationError` for the
//! rest, with the message the command-line tool prints for the same input
//! (the error and its causes joined by `: `, a cause left out when the
//! message before it already says it).
//!
//! The classification is the engine's ([`trackride::user_error`]), the
//! one the command-line tool's exit codes follow (2 for a user error, 1 for
//! an internal failure).

use std::error::Error;
use std::panic::{AssertUnwindSafe, catch_unwind};

use pyo3::create_exception;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;

create_exception!(
    trackride,
    InputError,
    PyValueError,
    "A bad input: a file, a field, a name or a value the engine refuses. The message is the one the `trackride` command prints (file:line:column: field: reason for a file)."
);
create_exception!(
    trackride,
    SimulationError,
    PyRuntimeError,
    "A failure inside the engine that is not the input's fault (a numerical method that failed, an internal error)."
);

/// Whether `e` (anywhere in its chain) is the user's error.
pub fn is_user_error(e: &(dyn Error + 'static)) -> bool {
    trackride::user_error::is_user_error(e)
}

/// The error and its causes joined by `: `, each cause left out when the
/// message before it already says it (as the command-line tool prints it).
pub fn message(e: &(dyn Error + 'static)) -> String {
    let mut out = String::new();
    let mut previous = String::new();
    let mut cause: Option<&(dyn Error + 'static)> = Some(e);
    while let Some(c) = cause {
        let text = c.to_string();
        if previous.is_empty() || !previous.contains(&text) {
            if !out.is_empty() {
                out.push_str(": ");
            }
            out.push_str(&text);
            previous = text;
        }
        cause = c.source();
    }
    out
}

/// The Python exception for engine error `e`.
pub fn to_py<E: Error + 'static>(e: E) -> PyErr {
    let text = message(&e);
    if is_user_error(&e) {
        InputError::new_err(text)
    } else {
        SimulationError::new_err(text)
    }
}

/// An `InputError` with `text` (an argument the Python call got wrong).
pub fn input(text: impl Into<String>) -> PyErr {
    InputError::new_err(text.into())
}

/// Run `f` with the interpreter released (other Python threads run
/// meanwhile), a panic inside it turned into a `SimulationError`.
pub fn detached<T, F>(py: Python<'_>, f: F) -> PyResult<T>
where
    T: Send,
    F: FnOnce() -> PyResult<T> + Send,
{
    py.detach(|| guarded(f))
}

/// Run `f`, a panic inside it turned into a `SimulationError`.
pub fn guarded<T, F>(f: F) -> PyResult<T>
where
    F: FnOnce() -> PyResult<T>,
{
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(r) => r,
        Err(payload) => {
            let what = payload
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown cause".into());
            Err(SimulationError::new_err(format!(
                "internal error in the trackride engine (a panic: {what}); please report it"
            )))
        }
    }
}
