//! Section 7: the paper's peak-to-peak transmissibility (Tables 11, 12)
//! beside trackride's, and the model's frequency responses.

use anyhow::Result;
use trackride::paper::{self, Source as PaperSource, TransmissibilityRow};

use super::title;
use crate::render::Source;
use crate::render::plots::{PointSet, Scale, Series, Shape, VLine, XyPlot, palette};
use crate::report::html::{Cell, Figure, Page, Table};
use trackride::study::{self, FrfCurve, FrfPath, RunKind, Study, TrackStudy};

/// What a frequency-response curve is.
fn frf_title(c: &FrfCurve) -> &'static str {
    match c.path {
        FrfPath::RoadToHullCg => "Road → hull CG: vertical acceleration transmissibility",
        FrfPath::HullCgToSeat => "Hull CG → driver seat: acceleration ratio",
        FrfPath::RoadToSeat => "Road → driver seat: vertical acceleration transmissibility",
        FrfPath::Station1ToHullCg => "Hull at station 1 → hull CG: acceleration ratio",
    }
}

/// The y-axis label of a frequency-response plot.
fn frf_y_label(c: &FrfCurve) -> &'static str {
    match c.path {
        FrfPath::RoadToHullCg => "|a_hull CG| / |a_road| [-]",
        FrfPath::HullCgToSeat => "|a_seat| / |a_hull CG| [-]",
        FrfPath::RoadToSeat => "|a_seat| / |a_road| [-]",
        FrfPath::Station1ToHullCg => "|a_hull CG| / |a_hull at station 1| [-]",
    }
}

fn paper_rows(table: &[TransmissibilityRow], t: &TrackStudy) -> Vec<TransmissibilityRow> {
    table
        .iter()
        .filter(|r| r.track == t.key.paper_track())
        .copied()
        .collect()
}

fn paper_source(s: PaperSource) -> Source {
    match s {
        PaperSource::Experimental => Source::PaperExperimental,
        PaperSource::Simulation => Source::PaperSimulated,
    }
}

/// One transmissibility table in the paper's layout, paper rows then trackride's.
fn ratio_table(
    s: &Study,
    id: &str,
    caption: &str,
    header: [&str; 3],
    paper_table: &[TransmissibilityRow],
    input: Option<&str>,
    output: &str,
) -> Table {
    let mut t = Table::new(
        id,
        caption,
        &["track", "source", header[0], header[1], header[2], "unit"],
    );
    for tr in &s.tracks {
        for r in paper_rows(paper_table, tr) {
            t.row(vec![
                Cell::text(tr.key.paper_name()),
                Cell::text(paper_source(r.source).label()),
                Cell::Num(r.input_pp, 2),
                Cell::Num(r.output_pp, 2),
                Cell::Num(r.ratio, 2),
                Cell::text("printed \"g\""),
            ]);
        }
        for run in &tr.runs {
            let ratio = input.and_then(|i| run.ratio(output, i));
            t.row(vec![
                Cell::text(tr.key.paper_name()),
                Cell::text(Source::from(run.kind).label()),
                Cell::opt(ratio.map(|r| r.input_pp), 3),
                Cell::opt(ratio.map(|r| r.output_pp), 3),
                Cell::opt(ratio.map(|r| r.ratio), 3),
                Cell::text("m/s²"),
            ]);
        }
    }
    t
}

pub fn write(page: &mut Page, s: &Study) -> Result<()> {
    page.section("transmissibility", title("transmissibility"));
    page.p(
        "The paper's transmissibility is a ratio of peak-to-peak accelerations: hull CG over wheel station 1 (Table 11) and driver seat over hull CG (Table 12). \
         trackride's ratios are over the metrics window of each run. The frequency responses below are the linear model's, from the state space: \
         a sinusoidal road under every station with its delay x_i/v (tracks in phase), and, dashed, the same road under every station at once.",
    );
    super::warn_speed(page, s);
    let mut t11 = table11(s);
    super::note_speed(&mut t11, s);
    page.table(t11);
    let mut t12 = table12(s);
    super::note_speed(&mut t12, s);
    page.table(t12);
    page.table(frf_at_excitation_table(s));
    let mut figs = Vec::new();
    for c in &s.frf {
        figs.push(frf_plot(s, c)?);
    }
    page.figures(figs, 2);
    Ok(())
}

/// Table 11: wheel station 1 to hull CG.
fn table11(s: &Study) -> Table {
    let l1 = study::station_channel(s.vehicle, 1);
    let t11 = ratio_table(
        s,
        "table11_wheel_to_hull",
        "Table 11: transmissibility from wheel station 1 to the hull CG",
        [
            "wheel station 1 p-p",
            "hull CG p-p",
            "transmissibility = hull CG / wheel station 1",
        ],
        &paper::TABLE11_WHEEL_TO_HULL,
        l1.as_deref(),
        "accel_hull_cg",
    );
    let mut t11 = t11;
    t11.note(format!(
        "The paper's abstract quotes a wheel-to-hull transmissibility of about {}. Its hull CG peak-to-peak differs between Tables 7, 11 and 12 for the same track (see section 9).",
        paper::WHEEL_TO_HULL_TRANSMISSIBILITY_QUOTED
    ));
    t11
}

/// Table 12: hull CG to driver seat.
fn table12(s: &Study) -> Table {
    let mut t12 = ratio_table(
        s,
        "table12_hull_to_seat",
        "Table 12: transmissibility from the hull CG to the driver seat",
        [
            "hull CG p-p",
            "driver seat p-p",
            "transmissibility = seat / hull CG",
        ],
        &paper::TABLE12_HULL_TO_SEAT,
        Some("accel_hull_cg"),
        "accel_seat",
    );
    t12.note("The seat parameters are assumed (the paper gives only its 2.25 Hz seat frequency), so the seat ratios test the assumption as much as the model.");
    t12
}

/// The linear frequency responses at each course's excitation frequency, and their peaks.
fn frf_at_excitation_table(s: &Study) -> Table {
    let mut header: Vec<String> = vec!["frequency response".into()];
    for t in &s.tracks {
        if let Some(f) = t.excitation.map(|e| e.frequency_hz) {
            header.push(format!("{} at {:.3} Hz, delayed", t.course.name, f));
            header.push(format!("{} at {:.3} Hz, undelayed", t.course.name, f));
        }
    }
    header.push("peak |H|, delayed".into());
    header.push("at [Hz]".into());
    let hdr: Vec<&str> = header.iter().map(String::as_str).collect();
    let mut sources = vec![None];
    for t in &s.tracks {
        if t.excitation.is_some() {
            sources.push(Some(Source::Linear));
            sources.push(Some(Source::Undelayed));
        }
    }
    sources.push(Some(Source::Linear));
    sources.push(None);
    let mut ft = Table::new(
        "frf_at_excitation",
        "Linear frequency responses at each course's excitation frequency, and their peaks",
        &hdr,
    )
    .with_sources(&sources);
    for c in &s.frf {
        let mut row = vec![Cell::text(frf_title(c))];
        for t in &s.tracks {
            if let Some(f) = t.excitation.map(|e| e.frequency_hz) {
                let (d, u) = c.at(f);
                row.push(Cell::Num(d, 3));
                row.push(Cell::Num(u, 3));
            }
        }
        let (fp, hp) = c.peak();
        row.push(Cell::Num(hp, 3));
        row.push(Cell::Num(fp, 3));
        ft.row(row);
    }
    ft.note("Acceleration transmissibility from the road is |H_accel| / ω² (output acceleration per road acceleration). The APG excitation frequency is v over the mean bump spacing, a rough guide only: single bumps excite a broad band.");
    ft
}

/// Below this fraction of its peak, the road → hull CG response is too
/// small for the hull CG → seat ratio to mean anything (it divides by
/// nearly zero); the ratio is not drawn there.
const RATIO_MASK_FRACTION: f64 = 0.05;

/// A phase curve (deg, wrapped) with a break wherever it wraps, so the
/// jump from +180 to −180 is not drawn as a vertical line.
fn phase_points(
    mag: &[(f64, f64)],
    phase: &[f64],
    keep: &dyn Fn(usize) -> bool,
) -> Vec<(f64, f64)> {
    let mut out = Vec::with_capacity(phase.len() + 8);
    for (i, (p, &(f, _))) in phase.iter().zip(mag).enumerate() {
        if !keep(i) {
            out.push((f, f64::NAN));
            continue;
        }
        if let Some(&(_, last)) = out.last()
            && (p - last).abs() > 180.0
        {
            out.push((f, f64::NAN));
        }
        out.push((f, *p));
    }
    out
}

/// The frequencies (indices) at which the hull CG → seat ratio is drawn:
/// where the road → hull CG response is at least [`RATIO_MASK_FRACTION`]
/// of its peak. Every index for other paths.
fn shown_points(s: &Study, c: &FrfCurve) -> Vec<bool> {
    let hull = s.frf.iter().find(|h| h.path == FrfPath::RoadToHullCg);
    match (c.path, hull) {
        (FrfPath::HullCgToSeat, Some(h)) => {
            let (_, peak) = h.peak();
            h.delayed
                .iter()
                .map(|p| p.1 >= RATIO_MASK_FRACTION * peak)
                .collect()
        }
        _ => vec![true; c.delayed.len()],
    }
}

/// One frequency response as a Bode plot (magnitude over phase), delayed
/// and undelayed, with the excitation frequencies and the paper's (and
/// trackride's) sine peak-to-peak ratios marked.
fn frf_plot(s: &Study, c: &FrfCurve) -> Result<Figure> {
    let shown = shown_points(s, c);
    let masked = shown.iter().any(|k| !k);
    let keep = |i: usize| shown[i];
    let mask = |pts: &[(f64, f64)]| -> Vec<(f64, f64)> {
        pts.iter()
            .enumerate()
            .map(|(i, &(f, v))| (f, if keep(i) { v } else { f64::NAN }))
            .collect()
    };
    let mut p = XyPlot::new(
        &format!("plot-{}", c.path.id()),
        frf_title(c),
        "",
        frf_y_label(c),
    );
    p.x_scale = Scale::Log;
    p.y_scale = Scale::Log;
    p.x_range = Some((study::frf::F_MIN_HZ, study::frf::F_MAX_HZ));
    p.size = (620, 330);
    p.series.push(
        Series::of(Source::Linear, mask(&c.delayed))
            .label("trackride linear, road with wheelbase delays"),
    );
    p.series.push(
        Series::of(Source::Undelayed, mask(&c.undelayed))
            .label("trackride linear, undelayed input"),
    );
    let mut ph = XyPlot::new(
        &format!("plot-{}-phase", c.path.id()),
        "",
        "frequency [Hz]",
        "phase [deg]",
    );
    ph.x_scale = Scale::Log;
    ph.x_range = p.x_range;
    ph.phase_y_axis();
    // The same margins as the magnitude above it, so the frequency axes align.
    ph.size = (620, 220);
    ph.series.push(
        Series::of(
            Source::Linear,
            phase_points(&c.delayed, &c.delayed_phase_deg, &keep),
        )
        .label("trackride linear, road with wheelbase delays"),
    );
    ph.series.push(
        Series::of(
            Source::Undelayed,
            phase_points(&c.undelayed, &c.undelayed_phase_deg, &keep),
        )
        .label("trackride linear, undelayed input"),
    );
    for t in &s.tracks {
        if let Some(f) = t.excitation.map(|e| e.frequency_hz) {
            let (label, color) = if t.key == study::TrackKey::Sine {
                (
                    format!("{} excitation v/λ = {:.3} Hz", t.course.name, f),
                    palette::MARK,
                )
            } else {
                (
                    format!(
                        "{}: v / mean bump spacing {:.3} Hz (rough guide)",
                        t.course.name, f
                    ),
                    palette::RIGHT,
                )
            };
            for plot in [&mut p, &mut ph] {
                plot.vlines.push(VLine {
                    label: label.clone(),
                    color,
                    x: f,
                });
            }
        }
    }
    push_sine_ratio_markers(&mut p, s, c);
    Ok(Figure {
        svg: p.render_over(&ph)?,
        caption: format!(
            "{}: magnitude (top) and phase (bottom) of the linear model with the wheelbase delays (solid) and with every station on one undelayed input (dashed); \
             the sine's excitation frequency in red, the APG course's rough guide in teal.{}",
            frf_title(c),
            if masked {
                format!(
                    " Not drawn where the road → hull CG response is below {:.0} % of its peak: dividing by a hull motion near zero gives a meaningless ratio.",
                    100.0 * RATIO_MASK_FRACTION
                )
            } else {
                String::new()
            }
        ),
    })
}

/// The paper's peak-to-peak ratios on the sine, and trackride's linear one from
/// the time domain, as marks at the sine's excitation frequency (each its own shape).
fn push_sine_ratio_markers(p: &mut XyPlot, s: &Study, c: &FrfCurve) {
    if let (Some(table), Some(sine)) = (
        c.path.paper_table(),
        s.tracks.iter().find(|t| t.key == study::TrackKey::Sine),
    ) {
        if let Some(f) = sine.excitation.map(|e| e.frequency_hz) {
            let rows: &[TransmissibilityRow] = if table == 11 {
                &paper::TABLE11_WHEEL_TO_HULL
            } else {
                &paper::TABLE12_HULL_TO_SEAT
            };
            for r in paper_rows(rows, sine) {
                let src = paper_source(r.source);
                let shape = if src == Source::PaperExperimental {
                    Shape::Diamond
                } else {
                    Shape::Ring
                };
                p.points.push(
                    PointSet::new(
                        format!("{}, sine p-p ratio (Table {table})", src.label()),
                        src.color(),
                        shape,
                        vec![(f, r.ratio)],
                    )
                    .radius(6),
                );
            }
            let (input, output) = if table == 11 {
                (study::station_channel(s.vehicle, 1), "accel_hull_cg")
            } else {
                (Some("accel_hull_cg".to_string()), "accel_seat")
            };
            if let Some(ratio) = input.and_then(|i| sine.run(RunKind::Linear).ratio(output, &i)) {
                p.points.push(
                    PointSet::new(
                        "trackride linear, sine p-p ratio (time domain)",
                        Source::Linear.color(),
                        Shape::Cross,
                        vec![(f, ratio.ratio)],
                    )
                    .radius(6),
                );
            }
        }
    }
}
