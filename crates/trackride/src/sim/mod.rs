//! Time simulation (docs/model.md §4.3–4.4): the vehicle at constant speed over a
//! course, by the exact linear discretisation or the adaptive nonlinear
//! solver, recorded into named channels.

mod channels;
pub mod forces;
pub mod linear;
pub mod nonlinear;
pub mod regime;
pub mod road;
pub mod sink;
pub mod stepper;
pub(crate) mod targets;

pub use channels::{Channel, ChannelKind};
pub use forces::{ForceModel, Kinematics, NonlinearOptions};
pub use linear::LinearDiscretization;
pub use nonlinear::{StepStats, Tolerances};
pub use road::{RoadCursor, RoadInput, RoadSamples, WheelbaseDelay};
pub use sink::{ChannelInfo, ChannelSink, Fanout, Recording, Rows, RunPlan};

use std::ops::ControlFlow;

use serde::Serialize;
use thiserror::Error;

use crate::linalg::LinalgError;
use crate::modal::{self, ModalError};
use crate::model::Model;
use crate::model::outputs::{self, Output};
use crate::statics::{self, StaticError};
use crate::terrain::Course;
use crate::vehicle::Vehicle;
use channels::{BLOCK, Block, Recorder};
use forces::Law;

pub use crate::modal::MIN_SAMPLES_PER_PERIOD;

/// Smallest relative tolerance accepted (a few hundred ε).
pub const MIN_RTOL: f64 = 1e-13;

/// Smallest largest-step accepted, s.
pub const MIN_H_MAX_S: f64 = 1e-6;

/// Most output samples in one run (memory guard: ~100 channels × 8 bytes each).
pub const MAX_SAMPLES: usize = 20_000_000;

/// Which solver to run.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub enum Solver {
    /// Exact first-order-hold discretisation of the linear model.
    Linear,
    /// The nonlinear model with the chosen nonlinearities.
    Nonlinear {
        /// Nonlinearities applied.
        options: NonlinearOptions,
        /// Error control of the adaptive solver.
        tolerances: Tolerances,
        /// How it is solved.
        method: NonlinearMethod,
    },
}

/// How the nonlinear model is solved.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub enum NonlinearMethod {
    /// Each linear regime stepped exactly, switches located on the exact
    /// solution ([`regime`]), where every force law is affine between its
    /// switches; otherwise (a nonlinear spring curve) the adaptive
    /// Dormand–Prince solver with the tolerances given.
    #[default]
    Exact,
    /// Adaptive Dormand–Prince 5(4) with dense output and event location
    /// ([`nonlinear`]): the reference method.
    Dopri5,
}

impl NonlinearMethod {
    /// `exact` or `dopri5`.
    pub fn as_str(self) -> &'static str {
        match self {
            NonlinearMethod::Exact => "exact",
            NonlinearMethod::Dopri5 => "dopri5",
        }
    }
}

/// What a run is asked to do.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RunSettings {
    /// Vehicle speed, m/s (> 0).
    pub speed_mps: f64,
    /// Simulated time, s (> 0).
    pub duration_s: f64,
    /// Output step, s (> 0); also the linear solver's step.
    pub dt_s: f64,
    /// Solver.
    pub solver: Solver,
}

/// How a run was solved.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub enum SolverReport {
    /// Linear exact discretisation with this step.
    Linear {
        /// Step, s.
        dt_s: f64,
    },
    /// Nonlinear solver.
    Nonlinear {
        /// Nonlinearities applied.
        options: NonlinearOptions,
        /// Tolerances of the adaptive solver.
        tolerances: Tolerances,
        /// The method that ran.
        method: NonlinearMethod,
        /// Step statistics.
        stats: StepStats,
    },
}

impl SolverReport {
    /// `linear` or `nonlinear`.
    pub fn name(&self) -> &'static str {
        match self {
            SolverReport::Linear { .. } => "linear",
            SolverReport::Nonlinear { .. } => "nonlinear",
        }
    }
}

/// A simulated run: time grid, channels and how it was obtained.
#[derive(Clone, Debug, Serialize)]
pub struct Response {
    /// Output times, s.
    pub time_s: Vec<f64>,
    /// Recorded channels, each on `time_s`.
    pub channels: Vec<Channel>,
    /// Solver and statistics.
    pub solver: SolverReport,
    /// Time the front wheel reaches the course start, s (metrics skip what is before).
    pub course_entry_time_s: f64,
    /// Time the rear wheel leaves the course end, s.
    pub course_exit_time_s: f64,
    /// Things the user should know (the run left the course, …).
    pub warnings: Vec<String>,
}

/// How a run went, without its samples (what [`Simulator::run_to`] returns
/// beside what its sink kept).
#[derive(Clone, Debug, Serialize)]
pub struct RunReport {
    /// Samples made.
    pub samples: usize,
    /// Solver and statistics.
    pub solver: SolverReport,
    /// Time the front wheel reaches the course start, s.
    pub course_entry_time_s: f64,
    /// Time the rear wheel leaves the course end, s.
    pub course_exit_time_s: f64,
    /// Things the user should know (the run left the course, …).
    pub warnings: Vec<String>,
}

impl Response {
    /// The response of a run whose rows were kept in `recording`.
    pub fn from_recording(recording: Recording, report: RunReport) -> Self {
        Self {
            time_s: recording.time_s,
            channels: recording.channels,
            solver: report.solver,
            course_entry_time_s: report.course_entry_time_s,
            course_exit_time_s: report.course_exit_time_s,
            warnings: report.warnings,
        }
    }

    /// No samples, no channels (a buffer for [`Simulator::run_into`]).
    pub fn empty() -> Self {
        Self {
            time_s: Vec::new(),
            channels: Vec::new(),
            solver: SolverReport::Linear { dt_s: 0.0 },
            course_entry_time_s: 0.0,
            course_exit_time_s: 0.0,
            warnings: Vec::new(),
        }
    }

    /// The channel called `name`.
    pub fn channel(&self, name: &str) -> Option<&Channel> {
        self.channels.iter().find(|c| c.name == name)
    }

    /// Index of the first sample at or after `t_s`.
    pub fn index_at(&self, t_s: f64) -> usize {
        self.time_s.partition_point(|&t| t < t_s - 1e-12)
    }
}

/// Errors of a simulation.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum SimError {
    /// A setting is out of range.
    #[error("{name} = {value}: {reason}")]
    BadSetting {
        /// Setting name.
        name: &'static str,
        /// Its value.
        value: f64,
        /// Why it is rejected.
        reason: String,
    },
    /// The output step cannot resolve the model's highest mode.
    #[error(
        "time step {dt_s} s is too coarse for the highest mode at {f_max_hz:.2} Hz: at least {MIN_SAMPLES_PER_PERIOD} samples per period need dt ≤ {dt_max_s:.3e} s"
    )]
    StepTooCoarse {
        /// Requested step, s.
        dt_s: f64,
        /// Highest undamped natural frequency, Hz.
        f_max_hz: f64,
        /// Largest allowed step, s.
        dt_max_s: f64,
    },
    /// The nonlinear solver could not finish: its step fell below the time
    /// resolution (tolerances unreachable) or the step budget ran out.
    #[error(
        "the nonlinear solver stopped at t = {t_reached_s:.4} s after {samples} of {wanted} samples: the error tolerance cannot be met (loosen the relative and absolute tolerances)"
    )]
    Incomplete {
        /// Last output time reached, s.
        t_reached_s: f64,
        /// Samples produced.
        samples: usize,
        /// Samples wanted.
        wanted: usize,
    },
    /// The model is too stiff for the explicit nonlinear solver: refused
    /// before the run from the elements' time scales, or stopped during it
    /// when its pace would exceed the step budget.
    #[error("{}", too_stiff_message(element, cause, *t_s, *duration_s, *steps_needed, *budget))]
    TooStiff {
        /// The element law, as the user knows it: `seat damper`, `bump stop
        /// of station L3`, `lift-off of station R1`.
        element: String,
        /// What makes it expensive.
        cause: StiffCause,
        /// Simulated time at which the run stopped, s; `None` when refused
        /// before it started.
        t_s: Option<f64>,
        /// Simulated time asked for, s.
        duration_s: f64,
        /// Steps the run would need (estimated), accepted plus rejected.
        steps_needed: f64,
        /// The step budget of the run ([`nonlinear::step_budget`]).
        budget: usize,
    },
    /// The run's [`ChannelSink`] asked it to stop (it keeps its reason,
    /// e.g. a file that could not be written).
    #[error("the run was stopped by its output at sample {samples}")]
    Stopped {
        /// Samples made before it stopped.
        samples: usize,
    },
    /// Static equilibrium failed.
    #[error(transparent)]
    Static(#[from] StaticError),
    /// Modal analysis failed.
    #[error(transparent)]
    Modal(#[from] ModalError),
    /// Discretisation failed.
    #[error("discretisation failed: {0}")]
    Linalg(#[from] LinalgError),
}

/// Why an element makes a nonlinear run too expensive ([`SimError::TooStiff`]).
#[derive(Debug, Clone, PartialEq)]
pub enum StiffCause {
    /// The element's fastest motion has this time scale (1 / rate, the rate
    /// `c/m` of a damper or `√(k/m)` of a spring or stop over the mass it
    /// moves, `m = 1 / Σ a_j²/m_j`), s; the explicit solver's step cannot
    /// much exceed 3.3 times it.
    TimeScale {
        /// Time scale, s.
        time_scale_s: f64,
    },
    /// The element's force law switched `count` times in the last
    /// `span_s` of simulated time (chattering), each switch a short step.
    Switching {
        /// What switched, e.g. `switched between its compression and
        /// rebound rates`.
        change: &'static str,
        /// Sign changes of its switching function.
        count: usize,
        /// Simulated time they happened in, s.
        span_s: f64,
    },
}

/// The message of [`SimError::TooStiff`].
fn too_stiff_message(
    element: &str,
    cause: &StiffCause,
    t_s: Option<f64>,
    duration_s: f64,
    steps_needed: f64,
    budget: usize,
) -> String {
    let head = match t_s {
        None => format!("the nonlinear solver cannot run {duration_s} s of this vehicle"),
        Some(t) => format!("the nonlinear solver stopped at t = {t:.4} s of {duration_s} s"),
    };
    let why = match cause {
        StiffCause::TimeScale { time_scale_s } => format!(
            "the {element} has a time scale of {time_scale_s:.2e} s, so the nonlinear solver (Dormand–Prince, or the Taylor series of the exact method) needs steps of about {:.2e} s",
            nonlinear::STABILITY_LIMIT * time_scale_s
        ),
        StiffCause::Switching {
            change,
            count,
            span_s,
        } => format!(
            "the {element} {change} {count} times in {span_s:.3e} s of simulated time (chattering), each time a short step"
        ),
    };
    let remedy = match cause {
        StiffCause::TimeScale { .. } => {
            format!("or make the {element} softer or the mass it moves heavier")
        }
        StiffCause::Switching { .. } => {
            "or make the masses it acts on heavier (a light mass on a stiff element chatters)"
                .to_string()
        }
    };
    format!(
        "{head}: {why}, and the run would take about {steps_needed:.2e} steps, more than its budget of {:.2e} (20 × duration / --h-max + 1e6); use the linear solver (--solver linear), exact at any stiffness but without the nonlinearities, {remedy}",
        budget as f64
    )
}

impl SimError {
    /// Whether the error comes from the user's settings or model (a bad or
    /// too fine setting, a step too coarse for the model, a model too stiff
    /// for the nonlinear solver, tolerances it cannot meet) rather than from
    /// a failure inside trackride: the command line exits with code 2 for
    /// these.
    pub fn is_user_error(&self) -> bool {
        matches!(
            self,
            SimError::BadSetting { .. }
                | SimError::StepTooCoarse { .. }
                | SimError::TooStiff { .. }
                | SimError::Incomplete { .. }
        )
    }
}

/// Check the settings against the model.
///
/// # Errors
/// [`SimError::BadSetting`] for non-positive or non-finite speed, duration or
/// step, or too many samples; [`SimError::StepTooCoarse`] when
/// `dt > 1 / (10 f_max)`.
pub fn check_settings(model: &Model, settings: &RunSettings) -> Result<(), SimError> {
    check_span(settings.speed_mps, settings.duration_s, settings.dt_s)?;
    check_step(model, settings.dt_s, settings.solver)
}

/// Speed, duration and step of a run: positive and finite, the step no
/// longer than the duration, at most [`MAX_SAMPLES`] samples.
fn check_span(speed_mps: f64, duration_s: f64, dt_s: f64) -> Result<(), SimError> {
    for (name, value) in [
        ("speed_mps", speed_mps),
        ("duration_s", duration_s),
        ("dt_s", dt_s),
    ] {
        if !(value.is_finite() && value > 0.0) {
            return Err(SimError::BadSetting {
                name,
                value,
                reason: "must be a positive finite number".into(),
            });
        }
    }
    if dt_s > duration_s {
        return Err(SimError::BadSetting {
            name: "dt_s",
            value: dt_s,
            reason: "longer than the duration".into(),
        });
    }
    let n = (duration_s / dt_s).round() + 1.0;
    if n > MAX_SAMPLES as f64 {
        return Err(SimError::BadSetting {
            name: "dt_s",
            value: dt_s,
            reason: format!("{n} output samples exceed the limit of {MAX_SAMPLES}"),
        });
    }
    Ok(())
}

/// The step against the model's highest mode and the nonlinear solver's
/// tolerances (the checks that do not depend on the run's speed or length).
fn check_step(model: &Model, dt_s: f64, solver: Solver) -> Result<(), SimError> {
    if !(dt_s.is_finite() && dt_s > 0.0) {
        return Err(SimError::BadSetting {
            name: "dt_s",
            value: dt_s,
            reason: "must be a positive finite number".into(),
        });
    }
    let f_max_hz = modal::undamped(model)?
        .last()
        .map_or(0.0, |m| m.frequency_hz);
    let dt_max_s = 1.0 / (MIN_SAMPLES_PER_PERIOD * f_max_hz);
    if dt_s > dt_max_s * (1.0 + 1e-9) {
        return Err(SimError::StepTooCoarse {
            dt_s,
            f_max_hz,
            dt_max_s,
        });
    }
    if let Solver::Nonlinear { tolerances, .. } = solver {
        check_tolerances(tolerances)?;
    }
    Ok(())
}

/// The nonlinear solver's tolerances: positive and finite, `rtol ≥`
/// [`MIN_RTOL`], `h_max ≥` [`MIN_H_MAX_S`].
///
/// # Errors
/// [`SimError::BadSetting`] naming the tolerance out of range.
pub(crate) fn check_tolerances(tolerances: Tolerances) -> Result<(), SimError> {
    for (name, value) in [
        ("rtol", tolerances.rtol),
        ("atol", tolerances.atol),
        ("h_max_s", tolerances.h_max_s),
    ] {
        if !(value.is_finite() && value > 0.0) {
            return Err(SimError::BadSetting {
                name,
                value,
                reason: "must be a positive finite number".into(),
            });
        }
    }
    if tolerances.rtol < MIN_RTOL {
        return Err(SimError::BadSetting {
            name: "rtol",
            value: tolerances.rtol,
            reason: format!("below {MIN_RTOL:e}: double precision cannot meet it"),
        });
    }
    if tolerances.h_max_s < MIN_H_MAX_S {
        return Err(SimError::BadSetting {
            name: "h_max_s",
            value: tolerances.h_max_s,
            reason: format!("below {MIN_H_MAX_S:e} s: the run would take too many steps"),
        });
    }
    Ok(())
}

/// Simulate `vehicle` over `course`. `progress(fraction)` is called now and
/// then with the fraction of simulated time done.
///
/// Every station sees the road with its wheelbase delay (docs/model.md §4.3); see
/// [`simulate_on`] for another [`RoadInput`].
///
/// # Errors
/// As [`check_settings`]; [`SimError::Static`] when the vehicle has no
/// static equilibrium; [`SimError::Linalg`] if the discretisation fails;
/// [`SimError::TooStiff`] and [`SimError::Incomplete`] as
/// [`Simulator::run`].
pub fn simulate(
    vehicle: &Vehicle,
    model: &Model,
    course: &Course,
    settings: &RunSettings,
    progress: &mut dyn FnMut(f64),
) -> Result<Response, SimError> {
    let road = RoadInput::new(vehicle, course, settings.speed_mps);
    simulate_on(vehicle, model, &road, settings, progress)
}

/// Simulate `vehicle` on a prepared road input, e.g. one built with
/// [`RoadInput::with_delay`] and [`WheelbaseDelay::Undelayed`] to see how
/// much of a response comes from the wheelbase delay.
///
/// # Errors
/// As [`simulate`], and [`SimError::BadSetting`] when the road input was
/// built for another speed (`speed_mps`) or another number of stations
/// (`stations`).
pub fn simulate_on(
    vehicle: &Vehicle,
    model: &Model,
    road: &RoadInput<'_>,
    settings: &RunSettings,
    progress: &mut dyn FnMut(f64),
) -> Result<Response, SimError> {
    check_settings(model, settings)?;
    let sim = Simulator::prepare(vehicle, model, settings.dt_s, settings.solver, None)?;
    sim.run(road, settings.speed_mps, settings.duration_s, progress)
}

/// A vehicle prepared for many runs with one step, solver and channel set:
/// the static equilibrium, the force model and (for the linear solver) the
/// discretisation are computed once, so a sweep over speeds or roads pays
/// only for the time marching.
#[derive(Debug)]
pub struct Simulator<'v> {
    /// The vehicle stays borrowed while it is prepared for it.
    vehicle: std::marker::PhantomData<&'v Vehicle>,
    dt_s: f64,
    solver: Solver,
    fm: ForceModel,
    march: March,
    /// Every output of the vehicle ([`crate::model::outputs::all`]).
    outputs: Vec<Output>,
    select: Option<Vec<String>>,
    /// The recorded channels, in order.
    channels: Vec<ChannelInfo>,
}

impl<'v> Simulator<'v> {
    /// Prepare `vehicle` (assembled as `model`) for runs with output step
    /// `dt_s` (also the linear solver's step) and `solver`, recording the
    /// channels named in `channels` (see [`available_channels`]), or every
    /// channel when `None`.
    ///
    /// # Errors
    /// [`SimError::BadSetting`] for a step or tolerances out of range (as
    /// [`check_settings`], which also checks the step against the highest
    /// mode) or an unknown channel name (`channels`); [`SimError::Static`]
    /// when there is no static equilibrium; [`SimError::Linalg`] if the
    /// discretisation fails.
    pub fn new(
        vehicle: &'v Vehicle,
        model: &Model,
        dt_s: f64,
        solver: Solver,
        channels: Option<&[&str]>,
    ) -> Result<Self, SimError> {
        check_step(model, dt_s, solver)?;
        Self::prepare(vehicle, model, dt_s, solver, channels)
    }

    /// [`Simulator::new`] for a step and solver already checked.
    fn prepare(
        vehicle: &'v Vehicle,
        model: &Model,
        dt_s: f64,
        solver: Solver,
        channels: Option<&[&str]>,
    ) -> Result<Self, SimError> {
        let outputs = outputs::all(vehicle, model);
        // Validate the names now rather than at the first run.
        let recorded = Recorder::new(&outputs, channels)
            .map_err(|bad| SimError::BadSetting {
                name: "channels",
                value: f64::NAN,
                reason: format!("no channel called {bad:?}"),
            })?
            .info;
        let statics = statics::solve(vehicle, model)?;
        let fm = ForceModel::new(model, &statics);
        let march = match solver {
            Solver::Linear => March::Linear(LinearDiscretization::new(model, dt_s)?),
            Solver::Nonlinear {
                options,
                tolerances,
                method,
            } => {
                let fm_ref = &fm;
                let exact = match method {
                    NonlinearMethod::Exact => regime::Regimes::compile(fm_ref, options),
                    NonlinearMethod::Dopri5 => None,
                };
                match exact {
                    Some(regimes) => March::Exact(Box::new(regimes)),
                    None => March::Nonlinear {
                        options,
                        tolerances,
                    },
                }
            }
        };
        Ok(Self {
            vehicle: std::marker::PhantomData,
            dt_s,
            solver,
            fm,
            march,
            outputs,
            select: channels.map(|c| c.iter().map(|s| s.to_string()).collect()),
            channels: recorded,
        })
    }

    /// Output step, s.
    pub fn dt_s(&self) -> f64 {
        self.dt_s
    }

    /// The channels a run records, in order.
    pub fn channels(&self) -> &[ChannelInfo] {
        &self.channels
    }

    /// The plan of a run over `road` at `speed_mps` for `duration_s` (what
    /// [`Simulator::run_to`] gives its sink at the start): the channels,
    /// the time grid and the course's entry and exit times.
    ///
    /// # Errors
    /// As [`Simulator::run`], for the settings.
    pub fn plan(
        &self,
        road: &RoadInput<'_>,
        speed_mps: f64,
        duration_s: f64,
    ) -> Result<RunPlan<'_>, SimError> {
        let settings = self.check_run(road, speed_mps, duration_s)?;
        Ok(self.plan_of(road, &settings))
    }

    /// The plan of a checked run.
    fn plan_of(&self, road: &RoadInput<'_>, settings: &RunSettings) -> RunPlan<'_> {
        RunPlan {
            channels: &self.channels,
            n_samples: (settings.duration_s / settings.dt_s).round() as usize + 1,
            dt_s: settings.dt_s,
            course_entry_time_s: road.course_entry_time_s(),
            course_exit_time_s: road.course_exit_time_s(),
        }
    }

    /// The settings of a run over `road` at `speed_mps` for `duration_s`,
    /// checked as [`Simulator::run`] documents.
    fn check_run(
        &self,
        road: &RoadInput<'_>,
        speed_mps: f64,
        duration_s: f64,
    ) -> Result<RunSettings, SimError> {
        let settings = RunSettings {
            speed_mps,
            duration_s,
            dt_s: self.dt_s,
            solver: self.solver,
        };
        check_span(speed_mps, duration_s, self.dt_s)?;
        if road.speed_mps != speed_mps {
            return Err(SimError::BadSetting {
                name: "speed_mps",
                value: road.speed_mps,
                reason: format!(
                    "the road input was built for {} m/s, the run asks for {} m/s",
                    road.speed_mps, speed_mps
                ),
            });
        }
        if road.n_stations() != self.fm.suspension_of.len() {
            return Err(SimError::BadSetting {
                name: "stations",
                value: road.n_stations() as f64,
                reason: format!(
                    "the road input has {} stations, the model {}",
                    road.n_stations(),
                    self.fm.suspension_of.len()
                ),
            });
        }
        Ok(settings)
    }

    /// Drive over `road` (built for `speed_mps`) for `duration_s`;
    /// `progress(fraction)` is called now and then.
    ///
    /// # Errors
    /// [`SimError::BadSetting`] for a non-positive speed or duration, a road
    /// built for another speed or number of stations, or too many samples;
    /// for the nonlinear solver, [`SimError::TooStiff`] before the run when
    /// an always-acting spring, damper or contact is too fast for the step
    /// budget ([`nonlinear::step_budget`]: even steps at the stability limit
    /// `3.3 τ` of its time scale τ would exceed it), or during the run when
    /// at the pace of the last two [`nonlinear::PROGRESS_WINDOW`]s it would
    /// exceed the budget because a law acting then is that fast or a switch
    /// chatters; [`SimError::Incomplete`] when the step collapses or the
    /// budget runs out for the tolerances' sake.
    pub fn run(
        &self,
        road: &RoadInput<'_>,
        speed_mps: f64,
        duration_s: f64,
        progress: &mut dyn FnMut(f64),
    ) -> Result<Response, SimError> {
        self.run_recorded(road, speed_mps, duration_s, Recording::new(), progress)
    }

    /// Drive over `road` as [`Simulator::run`] does, pushing every block of
    /// output rows to `sink` as the march makes them instead of keeping
    /// them: memory does not grow with `duration_s` (beyond what the sink
    /// keeps).
    ///
    /// # Errors
    /// As [`Simulator::run`]; [`SimError::Stopped`] when the sink stops the
    /// run.
    pub fn run_to(
        &self,
        road: &RoadInput<'_>,
        speed_mps: f64,
        duration_s: f64,
        sink: &mut dyn ChannelSink,
        progress: &mut dyn FnMut(f64),
    ) -> Result<RunReport, SimError> {
        let settings = self.check_run(road, speed_mps, duration_s)?;
        run_on(self, road, &settings, sink, progress)
    }

    /// [`Simulator::run`] into `recording`.
    fn run_recorded(
        &self,
        road: &RoadInput<'_>,
        speed_mps: f64,
        duration_s: f64,
        mut recording: Recording,
        progress: &mut dyn FnMut(f64),
    ) -> Result<Response, SimError> {
        let report = self.run_to(road, speed_mps, duration_s, &mut recording, progress)?;
        Ok(Response::from_recording(recording, report))
    }

    /// As [`Simulator::run`], writing into `out` and reusing the sample
    /// buffers a previous run left there: in a sweep this spares the
    /// allocation and first touch of the output memory (≈ 45 MB for every
    /// channel of a 60 s run at 1 kHz). On error `out` is left empty.
    ///
    /// # Errors
    /// As [`Simulator::run`].
    pub fn run_into(
        &self,
        road: &RoadInput<'_>,
        speed_mps: f64,
        duration_s: f64,
        out: &mut Response,
        progress: &mut dyn FnMut(f64),
    ) -> Result<(), SimError> {
        let old = std::mem::replace(out, Response::empty());
        let recording = Recording::reusing(old.time_s, old.channels);
        *out = self.run_recorded(road, speed_mps, duration_s, recording, progress)?;
        Ok(())
    }
}

/// The names, descriptions and kinds of every channel a run of `vehicle`
/// can record, in output order.
pub fn available_channels(vehicle: &Vehicle) -> Vec<(String, String, ChannelKind)> {
    outputs::all(vehicle, &Model::from_vehicle(vehicle))
        .into_iter()
        .map(|o| (o.name, o.description, o.kind))
        .collect()
}

/// How a prepared simulator marches in time.
#[derive(Debug)]
enum March {
    /// The exact discretisation of the linear model.
    Linear(LinearDiscretization),
    /// The adaptive solver with these nonlinearities and tolerances.
    Nonlinear {
        options: NonlinearOptions,
        tolerances: Tolerances,
    },
    /// The exact regime solver (each run starts from a copy).
    Exact(Box<regime::Regimes>),
}

/// What a time march writes into: the block of primitives, the recorder
/// that turns it into channel values, the block's times, the sink the rows
/// go to, and the progress callback.
struct Outlet<'a, 'p> {
    block: Block,
    rec: Recorder,
    /// Times of the samples in the block.
    times: Vec<f64>,
    /// Samples made (pushed into a block) so far.
    made: usize,
    /// Time of the last sample made, s.
    last_t: f64,
    n_samples: usize,
    report_every: usize,
    sink: &'a mut dyn ChannelSink,
    /// The sink asked to stop.
    stopped: bool,
    progress: &'a mut (dyn FnMut(f64) + 'p),
}

impl Outlet<'_, '_> {
    /// Count the sample (at `t`) just pushed into the block.
    fn count(&mut self, t: f64) {
        if self.made % self.report_every == 0 {
            (self.progress)(self.made as f64 / self.n_samples as f64);
        }
        self.times.push(t);
        self.made += 1;
        self.last_t = t;
    }

    /// Compute the block's channels and give its rows to the sink.
    fn deliver(&mut self, fm: &ForceModel) {
        let len = self.block.len;
        if len == 0 {
            return;
        }
        self.rec.flush(fm, &mut self.block);
        if !self.stopped {
            let rows = self.rec.rows(self.made - len, &self.times[..len]);
            self.stopped = self.sink.push(&rows).is_break();
        }
        self.times.clear();
    }

    /// Record a nonlinear march's sample at `t`: the state `(q, q̇)`, the
    /// accelerations, the road `(r, ṙ)` and the tensions, delivering a full
    /// block.
    fn record(
        &mut self,
        fm: &ForceModel,
        t: f64,
        (q, qd, qdd): (&[f64], &[f64], &[f64]),
        (r, rd): (&[f64], &[f64]),
        tension: &[f64],
    ) {
        self.block.push(q, qd, Some(qdd), r, rd, Some(tension));
        self.count(t);
        if self.block.is_full() {
            self.deliver(fm);
        }
    }

    /// Sample `k` (at `t`) was pushed into the block: count it, and
    /// complete and deliver a full block (or the last one) in the linear
    /// model.
    fn pushed_linear(
        &mut self,
        t: f64,
        fm: &ForceModel,
        disc: &LinearDiscretization,
        elements: &[usize],
    ) {
        self.count(t);
        if self.block.is_full() || self.made == self.n_samples {
            self.block.complete_linear(fm, disc.minv_cr(), elements);
            self.deliver(fm);
        }
    }
}

/// The time march of [`Simulator::run_to`], settings checked.
fn run_on(
    sim: &Simulator<'_>,
    road: &RoadInput<'_>,
    settings: &RunSettings,
    sink: &mut dyn ChannelSink,
    progress: &mut dyn FnMut(f64),
) -> Result<RunReport, SimError> {
    let fm = &sim.fm;
    let plan = sim.plan_of(road, settings);
    let n_samples = plan.n_samples;
    let dt = settings.dt_s;
    // Either nonlinear method: the exact one's Taylor series, like an
    // explicit solver, needs pieces no longer than a few time scales of the
    // fastest law.
    if let Solver::Nonlinear {
        options,
        tolerances,
        ..
    } = sim.solver
    {
        check_stiffness(fm, options, tolerances, (n_samples - 1) as f64 * dt)?;
    }
    let names: Option<Vec<&str>> = sim
        .select
        .as_ref()
        .map(|v| v.iter().map(String::as_str).collect());
    let rec = Recorder::new(&sim.outputs, names.as_deref())
        .expect("channel names checked in Simulator::new");
    if sink.start(&plan) == ControlFlow::Break(()) {
        return Err(SimError::Stopped { samples: 0 });
    }
    let mut out = Outlet {
        block: Block::new(fm.n_dofs(), road.n_stations(), fm.n_elements()),
        rec,
        times: Vec::with_capacity(BLOCK),
        made: 0,
        last_t: 0.0,
        n_samples,
        report_every: (n_samples / 100).max(1),
        sink,
        stopped: false,
        progress,
    };
    let solver = match &sim.march {
        March::Linear(disc) => {
            if disc.batched() {
                march_linear_batched(fm, disc, road, dt, &mut out);
            } else {
                march_linear(fm, disc, road, dt, &mut out);
            }
            SolverReport::Linear { dt_s: dt }
        }
        &March::Nonlinear {
            options,
            tolerances,
        } => SolverReport::Nonlinear {
            options,
            tolerances,
            method: NonlinearMethod::Dopri5,
            stats: march_nonlinear(fm, options, tolerances, road, dt, &mut out)?,
        },
        March::Exact(regimes) => {
            let Solver::Nonlinear {
                options,
                tolerances,
                ..
            } = sim.solver
            else {
                unreachable!("the exact march is built for the nonlinear solver")
            };
            SolverReport::Nonlinear {
                options,
                tolerances,
                method: NonlinearMethod::Exact,
                stats: march_exact(fm, options, regimes, road, dt, &mut out)?,
            }
        }
    };
    if out.stopped {
        return Err(SimError::Stopped { samples: out.made });
    }
    (out.progress)(1.0);
    finish(road, &out, solver)
}

/// The linear march, one step at a time: `x_{k+1} = Φ x_k + (Γ₁ − Γ₂) r_k + Γ₂ r_{k+1}`.
fn march_linear(
    fm: &ForceModel,
    disc: &LinearDiscretization,
    road: &RoadInput<'_>,
    dt: f64,
    sink: &mut Outlet<'_, '_>,
) {
    let (n, m) = (fm.n_dofs(), road.n_stations());
    let elements = sink.rec.needed_elements(fm);
    let mut x = vec![0.0; 2 * n];
    let mut x_next = vec![0.0; 2 * n];
    let mut work = vec![0.0; 2 * n + 2 * m];
    let (mut r0, mut rd0) = (vec![0.0; m], vec![0.0; m]);
    let (mut r1, mut rd1) = (vec![0.0; m], vec![0.0; m]);
    let mut cursor = road.cursor();
    cursor.eval(0.0, &mut r0, &mut rd0);
    for k in 0..sink.n_samples {
        if sink.stopped {
            return;
        }
        let t = k as f64 * dt;
        if k > 0 {
            cursor.eval(t, &mut r1, &mut rd1);
            disc.step(&x, &r0, &r1, &mut work, &mut x_next);
            std::mem::swap(&mut x, &mut x_next);
            std::mem::swap(&mut r0, &mut r1);
            std::mem::swap(&mut rd0, &mut rd1);
        }
        // q and p now; q̇, forces and q̈ along time per block.
        sink.block.push(&x[..n], &x[n..], None, &r0, &rd0, None);
        sink.pushed_linear(t, fm, disc, &elements);
    }
}

/// The linear march for a large state: chunks of [`BLOCK`] samples, the
/// chunk's road first (slot j + 1 holds sample k0 + j, slot 0 the sample
/// before the chunk), its road terms in one product, then the steps.
fn march_linear_batched(
    fm: &ForceModel,
    disc: &LinearDiscretization,
    road: &RoadInput<'_>,
    dt: f64,
    sink: &mut Outlet<'_, '_>,
) {
    let (n, m) = (fm.n_dofs(), road.n_stations());
    let ns = 2 * n;
    let elements = sink.rec.needed_elements(fm);
    let mut x = vec![0.0; ns];
    let mut x_next = vec![0.0; ns];
    let mut cursor = road.cursor();
    let mut roads = vec![0.0; (BLOCK + 1) * m];
    let mut rds = vec![0.0; (BLOCK + 1) * m];
    let mut u = vec![0.0; BLOCK * ns];
    let mut k0 = 0;
    while k0 < sink.n_samples && !sink.stopped {
        let len = BLOCK.min(sink.n_samples - k0);
        for j in 0..len {
            let t = (k0 + j) as f64 * dt;
            let slot = (j + 1) * m..(j + 2) * m;
            cursor.eval(t, &mut roads[slot.clone()], &mut rds[slot]);
        }
        if k0 == 0 {
            // No step into sample 0: slot 0 is never used.
            roads.copy_within(m..2 * m, 0);
        }
        disc.road_terms(&roads, len, &mut u);
        for j in 0..len {
            let k = k0 + j;
            if k > 0 {
                disc.step_with(&x, &u[j * ns..(j + 1) * ns], &mut x_next);
                std::mem::swap(&mut x, &mut x_next);
            }
            let slot = (j + 1) * m..(j + 2) * m;
            sink.block.push(
                &x[..n],
                &x[n..],
                None,
                &roads[slot.clone()],
                &rds[slot],
                None,
            );
            sink.pushed_linear(k as f64 * dt, fm, disc, &elements);
        }
        roads.copy_within(len * m..(len + 1) * m, 0);
        rds.copy_within(len * m..(len + 1) * m, 0);
        k0 += len;
    }
}

/// The nonlinear march: the adaptive solver, each output sample recorded
/// with its accelerations and tensions.
///
/// # Errors
/// As [`stall_error`] when the solver stops early.
fn march_nonlinear(
    fm: &ForceModel,
    options: NonlinearOptions,
    tolerances: Tolerances,
    road: &RoadInput<'_>,
    dt: f64,
    sink: &mut Outlet<'_, '_>,
) -> Result<StepStats, SimError> {
    let n = fm.n_dofs();
    let n_samples = sink.n_samples;
    let mut sys = nonlinear::System::new(fm, road, options);
    let mut dy = vec![0.0; 2 * n];
    let t_end = (n_samples - 1) as f64 * dt;
    let breaks = road.slope_break_times_s(t_end);
    let result = nonlinear::integrate(
        &mut sys,
        tolerances,
        t_end,
        dt,
        n_samples,
        &breaks,
        |sys, t, y| {
            if sink.stopped {
                return;
            }
            sys.rhs(t, y, &mut dy);
            let (q, qd) = y.split_at(n);
            let road = (&sys.r[..], &sys.rd[..]);
            sink.record(sys.fm, t, (q, qd, &dy[n..]), road, &sys.tension);
        },
    );
    let stats =
        result.map_err(|stall| stall_error(fm, options, &stall, t_end, sink.made, n_samples))?;
    sink.deliver(fm);
    Ok(stats)
}

/// The exact regime march ([`regime::integrate`]): each output sample
/// recorded with its accelerations and tensions, as [`march_nonlinear`].
///
/// # Errors
/// As [`stall_error`] when the solver stops early.
fn march_exact(
    fm: &ForceModel,
    options: NonlinearOptions,
    template: &regime::Regimes,
    road: &RoadInput<'_>,
    dt: f64,
    sink: &mut Outlet<'_, '_>,
) -> Result<StepStats, SimError> {
    let n = fm.n_dofs();
    let n_samples = sink.n_samples;
    let mut regimes = template.clone();
    let mut qdd = vec![0.0; n];
    let mut tension = vec![0.0; fm.n_elements()];
    let t_end = (n_samples - 1) as f64 * dt;
    let result = regime::integrate(&mut regimes, road, dt, n_samples, |t, y, r, rd| {
        if sink.stopped {
            return;
        }
        let (q, qd) = y.split_at(n);
        let s = forces::Kinematics { q, qd, r, rd };
        fm.eval(options, s, &mut tension, &mut qdd);
        sink.record(fm, t, (q, qd, &qdd), (r, rd), &tension);
    });
    let stats =
        result.map_err(|stall| stall_error(fm, options, &stall, t_end, sink.made, n_samples))?;
    sink.deliver(fm);
    Ok(stats)
}

/// The report of a finished march, with the warnings about the course.
///
/// # Errors
/// [`SimError::Incomplete`] when fewer samples than wanted were made.
fn finish(
    road: &RoadInput<'_>,
    out: &Outlet<'_, '_>,
    solver: SolverReport,
) -> Result<RunReport, SimError> {
    let mut warnings = Vec::new();
    let entry = road.course_entry_time_s();
    let exit = road.course_exit_time_s();
    let t_end = out.last_t;
    if t_end > exit {
        warnings.push(format!(
            "the run leaves the course: the rear wheel passes the course end ({:.1} m) at t = {exit:.2} s, before the end of the run at {t_end:.2} s; flat ground after it",
            road.course().length_m
        ));
    }
    if t_end <= entry {
        warnings.push(format!("the run ends at {t_end:.2} s, before the front wheel reaches the course at {entry:.2} s"));
    }
    if out.made != out.n_samples {
        return Err(SimError::Incomplete {
            t_reached_s: t_end,
            samples: out.made,
            wanted: out.n_samples,
        });
    }
    Ok(RunReport {
        samples: out.made,
        solver,
        course_entry_time_s: entry,
        course_exit_time_s: exit,
        warnings,
    })
}

/// Refuse a nonlinear run of `t_end_s` whose always-acting laws (springs,
/// dampers, contacts; [`ForceModel::fastest_law`] without a state) are so
/// fast that even steps at Dormand–Prince's stability limit,
/// `3.3 / rate`, exceed the run's [`nonlinear::step_budget`].
fn check_stiffness(
    fm: &ForceModel,
    options: NonlinearOptions,
    tolerances: Tolerances,
    t_end_s: f64,
) -> Result<(), SimError> {
    let budget = nonlinear::step_budget(t_end_s, tolerances.h_max_s);
    if let Some((i, law, rate)) = fm.fastest_law(options, None) {
        let steps_needed = t_end_s * rate / nonlinear::STABILITY_LIMIT;
        if steps_needed > budget as f64 {
            return Err(SimError::TooStiff {
                element: fm.describe(i, law),
                cause: StiffCause::TimeScale {
                    time_scale_s: 1.0 / rate,
                },
                t_s: None,
                duration_s: t_end_s,
                steps_needed,
                budget,
            });
        }
    }
    Ok(())
}

/// The error for a nonlinear run that stopped early: [`SimError::TooStiff`]
/// naming the chattering switch, or the stiffest law acting when the mean
/// step of the last window is within ten times its stability limit;
/// otherwise [`SimError::Incomplete`] (the tolerances, not a stiff element,
/// keep the step short).
pub(crate) fn stall_error(
    fm: &ForceModel,
    options: NonlinearOptions,
    stall: &nonlinear::Stall,
    t_end_s: f64,
    samples: usize,
    wanted: usize,
) -> SimError {
    let incomplete = SimError::Incomplete {
        t_reached_s: stall.t_s,
        samples,
        wanted,
    };
    let nonlinear::StallKind::Budget {
        projected_steps,
        budget,
    } = stall.kind
    else {
        return incomplete;
    };
    let too_stiff = |element, cause| SimError::TooStiff {
        element,
        cause,
        t_s: Some(stall.t_s),
        duration_s: t_end_s,
        steps_needed: projected_steps,
        budget,
    };
    if let Some((index, count, span_s)) = stall.chattering {
        let (i, law) = fm.switch_law(index);
        let (element, change) = match law {
            Law::DamperDirection => (
                fm.describe(i, Law::Damper),
                "switched between its compression and rebound rates",
            ),
            Law::LiftOff => (fm.describe(i, law), "lifted off or touched down"),
            _ => (fm.describe(i, law), "engaged or released"),
        };
        return too_stiff(
            element,
            StiffCause::Switching {
                change,
                count,
                span_s,
            },
        );
    }
    let (q, qd) = stall.y.split_at(fm.n_dofs());
    let state = Kinematics {
        q,
        qd,
        r: &stall.r,
        rd: &stall.rd,
    };
    match fm.fastest_law(options, Some(state)) {
        Some((i, law, rate)) if nonlinear::STABILITY_LIMIT / rate <= 10.0 * stall.mean_step_s => {
            too_stiff(
                fm.describe(i, law),
                StiffCause::TimeScale {
                    time_scale_s: 1.0 / rate,
                },
            )
        }
        _ => incomplete,
    }
}
