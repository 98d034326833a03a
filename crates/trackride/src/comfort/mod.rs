//! Ride comfort of a measured or simulated acceleration record: the ISO
//! 2631-1:1997 frequency weightings ([`iso2631`]), the evaluation metrics
//! (weighted RMS, running RMS and MTVV, VDV, crest factor, vector sum,
//! comfort reaction; [`metrics`](mod@metrics)) and the TACOM absorbed power
//! ([`absorbed_power`]).
//!
//! Accelerations are in m/s², uniformly sampled at `fs_hz`; a record with a
//! time column gets its sample rate from [`sample_rate_from_time`]. Every
//! function checks its input and returns a [`ComfortError`] rather than a
//! NaN.

pub mod absorbed_power;
mod error;
pub mod iso2631;
pub mod metrics;
pub mod signal;

pub use absorbed_power::{AbsorbedPowerFilter, DEFAULT_LIMIT_W};
pub use error::ComfortError;
pub use iso2631::{Designs, Prewarp, Weighting, WeightingFilter, weight, weighted_rms_from_psd};
pub use metrics::{
    AdditionalEvaluation, AxisMultipliers, ComfortClass, ComfortMetrics, ComfortReaction,
    RunningRms, comfort_reaction, evaluate, evaluate_weighted, running_rms, vector_sum,
};
pub use signal::{TIME_STEP_TOLERANCE, sample_rate_from_time};
