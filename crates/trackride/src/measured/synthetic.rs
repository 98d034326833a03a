//! SYNTHETIC measurement sets made from a trackride simulation with a known
//! time offset, per-channel gain error, added noise and another sample
//! rate: the ground truth for the alignment and comparison tests, and the
//! generator of `examples/measured-bmp2-synthetic/`.
//!
//! Channel `c` of the record at record time `t_k = k / f_rec` is
//!
//! `m_c(t_k) = g_c s_c(t_k − L) / u_c + n_c(t_k)`,
//!
//! with `s_c` the simulated channel (linear interpolation of the 1 kHz
//! run), `L` the lag (record time − simulation time), `g_c` the gain error,
//! `u_c` the file unit's factor to the model unit, and `n_c` Gaussian white
//! noise (SplitMix64 + Box–Muller, seeded) of standard deviation
//! `noise_fraction · σ(s_c) / u_c`. A strain channel is the simulated
//! suspension force (static load included) divided by the calibration.

use std::fmt::Write as _;

use crate::dsp;
use crate::loads::StrainCalibration;
use crate::model::Model;
use crate::sim::{self, Response, RunSettings, Solver};
use crate::terrain::Course;
use crate::terrain::rng::SplitMix64;
use crate::units::kmh_to_mps;
use crate::vehicle::Vehicle;

use super::compare::MeasuredError;
use super::unit::Unit;

/// One synthetic channel.
#[derive(Clone, Debug, PartialEq)]
pub struct SyntheticChannel {
    /// Manifest name.
    pub name: &'static str,
    /// Model channel.
    pub location: &'static str,
    /// Unit written to the file.
    pub unit: Unit,
    /// Gain error `g_c`.
    pub gain: f64,
    /// File (channels sharing a file share its rows).
    pub file: &'static str,
}

/// What to make.
#[derive(Clone, Debug, PartialEq)]
pub struct SyntheticSpec {
    /// Embedded course name.
    pub course: &'static str,
    /// Speed, km/h.
    pub speed_kmh: f64,
    /// Lag `L`: record time − simulation time, s.
    pub lag_s: f64,
    /// Record sample rate, Hz.
    pub fs_hz: f64,
    /// Record length, s.
    pub duration_s: f64,
    /// Noise standard deviation as a fraction of each channel's own.
    pub noise_fraction: f64,
    /// Noise seed.
    pub seed: u64,
    /// Strain calibration `(load N, strain µm/m)` for strain channels.
    pub calibration: (f64, f64),
    /// Files whose rows carry a `time_s` column (the others give `sample_rate_hz`).
    pub timed_files: Vec<&'static str>,
    /// Channels.
    pub channels: Vec<SyntheticChannel>,
}

impl SyntheticSpec {
    /// The example set: BMP-II on `apg-bumps` at 15 km/h, 20 s at 200 Hz
    /// starting 6.4321 s into the run (lag −6.4321 s), gains 0.97–1.05, noise
    /// 5 % of each channel's standard deviation.
    pub fn example() -> Self {
        let ch = |name, location, unit, gain, file| SyntheticChannel {
            name,
            location,
            unit,
            gain,
            file,
        };
        Self {
            course: "apg-bumps",
            speed_kmh: 15.0,
            lag_s: -6.4321,
            fs_hz: 200.0,
            duration_s: 20.0,
            noise_fraction: 0.05,
            seed: 2018,
            calibration: (14_028.0, 48.32),
            timed_files: vec!["accelerations.csv"],
            channels: vec![
                ch(
                    "hull_cg",
                    "accel_hull_cg",
                    Unit::G,
                    1.05,
                    "accelerations.csv",
                ),
                ch(
                    "hull_station1",
                    "accel_hull_L1",
                    Unit::MetrePerSecond2,
                    0.97,
                    "accelerations.csv",
                ),
                ch(
                    "seat",
                    "accel_seat",
                    Unit::MetrePerSecond2,
                    1.02,
                    "accelerations.csv",
                ),
                ch(
                    "pitch_gyro",
                    "pitch_rate",
                    Unit::RadianPerSecond,
                    1.04,
                    "gyro_strain.csv",
                ),
                ch(
                    "strain_station4",
                    "susp_force_L4",
                    Unit::Microstrain,
                    0.98,
                    "gyro_strain.csv",
                ),
            ],
        }
    }
}

/// A made set: `(file name, contents)` for `manifest.toml` and each CSV.
pub type SyntheticFiles = Vec<(String, String)>;

/// Named columns of one CSV file.
type FileColumns<'a> = (&'a str, Vec<(&'a str, Vec<f64>)>);

/// Standard normal deviates by Box–Muller from SplitMix64.
fn gaussian(rng: &mut SplitMix64) -> f64 {
    let u1 = rng.next_f64().max(1e-300);
    let u2 = rng.next_f64();
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

/// Make the set described by `spec` for `vehicle` (written `bmp2` in the
/// manifest when `vehicle_ref` is `"bmp2"`).
///
/// # Errors
/// [`MeasuredError::Sim`] if the simulation fails; [`MeasuredError::Alignment`]
/// if the record would reach before the start or past the end of the run, or
/// names a channel the simulation lacks.
pub fn make(
    vehicle: &Vehicle,
    vehicle_ref: &str,
    spec: &SyntheticSpec,
) -> Result<SyntheticFiles, MeasuredError> {
    let course = Course::builtin(spec.course)
        .ok_or_else(|| MeasuredError::Alignment(format!("no embedded course `{}`", spec.course)))?;
    let dt = 1e-3;
    let t_first = -spec.lag_s;
    let t_last = spec.duration_s - spec.lag_s;
    if t_first < 0.0 {
        return Err(MeasuredError::Alignment(
            "the record would start before the simulation".into(),
        ));
    }
    let settings = RunSettings {
        speed_mps: kmh_to_mps(spec.speed_kmh),
        duration_s: t_last + 1.0,
        dt_s: dt,
        solver: Solver::Linear,
    };
    let model = Model::from_vehicle(vehicle);
    let response = sim::simulate(vehicle, &model, &course, &settings, &mut |_| {})?;
    let cal = StrainCalibration::new(spec.calibration.0, spec.calibration.1)
        .map_err(|e| MeasuredError::Alignment(e.to_string()))?;
    let n = (spec.duration_s * spec.fs_hz).round() as usize + 1;
    let files = sample_channels(spec, &response, &cal, t_first, n)?;
    let mut out: SyntheticFiles = vec![("manifest.toml".into(), manifest(vehicle_ref, spec))];
    for (file, cols) in files {
        out.push((file.to_string(), csv(spec, file, &cols, n)));
    }
    Ok(out)
}

/// Every channel of `spec` sampled from `response` at `spec.fs_hz` from
/// `t_first` (`n` samples), with its gain and noise, in its file unit;
/// grouped by file.
///
/// # Errors
/// [`MeasuredError::Alignment`] for a channel the simulation lacks or a
/// record outside the run.
fn sample_channels<'a>(
    spec: &'a SyntheticSpec,
    response: &Response,
    cal: &StrainCalibration,
    t_first: f64,
    n: usize,
) -> Result<Vec<FileColumns<'a>>, MeasuredError> {
    let mut rng = SplitMix64::new(spec.seed);
    let mut files: Vec<FileColumns<'_>> = Vec::new();
    for c in &spec.channels {
        let s = response.channel(c.location).ok_or_else(|| {
            MeasuredError::Alignment(format!("no simulated channel `{}`", c.location))
        })?;
        let to_file = |v: f64| match c.unit.factor_to_model() {
            Some(f) => v / f,
            None => v / cal.n_per_ue(),
        };
        let sampled = dsp::resample_linear(&response.time_s, &s.data, t_first, 1.0 / spec.fs_hz, n)
            .map_err(|e| MeasuredError::Alignment(e.to_string()))?;
        let clean: Vec<f64> = sampled.iter().map(|v| c.gain * v.unwrap_or(0.0)).collect();
        let sigma = dsp::stats(&clean).map_or(0.0, |st| st.std_dev) * spec.noise_fraction;
        let values: Vec<f64> = clean
            .iter()
            .map(|v| to_file(v + sigma * gaussian(&mut rng)))
            .collect();
        match files.iter_mut().find(|(f, _)| *f == c.file) {
            Some((_, cols)) => cols.push((c.name, values)),
            None => files.push((c.file, vec![(c.name, values)])),
        }
    }
    Ok(files)
}

/// The manifest of the set.
fn manifest(vehicle_ref: &str, spec: &SyntheticSpec) -> String {
    let mut manifest = String::new();
    let _ = writeln!(
        manifest,
        "# SYNTHETIC measurement set: made by trackride from its own simulation, NOT measured on a vehicle."
    );
    let _ = writeln!(
        manifest,
        "# Regenerate: cargo run --release -p trackride-cli --example make_synthetic_measurements"
    );
    let _ = writeln!(
        manifest,
        "description = \"SYNTHETIC: BMP-II linear model on {} at {} km/h, record lag {} s (record time - simulation time), gains {}, Gaussian noise {} % of each channel's standard deviation, {} Hz\"",
        spec.course,
        spec.speed_kmh,
        spec.lag_s,
        spec.channels
            .iter()
            .map(|c| format!("{} {}", c.name, c.gain))
            .collect::<Vec<_>>()
            .join(", "),
        100.0 * spec.noise_fraction,
        spec.fs_hz
    );
    let _ = writeln!(manifest, "synthetic = true\n");
    let _ = writeln!(
        manifest,
        "[conditions]\nvehicle = \"{vehicle_ref}\"\ncourse = \"{}\"\nspeed_kmh = {:?}",
        spec.course, spec.speed_kmh
    );
    let _ = writeln!(
        manifest,
        "strain_calibration = \"{}@{}\"\n",
        spec.calibration.0, spec.calibration.1
    );
    let _ = writeln!(manifest, "[simulation]\ndt_s = 0.001\n");
    let _ = writeln!(
        manifest,
        "[alignment]\nmethod = \"xcorr\"\nchannel = \"{}\"\nmax_lag_s = 10.0\nsubsample = true\n",
        spec.channels.first().map_or("", |c| c.name)
    );
    let _ = writeln!(manifest, "[conditioning]\nremove_mean = true\n");
    for c in &spec.channels {
        let _ = writeln!(
            manifest,
            "[[channels]]\nname = \"{}\"\nfile = \"{}\"\ncolumn = \"{}\"\nunit = \"{}\"\nlocation = \"{}\"",
            c.name,
            c.file,
            c.name,
            c.unit.name(),
            c.location
        );
        if spec.timed_files.contains(&c.file) {
            let _ = writeln!(manifest, "time_column = \"time_s\"\n");
        } else {
            let _ = writeln!(manifest, "sample_rate_hz = {:?}\n", spec.fs_hz);
        }
    }
    manifest
}

/// One CSV file: the SYNTHETIC comment, a header, `n` rows (with a time
/// column when the file is in `spec.timed_files`).
fn csv(spec: &SyntheticSpec, file: &str, cols: &[(&str, Vec<f64>)], n: usize) -> String {
    let timed = spec.timed_files.contains(&file);
    let mut csv = String::new();
    let _ = writeln!(
        csv,
        "# SYNTHETIC data made by trackride (see README.md); not a measurement"
    );
    let mut header: Vec<&str> = Vec::new();
    if timed {
        header.push("time_s");
    }
    header.extend(cols.iter().map(|(n, _)| *n));
    let _ = writeln!(csv, "{}", header.join(","));
    for k in 0..n {
        let mut row: Vec<String> = Vec::with_capacity(header.len());
        if timed {
            row.push(format!("{:.3}", k as f64 / spec.fs_hz));
        }
        for (_, v) in cols {
            row.push(format!("{:.6}", v[k]));
        }
        let _ = writeln!(csv, "{}", row.join(","));
    }
    csv
}
