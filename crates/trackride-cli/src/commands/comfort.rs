//! `trackride comfort`: ISO 2631-1 comfort metrics and TACOM absorbed power,
//! for the seat and the hull floor under it in a simulated run, or for a
//! measured acceleration record.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use clap::{Args, ValueEnum};
use serde::Serialize;
use trackride::comfort::{
    self, ComfortError, ComfortMetrics, Weighting, WeightingFilter, absorbed_power,
};
use trackride::dsp::WelchConfig;
use trackride::input::{CsvColumn, InputError};
use trackride::metrics::Window;
use trackride::{Model, Vehicle};

use super::print_json;
use crate::simulation::{RunArgs, load_course, run_with_progress};
use crate::table::{Align, Table};

/// The simulated channels evaluated by default: the seat, and the hull
/// floor under it.
const CHANNELS: [&str; 2] = ["accel_seat", "accel_seat_floor"];

/// Frequency weighting on the command line.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum WeightingArg {
    /// Wk: vertical acceleration (health, comfort, perception).
    Wk,
    /// Wd: horizontal acceleration.
    Wd,
    /// Wf: vertical acceleration, motion sickness.
    Wf,
}

impl WeightingArg {
    fn weighting(self) -> Weighting {
        match self {
            WeightingArg::Wk => Weighting::Wk,
            WeightingArg::Wd => Weighting::Wd,
            WeightingArg::Wf => Weighting::Wf,
        }
    }
}

#[derive(Args, Debug)]
pub struct ComfortArgs {
    #[command(flatten)]
    pub run: RunArgs,
    /// A measured acceleration record (CSV with a header row, m/s²) to
    /// evaluate instead of a simulation.
    #[arg(
        long,
        value_name = "FILE.csv",
        conflicts_with_all = ["course", "speed_kmh", "duration", "dt", "solver", "rtol", "atol", "h_max"]
    )]
    pub signal: Option<PathBuf>,
    /// Column of the record (default: the first column that is not time).
    #[arg(long, value_name = "NAME", requires = "signal")]
    pub column: Option<String>,
    /// Sample rate of the record, Hz (default: from its time column).
    #[arg(long = "rate-hz", alias = "rate", value_name = "HZ", requires = "signal", value_parser = crate::args::positive, allow_hyphen_values = true)]
    pub rate: Option<f64>,
    /// Frequency weighting (absorbed power is given for vertical weightings only).
    #[arg(long, value_enum, default_value_t = WeightingArg::Wk)]
    pub weighting: WeightingArg,
    /// Absorbed-power limit, W.
    #[arg(long, default_value_t = absorbed_power::DEFAULT_LIMIT_W, value_name = "W", value_parser = crate::args::positive, allow_hyphen_values = true)]
    pub limit_w: f64,
    /// Simulated acceleration channels to evaluate (comma-separated;
    /// `trackride channels` lists them); default: accel_seat and
    /// accel_seat_floor.
    #[arg(
        long,
        value_delimiter = ',',
        value_name = "NAME,...",
        conflicts_with = "signal"
    )]
    pub channels: Vec<String>,
    /// The window evaluated, START,END in seconds: of the run (default: from
    /// the front wheel reaching the course to its end), or on the record's
    /// clock (its time column, else 0 at the first sample; default: the
    /// whole record). The weighting filters still start at the first sample.
    #[arg(long = "window-s", alias = "window", value_name = "START,END", value_parser = crate::args::time_window_s, allow_hyphen_values = true)]
    pub window: Option<(f64, f64)>,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
    // The 1 s running RMS of the weighted acceleration (the MTVV's) of each
    // channel over the window, with its a_w.
    #[command(flatten)]
    pub plot: super::plot::PlotArg,
}

/// One channel's running RMS for `--plot`: name, `(t, a_w(t))` points and
/// the overall a_w, m/s².
type Trace = (String, Vec<(f64, f64)>, f64);

/// The 1 s running RMS of `data` weighted by `filter` (started at sample
/// 0) over `window`, on the clock where sample 0 is at `t0_s`, reduced to
/// about 2,000 points.
fn running_trace(
    name: &str,
    data: &[f64],
    filter: &WeightingFilter,
    window: std::ops::Range<usize>,
    t0_s: f64,
    a_w: f64,
) -> Result<Trace> {
    let fs_hz = filter.fs_hz();
    let mut f = filter.clone();
    f.reset();
    let mut weighted = vec![0.0; window.end];
    f.process_slice(&data[..window.end], &mut weighted)?;
    let run = comfort::metrics::running_rms(
        &weighted[window.clone()],
        fs_hz,
        comfort::metrics::RUNNING_RMS_INTEGRATION_TIME_S,
    )?;
    let t: Vec<f64> = (0..run.values.len())
        .map(|j| t0_s + window.start as f64 / fs_hz + run.time_s(j))
        .collect();
    let pts = crate::render::plots::decimate_minmax(&t, &run.values, 1000);
    Ok((name.to_string(), pts, a_w))
}

/// `--plot`: every channel's running RMS over the window and its a_w.
fn comfort_svg(title: &str, traces: &[Trace]) -> Result<String> {
    use crate::render::plots::{HLine, Series, XyPlot};
    let mut p = XyPlot::new(
        "plot-comfort",
        title,
        "time [s]",
        "1 s running RMS of a_w [m/s²]",
    );
    p.size = (900, 380);
    for (i, (name, pts, a_w)) in traces.iter().enumerate() {
        let color = super::plot::COLORS[i % super::plot::COLORS.len()];
        p.series
            .push(Series::new(name.clone(), color, pts.clone()).width(1));
        p.hlines.push(HLine {
            label: format!("{name}: a_w {a_w:.3} m/s²"),
            color,
            y: *a_w,
            dashed: true,
        });
    }
    p.render()
}

/// Absorbed power of one record by both methods, W.
struct AbsorbedPower {
    filter_w: f64,
    psd_w: f64,
}

/// Everything reported for one record.
struct Evaluated {
    name: String,
    metrics: ComfortMetrics,
    /// Time of the MTVV window's end on the record's own clock, s.
    mtvv_time_s: f64,
    absorbed: Option<AbsorbedPower>,
}

/// Welch settings for the absorbed power: the longest power-of-two segment
/// that gives three half-overlapping segments (at least 16 samples), so the
/// bins are fine enough for `K(f)`, which changes fast below 1 Hz.
fn psd_config(n: usize) -> WelchConfig {
    let half = (n / 2).max(16);
    WelchConfig {
        segment_len: Some((1usize << (usize::BITS - 1 - half.leading_zeros())).min(n)),
        ..WelchConfig::default()
    }
}

/// Evaluates `data[window]` (the weighting and absorbed-power filters run
/// from sample 0); `t0_s` is the time of sample 0.
fn evaluate(
    name: &str,
    data: &[f64],
    fs_hz: f64,
    filter: &WeightingFilter,
    window: std::ops::Range<usize>,
    t0_s: f64,
) -> Result<Evaluated, ComfortError> {
    let metrics = comfort::evaluate(data, filter, window.clone())?;
    let absorbed = if filter.weighting() == Weighting::Wd {
        None
    } else {
        Some(AbsorbedPower {
            filter_w: absorbed_power::from_signal(data, fs_hz, window.clone())?,
            psd_w: absorbed_power::from_signal_psd(
                &data[window.clone()],
                fs_hz,
                &psd_config(window.len()),
            )?,
        })
    };
    Ok(Evaluated {
        name: name.to_string(),
        mtvv_time_s: t0_s + window.start as f64 / fs_hz + metrics.mtvv_at_s,
        metrics,
        absorbed,
    })
}

pub fn run(v: &Vehicle, a: &ComfortArgs) -> Result<()> {
    if !(a.limit_w.is_finite() && a.limit_w > 0.0) {
        usage_bail!(
            "--limit-w {}: must be a positive number of watts",
            a.limit_w
        );
    }
    a.plot.check()?;
    let weighting = a.weighting.weighting();
    match &a.signal {
        Some(path) => run_signal(path, a, weighting),
        None => run_simulation(v, a, weighting),
    }
}

fn run_simulation(v: &Vehicle, a: &ComfortArgs, weighting: Weighting) -> Result<()> {
    let loaded = load_course(&a.run.road.course)?;
    let model = Model::from_vehicle(v);
    let settings = a.run.checked_settings(&model)?;
    a.run
        .check_memory(trackride::sim::available_channels(v).len(), 0, false)?;
    let fs_hz = 1.0 / settings.dt_s;
    // Refuse a sample rate the weighting cannot take before the run.
    let filter = WeightingFilter::new(weighting, fs_hz).with_context(|| {
        format!(
            "--dt-s {}: the output step sets the sample rate",
            a.run.road.dt
        )
    })?;
    let names = chosen_channels(v, &a.channels)?;
    if let Some((start_s, end_s)) = a.window {
        if end_s > a.run.road.duration + 0.5 * a.run.road.dt {
            usage_bail!(
                "--window-s {start_s},{end_s}: ends after the run (--duration-s {})",
                a.run.road.duration
            );
        }
    } else {
        check_window(v, &loaded.course, a)?;
    }
    let response = run_with_progress(v, &model, &loaded.course, &settings)?;
    let window = match a.window {
        Some((start_s, end_s)) => Window { start_s, end_s },
        None => Window::default_for(&response),
    };
    let (i0, i1) = window.indices(&response.time_s);
    let mut results = Vec::new();
    let mut traces = Vec::new();
    for name in &names {
        let ch = response
            .channel(name)
            .with_context(|| format!("the run has no channel {name}"))?;
        let e = evaluate(name, &ch.data, fs_hz, &filter, i0..i1, 0.0).with_context(|| {
            format!(
                "{name} over the metrics window {:.2}–{:.2} s",
                window.start_s, window.end_s
            )
        })?;
        if a.plot.plot.is_some() {
            traces.push(running_trace(
                name,
                &ch.data,
                &filter,
                i0..i1,
                0.0,
                e.metrics.a_w,
            )?);
        }
        results.push(e);
    }
    let source = format!(
        "{} over {} at {:.1} km/h ({} solver), window {:.2}–{:.2} s",
        v.name,
        loaded.course.name,
        a.run.road.speed_kmh,
        response.solver.name(),
        window.start_s,
        window.end_s
    );
    let source_json = SourceJson::Simulation {
        vehicle: &v.name,
        course: &loaded.course.name,
        speed_kmh: a.run.road.speed_kmh,
        duration_s: a.run.road.duration,
        solver: response.solver.name(),
        window,
        warnings: &response.warnings,
    };
    for w in &response.warnings {
        eprintln!("warning: {w}");
    }
    let svg = match &a.plot.plot {
        Some(_) => Some(comfort_svg(&source, &traces)?),
        None => None,
    };
    report(a, &filter, fs_hz, &source, source_json, &results, svg)
}

/// The channels of `--channels`, each an acceleration channel of the
/// vehicle (the comfort metrics and absorbed power are defined for
/// accelerations), once each; the seat and the floor under it when none.
///
/// # Errors
/// [`crate::usage::UsageError`] naming an unknown or non-acceleration channel.
fn chosen_channels(v: &Vehicle, given: &[String]) -> Result<Vec<String>> {
    let names = crate::args::name_list("--channels", given)?;
    if names.is_empty() {
        return Ok(CHANNELS.iter().map(|s| s.to_string()).collect());
    }
    let available = trackride::sim::available_channels(v);
    let mut chosen: Vec<String> = Vec::with_capacity(names.len());
    for n in names {
        match available.iter().find(|(name, _, _)| name == n) {
            None => usage_bail!("--channels {n}: no such channel; `trackride channels` lists them"),
            Some((_, _, kind)) if *kind != trackride::output::ChannelKind::Acceleration => {
                usage_bail!(
                    "--channels {n}: not an acceleration channel (its unit is {}); comfort evaluates accelerations (accel_*)",
                    kind.unit()
                )
            }
            Some(_) => chosen.push(n.to_string()),
        }
    }
    Ok(chosen)
}

/// Refuse a run whose metrics window (from the front wheel reaching the
/// course to the end of the run or the rear wheel leaving the course,
/// [`Window::default_for`]) is shorter than the running RMS's integration
/// time, before the run, naming `--duration-s` or `--course`.
fn check_window(v: &Vehicle, course: &trackride::terrain::Course, a: &ComfortArgs) -> Result<()> {
    let speed_mps = trackride::units::kmh_to_mps(a.run.road.speed_kmh);
    let road = trackride::sim::RoadInput::new(v, course, speed_mps);
    let (entry_s, exit_s) = (road.course_entry_time_s(), road.course_exit_time_s());
    let need_s = comfort::metrics::RUNNING_RMS_INTEGRATION_TIME_S;
    let (start_s, end_s) = if entry_s >= a.run.road.duration {
        (0.0, a.run.road.duration)
    } else {
        (entry_s, exit_s.min(a.run.road.duration))
    };
    if end_s - start_s >= need_s {
        return Ok(());
    }
    let window = format!(
        "the metrics window {start_s:.2}–{end_s:.2} s is {:.2} s long, and the ISO 2631-1 running RMS (MTVV) needs at least {need_s} s",
        end_s - start_s
    );
    if exit_s < a.run.road.duration {
        usage_bail!(
            "--course {} at --speed-kmh {}: {window} (the vehicle is on the course for {:.2} s); use a longer course or a lower speed",
            a.run.road.course,
            a.run.road.speed_kmh,
            exit_s - entry_s
        );
    }
    usage_bail!(
        "--duration-s {}: {window} (the front wheel reaches the course at {entry_s:.2} s); use --duration-s {} or more",
        a.run.road.duration,
        ((entry_s + need_s) * 100.0).ceil() / 100.0
    );
}

/// An error in the record as an [`InputError`] naming the file, the column and the line.
fn file_error(file: &str, column: &str, line: usize, reason: String) -> anyhow::Error {
    InputError::Invalid {
        file: file.to_string(),
        path: format!("column `{column}`"),
        line,
        column: 1,
        reason,
    }
    .into()
}

/// The record's sample rate: `--rate-hz`, or its time column (which must agree with `--rate-hz`).
fn record_rate(file: &str, col: &CsvColumn, rate: Option<f64>) -> Result<f64> {
    let from_time = match (&col.time_s, &col.time_name) {
        (Some(t), Some(tname)) => Some(comfort::sample_rate_from_time(t).map_err(|e| {
            let line = match &e {
                ComfortError::NonUniformTime { index, .. } => col.lines[index + 1],
                _ => col.lines[0],
            };
            file_error(file, tname, line, e.to_string())
        })?),
        _ => None,
    };
    match (rate, from_time) {
        (Some(r), _) if !(r.is_finite() && r > 0.0) => {
            usage_bail!("--rate-hz {r}: must be a positive number of hertz")
        }
        (Some(r), Some(ft)) if (r - ft).abs() > comfort::TIME_STEP_TOLERANCE * ft => {
            Err(file_error(
                file,
                col.time_name.as_deref().unwrap_or("time"),
                col.lines[0],
                format!(
                    "the time column gives {} Hz, but --rate-hz says {r} Hz",
                    hz(ft)
                ),
            ))
        }
        (Some(r), _) => Ok(r),
        (None, Some(ft)) => Ok(ft),
        (None, None) => Err(InputError::Invalid {
            file: file.to_string(),
            path: "(header)".into(),
            line: 1,
            column: 1,
            reason: "no time column (a header `t` or starting with `time`): give the sample rate with --rate-hz HZ".into(),
        }
        .into()),
    }
}

fn run_signal(path: &Path, a: &ComfortArgs, weighting: Weighting) -> Result<()> {
    let file = path.display().to_string();
    let text = trackride::input::read_text(path, trackride::input::FileKind::Csv)?;
    let col = trackride::input::csv_column(&text, &file, a.column.as_deref())?;
    let fs_hz = record_rate(&file, &col, a.rate)?;
    let filter = WeightingFilter::new(weighting, fs_hz).map_err(|e| {
        file_error(
            &file,
            col.time_name.as_deref().unwrap_or(&col.name),
            col.lines[0],
            e.to_string(),
        )
    })?;
    let n = col.values.len();
    let t0_s = col.time_s.as_ref().map_or(0.0, |t| t[0]);
    let range = match a.window {
        None => 0..n,
        Some(w) => signal_window(w, t0_s, fs_hz, n)?,
    };
    let e = evaluate(&col.name, &col.values, fs_hz, &filter, range.clone(), t0_s).map_err(|e| {
        let line = col.lines[range.end.max(1) - 1];
        match e {
            ComfortError::TooShort { what, needed, got } => file_error(
                &file,
                &col.name,
                line,
                format!(
                    "{got} samples ({:.3} s at {} Hz) are too short: {what} needs {needed}",
                    got as f64 / fs_hz,
                    hz(fs_hz)
                ),
            ),
            other => file_error(&file, &col.name, line, other.to_string()),
        }
    })?;
    let source = match a.window {
        None => format!(
            "{file} column `{}`: {n} samples at {} Hz ({:.2} s)",
            col.name,
            hz(fs_hz),
            n as f64 / fs_hz
        ),
        Some(_) => format!(
            "{file} column `{}`: samples {}–{} of {n} at {} Hz, window {:.2}–{:.2} s",
            col.name,
            range.start + 1,
            range.end,
            hz(fs_hz),
            t0_s + range.start as f64 / fs_hz,
            t0_s + (range.end - 1) as f64 / fs_hz
        ),
    };
    let source_json = SourceJson::Signal {
        file: &file,
        column: &col.name,
        samples: n,
        sample_rate_from: if a.rate.is_some() {
            "--rate-hz"
        } else {
            "time column"
        },
        window: a.window.map(|_| Window {
            start_s: t0_s + range.start as f64 / fs_hz,
            end_s: t0_s + (range.end - 1) as f64 / fs_hz,
        }),
    };
    let svg = match &a.plot.plot {
        Some(_) => Some(comfort_svg(
            &source,
            &[running_trace(
                &col.name,
                &col.values,
                &filter,
                range.clone(),
                t0_s,
                e.metrics.a_w,
            )?],
        )?),
        None => None,
    };
    report(a, &filter, fs_hz, &source, source_json, &[e], svg)
}

/// The samples `[i0, i1)` of `--window-s START,END` on a record of `n`
/// samples at `fs_hz` whose first sample is at `t0_s`: from the first sample
/// at or after START to the last at or before END.
///
/// # Errors
/// [`crate::usage::UsageError`] when the window holds fewer than two
/// samples of the record.
fn signal_window(
    (start_s, end_s): (f64, f64),
    t0_s: f64,
    fs_hz: f64,
    n: usize,
) -> Result<std::ops::Range<usize>> {
    // A sample within a millionth of a step of an edge counts as on it.
    let eps = 1e-6;
    let i0 = ((start_s - t0_s) * fs_hz - eps).ceil().max(0.0);
    let i1 = ((end_s - t0_s) * fs_hz + eps).floor() + 1.0;
    let last_s = t0_s + (n - 1) as f64 / fs_hz;
    if i1 > n as f64 + 0.5 || i1 - i0 < 2.0 {
        usage_bail!(
            "--window-s {start_s},{end_s}: the record spans {t0_s:.3}–{last_s:.3} s; give a window inside it"
        );
    }
    Ok(i0 as usize..i1 as usize)
}

/// A sample rate for messages: at most six decimals, no float noise.
fn hz(x: f64) -> f64 {
    (x * 1e6).round() / 1e6
}

fn opt(v: Option<f64>, decimals: usize) -> String {
    v.map_or("—".into(), |x| format!("{x:.decimals$}"))
}

/// What was evaluated, in `--json`.
#[derive(Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
enum SourceJson<'a> {
    /// A run of the vehicle over a course.
    Simulation {
        vehicle: &'a str,
        course: &'a str,
        speed_kmh: f64,
        duration_s: f64,
        solver: &'static str,
        /// The metrics window.
        window: Window,
        warnings: &'a [String],
    },
    /// A column of a measured record.
    Signal {
        file: &'a str,
        column: &'a str,
        samples: usize,
        /// `--rate-hz` or `time column`.
        sample_rate_from: &'static str,
        /// The samples evaluated, on the record's clock (`--window-s`; the
        /// whole record when null).
        window: Option<Window>,
    },
}

/// `trackride comfort --json` (keys print in alphabetical order, see [`print_json`]).
#[derive(Serialize)]
struct ComfortJson<'a> {
    source: SourceJson<'a>,
    sample_rate_hz: f64,
    weighting: WeightingJson,
    absorbed_power_limit_w: f64,
    channels: Vec<ChannelJson<'a>>,
}

/// The frequency weighting and its digital filter.
#[derive(Serialize)]
struct WeightingJson {
    name: &'static str,
    description: &'static str,
    filter: FilterJson,
}

/// How closely the digital filter follows W(f).
#[derive(Serialize)]
struct FilterJson {
    accuracy_band_hz: [f64; 2],
    max_magnitude_error: f64,
    max_phase_error_deg: f64,
    prewarp_hz: [Option<f64>; 4],
}

/// One evaluated record.
#[derive(Serialize)]
struct ChannelJson<'a> {
    name: &'a str,
    samples: usize,
    duration_s: f64,
    unweighted_rms_m_per_s2: f64,
    a_w_m_per_s2: f64,
    peak_m_per_s2: f64,
    crest_factor: Option<f64>,
    mtvv_m_per_s2: f64,
    /// On the record's own clock.
    mtvv_at_s: f64,
    mtvv_ratio: Option<f64>,
    vdv_m_per_s1_75: f64,
    vdv_ratio: Option<f64>,
    additional_evaluation: AdditionalJson,
    comfort: ReactionJson,
    absorbed_power_w: Option<AbsorbedJson>,
}

/// Whether ISO 2631-1 asks for MTVV and VDV too, and why.
#[derive(Serialize)]
struct AdditionalJson {
    required: bool,
    reasons: Vec<String>,
}

/// The Annex C comfort reaction.
#[derive(Serialize)]
struct ReactionJson {
    label: String,
    classes: Vec<&'static str>,
}

/// Absorbed power by both methods, W.
#[derive(Serialize)]
struct AbsorbedJson {
    filter: f64,
    psd: f64,
    exceeds_limit: bool,
}

impl<'a> ChannelJson<'a> {
    fn of(e: &'a Evaluated, limit_w: f64) -> Self {
        let m = &e.metrics;
        Self {
            name: &e.name,
            samples: m.n_samples,
            duration_s: m.duration_s,
            unweighted_rms_m_per_s2: m.unweighted_rms,
            a_w_m_per_s2: m.a_w,
            peak_m_per_s2: m.peak,
            crest_factor: m.additional.crest_factor,
            mtvv_m_per_s2: m.mtvv,
            mtvv_at_s: e.mtvv_time_s,
            mtvv_ratio: m.additional.mtvv_ratio,
            vdv_m_per_s1_75: m.vdv,
            vdv_ratio: m.additional.vdv_ratio,
            additional_evaluation: AdditionalJson {
                required: m.additional.required(),
                reasons: m.additional.reasons(),
            },
            comfort: ReactionJson {
                label: m.comfort.label(),
                classes: m.comfort.classes.iter().map(|c| c.label()).collect(),
            },
            absorbed_power_w: e.absorbed.as_ref().map(|p| AbsorbedJson {
                filter: p.filter_w,
                psd: p.psd_w,
                exceeds_limit: p.filter_w > limit_w,
            }),
        }
    }
}

fn report(
    a: &ComfortArgs,
    filter: &WeightingFilter,
    fs_hz: f64,
    source: &str,
    source_json: SourceJson<'_>,
    results: &[Evaluated],
    svg: Option<String>,
) -> Result<()> {
    let plotted = match svg {
        Some(svg) => a.plot.write(&svg)?,
        None => None,
    };
    let w = filter.weighting();
    let (lo, hi) = filter.accuracy_band_hz();
    if a.json {
        return print_json(&ComfortJson {
            source: source_json,
            sample_rate_hz: fs_hz,
            weighting: WeightingJson {
                name: w.name(),
                description: w.description(),
                filter: FilterJson {
                    accuracy_band_hz: [lo, hi],
                    max_magnitude_error: filter.max_magnitude_error(),
                    max_phase_error_deg: filter.max_phase_error_deg(),
                    prewarp_hz: filter.prewarp_hz(),
                },
            },
            absorbed_power_limit_w: a.limit_w,
            channels: results
                .iter()
                .map(|e| ChannelJson::of(e, a.limit_w))
                .collect(),
        });
    }
    outln!("Ride comfort (ISO 2631-1) of {source}");
    outln!(
        "weighting {} ({}); digital filter within {:.2} % and {:.1}° of W(f) over {lo}–{hi} Hz at {} Hz\n",
        w.name(),
        w.description(),
        100.0 * filter.max_magnitude_error(),
        filter.max_phase_error_deg(),
        hz(fs_hz)
    );
    let mut header = vec!["metric", "unit"];
    let mut align = vec![Align::Left, Align::Left];
    for e in results {
        header.push(&e.name);
        align.push(Align::Right);
    }
    let mut t = Table::new(&header, &align);
    let mut row = |label: &str, unit: &str, cell: &dyn Fn(&Evaluated) -> String| {
        let mut r = vec![label.to_string(), unit.to_string()];
        for e in results {
            r.push(cell(e));
        }
        t.row(r);
    };
    row("unweighted RMS", "m/s²", &|e| {
        format!("{:.3}", e.metrics.unweighted_rms)
    });
    row(&format!("a_w ({})", w.name()), "m/s²", &|e| {
        format!("{:.3}", e.metrics.a_w)
    });
    row("peak |a_w|", "m/s²", &|e| format!("{:.3}", e.metrics.peak));
    row("crest factor", "", &|e| {
        opt(e.metrics.additional.crest_factor, 2)
    });
    row("MTVV (1 s running RMS)", "m/s²", &|e| {
        format!("{:.3}", e.metrics.mtvv)
    });
    row("  at", "s", &|e| format!("{:.2}", e.mtvv_time_s));
    row("MTVV / a_w (limit 1.5)", "", &|e| {
        opt(e.metrics.additional.mtvv_ratio, 2)
    });
    row("VDV", "m/s^1.75", &|e| format!("{:.3}", e.metrics.vdv));
    row("VDV / (a_w T^1/4) (limit 1.75)", "", &|e| {
        opt(e.metrics.additional.vdv_ratio, 2)
    });
    row("report MTVV and VDV too", "", &|e| {
        if e.metrics.additional.required() {
            "yes".into()
        } else {
            "no".into()
        }
    });
    row("comfort (Annex C)", "", &|e| e.metrics.comfort.label());
    if results.iter().any(|e| e.absorbed.is_some()) {
        row("absorbed power (filter)", "W", &|e| {
            e.absorbed
                .as_ref()
                .map_or("—".into(), |p| format!("{:.3}", p.filter_w))
        });
        row("absorbed power (PSD)", "W", &|e| {
            e.absorbed
                .as_ref()
                .map_or("—".into(), |p| format!("{:.3}", p.psd_w))
        });
        let limit = a.limit_w;
        row(&format!("vs the {limit} W limit"), "", &|e| {
            e.absorbed.as_ref().map_or("—".into(), |p| {
                if p.filter_w > limit {
                    "above".into()
                } else {
                    "below".into()
                }
            })
        });
    }
    out!("{}", t.render());
    for e in results {
        for r in e.metrics.additional.reasons() {
            outln!("{}: the additional evaluation applies: {r}", e.name);
        }
    }
    if let Some(p) = plotted {
        outln!("\nwrote {}", p.display());
    }
    Ok(())
}
