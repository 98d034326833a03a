//! Section 9: every difference from the paper, rendered from
//! [`trackride::study::differences`]: the summary table, one block per
//! difference (evidence, explanation, its tables and figures) and
//! summary.json's `differences`, whose `values` are the engine's structs.

mod calibration;
mod hull;
mod pitch;
mod rates;
mod runs;

use std::fmt::Write as _;

use anyhow::Result;
use serde::Serialize;
use trackride::study::Study;
use trackride::study::differences::{
    AccelerationUnits, ApgStandIn, DamperRate, Differences, Eq10Difference, LinearVsNonlinear,
    ModalFrequencies, PaperInternal, PitchRates, SeatAssumed, StaticLoads, StrainVsEq10,
    Table4Calibration, UndampedStations, WheelRate,
};

use super::title;
use crate::render::{Source, escape};
use crate::report::html::{Cell, Figure, Page, Table};

/// The numbers one difference rests on: the engine's struct for it, as
/// [`trackride::study::differences`] computed it (SI units, its field names).
#[derive(Serialize)]
#[serde(untagged)]
pub enum Values<'a> {
    WheelRate(&'a WheelRate),
    DamperRates(&'a [DamperRate]),
    ModalFrequencies(&'a ModalFrequencies),
    StaticLoads(&'a StaticLoads),
    AccelerationUnits(&'a AccelerationUnits),
    Eq10(&'a Eq10Difference),
    UndampedStations(&'a UndampedStations),
    ApgStandIn(&'a ApgStandIn),
    PitchRates(&'a PitchRates),
    Seat(&'a SeatAssumed),
    PaperInternal(&'a PaperInternal),
    LinearVsNonlinear(&'a LinearVsNonlinear),
    Strain(&'a StrainVsEq10),
    Table4Calibration(&'a Table4Calibration),
}

/// One difference: what, the evidence, why, and the engine's numbers; an
/// entry of summary.json's `differences`.
#[derive(Serialize)]
pub struct Diff<'a> {
    id: &'static str,
    title: String,
    evidence: Vec<String>,
    explanation: String,
    values: Values<'a>,
}

/// A row of the summary table.
struct Row {
    topic: &'static str,
    quantity: String,
    trackride: f64,
    paper: f64,
    decimals: usize,
    unit: &'static str,
}

impl Row {
    fn new(
        topic: &'static str,
        quantity: impl Into<String>,
        trackride: f64,
        paper: f64,
        decimals: usize,
        unit: &'static str,
    ) -> Self {
        Self {
            topic,
            quantity: quantity.into(),
            trackride,
            paper,
            decimals,
            unit,
        }
    }
}

/// A difference as the page shows it.
struct Rendered<'a> {
    diff: Diff<'a>,
    rows: Vec<Row>,
    tables: Vec<Table>,
    figures: Vec<Figure>,
}

impl<'a> Rendered<'a> {
    fn new(diff: Diff<'a>, rows: Vec<Row>) -> Self {
        Self {
            diff,
            rows,
            tables: Vec::new(),
            figures: Vec::new(),
        }
    }
}

/// `+1.2 %`: `100 (a − b) / b`.
fn pct(a: f64, b: f64) -> String {
    format!("{:+.1} %", 100.0 * (a - b) / b)
}

/// Every difference, in the page's order (those that apply to this vehicle).
fn render_all<'a>(s: &Study, d: &'a Differences) -> Result<Vec<Rendered<'a>>> {
    let mut out = Vec::new();
    if let Some(w) = &d.wheel_rate {
        out.push(rates::wheel_rate(w));
    }
    if !d.damper_rates.is_empty() {
        out.push(rates::damper_rates(&d.damper_rates));
    }
    out.push(hull::modal_frequencies(&d.modal_frequencies));
    out.push(hull::static_loads(&d.static_loads));
    out.push(runs::acceleration_units(s, &d.acceleration_units));
    out.push(rates::eq10(&d.eq10));
    if let Some(u) = &d.undamped_stations {
        out.push(hull::undamped_stations(u));
    }
    out.push(runs::apg_standin(&d.apg_standin));
    out.push(pitch::pitch_rates(s, &d.pitch_rates)?);
    out.push(hull::seat(&d.seat));
    out.push(runs::paper_internal(&d.paper_internal));
    out.push(runs::linear_vs_nonlinear(&d.linear_vs_nonlinear));
    if let Some(x) = &d.strain {
        out.push(rates::strain(x));
    }
    if let Some(c) = &d.table4_calibration {
        out.push(calibration::table4_calibration(c));
    }
    Ok(out)
}

fn summary_table(items: &[Rendered]) -> Table {
    let mut summary = Table::new(
        "differences",
        "Differences from the paper: the key numbers",
        &[
            "item",
            "topic",
            "quantity",
            "trackride",
            "paper",
            "difference",
            "unit",
        ],
    )
    .with_sources(&[
        None,
        None,
        None,
        Some(Source::Linear),
        Some(Source::PaperSimulated),
        None,
        None,
    ]);
    for (k, item) in items.iter().enumerate() {
        for r in &item.rows {
            summary.row(vec![
                Cell::text(format!("9.{}", k + 1)),
                Cell::text(r.topic),
                Cell::text(r.quantity.as_str()),
                Cell::Num(r.trackride, r.decimals),
                Cell::Num(r.paper, r.decimals),
                Cell::diff(Some(r.trackride), Some(r.paper)),
                Cell::text(r.unit),
            ]);
        }
    }
    summary
}

/// Write the section; returns summary.json's `differences` block.
///
/// # Errors
/// When a figure cannot be drawn.
pub fn write<'a>(page: &mut Page, s: &Study, d: &'a Differences) -> Result<Vec<Diff<'a>>> {
    page.section("differences", title("differences"));
    page.p(
        "Each item states a discrepancy between the paper and this run, the evidence (numbers computed now, from the vehicle file, the courses and the simulations) \
         and the explanation. The paper's values come from its tables as published.",
    );
    let items = render_all(s, d)?;
    page.table(summary_table(&items));
    let mut out = Vec::new();
    for (k, item) in items.into_iter().enumerate() {
        let d = item.diff;
        let mut h = String::new();
        let _ = writeln!(
            h,
            "<div class=\"diff\" id=\"diff-{}\">\n<h3>9.{} {}</h3>",
            escape(d.id),
            k + 1,
            escape(&d.title)
        );
        for e in &d.evidence {
            if !e.is_empty() {
                let _ = writeln!(h, "<p>{}</p>", escape(e));
            }
        }
        let _ = writeln!(
            h,
            "<p class=\"why\"><b>Explanation.</b> {}</p>",
            escape(&d.explanation)
        );
        page.raw(&h);
        for t in item.tables {
            page.table(t);
        }
        if !item.figures.is_empty() {
            page.figures(item.figures, 2);
        }
        page.raw("</div>");
        out.push(d);
    }
    Ok(out)
}
