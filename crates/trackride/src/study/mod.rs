//! The paper study in the engine: everything `trackride report` shows,
//! computed without the CLI, as `Serialize` results.
//!
//! - [`Study::compute`] reruns the study of Gagneza & Chandramohan (2018):
//!   static and modal analyses, the six 60 s runs (linear, nonlinear and the
//!   undelayed diagnostic over the sine and APG courses) and the frequency
//!   responses ([`frf`]), with the output step of [`Steps::choose`].
//! - The matching of the model to the paper's tables: [`match_table4`]
//!   (Table 4 modes), [`table6`] (weighbridge loads), [`location_channel`]
//!   (rows of Tables 7 and 9), [`Run::lift_off_share`].
//! - [`differences`]: the evidence for every difference from the paper,
//!   one function per difference.
//! - Beyond the paper: [`comfort`] (ISO 2631-1 and absorbed power at the
//!   seat) and [`ride_limit`] (the ride-limiting speed over ISO 8608 roads).
//! - Inputs of the study's commands: [`course::load_course`] (an embedded
//!   course or a course file), [`measured::load_and_compare`] (a
//!   measurement set against its simulation), [`spectra::dominant_frequency`],
//!   [`vehicle_warnings`].

pub mod budget;
pub mod calibrate;
pub mod comfort;
pub mod course;
pub mod design;
pub mod differences;
pub mod frf;
pub mod measured;
mod paper_study;
pub mod ride_limit;
mod run;
pub mod spectra;
mod steps;
mod table1;
mod table4;
mod tracks;

use thiserror::Error;

use crate::comfort::ComfortError;
use crate::dsp::DspError;
use crate::loads::LoadsError;
use crate::mobility::RideLimitError;
use crate::modal::ModalError;
use crate::physical::{self, Severity};
use crate::sim::SimError;
use crate::statics::StaticError;
use crate::transmissibility::TransmissibilityError;
use crate::vehicle::Vehicle;

pub use budget::{Estimate, recorded_channels};
pub use frf::{FrfCurve, FrfPath};
pub use paper_study::{Progress, Stage, Study, Timing};
pub use run::{DURATION_S, Run, RunKind};
pub use steps::{DT_S, StepError, Steps, check_step};
pub use table1::{suspension_types, table1_row};
pub use table4::{DEGENERATE_REL_GAP, MEMBER_FRACTION, Table4Match, match_table4, table6};
pub use tracks::{
    Excitation, ExcitationBasis, TrackKey, TrackStudy, location_channel, station_channel,
};

/// Bytes in a GiB.
const GIB: f64 = (1u64 << 30) as f64;

/// Errors of the study.
#[derive(Debug, Error)]
pub enum StudyError {
    /// The speed is not positive and finite.
    #[error("speed {speed_kmh} km/h: must be positive")]
    Speed {
        /// The speed given, km/h.
        speed_kmh: f64,
    },
    /// An embedded course the study needs is missing.
    #[error("embedded course {0} is missing")]
    MissingCourse(&'static str),
    /// The step of the simulations is refused.
    #[error(transparent)]
    Step(#[from] StepError),
    /// No static equilibrium.
    #[error(transparent)]
    Statics(#[from] StaticError),
    /// The modal analysis failed.
    #[error(transparent)]
    Modal(#[from] ModalError),
    /// A simulation failed.
    #[error(transparent)]
    Sim(#[from] SimError),
    /// A signal-processing step failed.
    #[error(transparent)]
    Dsp(#[from] DspError),
    /// A frequency response failed.
    #[error(transparent)]
    Transmissibility(#[from] TransmissibilityError),
    /// A road-load estimate failed.
    #[error(transparent)]
    Loads(#[from] LoadsError),
    /// A comfort evaluation failed.
    #[error(transparent)]
    Comfort(#[from] ComfortError),
    /// The ride-limit study failed.
    #[error("ride-limit curve: {0}")]
    RideLimit(#[from] RideLimitError),
    /// A channel the study needs was not recorded.
    #[error("no channel {0}")]
    MissingChannel(String),
    /// One run of the study failed.
    #[error("{} over {course}: {source}", kind.name())]
    Run {
        /// Which run.
        kind: RunKind,
        /// Over which course.
        course: String,
        /// Why.
        source: Box<StudyError>,
    },
    /// A run over a track would record more samples than one run may
    /// ([`crate::sim::MAX_SAMPLES`]).
    #[error(
        "each {DURATION_S} s run at dt = {dt_s} s has {samples:.0} samples, above the limit of {}",
        crate::sim::MAX_SAMPLES
    )]
    TooManySamples {
        /// Output step of the runs, s.
        dt_s: f64,
        /// Samples of each run.
        samples: f64,
    },
    /// The runs over the tracks would need more memory than allowed
    /// ([`budget::check`]).
    #[error(
        "the {} runs of {DURATION_S} s at dt = {dt_s} s record {samples:.0} samples × {channels} channels each: about {:.1} GiB, above the budget of {:.1} GiB",
        budget::RUNS,
        bytes / GIB,
        max_bytes / GIB
    )]
    Memory {
        /// Output step of the runs, s.
        dt_s: f64,
        /// Samples of each run.
        samples: f64,
        /// Channels each run records.
        channels: usize,
        /// Estimated memory, bytes.
        bytes: f64,
        /// The budget, bytes.
        max_bytes: f64,
    },
    /// The Table 4 calibration failed.
    #[error("Table 4 calibration: {0}")]
    Calibration(Box<calibrate::CalibrationError>),
    /// A simulation thread panicked.
    #[error("a simulation thread panicked")]
    Panicked,
}

/// The messages of the physical checks' warnings on `v`
/// ([`physical::assess`], errors left out: a vehicle that loads has none).
///
/// # Errors
/// [`ModalError`] when the eigen-decomposition or the static solve fails.
pub fn vehicle_warnings(v: &Vehicle) -> Result<Vec<String>, ModalError> {
    Ok(physical::assess(v)?
        .into_iter()
        .filter(|f| f.severity == Severity::Warning)
        .map(|f| f.message)
        .collect())
}
