//! `trackride compare --measured DIR`: a measurement set against the
//! simulation of the same test — per-channel peak-to-peak and RMS (the
//! layout of the paper's Tables 7–10), transmissibility (Tables 11–12) and
//! road loads, after alignment.

use std::path::PathBuf;

use anyhow::Result;
use clap::Args;
use serde::Serialize;
use trackride::measured::{
    Alignment, ChannelComparison, Comparison, LoadComparison, MeasurementSet, PathTransmissibility,
};
use trackride::study::measured::load_and_compare;

use super::print_json;
use crate::render::comparison::{summary_lines, tables};

#[derive(Args, Debug)]
pub struct CompareArgs {
    /// Measurement-set folder: manifest.toml and the CSV files it names
    /// (the vehicle comes from the manifest).
    #[arg(long, value_name = "DIR")]
    pub measured: PathBuf,
    /// Print JSON instead of tables.
    #[arg(long)]
    pub json: bool,
}

/// `trackride compare --json` (keys print in alphabetical order, see [`print_json`]).
#[derive(Serialize)]
struct CompareJson<'a> {
    manifest: &'a str,
    synthetic: bool,
    description: &'a str,
    vehicle: VehicleJson<'a>,
    course: &'a str,
    speed_kmh: f64,
    solver: &'static str,
    /// The common rate of both records, Hz.
    sample_rate_hz: f64,
    conditioning: ConditioningJson<'a>,
    alignment: AlignmentJson<'a>,
    /// Comparison window `[start, end]`, s.
    window_s: [f64; 2],
    window_samples: usize,
    channels: Vec<ChannelJson<'a>>,
    transmissibility: Vec<TransmissibilityJson<'a>>,
    road_loads: Vec<LoadJson<'a>>,
    warnings: &'a [String],
}

/// The set's vehicle.
#[derive(Serialize)]
struct VehicleJson<'a> {
    name: &'a str,
    file: &'a str,
}

/// How both records were conditioned before the comparison.
#[derive(Serialize)]
struct ConditioningJson<'a> {
    resampling: &'static str,
    remove_mean: bool,
    /// `[high-pass, low-pass]` corners, Hz.
    band_pass_hz: Option<[f64; 2]>,
    band_pass: &'static str,
    /// The records resampled from a non-uniform time column.
    resampled_nonuniform: &'a [String],
}

/// The lag between the records.
#[derive(Serialize)]
struct AlignmentJson<'a> {
    /// `xcorr` or `offset`.
    method: &'static str,
    lag_s: f64,
    lag_samples: f64,
    subsample: bool,
    /// The cross-correlated channel and its normalised peak.
    channel: Option<&'a str>,
    peak_coefficient: Option<f64>,
    /// Why the lag is doubtful, if it is.
    warning: Option<&'a str>,
    convention: &'static str,
}

/// Peak-to-peak, RMS and dominant frequency of one record, display unit.
#[derive(Serialize)]
struct RecordJson {
    peak_to_peak: f64,
    rms: f64,
    dominant_hz: f64,
}

/// One channel, measured against simulated.
#[derive(Serialize)]
struct ChannelJson<'a> {
    name: &'a str,
    location: &'a str,
    /// Display unit of `measured` and `simulated` (an angular rate in deg/s).
    unit: &'static str,
    file_unit: &'static str,
    measured: RecordJson,
    simulated: RecordJson,
    pp_ratio_sim_over_meas: f64,
    pp_error_pct: f64,
    rms_ratio_sim_over_meas: f64,
    rms_error_pct: f64,
    gain_meas_over_sim: f64,
    correlation: f64,
    psd_resolution_hz: f64,
    measured_flat: bool,
    simulated_flat: bool,
}

impl<'a> ChannelJson<'a> {
    /// Values in the display unit (an angular rate in deg/s); ratios,
    /// gains and correlations have none.
    fn of(ch: &'a ChannelComparison) -> Self {
        let s = ch.kind.display_scale();
        let (m, sim) = (ch.measured_stats.scaled(s), ch.simulated_stats.scaled(s));
        Self {
            name: &ch.name,
            location: &ch.location,
            unit: ch.kind.display_unit(),
            file_unit: ch.file_unit,
            measured: RecordJson {
                peak_to_peak: m.peak_to_peak,
                rms: m.rms,
                dominant_hz: ch.measured_dominant_hz,
            },
            simulated: RecordJson {
                peak_to_peak: sim.peak_to_peak,
                rms: sim.rms,
                dominant_hz: ch.simulated_dominant_hz,
            },
            pp_ratio_sim_over_meas: ch.pp_ratio(),
            pp_error_pct: ch.pp_error_pct(),
            rms_ratio_sim_over_meas: ch.rms_ratio(),
            rms_error_pct: ch.rms_error_pct(),
            gain_meas_over_sim: ch.gain,
            correlation: ch.correlation,
            psd_resolution_hz: ch.measured_psd.resolution_hz,
            measured_flat: ch.measured_flat,
            simulated_flat: ch.simulated_flat,
        }
    }
}

/// One transmissibility path (the engine's [`PathTransmissibility`], its
/// label as `path`).
#[derive(Serialize)]
struct TransmissibilityJson<'a> {
    path: &'a str,
    input: &'a str,
    output: &'a str,
    measured_pp_ratio: f64,
    simulated_pp_ratio: f64,
    frequency_hz: f64,
    measured_h1: f64,
    measured_coherence: f64,
    simulated_h1: f64,
    simulated_coherence: f64,
    model_frf: Option<f64>,
}

impl<'a> TransmissibilityJson<'a> {
    fn of(t: &'a PathTransmissibility) -> Self {
        Self {
            path: &t.label,
            input: &t.input,
            output: &t.output,
            measured_pp_ratio: t.measured_pp_ratio,
            simulated_pp_ratio: t.simulated_pp_ratio,
            frequency_hz: t.frequency_hz,
            measured_h1: t.measured_h1,
            measured_coherence: t.measured_coherence,
            simulated_h1: t.simulated_h1,
            simulated_coherence: t.simulated_coherence,
            model_frf: t.model_frf,
        }
    }
}

/// One road load (the engine's [`LoadComparison`]).
#[derive(Serialize)]
struct LoadJson<'a> {
    name: &'a str,
    location: &'a str,
    from_strain: bool,
    measured_max_ue: Option<f64>,
    measured_max_n: f64,
    simulated_max_n: f64,
    measured_pp_n: f64,
    simulated_pp_n: f64,
}

impl<'a> LoadJson<'a> {
    fn of(l: &'a LoadComparison) -> Self {
        Self {
            name: &l.name,
            location: &l.location,
            from_strain: l.from_strain,
            measured_max_ue: l.measured_max_ue,
            measured_max_n: l.measured_max_n,
            simulated_max_n: l.simulated_max_n,
            measured_pp_n: l.measured_pp_n,
            simulated_pp_n: l.simulated_pp_n,
        }
    }
}

fn json_of<'a>(set: &'a MeasurementSet, c: &'a Comparison) -> CompareJson<'a> {
    CompareJson {
        manifest: &set.manifest_file,
        synthetic: set.synthetic,
        description: &set.description,
        vehicle: VehicleJson {
            name: &set.vehicle.name,
            file: &set.vehicle_label,
        },
        course: &set.course.name,
        speed_kmh: set.speed_kmh,
        solver: c.response.solver.name(),
        sample_rate_hz: c.fs_hz,
        conditioning: ConditioningJson {
            resampling: "linear interpolation",
            remove_mean: c.remove_mean,
            band_pass_hz: c.band_pass_hz.map(|(a, b)| [a, b]),
            band_pass: "Butterworth 2nd-order high-pass + 2nd-order low-pass, forward and backward (zero phase)",
            resampled_nonuniform: &c.resampled_nonuniform,
        },
        alignment: AlignmentJson {
            method: match set.alignment {
                Alignment::CrossCorrelation { .. } => "xcorr",
                Alignment::Offset { .. } => "offset",
            },
            lag_s: c.lag.lag_s,
            lag_samples: c.lag.lag_samples,
            subsample: c.lag.subsample,
            channel: c.lag.correlated.as_ref().map(|(n, _)| n.as_str()),
            peak_coefficient: c.lag.correlated.as_ref().map(|(_, r)| *r),
            warning: c.lag.suspect.as_deref(),
            convention: "measured time = simulated time + lag",
        },
        window_s: [c.window.start_s, c.window.end_s],
        window_samples: c.time_s.len(),
        channels: c.channels.iter().map(ChannelJson::of).collect(),
        transmissibility: c
            .transmissibility
            .iter()
            .map(TransmissibilityJson::of)
            .collect(),
        road_loads: c.loads.iter().map(LoadJson::of).collect(),
        warnings: &c.warnings,
    }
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
