//! `trackride simulate`: one run over a course; channels.csv (or
//! channels.parquet), the spectra and summary.json, streamed as the run goes
//! ([`stream`]) so memory does not grow with the run's length.

mod stream;

use std::path::PathBuf;

use anyhow::Result;
use clap::Args;
use serde::Serialize;
use trackride::dsp;
use trackride::metrics::{ChannelMetrics, StreamingMetrics, Window, has_spectra};
use trackride::sim::{
    self, ChannelInfo, ChannelKind, Fanout, NonlinearMethod, RunReport, RunSettings, SimError,
    SolverReport,
};
use trackride::study::course::LoadedCourse;
use trackride::transmissibility::PeakRatio;
use trackride::{Model, Vehicle, units};

use super::{UsageError, VehicleJson, fnv1a_hex, pretty_json, print_json};
use crate::columnar::Format;
use crate::output::OutputDir;
use crate::simulation::{RunArgs, load_course, progress_bar};
use crate::table::{Align, Table};
use stream::{DataWriter, SpectraSummary, WindowSpill};

#[derive(Args, Debug)]
pub struct SimulateArgs {
    #[command(flatten)]
    pub run: RunArgs,
    /// Output folder for channels.csv, spectra and summary.json.
    #[arg(long, default_value = "trackride-simulation", value_name = "DIR")]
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
    /// Format of the channel and spectra files: csv (text) or parquet
    /// (columnar, float64, compressed; units and settings in its metadata).
    #[arg(long, value_enum, default_value_t = Format::Csv)]
    pub format: Format,
    // Time histories of the hull CG and seat accelerations (or of the
    // first four --channels), the metrics window marked.
    #[command(flatten)]
    pub plot: super::plot::PlotArg,
}

/// Welch PSD and FFT amplitude spectrum of every acceleration and rate
/// channel over the window, as CSV, and each channel's dominant frequency:
/// the in-memory reference of the streamed [`stream::write_spectra`].
#[cfg(test)]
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
#[cfg(test)]
pub fn spectra(r: &trackride::sim::Response, window: Window) -> Result<SpectraFiles> {
    let chans = trackride::study::spectra::channel_spectra(r, window)?;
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
/// of the signals as written (`xs`, `ys`: each in its display unit, so |H1|
/// is in `out unit / in unit` of channels.csv), sampled at `fs_hz`.
fn cross_csv(
    (a, xs, xk): (&str, &[f64], ChannelKind),
    (b, ys, yk): (&str, &[f64], ChannelKind),
    fs_hz: f64,
) -> Result<(String, Vec<u8>)> {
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
    let cs = dsp::cross_spectra(xs, ys, fs_hz, &dsp::WelchConfig::default())?;
    let coh = cs.coherence();
    let h = cs.h1();
    let mut out = format!(
        "frequency [Hz],coherence [-],H1 magnitude [{}/{}],H1 phase [deg]\n",
        yk.display_unit(),
        xk.display_unit()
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
    Ok((format!("cross_{a}_{b}.csv"), out))
}

pub fn run(
    vehicle: &Vehicle,
    vehicle_text: &str,
    vehicle_label: &str,
    args: &SimulateArgs,
) -> Result<()> {
    let loaded = load_course(&args.run.road.course)?;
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
    let sim = sim::Simulator::new(vehicle, &model, settings.dt_s, settings.solver, select)?;
    let road = sim::RoadInput::new(vehicle, &loaded.course, settings.speed_mps);
    let plan = sim.plan(&road, settings.speed_mps, settings.duration_s)?;
    let channels = plan.channels.to_vec();
    let spilled = stream::spilled_channels(&channels, &cross);
    let window = Window::for_plan(&plan);
    let (i0, i1) = window.plan_indices(&plan);
    args.run
        .check_streamed_memory(if spilled.is_empty() { 0 } else { i1 - i0 })?;
    // A window too short for the metrics or the spectra is refused before
    // the run, as it would be after it.
    let too_short = |e: anyhow::Error| -> anyhow::Error {
        UsageError(format!(
            "--duration-s {} at --speed-kmh {}: the metrics window {:.3}–{:.3} s is too short to evaluate ({e:#}); run longer",
            args.run.road.duration, args.run.road.speed_kmh, window.start_s, window.end_s
        ))
        .into()
    };
    let n_window = i1 - i0;
    if n_window < 2 {
        return Err(too_short(
            dsp::DspError::TooShort {
                needed: 2,
                got: n_window,
            }
            .into(),
        ));
    }
    if channels.iter().any(|c| has_spectra(c.kind)) {
        dsp::WelchConfig::default()
            .segmentation(n_window)
            .map_err(|e| too_short(e.into()))?;
    }
    args.plot.check()?;
    let fs_hz = 1.0 / plan.dt_s;
    let settings_json = serde_json::to_string(&FileSettings::new(
        vehicle,
        &loaded,
        &settings,
        plan.n_samples,
    ))?;
    let mut out = OutputDir::prepare(&args.out, args.force)?;
    let data_name = format!("channels.{}", args.format.extension());
    let mut writer = DataWriter::new(
        out.stream(&data_name)?,
        args.format,
        &channels,
        &settings_json,
    )?;
    let mut metrics = StreamingMetrics::new(false);
    let mut spill = WindowSpill::new(out.scratch("window.samples")?, spilled.clone());
    let bar = progress_bar(&loaded.course.name);
    let mut progress = |f: f64| {
        if let Some(b) = &bar {
            b.set_position((f * 1000.0) as u64);
        }
    };
    let mut traces = super::plot::TraceSink::new(super::plot::simulate_channels(select), 1200);
    let mut sinks = Fanout(vec![&mut writer, &mut metrics, &mut spill]);
    if args.plot.plot.is_some() {
        sinks.0.push(&mut traces);
    }
    let result = sim.run_to(
        &road,
        settings.speed_mps,
        settings.duration_s,
        &mut sinks,
        &mut progress,
    );
    drop(sinks);
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    let mut report = match result {
        Ok(r) => r,
        Err(SimError::Stopped { .. }) => {
            return Err(writer
                .take_error()
                .or_else(|| spill.take_error())
                .unwrap_or_else(|| anyhow::anyhow!("the run was stopped by its output")));
        }
        Err(e) => return Err(e.into()),
    };
    report.warnings.extend(window.short_warning());
    let streamed = metrics.finish().map_err(|e| too_short(e.into()))?;
    let ratios = peak_ratios(&streamed.metrics);
    // Shown and written in the display units (angular rates in deg/s).
    let m: Vec<ChannelMetrics> = streamed
        .metrics
        .iter()
        .map(ChannelMetrics::displayed)
        .collect();
    let spilled_info: Vec<ChannelInfo> = spilled.iter().map(|&i| channels[i].clone()).collect();
    let mut window_samples = spill.finish()?;
    let (spectra_files, sp) = stream::write_spectra(
        &mut out,
        args.format,
        &mut window_samples,
        &spilled_info,
        fs_hz,
        &settings_json,
    )
    .map_err(|e| match e.downcast::<dsp::DspError>() {
        Ok(d) => too_short(d.into()),
        Err(e) => e,
    })?;
    let mut cross_out = Vec::new();
    for (a, b) in &cross {
        let (xs, xk) = stream::spilled_shown(&mut window_samples, &spilled_info, a)?;
        let (ys, yk) = stream::spilled_shown(&mut window_samples, &spilled_info, b)?;
        cross_out.push(cross_csv(
            (a, xs.as_slice(), xk),
            (b, ys.as_slice(), yk),
            fs_hz,
        )?);
    }
    drop(window_samples);
    // Everything is computed: the files go in place.
    out.commit(writer.finish()?)?;
    let ext = args.format.extension();
    out.commit(spectra_files.psd)?;
    out.commit(spectra_files.spectrum)?;
    let mut cross_files = Vec::new();
    for (name, bytes) in &cross_out {
        out.write(name, bytes)?;
        cross_files.push(name.clone());
    }
    let summary = SummaryJson::new(SummaryInput {
        vehicle,
        vehicle_text,
        vehicle_label,
        course: &loaded,
        settings: &settings,
        report: &report,
        channels: &channels,
        window,
        metrics: &m,
        spectra: &sp,
        format: args.format,
        cross_files: &cross_files,
        ratios: &ratios,
    })?;
    out.write("summary.json", pretty_json(&summary)?.as_bytes())?;
    for k in out.finish()? {
        eprintln!("warning: {k}");
    }
    let plotted = if args.plot.plot.is_some() {
        let svg = super::plot::simulate_svg(
            &format!(
                "{} over {} at {} km/h ({} solver)",
                vehicle.name,
                loaded.course.name,
                args.run.road.speed_kmh,
                report.solver.name()
            ),
            &traces.finish(),
            (window.start_s, window.end_s),
        )?;
        args.plot.write(&svg)?
    } else {
        None
    };
    if args.json {
        return print_json(&summary);
    }
    print_summary(vehicle, &loaded, &settings, &report, &data_name, window, &m);
    print_spectra_and_ratios(&sp, &ratios);
    let extra: String = cross_files.iter().map(|f| format!(", {f}")).collect();
    outln!(
        "\nwrote {data_name}, summary.json, psd.{ext}, spectrum.{ext}{extra} in {}",
        out.path().display()
    );
    if let Some(p) = plotted {
        outln!("wrote {}", p.display());
    }
    Ok(())
}

/// The run's settings as a data file's metadata records them.
#[derive(Serialize)]
struct FileSettings<'a> {
    vehicle: &'a str,
    course: &'a str,
    speed_kmh: f64,
    speed_mps: f64,
    duration_s: f64,
    dt_s: f64,
    samples: usize,
    solver: &'static str,
}

impl<'a> FileSettings<'a> {
    fn new(
        vehicle: &'a Vehicle,
        course: &'a LoadedCourse,
        settings: &RunSettings,
        samples: usize,
    ) -> Self {
        Self {
            vehicle: &vehicle.name,
            course: &course.course.name,
            speed_kmh: units::mps_to_kmh(settings.speed_mps),
            speed_mps: settings.speed_mps,
            duration_s: settings.duration_s,
            dt_s: settings.dt_s,
            samples,
            solver: match settings.solver {
                sim::Solver::Linear => "linear",
                sim::Solver::Nonlinear { .. } => "nonlinear",
            },
        }
    }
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

/// The paper's peak-to-peak ratios (Tables 11 and 12) from the window's
/// metrics (SI); none when the input is still (a run that ends on the
/// run-in) or not recorded.
fn peak_ratios(m: &[ChannelMetrics]) -> Vec<Ratio> {
    let pp = |n: &str| m.iter().find(|c| c.name == n).map(|c| c.stats.peak_to_peak);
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
        if let (Some(po), Some(pi)) = (pp(output), pp(input))
            && pi != 0.0
        {
            let pr = PeakRatio {
                input_pp: pi,
                output_pp: po,
                ratio: po / pi,
            };
            ratios.push((label, output, input, pr));
        }
    }
    ratios
}

/// The dominant PSD frequencies and the peak-to-peak ratios, as text.
fn print_spectra_and_ratios(sp: &SpectraSummary, ratios: &[Ratio]) {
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

/// `first,name [unit],…` and a newline: a CSV header of named columns with
/// their units.
fn push_header<'n>(
    out: &mut Vec<u8>,
    first: &str,
    columns: impl Iterator<Item = (&'n str, &'n str)>,
) {
    out.extend_from_slice(first.as_bytes());
    for (name, unit) in columns {
        out.extend_from_slice(format!(",{name} [{unit}]").as_bytes());
    }
    out.push(b'\n');
}

/// A sample of channels.csv: `0` for zero, else the shortest round-trip
/// float.
fn push_csv_value(out: &mut Vec<u8>, buf: &mut ryu::Buffer, v: f64) {
    if v == 0.0 {
        out.push(b'0');
    } else {
        out.extend_from_slice(buf.format(v).as_bytes());
    }
}

/// `time [s],name [unit],…` then one row per sample (shortest round-trip
/// floats), each channel in its display unit (angular rates in deg/s): the
/// in-memory reference of the streamed [`stream::DataWriter`].
#[cfg(test)]
pub fn channels_csv(r: &trackride::sim::Response) -> Vec<u8> {
    let mut out = Vec::with_capacity(r.time_s.len() * (r.channels.len() + 1) * 12);
    push_header(
        &mut out,
        "time [s]",
        r.channels
            .iter()
            .map(|c| (c.name.as_str(), c.kind.display_unit())),
    );
    let mut buf = ryu::Buffer::new();
    for (k, t) in r.time_s.iter().enumerate() {
        out.extend_from_slice(buf.format(*t).as_bytes());
        for c in &r.channels {
            out.push(b',');
            push_csv_value(&mut out, &mut buf, c.kind.to_display(c.data[k]));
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
                method,
            } => SolverJson::Nonlinear {
                method: match method {
                    NonlinearMethod::Exact => {
                        "exact stepping of each linear regime, force-law switches located on the exact solution"
                    }
                    NonlinearMethod::Dopri5 => {
                        "Dormand-Prince 5(4), adaptive, dense output, force-law switch location"
                    }
                },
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
    psd_file: String,
    spectrum_file: String,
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
    report: &'a RunReport,
    channels: &'a [ChannelInfo],
    window: Window,
    /// Metrics in the display units.
    metrics: &'a [ChannelMetrics],
    spectra: &'a SpectraSummary,
    format: Format,
    cross_files: &'a [String],
    ratios: &'a [Ratio],
}

impl<'a> SummaryJson<'a> {
    /// The summary of a finished run.
    ///
    /// # Errors
    /// When the vehicle's warnings cannot be computed (a modal analysis fails).
    fn new(i: SummaryInput<'a>) -> Result<Self> {
        let (course, r, sp) = (i.course, i.report, i.spectra);
        let ext = i.format.extension();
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
                samples: r.samples,
            },
            solver: SolverJson::of(&r.solver),
            linear_damping: i.vehicle.linear_damping.as_str(),
            course_entry_time_s: r.course_entry_time_s,
            course_exit_time_s: r.course_exit_time_s,
            window: i.window,
            warnings: &r.warnings,
            channels: i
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
                psd_file: format!("psd.{ext}"),
                spectrum_file: format!("spectrum.{ext}"),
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
    r: &RunReport,
    data_file: &str,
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
        method: NonlinearMethod::Exact,
        stats,
        ..
    } = &r.solver
    {
        outln!(
            "  exact regime stepping: {} pieces, {} switch events, {} road kinks, {} series terms",
            stats.accepted,
            stats.events,
            stats.breaks,
            stats.rhs_evals
        );
    } else if let SolverReport::Nonlinear {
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
        "({} channels in {data_file}; all metrics in summary.json)",
        m.len()
    );
    for w in &r.warnings {
        outln!("warning: {w}");
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;
    use trackride::metrics;

    #[derive(Parser)]
    struct Cli {
        #[command(flatten)]
        args: SimulateArgs,
    }

    /// `trackride simulate ARGS` into a fresh folder; the folder.
    fn simulate(tag: &str, args: &[&str]) -> PathBuf {
        let dir = std::env::temp_dir().join(format!(
            "trackride-simulate-stream-{tag}-{}",
            std::process::id()
        ));
        let _ = std::fs::remove_dir_all(&dir);
        let mut argv = vec!["simulate", "--out", dir.to_str().unwrap()];
        argv.extend_from_slice(args);
        let cli = Cli::parse_from(argv);
        let v = Vehicle::bmp2();
        run(&v, "", "bmp2 (embedded)", &cli.args).unwrap();
        dir
    }

    /// The in-memory reference run of the same settings.
    fn reference(course: &str, duration: f64, select: Option<&[&str]>) -> sim::Response {
        let v = Vehicle::bmp2();
        let m = Model::from_vehicle(&v);
        let course = trackride::terrain::Course::builtin(course).unwrap();
        let s = sim::Simulator::new(&v, &m, 1e-3, sim::Solver::Linear, select).unwrap();
        let road = sim::RoadInput::new(&v, &course, 15.0 / 3.6);
        s.run(&road, 15.0 / 3.6, duration, &mut |_| {}).unwrap()
    }

    /// The streamed files are byte for byte the reference's, and the
    /// summary's metrics are the reference's metrics.
    #[test]
    fn streamed_files_equal_the_in_memory_reference() {
        let dir = simulate("csv", &["--duration-s", "60"]);
        let r = reference("sine-7m", 60.0, None);
        let window = Window::default_for(&r);
        let read = |n: &str| std::fs::read(dir.join(n)).unwrap();
        assert!(read("channels.csv") == channels_csv(&r), "channels.csv");
        let sp = spectra(&r, window).unwrap();
        assert!(read("psd.csv") == sp.psd_csv, "psd.csv");
        assert!(read("spectrum.csv") == sp.spectrum_csv, "spectrum.csv");
        let summary: serde_json::Value = serde_json::from_slice(&read("summary.json")).unwrap();
        let want = metrics::channel_metrics(&r, window).unwrap();
        let got = summary["metrics"].as_array().unwrap();
        assert_eq!(got.len(), want.len());
        for (g, w) in got.iter().zip(&want) {
            let w = w.displayed();
            assert_eq!(g["name"], w.name.as_str());
            // serde_json's reader (without its float_roundtrip feature) may
            // be one unit in the last place off the number written.
            let same = |key: &str, want: f64| {
                let got = g[key].as_f64().unwrap();
                assert!(
                    (got - want).abs() <= 2.0 * f64::EPSILON * want.abs(),
                    "{} {key}: {got} vs {want}",
                    w.name
                );
            };
            same("rms", w.stats.rms);
            same("max", w.stats.max);
            same("min", w.stats.min);
        }
        let dominant = summary["spectra"]["dominant_frequency_hz"]
            .as_array()
            .unwrap();
        assert_eq!(dominant.len(), sp.dominant_hz.len());
        assert_eq!(
            summary["spectra"]["segment_len"].as_u64().unwrap(),
            sp.segment_len as u64
        );
        assert_eq!(
            summary["spectra"]["resolution_hz"].as_f64().unwrap(),
            sp.resolution_hz
        );
        for (g, (name, f)) in dominant.iter().zip(&sp.dominant_hz) {
            assert_eq!(g["name"], name.as_str());
            assert_eq!(g["frequency_hz"].as_f64().unwrap(), *f);
        }
        // No scratch file is left, and only the outputs are recorded.
        let names: Vec<String> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        assert!(
            names.iter().all(|n| !n.contains("trackride-tmp")),
            "{names:?}"
        );
        let marker = std::fs::read_to_string(dir.join(crate::output::MARKER)).unwrap();
        assert!(!marker.contains("samples"), "{marker}");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// With a selection and a cross pair of a channel without spectra.
    #[test]
    fn streamed_selection_and_cross_equal_the_reference() {
        let dir = simulate(
            "cross",
            &[
                "--duration-s",
                "20",
                "--channels",
                "susp_defl_L1,pitch_rate,accel_seat",
                "--cross",
                "susp_defl_L1,pitch_rate",
            ],
        );
        let sel = ["susp_defl_L1", "pitch_rate", "accel_seat"];
        let r = reference("sine-7m", 20.0, Some(&sel));
        let window = Window::default_for(&r);
        let read = |n: &str| std::fs::read(dir.join(n)).unwrap();
        assert!(read("channels.csv") == channels_csv(&r));
        let sp = spectra(&r, window).unwrap();
        assert!(read("psd.csv") == sp.psd_csv);
        assert!(read("spectrum.csv") == sp.spectrum_csv);
        // The cross spectra of the signals as channels.csv shows them.
        let (i0, i1) = window.indices(&r.time_s);
        let shown = |n: &str| -> (Vec<f64>, ChannelKind) {
            let c = r.channel(n).unwrap();
            (
                c.data[i0..i1]
                    .iter()
                    .map(|&v| c.kind.to_display(v))
                    .collect(),
                c.kind,
            )
        };
        let ((xs, xk), (ys, yk)) = (shown("susp_defl_L1"), shown("pitch_rate"));
        let (name, bytes) = cross_csv(
            ("susp_defl_L1", xs.as_slice(), xk),
            ("pitch_rate", ys.as_slice(), yk),
            1.0 / (r.time_s[1] - r.time_s[0]),
        )
        .unwrap();
        assert!(read(&name) == bytes, "{name}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
