//! `simulate`: one run of a vehicle over a course, its channels handed to
//! numpy without copying, and (`_channel_stats`, on the first access to
//! `Run.metrics`) the channel statistics over the analysis window.

use std::ops::ControlFlow;

use numpy::PyReadonlyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use trackride::dsp::{self, DspError};
use trackride::metrics::Window;
use trackride::sim::{
    self, ChannelInfo, ChannelSink, NonlinearOptions, RoadInput, Rows, RunPlan, RunReport,
    RunSettings, SimError, Solver, Tolerances,
};
use trackride::units;

use crate::buffer;
use crate::convert;
use crate::course::Course;
use crate::errors::{SimulationError, detached, input, to_py};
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

/// Run `vehicle` over `course` and return a dict of `time_s`, `channels`
/// (`[(name, unit, description, samples)]`), `window_s` (the analysis
/// window, s) and `window_i` (its sample range `[i0, i1)`), both `None` when
/// the window holds fewer than 2 samples, `warnings`, `solver`,
/// `course_entry_time_s` and `course_exit_time_s`; the arrays own the
/// engine's vectors (no copy). The metrics are not computed here: `Run`
/// asks [`_channel_stats`] for them when they are first read, so a caller
/// that wants only the samples does not pay for them.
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
    let (columns, report) = detached(py, || {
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
        let mut columns = Columns::default();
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
    let window = Window::for_plan(&columns.plan(&report));
    let mut warnings = report.warnings;
    warnings.extend(window.short_warning());
    let (i0, i1) = window.indices(&columns.time_s);
    if i1 - i0 < 2 {
        warnings.push(format!(
            "no metrics: {}",
            DspError::TooShort {
                needed: 2,
                got: i1 - i0
            }
        ));
        out.set_item("window_s", py.None())?;
        out.set_item("window_i", py.None())?;
    } else {
        out.set_item("window_s", (window.start_s, window.end_s))?;
        out.set_item("window_i", (i0, i1))?;
    }
    let n = columns.time_s.len();
    let table = buffer::rows_array(py, columns.data, columns.info.len(), n)?;
    let list = PyList::empty(py);
    for (c, info) in columns.info.into_iter().enumerate() {
        let row = table.get_item(c)?;
        list.append((info.name, info.kind.unit(), info.description, row))?;
    }
    out.set_item("time_s", convert::vector(py, columns.time_s))?;
    out.set_item("channels", list)?;
    out.set_item("warnings", warnings)?;
    out.set_item("solver", convert::to_py(py, &report.solver)?)?;
    out.set_item("course_entry_time_s", report.course_entry_time_s)?;
    out.set_item("course_exit_time_s", report.course_exit_time_s)?;
    Ok(out)
}

/// The sink of a run handed to numpy: every channel in one buffer, channel
/// after channel (`data[c n + k]` is sample `k` of channel `c`), which
/// becomes one `(channels, n)` array whose rows are the channels' arrays.
///
/// One large allocation instead of one per channel, on huge pages or
/// reused ([`buffer::take`]): every sample of it is written, so a reused
/// buffer's old samples never show (a run that stops early is refused).
#[derive(Default)]
struct Columns {
    time_s: Vec<f64>,
    data: Vec<f64>,
    n: usize,
    info: Vec<ChannelInfo>,
    dt_s: f64,
}

impl Columns {
    /// A run that stopped early would leave zeros: refuse it.
    fn check_complete(&self) -> PyResult<()> {
        if self.time_s.len() == self.n {
            Ok(())
        } else {
            Err(SimulationError::new_err(format!(
                "the run made {} of its {} samples",
                self.time_s.len(),
                self.n
            )))
        }
    }

    /// The plan of the finished run (for its analysis window).
    fn plan<'a>(&'a self, report: &RunReport) -> RunPlan<'a> {
        RunPlan {
            channels: &self.info,
            n_samples: self.n,
            dt_s: self.dt_s,
            course_entry_time_s: report.course_entry_time_s,
            course_exit_time_s: report.course_exit_time_s,
        }
    }
}

impl ChannelSink for Columns {
    fn start(&mut self, plan: &RunPlan<'_>) -> ControlFlow<()> {
        self.n = plan.n_samples;
        self.dt_s = plan.dt_s;
        self.info = plan.channels.to_vec();
        self.time_s = Vec::with_capacity(self.n);
        self.data = buffer::take(self.n * self.info.len());
        ControlFlow::Continue(())
    }

    fn push(&mut self, rows: &Rows<'_>) -> ControlFlow<()> {
        let (k0, len) = (rows.first(), rows.len());
        self.time_s.extend_from_slice(rows.time_s());
        for c in 0..self.info.len() {
            let at = c * self.n + k0;
            self.data[at..at + len].copy_from_slice(rows.column(c));
        }
        ControlFlow::Continue(())
    }
}

/// Statistics ([`trackride::dsp::stats`]: `n`, `mean`, `rms`, `std_dev`,
/// `min`, `max`, `peak_to_peak`, `max_abs`, `crest_factor`, in each
/// channel's own units) of `channels[k][i0..i1]` for every `k`: the metrics
/// of [`trackride::metrics::channel_metrics`] over a run's window, computed
/// from the arrays a `Run` holds. The GIL stays held (a few milliseconds for
/// a whole run), so no other thread can change the arrays meanwhile.
///
/// # Errors
/// `InputError` when `[i0, i1)` is not inside an array, `SimulationError`
/// for a NaN or infinite sample.
#[pyfunction]
pub fn _channel_stats<'py>(
    py: Python<'py>,
    channels: Vec<PyReadonlyArray1<'py, f64>>,
    i0: usize,
    i1: usize,
) -> PyResult<Bound<'py, PyList>> {
    let out = PyList::empty(py);
    for (k, a) in channels.iter().enumerate() {
        let x = a.as_slice()?;
        let part = x.get(i0..i1).ok_or_else(|| {
            input(format!(
                "window [{i0}, {i1}): outside channel {k} of {} samples",
                x.len()
            ))
        })?;
        let stats = dsp::stats(part).map_err(to_py)?;
        out.append(convert::to_py(py, &stats)?)?;
    }
    Ok(out)
}
