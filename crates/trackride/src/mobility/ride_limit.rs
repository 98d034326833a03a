//! Ride-limiting speed on random roads: for each roughness level
//! the speed at which the absorbed power at the driver's seat reaches a
//! limit (6 W by default), and the whole curve over levels in parallel.
//!
//! # One evaluation
//!
//! `P(v)` at speed `v` (m/s) is one simulation of the vehicle over the
//! level's seeded road ([`RoughnessLevel::course`]): a flat run-in of
//! `run_in_m`, then `length_m` of road, the run ending when the front wheel
//! reaches the end of the road, `T = (run_in + length) / v`. The seat
//! acceleration `a(t)` (m/s², channel `accel_seat`) goes through the TACOM
//! filter `H_p` from rest at t = 0 ([`AbsorbedPowerFilter::mean_square`]), and
//! `P = ⟨y²⟩` (W) is averaged from the front wheel reaching the road
//! (`Response::course_entry_time_s`, the window the other metrics use) to
//! the end of the run. Every speed of a level drives the same road (same
//! seed, same length), so `P(v)` is a smooth function of `v` and the
//! bracketing search of [`limit_speed`] applies.
//!
//! # Defaults and why
//!
//! - Road ([`default_road`]): the embedded `iso-d` course's generator,
//!   ISO 8608 waviness 2, band 0.011–2.83 cycle/m, seed 8608, partly
//!   coherent tracks (`L_c` = 2 m), 0.05 m grid, 5 m fades.
//! - [`DEFAULT_LENGTH_M`] = 1000 m. `P` over a finite road is an estimate of
//!   a mean square with random error ≈ 1/√(B T) (B the bandwidth of the
//!   seat response, about 1 Hz; T the time on the road), so it converges as
//!   1/√length. On class F (limit near 30 km/h) the limit speed of four
//!   seeds scatters by ±5 % over 300 m, ±2 % over 1000 m and ±0.7 % over
//!   3000 m; the test `length_converges` checks that over the default length
//!   three seeds agree within 5 % and their mean is within 5 % of a
//!   3000 m run.
//! - [`DEFAULT_DT_S`] = 10 ms (100 Hz, the lowest rate the absorbed-power
//!   filter accepts): `K(f)` is largest at 4.5 Hz and falls as `f⁻²` above
//!   20 Hz, and the test `halving_the_step_changes_power_below_one_percent`
//!   shows 5 ms changing `P` by less than 1 %.
//! - [`DEFAULT_RUN_IN_M`] = 2 m: the vehicle starts at rest in its static
//!   equilibrium, so no transient needs to die out before the road.

use serde::Serialize;
use std::collections::HashMap;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex, OnceLock};

use rayon::prelude::*;

use super::obstacle::{ObstacleResult, ObstacleSettings, obstacle_limit_speed};
use super::roughness::RoughnessLevel;
use super::{
    LimitSpeed, SearchSettings, at_most, limit_speed, non_negative, positive, seat_record,
    seat_simulator,
};
use crate::comfort::absorbed_power::{AbsorbedPowerFilter, DEFAULT_LIMIT_W};
use crate::model::Model;
use crate::sim::{Simulator, Solver};
use crate::terrain::{Course, Iso8608};
use crate::vehicle::Vehicle;

pub use super::{RideLimitError, SEAT_CHANNEL};

/// Road length of every evaluation, m.
pub const DEFAULT_LENGTH_M: f64 = 1000.0;

/// Output step of the absorbed-power runs, s.
pub const DEFAULT_DT_S: f64 = 0.01;

/// Flat run-in before the road, m.
pub const DEFAULT_RUN_IN_M: f64 = 2.0;

pub use super::roughness::{DEFAULT_SEED, default_road};

/// Settings of the absorbed-power ride limit.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RideLimitSettings {
    /// Road generator: seed, band, waviness, tracks, grid, fades (its
    /// `gd_n0_m3` is replaced by each level's).
    pub road: Iso8608,
    /// Length of road driven at every speed, m.
    pub length_m: f64,
    /// Flat run-in before the road, m.
    pub run_in_m: f64,
    /// Output step, s (also the linear solver's step); `1/dt` ≥ 100 Hz.
    pub dt_s: f64,
    /// Absorbed-power limit, W.
    pub limit_w: f64,
    /// Solver of every run.
    pub solver: Solver,
    /// Speed range and tolerance of the search.
    pub search: SearchSettings,
}

impl Default for RideLimitSettings {
    fn default() -> Self {
        Self {
            road: default_road(),
            length_m: DEFAULT_LENGTH_M,
            run_in_m: DEFAULT_RUN_IN_M,
            dt_s: DEFAULT_DT_S,
            limit_w: DEFAULT_LIMIT_W,
            solver: Solver::Linear,
            search: SearchSettings::default(),
        }
    }
}

/// Longest road accepted, m (a guard against unit slips).
pub const MAX_LENGTH_M: f64 = 100_000.0;

/// Shortest road accepted, m: the absorbed power is a mean over the road,
/// and over less than a few metres it is the run-in's transient, not the
/// road's roughness.
pub const MIN_LENGTH_M: f64 = 10.0;

/// Most work a [`study`] may take, in state-steps (runs × output steps ×
/// states, [`Work`]). The default curve of the BMP-II is estimated at
/// 7.6e8 (13 times below), 50 stations a side (104 DOF, 9 s) at 4.9e9; the
/// same stations under a 10 kg hull, whose highest mode at 176 Hz sets a
/// step of 0.5 ms, at 9.9e10 over classes A–H (it ran for minutes) and at
/// 1.4e10 for one class: both refused.
pub const MAX_STATE_STEPS: f64 = 1e10;

/// Evaluations assumed for the refinement of each level's search (and the
/// obstacle's) by [`Work`]: Illinois to the default tolerance takes 4–7
/// evaluations after the scan, plus one at the speed found.
pub const REFINE_EVALUATIONS: usize = 8;

/// An upper estimate of the work of a [`study`], made before any run from
/// the step, the road length, the speeds and the model's size: every scan
/// speed simulated once (for the linear solver, whose levels share the
/// unit road's runs) or once per level (nonlinear), and
/// [`REFINE_EVALUATIONS`] runs per level at the slowest speed (the
/// refinement's speeds are not known before the scan, and no run is
/// longer); the same for the obstacle's search. A run of duration `T` at
/// step `dt` has `T / dt + 1` output steps and marches `2 n` states for `n`
/// DOF.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Work {
    /// Runs counted.
    pub runs: usize,
    /// Output steps of the longest run.
    pub longest_steps: f64,
    /// States of the model (twice its DOF).
    pub states: usize,
    /// Σ over the runs of output steps × states.
    pub state_steps: f64,
}

/// Output steps of a run of `duration_s` at `dt_s`.
fn output_steps(duration_s: f64, dt_s: f64) -> f64 {
    (duration_s / dt_s).round() + 1.0
}

impl Work {
    /// The estimate for `levels` roughness levels with `settings` and,
    /// when given, the `obstacle` search (see [`Work`]).
    pub fn estimate(
        vehicle: &Vehicle,
        model: &Model,
        levels: usize,
        settings: &RideLimitSettings,
        obstacle: Option<&ObstacleSettings>,
    ) -> Self {
        let states = 2 * model.n_dofs();
        let mut runs = 0usize;
        let mut steps = 0.0f64;
        let mut longest = 0.0f64;
        let mut add = |count: usize, n: f64| {
            runs += count;
            steps += count as f64 * n;
            longest = longest.max(if count > 0 { n } else { 0.0 });
        };
        if levels > 0 {
            let per_scan_speed = match settings.solver {
                Solver::Linear => 1,
                Solver::Nonlinear { .. } => levels,
            };
            let power_steps = |v: f64| output_steps(power_duration_s(settings, v), settings.dt_s);
            for v in settings.search.scan_speeds_mps() {
                add(per_scan_speed, power_steps(v));
            }
            add(
                levels * REFINE_EVALUATIONS,
                power_steps(settings.search.min_speed_mps),
            );
        }
        if let Some(o) = obstacle {
            let obstacle_steps = |v: f64| output_steps(obstacle_duration_s(vehicle, o, v), o.dt_s);
            for v in o.search.scan_speeds_mps() {
                add(1, obstacle_steps(v));
            }
            add(REFINE_EVALUATIONS, obstacle_steps(o.search.min_speed_mps));
        }
        Self {
            runs,
            longest_steps: longest,
            states,
            state_steps: steps * states as f64,
        }
    }
}

/// Simulated time of an absorbed-power run at `speed_mps`, s: the run-in
/// and the road, `T = (run_in + length) / v`.
fn power_duration_s(settings: &RideLimitSettings, speed_mps: f64) -> f64 {
    (settings.run_in_m + settings.length_m) / speed_mps
}

/// Simulated time of an obstacle run at `speed_mps`, s: until the rear
/// wheel leaves the obstacle, then `settle_s`.
fn obstacle_duration_s(vehicle: &Vehicle, o: &ObstacleSettings, speed_mps: f64) -> f64 {
    let course = o.course();
    crate::sim::RoadInput::new(vehicle, &course, speed_mps).course_exit_time_s() + o.settle_s
}

/// Check the size of a [`study`] before any run: the slowest run of each
/// search within [`crate::sim::MAX_SAMPLES`] output samples, and the
/// [`Work`] within [`MAX_STATE_STEPS`].
///
/// # Errors
/// [`RideLimitError::TooManySamples`] naming the slowest run;
/// [`RideLimitError::TooMuchWork`] with the estimate.
pub fn check_work(
    vehicle: &Vehicle,
    model: &Model,
    levels: usize,
    settings: &RideLimitSettings,
    obstacle: Option<&ObstacleSettings>,
) -> Result<Work, RideLimitError> {
    let too_many = |what, speed_mps: f64, duration_s: f64, dt_s: f64| {
        let samples = output_steps(duration_s, dt_s);
        if samples > crate::sim::MAX_SAMPLES as f64 {
            Err(RideLimitError::TooManySamples {
                what,
                speed_mps,
                duration_s,
                dt_s,
                samples,
            })
        } else {
            Ok(())
        }
    };
    if levels > 0 {
        let v = settings.search.min_speed_mps;
        too_many(
            "absorbed-power",
            v,
            power_duration_s(settings, v),
            settings.dt_s,
        )?;
    }
    if let Some(o) = obstacle {
        let v = o.search.min_speed_mps;
        too_many("obstacle", v, obstacle_duration_s(vehicle, o, v), o.dt_s)?;
    }
    let work = Work::estimate(vehicle, model, levels, settings, obstacle);
    if work.state_steps > MAX_STATE_STEPS {
        return Err(RideLimitError::TooMuchWork { work });
    }
    Ok(work)
}

impl RideLimitSettings {
    /// Check the settings before any run.
    ///
    /// # Errors
    /// [`RideLimitError::BadSetting`] for a non-positive limit, length or
    /// step, a negative run-in, a length below [`MIN_LENGTH_M`] or above
    /// [`MAX_LENGTH_M`], or a step
    /// the absorbed-power filter cannot take (`1/dt` < 100 Hz).
    pub fn check(&self) -> Result<(), RideLimitError> {
        positive("limit_w", self.limit_w, "watts")?;
        positive("length_m", self.length_m, "metres")?;
        positive("dt_s", self.dt_s, "seconds")?;
        at_most("length_m", self.length_m, MAX_LENGTH_M, "m")?;
        if self.length_m < MIN_LENGTH_M {
            return Err(RideLimitError::BadSetting {
                name: "length_m",
                value: self.length_m,
                reason: format!(
                    "below the shortest accepted, {MIN_LENGTH_M} m: the absorbed power is a mean over the road"
                ),
            });
        }
        non_negative("run_in_m", self.run_in_m, "metres")?;
        self.filter()?;
        Ok(())
    }

    /// The absorbed-power filter at the sample rate `1/dt`, designed once
    /// for every run.
    ///
    /// # Errors
    /// [`RideLimitError::BadSetting`] when the filter cannot take the step.
    fn filter(&self) -> Result<AbsorbedPowerFilter, RideLimitError> {
        AbsorbedPowerFilter::new(1.0 / self.dt_s).map_err(|e| RideLimitError::BadSetting {
            name: "dt_s",
            value: self.dt_s,
            reason: e.to_string(),
        })
    }

    /// The road driven for `level`.
    pub fn course(&self, level: &RoughnessLevel) -> Course {
        level.course(&self.road, self.length_m, self.run_in_m)
    }
}

/// Absorbed power at the seat, W, driving `course` at `speed_mps` (m/s):
/// the run lasts `T = (run_in + length) / v` and `P = ⟨y²⟩` of the TACOM
/// filter output over the samples from the front wheel reaching the road to
/// the end (module docs).
///
/// # Errors
/// [`RideLimitError::Sim`] when the simulation refuses the speed or step
/// or fails; [`RideLimitError::BadSetting`] when the window is empty or the
/// filter cannot take the step.
pub fn absorbed_power_w(
    vehicle: &Vehicle,
    model: &Model,
    course: &Course,
    speed_mps: f64,
    settings: &RideLimitSettings,
) -> Result<f64, RideLimitError> {
    let filter = settings.filter()?;
    let sim = seat_simulator(vehicle, model, settings.dt_s, settings.solver)?;
    absorbed_power_on(&sim, &filter, vehicle, course, speed_mps, settings)
}

/// [`absorbed_power_w`] with a prepared [`seat_simulator`] and a designed
/// absorbed-power filter at its sample rate.
fn absorbed_power_on(
    sim: &Simulator<'_>,
    filter: &AbsorbedPowerFilter,
    vehicle: &Vehicle,
    course: &Course,
    speed_mps: f64,
    settings: &RideLimitSettings,
) -> Result<f64, RideLimitError> {
    positive("speed_mps", speed_mps, "m/s")?;
    let duration_s = (course.run_in_m + course.length_m) / speed_mps;
    let rec = seat_record(sim, vehicle, course, speed_mps, duration_s)?;
    filter
        .mean_square(&rec.accel_mps2, rec.window)
        .map_err(|e| RideLimitError::BadSetting {
            name: "dt_s",
            value: settings.dt_s,
            reason: e.to_string(),
        })
}

/// The ride limit of one roughness level.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LevelResult {
    /// The level.
    pub level: RoughnessLevel,
    /// Speed at which the absorbed power reaches the limit (`value` in W), or
    /// why there is none in the search range.
    pub outcome: LimitSpeed,
}

/// Absorbed power of the levels of one road at any speed, sharing the
/// simulations between levels where the physics allows it.
///
/// For the linear solver the seat acceleration is linear in the road, each
/// level's road is the same seeded profile scaled by `√G_d(n₀)`
/// ([`RoughnessLevel::course`]), and `P` is quadratic in the acceleration, so
/// `P_ℓ(v) = G_ℓ · P₁(v)` exactly (to rounding) with `P₁` the power on the
/// road of `G_d(n₀) = 1 m³`. `P₁(v)` is simulated once per speed and kept:
/// the log-spaced scan of the search visits the same speeds for every level,
/// so a curve over levels runs the scan once. The nonlinear solver
/// simulates every level and speed.
struct PowerModel<'a> {
    vehicle: &'a Vehicle,
    settings: &'a RideLimitSettings,
    /// Prepared once, shared by every run.
    sim: Simulator<'a>,
    /// Designed once, copied from rest by every run.
    filter: AbsorbedPowerFilter,
    /// Linear solver: the unit road and `P₁` by speed (bits of `v`); a
    /// thread asking for a speed another is simulating waits for it.
    unit: Option<(Course, PowerCache)>,
}

/// `P₁` at one speed, simulated once.
type PowerCell = OnceLock<Result<f64, RideLimitError>>;

/// `P₁` by speed (the bits of `v`).
type PowerCache = Mutex<HashMap<u64, Arc<PowerCell>>>;

impl<'a> PowerModel<'a> {
    fn new(
        vehicle: &'a Vehicle,
        model: &Model,
        settings: &'a RideLimitSettings,
    ) -> Result<Self, RideLimitError> {
        let unit = match settings.solver {
            Solver::Linear => {
                let level = RoughnessLevel {
                    class: None,
                    gd_n0_m3: 1.0,
                    rms_m: f64::NAN,
                };
                Some((settings.course(&level), Mutex::new(HashMap::new())))
            }
            Solver::Nonlinear { .. } => None,
        };
        Ok(Self {
            vehicle,
            settings,
            sim: seat_simulator(vehicle, model, settings.dt_s, settings.solver)?,
            filter: settings.filter()?,
            unit,
        })
    }

    /// `P` of `level` at `speed_mps`, W, on `course` (the level's road, or
    /// for the linear solver the unit road, scaled by `G_d(n₀)`);
    /// `on_simulation` after every simulation run.
    fn power_w(
        &self,
        level: &RoughnessLevel,
        course: &Course,
        speed_mps: f64,
        on_simulation: &(dyn Fn() + Sync),
    ) -> Result<f64, RideLimitError> {
        let Some((unit_course, cache)) = &self.unit else {
            let p = absorbed_power_on(
                &self.sim,
                &self.filter,
                self.vehicle,
                course,
                speed_mps,
                self.settings,
            );
            on_simulation();
            return p;
        };
        let cell = match cache.lock() {
            Ok(mut c) => c.entry(speed_mps.to_bits()).or_default().clone(),
            // A worker panicked while holding the map: simulate without it.
            Err(_) => Arc::new(PowerCell::new()),
        };
        let p1 = cell
            .get_or_init(|| {
                let p = absorbed_power_on(
                    &self.sim,
                    &self.filter,
                    self.vehicle,
                    unit_course,
                    speed_mps,
                    self.settings,
                );
                on_simulation();
                p
            })
            .clone()?;
        Ok(level.gd_n0_m3 * p1)
    }

    /// [`limit_speed`] over [`PowerModel::power_w`] for one level.
    fn search(
        &self,
        level: &RoughnessLevel,
        on_simulation: &(dyn Fn() + Sync),
    ) -> Result<LevelResult, RideLimitError> {
        let own;
        let course = match &self.unit {
            Some((unit_course, _)) => unit_course,
            None => {
                own = self.settings.course(level);
                &own
            }
        };
        let outcome = limit_speed(self.settings.limit_w, self.settings.search, |v| {
            self.power_w(level, course, v, on_simulation)
                .map_err(|e| e.to_string())
        })
        .map_err(|source| RideLimitError::Search {
            what: level.label(),
            source,
        })?;
        Ok(LevelResult {
            level: level.clone(),
            outcome,
        })
    }
}

/// The speed at which the absorbed power at the seat on `level`'s road
/// reaches `settings.limit_w`: [`limit_speed`] over
/// [`absorbed_power_w`], every speed on the same road (for the linear
/// solver `P = G_d(n₀) · P₁(v)` on the same profile, see [`study`]).
/// `on_simulation` is called after every simulation.
///
/// # Errors
/// As [`RideLimitSettings::check`] and [`check_work`];
/// [`RideLimitError::Search`] naming the level when a run fails or the
/// search range is invalid.
pub fn ride_limit_speed(
    vehicle: &Vehicle,
    model: &Model,
    level: &RoughnessLevel,
    settings: &RideLimitSettings,
    on_simulation: &(dyn Fn() + Sync),
) -> Result<LevelResult, RideLimitError> {
    settings.check()?;
    check_work(vehicle, model, 1, settings, None)?;
    PowerModel::new(vehicle, model, settings)?.search(level, on_simulation)
}

/// How far a [`study`] has come.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Progress {
    /// Searches finished (levels, and the obstacle if any).
    pub searches_done: usize,
    /// Searches in all.
    pub searches_total: usize,
    /// Simulations run so far.
    pub simulations: usize,
}

/// A ride-limit curve and, optionally, the obstacle limit.
#[derive(Clone, Debug, PartialEq)]
pub struct Study {
    /// One result per level, in the order given.
    pub levels: Vec<LevelResult>,
    /// The half-round obstacle limit, when asked for.
    pub obstacle: Option<ObstacleResult>,
}

/// The ride-limit curve over `levels` and, when `obstacle` is given, the
/// obstacle limit ([`obstacle_limit_speed`]): every search an independent
/// task run in parallel (rayon, one task per level); each search itself is
/// sequential and deterministic, so the result does not depend on the
/// number of threads. With the linear solver the levels share the
/// simulations of the unit road (`P_ℓ(v) = G_ℓ · P₁(v)`, exact for a linear
/// model on the same seeded profile), so the scan speeds common to all
/// levels are simulated once. `progress` is called from the worker threads after
/// every simulation and every finished search.
///
/// # Errors
/// As [`RideLimitSettings::check`], [`ObstacleSettings::check`] and
/// [`check_work`] (before any run), and the first failing search's error.
pub fn study(
    vehicle: &Vehicle,
    model: &Model,
    levels: &[RoughnessLevel],
    settings: &RideLimitSettings,
    obstacle: Option<&ObstacleSettings>,
    progress: &(dyn Fn(Progress) + Sync),
) -> Result<Study, RideLimitError> {
    settings.check()?;
    if let Some(o) = obstacle {
        o.check()?;
    }
    check_work(vehicle, model, levels.len(), settings, obstacle)?;
    let total = levels.len() + usize::from(obstacle.is_some());
    let done = AtomicUsize::new(0);
    let evaluations = AtomicUsize::new(0);
    let report = |finished: bool| {
        let d = if finished {
            done.fetch_add(1, Ordering::Relaxed) + 1
        } else {
            done.load(Ordering::Relaxed)
        };
        let e = if finished {
            evaluations.load(Ordering::Relaxed)
        } else {
            evaluations.fetch_add(1, Ordering::Relaxed) + 1
        };
        progress(Progress {
            searches_done: d,
            searches_total: total,
            simulations: e,
        });
    };
    let on_evaluation = || report(false);
    let power = PowerModel::new(vehicle, model, settings)?;
    if let (Some((unit_course, _)), Some(first)) = (&power.unit, levels.first()) {
        // Every level's search starts with the same scan: run it once, its
        // speeds in parallel, before the searches. A failure is kept in the
        // cache and reported by the search that meets it, naming its level.
        settings.search.scan_speeds_mps().par_iter().for_each(|&v| {
            let _ = power.power_w(first, unit_course, v, &on_evaluation);
        });
    }
    enum Outcome {
        Level(LevelResult),
        Obstacle(ObstacleResult),
    }
    let outcomes: Vec<Outcome> = (0..total)
        .into_par_iter()
        .map(|i| {
            // Tasks 0..levels.len() are the levels; the one after them, if
            // any, is the obstacle.
            let out = match (levels.get(i), obstacle) {
                (Some(level), _) => Outcome::Level(power.search(level, &on_evaluation)?),
                (None, Some(o)) => {
                    Outcome::Obstacle(obstacle_limit_speed(vehicle, model, o, &on_evaluation)?)
                }
                (None, None) => unreachable!("task {i} of {total}"),
            };
            report(true);
            Ok(out)
        })
        .collect::<Result<_, RideLimitError>>()?;
    let mut result = Study {
        levels: Vec::with_capacity(levels.len()),
        obstacle: None,
    };
    for o in outcomes {
        match o {
            Outcome::Level(l) => result.levels.push(l),
            Outcome::Obstacle(o) => result.obstacle = Some(o),
        }
    }
    Ok(result)
}
