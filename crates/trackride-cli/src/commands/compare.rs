//! `trackride compare --measured DIR`: a measurement set against the
//! simulation of the same test — per-channel peak-to-peak and RMS (the
//! layout of the paper's Tables 7–10), transmissibility (Tables 11–12) and
//! road loads, after alignment.

use std::path::PathBuf;

use anyhow::Result;
use clap::Args;
use serde_json::{Value, json};
use trackride::measured::{Alignment, Comparison, MeasurementSet};
use trackride::study::measured::load_and_compare;

use super::print_json;
use crate::render::comparison::{summary_lines, tables};

#[derive(Args, Debug)]
pub struct CompareArgs {
    /// Measurement-set folder: manifest.toml and the CSV files it names
    /// (the vehicle comes from the manifest; --vehicle is not used).
    #[arg(long, value_name = "DIR")]
    pub measured: PathBuf,
    /// Print JSON instead of tables.
    #[arg(long)]
    pub json: bool,
}

fn json_of(set: &MeasurementSet, c: &Comparison) -> Value {
    json!({
        "manifest": set.manifest_file,
        "synthetic": set.synthetic,
        "description": set.description,
        "vehicle": {"name": set.vehicle.name, "file": set.vehicle_label},
        "course": set.course.name,
        "speed_kmh": set.speed_kmh,
        "solver": c.response.solver.name(),
        "sample_rate_hz": c.fs_hz,
        "conditioning": {
            "resampling": "linear interpolation",
            "remove_mean": c.remove_mean,
            "band_pass_hz": c.band_pass_hz.map(|(a, b)| vec![a, b]),
            "band_pass": "Butterworth 2nd-order high-pass + 2nd-order low-pass, forward and backward (zero phase)",
            "resampled_nonuniform": c.resampled_nonuniform,
        },
        "alignment": {
            "method": match set.alignment { Alignment::CrossCorrelation { .. } => "xcorr", Alignment::Offset { .. } => "offset" },
            "lag_s": c.lag.lag_s,
            "lag_samples": c.lag.lag_samples,
            "subsample": c.lag.subsample,
            "channel": c.lag.correlated.as_ref().map(|(n, _)| n.clone()),
            "peak_coefficient": c.lag.correlated.as_ref().map(|(_, r)| *r),
            "warning": c.lag.suspect,
            "convention": "measured time = simulated time + lag",
        },
        "window_s": [c.window.start_s, c.window.end_s],
        "window_samples": c.time_s.len(),
        "channels": c.channels.iter().map(|ch| {
            // Values in the display unit (an angular rate in deg/s); ratios,
            // gains and correlations have none.
            let s = ch.kind.display_scale();
            let (m, sim) = (ch.measured_stats.scaled(s), ch.simulated_stats.scaled(s));
            json!({
            "name": ch.name,
            "location": ch.location,
            "unit": ch.kind.display_unit(),
            "file_unit": ch.file_unit,
            "measured": {"peak_to_peak": m.peak_to_peak, "rms": m.rms, "dominant_hz": ch.measured_dominant_hz},
            "simulated": {"peak_to_peak": sim.peak_to_peak, "rms": sim.rms, "dominant_hz": ch.simulated_dominant_hz},
            "pp_ratio_sim_over_meas": ch.pp_ratio(),
            "pp_error_pct": ch.pp_error_pct(),
            "rms_ratio_sim_over_meas": ch.rms_ratio(),
            "rms_error_pct": ch.rms_error_pct(),
            "gain_meas_over_sim": ch.gain,
            "correlation": ch.correlation,
            "psd_resolution_hz": ch.measured_psd.resolution_hz,
            "measured_flat": ch.measured_flat,
            "simulated_flat": ch.simulated_flat,
        })}).collect::<Vec<_>>(),
        "transmissibility": c.transmissibility.iter().map(|t| json!({
            "path": t.label,
            "input": t.input,
            "output": t.output,
            "measured_pp_ratio": t.measured_pp_ratio,
            "simulated_pp_ratio": t.simulated_pp_ratio,
            "frequency_hz": t.frequency_hz,
            "measured_h1": t.measured_h1,
            "measured_coherence": t.measured_coherence,
            "simulated_h1": t.simulated_h1,
            "simulated_coherence": t.simulated_coherence,
            "model_frf": t.model_frf,
        })).collect::<Vec<_>>(),
        "road_loads": c.loads.iter().map(|l| json!({
            "name": l.name,
            "location": l.location,
            "from_strain": l.from_strain,
            "measured_max_ue": l.measured_max_ue,
            "measured_max_n": l.measured_max_n,
            "simulated_max_n": l.simulated_max_n,
            "measured_pp_n": l.measured_pp_n,
            "simulated_pp_n": l.simulated_pp_n,
        })).collect::<Vec<_>>(),
        "warnings": c.warnings,
    })
}

pub fn run(a: &CompareArgs) -> Result<()> {
    let (set, c) = load_and_compare(&a.measured)?;
    if a.json {
        return print_json(&json_of(&set, &c));
    }
    for line in summary_lines(&set, &c) {
        outln!("{line}");
    }
    for t in tables(&c) {
        outln!();
        out!("{}", t.render());
    }
    for w in &c.warnings {
        eprintln!("warning: {w}");
    }
    Ok(())
}
