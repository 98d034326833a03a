//! `trackride report`: the paper's whole study as one command — a
//! self-contained HTML page (inline CSS and SVG plots, no scripts, nothing
//! fetched), every table of it as CSV, and a JSON summary.
//!
//! Flow: [`trackride::study::Study::compute`] runs every analysis once
//! (static, modal, six 60 s simulations, frequency responses) and the
//! engine's `study` module the differences, the comfort evaluation and the
//! ride-limit curve; the [`sections`] render them into tables and plots
//! ([`crate::render::plots`], [`drawings`]); [`html::Page`] assembles the
//! page; the files are written atomically into an [`OutputDir`].

mod drawings;
mod headline;
mod html;
mod sections;
mod summary;

use std::io::IsTerminal;
use std::path::PathBuf;
use std::sync::Mutex;
use std::time::Instant;

use anyhow::Result;
use clap::Args;
use trackride::Vehicle;
use trackride::study::{self, RunKind, Stage, Study, TrackKey};

use crate::commands::{fnv1a_hex, pretty_json};
use crate::output::OutputDir;
use summary::Summary;

/// Options of `trackride report`.
#[derive(Args, Debug)]
pub struct ReportArgs {
    /// Output folder for report.html, tables/*.csv and summary.json.
    #[arg(long, default_value = "trackride-report", value_name = "DIR")]
    pub out: PathBuf,
    /// Vehicle speed on both tracks, km/h (the paper's trials: 15).
    #[arg(long, default_value_t = 15.0, value_name = "V", value_parser = crate::args::speed_kmh, allow_hyphen_values = true)]
    pub speed_kmh: f64,
    /// Write into an existing folder that trackride did not create.
    #[arg(long)]
    pub force: bool,
    /// A measurement set (folder with manifest.toml and CSV files) to put
    /// beside the simulation in an "Experiment vs simulation" section.
    #[arg(long, value_name = "DIR")]
    pub measured: Option<PathBuf>,
    /// Output step of every simulation of the report, s (at most 0.01).
    /// Default: 1 ms over the tracks and 10 ms for the ride-limit curve,
    /// each the largest of 5, 2, 1, 0.5 ms … below it when the vehicle's
    /// highest mode needs 10 samples per period.
    #[arg(long = "dt-s", alias = "dt", value_name = "S", value_parser = crate::args::positive, allow_hyphen_values = true)]
    pub dt: Option<f64>,
    /// Refuse a report whose six runs would need more memory than this, GiB.
    #[arg(long, default_value_t = crate::simulation::DEFAULT_MAX_MEMORY_GIB, value_name = "GIB", value_parser = crate::args::memory_gib, allow_hyphen_values = true)]
    pub max_memory_gb: f64,
    /// Format of the tables: csv (tables/*.csv, linked from the page), or
    /// parquet (tables/*.parquet as well).
    #[arg(long, value_enum, default_value_t = crate::columnar::Format::Csv)]
    pub format: crate::columnar::Format,
}

/// What a report's Parquet tables record of the run in their metadata.
#[derive(serde::Serialize)]
struct TableSettings<'a> {
    vehicle: &'a str,
    vehicle_fnv1a64: &'a str,
    speed_kmh: f64,
}

/// A progress bar on stderr, shown only when stderr is a terminal.
pub struct Progress {
    bar: Option<indicatif::ProgressBar>,
}

/// Progress units of one simulation.
const UNITS_PER_RUN: u64 = 100;
/// Simulations of the study: every run kind over both tracks.
const N_RUNS: usize = TrackKey::ALL.len() * RunKind::ALL.len();

impl Progress {
    fn new(total: u64) -> Self {
        let bar = std::io::stderr().is_terminal().then(|| {
            let b = indicatif::ProgressBar::new(total);
            b.set_style(
                indicatif::ProgressStyle::with_template(
                    "{spinner} report [{bar:30}] {percent:>3}%  {msg}",
                )
                .expect("valid template")
                .progress_chars("=> "),
            );
            b.enable_steady_tick(std::time::Duration::from_millis(120));
            b
        });
        Self { bar }
    }

    /// Name the current stage.
    pub fn stage(&self, msg: &str) {
        if let Some(b) = &self.bar {
            b.set_message(msg.to_string());
        }
    }

    /// Advance by `n` units.
    pub fn inc(&self, n: u64) {
        if let Some(b) = &self.bar {
            b.inc(n);
        }
    }

    /// The engine study's progress on the bar: stage names, and
    /// [`UNITS_PER_RUN`] units per run.
    pub fn study_observer(&self) -> impl Fn(study::Progress) + Sync + '_ {
        let done = Mutex::new(vec![0u64; N_RUNS]);
        move |p| match p {
            study::Progress::Stage(Stage::Analyses) => self.stage("static and modal analyses"),
            study::Progress::Stage(Stage::Runs) => {
                self.inc(10);
                self.stage("simulating both tracks (linear, nonlinear, undelayed)");
            }
            study::Progress::Stage(Stage::FrequencyResponses) => self.stage("frequency responses"),
            study::Progress::Run { index, fraction } => {
                let now = (fraction.clamp(0.0, 1.0) * UNITS_PER_RUN as f64) as u64;
                let mut done = done.lock().unwrap_or_else(|e| e.into_inner());
                if let Some(d) = done.get_mut(index)
                    && now > *d
                {
                    self.inc(now - *d);
                    *d = now;
                }
            }
        }
    }

    fn finish(&self) {
        if let Some(b) = &self.bar {
            b.finish_and_clear();
        }
    }
}

/// Run the report.
///
/// # Errors
/// When the output folder is refused or unwritable, or an analysis fails.
pub fn run(
    vehicle: &Vehicle,
    vehicle_text: &str,
    vehicle_label: &str,
    args: &ReportArgs,
) -> Result<()> {
    let t_start = Instant::now();
    // A bad measurement set fails before any folder is made or study run
    // (reading and comparing a set takes a fraction of a second).
    let measured = args
        .measured
        .as_deref()
        .map(study::measured::load_and_compare)
        .transpose()?;
    // The steps from the vehicle's highest mode, and a bad --dt-s, before any folder.
    let steps = study::Steps::choose(&trackride::Model::from_vehicle(vehicle), args.dt)
        .map_err(crate::args::dt_error)?;
    crate::simulation::check_study(vehicle, steps, args.dt.is_some(), args.max_memory_gb)?;
    // Prepare the folder next so a bad --out fails before the study.
    let mut out = OutputDir::prepare(&args.out, args.force)?;
    let sections = 9 + u64::from(measured.is_some());
    let progress = Progress::new(N_RUNS as u64 * UNITS_PER_RUN + 10 + 20 + sections * 10 + 20);
    let result = (|| -> Result<()> {
        let study = Study::compute(vehicle, args.speed_kmh, steps, &progress.study_observer())
            .map_err(speed_error)?;
        progress.inc(20);
        let t0 = Instant::now();
        let input = sections::InputInfo {
            vehicle_label: vehicle_label.to_string(),
            vehicle_hash: fnv1a_hex(vehicle_text.as_bytes()),
        };
        let computed = sections::Computed {
            differences: study::differences::Differences::of(&study)?,
            comfort: study::comfort::seat_comfort(&study)?,
            ride_limit: study::ride_limit::ride_limit_curve(vehicle, study.steps.ride_limit_s)?,
        };
        let headline = headline::Headline::of(&study, &computed.comfort, &computed.ride_limit)?;
        let built = sections::build(
            &study,
            &computed,
            &headline,
            &input,
            measured.as_ref(),
            &progress,
        )?;
        let t_pages = t0.elapsed().as_secs_f64();

        progress.stage("writing files");
        let csv: Vec<(String, String)> = built
            .tables
            .iter()
            .map(|t| (format!("tables/{}.csv", t.id), t.to_csv()))
            .collect();
        let mut parquet = Vec::new();
        if args.format == crate::columnar::Format::Parquet {
            let settings = serde_json::to_string(&TableSettings {
                vehicle: &input.vehicle_label,
                vehicle_fnv1a64: &input.vehicle_hash,
                speed_kmh: args.speed_kmh,
            })?;
            for (name, text) in &csv {
                let stem = name.strip_suffix(".csv").unwrap_or(name);
                parquet.push((
                    format!("{stem}.parquet"),
                    crate::columnar::csv_to_parquet(text.as_bytes(), &settings)?,
                ));
            }
        }
        let mut files: Vec<(&str, &[u8])> = csv
            .iter()
            .map(|(n, c)| (n.as_str(), c.as_bytes()))
            .chain(parquet.iter().map(|(n, b)| (n.as_str(), b.as_slice())))
            .collect();
        files.push(("report.html", built.html.as_bytes()));
        out.write_all(&files)?;
        let summary = Summary::new(
            vehicle,
            &study,
            &built,
            summary::Inputs {
                headline: &headline,
                vehicle_text,
                vehicle_label,
                measured: measured.as_ref(),
                pages_s: t_pages,
                elapsed_s: t_start.elapsed().as_secs_f64(),
            },
        )?;
        out.write("summary.json", pretty_json(&summary)?.as_bytes())?;
        let kept = out.finish()?;
        progress.inc(20);
        progress.finish();
        for k in &kept {
            eprintln!("warning: {k}");
        }
        outln!(
            "wrote report.html ({} sections, {} tables, {} figures), tables/*.csv{} and summary.json in {} ({:.2} s)",
            built.section_count,
            built.tables.len(),
            built.figure_count,
            if parquet.is_empty() {
                ""
            } else {
                ", tables/*.parquet"
            },
            out.path().display(),
            t_start.elapsed().as_secs_f64()
        );
        Ok(())
    })();
    progress.finish();
    result
}

/// A speed the study refuses, as the `--speed-kmh` usage error.
fn speed_error(e: study::StudyError) -> anyhow::Error {
    match e {
        study::StudyError::Speed { speed_kmh } => {
            crate::usage::UsageError(format!("--speed-kmh {speed_kmh}: must be positive")).into()
        }
        other => other.into(),
    }
}
