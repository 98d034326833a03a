//! Which engine errors are the user's: one classification for every front
//! end (the command line's exit code 2 against 1, the Python package's
//! `InputError` against `SimulationError`).
//!
//! A user error is one the input explains: a file, a field, a name or a
//! value the engine refuses, a model that is not physically meaningful
//! (a mechanism, negative stiffness), a setting the model cannot be run
//! with (a step too coarse, a model too stiff for the nonlinear solver).
//! Everything else is an internal failure: a numerical method that failed
//! where it should not, a missing channel the engine itself should have
//! recorded, a panic caught in a worker.
//!
//! The engine's error types are classified variant by variant with
//! exhaustive matches, so a new variant does not compile until it is placed
//! here; nested engine errors are followed, and [`is_user_error`] also walks
//! the [`Error::source`] chain, so an engine error wrapped in a front end's
//! own error is still found.

use std::error::Error;

use crate::InputError;
use crate::comfort::ComfortError;
use crate::dsp::DspError;
use crate::loads::LoadsError;
use crate::measured::MeasuredError;
use crate::mobility::SearchError;
use crate::mobility::ride_limit::RideLimitError;
use crate::modal::ModalError;
use crate::sim::SimError;
use crate::statics::StaticError;
use crate::study::calibrate::{CalibrationError, TargetError};
use crate::study::course::CourseError;
use crate::study::design::batch::BatchError;
use crate::study::design::execute::ExecuteError;
use crate::study::design::parameters::ParameterError;
use crate::study::{StepError, StudyError};
use crate::transmissibility::TransmissibilityError;
use crate::vehicle::PathError;

/// Whether `e` or any error in its [`Error::source`] chain is the user's
/// error (see the module documentation for the definition).
pub fn is_user_error(e: &(dyn Error + 'static)) -> bool {
    let mut cause: Option<&(dyn Error + 'static)> = Some(e);
    while let Some(c) = cause {
        if is_users(c) {
            return true;
        }
        cause = c.source();
    }
    false
}

/// Whether this one error (its causes not followed, its nested engine
/// errors followed) is the user's. `false` for an error type the engine
/// does not define: a front end checks its own types beside this.
pub fn is_users(c: &(dyn Error + 'static)) -> bool {
    // Every input, path, parameter, course, comfort, DSP and loads error is
    // about a file, a name, a signal or a value the user gave.
    c.is::<InputError>()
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
            .is_some_and(transmissibility)
}

fn sim(e: &SimError) -> bool {
    match e {
        SimError::Static(s) => statics(s),
        SimError::Modal(m) => modal(m),
        // The solver's own answer for its leaf variants.
        SimError::BadSetting { .. }
        | SimError::StepTooCoarse { .. }
        | SimError::Incomplete { .. }
        | SimError::TooStiff { .. }
        | SimError::Linalg(_) => e.is_user_error(),
        // Only an output of the caller's stops a run: its own error, further
        // down the chain, says what went wrong.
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
        // A model with negative stiffness: the vehicle file's doing.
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
        // The evaluation's own error is further down the chain when it has one.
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
        // A plan too large, a design or search the study file's settings
        // make impossible, a journal of another plan: the study file's.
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
        // Pieces of a distributed study that do not fit together: the caller's.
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
        // A parameter path of a validated calibration file that cannot be
        // set, a failed solve: trackride's.
        CalibrationError::Path(_) | CalibrationError::Linalg(_) | CalibrationError::Solver(_) => {
            false
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, thiserror::Error)]
    #[error("wrapped")]
    struct Wrapper(#[source] Box<dyn Error + 'static>);

    #[test]
    fn input_errors_are_the_users_even_when_wrapped() {
        let e = InputError::Io {
            file: "v.toml".into(),
            message: "no such file".into(),
        };
        assert!(is_user_error(&e));
        let wrapped = Wrapper(Box::new(e));
        assert!(!is_users(&wrapped));
        assert!(is_user_error(&wrapped));
    }

    #[test]
    fn a_failed_eigen_solve_is_internal() {
        let e = ModalError::Linalg(crate::linalg::LinalgError::NoConvergence);
        assert!(!is_user_error(&e));
        let e = StudyError::Modal(e);
        assert!(!is_user_error(&e));
    }

    #[test]
    fn a_mechanism_is_the_users() {
        let e = StudyError::Statics(StaticError::Mechanism {
            mode: "hull pitch".into(),
            frequency_hz: 0.0,
        });
        assert!(is_user_error(&e));
    }
}
