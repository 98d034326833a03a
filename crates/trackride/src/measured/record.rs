//! One measured channel read from its CSV file: values converted to the
//! model channel's unit, the time of every sample, and the checks on both.

use crate::input::{CsvColumn, InputError, column_error, csv_column};
use crate::loads::StrainCalibration;
use crate::sim::ChannelKind;

use super::limits::{MAX_DURATION_S, MAX_TIME_S};
use super::unit::{MAX_ABS_STRAIN_UE, Unit, max_abs_displayed, max_abs_model, quantity_name};

/// Fewest samples a measured channel may have.
pub const MIN_SAMPLES: usize = 64;

/// Largest deviation of one time step from the mean step accepted as
/// uniform sampling, as a fraction of the mean step (±1 %).
pub const UNIFORM_STEP_TOLERANCE: f64 = 0.01;

/// A record is constant when its peak-to-peak is at most this fraction of
/// its largest |value| (nine significant digits: rounding, not a signal).
pub const CONSTANT_FRACTION: f64 = 1e-9;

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
    /// Samples in the model channel's unit (SI: m/s², rad/s, N, m).
    pub values: Vec<f64>,
    /// Mean sample rate `(n − 1) / (t_last − t_first)`, Hz.
    pub fs_hz: f64,
    /// Whether the time steps were not uniform and the record will be
    /// resampled by linear interpolation (allowed by
    /// `conditioning.resample_nonuniform`).
    pub nonuniform: bool,
    /// 1-based line of the first data row in the file.
    pub first_line: usize,
    /// 1-based line of the last data row in the file.
    pub last_line: usize,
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
/// [`InputError::Invalid`] naming the file, the column and the line for: a
/// missing column, an unparsable or non-finite value (csv_column), fewer
/// than [`MIN_SAMPLES`] rows; with a time column, a time beyond
/// ±[`MAX_TIME_S`], time not strictly increasing, time steps that differ
/// from their mean by more than ±1 % unless `allow_nonuniform` (the row
/// named is the first whose step is off the median step, see
/// [`crate::dsp::irregular_step`]), and a record longer than
/// [`MAX_DURATION_S`]; a value beyond the plausible range of its quantity
/// ([`super::unit::max_abs_model`], [`MAX_ABS_STRAIN_UE`]); and a constant
/// record (peak-to-peak at most [`CONSTANT_FRACTION`] of its largest
/// |value|), which has nothing to compare and would make every ratio to it
/// undefined.
pub fn read(text: &str, file: &str, spec: &ReadSpec<'_>) -> Result<Record, InputError> {
    let bad = |line: usize, col: &str, reason: String| column_error(file, col, line, reason);
    let col: CsvColumn = csv_column(text, file, Some(spec.column))?;
    let n = col.values.len();
    let first_line = col.lines.first().copied().unwrap_or(1);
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
    check_values(&col, spec, file)?;
    let nonuniform = crate::dsp::irregular_step(&time_s, UNIFORM_STEP_TOLERANCE).is_some();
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
            let loads = cal
                .convert(&col.values)
                .map_err(|e| bad(first_line, &col.name, e.to_string()))?;
            let top = max_abs_model(ChannelKind::Force);
            if let Some(k) = loads.iter().position(|f| f.abs() > top) {
                return Err(bad(
                    col.lines[k],
                    &col.name,
                    format!(
                        "strain {} µm/m is a load of {} N through the calibration ({} N per µm/m), beyond the plausible ±{top:e} N: is the calibration right?",
                        num(col.values[k]),
                        num(loads[k]),
                        num(cal.n_per_ue())
                    ),
                ));
            }
            loads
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
        first_line,
        last_line,
    })
}

/// `v` for a message: plain, or in exponent form when very large or small
/// (so 1e300 is not three hundred digits).
pub(crate) fn num(v: f64) -> String {
    if v != 0.0 && (v.abs() >= 1e7 || v.abs() < 1e-4) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

/// The values in the file's unit: each within the plausible range of its
/// quantity, and not all the same.
fn check_values(col: &CsvColumn, spec: &ReadSpec<'_>, file: &str) -> Result<(), InputError> {
    let bad = |line: usize, reason: String| column_error(file, &col.name, line, reason);
    let unit = spec.unit.name();
    // The bound in the file's unit; named also in the shown unit when the
    // file has another.
    let shown_unit = spec.kind.display_unit();
    let (top, note) = match spec.unit.factor_to_model() {
        Some(_) if unit == shown_unit => (max_abs_displayed(spec.kind), String::new()),
        Some(f) => (
            max_abs_model(spec.kind) / f,
            format!(" ({:e} {shown_unit})", max_abs_displayed(spec.kind)),
        ),
        None => (MAX_ABS_STRAIN_UE, String::new()),
    };
    if let Some(k) = col.values.iter().position(|v| v.abs() > top) {
        return Err(bad(
            col.lines[k],
            format!(
                "value {} {unit} is beyond the plausible ±{} {unit}{note} for {}: is the unit right?",
                num(col.values[k]),
                (top * 1e3).round() / 1e3,
                quantity_name(spec.kind)
            ),
        ));
    }
    let (mut lo, mut hi, mut big) = (f64::INFINITY, f64::NEG_INFINITY, 0.0f64);
    for &v in &col.values {
        lo = lo.min(v);
        hi = hi.max(v);
        big = big.max(v.abs());
    }
    if hi - lo <= CONSTANT_FRACTION * big {
        let what = if hi == lo {
            format!("every value is {lo} {unit}")
        } else {
            format!(
                "the values vary by only {} {unit} around {lo} {unit}",
                hi - lo
            )
        };
        return Err(bad(
            col.lines.first().copied().unwrap_or(1),
            format!(
                "{what}: a constant record (a dead or disconnected sensor?) has nothing to compare, and every ratio to it would be undefined"
            ),
        ));
    }
    Ok(())
}

/// Strictly increasing time within ±[`MAX_TIME_S`], no longer than
/// [`MAX_DURATION_S`], and uniform steps unless `allow_nonuniform`.
fn check_time(
    t: &[f64],
    lines: &[usize],
    name: &str,
    allow_nonuniform: bool,
    file: &str,
) -> Result<(), InputError> {
    let bad = |k: usize, reason: String| column_error(file, name, lines[k], reason);
    if let Some(k) = t.iter().position(|v| v.abs() > MAX_TIME_S) {
        return Err(bad(
            k,
            format!(
                "time {} s is beyond ±{MAX_TIME_S} s (a day): is the time column in seconds?",
                num(t[k])
            ),
        ));
    }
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
    let n = t.len();
    let span = t[n - 1] - t[0];
    if span > MAX_DURATION_S {
        return Err(bad(
            n - 1,
            format!(
                "the record spans {} s ({} s … {} s), longer than the {MAX_DURATION_S} s a comparison may simulate: is the time column in seconds?",
                num(span),
                num(t[0]),
                num(t[n - 1])
            ),
        ));
    }
    if allow_nonuniform {
        return Ok(());
    }
    let mean = span / (n - 1) as f64;
    if let Some(i) = crate::dsp::irregular_step(t, UNIFORM_STEP_TOLERANCE) {
        let k = i + 1;
        let step = t[k] - t[i];
        return Err(bad(
            k,
            format!(
                "time is not uniformly sampled: the step to this row ({} s → {} s) is {step:.6} s, the mean step is {mean:.6} s (allowed ±1 %); set conditioning.resample_nonuniform = true to resample by linear interpolation",
                t[i], t[k]
            ),
        ));
    }
    Ok(())
}
