//! `simulate`: one run of a vehicle over a course, its channels handed to
//! numpy without copying, and the channel statistics over the analysis
//! window, taken as the run goes.

use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use trackride::dsp::{DspError, SignalStats};
use trackride::sim::{
    self, NonlinearOptions, RoadInput, RunSettings, SimError, Solver, Tolerances,
};
use trackride::units;

use crate::buffer;
use crate::columns::Columns;
use crate::convert;
use crate::course::Course;
use crate::errors::{detached, input, to_py};
use crate::vehicle::Vehicle;

/// The solver named `name`: `linear` (exact discretisation), `nonlinear`
/// (every nonlinearity, each linear regime stepped exactly) or `dopri5` (the
/// same model by adaptive Dormand–Prince, default tolerances).
pub fn solver(name: &str) -> PyResult<Solver> {
    let nonlinear = |method| {
        Ok(Solver::Nonlinear {
            method,
            options: NonlinearOptions::ALL,
            tolerances: Tolerances::default(),
        })
    };
    match name {
        "linear" => Ok(Solver::Linear),
        "nonlinear" => nonlinear(trackride::sim::NonlinearMethod::Exact),
        "dopri5" => nonlinear(trackride::sim::NonlinearMethod::Dopri5),
        other => Err(input(format!(
            "solver {other:?}: expected \"linear\", \"nonlinear\" or \"dopri5\""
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

/// Run `vehicle` over `course` and return a dict of `time_s`, `channels`
/// (`[(name, unit, description, samples)]`), `metrics` (per channel, in
/// the same order, the [`trackride::dsp::stats`] of its samples over the
/// analysis window; empty when the window holds fewer than 2 samples),
/// `window_s` (the window, s, or `None`), `warnings`, `solver`,
/// `course_entry_time_s` and `course_exit_time_s`; the arrays own the
/// engine's memory (no copy).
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
    let (mut columns, report) = detached(py, || {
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
        let mut columns = Columns::new();
        let report = simulator
            .run_to(
                &road,
                settings.speed_mps,
                settings.duration_s,
                &mut columns,
                &mut |_| {},
            )
            .map_err(to_py)?;
        columns.check_complete()?;
        Ok((columns, report))
    })?;
    let out = PyDict::new(py);
    let window = columns.window;
    let time_s = std::mem::take(&mut columns.time_s);
    let mut warnings = report.warnings;
    warnings.extend(window.short_warning());
    let (i0, i1) = columns.window_i;
    if i1 - i0 < 2 {
        warnings.push(format!(
            "no metrics: {}",
            DspError::TooShort {
                needed: 2,
                got: i1 - i0
            }
        ));
        out.set_item("window_s", py.None())?;
        out.set_item("metrics", PyList::empty(py))?;
    } else {
        out.set_item("window_s", (window.start_s, window.end_s))?;
        let metrics = PyList::empty(py);
        for acc in &columns.stats {
            metrics.append(stats_dict(py, &acc.finish().map_err(to_py)?)?)?;
        }
        out.set_item("metrics", metrics)?;
    }
    let n = time_s.len();
    let table = buffer::samples_array(
        py,
        std::mem::take(&mut columns.data),
        (columns.info.len(), n),
    )?;
    let list = PyList::empty(py);
    for (c, info) in std::mem::take(&mut columns.info).into_iter().enumerate() {
        let row = table.get_item(c)?;
        list.append((info.name, info.kind.unit(), info.description, row))?;
    }
    out.set_item("time_s", convert::vector(py, time_s))?;
    out.set_item("channels", list)?;
    out.set_item("warnings", warnings)?;
    out.set_item("solver", convert::to_py(py, &report.solver)?)?;
    out.set_item("course_entry_time_s", report.course_entry_time_s)?;
    out.set_item("course_exit_time_s", report.course_exit_time_s)?;
    Ok(out)
}

/// `s` as a dict of its fields (`crest_factor` `None` when undefined), built
/// directly: 95 of them a run, where a trip through serde cost more.
fn stats_dict<'py>(py: Python<'py>, s: &SignalStats) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("n", s.n)?;
    d.set_item("mean", s.mean)?;
    d.set_item("rms", s.rms)?;
    d.set_item("std_dev", s.std_dev)?;
    d.set_item("min", s.min)?;
    d.set_item("max", s.max)?;
    d.set_item("peak_to_peak", s.peak_to_peak)?;
    d.set_item("max_abs", s.max_abs)?;
    d.set_item("crest_factor", s.crest_factor)?;
    Ok(d)
}
