//! What a calibration fits: named modes of the model and measured channels,
//! each turned into relative residuals `r = √w (model − target) / target`
//! (weight `w`, default 1), so that hertz, damping ratios and m/s² mix.
//!
//! **Mode targets.** The mode of a named motion (`hull bounce`, `wheel L3
//! bounce`) is, at the initial vehicle, the undamped mode in which that
//! coordinate holds the largest kinetic-energy share
//! ([`modal::assign_modes_to_dofs`]); its shape is kept as the reference.
//! At every later vehicle the target follows the undamped mode with the
//! largest mass-weighted MAC to that reference ([`modal::mac`]), so it stays
//! with its mode when frequencies cross. `frequency_hz` is compared with
//! that mode's undamped natural frequency; `damping_ratio` with the damping
//! ratio of the oscillatory damped mode whose kinetic-energy shares overlap
//! the tracked mode's most (`Σⱼ √(e_j e'_j)`, the Bhattacharyya coefficient
//! of the two share vectors).
//!
//! **Measured targets.** The set's test is simulated with the vehicle being
//! fitted ([`measured::compare()`] on the set with its vehicle replaced). The
//! lag is found once, at the initial vehicle, by the manifest's method, and
//! then held fixed (as a given offset), so the comparison window and the
//! residual count stay the same and the residuals are smooth in the
//! parameters. Per channel `c`, over the comparison window (conditioned as
//! the manifest says):
//! - `rms`: one residual `√w (RMS_sim − RMS_meas) / RMS_meas`;
//! - `psd`: for each Welch bin `f_k` in `band_hz` (default
//!   [`DEFAULT_BAND_HZ`]), `√(w / K) ln(S_sim(f_k) / S_meas(f_k))` (`K` bins;
//!   the log ratio is the relative error for small errors, and the `1/K`
//!   makes a channel's spectrum weigh like one target);
//! - `time`: for each window sample `j` of `N`,
//!   `√(w / N) (s_j − m_j) / RMS_meas` (so a channel's sum of squares is its
//!   normalised mean-square error).

use serde::Serialize;

use crate::measured::{self, Alignment, ChannelComparison, MeasuredError, MeasurementSet};
use crate::modal::{self, DampedMode, ModalError, UndampedMode};
use crate::model::{Dof, Model};
use crate::vehicle::Vehicle;

/// Band of a `psd` target when the file gives none, Hz.
pub const DEFAULT_BAND_HZ: (f64, f64) = (0.5, 20.0);

crate::input::choice! {
    /// `quantity` of a measured target.
    pub enum MeasuredQuantity("quantity") {
        /// RMS over the comparison window.
        Rms = "rms",
        /// Log-PSD over a band.
        Psd = "psd",
        /// The aligned time history.
        Time = "time",
    }
}

/// A named mode's frequency (and optionally damping ratio).
#[derive(Clone, Debug)]
pub struct ModeTarget {
    /// The motion as the file names it (`hull bounce`).
    pub mode: String,
    /// Its coordinate.
    pub dof: Dof,
    /// Target undamped natural frequency, Hz.
    pub frequency_hz: f64,
    /// Target damping ratio, if any.
    pub damping_ratio: Option<f64>,
    /// Weight `w`.
    pub weight: f64,
}

/// Channels of a measurement set.
#[derive(Clone, Debug)]
pub struct MeasuredTarget {
    /// The manifest as the file names it.
    pub manifest: String,
    /// The set (its vehicle replaced by the one being fitted).
    pub set: Box<MeasurementSet>,
    /// Channel names of the manifest.
    pub channels: Vec<String>,
    /// What is compared.
    pub quantity: MeasuredQuantity,
    /// Band of a `psd` target, Hz.
    pub band_hz: (f64, f64),
    /// Weight `w`.
    pub weight: f64,
}

/// One target of a calibration file.
#[derive(Clone, Debug)]
pub enum Target {
    /// `kind = "mode"`.
    Mode(ModeTarget),
    /// `kind = "measured"`.
    Measured(MeasuredTarget),
}

/// One row of the before/after table: a compared quantity of a target.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Row {
    /// `hull bounce frequency`, `hull_cg RMS`, …
    pub name: String,
    /// Unit of `target` and the model values.
    pub unit: &'static str,
    /// The target value (for `psd`, the measured RMS over the band; for
    /// `time`, the measured RMS over the window).
    pub target: f64,
    /// The model's value.
    pub model: f64,
    /// The row's residuals (one for a mode or RMS row).
    #[serde(skip)]
    pub residuals: Vec<f64>,
}

impl Row {
    /// The row's residual as one number: the residual itself for a single
    /// one, else the root of the sum of squares (signed by `model − target`).
    pub fn residual(&self) -> f64 {
        if let [r] = self.residuals[..] {
            return r;
        }
        let s = self.residuals.iter().map(|r| r * r).sum::<f64>().sqrt();
        if self.model < self.target { -s } else { s }
    }
}

/// Why a target cannot be evaluated.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum TargetError {
    /// The modal analysis failed.
    #[error(transparent)]
    Modal(#[from] ModalError),
    /// The comparison with a measurement set failed.
    #[error(transparent)]
    Measured(#[from] MeasuredError),
    /// A mode or channel is missing.
    #[error("{0}")]
    Missing(String),
}

/// `(MAC, index)` of the undamped mode nearest the reference shape.
fn best_mac(reference: &[f64], modes: &[UndampedMode], mass_diag: &[f64]) -> Option<usize> {
    let mut best: Option<(f64, usize)> = None;
    for (k, m) in modes.iter().enumerate() {
        let v = modal::mac(reference, &m.shape, mass_diag);
        if best.is_none_or(|(b, _)| v > b) {
            best = Some((v, k));
        }
    }
    best.map(|(_, k)| k)
}

/// The oscillatory damped mode whose energy shares overlap `shares` most.
fn damped_partner<'a>(shares: &[f64], damped: &'a [DampedMode]) -> Option<&'a DampedMode> {
    let overlap = |d: &DampedMode| -> f64 {
        shares
            .iter()
            .zip(&d.energy_shares)
            .map(|(a, b)| (a * b).max(0.0).sqrt())
            .sum()
    };
    damped
        .iter()
        .filter(|d| d.oscillatory)
        .max_by(|a, b| overlap(a).total_cmp(&overlap(b)))
}

/// `√w (model − target) / target`.
fn relative(model: f64, target: f64, weight: f64) -> f64 {
    weight.sqrt() * (model - target) / target
}

/// The state a fit keeps between evaluations: the reference shape of every
/// mode target and the lag of every measured target, both taken at the
/// initial vehicle.
#[derive(Clone, Debug)]
pub struct Tracker {
    /// Per target: the reference shape (mode targets).
    shapes: Vec<Option<Vec<f64>>>,
    /// Per target: the set with the lag held fixed (measured targets).
    sets: Vec<Option<MeasurementSet>>,
}

impl Tracker {
    /// Reference shapes and lags at the initial vehicle `v` (model `model`).
    ///
    /// # Errors
    /// [`TargetError`] when the modal analysis or a comparison fails, or the
    /// model has no mode for a target.
    pub fn new(targets: &[Target], v: &Vehicle, model: &Model) -> Result<Self, TargetError> {
        let undamped = modal::undamped(model)?;
        let shares: Vec<&[f64]> = undamped
            .iter()
            .map(|m| m.energy_shares.as_slice())
            .collect();
        let mut shapes = Vec::with_capacity(targets.len());
        let mut sets = Vec::with_capacity(targets.len());
        for t in targets {
            match t {
                Target::Mode(m) => {
                    let k = modal::assign_modes_to_dofs(&shares, &[m.dof])[0].ok_or_else(|| {
                        TargetError::Missing(format!("the model has no mode for `{}`", m.mode))
                    })?;
                    shapes.push(Some(undamped[k].shape.clone()));
                    sets.push(None);
                }
                Target::Measured(m) => {
                    let mut set = (*m.set).clone();
                    set.vehicle = v.clone();
                    let c = compare(&set)?;
                    set.alignment = Alignment::Offset { lag_s: c.lag.lag_s };
                    shapes.push(None);
                    sets.push(Some(set));
                }
            }
        }
        Ok(Self { shapes, sets })
    }

    /// The rows of every target for vehicle `v` (model `model`).
    ///
    /// # Errors
    /// [`TargetError`] when the modal analysis or a comparison fails.
    pub fn rows(
        &self,
        targets: &[Target],
        v: &Vehicle,
        model: &Model,
    ) -> Result<Vec<Row>, TargetError> {
        let need_modes = targets.iter().any(|t| matches!(t, Target::Mode(_)));
        let need_damped = targets
            .iter()
            .any(|t| matches!(t, Target::Mode(m) if m.damping_ratio.is_some()));
        let undamped = if need_modes {
            modal::undamped(model)?
        } else {
            Vec::new()
        };
        let damped = if need_damped {
            modal::damped(model)?
        } else {
            Vec::new()
        };
        let mut rows = Vec::new();
        for (k, t) in targets.iter().enumerate() {
            match t {
                Target::Mode(m) => {
                    let reference = self.shapes[k].as_deref().expect("a mode target's shape");
                    let i = best_mac(reference, &undamped, &model.mass_diag)
                        .ok_or_else(|| TargetError::Missing("the model has no modes".into()))?;
                    mode_rows(m, &undamped[i], &damped, &mut rows)?;
                }
                Target::Measured(m) => {
                    let mut set = self.sets[k].clone().expect("a measured target's set");
                    set.vehicle = v.clone();
                    let c = compare(&set)?;
                    for name in &m.channels {
                        let ch = c.channels.iter().find(|c| &c.name == name).ok_or_else(|| {
                            TargetError::Missing(format!("no channel `{name}` in the comparison"))
                        })?;
                        rows.push(channel_row(m, ch));
                    }
                }
            }
        }
        Ok(rows)
    }
}

/// The frequency row and, if asked, the damping row of a mode target.
fn mode_rows(
    m: &ModeTarget,
    mode: &UndampedMode,
    damped: &[DampedMode],
    rows: &mut Vec<Row>,
) -> Result<(), TargetError> {
    rows.push(Row {
        name: format!("{} frequency", m.mode),
        unit: "Hz",
        target: m.frequency_hz,
        model: mode.frequency_hz,
        residuals: vec![relative(mode.frequency_hz, m.frequency_hz, m.weight)],
    });
    if let Some(zeta) = m.damping_ratio {
        let d = damped_partner(&mode.energy_shares, damped).ok_or_else(|| {
            TargetError::Missing(format!("no oscillatory damped mode for `{}`", m.mode))
        })?;
        rows.push(Row {
            name: format!("{} damping ratio", m.mode),
            unit: "1",
            target: zeta,
            model: d.damping_ratio,
            residuals: vec![relative(d.damping_ratio, zeta, m.weight)],
        });
    }
    Ok(())
}

/// A set compared with its simulation; an alignment failure is an input
/// error at the manifest's lag field, as `trackride compare` reports it.
fn compare(set: &MeasurementSet) -> Result<measured::Comparison, MeasuredError> {
    measured::compare(set).map_err(|e| match e {
        MeasuredError::Alignment(reason) => MeasuredError::Input(set.lag_field.error(reason)),
        other => other,
    })
}

/// RMS of a signal.
fn rms(x: &[f64]) -> f64 {
    (x.iter().map(|v| v * v).sum::<f64>() / x.len().max(1) as f64).sqrt()
}

/// The row of one channel of a measured target (see the module documentation).
fn channel_row(m: &MeasuredTarget, ch: &ChannelComparison) -> Row {
    let w = m.weight;
    match m.quantity {
        MeasuredQuantity::Rms => {
            let (t, s) = (ch.measured_stats.rms, ch.simulated_stats.rms);
            Row {
                name: format!("{} RMS", ch.name),
                unit: ch.unit,
                target: t,
                model: s,
                residuals: vec![relative(s, t, w)],
            }
        }
        MeasuredQuantity::Psd => {
            let (lo, hi) = m.band_hz;
            let (mp, sp) = (&ch.measured_psd, &ch.simulated_psd);
            let bins: Vec<usize> = (0..mp.freq_hz.len())
                .filter(|&k| mp.freq_hz[k] >= lo && mp.freq_hz[k] <= hi)
                .collect();
            let kk = bins.len().max(1) as f64;
            let band_rms = |p: &crate::dsp::Psd| {
                (bins.iter().map(|&k| p.density[k]).sum::<f64>() * p.resolution_hz).sqrt()
            };
            let residuals = bins
                .iter()
                .map(|&k| {
                    let ratio =
                        sp.density[k].max(f64::MIN_POSITIVE) / mp.density[k].max(f64::MIN_POSITIVE);
                    (w / kk).sqrt() * ratio.ln()
                })
                .collect();
            Row {
                name: format!("{} PSD {lo}–{hi} Hz (band RMS)", ch.name),
                unit: ch.unit,
                target: band_rms(mp),
                model: band_rms(sp),
                residuals,
            }
        }
        MeasuredQuantity::Time => {
            let t = rms(&ch.measured);
            let n = ch.measured.len().max(1) as f64;
            let residuals = ch
                .measured
                .iter()
                .zip(&ch.simulated)
                .map(|(m, s)| (w / n).sqrt() * (s - m) / t)
                .collect();
            Row {
                name: format!("{} time history (RMS)", ch.name),
                unit: ch.unit,
                target: t,
                model: rms(&ch.simulated),
                residuals,
            }
        }
    }
}

/// The channel names of a set, for messages.
pub fn channel_names(set: &MeasurementSet) -> Vec<&str> {
    set.records.iter().map(|r| r.name.as_str()).collect()
}
