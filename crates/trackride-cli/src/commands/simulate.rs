//! `trackride simulate`: one run over a course; channels.csv and summary.json.

use std::path::PathBuf;

use anyhow::Result;
use clap::Args;
use serde::Serialize;
use trackride::dsp;
use trackride::metrics::{self, ChannelMetrics, Window};
use trackride::sim::{self, ChannelKind, Response, RunSettings, SolverReport};
use trackride::study::course::LoadedCourse;
use trackride::study::spectra::channel_spectra;
use trackride::transmissibility::{self, PeakRatio};
use trackride::{Model, Vehicle, units};

use super::{UsageError, VehicleJson, fnv1a_hex, pretty_json, print_json};
use crate::output::OutputDir;
use crate::simulation::{RunArgs, load_course, run_channels_with_progress};
use crate::table::{Align, Table};

#[derive(Args, Debug)]
pub struct SimulateArgs {
    #[command(flatten)]
    pub run: RunArgs,
    /// Output folder for channels.csv and summary.json.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Write into an existing folder that trackride did not create.
    #[arg(long)]
    pub force: bool,
    /// Print the summary as JSON instead of tables.
    #[arg(long)]
    pub json: bool,
    /// Also write coherence and H1 between two channels: IN,OUT (repeatable),
    /// e.g. --cross accel_hull_L1,accel_hull_cg.
    #[arg(long, value_name = "IN,OUT")]
    pub cross: Vec<String>,
    /// Record only these channels (comma-separated names, listed by
    /// `trackride channels`); default: every channel.
    #[arg(long, value_delimiter = ',', value_name = "NAME,...")]
    pub channels: Vec<String>,
}

/// Welch PSD and FFT amplitude spectrum of every acceleration and rate
/// channel over the window, as CSV, and each channel's dominant frequency.
pub struct SpectraFiles {
    pub psd_csv: Vec<u8>,
    pub spectrum_csv: Vec<u8>,
    pub dominant_hz: Vec<(String, f64)>,
    pub resolution_hz: f64,
    pub segment_len: usize,
}

/// Compute [`SpectraFiles`] for a response
/// ([`trackride::study::spectra::channel_spectra`]), written in each
/// channel's display unit (an angular rate's amplitude times the display
/// scale `s`, its PSD times `s²`).
pub fn spectra(r: &Response, window: Window) -> Result<SpectraFiles> {
    let chans = channel_spectra(r, window)?;
    let mut psd_csv = b"frequency [Hz]".to_vec();
    let mut spectrum_csv = b"frequency [Hz]".to_vec();
    for c in &chans {
        let unit = c.kind.display_unit();
        psd_csv.extend_from_slice(format!(",{} [({unit})^2/Hz]", c.name).as_bytes());
        spectrum_csv.extend_from_slice(format!(",{} [{unit}]", c.name).as_bytes());
    }
    let scale: Vec<f64> = chans.iter().map(|c| c.kind.display_scale()).collect();
    psd_csv.push(b'\n');
    spectrum_csv.push(b'\n');
    let mut buf = ryu::Buffer::new();
    if let Some(p0) = chans.first().map(|c| &c.psd) {
        for k in 0..p0.freq_hz.len() {
            psd_csv.extend_from_slice(buf.format(p0.freq_hz[k]).as_bytes());
            for (p, s) in chans.iter().map(|c| &c.psd).zip(&scale) {
                psd_csv.push(b',');
                psd_csv.extend_from_slice(buf.format(p.density[k] * (s * s)).as_bytes());
            }
            psd_csv.push(b'\n');
        }
    }
    if let Some(a0) = chans.first().map(|c| &c.amplitude) {
        for k in 0..a0.freq_hz.len() {
            spectrum_csv.extend_from_slice(buf.format(a0.freq_hz[k]).as_bytes());
            for (a, s) in chans.iter().map(|c| &c.amplitude).zip(&scale) {
                spectrum_csv.push(b',');
                spectrum_csv.extend_from_slice(buf.format(a.amplitude[k] * s).as_bytes());
            }
            spectrum_csv.push(b'\n');
        }
    }
    let (resolution_hz, segment_len) = chans
        .first()
        .map_or((0.0, 0), |c| (c.psd.resolution_hz, c.psd.segment_len));
    let dominant_hz = chans
        .iter()
        .map(|c| (c.name.clone(), c.dominant_hz))
        .collect();
    Ok(SpectraFiles {
        psd_csv,
        spectrum_csv,
        dominant_hz,
        resolution_hz,
        segment_len,
    })
}

/// The two channel names of a `--cross IN,OUT`, checked against the
/// vehicle's channels and the recorded selection.
fn cross_pair(
    spec: &str,
    known: &[(String, String, ChannelKind)],
    selected: Option<&[&str]>,
) -> Result<(String, String), UsageError> {
    let Some((a, b)) = spec.split_once(',') else {
        return Err(UsageError(format!(
            "--cross {spec}: expected IN,OUT (two channel names separated by a comma)"
        )));
    };
    for n in [a.trim(), b.trim()] {
        if !known.iter().any(|c| c.0 == n) {
            return Err(UsageError(format!(
                "--cross {spec}: no channel `{n}` (`trackride channels` lists the {} channels of this vehicle)",
                known.len()
            )));
        }
        if let Some(sel) = selected
            && !sel.contains(&n)
        {
            return Err(UsageError(format!(
                "--cross {spec}: channel `{n}` exists but is not recorded: add it to --channels"
            )));
        }
    }
    Ok((a.trim().to_string(), b.trim().to_string()))
}

/// Coherence and H1 between two recorded channels over the window, as CSV,
/// of the signals as written (each in its display unit, so |H1| is in
/// `out unit / in unit` of channels.csv).
fn cross_csv(r: &Response, window: Window, a: &str, b: &str) -> Result<(String, Vec<u8>)> {
    let get = |n: &str| {
        r.channel(n)
            .ok_or_else(|| anyhow::anyhow!("channel `{n}` was not recorded"))
    };
    let (x, y) = (get(a)?, get(b)?);
    let (i0, i1) = window.indices(&r.time_s);
    // The two signals as channels.csv writes them (angular rates in deg/s).
    let shown = |c: &trackride::sim::Channel| -> Vec<f64> {
        c.data[i0..i1]
            .iter()
            .map(|&v| c.kind.to_display(v))
            .collect()
    };
    let (xs, ys) = (shown(x), shown(y));
    // H1 = S_xy / S_xx and the coherence are 0/0 for an input that does
    // not move over the window.
    let (lo, hi) = xs
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &v| {
            (l.min(v), h.max(v))
        });
    if hi <= lo {
        usage_bail!(
            "--cross {a},{b}: `{a}` is constant over the metrics window, so coherence and H1 are undefined; choose an input channel that moves"
        );
    }
    let fs = 1.0 / (r.time_s[1] - r.time_s[0]);
    let cs = dsp::cross_spectra(&xs, &ys, fs, &dsp::WelchConfig::default())?;
    let coh = cs.coherence();
    let h = cs.h1();
    let mut out = format!(
        "frequency [Hz],coherence [-],H1 magnitude [{}/{}],H1 phase [deg]\n",
        y.kind.display_unit(),
        x.kind.display_unit()
    )
    .into_bytes();
    for k in 0..cs.freq_hz.len() {
        out.extend_from_slice(
            format!(
                "{},{},{},{}\n",
                cs.freq_hz[k],
                coh[k],
                h[k].norm(),
                h[k].arg().to_degrees()
            )
            .as_bytes(),
        );
    }
    Ok((format!("cross_{}_{}.csv", x.name, y.name), out))
}

pub fn run(
    vehicle: &Vehicle,
    vehicle_text: &str,
    vehicle_label: &str,
    args: &SimulateArgs,
) -> Result<()> {
    let loaded = load_course(&args.run.course)?;
    let model = Model::from_vehicle(vehicle);
    let settings = args.run.checked_settings(&model)?;
    // Every option is checked before the folder is made or the run starts.
    let selected: Vec<&str> = args.channels.iter().map(|c| c.trim()).collect();
    let select = (!selected.is_empty()).then_some(selected.as_slice());
    let known = sim::available_channels(vehicle);
    check_channel_names(select, &known)?;
    let cross: Vec<(String, String)> = args
        .cross
        .iter()
        .map(|spec| cross_pair(spec, &known, select))
        .collect::<Result<_, _>>()?;
    let recorded: Vec<&(String, String, ChannelKind)> = known
        .iter()
        .filter(|c| select.is_none_or(|sel| sel.contains(&c.0.as_str())))
        .collect();
    let spectra_channels = recorded
        .iter()
        .filter(|c| matches!(c.2, ChannelKind::Acceleration | ChannelKind::AngularRate))
        .count();
    args.run
        .check_memory(recorded.len(), spectra_channels, true)?;
    let mut out = OutputDir::prepare(&args.out, args.force)?;
    let mut response =
        run_channels_with_progress(vehicle, &model, &loaded.course, &settings, select)?;
    let window = Window::default_for(&response);
    response.warnings.extend(window.short_warning());
    // Everything is computed before anything is written: a run refused
    // here leaves no file (and the folder it made is removed).
    let too_short = |e: anyhow::Error| -> anyhow::Error {
        UsageError(format!(
            "--duration {} at --speed-kmh {}: the metrics window {:.3}–{:.3} s is too short to evaluate ({e:#}); run longer",
            args.run.duration, args.run.speed_kmh, window.start_s, window.end_s
        ))
        .into()
    };
    let m = metrics::channel_metrics(&response, window).map_err(|e| too_short(e.into()))?;
    // Shown and written in the display units (angular rates in deg/s).
    let m: Vec<ChannelMetrics> = m.iter().map(ChannelMetrics::displayed).collect();
    let sp = spectra(&response, window).map_err(too_short)?;
    let mut cross_out = Vec::new();
    for (a, b) in &cross {
        cross_out.push(cross_csv(&response, window, a, b)?);
    }
    out.write("channels.csv", &channels_csv(&response))?;
    out.write_all(&[
        ("psd.csv", sp.psd_csv.as_slice()),
        ("spectrum.csv", sp.spectrum_csv.as_slice()),
    ])?;
    let mut cross_files = Vec::new();
    for (name, bytes) in &cross_out {
        out.write(name, bytes)?;
        cross_files.push(name.clone());
    }
    let ratios = peak_ratios(&response, window);
    let summary = SummaryJson::new(SummaryInput {
        vehicle,
        vehicle_text,
        vehicle_label,
        course: &loaded,
        settings: &settings,
        response: &response,
        window,
        metrics: &m,
        spectra: &sp,
        cross_files: &cross_files,
        ratios: &ratios,
    })?;
    out.write("summary.json", pretty_json(&summary)?.as_bytes())?;
    for k in out.finish()? {
        eprintln!("warning: {k}");
    }
    if args.json {
        return print_json(&summary);
    }
    print_summary(vehicle, &loaded, &settings, &response, window, &m);
    print_spectra_and_ratios(&sp, &ratios);
    let extra: String = cross_files.iter().map(|f| format!(", {f}")).collect();
    outln!(
        "\nwrote channels.csv, summary.json, psd.csv, spectrum.csv{extra} in {}",
        out.path().display()
    );
    Ok(())
}

/// Refuse a `--channels` name the vehicle has no channel of.
fn check_channel_names(
    select: Option<&[&str]>,
    known: &[(String, String, ChannelKind)],
) -> Result<()> {
    if let Some(bad) = select
        .unwrap_or_default()
        .iter()
        .find(|n| !known.iter().any(|c| c.0 == **n))
    {
        usage_bail!(
            "--channels: no channel `{bad}` (`trackride channels` lists the {} channels of this vehicle)",
            known.len()
        );
    }
    Ok(())
}

/// One of the paper's peak-to-peak transmissibilities: label, output and
/// input channel, and the ratio.
type Ratio = (&'static str, &'static str, &'static str, PeakRatio);

/// The paper's peak-to-peak ratios (Tables 11 and 12) over `window`; none
/// when the input is still (a run that ends on the run-in) or not recorded.
fn peak_ratios(response: &Response, window: Window) -> Vec<Ratio> {
    let (i0, i1) = window.indices(&response.time_s);
    let mut ratios = Vec::new();
    for (label, output, input) in [
        (
            "wheel station 1 → hull CG (paper Table 11)",
            "accel_hull_cg",
            "accel_hull_L1",
        ),
        (
            "hull CG → driver seat (paper Table 12)",
            "accel_seat",
            "accel_hull_cg",
        ),
    ] {
        if let Ok(pr) = transmissibility::peak_to_peak_ratio(response, output, input, i0, i1) {
            ratios.push((label, output, input, pr));
        }
    }
    ratios
}

/// The dominant PSD frequencies and the peak-to-peak ratios, as text.
fn print_spectra_and_ratios(sp: &SpectraFiles, ratios: &[Ratio]) {
    let dominant: Vec<String> = [
        ("hull CG", "accel_hull_cg"),
        ("seat", "accel_seat"),
        ("hull at L1", "accel_hull_L1"),
    ]
    .iter()
    .filter_map(|(label, n)| {
        sp.dominant_hz
            .iter()
            .find(|(c, _)| c == n)
            .map(|(_, f)| format!("{label} {f:.3} Hz"))
    })
    .collect();
    if !dominant.is_empty() {
        outln!(
            "dominant PSD frequency: {} (resolution {:.3} Hz)",
            dominant.join(", "),
            sp.resolution_hz
        );
    }
    if !ratios.is_empty() {
        outln!("\npeak-to-peak transmissibility (the paper's definition):");
    }
    for (label, o, i, pr) in ratios {
        outln!(
            "  {label}: {o} / {i} = {:.3} / {:.3} = {:.3}",
            pr.output_pp,
            pr.input_pp,
            pr.ratio
        );
    }
}

/// `trackride channels`: every channel a run of `vehicle` records, in
/// output order, with its unit and description.
pub fn list_channels(vehicle: &Vehicle, json: bool) -> Result<()> {
    let list = sim::available_channels(vehicle);
    if json {
        let channels: Vec<ChannelJson<'_>> = list
            .iter()
            .map(|(name, description, kind)| ChannelJson {
                name,
                unit: kind.display_unit(),
                description,
            })
            .collect();
        return print_json(&channels);
    }
    let mut t = Table::new(
        &["channel", "unit", "description"],
        &[Align::Left, Align::Left, Align::Left],
    );
    for (n, d, k) in &list {
        t.row(vec![n.clone(), k.display_unit().to_string(), d.clone()]);
    }
    outln!("{} channels of {}:\n", list.len(), vehicle.name);
    out!("{}", t.render());
    Ok(())
}

/// `time [s],name [unit],…` then one row per sample (shortest round-trip
/// floats), each channel in its display unit (angular rates in deg/s).
pub fn channels_csv(r: &Response) -> Vec<u8> {
    let mut out = Vec::with_capacity(r.time_s.len() * (r.channels.len() + 1) * 12);
    out.extend_from_slice(b"time [s]");
    for c in &r.channels {
        out.extend_from_slice(format!(",{} [{}]", c.name, c.kind.display_unit()).as_bytes());
    }
    out.push(b'\n');
    let mut buf = ryu::Buffer::new();
    for (k, t) in r.time_s.iter().enumerate() {
        out.extend_from_slice(buf.format(*t).as_bytes());
        for c in &r.channels {
            out.push(b',');
            let v = c.kind.to_display(c.data[k]);
            if v == 0.0 {
                out.push(b'0');
            } else {
                out.extend_from_slice(buf.format(v).as_bytes());
            }
        }
        out.push(b'\n');
    }
    out
}

/// `trackride simulate`'s summary.json, also its `--json` (keys print in
/// alphabetical order, see [`print_json`]).
#[derive(Serialize)]
struct SummaryJson<'a> {
    tool: String,
    vehicle: VehicleJson<'a>,
    course: CourseJson<'a>,
    settings: SettingsJson,
    solver: SolverJson,
    linear_damping: &'static str,
    course_entry_time_s: f64,
    course_exit_time_s: f64,
    /// The metrics window.
    window: Window,
    warnings: &'a [String],
    channels: Vec<ChannelJson<'a>>,
    metrics: Vec<MetricsJson<'a>>,
    spectra: SpectraJson<'a>,
    transmissibility: Vec<RatioJson>,
}

/// The course file.
#[derive(Serialize)]
struct CourseJson<'a> {
    name: &'a str,
    kind: &'static str,
    file: &'a str,
    fnv1a64: String,
    length_m: f64,
    run_in_m: f64,
    envelope_length_m: Option<f64>,
}

/// The run's settings.
#[derive(Serialize)]
struct SettingsJson {
    speed_kmh: f64,
    speed_mps: f64,
    duration_s: f64,
    dt_s: f64,
    samples: usize,
}

/// The solver and what it did.
#[derive(Serialize)]
#[serde(tag = "name", rename_all = "snake_case")]
enum SolverJson {
    Linear {
        method: &'static str,
        dt_s: f64,
    },
    Nonlinear {
        method: &'static str,
        asymmetric_damping: bool,
        lift_off: bool,
        bump_stops: bool,
        rtol: f64,
        atol: f64,
        h_max_s: f64,
        accepted_steps: usize,
        rejected_steps: usize,
        switch_events: usize,
        rhs_evaluations: usize,
        h_min_s: f64,
        h_max_used_s: f64,
    },
}

impl SolverJson {
    fn of(s: &SolverReport) -> Self {
        match s {
            SolverReport::Linear { dt_s } => SolverJson::Linear {
                method: "exact discretisation, first-order hold on the road input",
                dt_s: *dt_s,
            },
            SolverReport::Nonlinear {
                options,
                tolerances,
                stats,
            } => SolverJson::Nonlinear {
                method: "Dormand-Prince 5(4), adaptive, dense output, force-law switch location",
                asymmetric_damping: options.asymmetric_damping,
                lift_off: options.lift_off,
                bump_stops: options.bump_stops,
                rtol: tolerances.rtol,
                atol: tolerances.atol,
                h_max_s: tolerances.h_max_s,
                accepted_steps: stats.accepted,
                rejected_steps: stats.rejected,
                switch_events: stats.events,
                rhs_evaluations: stats.rhs_evals,
                h_min_s: stats.h_min_s,
                h_max_used_s: stats.h_max_s,
            },
        }
    }
}

/// A recorded channel (also `trackride channels --json`).
#[derive(Serialize)]
struct ChannelJson<'a> {
    name: &'a str,
    /// Display unit (an angular rate in deg/s), as in channels.csv.
    unit: &'static str,
    description: &'a str,
}

/// One channel's metrics over the window (as given: the caller passes
/// [`ChannelMetrics::displayed`]).
#[derive(Serialize)]
struct MetricsJson<'a> {
    name: &'a str,
    unit: &'static str,
    peak_to_peak: f64,
    rms: f64,
    max_abs: f64,
    crest_factor: Option<f64>,
    mean: f64,
    min: f64,
    max: f64,
    peak_to_peak_g: Option<f64>,
    rms_g: Option<f64>,
}

impl<'a> MetricsJson<'a> {
    fn of(m: &'a ChannelMetrics) -> Self {
        Self {
            name: &m.name,
            unit: m.unit,
            peak_to_peak: m.stats.peak_to_peak,
            rms: m.stats.rms,
            max_abs: m.stats.max_abs,
            crest_factor: m.stats.crest_factor,
            mean: m.stats.mean,
            min: m.stats.min,
            max: m.stats.max,
            peak_to_peak_g: m.peak_to_peak_g(),
            rms_g: m.rms_g(),
        }
    }
}

/// The spectra files and each channel's dominant frequency.
#[derive(Serialize)]
struct SpectraJson<'a> {
    psd_file: &'static str,
    spectrum_file: &'static str,
    method: &'static str,
    segment_len: usize,
    resolution_hz: f64,
    dominant_frequency_hz: Vec<DominantJson<'a>>,
    /// The `--cross` files.
    cross_files: &'a [String],
}

/// A channel's dominant PSD frequency.
#[derive(Serialize)]
struct DominantJson<'a> {
    name: &'a str,
    frequency_hz: f64,
}

/// One of the paper's peak-to-peak ratios.
#[derive(Serialize)]
struct RatioJson {
    label: &'static str,
    output: &'static str,
    input: &'static str,
    input_pp: f64,
    output_pp: f64,
    ratio: f64,
}

/// What a run's summary is made from.
struct SummaryInput<'a> {
    vehicle: &'a Vehicle,
    vehicle_text: &'a str,
    vehicle_label: &'a str,
    course: &'a LoadedCourse,
    settings: &'a RunSettings,
    response: &'a Response,
    window: Window,
    /// Metrics in the display units.
    metrics: &'a [ChannelMetrics],
    spectra: &'a SpectraFiles,
    cross_files: &'a [String],
    ratios: &'a [Ratio],
}

impl<'a> SummaryJson<'a> {
    /// The summary of a finished run.
    ///
    /// # Errors
    /// When the vehicle's warnings cannot be computed (a modal analysis fails).
    fn new(i: SummaryInput<'a>) -> Result<Self> {
        let (course, r, sp) = (i.course, i.response, i.spectra);
        Ok(Self {
            tool: format!("trackride {}", env!("CARGO_PKG_VERSION")),
            vehicle: VehicleJson::new(i.vehicle, i.vehicle_label, i.vehicle_text)?,
            course: CourseJson {
                name: &course.course.name,
                kind: course.course.kind.label(),
                file: &course.label,
                fnv1a64: fnv1a_hex(course.text.as_bytes()),
                length_m: course.course.length_m,
                run_in_m: course.course.run_in_m,
                envelope_length_m: course.course.envelope_length_m,
            },
            settings: SettingsJson {
                speed_kmh: units::mps_to_kmh(i.settings.speed_mps),
                speed_mps: i.settings.speed_mps,
                duration_s: i.settings.duration_s,
                dt_s: i.settings.dt_s,
                samples: r.time_s.len(),
            },
            solver: SolverJson::of(&r.solver),
            linear_damping: i.vehicle.linear_damping.as_str(),
            course_entry_time_s: r.course_entry_time_s,
            course_exit_time_s: r.course_exit_time_s,
            window: i.window,
            warnings: &r.warnings,
            channels: r
                .channels
                .iter()
                .map(|c| ChannelJson {
                    name: &c.name,
                    unit: c.kind.display_unit(),
                    description: &c.description,
                })
                .collect(),
            metrics: i.metrics.iter().map(MetricsJson::of).collect(),
            spectra: SpectraJson {
                psd_file: "psd.csv",
                spectrum_file: "spectrum.csv",
                method: "Welch, Hann window, 50 % overlap, linear detrend per segment, one-sided density",
                segment_len: sp.segment_len,
                resolution_hz: sp.resolution_hz,
                dominant_frequency_hz: sp
                    .dominant_hz
                    .iter()
                    .map(|(name, f)| DominantJson {
                        name,
                        frequency_hz: *f,
                    })
                    .collect(),
                cross_files: i.cross_files,
            },
            transmissibility: i
                .ratios
                .iter()
                .map(|&(label, output, input, pr)| RatioJson {
                    label,
                    output,
                    input,
                    input_pp: pr.input_pp,
                    output_pp: pr.output_pp,
                    ratio: pr.ratio,
                })
                .collect(),
        })
    }
}

fn print_summary(
    vehicle: &Vehicle,
    course: &LoadedCourse,
    settings: &RunSettings,
    r: &Response,
    window: Window,
    m: &[ChannelMetrics],
) {
    outln!(
        "{} over {} ({}) at {:.1} km/h for {} s, dt = {} s, {} solver",
        vehicle.name,
        course.course.name,
        course.course.kind.label(),
        units::mps_to_kmh(settings.speed_mps),
        settings.duration_s,
        settings.dt_s,
        r.solver.name()
    );
    if let SolverReport::Nonlinear {
        tolerances, stats, ..
    } = &r.solver
    {
        outln!(
            "  rtol {:e}, atol {:e}: {} steps accepted, {} rejected, {} switch events, {} RHS evaluations, h {:.2e}…{:.2e} s",
            tolerances.rtol,
            tolerances.atol,
            stats.accepted,
            stats.rejected,
            stats.events,
            stats.rhs_evals,
            stats.h_min_s,
            stats.h_max_s
        );
    }
    outln!(
        "metrics window {:.2}–{:.2} s (from the front wheel reaching the course)\n",
        window.start_s,
        window.end_s
    );
    let mut t = Table::new(
        &[
            "channel",
            "unit",
            "peak-to-peak",
            "RMS",
            "max |x|",
            "crest",
            "p-p g",
            "RMS g",
        ],
        &[
            Align::Left,
            Align::Left,
            Align::Right,
            Align::Right,
            Align::Right,
            Align::Right,
            Align::Right,
            Align::Right,
        ],
    );
    let show = |name: &str| {
        name == "accel_hull_cg"
            || name.starts_with("accel_hull_L")
            || name == "accel_seat"
            || name == "accel_wheel_L1"
            || name == "pitch_rate"
            || name == "roll_rate"
            || name == "hull_force_dyn"
            || name.starts_with("susp_force_L")
    };
    for c in m.iter().filter(|c| show(&c.name)) {
        let (pp, rms, mx) = if c.unit == "N" {
            (
                format!("{:.0}", c.stats.peak_to_peak),
                format!("{:.0}", c.stats.rms),
                format!("{:.0}", c.stats.max_abs),
            )
        } else {
            (
                format!("{:.3}", c.stats.peak_to_peak),
                format!("{:.3}", c.stats.rms),
                format!("{:.3}", c.stats.max_abs),
            )
        };
        t.row(vec![
            c.name.clone(),
            c.unit.to_string(),
            pp,
            rms,
            mx,
            c.stats
                .crest_factor
                .map_or("—".into(), |v| format!("{v:.2}")),
            c.peak_to_peak_g()
                .map_or(String::new(), |v| format!("{v:.3}")),
            c.rms_g().map_or(String::new(), |v| format!("{v:.3}")),
        ]);
    }
    out!("{}", t.render());
    outln!(
        "({} channels in channels.csv; all metrics in summary.json)",
        r.channels.len()
    );
    for w in &r.warnings {
        outln!("warning: {w}");
    }
}
