//! Ride limit over a discrete obstacle: the speed at which the
//! peak vertical acceleration at the driver's seat, crossing a half-round
//! obstacle of height H under both tracks, reaches a limit (2.5 g by
//! default).
//!
//! The obstacle is a half-cylinder: the circular arc of height H over a
//! chord of 2H ([`BumpShape::HalfRound`] with `R = H`), seen through the
//! track-enveloping filter over a short contact length
//! ([`DEFAULT_ENVELOPE_M`], [`Course::enveloped`]): the arc meets the
//! ground with a vertical tangent, so the road velocity `ṙ = v dh/ds` under
//! the pad damper would be unbounded at its edges, which no error-controlled
//! integration can follow; averaging over the contact bounds the slope by
//! `H / L_c` and lowers the crest by less than 1 % for H ≥ 0.2 m. One evaluation
//! drives it at speed `v` from rest, a flat run-in of `run_in_m` before it,
//! until `settle_s` after the rear wheel has left it, and takes
//! `a_peak(v) = max_t |a_seat(t)|` (m/s²) over the whole run (the vehicle
//! is at rest before the obstacle, so there is no run-in to skip).
//! [`limit_speed`] then finds the lowest speed with `a_peak(v) = limit`.
//! `a_peak(v)` is far from monotone (the wheels meet the obstacle one after
//! another, and the timing between them sets up hull pitch and bounce), so
//! the scan is dense: [`DEFAULT_SCAN_POINTS`] log-spaced speeds, 12 % apart
//! over 1–100 km/h. A crossing between two scan points that falls back
//! below the limit before the next one can still be missed.

use super::{
    LimitSpeed, RideLimitError, SearchSettings, at_most, limit_speed, non_negative, positive,
    seat_record, seat_simulator,
};
use crate::model::Model;
use crate::sim::{RoadInput, Simulator, Solver};
use crate::terrain::{Bump, BumpList, BumpShape, BumpSide, Course, CourseKind, Surface};
use crate::units::STANDARD_GRAVITY_M_PER_S2;
use crate::vehicle::Vehicle;

/// Default peak seat acceleration limit, m/s² (2.5 g).
pub const DEFAULT_LIMIT_MPS2: f64 = 2.5 * STANDARD_GRAVITY_M_PER_S2;

/// Default output step of the obstacle runs, s: a 0.2 m obstacle at
/// 40 km/h is crossed in 36 ms, so 1 ms puts tens of samples on it; halving
/// it changes the peak by less than 0.1 % at 3–60 km/h on 0.2–0.5 m
/// obstacles (test `obstacle_step_and_settling_time_suffice`).
pub const DEFAULT_DT_S: f64 = 1e-3;

/// Default time simulated after the rear wheel leaves the obstacle, s
/// (longer than a period of the slowest hull mode, pitch at 0.83 Hz; 5 s
/// finds no later peak).
pub const DEFAULT_SETTLE_S: f64 = 2.0;

/// Default flat run-in before the obstacle, m.
pub const DEFAULT_RUN_IN_M: f64 = 1.0;

/// Default track-enveloping contact length over the obstacle, m (assumed:
/// a short pad contact, about one track link; see the module docs).
pub const DEFAULT_ENVELOPE_M: f64 = 0.1;

/// Default number of scan speeds of the obstacle search (41 over 1–100
/// km/h: 12 % apart).
pub const DEFAULT_SCAN_POINTS: usize = 41;

/// Highest obstacle accepted, m (a guard against unit slips).
pub const MAX_HEIGHT_M: f64 = 2.0;

/// Lowest obstacle accepted, m (as the course files' bumps).
pub const MIN_HEIGHT_M: f64 = 1e-3;

/// Shortest positive contact length accepted, m.
pub const MIN_ENVELOPE_M: f64 = 1e-3;

/// Settings of the obstacle ride limit.
#[derive(Clone, Debug, PartialEq)]
pub struct ObstacleSettings {
    /// Obstacle height H, m (chord 2H).
    pub height_m: f64,
    /// Peak seat acceleration limit, m/s².
    pub limit_mps2: f64,
    /// Output step, s.
    pub dt_s: f64,
    /// Time simulated after the rear wheel leaves the obstacle, s.
    pub settle_s: f64,
    /// Flat run-in before the obstacle, m.
    pub run_in_m: f64,
    /// Track-enveloping contact length, m (0: the bare arc, linear solver only).
    pub envelope_m: f64,
    /// Solver of every run.
    pub solver: Solver,
    /// Speed range and tolerance of the search.
    pub search: SearchSettings,
}

impl ObstacleSettings {
    /// An obstacle of `height_m` with the default limit, step, settling
    /// time, run-in, contact length, the linear solver and the default
    /// search with [`DEFAULT_SCAN_POINTS`] scan speeds.
    pub fn new(height_m: f64) -> Self {
        Self {
            height_m,
            limit_mps2: DEFAULT_LIMIT_MPS2,
            dt_s: DEFAULT_DT_S,
            settle_s: DEFAULT_SETTLE_S,
            run_in_m: DEFAULT_RUN_IN_M,
            envelope_m: DEFAULT_ENVELOPE_M,
            solver: Solver::Linear,
            search: SearchSettings {
                scan_points: DEFAULT_SCAN_POINTS,
                ..SearchSettings::default()
            },
        }
    }

    /// Check the settings before any run.
    ///
    /// # Errors
    /// [`RideLimitError::BadSetting`] for a height outside [1 mm, 2 m], a
    /// non-positive limit, step or settling time, a negative run-in, or a
    /// contact length negative, positive below 1 mm, or longer than the chord.
    pub fn check(&self) -> Result<(), RideLimitError> {
        positive("height_m", self.height_m, "metres")?;
        positive("limit_mps2", self.limit_mps2, "m/s²")?;
        positive("dt_s", self.dt_s, "seconds")?;
        positive("settle_s", self.settle_s, "seconds")?;
        at_most("height_m", self.height_m, MAX_HEIGHT_M, "m")?;
        if self.height_m < MIN_HEIGHT_M {
            return Err(RideLimitError::BadSetting {
                name: "height_m",
                value: self.height_m,
                reason: format!("below the lowest obstacle accepted, {MIN_HEIGHT_M} m"),
            });
        }
        non_negative("run_in_m", self.run_in_m, "metres")?;
        non_negative("envelope_m", self.envelope_m, "metres")?;
        if self.envelope_m > 0.0 && self.envelope_m < MIN_ENVELOPE_M {
            return Err(RideLimitError::BadSetting {
                name: "envelope_m",
                value: self.envelope_m,
                reason: format!(
                    "0 (the bare arc) or at least {MIN_ENVELOPE_M} m: the enveloped grid is L_c / 20"
                ),
            });
        }
        at_most(
            "envelope_m",
            self.envelope_m,
            2.0 * self.height_m,
            "m (the chord)",
        )
    }

    /// The course: one half-round obstacle of height H and chord 2H under
    /// both tracks at the course start, after the run-in, enveloped over
    /// `envelope_m` when that is positive.
    pub fn course(&self) -> Course {
        let h = self.height_m;
        let bare = Course {
            name: format!("half-round obstacle {h} m"),
            description: None,
            kind: CourseKind::Bumps,
            length_m: 2.0 * h,
            run_in_m: self.run_in_m,
            envelope_length_m: None,
            surface: Surface::Bumps(BumpList::new(vec![Bump {
                shape: BumpShape::HalfRound,
                height_m: h,
                length_m: 2.0 * h,
                position_m: 0.0,
                side: BumpSide::Both,
                top_length_m: 0.0,
            }])),
        };
        if self.envelope_m > 0.0 {
            bare.enveloped(self.envelope_m)
        } else {
            bare
        }
    }
}

/// Peak seat acceleration `max_t |a_seat(t)|`, m/s², crossing the
/// obstacle of `settings` at `speed_mps` (m/s); the run ends `settle_s`
/// after the rear wheel has left the obstacle.
///
/// # Errors
/// As [`ObstacleSettings::check`]; [`RideLimitError::Sim`] when the
/// simulation refuses the speed or step or fails.
pub fn peak_seat_accel_mps2(
    vehicle: &Vehicle,
    model: &Model,
    settings: &ObstacleSettings,
    speed_mps: f64,
) -> Result<f64, RideLimitError> {
    settings.check()?;
    let sim = seat_simulator(vehicle, model, settings.dt_s, settings.solver)?;
    peak_on(&sim, vehicle, &settings.course(), settings, speed_mps)
}

/// [`peak_seat_accel_mps2`] with a prepared simulator.
fn peak_on(
    sim: &Simulator<'_>,
    vehicle: &Vehicle,
    course: &Course,
    settings: &ObstacleSettings,
    speed_mps: f64,
) -> Result<f64, RideLimitError> {
    positive("speed_mps", speed_mps, "m/s")?;
    let exit_s = RoadInput::new(vehicle, course, speed_mps).course_exit_time_s();
    let rec = seat_record(sim, vehicle, course, speed_mps, exit_s + settings.settle_s)?;
    let mut peak = 0.0f64;
    for &a in &rec.accel_mps2 {
        peak = peak.max(a.abs());
    }
    Ok(peak)
}

/// The obstacle ride limit.
#[derive(Clone, Debug, PartialEq)]
pub struct ObstacleResult {
    /// Obstacle height, m.
    pub height_m: f64,
    /// Track-enveloping contact length, m.
    pub envelope_m: f64,
    /// Peak seat acceleration limit, m/s².
    pub limit_mps2: f64,
    /// Speed at which the peak seat acceleration reaches the limit (`value`
    /// in m/s²), or why there is none in the search range.
    pub outcome: LimitSpeed,
}

/// The lowest speed at which the peak seat acceleration over the obstacle
/// reaches `settings.limit_mps2`: [`limit_speed`] over
/// [`peak_seat_accel_mps2`]. `on_evaluation` is called after every run.
///
/// # Errors
/// As [`ObstacleSettings::check`]; [`RideLimitError::Search`] when a run
/// fails or the search range is invalid.
pub fn obstacle_limit_speed(
    vehicle: &Vehicle,
    model: &Model,
    settings: &ObstacleSettings,
    on_evaluation: &(dyn Fn() + Sync),
) -> Result<ObstacleResult, RideLimitError> {
    settings.check()?;
    let sim = seat_simulator(vehicle, model, settings.dt_s, settings.solver)?;
    let course = settings.course();
    let outcome = limit_speed(settings.limit_mps2, settings.search, |v| {
        let a = peak_on(&sim, vehicle, &course, settings, v).map_err(|e| e.to_string());
        on_evaluation();
        a
    })
    .map_err(|source| RideLimitError::Search {
        what: course.name.clone(),
        source,
    })?;
    Ok(ObstacleResult {
        height_m: settings.height_m,
        envelope_m: settings.envelope_m,
        limit_mps2: settings.limit_mps2,
        outcome,
    })
}
