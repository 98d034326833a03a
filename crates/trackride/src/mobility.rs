//! Ride-limiting speed: the speed at which a ride measure (absorbed
//! power, peak seat acceleration) reaches a limit, found by a coarse scan
//! followed by bracketed root finding ([`limit_speed`]).
//!
//! - [`roughness`]: roughness levels (ISO 8608 class or RMS height) and the
//!   seeded random road of each.
//! - [`ride_limit`]: absorbed power at the seat over such a road, the speed at
//!   which it reaches a limit, and the whole curve over levels in parallel.
//! - [`obstacle`]: peak seat acceleration over a half-round obstacle and the
//!   speed at which it reaches a limit.
//!
//! Shared by the three: the [`RideLimitError`] of every analysis, the checks
//! of their settings, and the simulator that records the seat channel only.

pub mod obstacle;
pub mod ride_limit;
pub mod roughness;

pub use obstacle::{ObstacleSettings, obstacle_limit_speed, peak_seat_accel_mps2};
pub use ride_limit::{
    LevelResult, Progress, RideLimitSettings, Study, absorbed_power_w, ride_limit_speed, study,
};
pub use roughness::RoughnessLevel;

use std::ops::Range;

use serde::Serialize;
use thiserror::Error;

use crate::metrics::Window;
use crate::model::Model;
use crate::sim::{RoadInput, SimError, Simulator, Solver};
use crate::terrain::Course;
use crate::vehicle::Vehicle;

/// The seat acceleration channel every ride-limit run records and evaluates.
pub const SEAT_CHANNEL: &str = "accel_seat";

/// Errors of the ride-limit analyses.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum RideLimitError {
    /// A setting is out of range.
    #[error("{name} = {value}: {reason}")]
    BadSetting {
        /// Setting name.
        name: &'static str,
        /// Its value (NaN when not a number, e.g. a class letter).
        value: f64,
        /// Why it is rejected.
        reason: String,
    },
    /// The simulation settings are invalid for the model.
    #[error(transparent)]
    Sim(#[from] SimError),
    /// The search for one level failed.
    #[error("{what}: {source}")]
    Search {
        /// The level or obstacle searched.
        what: String,
        /// Cause.
        source: SearchError,
    },
    /// The simulation did not record a channel the analysis needs.
    #[error("the simulation has no channel `{0}`")]
    MissingChannel(&'static str),
    /// The slowest run of a search would record more samples than one run
    /// may ([`crate::sim::MAX_SAMPLES`]).
    #[error(
        "the slowest {what} run, at {speed_mps:.3} m/s, lasts {duration_s:.0} s: {samples:.0} samples at dt = {dt_s} s exceed the limit of {}",
        crate::sim::MAX_SAMPLES
    )]
    TooManySamples {
        /// Which runs: `absorbed-power` or `obstacle`.
        what: &'static str,
        /// Speed of the slowest run, m/s.
        speed_mps: f64,
        /// Its simulated time, s.
        duration_s: f64,
        /// Output step, s.
        dt_s: f64,
        /// Its output samples.
        samples: f64,
    },
    /// The runs of a study would be more work than
    /// [`ride_limit::MAX_STATE_STEPS`] (estimated before any run,
    /// [`ride_limit::Work`]).
    #[error(
        "about {:.2e} state-steps ({} runs of up to {:.3e} steps of {} states), above the budget of {:.0e}",
        work.state_steps, work.runs, work.longest_steps, work.states, ride_limit::MAX_STATE_STEPS
    )]
    TooMuchWork {
        /// The estimate.
        work: ride_limit::Work,
    },
}

/// Errors of the speed search.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum SearchError {
    /// The search range or settings are invalid.
    #[error("{0}")]
    BadRange(String),
    /// The measure could not be evaluated at a speed.
    #[error("at {speed_mps:.3} m/s: {message}")]
    Evaluation {
        /// Speed, m/s.
        speed_mps: f64,
        /// Cause.
        message: String,
    },
}

/// `value` must be positive and finite, else [`RideLimitError::BadSetting`].
fn positive(name: &'static str, value: f64, unit: &str) -> Result<(), RideLimitError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(RideLimitError::BadSetting {
            name,
            value,
            reason: format!("must be a positive number of {unit}"),
        })
    }
}

/// `value` must be zero or positive and finite, else [`RideLimitError::BadSetting`].
fn non_negative(name: &'static str, value: f64, unit: &str) -> Result<(), RideLimitError> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(RideLimitError::BadSetting {
            name,
            value,
            reason: format!("must be zero or a positive number of {unit}"),
        })
    }
}

/// `value` must not exceed `max` (a guard against unit slips), else
/// [`RideLimitError::BadSetting`].
fn at_most(name: &'static str, value: f64, max: f64, unit: &str) -> Result<(), RideLimitError> {
    if value <= max {
        Ok(())
    } else {
        Err(RideLimitError::BadSetting {
            name,
            value,
            reason: format!("above the largest accepted, {max} {unit}"),
        })
    }
}

/// The seat acceleration of one run and the samples of its metrics window.
struct SeatRecord {
    /// Seat acceleration, m/s², from t = 0.
    pub accel_mps2: Vec<f64>,
    /// Samples from the front wheel reaching the course to the end of the run.
    pub window: Range<usize>,
}

/// A simulator of `vehicle` at output step `dt_s` with `solver` that
/// records only the seat acceleration: prepared once (static equilibrium,
/// force model, discretisation) for every run of a search.
///
/// # Errors
/// [`RideLimitError::Sim`] when the step or solver settings are refused or
/// the vehicle has no static equilibrium.
fn seat_simulator<'v>(
    vehicle: &'v Vehicle,
    model: &Model,
    dt_s: f64,
    solver: Solver,
) -> Result<Simulator<'v>, RideLimitError> {
    Ok(Simulator::new(
        vehicle,
        model,
        dt_s,
        solver,
        Some(&[SEAT_CHANNEL]),
    )?)
}

/// Run `sim` over `course` at `speed_mps` for `duration_s`; the seat
/// acceleration and the samples from the front wheel reaching the course.
fn seat_record(
    sim: &Simulator<'_>,
    vehicle: &Vehicle,
    course: &Course,
    speed_mps: f64,
    duration_s: f64,
) -> Result<SeatRecord, RideLimitError> {
    let road = RoadInput::new(vehicle, course, speed_mps);
    let response = sim.run(&road, speed_mps, duration_s, &mut |_| {})?;
    let (i0, i1) = Window::default_for(&response).indices(&response.time_s);
    let seat = response
        .channels
        .into_iter()
        .find(|c| c.name == SEAT_CHANNEL)
        .ok_or(RideLimitError::MissingChannel(SEAT_CHANNEL))?;
    Ok(SeatRecord {
        accel_mps2: seat.data,
        window: i0..i1,
    })
}

/// The outcome of a ride-limit search.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub enum LimitSpeed {
    /// The measure reaches the limit at `speed_mps`, bracketed by `[lo, hi]`.
    Found {
        /// Speed at which measure = limit, m/s.
        speed_mps: f64,
        /// Final bracket, m/s.
        bracket_mps: [f64; 2],
        /// Measure at the solution.
        value: f64,
        /// Evaluations used.
        evaluations: usize,
    },
    /// Already above the limit at the lowest speed searched.
    BelowRange {
        /// Lowest speed, m/s.
        speed_mps: f64,
        /// Measure there.
        value: f64,
        /// Evaluations used (1).
        evaluations: usize,
    },
    /// Still below the limit at every scan speed up to the highest searched.
    BeyondRange {
        /// Highest speed, m/s.
        speed_mps: f64,
        /// Measure there.
        value: f64,
        /// Evaluations used (the scan points).
        evaluations: usize,
    },
}

impl LimitSpeed {
    /// Evaluations of the measure the search used.
    pub fn evaluations(&self) -> usize {
        match self {
            LimitSpeed::Found { evaluations, .. }
            | LimitSpeed::BelowRange { evaluations, .. }
            | LimitSpeed::BeyondRange { evaluations, .. } => *evaluations,
        }
    }

    /// The speed found, if any.
    pub fn speed_mps(&self) -> Option<f64> {
        match self {
            LimitSpeed::Found { speed_mps, .. } => Some(*speed_mps),
            _ => None,
        }
    }
}

/// Settings of the search.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct SearchSettings {
    /// Lowest speed, m/s.
    pub min_speed_mps: f64,
    /// Highest speed, m/s.
    pub max_speed_mps: f64,
    /// Points of the coarse scan (log-spaced, ≥ 2).
    pub scan_points: usize,
    /// Bracket width at which to stop, m/s.
    pub tolerance_mps: f64,
}

impl Default for SearchSettings {
    fn default() -> Self {
        Self {
            min_speed_mps: 1.0 / 3.6,
            max_speed_mps: 100.0 / 3.6,
            scan_points: 6,
            tolerance_mps: 0.05 / 3.6,
        }
    }
}

impl SearchSettings {
    /// The speeds of the coarse scan, m/s: `v_k = v_min (v_max / v_min)^(k / (n − 1))`,
    /// k = 0 … n − 1, the last exactly `v_max` (empty for fewer than 2 points).
    pub fn scan_speeds_mps(&self) -> Vec<f64> {
        let (lo, hi, n) = (self.min_speed_mps, self.max_speed_mps, self.scan_points);
        if n < 2 {
            return Vec::new();
        }
        let ratio = (hi / lo).powf(1.0 / (n - 1) as f64);
        let mut out = Vec::with_capacity(n);
        for k in 0..n {
            out.push(if k == 0 {
                lo
            } else if k + 1 == n {
                hi
            } else {
                lo * ratio.powi(k as i32)
            });
        }
        out
    }
}

/// Find the lowest speed at which `measure(v)` reaches `limit`: scan
/// `scan_points` log-spaced speeds for the first crossing, then refine it by
/// the Illinois variant of regula falsi (guaranteed bracketing, superlinear)
/// until the bracket is narrower than `tolerance_mps`.
///
/// # Errors
/// [`SearchError::BadRange`] for an invalid range, limit or settings;
/// [`SearchError::Evaluation`] when `measure` fails or returns a non-finite value.
pub fn limit_speed(
    limit: f64,
    settings: SearchSettings,
    mut measure: impl FnMut(f64) -> Result<f64, String>,
) -> Result<LimitSpeed, SearchError> {
    let SearchSettings {
        min_speed_mps: lo,
        max_speed_mps: hi,
        scan_points,
        tolerance_mps,
    } = settings;
    if !(lo > 0.0
        && hi > lo
        && hi.is_finite()
        && scan_points >= 2
        && tolerance_mps > 0.0
        && limit.is_finite())
    {
        return Err(SearchError::BadRange(format!(
            "need 0 < min speed < max speed, ≥ 2 scan points, a positive tolerance and a finite limit (got {lo}, {hi}, {scan_points}, {tolerance_mps}, {limit})"
        )));
    }
    let mut evaluations = 0;
    let mut eval = |v: f64| -> Result<f64, SearchError> {
        evaluations += 1;
        let x = measure(v).map_err(|message| SearchError::Evaluation {
            speed_mps: v,
            message,
        })?;
        if !x.is_finite() {
            return Err(SearchError::Evaluation {
                speed_mps: v,
                message: format!("measure is {x}"),
            });
        }
        Ok(x)
    };
    let scan = settings.scan_speeds_mps();
    let mut v_prev = lo;
    let mut f_prev = eval(lo)?;
    if f_prev >= limit {
        return Ok(LimitSpeed::BelowRange {
            speed_mps: lo,
            value: f_prev,
            evaluations,
        });
    }
    for &v in &scan[1..] {
        let f = eval(v)?;
        if f >= limit {
            // Refine in [v_prev, v] on g = f − limit (g(a) < 0 ≤ g(b)); the
            // Illinois rule halves ga or gb, so the measured values at the
            // bracket ends are kept apart in fa and fb.
            let (mut a, mut fa) = (v_prev, f_prev);
            let (mut b, mut fb) = (v, f);
            let (mut ga, mut gb) = (fa - limit, fb - limit);
            let mut side = 0i8;
            while b - a > tolerance_mps {
                let c = (a * gb - b * ga) / (gb - ga);
                let c = if c > a && c < b { c } else { 0.5 * (a + b) };
                let fc = eval(c)?;
                let gc = fc - limit;
                if gc < 0.0 {
                    a = c;
                    fa = fc;
                    ga = gc;
                    if side == -1 {
                        gb *= 0.5;
                    }
                    side = -1;
                } else {
                    b = c;
                    fb = fc;
                    gb = gc;
                    if side == 1 {
                        ga *= 0.5;
                    }
                    side = 1;
                }
            }
            // Linear interpolation inside the final bracket.
            let speed = if fb > fa {
                a + (limit - fa) * (b - a) / (fb - fa)
            } else {
                b
            };
            let speed = speed.clamp(a, b);
            let value = eval(speed)?;
            return Ok(LimitSpeed::Found {
                speed_mps: speed,
                bracket_mps: [a, b],
                value,
                evaluations,
            });
        }
        v_prev = v;
        f_prev = f;
    }
    Ok(LimitSpeed::BeyondRange {
        speed_mps: hi,
        value: f_prev,
        evaluations,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn settings() -> SearchSettings {
        SearchSettings {
            min_speed_mps: 1.0,
            max_speed_mps: 30.0,
            scan_points: 5,
            tolerance_mps: 1e-6,
        }
    }

    #[test]
    fn scan_speeds_are_log_spaced_and_end_on_the_range() {
        let v = settings().scan_speeds_mps();
        assert_eq!(v.len(), 5);
        assert_eq!((v[0], v[4]), (1.0, 30.0));
        for w in v.windows(2) {
            assert!((w[1] / w[0] - 30f64.powf(0.25)).abs() < 1e-12);
        }
        let none = SearchSettings {
            scan_points: 1,
            ..settings()
        };
        assert!(none.scan_speeds_mps().is_empty());
    }

    #[test]
    fn finds_the_crossing_of_a_monotone_measure() {
        // P(v) = 0.02 v² reaches 6 at v = √300.
        let r = limit_speed(6.0, settings(), |v| Ok(0.02 * v * v)).unwrap();
        let v = r.speed_mps().unwrap();
        assert!((v - 300f64.sqrt()).abs() < 1e-6, "{v}");
        if let LimitSpeed::Found {
            bracket_mps,
            value,
            evaluations,
            ..
        } = r
        {
            assert!(bracket_mps[0] <= v && v <= bracket_mps[1]);
            assert!((value - 6.0).abs() < 1e-5);
            assert!(evaluations < 60, "{evaluations}");
        }
    }

    #[test]
    fn finds_the_first_crossing_of_a_non_monotone_measure() {
        // Peaks near 3 m/s (a resonance), then falls and rises again.
        let f = |v: f64| Ok(5.0 * (-(v - 3.0f64).powi(2)).exp() + 0.01 * v * v);
        let r = limit_speed(2.0, settings(), f).unwrap();
        let v = r.speed_mps().unwrap();
        assert!(v < 3.0 && (f(v).unwrap() - 2.0).abs() < 1e-5, "{v}");
    }

    #[test]
    fn reports_out_of_range_instead_of_inventing() {
        assert!(
            matches!(limit_speed(6.0, settings(), |_| Ok(1.0)).unwrap(), LimitSpeed::BeyondRange { value, .. } if value == 1.0)
        );
        assert!(matches!(
            limit_speed(6.0, settings(), |_| Ok(9.0)).unwrap(),
            LimitSpeed::BelowRange { .. }
        ));
        assert!(
            limit_speed(
                6.0,
                SearchSettings {
                    max_speed_mps: 0.5,
                    ..settings()
                },
                |_| Ok(1.0)
            )
            .is_err()
        );
        assert!(matches!(
            limit_speed(6.0, settings(), |_| Ok(f64::NAN)),
            Err(SearchError::Evaluation { .. })
        ));
        assert!(matches!(
            limit_speed(6.0, settings(), |_| Err("boom".into())),
            Err(SearchError::Evaluation { .. })
        ));
    }
}
