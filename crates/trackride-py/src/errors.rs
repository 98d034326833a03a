//! Engine errors as Python exceptions: `trackride.InputError` (a
//! `ValueError`) for the user's error, `trackride.SimulationError` for the
//! rest, with the message the command-line tool prints for the same input
//! (the error and its causes joined by `: `, a cause left out when the
//! message before it already says it).
//!
//! The classification follows the command-line tool's exit codes (exit 2
//! for a user error, 1 for an internal failure), variant by variant with
//! exhaustive matches, so a new engine variant does not compile until it
//! is placed here too.

use std::error::Error;
use std::panic::{AssertUnwindSafe, catch_unwind};

use pyo3::create_exception;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use trackride::comfort::ComfortError;
use trackride::dsp::DspError;
use trackride::loads::LoadsError;
use trackride::measured::MeasuredError;
use trackride::mobility::SearchError;
use trackride::mobility::ride_limit::RideLimitError;
use trackride::modal::ModalError;
use trackride::sim::SimError;
use trackride::statics::StaticError;
use trackride::study::calibrate::{CalibrationError, TargetError};
use trackride::study::course::CourseError;
use trackride::study::design::batch::BatchError;
use trackride::study::design::execute::ExecuteError;
use trackride::study::design::parameters::ParameterError;
use trackride::study::{StepError, StudyError};
use trackride::transmissibility::TransmissibilityError;
use trackride::vehicle::PathError;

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

fn sim(e: &SimError) -> bool {
    match e {
        SimError::Static(s) => statics(s),
        SimError::Modal(m) => modal(m),
        SimError::BadSetting { .. }
        | SimError::StepTooCoarse { .. }
        | SimError::Incomplete { .. }
        | SimError::TooStiff { .. }
        | SimError::Linalg(_) => e.is_user_error(),
        // Only a sink of the caller's stops a run; not the input's fault.
        SimError::Stopped { .. } => false,
    }
}

fn statics(e: &StaticError) -> bool {
    match e {
        StaticError::Mechanism { .. } => true,
        StaticError::Modal(m) => modal(m),
    }
}

fn modal(e: &ModalError) -> bool {
    match e {
        ModalError::Linalg(_) => false,
        ModalError::NotPositiveSemiDefinite { .. } => true,
    }
}

fn ride_limit(e: &RideLimitError) -> bool {
    match e {
        RideLimitError::BadSetting { .. }
        | RideLimitError::TooManySamples { .. }
        | RideLimitError::TooMuchWork { .. } => true,
        RideLimitError::Sim(s) => sim(s),
        RideLimitError::Search { source, .. } => search(source),
        RideLimitError::MissingChannel(_) => false,
    }
}

fn search(e: &SearchError) -> bool {
    match e {
        SearchError::BadRange(_) => true,
        SearchError::Evaluation { .. } => false,
    }
}

fn measured(e: &MeasuredError) -> bool {
    match e {
        MeasuredError::Input(_) | MeasuredError::Dsp { .. } | MeasuredError::Alignment(_) => true,
        MeasuredError::Sim(s) => sim(s),
    }
}

fn transmissibility(e: &TransmissibilityError) -> bool {
    match e {
        TransmissibilityError::UnknownOutput { .. }
        | TransmissibilityError::UnknownStation(_)
        | TransmissibilityError::MissingChannel(_)
        | TransmissibilityError::BadSetting(_) => true,
        TransmissibilityError::Solve { .. } => false,
    }
}

fn study(e: &StudyError) -> bool {
    match e {
        StudyError::Speed { .. }
        | StudyError::TooManySamples { .. }
        | StudyError::Memory { .. }
        | StudyError::Dsp(_)
        | StudyError::Loads(_)
        | StudyError::Comfort(_) => true,
        StudyError::Step(StepError::Modal(m)) | StudyError::Modal(m) => modal(m),
        StudyError::Step(StepError::FilterRate { .. } | StepError::TooCoarse { .. }) => true,
        StudyError::Statics(s) => statics(s),
        StudyError::Sim(s) => sim(s),
        StudyError::Transmissibility(t) => transmissibility(t),
        StudyError::RideLimit(r) => ride_limit(r),
        StudyError::Run { source, .. } => study(source),
        StudyError::Calibration(c) => calibration(c),
        StudyError::MissingCourse(_) | StudyError::MissingChannel(_) | StudyError::Panicked => {
            false
        }
    }
}

fn execute(e: &ExecuteError) -> bool {
    match e {
        ExecuteError::Sampling(_)
        | ExecuteError::Sensitivity(_)
        | ExecuteError::Optimize(_)
        | ExecuteError::Mismatch { .. } => true,
        ExecuteError::Threads { .. } => false,
    }
}

fn batch(e: &BatchError) -> bool {
    match e {
        BatchError::Execute(x) => execute(x),
        // Pieces that do not fit together: the caller's.
        BatchError::Missing { .. } | BatchError::Unexpected { .. } => true,
        BatchError::Evaluator(_) => false,
    }
}

fn calibration(e: &CalibrationError) -> bool {
    match e {
        CalibrationError::Input(_) => true,
        CalibrationError::Target(TargetError::Modal(m)) => modal(m),
        CalibrationError::Target(TargetError::Measured(m)) => measured(m),
        CalibrationError::Target(TargetError::Missing(_)) => true,
        CalibrationError::Path(_) | CalibrationError::Linalg(_) | CalibrationError::Solver(_) => {
            false
        }
    }
}

/// Whether `e` (anywhere in its chain) is the user's error.
pub fn is_user_error(e: &(dyn Error + 'static)) -> bool {
    let mut cause: Option<&(dyn Error + 'static)> = Some(e);
    while let Some(c) = cause {
        let user = c.is::<trackride::InputError>()
            || c.is::<PathError>()
            || c.is::<ParameterError>()
            || c.is::<CourseError>()
            || c.is::<ComfortError>()
            || c.is::<DspError>()
            || c.is::<LoadsError>()
            || c.downcast_ref::<SimError>().is_some_and(sim)
            || c.downcast_ref::<StaticError>().is_some_and(statics)
            || c.downcast_ref::<ModalError>().is_some_and(modal)
            || c.downcast_ref::<RideLimitError>().is_some_and(ride_limit)
            || c.downcast_ref::<SearchError>().is_some_and(search)
            || c.downcast_ref::<MeasuredError>().is_some_and(measured)
            || c.downcast_ref::<StudyError>().is_some_and(study)
            || c.downcast_ref::<ExecuteError>().is_some_and(execute)
            || c.downcast_ref::<BatchError>().is_some_and(batch)
            || c.downcast_ref::<CalibrationError>()
                .is_some_and(calibration)
            || c.downcast_ref::<TransmissibilityError>()
                .is_some_and(transmissibility);
        if user {
            return true;
        }
        cause = c.source();
    }
    false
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
