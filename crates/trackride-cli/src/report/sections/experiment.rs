//! Section 11 (with `--measured DIR`): the measurement set beside the
//! simulation of the same test — how it was conditioned and aligned, the
//! comparison tables of `trackride compare`, and time-history and PSD
//! overlays with the measured record and the trackride model (linear or
//! nonlinear, as the manifest asks) in their fixed colours.

use anyhow::Result;
use trackride::measured::{ChannelComparison, Comparison, MeasurementSet};
use trackride::sim::ChannelKind;

use super::title;
use crate::render::Source;
use crate::render::comparison::{self, Val};
use crate::render::escape;
use crate::render::plots::{
    HLine, PointSet, Scale, Series, Shape, XyPlot, decimate_shown, palette, psd_band,
};
use crate::report::html::{Cell, Figure, Page, Table};

/// Buckets of the min/max decimation of a time history.
const BUCKETS: usize = 1500;

/// Points of each measured-vs-simulated scatter (every k-th sample).
const SCATTER_POINTS: usize = 600;

fn cell(v: &Val) -> Cell {
    match v {
        // Nothing to show: blank (empty in the CSV), not a dash in a number column.
        Val::Text(s) if s == "—" => Cell::Blank,
        Val::Text(s) if s == "m/s^2" => Cell::text(pretty_unit(s)),
        Val::Text(s) => Cell::text(s.clone()),
        Val::Num(x, d) if x.is_finite() => Cell::Num(*x, *d),
        Val::Pct(p) if p.is_finite() => Cell::Pct(*p),
        // Undefined (a zero denominator): "—" in the page, empty in the CSV.
        Val::Num(..) | Val::Pct(_) => Cell::Blank,
    }
}

/// `x` with `decimals` decimals, or "—" when it is undefined (not finite).
fn fixed(x: f64, decimals: usize) -> String {
    if x.is_finite() {
        format!("{x:.decimals$}")
    } else {
        "—".into()
    }
}

/// Axis label of a channel's quantity.
fn quantity(ch: &ChannelComparison) -> String {
    let what = match ch.kind {
        ChannelKind::Acceleration => "vertical acceleration",
        ChannelKind::AngularRate => "angular rate",
        ChannelKind::Force => "force (mean removed)",
        ChannelKind::Displacement => "displacement",
        ChannelKind::State => "state",
    };
    format!("{what} [{}]", pretty_unit(ch.kind.display_unit()))
}

/// The source standing for the simulation: the solver's colour.
fn simulated_source(c: &Comparison) -> Source {
    if c.response.solver.name() == "nonlinear" {
        Source::Nonlinear
    } else {
        Source::Linear
    }
}

fn key_html(sim: Source) -> String {
    let mut h = String::from("<div class=\"key\"><b>Colours in this section:</b>");
    for src in [Source::Measured, sim] {
        let c = src.color();
        h.push_str(&format!(
            "<span><i style=\"background: rgb({}, {}, {})\"></i>{}</span>",
            c.0,
            c.1,
            c.2,
            escape(&if src == sim {
                format!("simulated ({}, same course and speed)", sim.label())
            } else {
                src.label().to_string()
            })
        ));
    }
    h.push_str("</div>");
    h
}

pub fn write(page: &mut Page, set: &MeasurementSet, c: &Comparison) -> Result<()> {
    page.section("experiment", title("experiment"));
    if set.synthetic {
        page.raw("<p><b>This measurement set is SYNTHETIC</b>: it was made from a trackride simulation (with a known lag, gain errors, noise and another sample rate), not measured on a vehicle.</p>");
    }
    page.p(&intro(set, c));
    for w in &c.warnings {
        page.raw(&format!(
            "<p class=\"note\"><b>Warning:</b> {}</p>",
            escape(w)
        ));
    }
    let sim = simulated_source(c);
    let sim_label = format!("simulated ({})", sim.label());
    page.raw(&key_html(sim));
    for t in comparison::tables(c) {
        let header: Vec<String> = t.header.iter().map(|h| report_header(h)).collect();
        let mut ht = Table::new(
            t.id,
            t.caption.clone(),
            &header.iter().map(String::as_str).collect::<Vec<_>>(),
        );
        let sources: Vec<Option<Source>> = t
            .header
            .iter()
            .map(|h| {
                if h.contains("meas") && !h.contains("sim") {
                    Some(Source::Measured)
                } else if h.contains("sim") && !h.contains("meas") {
                    Some(sim)
                } else {
                    None
                }
            })
            .collect();
        ht = ht.with_sources(&sources);
        for r in &t.rows {
            ht.row(r.iter().map(cell).collect());
        }
        page.table(ht);
    }

    let mut figs = Vec::new();
    for ch in &c.channels {
        let mut p = XyPlot::new(
            &format!("plot-experiment-time-{}", ch.name),
            &format!("{} ({}), aligned", ch.name, ch.location),
            "simulated time [s]",
            &quantity(ch),
        );
        // Simulated first and wider, the measured record drawn over it.
        p.series.push(
            Series::of(
                sim,
                decimate_shown(&c.time_s, &ch.simulated, ch.kind, BUCKETS),
            )
            .label(sim_label.clone())
            .width(3),
        );
        p.series.push(
            Series::of(
                Source::Measured,
                decimate_shown(&c.time_s, &ch.measured, ch.kind, BUCKETS),
            )
            .width(1),
        );
        small(&mut p);
        figs.push(Figure {
            svg: p.render()?,
            caption: format!(
                "Time history of {} (file unit {}, shown in {}), measured after conditioning and alignment (lag {:.4} s) and simulated; correlation {}.",
                ch.name,
                pretty_unit(ch.file_unit),
                pretty_unit(ch.kind.display_unit()),
                c.lag.lag_s,
                fixed(ch.correlation, 3)
            ),
        });
    }
    page.figures(figs, 3);

    let mut figs = Vec::new();
    for ch in &c.channels {
        let unit = pretty_unit(ch.kind.display_unit());
        // A PSD in the display unit squared per Hz.
        let s2 = ch.kind.display_scale().powi(2);
        let mut p = XyPlot::new(
            &format!("plot-experiment-psd-{}", ch.name),
            &format!("PSD, {} ({})", ch.name, ch.location),
            "frequency [Hz]",
            &format!("PSD [({unit})²/Hz]"),
        );
        p.x_scale = Scale::Log;
        p.y_scale = Scale::Log;
        let mut top = 0.0f64;
        for (src, psd) in [
            (sim, &ch.simulated_psd),
            (Source::Measured, &ch.measured_psd),
        ] {
            let pts: Vec<(f64, f64)> = psd
                .freq_hz
                .iter()
                .zip(&psd.density)
                .filter(|(f, d)| **f > 0.0 && **d > 0.0)
                .map(|(f, d)| (*f, *d * s2))
                .collect();
            top = pts.iter().fold(top, |m, p| m.max(p.1));
            let s = Series::of(src, pts);
            p.series.push(if src == sim {
                s.width(3).label(sim_label.clone())
            } else {
                s.width(1)
            });
        }
        let curves: Vec<&[(f64, f64)]> = p.series.iter().map(|c| c.points.as_slice()).collect();
        p.x_range = psd_band(&curves);
        if top > 0.0 {
            p.y_range = Some((top * 1e-6, top * 3.0));
        }
        small(&mut p);
        figs.push(Figure {
            svg: p.render()?,
            caption: format!(
                "Welch PSD of {} over the comparison window (Hann, 50 % overlap, linear detrend, {:.3} Hz bins); dominant {} Hz measured, {} Hz simulated.",
                ch.name,
                ch.measured_psd.resolution_hz,
                fixed(ch.measured_dominant_hz, 3),
                fixed(ch.simulated_dominant_hz, 3)
            ),
        });
    }
    page.figures(figs, 3);
    residual_figures(page, c, sim)
}

/// Per channel: the residual measured − simulated over time, and measured
/// against simulated as a scatter around the line of equality.
fn residual_figures(page: &mut Page, c: &Comparison, sim: Source) -> Result<()> {
    page.p(
        "Per channel, the residual (measured minus simulated, over the comparison window) and a scatter of measured against simulated \
         samples: a perfect model puts every point on the dashed line of equality; a gain error tilts the cloud, a lag opens it into an ellipse.",
    );
    let mut figs = Vec::new();
    for ch in &c.channels {
        let q = quantity(ch);
        let scale = ch.kind.display_scale();
        let residual: Vec<f64> = ch
            .measured
            .iter()
            .zip(&ch.simulated)
            .map(|(m, s)| m - s)
            .collect();
        let mut r = XyPlot::new(
            &format!("plot-experiment-residual-{}", ch.name),
            &format!("Residual, {} ({})", ch.name, ch.location),
            "simulated time [s]",
            &format!("measured − simulated, {q}"),
        );
        r.series.push(
            Series::new(
                "measured − simulated",
                Source::Measured.color(),
                decimate_shown(&c.time_s, &residual, ch.kind, BUCKETS),
            )
            .width(1),
        );
        r.hlines.push(HLine {
            label: String::new(),
            color: palette::GHOST,
            y: 0.0,
            dashed: true,
        });
        let rms =
            (residual.iter().map(|x| x * x).sum::<f64>() / residual.len().max(1) as f64).sqrt();
        small(&mut r);
        figs.push(Figure {
            svg: r.render()?,
            caption: format!(
                "Residual of {}: RMS {} {} against a measured RMS of {} {}.",
                ch.name,
                fixed(rms * scale, 3),
                pretty_unit(ch.kind.display_unit()),
                fixed(ch.measured_stats.rms * scale, 3),
                pretty_unit(ch.kind.display_unit())
            ),
        });
        let step = (ch.measured.len() / SCATTER_POINTS).max(1);
        let pts: Vec<(f64, f64)> = ch
            .simulated
            .iter()
            .zip(&ch.measured)
            .step_by(step)
            .map(|(s, m)| (s * scale, m * scale))
            .collect();
        let (lo, hi) = pts
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
                (a.min(p.0).min(p.1), b.max(p.0).max(p.1))
            });
        let mut sc = XyPlot::new(
            &format!("plot-experiment-scatter-{}", ch.name),
            &format!("Measured vs simulated, {} ({})", ch.name, ch.location),
            &format!("simulated ({}), {q}", sim.label()),
            &format!("measured, {q}"),
        );
        if lo.is_finite() && hi > lo {
            let pad = 0.05 * (hi - lo);
            sc.x_range = Some((lo - pad, hi + pad));
            sc.y_range = sc.x_range;
            sc.series.push(
                Series::new(
                    "measured = simulated",
                    palette::INK,
                    vec![(lo - pad, lo - pad), (hi + pad, hi + pad)],
                )
                .dashed()
                .width(1),
            );
        }
        sc.points.push(
            PointSet::new(
                if step == 1 {
                    "every sample".to_string()
                } else {
                    format!("one sample in {step}")
                },
                Source::Measured.color(),
                Shape::Dot,
                pts,
            )
            .radius(1),
        );
        small(&mut sc);
        figs.push(Figure {
            svg: sc.render()?,
            caption: format!(
                "Measured against simulated {} sample by sample; correlation {}, gain measured/simulated {}.",
                ch.name,
                fixed(ch.correlation, 3),
                fixed(ch.gain, 3)
            ),
        });
    }
    page.figures(figs, 3);
    Ok(())
}

/// A unit as the page writes it: `m/s²`, not the files' ASCII `m/s^2`.
fn pretty_unit(u: &str) -> String {
    u.replace("m/s^2", "m/s²")
}

/// A plot of the section's three-column grid: smaller, with the compact style.
fn small(p: &mut XyPlot) {
    p.size = (460, 320);
    p.compact = true;
}

/// The section's opening paragraph: the test, the records, the
/// conditioning, the alignment and the window, in prose.
fn intro(set: &MeasurementSet, c: &Comparison) -> String {
    let mut t = format!(
        "The measurement set {} records {} on the {} course at {} km/h",
        set.manifest_file,
        set.vehicle.name,
        set.course.name,
        crate::render::grouped(set.speed_kmh, 1),
    );
    if !set.description.is_empty() {
        t.push_str(&format!(" ({})", set.description.trim_end_matches('.')));
    }
    t.push_str(&format!(
        ". trackride simulated the same test for {:.2} s with its {} solver, sampled at {} Hz. ",
        c.response.time_s.last().copied().unwrap_or(0.0),
        c.response.solver.name(),
        c.fs_hz
    ));
    let records: Vec<String> = set
        .records
        .iter()
        .map(|r| {
            format!(
                "{} ({}, column {} of {} in {}, {} samples at {:.1} Hz)",
                r.name,
                r.location,
                r.column,
                std::path::Path::new(&r.file)
                    .file_name()
                    .map_or(r.file.as_str().into(), |n| n.to_string_lossy()),
                pretty_unit(r.unit.name()),
                r.values.len(),
                r.fs_hz
            )
        })
        .collect();
    t.push_str(&format!("Channels: {}. ", records.join("; ")));
    t.push_str(&format!(
        "Each record was {}. Alignment: {}. Compared over {:.3}–{:.3} s of simulated time ({} samples), where every aligned record overlaps the course.",
        comparison::conditioning_text(c),
        comparison::alignment_text(set, c).replace('`', ""),
        c.window.start_s,
        c.window.end_s,
        c.time_s.len()
    ));
    t
}

/// A `trackride compare` column header in the report's form: the unit in
/// brackets, dimensionless ratios as `[-]`, percentages as `[%]`.
fn report_header(h: &str) -> String {
    match h {
        "measured p-p" => "measured p-p".into(),
        "p-p sim/meas" | "RMS sim/meas" | "gain meas/sim" | "p-p ratio meas" | "p-p ratio sim"
        | "|H1| meas" | "|H1| sim" | "|H| model FRF" | "coherence meas" | "coherence sim"
        | "correlation" => format!("{h} [-]"),
        "p-p error" | "RMS error" | "error" => format!("{h} [%]"),
        "dominant Hz meas" => "dominant frequency meas [Hz]".into(),
        "dominant Hz sim" => "dominant frequency sim [Hz]".into(),
        "at Hz" => "at [Hz]".into(),
        "max strain µm/m" => "max strain [µm/m]".into(),
        "max load meas N" => "max load meas [N]".into(),
        "max force sim N" => "max force sim [N]".into(),
        "p-p meas N" => "p-p meas [N]".into(),
        "p-p sim N" => "p-p sim [N]".into(),
        other => other.into(),
    }
}
