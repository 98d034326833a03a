//! Align a measurement set with the simulation of the same test and compare
//! them channel by channel (the layout of the paper's Tables 7–10), as
//! transmissibility (Tables 11–12) and as road loads.
//!
//! Steps, all at the common rate `f_s = 1/Δt` of the simulation output:
//!
//! 1. **Simulate** the vehicle over the course at the test speed (linear
//!    solver unless the manifest asks for the nonlinear one, output step Δt).
//! 2. **Resample** each record onto `t₀ + kΔt` on its own clock by linear
//!    interpolation ([`crate::dsp::resample`]); this also handles records
//!    with non-uniform time steps when allowed.
//! 3. **Condition** measured and simulated channels alike: subtract the mean
//!    (offset removal), then the optional zero-phase band-pass
//!    ([`crate::dsp::filter`]).
//! 4. **Align**: the lag `L` is the record time minus the simulation time of
//!    the same event, so the record is `m(t) ≈ g s(t − L)`. By
//!    cross-correlation ([`crate::dsp::correlation`]) of one conditioned
//!    measured channel `u[k] = m(t₀ + kΔt)` with its simulated channel
//!    `s[j] = s(jΔt)`: `u[k] = g s[k − d]` with `d = (L − t₀)/Δt`, the peak of
//!    `r[d] = Σ u[k + d] s[k]` over the lags with `|L| ≤ max_lag_s`,
//!    optionally refined to a fraction of a sample; then `L = t₀ + dΔt`,
//!    always inside the window searched. A peak at the bound of the window
//!    or with `ρ` below [`MIN_PEAK_COEFFICIENT`] is warned about
//!    ([`Lag::suspect`]). Or `L` is given.
//! 5. **Compare** over the window where every aligned record overlaps the
//!    simulation's metrics window (course entry to exit): peak-to-peak, RMS,
//!    ratio simulated/measured and error `100 (sim − meas)/meas` %, the
//!    least-squares gain `g = Σ m s / Σ s²` (measured over simulated), the
//!    correlation coefficient `ρ = Σ (m − m̄)(s − s̄) / √(Σ (m − m̄)² Σ (s − s̄)²)`,
//!    and the dominant frequency (largest Welch PSD bin above DC) of each.
//!    A quantity with a zero denominator (a channel flat over the window,
//!    see [`FLAT_FRACTION`]) is NaN, never ±∞, and a warning names the channel.

use thiserror::Error;

use crate::dsp::{self, BandPass, DspError, Psd, SignalStats, WelchConfig};
use crate::input::InputError;
use crate::metrics::Window;
use crate::model::Model;
use crate::sim::{self, ChannelKind, Response, RoadInput, SimError, Simulator};
use crate::transmissibility::{FrfInput, LinearOutput, frequency_response};
use crate::units::kmh_to_mps;
use crate::vehicle::Side;

use super::manifest::{Alignment, MeasurementSet};
use super::record::{MIN_SAMPLES, Record};

/// Errors of a comparison. Each message says the whole story once (no
/// error source is chained under it, so `{:#}` does not repeat it).
#[derive(Debug, Error, Clone, PartialEq)]
pub enum MeasuredError {
    /// A manifest or CSV file is invalid.
    #[error(transparent)]
    Input(#[from] InputError),
    /// The simulation failed.
    #[error("simulation: {0}")]
    Sim(SimError),
    /// A signal-processing step refused its input.
    #[error("{context}: {error}")]
    Dsp {
        /// Which step and channel.
        context: String,
        /// The error.
        error: DspError,
    },
    /// The record and the simulation cannot be aligned or do not overlap:
    /// the lag, its search bound, the course or the speed does not fit the
    /// records (a user error: the CLI names
    /// [`MeasurementSet::lag_field`](super::MeasurementSet::lag_field)).
    #[error("{0}")]
    Alignment(String),
}

impl From<SimError> for MeasuredError {
    fn from(e: SimError) -> Self {
        MeasuredError::Sim(e)
    }
}

fn dsp_err(context: impl Into<String>) -> impl FnOnce(DspError) -> MeasuredError {
    let context = context.into();
    move |error| MeasuredError::Dsp { context, error }
}

/// Lowest normalised cross-correlation peak `ρ` trusted without a warning:
/// below it the lag found is likely a side lobe (e.g. the true lag lies
/// outside `±max_lag_s`). The synthetic example peaks at 0.945.
pub const MIN_PEAK_COEFFICIENT: f64 = 0.5;

/// A channel counts as flat over the comparison window when its
/// peak-to-peak there is at most this fraction of its peak-to-peak over the
/// whole (conditioned) record or run: ratios to it are then undefined.
pub const FLAT_FRACTION: f64 = 1e-9;

/// The lag found or given.
#[derive(Clone, Debug, PartialEq)]
pub struct Lag {
    /// Record time − simulation time of the same event, s.
    pub lag_s: f64,
    /// The same in samples of the common rate (fractional with sub-sample
    /// refinement or a given offset).
    pub lag_samples: f64,
    /// Cross-correlation: the channel used and the normalised peak value.
    pub correlated: Option<(String, f64)>,
    /// Whether the peak was refined to a fraction of a sample.
    pub subsample: bool,
    /// Why the lag found is doubtful, if it is: the peak lies at the bound
    /// of the lags searched (the true lag may be beyond it), or its `ρ` is
    /// below [`MIN_PEAK_COEFFICIENT`]. Also one of [`Comparison::warnings`].
    pub suspect: Option<String>,
}

/// One measured channel beside its simulated channel, over the comparison window.
#[derive(Clone, Debug)]
pub struct ChannelComparison {
    /// Manifest name.
    pub name: String,
    /// Model channel.
    pub location: String,
    /// Kind of the model channel.
    pub kind: ChannelKind,
    /// Unit of the values (the model channel's, SI: m/s², rad/s, N, m; shown
    /// in [`ChannelKind::display_unit`]).
    pub unit: &'static str,
    /// Unit of the file.
    pub file_unit: &'static str,
    /// Conditioned, aligned measured samples over the window.
    pub measured: Vec<f64>,
    /// Conditioned simulated samples over the window.
    pub simulated: Vec<f64>,
    /// Statistics of `measured`.
    pub measured_stats: SignalStats,
    /// Statistics of `simulated`.
    pub simulated_stats: SignalStats,
    /// Least-squares gain `Σ m s / Σ s²`, measured over simulated.
    pub gain: f64,
    /// Correlation coefficient after alignment.
    pub correlation: f64,
    /// Welch PSD of `measured`.
    pub measured_psd: Psd,
    /// Welch PSD of `simulated`.
    pub simulated_psd: Psd,
    /// Frequency of the largest PSD bin above DC, measured, Hz (NaN when
    /// the measured channel is flat).
    pub measured_dominant_hz: f64,
    /// The same, simulated, Hz (NaN when the simulated channel is flat).
    pub simulated_dominant_hz: f64,
    /// The measured channel is flat over the window (peak-to-peak at most
    /// [`FLAT_FRACTION`] of the whole record's): the ratios and errors to it,
    /// the correlation and its dominant frequency are NaN (undefined).
    pub measured_flat: bool,
    /// The simulated channel is flat over the window: the gain, the
    /// correlation and its dominant frequency are NaN.
    pub simulated_flat: bool,
}

impl ChannelComparison {
    /// Peak-to-peak ratio simulated / measured (NaN when the measured
    /// channel is flat: the ratio is undefined).
    pub fn pp_ratio(&self) -> f64 {
        ratio(
            self.simulated_stats.peak_to_peak,
            self.measured_stats.peak_to_peak,
            self.measured_flat,
        )
    }

    /// RMS ratio simulated / measured (NaN when the measured channel is flat).
    pub fn rms_ratio(&self) -> f64 {
        ratio(
            self.simulated_stats.rms,
            self.measured_stats.rms,
            self.measured_flat,
        )
    }

    /// Peak-to-peak error `100 (sim − meas) / meas`, % (NaN when undefined).
    pub fn pp_error_pct(&self) -> f64 {
        100.0 * (self.pp_ratio() - 1.0)
    }

    /// RMS error `100 (sim − meas) / meas`, % (NaN when undefined).
    pub fn rms_error_pct(&self) -> f64 {
        100.0 * (self.rms_ratio() - 1.0)
    }
}

/// `a / b`, or NaN when `flat` (`b` stands for nothing), `b` is zero or the
/// quotient is not finite: an undefined ratio is NaN, never ±∞.
pub fn ratio(a: f64, b: f64, flat: bool) -> f64 {
    let q = a / b;
    if flat || b == 0.0 || !q.is_finite() {
        f64::NAN
    } else {
        q
    }
}

/// One transmissibility path, measured and simulated.
#[derive(Clone, Debug, PartialEq)]
pub struct PathTransmissibility {
    /// e.g. "wheel station 1 → hull CG (Table 11)".
    pub label: String,
    /// Input and output model channels.
    pub input: String,
    /// Output model channel.
    pub output: String,
    /// Peak-to-peak ratio output/input, measured (NaN when the input is flat).
    pub measured_pp_ratio: f64,
    /// The same, simulated.
    pub simulated_pp_ratio: f64,
    /// Frequency at which H1 is read: the dominant frequency of the measured input, Hz.
    pub frequency_hz: f64,
    /// `|H1| = |S_xy / S_xx|` from the measured pair at that frequency (NaN
    /// for a flat input, as the coherences below).
    pub measured_h1: f64,
    /// Coherence `γ²` of the measured pair there.
    pub measured_coherence: f64,
    /// `|H1|` from the simulated pair.
    pub simulated_h1: f64,
    /// Coherence of the simulated pair.
    pub simulated_coherence: f64,
    /// The linear model's `|H_out(f) / H_in(f)|` at that frequency from the
    /// state space ([`crate::transmissibility::frequency_response`]), for a
    /// sinusoidal road under every station with its delay, tracks in phase;
    /// `None` if it cannot be computed.
    pub model_frf: Option<f64>,
}

/// Road load at one location: measured force (or calibrated strain) beside
/// the simulated suspension force, unconditioned (static load included).
#[derive(Clone, Debug, PartialEq)]
pub struct LoadComparison {
    /// Manifest name.
    pub name: String,
    /// Model channel.
    pub location: String,
    /// Whether the record is strain turned into load by the calibration.
    pub from_strain: bool,
    /// Largest measured load over the window, N.
    pub measured_max_n: f64,
    /// Largest simulated force, N.
    pub simulated_max_n: f64,
    /// Measured peak-to-peak, N.
    pub measured_pp_n: f64,
    /// Simulated peak-to-peak, N.
    pub simulated_pp_n: f64,
    /// Largest strain, µm/m (strain records only).
    pub measured_max_ue: Option<f64>,
}

/// The whole comparison.
#[derive(Clone, Debug)]
pub struct Comparison {
    /// The simulated run.
    pub response: Response,
    /// Common rate, Hz.
    pub fs_hz: f64,
    /// The lag.
    pub lag: Lag,
    /// Comparison window, simulation time, s.
    pub window: Window,
    /// Simulation times of the window's samples, s.
    pub time_s: Vec<f64>,
    /// Band-pass applied, Hz.
    pub band_pass_hz: Option<(f64, f64)>,
    /// Whether the means were removed.
    pub remove_mean: bool,
    /// Per channel, in manifest order.
    pub channels: Vec<ChannelComparison>,
    /// Transmissibility paths for which both channels were measured.
    pub transmissibility: Vec<PathTransmissibility>,
    /// Force and strain channels.
    pub loads: Vec<LoadComparison>,
    /// Records resampled from non-uniform time steps (names).
    pub resampled_nonuniform: Vec<String>,
    /// Things the user should know: the simulation's warnings, and records
    /// sampled faster than the common rate (resampled by interpolation with
    /// no anti-alias filter).
    pub warnings: Vec<String>,
}

/// A record on the common grid of its own clock: `u[k] = m(t₀ + kΔt)`.
fn on_common_grid(r: &Record, dt_s: f64) -> Result<Vec<f64>, MeasuredError> {
    let t0 = r.time_s[0];
    let span = r.time_s[r.time_s.len() - 1] - t0;
    let n_f = (span / dt_s + 1e-9).floor() + 1.0;
    if n_f > sim::MAX_SAMPLES as f64 {
        return Err(MeasuredError::Alignment(format!(
            "channel `{}` spans {span} s: {n_f} samples at the common rate exceed the limit of {}",
            r.name,
            sim::MAX_SAMPLES
        )));
    }
    let n = n_f as usize;
    let u = dsp::resample_linear(&r.time_s, &r.values, t0, dt_s, n)
        .map_err(dsp_err(format!("resampling channel `{}`", r.name)))?;
    Ok(u.into_iter().map(|v| v.unwrap_or(0.0)).collect())
}

/// Mean removal then band-pass, as configured.
fn condition(
    x: &[f64],
    remove_mean: bool,
    filter: Option<&BandPass>,
    what: &str,
) -> Result<Vec<f64>, MeasuredError> {
    let mut y = x.to_vec();
    if remove_mean {
        dsp::detrend_mean(&mut y).map_err(dsp_err(what.to_string()))?;
    }
    match filter {
        Some(f) => f.filtfilt(&y).map_err(dsp_err(what.to_string())),
        None => Ok(y),
    }
}

/// `u` (on `t₀ + kΔt`) read at simulation times `jΔt + L`, `j = 0 … n−1`.
fn shifted(
    u: &[f64],
    t0_s: f64,
    dt_s: f64,
    lag_s: f64,
    n: usize,
) -> Result<Vec<Option<f64>>, MeasuredError> {
    let mut t = Vec::with_capacity(u.len());
    for k in 0..u.len() {
        t.push(t0_s + k as f64 * dt_s);
    }
    dsp::resample_linear(&t, u, lag_s, dt_s, n).map_err(dsp_err("aligning"))
}

/// Frequency of the largest PSD bin above DC, Hz.
pub fn dominant_hz(p: &Psd) -> f64 {
    let mut best = 1.min(p.density.len() - 1);
    for k in 1..p.density.len() {
        if p.density[k] > p.density[best] {
            best = k;
        }
    }
    p.freq_hz[best]
}

/// Pearson correlation coefficient of two equal-length signals (0 if either is constant).
fn pearson(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len() as f64;
    let (ma, mb) = (a.iter().sum::<f64>() / n, b.iter().sum::<f64>() / n);
    let (mut sab, mut saa, mut sbb) = (0.0, 0.0, 0.0);
    for i in 0..a.len() {
        let (x, y) = (a[i] - ma, b[i] - mb);
        sab += x * y;
        saa += x * x;
        sbb += y * y;
    }
    if saa > 0.0 && sbb > 0.0 {
        sab / (saa * sbb).sqrt()
    } else {
        0.0
    }
}

/// Welch settings of the comparison: the default (segments of the largest
/// power of two ≤ n/4, Hann, 50 % overlap, linear detrend).
pub fn welch_config() -> WelchConfig {
    WelchConfig::default()
}

/// `|H1|` and `γ²` of the pair `(x → y)` at the bin nearest `f_hz`.
fn h1_at(
    x: &[f64],
    y: &[f64],
    fs_hz: f64,
    f_hz: f64,
    what: &str,
) -> Result<(f64, f64), MeasuredError> {
    let cs = dsp::cross_spectra(x, y, fs_hz, &welch_config()).map_err(dsp_err(what.to_string()))?;
    let k = ((f_hz / cs.resolution_hz).round() as usize).min(cs.freq_hz.len() - 1);
    Ok((cs.h1()[k].norm(), cs.coherence()[k]))
}

/// Simulate the test of `set` and compare every record with it.
///
/// The run records only the channels the records are compared with, for
/// [`MeasurementSet::simulated_duration_s`].
///
/// # Errors
/// [`MeasuredError::Sim`] when the simulation fails (e.g. a step too coarse
/// for the vehicle); [`MeasuredError::Input`] naming `conditions.speed_kmh`
/// when the run ends before the vehicle reaches the course;
/// [`MeasuredError::Alignment`] when the records cannot
/// meet the simulation at any lag searched, or the aligned records and the
/// simulation's metrics window overlap by fewer than 64 samples;
/// [`MeasuredError::Dsp`] for a record too short for its spectrum.
pub fn compare(set: &MeasurementSet) -> Result<Comparison, MeasuredError> {
    let dt = set.dt_s;
    let fs_hz = 1.0 / dt;
    let duration_s = set.simulated_duration_s();
    let response = simulate(set, duration_s)?;
    let filter = match set.conditioning.band_pass_hz {
        Some((lo, hi)) => Some(BandPass::butterworth(lo, hi, fs_hz).map_err(dsp_err("band-pass"))?),
        None => None,
    };
    let remove_mean = set.conditioning.remove_mean;
    let (grid, sim_cond) = conditioned(set, &response, filter.as_ref())?;

    let mut warnings = set.vehicle_warnings.clone();
    warnings.extend(response.warnings.iter().cloned());
    let lag = find_lag(set, &grid, &sim_cond, duration_s)?;
    if let Some(w) = &lag.suspect {
        warnings.push(w.clone());
    }
    let (aligned, j0, j1) = align(set, &grid, &response, &lag)?;
    let window = Window {
        start_s: response.time_s[j0],
        end_s: response.time_s[j1 - 1],
    };
    let time_s = response.time_s[j0..j1].to_vec();

    let mut channels = Vec::with_capacity(set.records.len());
    let mut loads = Vec::new();
    for (k, r) in set.records.iter().enumerate() {
        let cmp = ChannelInputs {
            measured: &aligned[k],
            measured_whole: &grid[k].1,
            simulated: &sim_cond[k],
            range: j0..j1,
        };
        let (channel, load) = compare_channel(set, r, &cmp, &response, &window, &mut warnings)?;
        channels.push(channel);
        loads.extend(load);
    }

    let transmissibility = paths(set, &channels, fs_hz)?;
    rate_warnings(set, fs_hz, &mut warnings);
    Ok(Comparison {
        response,
        fs_hz,
        lag,
        window,
        time_s,
        band_pass_hz: set.conditioning.band_pass_hz,
        remove_mean,
        channels,
        transmissibility,
        loads,
        resampled_nonuniform: set
            .records
            .iter()
            .filter(|r| r.nonuniform)
            .map(|r| r.name.clone())
            .collect(),
        warnings,
    })
}

/// Runs the simulation of the test, recording only the channels the records
/// are compared with.
///
/// # Errors
/// [`MeasuredError::Sim`] when the simulation fails; [`MeasuredError::Input`]
/// naming `conditions.speed_kmh` when the run ends before the vehicle
/// reaches the course.
fn simulate(set: &MeasurementSet, duration_s: f64) -> Result<Response, MeasuredError> {
    let dt = set.dt_s;
    let model = Model::from_vehicle(&set.vehicle);
    let speed_mps = kmh_to_mps(set.speed_kmh);
    let mut wanted: Vec<&str> = Vec::new();
    for r in &set.records {
        if !wanted.contains(&r.location.as_str()) {
            wanted.push(&r.location);
        }
    }
    let simulator = Simulator::new(&set.vehicle, &model, dt, set.solver, Some(&wanted))?;
    let road = RoadInput::new(&set.vehicle, &set.course, speed_mps);
    let response = simulator.run(&road, speed_mps, duration_s, &mut |_| {})?;
    let t_end = response.time_s.last().copied().unwrap_or(0.0);
    if response.course_entry_time_s >= t_end {
        return Err(MeasuredError::Input(set.speed_field.error(format!(
            "at {} km/h the front wheel reaches the course at {} s, after the simulated {} s end: nothing of the course would be compared (is the speed right?{})",
            super::record::num(set.speed_kmh),
            super::record::num(response.course_entry_time_s),
            super::record::num(t_end),
            if set.duration_s.is_some() {
                " is simulation.duration_s long enough?"
            } else {
                ""
            }
        ))));
    }
    Ok(response)
}

/// Each record on the common grid (raw and conditioned) and its conditioned
/// simulated channel.
type Conditioned = (Vec<(Vec<f64>, Vec<f64>)>, Vec<Vec<f64>>);

/// Conditioned signals: measured on its own clock, simulated.
///
/// # Errors
/// [`MeasuredError::Alignment`] when the simulation lacks a record's
/// channel; [`MeasuredError::Dsp`] when conditioning fails.
fn conditioned(
    set: &MeasurementSet,
    response: &Response,
    filter: Option<&BandPass>,
) -> Result<Conditioned, MeasuredError> {
    let dt = set.dt_s;
    let remove_mean = set.conditioning.remove_mean;
    let mut grid = Vec::with_capacity(set.records.len());
    let mut sim_cond = Vec::with_capacity(set.records.len());
    for r in &set.records {
        let u = on_common_grid(r, dt)?;
        let uc = condition(
            &u,
            remove_mean,
            filter,
            &format!("conditioning channel `{}`", r.name),
        )?;
        let s = response.channel(&r.location).ok_or_else(|| {
            MeasuredError::Alignment(format!("the simulation has no channel `{}`", r.location))
        })?;
        let sc = condition(
            &s.data,
            remove_mean,
            filter,
            &format!("conditioning simulated `{}`", r.location),
        )?;
        grid.push((u, uc));
        sim_cond.push(sc);
    }

    Ok((grid, sim_cond))
}

/// The lag of `set.alignment`: the stated offset, or the cross-correlation
/// of the named record with its simulated channel.
///
/// # Errors
/// [`MeasuredError::Alignment`] when the channel is missing or no lag searched
/// leaves an overlap.
fn find_lag(
    set: &MeasurementSet,
    grid: &[(Vec<f64>, Vec<f64>)],
    sim_cond: &[Vec<f64>],
    duration_s: f64,
) -> Result<Lag, MeasuredError> {
    let dt = set.dt_s;
    Ok(match &set.alignment {
        Alignment::Offset { lag_s } => Lag {
            lag_s: *lag_s,
            lag_samples: lag_s / dt,
            correlated: None,
            subsample: false,
            suspect: None,
        },
        Alignment::CrossCorrelation {
            channel,
            max_lag_s,
            subsample,
        } => {
            let i = set
                .records
                .iter()
                .position(|r| &r.name == channel)
                .ok_or_else(|| {
                    MeasuredError::Alignment(format!("no channel `{channel}` to correlate"))
                })?;
            correlate(
                &set.records[i],
                &grid[i].1,
                &sim_cond[i],
                dt,
                *max_lag_s,
                *subsample,
                duration_s,
            )?
        }
    })
}

/// Each record shifted by the lag onto the simulation grid (conditioned,
/// raw), and the sample range `j0..j1` where all of them overlap the
/// simulation's metrics window.
type Aligned = Vec<(Vec<Option<f64>>, Vec<Option<f64>>)>;

/// Aligned records on the simulation grid and their common window.
///
/// # Errors
/// [`MeasuredError::Alignment`] when the common window holds fewer than
/// [`MIN_SAMPLES`] samples.
fn align(
    set: &MeasurementSet,
    grid: &[(Vec<f64>, Vec<f64>)],
    response: &Response,
    lag: &Lag,
) -> Result<(Aligned, usize, usize), MeasuredError> {
    let dt = set.dt_s;
    let n_sim = response.time_s.len();
    let default_window = Window::default_for(response);
    let (mut j0, mut j1) = default_window.indices(&response.time_s);
    let mut aligned = Vec::with_capacity(set.records.len());
    for (r, (u, uc)) in set.records.iter().zip(grid) {
        let t0 = r.time_s[0];
        let a = shifted(uc, t0, dt, lag.lag_s, n_sim)?;
        let raw = shifted(u, t0, dt, lag.lag_s, n_sim)?;
        let first = a.iter().position(Option::is_some).unwrap_or(n_sim);
        let last = a.iter().rposition(Option::is_some).map_or(0, |p| p + 1);
        j0 = j0.max(first);
        j1 = j1.min(last);
        aligned.push((a, raw));
    }
    if j1 < j0 + MIN_SAMPLES {
        return Err(MeasuredError::Alignment(format!(
            "after alignment (lag {:.4} s) the records overlap the simulation's metrics window ({:.2}–{:.2} s) by {} samples; at least {MIN_SAMPLES} are needed (is the lag, the course or the speed right?)",
            lag.lag_s,
            default_window.start_s,
            default_window.end_s,
            j1.saturating_sub(j0)
        )));
    }
    Ok((aligned, j0, j1))
}

/// One record's signals for [`compare_channel`].
struct ChannelInputs<'a> {
    /// The aligned record (conditioned, raw) on the simulation grid.
    measured: &'a (Vec<Option<f64>>, Vec<Option<f64>>),
    /// The conditioned record on its own clock, whole.
    measured_whole: &'a [f64],
    /// The conditioned simulated channel, whole run.
    simulated: &'a [f64],
    /// The common comparison window, samples of the simulation grid.
    range: std::ops::Range<usize>,
}

/// One record against its simulated channel over the comparison window:
/// statistics, gain, correlation, spectra, and the road load for a force
/// channel; warnings for a flat signal.
///
/// # Errors
/// [`MeasuredError::Dsp`] for a signal too short for its statistics or spectrum.
fn compare_channel(
    set: &MeasurementSet,
    r: &Record,
    inputs: &ChannelInputs<'_>,
    response: &Response,
    window: &Window,
    warnings: &mut Vec<String>,
) -> Result<(ChannelComparison, Option<LoadComparison>), MeasuredError> {
    let fs_hz = 1.0 / set.dt_s;
    let (j0, j1) = (inputs.range.start, inputs.range.end);
    let m: Vec<f64> = inputs.measured.0[j0..j1]
        .iter()
        .map(|v| v.unwrap_or(0.0))
        .collect();
    let s = inputs.simulated[j0..j1].to_vec();
    let what = format!("channel `{}`", r.name);
    let ms = dsp::stats(&m).map_err(dsp_err(what.clone()))?;
    let ss = dsp::stats(&s).map_err(dsp_err(what.clone()))?;
    let whole_m = dsp::stats(inputs.measured_whole).map_err(dsp_err(what.clone()))?;
    let whole_s = dsp::stats(inputs.simulated).map_err(dsp_err(what.clone()))?;
    let measured_flat = ms.peak_to_peak <= FLAT_FRACTION * whole_m.peak_to_peak;
    let simulated_flat = ss.peak_to_peak <= FLAT_FRACTION * whole_s.peak_to_peak;
    for (flat, which, undefined) in [
        (
            measured_flat,
            "measured record",
            "the ratios and errors to it, the correlation and its dominant frequency",
        ),
        (
            simulated_flat,
            "simulated channel",
            "the gain, the correlation and its dominant frequency",
        ),
    ] {
        if flat {
            warnings.push(format!(
                "channel `{}`: the {which} ({}) is flat over the comparison window {:.3}–{:.3} s: {undefined} are undefined (shown as —)",
                r.name, r.location, window.start_s, window.end_s
            ));
        }
    }
    let (mut sms, mut sss) = (0.0, 0.0);
    for i in 0..m.len() {
        sms += m[i] * s[i];
        sss += s[i] * s[i];
    }
    let gain = ratio(sms, sss, simulated_flat);
    let mp = dsp::psd(&m, fs_hz, &welch_config()).map_err(dsp_err(what.clone()))?;
    let sp = dsp::psd(&s, fs_hz, &welch_config()).map_err(dsp_err(what.clone()))?;
    let mut load = None;
    if r.kind == ChannelKind::Force {
        let raw_m: Vec<f64> = inputs.measured.1[j0..j1]
            .iter()
            .map(|v| v.unwrap_or(0.0))
            .collect();
        let sim_raw = &response
            .channel(&r.location)
            .map_or(&[][..], |c| &c.data[j0..j1]);
        let rm = dsp::stats(&raw_m).map_err(dsp_err(what.clone()))?;
        let rs = dsp::stats(sim_raw).map_err(dsp_err(what.clone()))?;
        let from_strain = r.unit == super::unit::Unit::Microstrain;
        load = Some(LoadComparison {
            name: r.name.clone(),
            location: r.location.clone(),
            from_strain,
            measured_max_n: rm.max,
            simulated_max_n: rs.max,
            measured_pp_n: rm.peak_to_peak,
            simulated_pp_n: rs.peak_to_peak,
            measured_max_ue: set
                .strain_calibration
                .filter(|_| from_strain)
                .map(|c| rm.max / c.n_per_ue()),
        });
    }
    let either_flat = measured_flat || simulated_flat;
    let channel = ChannelComparison {
        name: r.name.clone(),
        location: r.location.clone(),
        kind: r.kind,
        unit: r.kind.unit(),
        file_unit: r.unit.name(),
        correlation: if either_flat {
            f64::NAN
        } else {
            pearson(&m, &s)
        },
        measured_dominant_hz: if measured_flat {
            f64::NAN
        } else {
            dominant_hz(&mp)
        },
        simulated_dominant_hz: if simulated_flat {
            f64::NAN
        } else {
            dominant_hz(&sp)
        },
        measured_psd: mp,
        simulated_psd: sp,
        measured: m,
        simulated: s,
        measured_stats: ms,
        simulated_stats: ss,
        gain,
        measured_flat,
        simulated_flat,
    };
    Ok((channel, load))
}

/// Warnings for records sampled faster than the common rate, or below twice
/// the band-pass's high corner.
fn rate_warnings(set: &MeasurementSet, fs_hz: f64, warnings: &mut Vec<String>) {
    for r in &set.records {
        if r.fs_hz > fs_hz * 1.01 {
            warnings.push(format!(
                "channel `{}` is sampled at {:.1} Hz, faster than the common rate {fs_hz} Hz: it is resampled by linear interpolation with no anti-alias filter (set simulation.dt_s to 1/{:.0} s or less, or a band-pass below {:.0} Hz)",
                r.name,
                r.fs_hz,
                r.fs_hz,
                0.45 * fs_hz
            ));
        }
        if let Some((_, hi)) = set.conditioning.band_pass_hz {
            if hi > 0.5 * r.fs_hz {
                warnings.push(format!(
                    "channel `{}` is sampled at {:.1} Hz: the band-pass's high corner {hi} Hz (conditioning.band_pass_hz) is above its Nyquist frequency {:.1} Hz, so between them the record holds nothing the simulated channel can be compared with",
                    r.name,
                    r.fs_hz,
                    0.5 * r.fs_hz
                ));
            }
        }
    }
}

/// The lag by cross-correlation of the conditioned record `uc` (on
/// `t₀ + kΔt`) with its conditioned simulated channel `sc`: lags `d`
/// (samples) with `L = t₀ + dΔt` inside `±max_lag_s`, i.e.
/// `d ∈ [⌈(−max_lag_s − t₀)/Δt⌉, ⌊(max_lag_s − t₀)/Δt⌋]`, so the lag found
/// (refined or not) never leaves the window searched.
///
/// # Errors
/// [`MeasuredError::Alignment`] when no lag of the window leaves any
/// overlap of the record and the run of `duration_s`.
fn correlate(
    r: &Record,
    uc: &[f64],
    sc: &[f64],
    dt: f64,
    max_lag_s: f64,
    subsample: bool,
    duration_s: f64,
) -> Result<Lag, MeasuredError> {
    let t0 = r.time_s[0];
    // A hair of slack so that a bound on the grid counts as inside.
    let eps = 1e-9;
    let lo = ((-max_lag_s - t0) / dt - eps).ceil() as isize;
    let hi = ((max_lag_s - t0) / dt + eps).floor() as isize;
    let (nx, ny) = (uc.len() as isize, sc.len() as isize);
    if lo > hi || hi < -(ny - 1) || lo > nx - 1 {
        let t_end = r.time_s[r.time_s.len() - 1];
        return Err(MeasuredError::Alignment(format!(
            "channel `{}` spans record time {t0}…{t_end} s: at lags within ±{max_lag_s} s it never meets the simulated 0…{duration_s} s (record time = simulated time + lag); widen alignment.max_lag_s or give alignment.offset_s",
            r.name
        )));
    }
    let c = dsp::cross_correlation(uc, sc, lo, hi)
        .map_err(dsp_err(format!("cross-correlating `{}`", r.name)))?;
    let p = c.peak();
    let d = if subsample {
        p.lag_refined.clamp(lo as f64, hi as f64)
    } else {
        p.lag as f64
    };
    let lag_s = t0 + d * dt;
    let at_bound = (p.lag == lo || p.lag == hi) && lo < hi;
    let suspect = if at_bound {
        Some(format!(
            "alignment: the cross-correlation peak of `{}` (ρ = {:.3}) lies at the bound of the lags searched, {lag_s:.4} s of ±{max_lag_s} s (alignment.max_lag_s): the true lag may be beyond it; widen alignment.max_lag_s or give alignment.offset_s",
            r.name, p.coefficient
        ))
    } else if p.coefficient < MIN_PEAK_COEFFICIENT {
        Some(format!(
            "alignment: the cross-correlation peak of `{}` is weak (ρ = {:.3}, below {MIN_PEAK_COEFFICIENT}): the lag {lag_s:.4} s may be a side lobe (is the true lag within ±{max_lag_s} s, alignment.max_lag_s? are the course and speed right?)",
            r.name, p.coefficient
        ))
    } else {
        None
    };
    Ok(Lag {
        lag_s,
        lag_samples: lag_s / dt,
        correlated: Some((r.name.clone(), p.coefficient)),
        subsample,
        suspect,
    })
}

/// `|H_out / H_in|` of the linear model at `f_hz` for the road at the test speed.
fn model_ratio(set: &MeasurementSet, input: &str, output: &str, f_hz: f64) -> Option<f64> {
    let model = Model::from_vehicle(&set.vehicle);
    let out = LinearOutput::by_name(&set.vehicle, &model, output).ok()?;
    let inp = LinearOutput::by_name(&set.vehicle, &model, input).ok()?;
    let road = FrfInput::Road {
        speed_mps: kmh_to_mps(set.speed_kmh),
        right_phase_rad: 0.0,
    };
    let p = frequency_response(&set.vehicle, &model, &out, Some(&inp), road, &[f_hz]).ok()?;
    p.first().map(|p| p.magnitude())
}

/// The paper's two paths (Tables 11, 12) where both ends were measured.
fn paths(
    set: &MeasurementSet,
    channels: &[ChannelComparison],
    fs_hz: f64,
) -> Result<Vec<PathTransmissibility>, MeasuredError> {
    let l1 = set
        .vehicle
        .side_stations(Side::Left)
        .next()
        .map(|s| format!("accel_hull_{}", s.name));
    let mut list = Vec::new();
    if let Some(l1) = l1 {
        list.push((
            "wheel station 1 → hull CG (Table 11)",
            l1,
            "accel_hull_cg".to_string(),
        ));
    }
    list.push((
        "hull CG → seat (Table 12)",
        "accel_hull_cg".into(),
        "accel_seat".into(),
    ));
    let mut out = Vec::new();
    for (label, input, output) in list {
        let find = |loc: &str| channels.iter().find(|c| c.location == loc);
        let (Some(i), Some(o)) = (find(&input), find(&output)) else {
            continue;
        };
        // A flat input has no dominant frequency and no H1 (NaN, undefined).
        let f = i.measured_dominant_hz;
        let nan = (f64::NAN, f64::NAN);
        let (mh, mc) = if i.measured_flat {
            nan
        } else {
            h1_at(&i.measured, &o.measured, fs_hz, f, label)?
        };
        let (sh, sc) = if i.measured_flat || i.simulated_flat {
            nan
        } else {
            h1_at(&i.simulated, &o.simulated, fs_hz, f, label)?
        };
        let model_frf = if i.measured_flat {
            None
        } else {
            model_ratio(set, &input, &output, f).filter(|h| h.is_finite())
        };
        out.push(PathTransmissibility {
            label: label.to_string(),
            input,
            output,
            measured_pp_ratio: ratio(
                o.measured_stats.peak_to_peak,
                i.measured_stats.peak_to_peak,
                i.measured_flat,
            ),
            simulated_pp_ratio: ratio(
                o.simulated_stats.peak_to_peak,
                i.simulated_stats.peak_to_peak,
                i.simulated_flat,
            ),
            frequency_hz: f,
            measured_h1: mh,
            measured_coherence: mc,
            simulated_h1: sh,
            simulated_coherence: sc,
            model_frf,
        });
    }
    Ok(out)
}
