//! `trackride.Vehicle`: a validated vehicle file, its model matrices, static
//! equilibrium and modes.

#![allow(non_snake_case)]

use std::path::PathBuf;

use numpy::{Complex64, PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use trackride::vehicle::{BMP2_FILE_NAME, BMP2_TOML, VehicleDocument};
use trackride::{Model, Vehicle as EngineVehicle, input, modal, statics};

use crate::convert;
use crate::errors::{detached, guarded, to_py};

/// A validated vehicle (immutable; safe to share between threads).
///
/// Make one with `Vehicle.bmp2()`, `Vehicle.from_file(path)` or
/// `Vehicle.from_toml(text)`; `with_values({path: value})` gives a new
/// vehicle with fields set, paths as in study files (`hull.mass_kg`,
/// `suspensions.*.spring.wheel_rate_n_per_m`).
#[pyclass(frozen, module = "trackride")]
pub struct Vehicle {
    pub(crate) document: VehicleDocument,
    pub(crate) vehicle: EngineVehicle,
    pub(crate) model: Model,
    pub(crate) text: String,
    pub(crate) label: String,
}

impl Vehicle {
    /// The vehicle of file text `text` named `label`.
    pub(crate) fn parse(text: String, label: String) -> PyResult<Self> {
        guarded(|| {
            let document = VehicleDocument::from_toml_str(&text, &label).map_err(to_py)?;
            let vehicle = EngineVehicle::from_toml_str(&text, &label).map_err(to_py)?;
            let model = Model::from_vehicle(&vehicle);
            Ok(Self {
                document,
                vehicle,
                model,
                text,
                label,
            })
        })
    }
}

/// One undamped mode family: `K φ = ω² M φ`.
#[pyclass(frozen, module = "trackride")]
pub struct Modes {
    /// Undamped natural frequencies, Hz, ascending.
    #[pyo3(get)]
    frequencies_hz: Py<PyArray1<f64>>,
    /// Each mode's name (the DOF with the largest kinetic-energy share).
    #[pyo3(get)]
    names: Vec<String>,
    /// Kinetic-energy share of every DOF in every mode, shape (modes, DOFs).
    #[pyo3(get)]
    energy_shares: Py<PyArray2<f64>>,
    /// Mass-normalised mode shapes, one row per mode, shape (modes, DOFs).
    #[pyo3(get)]
    shapes: Py<PyArray2<f64>>,
    /// The DOF names of the columns.
    #[pyo3(get)]
    dofs: Vec<String>,
    /// The damped modes.
    #[pyo3(get)]
    damped: Py<DampedModes>,
}

/// The damped modes: eigenvalues of the first-order system.
#[pyclass(frozen, module = "trackride")]
pub struct DampedModes {
    /// Damped frequencies `|Im λ| / 2π`, Hz (0 for a non-oscillatory mode).
    #[pyo3(get)]
    frequencies_hz: Py<PyArray1<f64>>,
    /// Undamped natural frequencies `|λ| / 2π`, Hz.
    #[pyo3(get)]
    natural_frequencies_hz: Py<PyArray1<f64>>,
    /// Damping ratios `−Re λ / |λ|`.
    #[pyo3(get)]
    damping_ratios: Py<PyArray1<f64>>,
    /// Whether each mode oscillates.
    #[pyo3(get)]
    oscillatory: Vec<bool>,
    /// Mode names.
    #[pyo3(get)]
    names: Vec<String>,
    /// Eigenvalues λ, 1/s (complex).
    #[pyo3(get)]
    eigenvalues: Py<PyArray1<Complex64>>,
}

#[pymethods]
impl Modes {
    fn __repr__(&self) -> String {
        format!("<trackride.Modes: {} modes>", self.names.len())
    }
}

#[pymethods]
impl DampedModes {
    fn __repr__(&self) -> String {
        format!("<trackride.DampedModes: {} modes>", self.names.len())
    }
}

#[pymethods]
impl Vehicle {
    /// The embedded BMP-II of the paper.
    #[staticmethod]
    fn bmp2() -> PyResult<Self> {
        Self::parse(BMP2_TOML.to_string(), BMP2_FILE_NAME.to_string())
    }

    /// Read and validate a vehicle file.
    ///
    /// Raises InputError (file:line:column: field: reason) for a bad file.
    #[staticmethod]
    fn from_file(path: PathBuf) -> PyResult<Self> {
        let text = input::read_text(&path, input::FileKind::Toml).map_err(to_py)?;
        Self::parse(text, path.display().to_string())
    }

    /// Validate vehicle TOML text; `name` stands for the file in messages.
    #[staticmethod]
    #[pyo3(signature = (text, name = "<string>"))]
    fn from_toml(text: String, name: &str) -> PyResult<Self> {
        Self::parse(text, name.to_string())
    }

    /// The vehicle file's text (for a vehicle of `with_values`, the
    /// rewritten document).
    fn to_toml(&self) -> String {
        self.text.clone()
    }

    /// Display name.
    #[getter]
    fn name(&self) -> String {
        self.vehicle.name.clone()
    }

    /// Where the vehicle came from: the file path, or a label.
    #[getter]
    fn label(&self) -> String {
        self.label.clone()
    }

    /// The model's DOF names, `q = [Z_h, θ, φ, Z_s, z_1 … z_2N]`.
    #[getter]
    fn dofs(&self) -> Vec<String> {
        self.model.dof_ids.clone()
    }

    /// Station names, left front to rear then right front to rear.
    #[getter]
    fn stations(&self) -> Vec<String> {
        self.model.station_names.clone()
    }

    /// Total mass: hull, seat and every road wheel, kg.
    #[getter]
    fn total_mass_kg(&self) -> f64 {
        self.vehicle.total_mass_kg()
    }

    /// Every numeric field `path` matches, `{concrete path: value}` in the
    /// file's units (globs allowed: `suspensions.*.damper.rebound_n_s_per_m`).
    fn get<'py>(&self, py: Python<'py>, path: &str) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (k, v) in self.document.get(path).map_err(to_py)? {
            d.set_item(k, v)?;
        }
        Ok(d)
    }

    /// A new vehicle with every field each path matches set to its value
    /// (applied in order; globs allowed). Raises InputError for a path that
    /// matches nothing or a value the vehicle's validation refuses.
    fn with_values(&self, values: &Bound<'_, PyDict>) -> PyResult<Self> {
        let values: Vec<(String, f64)> = values
            .iter()
            .map(|(k, v)| Ok((k.extract::<String>()?, v.extract::<f64>()?)))
            .collect::<PyResult<_>>()?;
        guarded(|| {
            let pairs: Vec<(&str, f64)> = values.iter().map(|(p, x)| (p.as_str(), *x)).collect();
            let document = self.document.with_values(&pairs, None).map_err(to_py)?;
            let vehicle = document.vehicle().map_err(to_py)?;
            let model = Model::from_vehicle(&vehicle);
            Ok(Self {
                text: document.to_toml(),
                label: format!("{} (as rewritten)", self.label),
                document,
                vehicle,
                model,
            })
        })
    }

    /// The equations of motion `M q̈ + C q̇ + K q = K_r r + C_r ṙ`: numpy
    /// arrays `M`, `C`, `K` (DOFs × DOFs; kg, N·s/m, N/m and their
    /// rotational forms) and `K_r`, `C_r` (DOFs × stations), with `dofs`
    /// and `stations` naming rows and columns.
    fn matrices<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let m = &self.model;
        let d = PyDict::new(py);
        d.set_item("M", convert::matrix(py, &m.M)?)?;
        d.set_item("C", convert::matrix(py, &m.C)?)?;
        d.set_item("K", convert::matrix(py, &m.K)?)?;
        d.set_item("K_r", convert::matrix(py, &m.K_r)?)?;
        d.set_item("C_r", convert::matrix(py, &m.C_r)?)?;
        d.set_item("dofs", m.dof_ids.clone())?;
        d.set_item("stations", m.station_names.clone())?;
        Ok(d)
    }

    /// Static equilibrium under gravity: `q` (numpy, per DOF), per station
    /// the wheel and pad loads (N), suspension force (N) and deflections
    /// (m), the total weight and the sum of the wheel loads (N).
    #[pyo3(name = "static")]
    fn static_<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let s = detached(py, || {
            statics::solve(&self.vehicle, &self.model).map_err(to_py)
        })?;
        let d = convert::to_py(py, &s)?;
        d.set_item("q", convert::vector(py, s.q))?;
        Ok(d)
    }

    /// Undamped and damped modes.
    fn modal(&self, py: Python<'_>) -> PyResult<Modes> {
        let (und, dam) = detached(py, || {
            let und = modal::undamped(&self.model).map_err(to_py)?;
            let dam = modal::damped(&self.model).map_err(to_py)?;
            Ok((und, dam))
        })?;
        let n = self.model.n_dofs();
        let mut shares = Vec::with_capacity(und.len() * n);
        let mut shapes = Vec::with_capacity(und.len() * n);
        for m in &und {
            shares.extend_from_slice(&m.energy_shares);
            shapes.extend_from_slice(&m.shape);
        }
        let damped = DampedModes {
            frequencies_hz: convert::vector(py, dam.iter().map(|m| m.frequency_hz).collect())
                .unbind(),
            natural_frequencies_hz: convert::vector(
                py,
                dam.iter().map(|m| m.natural_frequency_hz).collect(),
            )
            .unbind(),
            damping_ratios: convert::vector(py, dam.iter().map(|m| m.damping_ratio).collect())
                .unbind(),
            oscillatory: dam.iter().map(|m| m.oscillatory).collect(),
            names: dam.iter().map(|m| m.name.clone()).collect(),
            eigenvalues: PyArray1::from_vec(
                py,
                dam.iter()
                    .map(|m| Complex64::new(m.eigenvalue.re, m.eigenvalue.im))
                    .collect(),
            )
            .unbind(),
        };
        Ok(Modes {
            frequencies_hz: convert::vector(py, und.iter().map(|m| m.frequency_hz).collect())
                .unbind(),
            names: und.iter().map(|m| m.name.clone()).collect(),
            energy_shares: convert::rows_array(py, shares, und.len(), n)?.unbind(),
            shapes: convert::rows_array(py, shapes, und.len(), n)?.unbind(),
            dofs: self.model.dof_ids.clone(),
            damped: Py::new(py, damped)?,
        })
    }

    /// Every channel a run of this vehicle records: `(name, SI unit,
    /// description)`.
    fn channels(&self) -> Vec<(String, &'static str, String)> {
        trackride::sim::available_channels(&self.vehicle)
            .into_iter()
            .map(|(n, d, k)| (n, k.unit(), d))
            .collect()
    }

    fn __repr__(&self) -> String {
        format!(
            "<trackride.Vehicle {:?} from {}: {} DOF>",
            self.vehicle.name,
            self.label,
            self.model.n_dofs()
        )
    }
}
