//! What every command that runs a simulation shares: the run options
//! (`--course`, `--speed-kmh`, `--duration-s`, `--dt-s`, `--solver`, the
//! tolerances and the memory budget) checked with errors that name them,
//! the course by name or file, and a run with a progress bar.

use std::io::IsTerminal;

use anyhow::Result;
use clap::{Args, ValueEnum};
use trackride::mobility::RideLimitError;
use trackride::mobility::ride_limit;
use trackride::modal::StepLimit;
use trackride::sim::{self, NonlinearOptions, Response, RunSettings, Solver, Tolerances};
use trackride::study::course::{self, CourseError, LoadedCourse};
use trackride::terrain::Course;
use trackride::{Model, Vehicle, units};

use crate::usage::UsageError;

/// Solver choice on the command line.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum SolverArg {
    /// Exact first-order-hold discretisation of the linear model.
    Linear,
    /// Asymmetric dampers, lift-off and bump stops: each linear regime stepped exactly, switches located on the exact solution (Dormand–Prince where a spring curve is nonlinear).
    Nonlinear,
    /// The nonlinear model by adaptive Dormand–Prince 5(4): the reference method.
    Dopri5,
}

impl SolverArg {
    /// The engine's solver with every nonlinearity on and `tolerances` for
    /// the adaptive method.
    pub fn solver(self, tolerances: trackride::sim::Tolerances) -> Solver {
        let nonlinear = |method| Solver::Nonlinear {
            method,
            options: NonlinearOptions::ALL,
            tolerances,
        };
        match self {
            SolverArg::Linear => Solver::Linear,
            SolverArg::Nonlinear => nonlinear(trackride::sim::NonlinearMethod::Exact),
            SolverArg::Dopri5 => nonlinear(trackride::sim::NonlinearMethod::Dopri5),
        }
    }
}

/// The course and how it is driven: what every command that runs or samples
/// the road over time shares (`simulate`, `export road-input`, …).
#[derive(Args, Clone, Debug)]
pub struct RoadArgs {
    /// Course: an embedded name (sine-7m, apg-bumps, iso-d) or a course file.
    #[arg(long, default_value = "sine-7m", value_name = "NAME|FILE")]
    pub course: String,
    /// Vehicle speed, km/h.
    #[arg(long, default_value_t = 15.0, value_name = "V", value_parser = crate::args::speed_kmh, allow_hyphen_values = true)]
    pub speed_kmh: f64,
    /// Simulated time, s.
    #[arg(long = "duration-s", alias = "duration", default_value_t = 60.0, value_name = "S", value_parser = crate::args::positive, allow_hyphen_values = true)]
    pub duration: f64,
    /// Output step, s (also the linear solver's step).
    #[arg(long = "dt-s", alias = "dt", default_value_t = 1e-3, value_name = "S", value_parser = crate::args::positive, allow_hyphen_values = true)]
    pub dt: f64,
}

/// The nonlinear solver's tolerances (`simulate`, `export fmu`, …); the
/// defaults are the engine's [`Tolerances::default`], written as `--help`
/// prints them (a test holds the two together).
#[derive(Args, Clone, Debug)]
pub struct ToleranceArgs {
    /// Nonlinear solver: relative tolerance.
    #[arg(long, default_value = "1e-6", value_parser = crate::args::positive, allow_hyphen_values = true)]
    pub rtol: f64,
    /// Nonlinear solver: absolute tolerance (m, rad, m/s, rad/s).
    #[arg(long, default_value = "1e-9", value_parser = crate::args::positive, allow_hyphen_values = true)]
    pub atol: f64,
    /// Nonlinear solver: largest step, s.
    #[arg(long = "h-max-s", alias = "h-max", default_value = "5e-3", value_name = "S", value_parser = crate::args::positive, allow_hyphen_values = true)]
    pub h_max: f64,
}

impl ToleranceArgs {
    /// The engine's tolerances.
    pub fn tolerances(&self) -> Tolerances {
        Tolerances {
            rtol: self.rtol,
            atol: self.atol,
            h_max_s: self.h_max,
        }
    }

    /// The option (as typed, with its value) that an engine setting named
    /// `name` (`rtol`, `atol`, `h_max_s`) came from, if it is one of these.
    pub fn flag(&self, name: &str) -> Option<String> {
        match name {
            "rtol" => Some(format!("--rtol {}", self.rtol)),
            "atol" => Some(format!("--atol {}", self.atol)),
            "h_max_s" => Some(format!("--h-max-s {}", self.h_max)),
            _ => None,
        }
    }
}

/// Options shared by every command that runs a simulation.
#[derive(Args, Clone, Debug)]
pub struct RunArgs {
    #[command(flatten)]
    pub road: RoadArgs,
    /// Solver.
    #[arg(long, value_enum, default_value_t = SolverArg::Linear)]
    pub solver: SolverArg,
    #[command(flatten)]
    pub tolerances: ToleranceArgs,
    /// Refuse a run whose recorded channels and outputs would need more
    /// memory than this, GiB (`--channels` records fewer).
    #[arg(long, default_value_t = DEFAULT_MAX_MEMORY_GIB, value_name = "GIB", value_parser = crate::args::memory_gib, allow_hyphen_values = true)]
    pub max_memory_gb: f64,
}

impl RunArgs {
    /// Engine settings from the arguments.
    pub fn settings(&self) -> RunSettings {
        RunSettings {
            speed_mps: units::kmh_to_mps(self.road.speed_kmh),
            duration_s: self.road.duration,
            dt_s: self.road.dt,
            solver: self.solver.solver(self.tolerances.tolerances()),
        }
    }
}

/// Default of `--max-memory-gb`, GiB.
pub const DEFAULT_MAX_MEMORY_GIB: f64 = 4.0;

/// Bytes per value of `channels.csv` and `spectrum.csv` as held in memory
/// before writing: a shortest round-trip float (up to 23 characters) and a
/// comma.
const CSV_BYTES_PER_VALUE: f64 = 24.0;

impl RunArgs {
    /// The engine settings, checked against the model, with errors naming
    /// the options as typed: `--dt-s` no longer than `--duration-s` and fine
    /// enough for the highest mode, and the engine's own checks.
    ///
    /// # Errors
    /// [`UsageError`] naming the option.
    pub fn checked_settings(&self, model: &Model) -> Result<RunSettings> {
        if self.road.dt > self.road.duration {
            usage_bail!(
                "--dt-s {} s is longer than --duration-s {} s",
                crate::render::compact(self.road.dt),
                crate::render::compact(self.road.duration)
            );
        }
        let samples = (self.road.duration / self.road.dt).round() + 1.0;
        if samples > sim::MAX_SAMPLES as f64 {
            usage_bail!(
                "--duration-s {} at --dt-s {}: {} output samples, above the limit of {} a run; shorten --duration-s or coarsen --dt-s",
                crate::render::compact(self.road.duration),
                crate::render::compact(self.road.dt),
                if samples < 1e15 {
                    crate::render::grouped(samples, 0)
                } else {
                    crate::render::compact(samples)
                },
                sim::MAX_SAMPLES
            );
        }
        let settings = self.settings();
        sim::check_settings(model, &settings).map_err(|e| {
            let flag = match &e {
                sim::SimError::BadSetting { name, .. } => match *name {
                    "speed_mps" => format!("--speed-kmh {}", self.road.speed_kmh),
                    "duration_s" => format!("--duration-s {}", self.road.duration),
                    other => self
                        .tolerances
                        .flag(other)
                        .unwrap_or_else(|| format!("--dt-s {}", self.road.dt)),
                },
                _ => format!("--dt-s {}", self.road.dt),
            };
            let why = match &e {
                sim::SimError::BadSetting { reason, .. } => reason.clone(),
                other => other.to_string(),
            };
            UsageError(format!("{flag}: {why}"))
        })?;
        Ok(settings)
    }

    /// Refuse a run whose memory would exceed `--max-memory-gb`: the
    /// recorded samples (`samples × (channels + 1) × 8 B`, time included),
    /// the FFT amplitude spectra of the `spectra` acceleration and rate
    /// channels (`samples / 2 × 8 B` each), and, when `csv`, the text of
    /// `channels.csv` and `spectrum.csv`.
    ///
    /// # Errors
    /// [`UsageError`] naming `--max-memory-gb`, `--channels`, `--duration-s`
    /// and `--dt-s` when the estimate exceeds the budget.
    pub fn check_memory(
        &self,
        channels: usize,
        spectra: usize,
        csv: bool,
    ) -> Result<(), UsageError> {
        let samples = (self.road.duration / self.road.dt).round() + 1.0;
        let values = samples * (channels as f64 + 1.0);
        let spectrum_values = 0.5 * samples * spectra as f64;
        let mut bytes = 8.0 * (values + spectrum_values);
        if csv {
            bytes += CSV_BYTES_PER_VALUE * (values + spectrum_values);
        }
        let gib = bytes / f64::from(1u32 << 30);
        if gib <= self.max_memory_gb {
            return Ok(());
        }
        Err(UsageError(format!(
            "--duration-s {} at --dt-s {} is {} samples × {channels} recorded channels: about {gib:.1} GiB of memory{}, above --max-memory-gb {}; record fewer channels with --channels (e.g. --channels accel_seat), shorten --duration-s, coarsen --dt-s, or raise --max-memory-gb",
            self.road.duration,
            self.road.dt,
            crate::render::grouped(samples, 0),
            if csv { " with the CSV text" } else { "" },
            self.max_memory_gb,
        )))
    }
}

/// Bytes a streamed run needs per sample of its metrics window: the
/// whole-window FFT of one channel at a time (the samples, the window, the
/// windowed copy, the bins, the frequencies, the amplitudes and the FFT's
/// scratch).
const STREAMED_BYTES_PER_WINDOW_SAMPLE: f64 = 80.0;

/// Bytes a streamed run needs whatever its length (the blocks, the
/// buffers of the files and the Parquet row group), with a margin.
const STREAMED_FIXED_BYTES: f64 = 64.0 * (1u64 << 20) as f64;

impl RunArgs {
    /// Refuse a streamed run (`simulate`, whose channels go to their file
    /// as the run goes) whose memory would exceed `--max-memory-gb`: a
    /// fixed part and, when it has spectra, the whole-window amplitude
    /// spectrum of one channel at a time, [`STREAMED_BYTES_PER_WINDOW_SAMPLE`]
    /// per sample of the `window_samples` of the metrics window.
    ///
    /// # Errors
    /// [`UsageError`] naming `--max-memory-gb`, `--duration-s` and `--dt-s`.
    pub fn check_streamed_memory(&self, window_samples: usize) -> Result<(), UsageError> {
        let bytes = STREAMED_FIXED_BYTES + STREAMED_BYTES_PER_WINDOW_SAMPLE * window_samples as f64;
        let gib = bytes / f64::from(1u32 << 30);
        if gib <= self.max_memory_gb {
            return Ok(());
        }
        Err(UsageError(format!(
            "--duration-s {} at --dt-s {}: the amplitude spectrum of the {}-sample metrics window needs about {gib:.1} GiB of memory, above --max-memory-gb {}; shorten --duration-s, coarsen --dt-s, record no acceleration or rate channel (--channels), or raise --max-memory-gb",
            self.road.duration,
            self.road.dt,
            crate::render::grouped(window_samples as f64, 0),
            self.max_memory_gb,
        )))
    }
}

/// Resolve an embedded course name or a course file
/// ([`trackride::study::course::load_course`]), with the errors worded for
/// `--course`.
///
/// # Errors
/// [`UsageError`] for an empty name, or a name that is neither embedded
/// nor a file (listing the embedded names); [`trackride::InputError`] for
/// a file that cannot be read or is not a valid course.
pub fn load_course(name_or_path: &str) -> Result<LoadedCourse> {
    course::load_course(name_or_path).map_err(|e| match e {
        CourseError::EmptyName { name, embedded } => UsageError(format!(
            "--course '{name}': the course name is empty; give an embedded name ({embedded}) or a course file"
        ))
        .into(),
        CourseError::NotFound { name, embedded } => UsageError(format!(
            "--course {name}: no embedded course and no file of that name; embedded: {embedded}"
        ))
        .into(),
        CourseError::Input(i) => i.into(),
    })
}

/// Run with a progress bar on stderr when stderr is a terminal.
pub fn run_with_progress(
    vehicle: &Vehicle,
    model: &Model,
    course: &Course,
    settings: &RunSettings,
) -> Result<Response> {
    run_channels_with_progress(vehicle, model, course, settings, None)
}

/// As [`run_with_progress`], recording only the channels named in
/// `channels` (all when `None`).
pub fn run_channels_with_progress(
    vehicle: &Vehicle,
    model: &Model,
    course: &Course,
    settings: &RunSettings,
    channels: Option<&[&str]>,
) -> Result<Response> {
    let bar = progress_bar(&course.name);
    let mut progress = |f: f64| {
        if let Some(b) = &bar {
            b.set_position((f * 1000.0) as u64);
        }
    };
    // Simulator::new checks the step and tolerances, run the rest.
    let r = sim::Simulator::new(vehicle, model, settings.dt_s, settings.solver, channels).and_then(
        |s| {
            let road = sim::RoadInput::new(vehicle, course, settings.speed_mps);
            s.run(
                &road,
                settings.speed_mps,
                settings.duration_s,
                &mut progress,
            )
        },
    );
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    Ok(r?)
}

/// A progress bar of a run over `course` on stderr, when stderr is a
/// terminal (positions 0 … 1000).
pub fn progress_bar(course: &str) -> Option<indicatif::ProgressBar> {
    if !std::io::stderr().is_terminal() {
        return None;
    }
    let b = indicatif::ProgressBar::new(1000);
    b.set_style(
        indicatif::ProgressStyle::with_template(
            "{spinner} simulating {msg} [{bar:30}] {percent:>3}%",
        )
        .expect("valid template")
        .progress_chars("=> "),
    );
    b.set_message(course.to_string());
    Some(b)
}

/// The step of a study as the user knows it: `--dt-s S` when given, else
/// the automatic step and, when it is below the command's `default_s`, the
/// mode that set it.
pub fn step_words(dt_s: f64, given: bool, default_s: f64, limit: &StepLimit) -> String {
    let dt = short(dt_s);
    if given {
        format!("--dt-s {dt}")
    } else if dt_s < default_s {
        format!(
            "the automatic step (--dt-s) of {dt} s, {} samples per period of the vehicle's highest mode at {:.2} Hz",
            trackride::sim::MIN_SAMPLES_PER_PERIOD,
            limit.f_max_hz
        )
    } else {
        format!("the default step (--dt-s) of {dt} s")
    }
}

/// `x` to 12 significant digits, shortest form (`5e-6` s of the 1–2–5
/// series prints as `0.000005`, not `0.0000049999999999999996`).
fn short(x: f64) -> String {
    let rounded: f64 = format!("{x:.11e}").parse().unwrap_or(x);
    format!("{rounded}")
}

/// Bytes in a GiB.
const GIB: f64 = (1u64 << 30) as f64;

/// Refuse a `report` whose runs would exceed `max_memory_gb` or the sample
/// or work limits, before any folder is made ([`trackride::study::budget::check`]),
/// with messages naming `--dt-s` and `--max-memory-gb`.
///
/// # Errors
/// [`UsageError`] naming the options; the engine's error when the modes
/// cannot be computed.
pub fn check_study(
    vehicle: &Vehicle,
    steps: trackride::study::Steps,
    dt_given: bool,
    max_memory_gb: f64,
) -> Result<()> {
    use trackride::study::{DURATION_S, StudyError, budget};
    let model = Model::from_vehicle(vehicle);
    let limit = StepLimit::of(&model)?;
    let remedy = if dt_given {
        "a coarser --dt-s"
    } else if steps.tracks_s < trackride::study::DT_S
        || steps.ride_limit_s < ride_limit::DEFAULT_DT_S
    {
        "a vehicle whose highest mode is lower (a very stiff element on a light mass sets it)"
    } else {
        "a vehicle with fewer stations (the runs record 2 channels a station)"
    };
    let err = match budget::check(vehicle, &model, steps, max_memory_gb * GIB) {
        Ok(_) => return Ok(()),
        Err(e) => e,
    };
    let message = match err {
        StudyError::TooManySamples { dt_s, samples } => format!(
            "{}: each {DURATION_S} s run over a track would have {} samples, above the limit of {}; the report needs {remedy}",
            step_words(dt_s, dt_given, trackride::study::DT_S, &limit),
            crate::render::grouped(samples, 0),
            trackride::sim::MAX_SAMPLES
        ),
        StudyError::Memory {
            dt_s,
            samples,
            channels,
            bytes,
            ..
        } => format!(
            "{}: the {} runs of {DURATION_S} s record {} samples × {channels} channels each, about {:.1} GiB of memory, above --max-memory-gb {max_memory_gb}; raise --max-memory-gb or use {remedy}",
            step_words(dt_s, dt_given, trackride::study::DT_S, &limit),
            budget::RUNS,
            crate::render::grouped(samples, 0),
            bytes / GIB
        ),
        StudyError::RideLimit(r) => {
            let step = step_words(
                steps.ride_limit_s,
                dt_given,
                ride_limit::DEFAULT_DT_S,
                &limit,
            );
            match ride_limit_budget_message(&r, &step, remedy) {
                Some(m) => format!("the report's ride-limit curve: {m}"),
                None => return Err(StudyError::RideLimit(r).into()),
            }
        }
        other => return Err(other.into()),
    };
    Err(UsageError(message).into())
}

/// The usage message of a ride-limit run too long or too much work
/// ([`RideLimitError::TooManySamples`], [`RideLimitError::TooMuchWork`]),
/// beginning with the `step` (as [`step_words`] names it) and ending with
/// `remedy`; `None` for any other error.
pub fn ride_limit_budget_message(e: &RideLimitError, step: &str, remedy: &str) -> Option<String> {
    match e {
        RideLimitError::TooManySamples {
            what,
            speed_mps,
            duration_s,
            samples,
            ..
        } => Some(format!(
            "the slowest {what} run, at {:.2} km/h, lasts {duration_s:.0} s: {} samples at {step}, above the limit of {} samples a run; use {remedy}",
            units::mps_to_kmh(*speed_mps),
            crate::render::grouped(*samples, 0),
            trackride::sim::MAX_SAMPLES
        )),
        RideLimitError::TooMuchWork { work } => Some(format!(
            "the searches would take about {:.1e} state-steps ({} runs of up to {} steps of {} states at {step}), above the budget of {:.0e}; use {remedy}",
            work.state_steps,
            work.runs,
            crate::render::grouped(work.longest_steps, 0),
            work.states,
            ride_limit::MAX_STATE_STEPS
        )),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use clap::Parser;

    use super::*;

    #[derive(Parser)]
    struct Probe {
        #[command(flatten)]
        run: RunArgs,
    }

    #[test]
    fn tolerance_defaults_are_the_engines() {
        let p = Probe::try_parse_from(["probe"]).unwrap();
        let t = p.run.tolerances.tolerances();
        let d = Tolerances::default();
        assert_eq!((t.rtol, t.atol, t.h_max_s), (d.rtol, d.atol, d.h_max_s));
    }

    #[test]
    fn quantity_flags_carry_their_unit_and_keep_the_old_names() {
        let new = Probe::try_parse_from([
            "probe",
            "--duration-s",
            "7",
            "--dt-s",
            "0.002",
            "--h-max-s",
            "0.001",
        ])
        .unwrap();
        let old = Probe::try_parse_from([
            "probe",
            "--duration",
            "7",
            "--dt",
            "0.002",
            "--h-max",
            "0.001",
        ])
        .unwrap();
        for p in [new, old] {
            assert_eq!(p.run.road.duration, 7.0);
            assert_eq!(p.run.road.dt, 0.002);
            assert_eq!(p.run.tolerances.h_max, 0.001);
        }
    }
}
