//! One measured channel read from its CSV file: values converted to the
//! model channel's unit, the time of every sample, and the checks on both.

use crate::input::{CsvColumn, InputError, column_error, csv_column};
use crate::loads::StrainCalibration;
use crate::sim::ChannelKind;

use super::unit::Unit;

/// Fewest samples a measured channel may have.
pub const MIN_SAMPLES: usize = 64;

/// Largest deviation of one time step from the mean step accepted as
/// uniform sampling, as a fraction of the mean step (±1 %).
pub const UNIFORM_STEP_TOLERANCE: f64 = 0.01;

/// How the sample times of a channel are given.
#[derive(Clone, Debug, PartialEq)]
pub enum Timing {
    /// A column of the same file holds the time, s.
    Column(String),
    /// Uniform at this rate, Hz, the first sample at `start_s`.
    Rate {
        /// Sample rate, Hz.
        fs_hz: f64,
        /// Time of the first sample, s.
        start_s: f64,
    },
}

/// A measured channel, read and checked.
#[derive(Clone, Debug, PartialEq)]
pub struct Record {
    /// Name given in the manifest.
    pub name: String,
    /// The model channel it is compared with (e.g. `accel_hull_cg`).
    pub location: String,
    /// Kind of that model channel.
    pub kind: ChannelKind,
    /// Unit in the file.
    pub unit: Unit,
    /// File, as named in messages.
    pub file: String,
    /// Column read.
    pub column: String,
    /// Time of each sample on the record's own clock, s (strictly increasing).
    pub time_s: Vec<f64>,
    /// Samples in the model channel's unit (m/s², deg/s, N, m).
    pub values: Vec<f64>,
    /// Mean sample rate `(n − 1) / (t_last − t_first)`, Hz.
    pub fs_hz: f64,
    /// Whether the time steps were not uniform and the record will be
    /// resampled by linear interpolation (allowed by
    /// `conditioning.resample_nonuniform`).
    pub nonuniform: bool,
}

/// What [`read`] needs besides the file.
pub struct ReadSpec<'a> {
    /// Channel name (manifest).
    pub name: &'a str,
    /// Model channel name.
    pub location: &'a str,
    /// Its kind.
    pub kind: ChannelKind,
    /// Unit in the file.
    pub unit: Unit,
    /// Value column.
    pub column: &'a str,
    /// Time column or sample rate.
    pub timing: &'a Timing,
    /// Strain calibration, required for a strain unit.
    pub calibration: Option<StrainCalibration>,
    /// Accept non-uniform time steps (to be resampled).
    pub allow_nonuniform: bool,
}

/// Read and check one channel from CSV `text` of `file`.
///
/// Values are converted to the model's unit: `x_model = factor · x_file`
/// ([`Unit::factor_to_model`]), or for strain `F = (F_cal / ε_cal) · ε`.
///
/// # Errors
/// [`InputError::Invalid`] naming the file, the column and the line for a
/// missing column, an unparsable or non-finite value (csv_column), fewer
/// than [`MIN_SAMPLES`] rows, time not strictly increasing, and time steps
/// that differ from their mean by more than ±1 % unless
/// `allow_nonuniform`.
pub fn read(text: &str, file: &str, spec: &ReadSpec<'_>) -> Result<Record, InputError> {
    let bad = |line: usize, col: &str, reason: String| column_error(file, col, line, reason);
    let col: CsvColumn = csv_column(text, file, Some(spec.column))?;
    let n = col.values.len();
    let last_line = col.lines.last().copied().unwrap_or(1);
    if n < MIN_SAMPLES {
        return Err(bad(
            last_line,
            &col.name,
            format!("{n} samples are too few: a comparison needs at least {MIN_SAMPLES}"),
        ));
    }
    let time_s = match spec.timing {
        Timing::Column(tc) => {
            let t = csv_column(text, file, Some(tc))?;
            check_time(&t.values, &col.lines, &t.name, spec.allow_nonuniform, file)?;
            t.values
        }
        Timing::Rate { fs_hz, start_s } => {
            let mut t = Vec::with_capacity(n);
            for k in 0..n {
                t.push(start_s + k as f64 / fs_hz);
            }
            t
        }
    };
    let nonuniform = !steps_uniform(&time_s);
    let fs_hz = (n - 1) as f64 / (time_s[n - 1] - time_s[0]);
    let values = match spec.unit.factor_to_model() {
        Some(f) => col.values.iter().map(|v| v * f).collect(),
        None => {
            let Some(cal) = spec.calibration else {
                return Err(bad(
                    1,
                    &col.name,
                    "a strain record (unit ue) needs conditions.strain_calibration = \"LOAD_N@STRAIN_UE\" in the manifest".into(),
                ));
            };
            cal.convert(&col.values).map_err(|e| {
                bad(
                    col.lines.first().copied().unwrap_or(1),
                    &col.name,
                    e.to_string(),
                )
            })?
        }
    };
    Ok(Record {
        name: spec.name.to_string(),
        location: spec.location.to_string(),
        kind: spec.kind,
        unit: spec.unit,
        file: file.to_string(),
        column: col.name,
        time_s,
        values,
        fs_hz,
        nonuniform,
    })
}

/// Whether every step is within ±[`UNIFORM_STEP_TOLERANCE`] of the mean step.
fn steps_uniform(t: &[f64]) -> bool {
    let n = t.len();
    let mean = (t[n - 1] - t[0]) / (n - 1) as f64;
    (1..n).all(|k| ((t[k] - t[k - 1]) - mean).abs() <= UNIFORM_STEP_TOLERANCE * mean)
}

/// Strictly increasing time, and uniform steps unless `allow_nonuniform`.
fn check_time(
    t: &[f64],
    lines: &[usize],
    name: &str,
    allow_nonuniform: bool,
    file: &str,
) -> Result<(), InputError> {
    let bad = |k: usize, reason: String| column_error(file, name, lines[k], reason);
    for k in 1..t.len() {
        if t[k] <= t[k - 1] {
            return Err(bad(
                k,
                format!(
                    "time is not increasing: {} s after {} s on the row before",
                    t[k],
                    t[k - 1]
                ),
            ));
        }
    }
    if allow_nonuniform {
        return Ok(());
    }
    let n = t.len();
    let mean = (t[n - 1] - t[0]) / (n - 1) as f64;
    for k in 1..n {
        let step = t[k] - t[k - 1];
        if (step - mean).abs() > UNIFORM_STEP_TOLERANCE * mean {
            return Err(bad(
                k,
                format!(
                    "time is not uniformly sampled: the step to this row ({} s → {} s) is {step:.6} s, the mean step is {mean:.6} s (allowed ±1 %); set conditioning.resample_nonuniform = true to resample by linear interpolation",
                    t[k - 1],
                    t[k]
                ),
            ));
        }
    }
    Ok(())
}
