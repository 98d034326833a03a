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
use crate::render::plots::{Scale, Series, XyPlot, decimate_shown};
use crate::report::html::{Cell, Figure, Page, Table};

/// Buckets of the min/max decimation of a time history.
const BUCKETS: usize = 1500;

/// Highest PSD frequency plotted, Hz.
const PSD_MAX_HZ: f64 = 25.0;

fn cell(v: &Val) -> Cell {
    match v {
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
    format!(
        "{what} [{}]",
        ch.kind.display_unit().replace("m/s^2", "m/s²")
    )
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
    // The header lines of `trackride compare`, one per line (the synthetic
    // label is already said above).
    let lines: Vec<String> = comparison::summary_lines(set, c)
        .iter()
        .filter(|l| !(set.synthetic && l.starts_with("SYNTHETIC set")))
        .map(|l| escape(l))
        .collect();
    page.raw(&format!("<p>{}</p>", lines.join("<br>\n")));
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
        let mut ht = Table::new(
            t.id,
            t.caption.clone(),
            &t.header.iter().map(String::as_str).collect::<Vec<_>>(),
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
            .width(2),
        );
        p.series.push(
            Series::of(
                Source::Measured,
                decimate_shown(&c.time_s, &ch.measured, ch.kind, BUCKETS),
            )
            .width(1),
        );
        figs.push(Figure {
            svg: p.render()?,
            caption: format!(
                "Time history of {} (file unit {}, shown in {}), measured after conditioning and alignment (lag {:.4} s) and simulated; correlation {}.",
                ch.name,
                ch.file_unit,
                ch.kind.display_unit(),
                c.lag.lag_s,
                fixed(ch.correlation, 3)
            ),
        });
    }
    page.figures(figs, 2);

    let mut figs = Vec::new();
    for ch in &c.channels {
        let unit = ch.kind.display_unit().replace("m/s^2", "m/s²");
        // A PSD in the display unit squared per Hz.
        let s2 = ch.kind.display_scale().powi(2);
        let mut p = XyPlot::new(
            &format!("plot-experiment-psd-{}", ch.name),
            &format!("PSD, {} ({})", ch.name, ch.location),
            "frequency [Hz]",
            &format!("PSD [({unit})²/Hz]"),
        );
        p.y_scale = Scale::Log;
        p.x_range = Some((0.0, PSD_MAX_HZ));
        let mut top = 0.0f64;
        for (src, psd) in [
            (sim, &ch.simulated_psd),
            (Source::Measured, &ch.measured_psd),
        ] {
            let pts: Vec<(f64, f64)> = psd
                .freq_hz
                .iter()
                .zip(&psd.density)
                .filter(|(f, d)| **f > 0.0 && **f <= PSD_MAX_HZ && **d > 0.0)
                .map(|(f, d)| (*f, *d * s2))
                .collect();
            top = pts.iter().fold(top, |m, p| m.max(p.1));
            let s = Series::of(src, pts);
            p.series.push(if src == sim {
                s.width(2).label(sim_label.clone())
            } else {
                s.width(1)
            });
        }
        if top > 0.0 {
            p.y_range = Some((top * 1e-6, top * 3.0));
        }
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
    page.figures(figs, 2);
    Ok(())
}
