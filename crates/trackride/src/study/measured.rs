//! A measurement set loaded and compared with the simulation of its test.

use std::path::Path;

use crate::measured::{self, Comparison, MeasuredError, MeasurementSet};

/// Load the measurement set in `dir` ([`measured::load()`]) and compare it
/// with the simulation of the same test ([`measured::compare()`]). An
/// alignment that cannot be made (the records never meet the run at the
/// lags allowed) is reported as an input error at the manifest field that
/// sets the lag ([`MeasurementSet::lag_field`]).
///
/// # Errors
/// [`MeasuredError::Input`] for a bad manifest or CSV, or records that
/// cannot be aligned; the other variants for a failed simulation or signal
/// step.
pub fn load_and_compare(dir: &Path) -> Result<(MeasurementSet, Comparison), MeasuredError> {
    let set = measured::load(dir)?;
    let c = measured::compare(&set).map_err(|e| match e {
        MeasuredError::Alignment(reason) => MeasuredError::Input(set.lag_field.error(reason)),
        other => other,
    })?;
    Ok((set, c))
}
