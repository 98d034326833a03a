//! The output step of the study's simulations: a given step checked against
//! the vehicle's highest mode and the absorbed-power filter, or the defaults
//! made finer when the highest mode needs it.

use serde::Serialize;
use thiserror::Error;

use crate::Model;
use crate::comfort::absorbed_power::MIN_SAMPLE_RATE_HZ;
use crate::mobility::ride_limit::DEFAULT_DT_S as RIDE_LIMIT_DEFAULT_DT_S;
use crate::modal::{ModalError, StepLimit};

/// Output step of the runs over the tracks, s, when the vehicle's highest
/// mode allows it (see [`Steps::choose`]).
pub const DT_S: f64 = 1e-3;

/// Why a step is refused.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum StepError {
    /// The modes needed for the step limit could not be computed.
    #[error(transparent)]
    Modal(#[from] ModalError),
    /// The step is too coarse for the absorbed-power filter.
    #[error(
        "{dt_s} s: the absorbed-power filter needs a sample rate of at least {min_rate_hz} Hz: the step must be at most {max_dt_s} s"
    )]
    FilterRate {
        /// The step refused, s.
        dt_s: f64,
        /// Lowest sample rate of the filter, Hz.
        min_rate_hz: f64,
        /// Largest step it admits, s.
        max_dt_s: f64,
    },
    /// The step does not resolve the highest mode.
    #[error(
        "{dt_s} s: too coarse for the vehicle's highest mode at {:.2} Hz: the step must be at most {:.3e} s",
        limit.f_max_hz,
        limit.dt_max_s
    )]
    TooCoarse {
        /// The step refused, s.
        dt_s: f64,
        /// The vehicle's step limit.
        limit: StepLimit,
    },
}

/// Check a step for a simulation whose seat signal goes through the
/// absorbed-power filter: `dt ≤ 1 / f_min` of the filter
/// ([`MIN_SAMPLE_RATE_HZ`]) and `dt ≤ dt_max` of the highest mode
/// ([`StepLimit::admits`]).
///
/// # Errors
/// [`StepError::FilterRate`] or [`StepError::TooCoarse`].
pub fn check_step(dt_s: f64, limit: &StepLimit) -> Result<(), StepError> {
    let max_dt_s = 1.0 / MIN_SAMPLE_RATE_HZ;
    if dt_s > max_dt_s {
        return Err(StepError::FilterRate {
            dt_s,
            min_rate_hz: MIN_SAMPLE_RATE_HZ,
            max_dt_s,
        });
    }
    if !limit.admits(dt_s) {
        return Err(StepError::TooCoarse {
            dt_s,
            limit: *limit,
        });
    }
    Ok(())
}

/// The output steps of the study's simulations.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Steps {
    /// Runs over the tracks, s.
    pub tracks_s: f64,
    /// Runs of the ride-limit curve, s.
    pub ride_limit_s: f64,
}

impl Steps {
    /// `dt_s` for every simulation when given (checked by [`check_step`]),
    /// else [`DT_S`] over the tracks and the ride-limit default
    /// ([`crate::mobility::ride_limit::DEFAULT_DT_S`]), each made finer by
    /// [`StepLimit::step`] when the highest mode needs it.
    ///
    /// # Errors
    /// [`StepError`] when the modes fail or the given step is refused.
    pub fn choose(model: &Model, dt_s: Option<f64>) -> Result<Self, StepError> {
        let limit = StepLimit::of(model)?;
        Ok(match dt_s {
            Some(dt) => {
                check_step(dt, &limit)?;
                Self {
                    tracks_s: dt,
                    ride_limit_s: dt,
                }
            }
            None => Self {
                tracks_s: limit.step(DT_S),
                ride_limit_s: limit.step(RIDE_LIMIT_DEFAULT_DT_S),
            },
        })
    }
}
