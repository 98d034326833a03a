//! `trackride loads`: road loads into the hull — simulated, Eq. 10, strain calibration.

use std::path::PathBuf;

use anyhow::Result;
use clap::Args;
use serde_json::json;
use trackride::loads::{Eq10, StrainCalibration};
use trackride::metrics::{self, Window};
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

pub fn run(v: &Vehicle, a: &LoadsArgs) -> Result<()> {
    let cal = match &a.calibrate {
        Some(s) => parse_calibration(s)?,
        None => StrainCalibration::new(paper::STRAIN_CALIBRATION.0, paper::STRAIN_CALIBRATION.1)?,
    };
    let strain = match &a.strain {
        Some(p) => {
            let text = trackride::input::read_text(p, trackride::input::FileKind::Csv)?;
            let col =
                trackride::input::csv_column(&text, &p.display().to_string(), a.column.as_deref())?;
            let load = cal.convert(&col.values)?;
            Some((p.clone(), col, load))
        }
        None => None,
    };
    let loaded = load_course(&a.run.course)?;
    let model = Model::from_vehicle(v);
    let settings = a.run.checked_settings(&model)?;
    a.run
        .check_memory(trackride::sim::available_channels(v).len(), 0, false)?;
    let response = run_with_progress(v, &model, &loaded.course, &settings)?;
    let window = Window::default_for(&response);
    let m = metrics::channel_metrics(&response, window)?;
    let get = |n: &str| m.iter().find(|c| c.name == n).expect("channel exists");
    // Eq. 10 on the course's sine, or the paper's 0.1 m / 7 m.
    let (amp, lambda, from_course) = match &loaded.course.surface {
        Surface::Sine(s) => (s.amplitude_m, s.wavelength_m, true),
        _ => (0.1, 7.0, false),
    };
    let eq10 = Eq10::new(v, amp, settings.speed_mps, lambda)?;
    let station_rows: Vec<_> = v
        .stations
        .iter()
        .map(|s| {
            let f = get(&format!("susp_force_{}", s.name));
            let st = f.stats;
            let static_n = response
                .channel(&format!("susp_force_{}", s.name))
                .map_or(0.0, |c| c.data[0]);
            (s.name.clone(), static_n, st.max, st.min, st.std_dev)
        })
        .collect();
    let hull_dyn = get("hull_force_dyn").stats;
    let hull_tot = get("hull_force_total").stats;
    if a.json {
        return print_json(&json!({
            "vehicle": v.name,
            "course": loaded.course.name,
            "speed_kmh": a.run.speed_kmh,
            "solver": response.solver.name(),
            "window": {"start_s": window.start_s, "end_s": window.end_s},
            "stations": station_rows.iter().map(|(n, s0, mx, mn, sd)| json!({
                "name": n, "static_n": s0, "max_n": mx, "min_n": mn, "dynamic_rms_n": sd,
            })).collect::<Vec<_>>(),
            "hull_force_dyn": {"max_abs_n": hull_dyn.max_abs, "rms_n": hull_dyn.rms, "peak_to_peak_n": hull_dyn.peak_to_peak},
            "hull_force_total": {"max_n": hull_tot.max, "min_n": hull_tot.min},
            "eq10": {
                "amplitude_m": amp, "wavelength_m": lambda, "omega_rad_per_s": eq10.omega_rad_per_s,
                "corrected_n": eq10.corrected_n(), "as_printed_n": eq10.as_printed_n(), "paper_printed_n": paper::EQ10_PRINTED_N,
            },
            "strain_calibration": {
                "load_n": cal.load_n, "strain_ue": cal.strain_ue, "n_per_ue": cal.n_per_ue(),
                "paper_example_92ue_n": cal.load_for(92.0),
            },
            "strain_record": strain.as_ref().map(|(p, col, load)| json!({
                "file": p.display().to_string(), "column": col.name,
                "peak_strain_ue": col.values.iter().cloned().fold(f64::MIN, f64::max),
                "peak_load_n": load.iter().cloned().fold(f64::MIN, f64::max),
                "min_load_n": load.iter().cloned().fold(f64::MAX, f64::min),
            })),
        }));
    }
    outln!(
        "Road loads of {} over {} at {} km/h ({} solver), window {:.2}–{:.2} s\n",
        v.name,
        loaded.course.name,
        a.run.speed_kmh,
        response.solver.name(),
        window.start_s,
        window.end_s
    );
    let mut t = Table::new(
        &[
            "station",
            "static N",
            "max N",
            "min N",
            "dynamic RMS N",
            "max / static",
        ],
        &[
            Align::Left,
            Align::Right,
            Align::Right,
            Align::Right,
            Align::Right,
            Align::Right,
        ],
    );
    for (n, s0, mx, mn, sd) in &station_rows {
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
    outln!(
        "\ntotal suspension force into the hull: static {} N, range {} … {} N; dynamic part peak |F| {} N, RMS {} N",
        grouped(
            response
                .channel("hull_force_total")
                .map_or(0.0, |c| c.data[0]),
            0
        ),
        grouped(hull_tot.min, 0),
        grouped(hull_tot.max, 0),
        grouped(hull_dyn.max_abs, 0),
        grouped(hull_dyn.rms, 0)
    );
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
    if let Some((p, col, load)) = &strain {
        let peak_e = col.values.iter().cloned().fold(f64::MIN, f64::max);
        let peak = load.iter().cloned().fold(f64::MIN, f64::max);
        outln!(
            "strain record {} column `{}`: {} samples, peak {:.2} µm/m → peak load {} N",
            p.display(),
            col.name,
            col.values.len(),
            peak_e,
            grouped(peak, 0)
        );
    }
    Ok(())
}
