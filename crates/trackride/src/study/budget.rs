//! What the study records and how big it is, known before any run: the
//! channels the study and its report read ([`recorded_channels`]), and the
//! memory of the runs and the work of the ride-limit curve
//! ([`Estimate::of`], [`check`]).

use serde::Serialize;

use crate::mobility::ride_limit::{self, RideLimitSettings, Work};
use crate::paper;
use crate::sim::MAX_SAMPLES;
use crate::{Model, Vehicle};

use super::StudyError;
use super::ride_limit::CLASSES;
use super::run::{DURATION_S, RunKind};
use super::steps::Steps;
use super::tracks::{TrackKey, location_channel, station_channel};

/// Simulations over the tracks: every run kind over every track.
pub const RUNS: usize = TrackKey::ALL.len() * RunKind::ALL.len();

/// PSD curves the report draws from the runs (four locations, two runs,
/// two tracks), each held while it is drawn.
const PSD_CURVES: usize = 16;

/// The channels every run of the study records, in output order of kind:
/// the rows of the paper's Tables 7 and 9 ([`location_channel`]), the hull
/// over stations 1 and 2, the seat floor, the pitch and roll rates, the
/// total and dynamic force into the hull, and each station's suspension
/// force and lift-off state (the station-force table and the lift-off
/// share). The study and the report read no other channel; a vehicle of
/// many stations records 2 per station instead of 7.
pub fn recorded_channels(vehicle: &Vehicle) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    let mut push = |name: String| {
        if !out.contains(&name) {
            out.push(name);
        }
    };
    for row in paper::TABLE7_SINE_ACCELERATIONS
        .iter()
        .chain(&paper::TABLE9_APG_ACCELERATIONS)
    {
        if let Some(c) = location_channel(vehicle, row.location) {
            push(c);
        }
    }
    for k in 1..=2 {
        if let Some(c) = station_channel(vehicle, k) {
            push(c);
        }
    }
    for name in [
        "accel_hull_cg",
        "accel_seat",
        "accel_seat_floor",
        "pitch_rate",
        "roll_rate",
        "hull_force_total",
        "hull_force_dyn",
    ] {
        push(name.to_string());
    }
    for s in &vehicle.stations {
        push(format!("susp_force_{}", s.name));
        push(format!("lift_off_{}", s.name));
    }
    out
}

/// The size of a study, estimated before any run.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Estimate {
    /// Output samples of each run over a track (`DURATION_S / dt + 1`).
    pub samples_per_run: f64,
    /// Channels each run records ([`recorded_channels`]).
    pub channels: usize,
    /// Memory of the runs, bytes: [`RUNS`] × samples × (channels + 1,
    /// time included) × 8 B, and the report's PSDs (half the samples × 8 B
    /// each).
    pub memory_bytes: f64,
    /// The ride-limit curve's settings (the study's step).
    pub ride_limit: RideLimitSettings,
    /// Work of the ride-limit curve over [`CLASSES`].
    pub ride_limit_work: Work,
}

impl Estimate {
    /// The estimate for `vehicle` (assembled as `model`) with `steps`.
    pub fn of(vehicle: &Vehicle, model: &Model, steps: Steps) -> Self {
        let samples = (DURATION_S / steps.tracks_s).round() + 1.0;
        let channels = recorded_channels(vehicle).len();
        let values =
            RUNS as f64 * samples * (channels as f64 + 1.0) + PSD_CURVES as f64 * 0.5 * samples;
        let ride_limit = super::ride_limit::curve_settings(steps.ride_limit_s);
        let ride_limit_work = Work::estimate(vehicle, model, CLASSES.count(), &ride_limit, None);
        Self {
            samples_per_run: samples,
            channels,
            memory_bytes: 8.0 * values,
            ride_limit,
            ride_limit_work,
        }
    }
}

/// Check the size of the study of `vehicle` with `steps` before any run:
/// each run over a track within [`MAX_SAMPLES`], the runs' memory
/// ([`Estimate::memory_bytes`]) within `max_memory_bytes`, and the
/// ride-limit curve as [`ride_limit::check_work`].
///
/// # Errors
/// [`StudyError::TooManySamples`], [`StudyError::Memory`], or
/// [`StudyError::RideLimit`] with the curve's
/// [`crate::mobility::RideLimitError::TooManySamples`] or
/// [`crate::mobility::RideLimitError::TooMuchWork`].
pub fn check(
    vehicle: &Vehicle,
    model: &Model,
    steps: Steps,
    max_memory_bytes: f64,
) -> Result<Estimate, StudyError> {
    let e = Estimate::of(vehicle, model, steps);
    if e.samples_per_run > MAX_SAMPLES as f64 {
        return Err(StudyError::TooManySamples {
            dt_s: steps.tracks_s,
            samples: e.samples_per_run,
        });
    }
    if e.memory_bytes > max_memory_bytes {
        return Err(StudyError::Memory {
            dt_s: steps.tracks_s,
            samples: e.samples_per_run,
            channels: e.channels,
            bytes: e.memory_bytes,
            max_bytes: max_memory_bytes,
        });
    }
    ride_limit::check_work(vehicle, model, CLASSES.count(), &e.ride_limit, None)?;
    Ok(e)
}
