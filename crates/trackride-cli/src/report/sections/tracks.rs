//! Sections 5 and 6: one track — the course, the runs, Tables 7–10 in the
//! paper's layout beside trackride's linear and nonlinear results, time
//! histories, PSDs and the hull rates.

use anyhow::Result;
use trackride::dsp::{self, WelchConfig};
use trackride::paper::{self, Rotation};
use trackride::sim::{ChannelKind, SolverReport};
use trackride::terrain::CourseKind;
use trackride::units::STANDARD_GRAVITY_M_PER_S2;

use super::title;
use crate::render::Source;
use crate::render::grouped;
use crate::render::plots::{
    BarChart, BarGroup, HLine, Scale, Series, VLine, XyPlot, decimate_minmax, decimate_shown,
    palette, psd_band,
};
use crate::report::html::{Cell, Figure, Page, Table};
use trackride::study::{
    self, ExcitationBasis, Run, RunKind, Study, TrackKey, TrackStudy, location_channel,
};

/// Points kept per time-history curve (twice the buckets).
const BUCKETS: usize = 1400;
/// Length of the steady-state close-up beside each time history, s.
const STEADY_S: f64 = 5.0;

/// The four locations of the plots: hull at station 1, station 2, hull CG, seat.
pub fn plot_locations(s: &Study) -> Vec<(String, String)> {
    let v = s.vehicle;
    let mut out = Vec::new();
    for k in 1..=2 {
        if let Some(c) = study::station_channel(v, k) {
            let st = c.trim_start_matches("accel_hull_").to_string();
            out.push((c, format!("hull at station {k} ({st})")));
        }
    }
    out.push(("accel_hull_cg".into(), "hull CG".into()));
    out.push(("accel_seat".into(), "driver seat".into()));
    out
}

/// How an excitation frequency was found, in words.
pub fn excitation_basis(b: &ExcitationBasis) -> String {
    match b {
        ExcitationBasis::Sine {
            speed_mps,
            wavelength_m,
        } => format!("v/λ = {speed_mps:.3} m/s / {wavelength_m} m"),
        ExcitationBasis::Bumps {
            mean_spacing_m,
            bumps,
        } => format!("v over the mean bump spacing {mean_spacing_m:.2} m ({bumps} bumps)"),
    }
}

fn section_id(key: TrackKey) -> &'static str {
    match key {
        TrackKey::Sine => "track-sine",
        TrackKey::Apg => "track-apg",
    }
}

pub fn write(page: &mut Page, s: &Study, t: &TrackStudy) -> Result<()> {
    let sid = section_id(t.key);
    let id = t.key.id();
    page.section(sid, title(sid));
    let c = &t.course;
    let lin = t.run(RunKind::Linear);
    let mut intro = format!(
        "Course {}: {}. Length {} m after a {} m flat run-in; {} km/h for {} s, so the vehicle covers {} m. ",
        c.name,
        c.description.as_deref().unwrap_or(c.kind.label()),
        grouped(c.length_m, 0),
        grouped(c.run_in_m, 0),
        grouped(s.speed_kmh, 1),
        study::DURATION_S,
        grouped(s.speed_mps * study::DURATION_S, 0),
    );
    if let Some(e) = &t.excitation {
        intro.push_str(&format!(
            "Excitation frequency {:.3} Hz ({}). ",
            e.frequency_hz,
            excitation_basis(&e.basis)
        ));
    }
    intro.push_str(&format!(
        "Metrics use the window {:.2}–{:.2} s (from the front wheel reaching the course, skipping the run-in). \
         The undelayed run is the diagnostic of section 9: the same linear model with every station on the road under the front wheel.",
        lin.window.start_s, lin.window.end_s
    ));
    page.p(&intro);
    super::warn_speed(page, s);
    if let CourseKind::RandomBumps(rb) = &c.kind {
        page.p(&format!(
            "The paper's APG geometry was lost with its figures, so this course is a stand-in: {} seeded bumps (seed {}) of {} m high, \
             {}–{} m long, {}–{} m apart, {:.0} % of them under one track only.",
            rb.count,
            rb.seed,
            rb.heights_m
                .iter()
                .map(|h| format!("{h}"))
                .collect::<Vec<_>>()
                .join(", "),
            rb.length_range_m[0],
            rb.length_range_m[1],
            rb.spacing_range_m[0],
            rb.spacing_range_m[1],
            100.0 * rb.single_side_probability
        ));
    }

    // Runs.
    let mut rt = Table::new(
        &format!("{id}_runs"),
        format!("Runs over {}", c.name),
        &[
            "run",
            "solver",
            "road input",
            "window start [s]",
            "window end [s]",
            "wall time [ms]",
            "solver statistics",
            "share of window with a wheel off the ground [%]",
            "warnings",
        ],
    );
    for r in &t.runs {
        let stats = match &r.response.solver {
            SolverReport::Linear { dt_s } => format!("exact FOH discretisation, dt = {dt_s} s"),
            SolverReport::Nonlinear {
                stats,
                method: trackride::sim::NonlinearMethod::Exact,
                ..
            } => format!(
                "exact regime stepping: {} pieces, {} switch events",
                stats.accepted, stats.events
            ),
            SolverReport::Nonlinear {
                stats, tolerances, ..
            } => format!(
                "Dormand–Prince 5(4), rtol {:e}, atol {:e}: {} steps accepted, {} rejected, {} switch events",
                tolerances.rtol, tolerances.atol, stats.accepted, stats.rejected, stats.events
            ),
        };
        rt.row(vec![
            Cell::text(Source::from(r.kind).label()),
            Cell::text(r.response.solver.name()),
            Cell::text(if Source::from(r.kind) == Source::Undelayed {
                "every station under the front wheel"
            } else {
                "each station with its wheelbase delay"
            }),
            Cell::Num(r.window.start_s, 2),
            Cell::Num(r.window.end_s, 2),
            Cell::Num(1e3 * r.elapsed_s, 0),
            Cell::text(stats),
            Cell::Num(100.0 * r.lift_off_share(), 1),
            Cell::text(r.response.warnings.join("; ")),
        ]);
    }
    rt.note("For the linear model a wheel counts as off the ground where its contact force would be negative (the linear model lets it pull).");
    page.table(rt);

    // Course profile.
    let (xs, left, right) = profile(c);
    let mut p = XyPlot::new(
        &format!("plot-{id}-profile"),
        &format!("Course profile: {}", c.name),
        "distance along the course [m]",
        "road height [mm]",
    );
    p.series.push(Series::new(
        "left track",
        palette::LEFT,
        decimate_minmax(&xs, &left, BUCKETS),
    ));
    p.series.push(
        Series::new(
            "right track",
            palette::RIGHT,
            decimate_minmax(&xs, &right, BUCKETS),
        )
        .dashed(),
    );
    p.size = (1270, 320);
    page.figures(
        vec![Figure {
            svg: p.render()?,
            caption: format!(
                "Road height under the left and right tracks (right dashed), from the start of the run-in to the end of the course{}.",
                if matches!(c.kind, CourseKind::Sine) { "; the tracks are in phase" } else { "" }
            ),
        }],
        1,
    );

    acceleration_tables(page, s, t)?;
    rate_table(page, s, t);
    time_plots(page, s, t)?;
    Ok(())
}

/// Course heights on both tracks, mm, every 5 cm from the start of the run-in.
fn profile(c: &trackride::terrain::Course) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let n = ((c.length_m + c.run_in_m) / 0.05).ceil() as usize + 1;
    let mut xs = Vec::with_capacity(n);
    let mut l = Vec::with_capacity(n);
    let mut r = Vec::with_capacity(n);
    for k in 0..n {
        let x = -c.run_in_m + 0.05 * k as f64;
        xs.push(x);
        l.push(1e3 * c.height(false, x));
        r.push(1e3 * c.height(true, x));
    }
    (xs, l, r)
}

fn acceleration_tables(page: &mut Page, s: &Study, t: &TrackStudy) -> Result<()> {
    let (num, rows) = t.key.acceleration_table();
    let id = t.key.id();
    page.subsection(
        &format!("{id}-accelerations"),
        &format!("Vertical accelerations: Table {num} layout"),
    );
    page.p(&format!(
        "The paper's Table {num} ({}) as printed, beside trackride. The paper labels its columns g; trackride's columns are in m/s² here and in g in the next table. \
         \"Wheel station k\" is the hull at the arm pivot of the k-th left station, where the paper's accelerometers sat.",
        t.key.paper_name()
    ));
    let channels: Vec<Option<String>> = rows
        .iter()
        .map(|r| location_channel(s.vehicle, r.location))
        .collect();
    let mut si = acceleration_table_si(t, num, rows, &channels);
    super::note_speed(&mut si, s);
    page.table(si);
    let mut g = acceleration_table_g(t, num, rows, &channels);
    super::note_speed(&mut g, s);
    page.table(g);
    page.figures(vec![acceleration_chart(t, num, rows, &channels)?], 1);
    Ok(())
}

/// Peak-to-peak (`rms = false`) or RMS of the channel of one table row in
/// `run`, m/s² (none when the vehicle has no such location).
fn row_value(run: &Run, channel: &Option<String>, rms: bool) -> Option<f64> {
    channel
        .as_deref()
        .and_then(|c| if rms { run.rms(c) } else { run.pp(c) })
}

/// The steady-state view of `run`: the last [`STEADY_S`] s of its metrics
/// window (the whole window when shorter), `(start, end)` in s.
fn steady_span_s(run: &Run) -> (f64, f64) {
    let end = run.window.end_s;
    ((end - STEADY_S).max(run.window.start_s), end)
}

/// The samples of `time` inside `[start, end]`.
fn span_indices(time: &[f64], (start, end): (f64, f64)) -> std::ops::Range<usize> {
    time.partition_point(|&x| x < start)..time.partition_point(|&x| x <= end)
}

/// Peak-to-peak of `channel` over [`steady_span_s`] of `run` (the steady
/// swing, without the course-entry transient), m/s² (none without such a
/// location).
fn steady_pp(run: &Run, channel: &Option<String>) -> Option<f64> {
    let c = run.response.channel(channel.as_deref()?)?;
    let part = c
        .data
        .get(span_indices(&run.response.time_s, steady_span_s(run)))?;
    dsp::stats(part).ok().map(|s| s.peak_to_peak)
}

/// Table 7/9 as printed beside trackride's three runs in m/s².
fn acceleration_table_si(
    t: &TrackStudy,
    num: u8,
    rows: &[paper::AccelerationRow],
    channels: &[Option<String>],
) -> Table {
    let id = t.key.id();
    let lin = t.run(RunKind::Linear);
    let nl = t.run(RunKind::Nonlinear);
    let und = t.run(RunKind::Undelayed);
    let src = [
        None,
        None,
        Some(Source::PaperExperimental),
        Some(Source::PaperExperimental),
        Some(Source::PaperSimulated),
        Some(Source::PaperSimulated),
        Some(Source::Linear),
        Some(Source::Linear),
        Some(Source::Linear),
        Some(Source::Nonlinear),
        Some(Source::Nonlinear),
        Some(Source::Undelayed),
        Some(Source::Undelayed),
    ];
    let steady = format!("linear p-p, last {STEADY_S} s [m/s²]");
    let mut tm = Table::new(
        &format!("table{num}_{id}_accelerations"),
        format!(
            "Table {num}: peak-to-peak and RMS vertical acceleration on the {}, paper as printed beside trackride in m/s²",
            t.key.paper_name()
        ),
        &[
            "location",
            "trackride channel",
            "paper exp. p-p (printed \"g\")",
            "paper exp. RMS (printed \"g\")",
            "paper sim. p-p (printed \"g\")",
            "paper sim. RMS (printed \"g\")",
            "linear p-p [m/s²]",
            "linear RMS [m/s²]",
            steady.as_str(),
            "nonlinear p-p [m/s²]",
            "nonlinear RMS [m/s²]",
            "undelayed p-p [m/s²]",
            "undelayed RMS [m/s²]",
        ],
    )
    .with_sources(&src);
    for (r, ch) in rows.iter().zip(channels) {
        let get = |run: &Run, rms: bool| row_value(run, ch, rms);
        tm.row(vec![
            Cell::text(r.label),
            ch.clone().map_or(Cell::Blank, Cell::text),
            Cell::Num(r.experimental_pp, 2),
            Cell::Num(r.experimental_rms, 2),
            Cell::Num(r.simulated_pp, 2),
            Cell::Num(r.simulated_rms, 2),
            Cell::opt(get(lin, false), 3),
            Cell::opt(get(lin, true), 3),
            Cell::opt(steady_pp(lin, ch), 3),
            Cell::opt(get(nl, false), 3),
            Cell::opt(get(nl, true), 3),
            Cell::opt(get(und, false), 3),
            Cell::opt(get(und, true), 3),
        ]);
    }
    if t.key == TrackKey::Apg {
        tm.note(
            "The paper prints \"wheel station 3\" twice in Table 9; the fourth row is station 4.",
        );
    }
    tm.note(format!(
        "Paper values are the published numbers. trackride's peak-to-peak and RMS are over the metrics window {:.2}–{:.2} s of the 60 s runs: \
         from the front wheel reaching the course to the end, so the course-entry transient is inside it and can set a peak-to-peak \
         (the time histories below show it beside the steady swing of the last {STEADY_S} s). \
         The column \"linear p-p, last {STEADY_S} s\" is the peak-to-peak of that steady swing alone, {:.2}–{:.2} s.",
        lin.window.start_s,
        lin.window.end_s,
        steady_span_s(lin).0,
        steady_span_s(lin).1
    ));
    tm
}

/// Table 7/9 in g, and which reading of the paper's unit trackride matches.
fn acceleration_table_g(
    t: &TrackStudy,
    num: u8,
    rows: &[paper::AccelerationRow],
    channels: &[Option<String>],
) -> Table {
    let id = t.key.id();
    let lin = t.run(RunKind::Linear);
    let nl = t.run(RunKind::Nonlinear);
    let mut tg = Table::new(
        &format!("table{num}_{id}_accelerations_g"),
        format!(
            "Table {num} in g: trackride converted with g = {STANDARD_GRAVITY_M_PER_S2} m/s², and which reading of the paper's unit it matches"
        ),
        &[
            "location",
            "paper exp. p-p (printed \"g\")",
            "paper sim. p-p (printed \"g\")",
            "linear p-p [g]",
            "linear RMS [g]",
            "nonlinear p-p [g]",
            "nonlinear RMS [g]",
            "linear ÷ paper sim., paper read as m/s²",
            "linear ÷ paper sim., paper read as g",
        ],
    )
    .with_sources(&[
        None,
        Some(Source::PaperExperimental),
        Some(Source::PaperSimulated),
        Some(Source::Linear),
        Some(Source::Linear),
        Some(Source::Nonlinear),
        Some(Source::Nonlinear),
        None,
        None,
    ]);
    let g = STANDARD_GRAVITY_M_PER_S2;
    for (r, ch) in rows.iter().zip(channels) {
        let get = |run: &Run, rms: bool| row_value(run, ch, rms);
        let lin_pp = get(lin, false);
        tg.row(vec![
            Cell::text(r.label),
            Cell::Num(r.experimental_pp, 2),
            Cell::Num(r.simulated_pp, 2),
            Cell::opt(lin_pp.map(|x| x / g), 3),
            Cell::opt(get(lin, true).map(|x| x / g), 4),
            Cell::opt(get(nl, false).map(|x| x / g), 3),
            Cell::opt(get(nl, true).map(|x| x / g), 4),
            Cell::opt(lin_pp.map(|x| x / r.simulated_pp), 2),
            Cell::opt(lin_pp.map(|x| x / (r.simulated_pp * g)), 3),
        ]);
    }
    tg
}

/// Table 7/9's peak-to-peak values as bars: paper (as printed) and trackride.
fn acceleration_chart(
    t: &TrackStudy,
    num: u8,
    rows: &[paper::AccelerationRow],
    channels: &[Option<String>],
) -> Result<Figure> {
    let id = t.key.id();
    let lin = t.run(RunKind::Linear);
    let nl = t.run(RunKind::Nonlinear);
    let mut cats = Vec::new();
    let mut bars: [Vec<Option<f64>>; 4] = Default::default();
    for (r, ch) in rows.iter().zip(channels) {
        cats.push(match r.location {
            paper::Location::WheelStation(k) => format!("WS{k}"),
            paper::Location::DriverSeat => "seat".into(),
            paper::Location::HullCg => "CG".into(),
        });
        bars[0].push(Some(r.experimental_pp));
        bars[1].push(Some(r.simulated_pp));
        bars[2].push(row_value(lin, ch, false));
        bars[3].push(row_value(nl, ch, false));
    }
    let [e, sm, l, n] = bars;
    let chart = BarChart {
        id: format!("plot-{id}-table{num}"),
        title: format!(
            "Peak-to-peak vertical acceleration, {} (Table {num})",
            t.key.paper_name()
        ),
        y_label: "peak-to-peak [m/s²; paper as printed]".into(),
        x_label: "location (WS k: hull at wheel station k)".into(),
        categories: cats,
        groups: vec![
            BarGroup::of(Source::PaperExperimental, e),
            BarGroup::of(Source::PaperSimulated, sm),
            BarGroup::of(Source::Linear, l),
            BarGroup::of(Source::Nonlinear, n),
        ],
        size: (1270, 400),
    };
    Ok(Figure {
        svg: chart.render()?,
        caption: format!(
            "Table {num} as bars: the paper's numbers read as m/s² (their labels say g) beside trackride's in m/s²."
        ),
    })
}

fn rate_table(page: &mut Page, s: &Study, t: &TrackStudy) {
    let (num, rows) = t.key.rate_table();
    let id = t.key.id();
    let lin = t.run(RunKind::Linear);
    let nl = t.run(RunKind::Nonlinear);
    let und = t.run(RunKind::Undelayed);
    page.subsection(
        &format!("{id}-rates"),
        &format!("Hull roll and pitch rates: Table {num} layout"),
    );
    let mut tr = Table::new(
        &format!("table{num}_{id}_rates"),
        format!(
            "Table {num}: peak-to-peak and RMS hull roll and pitch rates on the {}, deg/s",
            t.key.paper_name()
        ),
        &[
            "motion",
            "paper exp. p-p [deg/s]",
            "paper exp. RMS [deg/s]",
            "paper sim. p-p [deg/s]",
            "paper sim. RMS [deg/s]",
            "linear p-p [deg/s]",
            "linear RMS [deg/s]",
            "nonlinear p-p [deg/s]",
            "nonlinear RMS [deg/s]",
            "undelayed p-p [deg/s]",
            "undelayed RMS [deg/s]",
        ],
    )
    .with_sources(&[
        None,
        Some(Source::PaperExperimental),
        Some(Source::PaperExperimental),
        Some(Source::PaperSimulated),
        Some(Source::PaperSimulated),
        Some(Source::Linear),
        Some(Source::Linear),
        Some(Source::Nonlinear),
        Some(Source::Nonlinear),
        Some(Source::Undelayed),
        Some(Source::Undelayed),
    ]);
    // The runs' rates (rad/s) shown in deg/s, the paper's unit as printed.
    let shown = |x: Option<f64>| x.map(|x| ChannelKind::AngularRate.to_display(x));
    for r in rows {
        let (label, ch) = match r.rotation {
            Rotation::Roll => ("hull CG / rolling", "roll_rate"),
            Rotation::Pitch => ("hull CG / pitching", "pitch_rate"),
        };
        tr.row(vec![
            Cell::text(label),
            Cell::Num(r.experimental_pp_deg_s, 2),
            Cell::Num(r.experimental_rms_deg_s, 2),
            Cell::Num(r.simulated_pp_deg_s, 2),
            Cell::Num(r.simulated_rms_deg_s, 2),
            Cell::opt(shown(lin.pp(ch)), 3),
            Cell::opt(shown(lin.rms(ch)), 3),
            Cell::opt(shown(nl.pp(ch)), 3),
            Cell::opt(shown(nl.rms(ch)), 3),
            Cell::opt(shown(und.pp(ch)), 3),
            Cell::opt(shown(und.rms(ch)), 3),
        ]);
    }
    super::note_speed(&mut tr, s);
    page.table(tr);
}

fn time_plots(page: &mut Page, s: &Study, t: &TrackStudy) -> Result<()> {
    let id = t.key.id();
    page.subsection(
        &format!("{id}-histories"),
        &format!("Time histories and spectra, {}", t.key.paper_name()),
    );
    page.p(&format!(
        "Vertical acceleration at the hull over station 1 and station 2, at the hull CG and at the driver seat: on the left the whole run \
         (each curve keeps the minimum and maximum of every 20 ms, so no peak is lost), on the right the last {STEADY_S} s of the metrics window, \
         where the steady shape and the phase between the linear and the nonlinear run can be seen; then the Welch PSD over the metrics window \
         (Hann, 50 % overlap, linear detrend)."
    ));
    let locs = plot_locations(s);
    let mut figs = Vec::new();
    for (ch, name) in &locs {
        figs.push(acceleration_history(t, ch, name)?);
        figs.push(steady_history(t, ch, name)?);
    }
    page.figures(figs, 2);
    let mut figs = Vec::new();
    for (ch, name) in &locs {
        figs.push(acceleration_psd(s, t, ch, name)?);
    }
    page.figures(figs, 2);
    let mut figs = Vec::new();
    for (ch, name, rot) in [
        ("pitch_rate", "pitch rate", Rotation::Pitch),
        ("roll_rate", "roll rate", Rotation::Roll),
    ] {
        figs.push(rate_history(t, ch, name, rot)?);
    }
    page.figures(figs, 2);
    Ok(())
}

/// Adds channel `ch` of the linear and the nonlinear run to `p`, the whole
/// run min/max-decimated, the linear one drawn thicker.
fn push_histories(p: &mut XyPlot, t: &TrackStudy, ch: &str) {
    for r in [t.run(RunKind::Linear), t.run(RunKind::Nonlinear)] {
        if let Some(c) = r.response.channel(ch) {
            p.series.push(
                Series::of(
                    Source::from(r.kind),
                    decimate_shown(&r.response.time_s, &c.data, c.kind, BUCKETS),
                )
                .width(if Source::from(r.kind) == Source::Linear {
                    2
                } else {
                    1
                }),
            );
        }
    }
}

/// Acceleration time history at one plot location, linear and nonlinear.
fn acceleration_history(t: &TrackStudy, ch: &str, name: &str) -> Result<Figure> {
    let id = t.key.id();
    let mut p = XyPlot::new(
        &format!("plot-{id}-time-{ch}"),
        &format!("Acceleration, {name}"),
        "time [s]",
        "vertical acceleration [m/s²]",
    );
    push_histories(&mut p, t, ch);
    p.vlines.push(VLine {
        label: "front wheel reaches the course".into(),
        color: palette::GHOST,
        x: t.run(RunKind::Linear).window.start_s,
    });
    Ok(Figure {
        svg: p.render()?,
        caption: format!(
            "{} acceleration of the {name} (channel {ch}), linear and nonlinear.",
            t.course.name
        ),
    })
}

/// The last [`STEADY_S`] s of the metrics window at one plot location,
/// linear and nonlinear.
fn steady_history(t: &TrackStudy, ch: &str, name: &str) -> Result<Figure> {
    let id = t.key.id();
    let lin = t.run(RunKind::Linear);
    let (start, end) = steady_span_s(lin);
    let mut p = XyPlot::new(
        &format!("plot-{id}-steady-{ch}"),
        &format!("Acceleration, {name}: last {STEADY_S} s"),
        "time [s]",
        "vertical acceleration [m/s²]",
    );
    for r in [lin, t.run(RunKind::Nonlinear)] {
        if let Some(c) = r.response.channel(ch) {
            let time = &r.response.time_s;
            let span = span_indices(time, (start, end));
            let src = Source::from(r.kind);
            p.series.push(
                Series::of(
                    src,
                    decimate_shown(&time[span.clone()], &c.data[span], c.kind, BUCKETS / 2),
                )
                .width(if src == Source::Linear { 2 } else { 1 }),
            );
        }
    }
    p.x_range = Some((start, end));
    Ok(Figure {
        svg: p.render()?,
        caption: format!(
            "{} acceleration of the {name}, {start:.1}–{end:.1} s (the end of the metrics window), linear and nonlinear.",
            t.course.name
        ),
    })
}

/// Welch PSD of the acceleration at one plot location over the metrics
/// window, on a log frequency axis over the band that holds the energy.
fn acceleration_psd(s: &Study, t: &TrackStudy, ch: &str, name: &str) -> Result<Figure> {
    let id = t.key.id();
    let (lin, nl) = (t.run(RunKind::Linear), t.run(RunKind::Nonlinear));
    let mut p = XyPlot::new(
        &format!("plot-{id}-psd-{ch}"),
        &format!("PSD of acceleration, {name}"),
        "frequency [Hz]",
        "PSD [(m/s²)²/Hz]",
    );
    p.x_scale = Scale::Log;
    p.y_scale = Scale::Log;
    let mut top = 0.0f64;
    for r in [lin, nl] {
        let (i0, i1) = r.indices();
        if let Some(c) = r.response.channel(ch) {
            let fs = 1.0 / s.steps.tracks_s;
            let psd = dsp::psd(&c.data[i0..i1], fs, &WelchConfig::default())?;
            let pts: Vec<(f64, f64)> = psd
                .freq_hz
                .iter()
                .zip(&psd.density)
                .filter(|(f, _)| **f > 0.0)
                .map(|(f, d)| (*f, *d))
                .collect();
            top = pts.iter().fold(top, |m, p| m.max(p.1));
            p.series.push(Series::of(Source::from(r.kind), pts).width(
                if Source::from(r.kind) == Source::Linear {
                    2
                } else {
                    1
                },
            ));
        }
    }
    let curves: Vec<&[(f64, f64)]> = p.series.iter().map(|c| c.points.as_slice()).collect();
    let band = psd_band(&curves);
    p.x_range = band;
    if top > 0.0 {
        p.y_range = Some((top * 1e-6, top * 3.0));
    }
    // A periodic course excites one frequency; for the bumps it is only a guide.
    if let (CourseKind::Sine, Some(f)) = (&t.course.kind, t.excitation.map(|e| e.frequency_hz)) {
        p.vlines.push(VLine {
            label: format!("excitation {f:.3} Hz"),
            color: palette::MARK,
            x: f,
        });
    }
    Ok(Figure {
        svg: p.render()?,
        caption: format!(
            "Welch PSD of the {name} acceleration over the metrics window, {}; the frequency axis spans the band holding {:.1} % of the energy, widened ×2 each side{}.",
            t.course.name,
            100.0 * crate::render::plots::PSD_BAND_SHARE,
            band.map_or(String::new(), |(a, b)| format!(" ({a:.2}–{b:.1} Hz)"))
        ),
    })
}

/// Hull pitch or roll rate over time with the paper's peak-to-peak as a ± band.
fn rate_history(t: &TrackStudy, ch: &str, name: &str, rot: Rotation) -> Result<Figure> {
    let id = t.key.id();
    let (num, rows) = t.key.rate_table();
    let mut p = XyPlot::new(
        &format!("plot-{id}-{ch}"),
        &format!("Hull {name}"),
        "time [s]",
        &format!("{name} [deg/s]"),
    );
    push_histories(&mut p, t, ch);
    if let Some(row) = rows.iter().find(|r| r.rotation == rot) {
        for (src, pp) in [
            (Source::PaperExperimental, row.experimental_pp_deg_s),
            (Source::PaperSimulated, row.simulated_pp_deg_s),
        ] {
            for (sign, label) in [
                (
                    1.0,
                    format!("{}: ± half its p-p (Table {num})", src.label()),
                ),
                (-1.0, String::new()),
            ] {
                p.hlines.push(HLine {
                    label,
                    color: src.color(),
                    y: sign * pp / 2.0,
                    dashed: true,
                });
            }
        }
    }
    Ok(Figure {
        svg: p.render()?,
        caption: format!(
            "Hull {name} on the {}, with the paper's peak-to-peak as a ± band.",
            t.key.paper_name()
        ),
    })
}
