//! Pitch rates on the sine: what the wheelbase delay does to them, and
//! which reading of the paper's rate tables (the model with or without the
//! delay, the paper's unit as printed or as rad/s) explains them best.

use serde::Serialize;

use crate::model::Dof;
use crate::paper::{self, Location, Rotation};
use crate::terrain::Surface;
use crate::vehicle::Side;

use super::super::paper_study::Study;
use super::super::run::{Run, RunKind};
use super::super::tracks::{TrackKey, location_channel};
use super::gm_factor;

/// How the paper's rate numbers are read.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum RateUnit {
    /// deg/s, as printed.
    DegPerS,
    /// rad/s under a deg/s heading.
    RadPerS,
}

impl RateUnit {
    /// The factor that turns the paper's number into rad/s (the model's unit).
    pub fn to_rad_per_s(self) -> f64 {
        match self {
            RateUnit::DegPerS => crate::units::deg_to_rad(1.0),
            RateUnit::RadPerS => 1.0,
        }
    }
}

/// One reading of the paper's rate tables, with the typical factor
/// ([`gm_factor`] over the paper's four numbers: exp./sim., p-p/RMS)
/// between the model's run and the paper per track and rotation.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RateReading {
    /// The model's run: [`RunKind::Linear`] (with the wheelbase delay) or
    /// [`RunKind::Undelayed`].
    pub run: RunKind,
    /// The paper's unit read as.
    pub paper_read_as: RateUnit,
    /// Sine pitch (Table 8).
    pub sine_pitch: Option<f64>,
    /// Sine roll (Table 8).
    pub sine_roll: Option<f64>,
    /// APG pitch (Table 10).
    pub apg_pitch: Option<f64>,
    /// APG roll (Table 10).
    pub apg_roll: Option<f64>,
}

/// The readings compared, in order: delayed and undelayed as printed,
/// delayed and undelayed as rad/s.
pub fn pitch_readings() -> [(RunKind, RateUnit); 4] {
    [
        (RunKind::Linear, RateUnit::DegPerS),
        (RunKind::Undelayed, RateUnit::DegPerS),
        (RunKind::Linear, RateUnit::RadPerS),
        (RunKind::Undelayed, RateUnit::RadPerS),
    ]
}

/// A row of Table 7 beside the delayed and undelayed linear runs.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct AccelerationRow {
    /// Where.
    pub location: Location,
    /// Paper, measured, as printed.
    pub experimental_pp: f64,
    /// Paper, simulated, as printed.
    pub simulated_pp: f64,
    /// Linear run with the wheelbase delay, m/s².
    pub delayed_pp: Option<f64>,
    /// Linear run without it, m/s².
    pub undelayed_pp: Option<f64>,
}

/// A row of Table 8 beside the delayed and undelayed linear runs.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RateRow {
    /// Which rotation.
    pub rotation: Rotation,
    /// Paper, measured, "deg/s".
    pub experimental_pp_deg_s: f64,
    /// Paper, simulated, "deg/s".
    pub simulated_pp_deg_s: f64,
    /// Linear run with the wheelbase delay, rad/s.
    pub delayed_pp: Option<f64>,
    /// Linear run without it, rad/s.
    pub undelayed_pp: Option<f64>,
}

/// Table 8's pitch row beside the three sine runs.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PitchRow {
    /// The paper's row.
    pub paper: paper::RateRow,
    /// Peak-to-peak pitch rate, linear with the delay, rad/s.
    pub delayed_pp: f64,
    /// Peak-to-peak pitch rate, nonlinear, rad/s.
    pub nonlinear_pp: f64,
    /// Peak-to-peak pitch rate, undelayed, rad/s.
    pub undelayed_pp: f64,
    /// RMS pitch rate, linear with the delay, rad/s (NaN if missing).
    pub delayed_rms: f64,
    /// RMS pitch rate, nonlinear, rad/s (NaN if missing).
    pub nonlinear_rms: f64,
}

/// Pitch rates on the sine.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PitchRates {
    /// Span of the left stations, m.
    pub wheelbase_m: f64,
    /// Wavelength of the sine, m.
    pub wavelength_m: f64,
    /// Phase between the front and rear wheels, `360° · wheelbase / λ`.
    pub phase_deg: f64,
    /// Excitation frequency `v / λ`, Hz.
    pub excitation_hz: f64,
    /// Undamped pitch mode, Hz (0 when no mode is pitch-dominated).
    pub pitch_mode_hz: f64,
    /// Table 7 beside the delayed and undelayed runs.
    pub accelerations: Vec<AccelerationRow>,
    /// Table 8 beside the delayed and undelayed runs.
    pub rates: Vec<RateRow>,
    /// [`gm_factor`] of the delayed run over Table 7 (simulated).
    pub acceleration_factor_delayed: Option<f64>,
    /// [`gm_factor`] of the undelayed run over Table 7 (simulated).
    pub acceleration_factor_undelayed: Option<f64>,
    /// The four readings of [`pitch_readings`].
    pub readings: Vec<RateReading>,
    /// The reading (index into `readings`) that fits the sine pitch best, and its factor.
    pub best_pitch: Option<(usize, f64)>,
    /// The reading that fits the sine roll best, and its factor.
    pub best_roll: Option<(usize, f64)>,
    /// The paper's pitch row with the runs, when all are there.
    pub pitch: Option<PitchRow>,
    /// The paper's pitch row.
    pub paper_pitch: Option<paper::RateRow>,
    /// Peak-to-peak pitch rate of the delayed linear run, rad/s.
    pub delayed_pitch_pp: Option<f64>,
}

fn rate_channel(rot: Rotation) -> &'static str {
    match rot {
        Rotation::Pitch => "pitch_rate",
        Rotation::Roll => "roll_rate",
    }
}

/// [`gm_factor`] between a run's rate (rad/s) and a rate table's four numbers
/// scaled to rad/s.
fn factor(run: &Run, rot: Rotation, scale: f64, rows: &[paper::RateRow]) -> Option<f64> {
    let r = rows.iter().find(|r| r.rotation == rot)?;
    let ch = rate_channel(rot);
    let (pp, rms) = (run.pp(ch)?, run.rms(ch)?);
    gm_factor(&[
        (pp, scale * r.experimental_pp_deg_s),
        (rms, scale * r.experimental_rms_deg_s),
        (pp, scale * r.simulated_pp_deg_s),
        (rms, scale * r.simulated_rms_deg_s),
    ])
}

fn readings(s: &Study) -> Vec<RateReading> {
    let sine = s.track(TrackKey::Sine);
    let apg = s.track(TrackKey::Apg);
    pitch_readings()
        .into_iter()
        .map(|(run, unit)| {
            let scale = unit.to_rad_per_s();
            RateReading {
                run,
                paper_read_as: unit,
                sine_pitch: factor(
                    sine.run(run),
                    Rotation::Pitch,
                    scale,
                    &paper::TABLE8_SINE_RATES,
                ),
                sine_roll: factor(
                    sine.run(run),
                    Rotation::Roll,
                    scale,
                    &paper::TABLE8_SINE_RATES,
                ),
                apg_pitch: factor(
                    apg.run(run),
                    Rotation::Pitch,
                    scale,
                    &paper::TABLE10_APG_RATES,
                ),
                apg_roll: factor(
                    apg.run(run),
                    Rotation::Roll,
                    scale,
                    &paper::TABLE10_APG_RATES,
                ),
            }
        })
        .collect()
}

/// The first reading with the smallest factor.
fn best(values: impl Iterator<Item = Option<f64>>) -> Option<(usize, f64)> {
    let mut out: Option<(usize, f64)> = None;
    for (i, f) in values.enumerate() {
        if let Some(f) = f
            && out.is_none_or(|(_, b)| f < b)
        {
            out = Some((i, f));
        }
    }
    out
}

impl PitchRates {
    /// From the sine and APG runs.
    pub fn of(s: &Study) -> Self {
        let v = s.vehicle;
        let sine = s.track(TrackKey::Sine);
        let del = sine.run(RunKind::Linear);
        let nl = sine.run(RunKind::Nonlinear);
        let und = sine.run(RunKind::Undelayed);
        let xs: Vec<f64> = v.side_stations(Side::Left).map(|x| x.x_m.value).collect();
        let wheelbase = xs.iter().copied().fold(f64::NEG_INFINITY, f64::max)
            - xs.iter().copied().fold(f64::INFINITY, f64::min);
        let lambda = match &sine.course.surface {
            Surface::Sine(sn) => sn.wavelength_m,
            _ => paper::SINE_WAVELENGTH_M,
        };
        let paper_pitch = paper::TABLE8_SINE_RATES
            .iter()
            .find(|r| r.rotation == Rotation::Pitch)
            .copied();
        let accelerations: Vec<AccelerationRow> = paper::TABLE7_SINE_ACCELERATIONS
            .iter()
            .filter_map(|r| {
                let ch = location_channel(v, r.location)?;
                Some(AccelerationRow {
                    location: r.location,
                    experimental_pp: r.experimental_pp,
                    simulated_pp: r.simulated_pp,
                    delayed_pp: del.pp(&ch),
                    undelayed_pp: und.pp(&ch),
                })
            })
            .collect();
        let pairs = |pick: fn(&AccelerationRow) -> Option<f64>| -> Vec<(f64, f64)> {
            accelerations
                .iter()
                .filter(|r| r.delayed_pp.is_some() && r.undelayed_pp.is_some())
                .filter_map(|r| pick(r).map(|x| (x, r.simulated_pp)))
                .collect()
        };
        let rates = paper::TABLE8_SINE_RATES
            .iter()
            .map(|r| RateRow {
                rotation: r.rotation,
                experimental_pp_deg_s: r.experimental_pp_deg_s,
                simulated_pp_deg_s: r.simulated_pp_deg_s,
                delayed_pp: del.pp(rate_channel(r.rotation)),
                undelayed_pp: und.pp(rate_channel(r.rotation)),
            })
            .collect();
        let readings = readings(s);
        let pitch = match (
            paper_pitch,
            del.pp("pitch_rate"),
            nl.pp("pitch_rate"),
            und.pp("pitch_rate"),
        ) {
            (Some(paper), Some(d), Some(n), Some(u)) => Some(PitchRow {
                paper,
                delayed_pp: d,
                nonlinear_pp: n,
                undelayed_pp: u,
                delayed_rms: del.rms("pitch_rate").unwrap_or(f64::NAN),
                nonlinear_rms: nl.rms("pitch_rate").unwrap_or(f64::NAN),
            }),
            _ => None,
        };
        Self {
            wheelbase_m: wheelbase,
            wavelength_m: lambda,
            phase_deg: 360.0 * wheelbase / lambda,
            excitation_hz: s.speed_mps / lambda,
            pitch_mode_hz: s
                .undamped
                .iter()
                .find(|m| m.dominant_dof == Dof::HULL_PITCH)
                .map_or(0.0, |m| m.frequency_hz),
            acceleration_factor_delayed: gm_factor(&pairs(|r| r.delayed_pp)),
            acceleration_factor_undelayed: gm_factor(&pairs(|r| r.undelayed_pp)),
            accelerations,
            rates,
            best_pitch: best(readings.iter().map(|r| r.sine_pitch)),
            best_roll: best(readings.iter().map(|r| r.sine_roll)),
            readings,
            pitch,
            paper_pitch,
            delayed_pitch_pp: del.pp("pitch_rate"),
        }
    }
}
