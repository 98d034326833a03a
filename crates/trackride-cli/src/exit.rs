//! One exit-code convention: 2 for every user error (a bad option value, a
//! bad or refused file, an unknown name, an existing output, a refused
//! size, a model or setting the engine refuses), 1 only for internal
//! failures (a numerical method that failed, an unwritable disk).
//!
//! The engine's error types are classified here variant by variant, with
//! exhaustive matches: a new variant does not compile until it is placed.
//! Where the engine classifies its own variants ([`SimError::is_user_error`])
//! that answer is used, so there is one source of truth; the match here only
//! lists the variants and follows the nested errors.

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
use trackride::study::design::execute::ExecuteError;
use trackride::study::{StepError, StudyError};
use trackride::transmissibility::TransmissibilityError;

use crate::usage::UsageError;

/// Exit code for a user error.
pub const USER_ERROR: u8 = 2;
/// Exit code for an internal failure.
pub const INTERNAL_ERROR: u8 = 1;

fn sim(e: &SimError) -> bool {
    match e {
        SimError::Static(s) => statics(s),
        SimError::Modal(m) => modal(m),
        // The engine's own answer for its leaf variants.
        SimError::BadSetting { .. }
        | SimError::StepTooCoarse { .. }
        | SimError::Incomplete { .. }
        | SimError::TooStiff { .. }
        | SimError::Linalg(_) => e.is_user_error(),
        // The output's own error says what went wrong.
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
pub fn is_user_error(e: &anyhow::Error) -> bool {
    e.chain().any(|c| {
        c.is::<trackride::InputError>()
            || c.is::<UsageError>()
            || c.is::<clap::Error>()
            // Every comfort, DSP and loads error is about the signal or
            // the parameters the user gave.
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
            || c.downcast_ref::<CalibrationError>().is_some_and(calibration)
            || c.downcast_ref::<TransmissibilityError>()
                .is_some_and(transmissibility)
    })
}

/// The exit code for `e`.
pub fn code(e: &anyhow::Error) -> u8 {
    if is_user_error(e) {
        USER_ERROR
    } else {
        INTERNAL_ERROR
    }
}
