//! `simulate`: one run of a vehicle over a course, its channels handed to
//! numpy without copying, and the channel metrics over the analysis window.

use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use trackride::metrics::{self, Window};
use trackride::sim::{
    self, NonlinearOptions, RoadInput, RunSettings, SimError, Solver, Tolerances,
};
use trackride::units;

use crate::convert;
use crate::course::Course;
use crate::errors::{detached, input, to_py};
use crate::vehicle::Vehicle;

/// The solver named `name`: `linear` (exact discretisation) or `nonlinear`
/// (every nonlinearity, default tolerances).
pub fn solver(name: &str) -> PyResult<Solver> {
    match name {
        "linear" => Ok(Solver::Linear),
        "nonlinear" => Ok(Solver::Nonlinear {
            options: NonlinearOptions::ALL,
            tolerances: Tolerances::default(),
        }),
        other => Err(input(format!(
            "solver {other:?}: expected \"linear\" or \"nonlinear\""
        ))),
    }
}

/// A refused setting worded with the Python argument it came from.
fn setting_error(e: SimError, speed_kmh: f64) -> PyErr {
    match &e {
        SimError::BadSetting {
            name,
            value,
            reason,
        } => {
            let arg = match *name {
                "speed_mps" => format!("speed_kmh {speed_kmh}"),
                other => format!("{other} {value}"),
            };
            input(format!("{arg}: {reason}"))
        }
        _ => to_py(e),
    }
}

/// Run `vehicle` over `course` and return `(time_s, [(name, unit,
/// description, samples)], metrics, warnings, solver, course_entry_time_s,
/// course_exit_time_s)`; the arrays own the engine's vectors (no copy).
#[pyfunction]
#[pyo3(signature = (vehicle, course, speed_kmh = 15.0, duration_s = 60.0, dt_s = 0.001, solver = "linear", channels = None))]
#[allow(clippy::too_many_arguments, clippy::type_complexity)]
pub fn _simulate<'py>(
    py: Python<'py>,
    vehicle: &Vehicle,
    course: &Course,
    speed_kmh: f64,
    duration_s: f64,
    dt_s: f64,
    solver: &str,
    channels: Option<Vec<String>>,
) -> PyResult<Bound<'py, PyDict>> {
    let settings = RunSettings {
        speed_mps: units::kmh_to_mps(speed_kmh),
        duration_s,
        dt_s,
        solver: self::solver(solver)?,
    };
    sim::check_settings(&vehicle.model, &settings).map_err(|e| setting_error(e, speed_kmh))?;
    if let Some(sel) = &channels {
        let known = sim::available_channels(&vehicle.vehicle);
        if let Some(bad) = sel.iter().find(|n| !known.iter().any(|c| c.0 == **n)) {
            return Err(input(format!(
                "channels: no channel `{bad}` (Vehicle.channels() lists the {} channels of this vehicle)",
                known.len()
            )));
        }
    }
    let (response, found) = detached(py, || {
        let select: Option<Vec<&str>> = channels
            .as_ref()
            .map(|c| c.iter().map(String::as_str).collect());
        let simulator = sim::Simulator::new(
            &vehicle.vehicle,
            &vehicle.model,
            settings.dt_s,
            settings.solver,
            select.as_deref(),
        )
        .map_err(|e| setting_error(e, speed_kmh))?;
        let road = RoadInput::new(&vehicle.vehicle, &course.course, settings.speed_mps);
        let mut response = simulator
            .run(&road, settings.speed_mps, settings.duration_s, &mut |_| {})
            .map_err(to_py)?;
        let window = Window::default_for(&response);
        response.warnings.extend(window.short_warning());
        let found = metrics::channel_metrics(&response, window).map(|m| (window, m));
        Ok((response, found))
    })?;
    let out = PyDict::new(py);
    let mut warnings = response.warnings;
    match found {
        Ok((window, m)) => {
            out.set_item("metrics", convert::to_py(py, &m)?)?;
            out.set_item("window_s", (window.start_s, window.end_s))?;
        }
        Err(e) => {
            warnings.push(format!("no metrics: {e}"));
            out.set_item("metrics", PyList::empty(py))?;
            out.set_item("window_s", py.None())?;
        }
    }
    let list = PyList::empty(py);
    for c in response.channels {
        let unit = c.unit();
        let data: Bound<'py, PyArray1<f64>> = convert::vector(py, c.data);
        list.append((c.name, unit, c.description, data))?;
    }
    out.set_item("time_s", convert::vector(py, response.time_s))?;
    out.set_item("channels", list)?;
    out.set_item("warnings", warnings)?;
    out.set_item("solver", convert::to_py(py, &response.solver)?)?;
    out.set_item("course_entry_time_s", response.course_entry_time_s)?;
    out.set_item("course_exit_time_s", response.course_exit_time_s)?;
    Ok(out)
}
