//! summary.json: the report's settings, runs, tables and differences as one
//! JSON document, made from what the engine computed and the page showed.
//! Keys print in alphabetical order ([`crate::commands::pretty_json`]).

use anyhow::Result;
use serde::Serialize;
use trackride::Vehicle;
use trackride::measured::{Comparison, MeasurementSet};
use trackride::study::{self, Study, Timing};

use super::headline::Headline;
use super::html::TableJson;
use super::sections::{Built, Diff};
use crate::commands::VehicleJson;
use crate::render::Source;

/// One of the study's runs.
#[derive(Serialize)]
struct RunJson<'a> {
    course: &'a str,
    /// [`Source::label`] of the run kind.
    source: &'static str,
    solver: &'static str,
    /// Metrics window `[start, end]`, s.
    window_s: [f64; 2],
    /// Wall time, s.
    elapsed_s: f64,
    warnings: &'a [String],
}

/// The study's settings.
#[derive(Serialize)]
struct SettingsJson<'a> {
    speed_kmh: f64,
    speed_mps: f64,
    duration_s: f64,
    /// Output step over the tracks, s.
    dt_s: f64,
    /// Output step of the ride-limit curve, s.
    ride_limit_dt_s: f64,
    courses: Vec<&'a str>,
    runs: Vec<RunJson<'a>>,
}

/// The measurement set of `--measured`.
#[derive(Serialize)]
struct MeasuredJson<'a> {
    manifest: &'a str,
    synthetic: bool,
    lag_s: f64,
    /// Why the lag is doubtful, if it is.
    lag_doubtful: Option<&'a str>,
    /// Number of compared channels.
    channels: usize,
    warnings: &'a [String],
}

/// The whole of summary.json.
#[derive(Serialize)]
pub struct Summary<'a> {
    tool: String,
    report: &'static str,
    vehicle: VehicleJson<'a>,
    settings: SettingsJson<'a>,
    /// The answers of the page's summary box.
    headline: &'a Headline,
    figures: usize,
    tables: Vec<TableJson<'a>>,
    /// Each difference with its evidence; `values` is the engine's
    /// [`trackride::study::differences`] struct serialised.
    differences: &'a [Diff<'a>],
    measured: Option<MeasuredJson<'a>>,
    /// The engine's stages, then the page's.
    timings: Vec<Timing>,
    elapsed_s_before_summary: f64,
}

/// What summary.json is made from besides the study and the page.
pub struct Inputs<'a> {
    /// The headline answers.
    pub headline: &'a Headline,
    /// The vehicle file's text (hashed).
    pub vehicle_text: &'a str,
    /// The vehicle file's label.
    pub vehicle_label: &'a str,
    /// The `--measured` set and its comparison.
    pub measured: Option<&'a (MeasurementSet, Comparison)>,
    /// Wall time of the tables, plots and page, s.
    pub pages_s: f64,
    /// Wall time from the start of the command to the summary, s.
    pub elapsed_s: f64,
}

impl<'a> Summary<'a> {
    /// The summary of a finished report.
    ///
    /// # Errors
    /// When the vehicle's warnings cannot be computed (a modal analysis fails).
    pub fn new(
        vehicle: &'a Vehicle,
        study: &'a Study<'a>,
        built: &'a Built<'a>,
        inputs: Inputs<'a>,
    ) -> Result<Self> {
        let runs = study
            .tracks
            .iter()
            .flat_map(|t| {
                t.runs.iter().map(move |r| RunJson {
                    course: &t.course.name,
                    source: Source::from(r.kind).label(),
                    solver: r.response.solver.name(),
                    window_s: [r.window.start_s, r.window.end_s],
                    elapsed_s: r.elapsed_s,
                    warnings: &r.response.warnings,
                })
            })
            .collect();
        let mut timings = study.timings.clone();
        timings.push(Timing {
            stage: "tables, plots and page",
            seconds: inputs.pages_s,
        });
        Ok(Self {
            tool: format!("trackride {}", env!("CARGO_PKG_VERSION")),
            report: "report.html",
            vehicle: VehicleJson::new(vehicle, inputs.vehicle_label, inputs.vehicle_text)?,
            settings: SettingsJson {
                speed_kmh: study.speed_kmh,
                speed_mps: study.speed_mps,
                duration_s: study::DURATION_S,
                dt_s: study.steps.tracks_s,
                ride_limit_dt_s: study.steps.ride_limit_s,
                courses: study
                    .tracks
                    .iter()
                    .map(|t| t.course.name.as_str())
                    .collect(),
                runs,
            },
            headline: inputs.headline,
            figures: built.figure_count,
            tables: built.tables.iter().map(|t| t.to_json()).collect(),
            differences: &built.differences,
            measured: inputs.measured.map(|(set, c)| MeasuredJson {
                manifest: &set.manifest_file,
                synthetic: set.synthetic,
                lag_s: c.lag.lag_s,
                lag_doubtful: c.lag.suspect.as_deref(),
                channels: c.channels.len(),
                warnings: &c.warnings,
            }),
            timings,
            elapsed_s_before_summary: inputs.elapsed_s,
        })
    }
}
