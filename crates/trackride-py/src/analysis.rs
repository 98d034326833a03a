//! Analyses beyond one run: ISO 2631 comfort of a signal, frequency
//! responses of the linear model, the ride-limiting speed, measured-data
//! comparison and calibration; and a Python dict as TOML text.

use std::path::{Path, PathBuf};

use numpy::{Complex64, PyArray1, PyReadonlyArray1};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use trackride::comfort::{self, Weighting, WeightingFilter};
use trackride::measured;
use trackride::mobility::RoughnessLevel;
use trackride::mobility::ride_limit::{self, RideLimitSettings};
use trackride::study::calibrate;
use trackride::transmissibility::{self, FrfInput, LinearOutput};
use trackride::units;

use crate::convert;
use crate::errors::{detached, input, to_py};
use crate::run::solver;
use crate::vehicle::Vehicle;

/// ISO 2631-1 evaluation of acceleration `signal` (m/s²) sampled at
/// `sample_rate_hz`: the weighted RMS `a_w`, peak, MTVV, VDV, crest factor
/// and the Annex C comfort reaction, over the whole signal.
#[pyfunction]
fn _comfort<'py>(
    py: Python<'py>,
    signal: PyReadonlyArray1<'_, f64>,
    sample_rate_hz: f64,
    weighting: &str,
) -> PyResult<Bound<'py, PyAny>> {
    let w = match weighting.to_ascii_lowercase().as_str() {
        "wk" => Weighting::Wk,
        "wd" => Weighting::Wd,
        "wf" => Weighting::Wf,
        other => {
            return Err(input(format!(
                "weighting {other:?}: expected \"wk\", \"wd\" or \"wf\""
            )));
        }
    };
    let x = signal.as_slice()?.to_vec();
    let m = detached(py, || {
        let filter = WeightingFilter::new(w, sample_rate_hz).map_err(to_py)?;
        comfort::evaluate(&x, &filter, 0..x.len()).map_err(to_py)
    })?;
    convert::to_py(py, &m)
}

/// Frequency responses of the linear model: `frequency_hz` and, per
/// output channel, the complex response per metre of road (SI output
/// units), for the road under every station at `speed_kmh` (`input =
/// "road"`, the right track in phase or in anti-phase by `tracks`) or a
/// unit input under one station (`input` = its name).
#[pyfunction]
#[pyo3(signature = (vehicle, outputs, input_ = "road", speed_kmh = 15.0, tracks = "in-phase", f_min_hz = 0.1, f_max_hz = 30.0, points = 300))]
#[allow(clippy::too_many_arguments)]
fn _frf<'py>(
    py: Python<'py>,
    vehicle: &Vehicle,
    outputs: Vec<String>,
    input_: &str,
    speed_kmh: f64,
    tracks: &str,
    f_min_hz: f64,
    f_max_hz: f64,
    points: usize,
) -> PyResult<Bound<'py, PyDict>> {
    let v = &vehicle.vehicle;
    let source = if input_ == "road" {
        let right_phase_rad = match tracks {
            "in-phase" => 0.0,
            "anti-phase" => std::f64::consts::PI,
            other => {
                return Err(input(format!(
                    "tracks {other:?}: expected \"in-phase\" or \"anti-phase\""
                )));
            }
        };
        FrfInput::Road {
            speed_mps: units::kmh_to_mps(speed_kmh),
            right_phase_rad,
        }
    } else {
        match v.stations.iter().position(|s| s.name == input_) {
            Some(i) => FrfInput::Station(i),
            None => {
                let names: Vec<&str> = v.stations.iter().map(|s| s.name.as_str()).collect();
                return Err(input(format!(
                    "input {input_}: no such station; use road or one of {}",
                    names.join(", ")
                )));
            }
        }
    };
    let (freqs, h) = detached(py, || {
        let lin: Vec<LinearOutput> = outputs
            .iter()
            .map(|o| LinearOutput::by_name(v, &vehicle.model, o))
            .collect::<Result<_, _>>()
            .map_err(to_py)?;
        let refs: Vec<&LinearOutput> = lin.iter().collect();
        let freqs = transmissibility::log_frequencies(f_min_hz, f_max_hz, points).map_err(to_py)?;
        let h = transmissibility::frequency_responses(v, &vehicle.model, &refs, &[source], &freqs)
            .map_err(to_py)?;
        Ok((freqs, h))
    })?;
    let d = PyDict::new(py);
    d.set_item("frequency_hz", convert::vector(py, freqs))?;
    let by_output = PyDict::new(py);
    for (name, pts) in outputs.iter().zip(&h[0]) {
        let values: Vec<Complex64> = pts.iter().map(|p| Complex64::new(p.h.re, p.h.im)).collect();
        by_output.set_item(name, PyArray1::from_vec(py, values))?;
    }
    d.set_item("responses", by_output)?;
    Ok(d)
}

/// The ride-limiting speed over ISO 8608 classes A–H (absorbed power at
/// the driver's seat at most `limit_w`), as `trackride ride-limit` with
/// its defaults: per class, the speed (m/s) or why there is none.
#[pyfunction]
fn _ride_limit<'py>(
    py: Python<'py>,
    vehicle: &Vehicle,
    solver_name: &str,
    limit_w: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let settings = RideLimitSettings {
        solver: solver(solver_name)?,
        limit_w,
        ..RideLimitSettings::default()
    };
    let levels = detached(py, || {
        let levels: Vec<RoughnessLevel> = "ABCDEFGH"
            .chars()
            .map(|c| RoughnessLevel::class(c, &settings.road))
            .collect::<Result<_, _>>()
            .map_err(to_py)?;
        let found = ride_limit::study(
            &vehicle.vehicle,
            &vehicle.model,
            &levels,
            &settings,
            None,
            &|_| {},
        )
        .map_err(to_py)?;
        Ok(found.levels)
    })?;
    let d = PyDict::new(py);
    d.set_item("settings", convert::to_py(py, &settings)?)?;
    d.set_item("levels", convert::to_py(py, &levels)?)?;
    Ok(d)
}

/// Measured records beside the simulation of the same run (a folder with
/// a manifest.toml, or the manifest itself), as `trackride compare`.
#[pyfunction]
fn _compare<'py>(py: Python<'py>, manifest_path: PathBuf) -> PyResult<Bound<'py, PyDict>> {
    let dir = if manifest_path.is_dir() {
        manifest_path
    } else {
        manifest_path
            .parent()
            .unwrap_or(Path::new("."))
            .to_path_buf()
    };
    let c = detached(py, || {
        let set = measured::manifest::load(&dir).map_err(to_py)?;
        measured::compare::compare(&set).map_err(to_py)
    })?;
    let d = PyDict::new(py);
    d.set_item("fs_hz", c.fs_hz)?;
    d.set_item("lag_s", c.lag.lag_s)?;
    d.set_item("window_s", (c.window.start_s, c.window.end_s))?;
    d.set_item("time_s", convert::vector(py, c.time_s))?;
    let channels = PyList::empty(py);
    for ch in c.channels {
        let e = PyDict::new(py);
        e.set_item("name", ch.name)?;
        e.set_item("location", ch.location)?;
        e.set_item("unit", ch.unit)?;
        e.set_item("measured", convert::vector(py, ch.measured))?;
        e.set_item("simulated", convert::vector(py, ch.simulated))?;
        e.set_item("measured_stats", convert::to_py(py, &ch.measured_stats)?)?;
        e.set_item("simulated_stats", convert::to_py(py, &ch.simulated_stats)?)?;
        channels.append(e)?;
    }
    d.set_item("channels", channels)?;
    d.set_item("warnings", c.warnings)?;
    Ok(d)
}

/// The calibration of `spec` and the fitted vehicle's TOML.
fn calibration<'py>(
    py: Python<'py>,
    spec: calibrate::spec::CalibrationSpec,
) -> PyResult<Bound<'py, PyAny>> {
    let c = detached(py, || calibrate::calibrate(&spec).map_err(to_py))?;
    let d = convert::to_py(py, &c)?;
    let text = c.document.to_toml();
    let fitted = Vehicle::parse(text.clone(), format!("{} (calibrated)", c.vehicle))?;
    d.set_item("fitted_toml", text)?;
    d.set_item("fitted_vehicle", Py::new(py, fitted)?)?;
    Ok(d)
}

/// Calibrate from a calibration file.
#[pyfunction]
fn _calibrate_file<'py>(py: Python<'py>, path: PathBuf) -> PyResult<Bound<'py, PyAny>> {
    let spec = calibrate::spec::load(&path).map_err(to_py)?;
    calibration(py, spec)
}

/// Calibrate from calibration text named `name`, files relative to
/// `base_dir`.
#[pyfunction]
fn _calibrate_text<'py>(
    py: Python<'py>,
    text: &str,
    name: &str,
    base_dir: PathBuf,
) -> PyResult<Bound<'py, PyAny>> {
    let spec = calibrate::spec::parse(text, name, &base_dir).map_err(to_py)?;
    calibration(py, spec)
}

/// A dict with the schema of a TOML file, as that file's text.
#[pyfunction]
fn _dict_to_toml(d: &Bound<'_, PyDict>) -> PyResult<String> {
    convert::dict_to_toml(d)
}

/// Add this module's functions to `m`.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(_comfort, m)?)?;
    m.add_function(wrap_pyfunction!(_frf, m)?)?;
    m.add_function(wrap_pyfunction!(_ride_limit, m)?)?;
    m.add_function(wrap_pyfunction!(_compare, m)?)?;
    m.add_function(wrap_pyfunction!(_calibrate_file, m)?)?;
    m.add_function(wrap_pyfunction!(_calibrate_text, m)?)?;
    m.add_function(wrap_pyfunction!(_dict_to_toml, m)?)?;
    Ok(())
}
