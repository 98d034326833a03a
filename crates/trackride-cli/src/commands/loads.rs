//! `trackride loads`: road loads into the hull — simulated, Eq. 10, strain calibration.

use std::path::{Path, PathBuf};

use anyhow::Result;
use clap::Args;
use serde::Serialize;
use trackride::dsp::SignalStats as Stats;
use trackride::input::{CsvColumn, InputError};
use trackride::loads::{Eq10, LoadsError, StrainCalibration};
use trackride::metrics::{self, Window};
use trackride::sim::Response;
use trackride::terrain::Surface;
use trackride::{Model, Vehicle, paper};

use super::{UsageError, grouped, pct, print_json};
use crate::simulation::{RunArgs, load_course, run_with_progress};
use crate::table::{Align, Table};

#[derive(Args, Debug)]
pub struct LoadsArgs {
    #[command(flatten)]
    pub run: RunArgs,
    /// A strain record (CSV with a header; optional time column) to convert to load.
    #[arg(long, value_name = "FILE.csv")]
    pub strain: Option<PathBuf>,
    /// Column of the strain record (default: the first column that is not time).
    #[arg(long, value_name = "NAME")]
    pub column: Option<String>,
    /// Calibration point LOAD_N@STRAIN_UE (default: the paper's 14028@48.32).
    #[arg(long, value_name = "LOAD_N@STRAIN_UE", allow_hyphen_values = true)]
    pub calibrate: Option<String>,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
}

fn parse_calibration(s: &str) -> Result<StrainCalibration> {
    let Some((l, e)) = s.split_once('@') else {
        usage_bail!("--calibrate {s}: expected LOAD_N@STRAIN_UE, e.g. 14028@48.32");
    };
    let load: f64 = l
        .trim()
        .parse()
        .map_err(|_| UsageError(format!("--calibrate {s}: `{l}` is not a number")))?;
    let strain: f64 = e
        .trim()
        .parse()
        .map_err(|_| UsageError(format!("--calibrate {s}: `{e}` is not a number")))?;
    StrainCalibration::new(load, strain)
        .map_err(|err| UsageError(format!("--calibrate {s}: {err}")).into())
}

/// `trackride loads --json` (keys print in alphabetical order, see [`print_json`]).
#[derive(Serialize)]
struct LoadsJson<'a> {
    vehicle: &'a str,
    course: &'a str,
    speed_kmh: f64,
    solver: &'static str,
    window: Window,
    stations: Vec<StationLoadJson<'a>>,
    hull_force_dyn: HullDynJson,
    hull_force_total: HullTotalJson,
    eq10: Eq10Json,
    strain_calibration: CalibrationJson,
    strain_record: Option<StrainRecordJson<'a>>,
}

/// A station's suspension force over the window, N.
#[derive(Serialize)]
struct StationLoadJson<'a> {
    name: &'a str,
    static_n: f64,
    max_n: f64,
    min_n: f64,
    dynamic_rms_n: f64,
}

/// The dynamic hull force, N.
#[derive(Serialize)]
struct HullDynJson {
    max_abs_n: f64,
    rms_n: f64,
    peak_to_peak_n: f64,
}

/// The total hull force, N.
#[derive(Serialize)]
struct HullTotalJson {
    max_n: f64,
    min_n: f64,
}

/// Eq. 10 on the course's sine.
#[derive(Serialize)]
struct Eq10Json {
    amplitude_m: f64,
    wavelength_m: f64,
    omega_rad_per_s: f64,
    corrected_n: f64,
    as_printed_n: f64,
    paper_printed_n: f64,
}

/// The strain-gauge calibration.
#[derive(Serialize)]
struct CalibrationJson {
    load_n: f64,
    strain_ue: f64,
    n_per_ue: f64,
    paper_example_92ue_n: f64,
}

/// A strain record's extremes.
#[derive(Serialize)]
struct StrainRecordJson<'a> {
    file: String,
    column: &'a str,
    peak_strain_ue: f64,
    peak_load_n: f64,
    min_load_n: f64,
}

/// A strain record converted to load.
struct StrainRecord {
    path: PathBuf,
    column: CsvColumn,
    load_n: Vec<f64>,
}

/// Read `--strain` and convert it with `cal`; a sample the conversion
/// refuses is named by file, line and column.
fn read_strain(path: &Path, column: Option<&str>, cal: &StrainCalibration) -> Result<StrainRecord> {
    let text = trackride::input::read_text(path, trackride::input::FileKind::Csv)?;
    let file = path.display().to_string();
    let col = trackride::input::csv_column(&text, &file, column)?;
    let load_n = cal.convert(&col.values).map_err(|e| {
        let index = match e {
            LoadsError::NonFinite { index, .. } | LoadsError::StrainOutOfRange { index, .. } => {
                index
            }
            _ => 0,
        };
        anyhow::Error::from(InputError::Invalid {
            file: file.clone(),
            path: format!("column `{}`", col.name),
            line: col.lines.get(index).copied().unwrap_or(1),
            column: 1,
            reason: e.to_string(),
        })
    })?;
    Ok(StrainRecord {
        path: path.to_path_buf(),
        column: col,
        load_n,
    })
}

/// One station's suspension force: name, static, max, min and dynamic RMS, N.
type StationRow = (String, f64, f64, f64, f64);

/// Everything `loads` reports.
struct Loads<'a> {
    vehicle: &'a Vehicle,
    course: &'a str,
    speed_kmh: f64,
    response: &'a Response,
    window: Window,
    stations: Vec<StationRow>,
    hull_dyn: Stats,
    hull_tot: Stats,
    eq10: Eq10,
    /// Eq. 10's amplitude and wavelength, m, and whether they are the course's.
    sine: (f64, f64, bool),
    cal: StrainCalibration,
    strain: Option<StrainRecord>,
}

pub fn run(v: &Vehicle, a: &LoadsArgs) -> Result<()> {
    let cal = match &a.calibrate {
        Some(s) => parse_calibration(s)?,
        None => StrainCalibration::new(paper::STRAIN_CALIBRATION.0, paper::STRAIN_CALIBRATION.1)?,
    };
    let strain = a
        .strain
        .as_deref()
        .map(|p| read_strain(p, a.column.as_deref(), &cal))
        .transpose()?;
    let loaded = load_course(&a.run.road.course)?;
    let model = Model::from_vehicle(v);
    let settings = a.run.checked_settings(&model)?;
    a.run
        .check_memory(trackride::sim::available_channels(v).len(), 0, false)?;
    // Eq. 10 on the course's sine, or the paper's 0.1 m / 7 m.
    let sine = match &loaded.course.surface {
        Surface::Sine(s) => (s.amplitude_m, s.wavelength_m, true),
        _ => (0.1, 7.0, false),
    };
    let eq10 = Eq10::new(v, sine.0, settings.speed_mps, sine.1)?;
    let response = run_with_progress(v, &model, &loaded.course, &settings)?;
    let window = Window::default_for(&response);
    let m = metrics::channel_metrics(&response, window)?;
    let get = |n: &str| {
        m.iter()
            .find(|c| c.name == n)
            .map(|c| c.stats)
            .ok_or_else(|| anyhow::anyhow!("the run has no channel {n}"))
    };
    let mut stations = Vec::new();
    for s in &v.stations {
        let name = format!("susp_force_{}", s.name);
        let st = get(&name)?;
        let static_n = response.channel(&name).map_or(0.0, |c| c.data[0]);
        stations.push((s.name.clone(), static_n, st.max, st.min, st.std_dev));
    }
    let loads = Loads {
        vehicle: v,
        course: &loaded.course.name,
        speed_kmh: a.run.road.speed_kmh,
        response: &response,
        window,
        stations,
        hull_dyn: get("hull_force_dyn")?,
        hull_tot: get("hull_force_total")?,
        eq10,
        sine,
        cal,
        strain,
    };
    if a.json {
        return print_json(&loads.to_json());
    }
    loads.print();
    Ok(())
}

impl Loads<'_> {
    fn to_json(&self) -> LoadsJson<'_> {
        let (amplitude_m, wavelength_m, _) = self.sine;
        let (eq10, cal, hull_dyn, hull_tot) =
            (&self.eq10, &self.cal, &self.hull_dyn, &self.hull_tot);
        LoadsJson {
            vehicle: &self.vehicle.name,
            course: self.course,
            speed_kmh: self.speed_kmh,
            solver: self.response.solver.name(),
            window: self.window,
            stations: self
                .stations
                .iter()
                .map(
                    |(name, static_n, max_n, min_n, dynamic_rms_n)| StationLoadJson {
                        name,
                        static_n: *static_n,
                        max_n: *max_n,
                        min_n: *min_n,
                        dynamic_rms_n: *dynamic_rms_n,
                    },
                )
                .collect(),
            hull_force_dyn: HullDynJson {
                max_abs_n: hull_dyn.max_abs,
                rms_n: hull_dyn.rms,
                peak_to_peak_n: hull_dyn.peak_to_peak,
            },
            hull_force_total: HullTotalJson {
                max_n: hull_tot.max,
                min_n: hull_tot.min,
            },
            eq10: Eq10Json {
                amplitude_m,
                wavelength_m,
                omega_rad_per_s: eq10.omega_rad_per_s,
                corrected_n: eq10.corrected_n(),
                as_printed_n: eq10.as_printed_n(),
                paper_printed_n: paper::EQ10_PRINTED_N,
            },
            strain_calibration: CalibrationJson {
                load_n: cal.load_n,
                strain_ue: cal.strain_ue,
                n_per_ue: cal.n_per_ue(),
                paper_example_92ue_n: cal.load_for(92.0),
            },
            strain_record: self.strain.as_ref().map(|r| StrainRecordJson {
                file: r.path.display().to_string(),
                column: &r.column.name,
                peak_strain_ue: r.column.values.iter().cloned().fold(f64::MIN, f64::max),
                peak_load_n: r.load_n.iter().cloned().fold(f64::MIN, f64::max),
                min_load_n: r.load_n.iter().cloned().fold(f64::MAX, f64::min),
            }),
        }
    }

    fn print(&self) {
        outln!(
            "Road loads of {} over {} at {} km/h ({} solver), window {:.2}–{:.2} s\n",
            self.vehicle.name,
            self.course,
            self.speed_kmh,
            self.response.solver.name(),
            self.window.start_s,
            self.window.end_s
        );
        self.print_stations();
        self.print_eq10_and_strain();
    }

    fn print_stations(&self) {
        let mut t = Table::new(
            &[
                "station",
                "static N",
                "max N",
                "min N",
                "dynamic RMS N",
                "max / static",
            ],
            &[[Align::Left].as_slice(), &[Align::Right; 5]].concat(),
        );
        for (n, s0, mx, mn, sd) in &self.stations {
            t.row(vec![
                n.clone(),
                grouped(*s0, 0),
                grouped(*mx, 0),
                grouped(*mn, 0),
                grouped(*sd, 0),
                format!("{:.2}", mx / s0),
            ]);
        }
        out!("{}", t.render());
        let (hull_tot, hull_dyn) = (&self.hull_tot, &self.hull_dyn);
        outln!(
            "\ntotal suspension force into the hull: static {} N, range {} … {} N; dynamic part peak |F| {} N, RMS {} N",
            grouped(
                self.response
                    .channel("hull_force_total")
                    .map_or(0.0, |c| c.data[0]),
                0
            ),
            grouped(hull_tot.min, 0),
            grouped(hull_tot.max, 0),
            grouped(hull_dyn.max_abs, 0),
            grouped(hull_dyn.rms, 0)
        );
    }

    fn print_eq10_and_strain(&self) {
        let (amp, lambda, from_course) = self.sine;
        let (eq10, cal) = (&self.eq10, &self.cal);
        outln!(
            "\nEq. 10, F_T = sqrt(Σk²Y² + ω²Σc²Y²), Y = {amp} m, λ = {lambda} m{}, ω = 2πv/λ = {:.4} rad/s:",
            if from_course {
                " (from the course)"
            } else {
                " (the paper's sine; this course is not a sine)"
            },
            eq10.omega_rad_per_s
        );
        outln!(
            "  corrected (Y²)          {} N",
            grouped(eq10.corrected_n(), 2)
        );
        outln!(
            "  as printed (Y, not Y²)  {} N",
            grouped(eq10.as_printed_n(), 2)
        );
        outln!(
            "  paper prints            {} N  (corrected form {})",
            grouped(paper::EQ10_PRINTED_N, 2),
            pct(eq10.corrected_n(), paper::EQ10_PRINTED_N)
        );
        outln!(
            "\nstrain calibration {} N at {} µm/m → {:.3} N per µm/m; the paper's 92 µm/m peak → {} N",
            grouped(cal.load_n, 0),
            cal.strain_ue,
            cal.n_per_ue(),
            grouped(cal.load_for(92.0), 2)
        );
        if let Some(r) = &self.strain {
            let peak_e = r.column.values.iter().cloned().fold(f64::MIN, f64::max);
            let peak = r.load_n.iter().cloned().fold(f64::MIN, f64::max);
            outln!(
                "strain record {} column `{}`: {} samples, peak {:.2} µm/m → peak load {} N",
                r.path.display(),
                r.column.name,
                r.column.values.len(),
                peak_e,
                grouped(peak, 0)
            );
        }
    }
}
