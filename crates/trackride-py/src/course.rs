//! `trackride.Course`: a validated terrain course, from an embedded name, a
//! course file, TOML text, one of the course types' constructors (each
//! written as a course file and read by the same parser, so an error names
//! the field as a file's would), or a measured profile given as arrays.

use std::path::{Path, PathBuf};

use numpy::{PyArray1, PyReadonlyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use trackride::input;
use trackride::terrain::profile::Tabulated;
use trackride::terrain::{BUILTIN_COURSES, Course as EngineCourse, CourseKind, Surface};

use crate::convert;

/// Two numpy arrays of the same length (left and right track).
type TrackPair<'py> = (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>);
use crate::errors::{guarded, input as input_error, to_py};

/// Longest run-in, m (as a course file's `run_in_m`).
const MAX_RUN_IN_M: f64 = 1e4;

/// A validated course (immutable; safe to share between threads).
#[pyclass(frozen, module = "trackride")]
pub struct Course {
    pub(crate) course: EngineCourse,
    pub(crate) label: String,
}

impl Course {
    fn parse(text: &str, label: &str, dir: Option<&Path>) -> PyResult<Self> {
        guarded(|| {
            let course = EngineCourse::from_toml_str(text, label, dir).map_err(to_py)?;
            Ok(Self {
                course,
                label: label.to_string(),
            })
        })
    }

    /// A course of one type: `[section]` (or `[[section]]` for a list)
    /// with the header keys `name`, `length_m`, `run_in_m`,
    /// `envelope_length_m` (a `None` left out), read as file `<section>`.
    fn of_section(
        header: &Bound<'_, PyDict>,
        section: &str,
        body: &Bound<'_, PyAny>,
    ) -> PyResult<Self> {
        let d = header.copy()?;
        d.set_item(section, body)?;
        let text = convert::dict_to_toml(&d)?;
        Self::parse(&text, &format!("<{section}>"), None)
    }
}

/// The header keys of a course file as a dict.
fn header<'py>(
    py: Python<'py>,
    name: &str,
    length_m: Option<f64>,
    run_in_m: Option<f64>,
    envelope_length_m: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("name", name)?;
    d.set_item("length_m", length_m)?;
    d.set_item("run_in_m", run_in_m)?;
    d.set_item("envelope_length_m", envelope_length_m)?;
    Ok(d)
}

#[pymethods]
impl Course {
    /// An embedded course: `sine-7m`, `apg-bumps` or `iso-d`.
    #[staticmethod]
    fn embedded(name: &str) -> PyResult<Self> {
        match BUILTIN_COURSES.iter().find(|(n, _)| *n == name) {
            Some((n, text)) => Self::parse(text, &format!("{n} (embedded)"), None),
            None => Err(input_error(format!(
                "course {name}: no embedded course of that name; embedded: {}",
                trackride::study::course::embedded_names()
            ))),
        }
    }

    /// Read a course file (a profile CSV it names is relative to it).
    #[staticmethod]
    fn from_file(path: PathBuf) -> PyResult<Self> {
        let text = input::read_text(&path, input::FileKind::Toml).map_err(to_py)?;
        Self::parse(&text, &path.display().to_string(), path.parent())
    }

    /// Course TOML text; `name` stands for the file in messages, a profile
    /// CSV is relative to `base_dir` (default: the working directory).
    #[staticmethod]
    #[pyo3(signature = (text, name = "<string>", base_dir = None))]
    fn from_toml(text: &str, name: &str, base_dir: Option<PathBuf>) -> PyResult<Self> {
        Self::parse(text, name, base_dir.as_deref())
    }

    /// A sine course (`[sine]` of a course file): wavelength and amplitude,
    /// m; the right track's phase, degrees; a raised-cosine fade in and
    /// out, m.
    #[staticmethod]
    #[pyo3(signature = (*, wavelength_m, amplitude_m, length_m, right_phase_deg = None, fade_m = None, name = "sine", run_in_m = None, envelope_length_m = None))]
    #[allow(clippy::too_many_arguments)]
    fn sine(
        py: Python<'_>,
        wavelength_m: f64,
        amplitude_m: f64,
        length_m: f64,
        right_phase_deg: Option<f64>,
        fade_m: Option<f64>,
        name: &str,
        run_in_m: Option<f64>,
        envelope_length_m: Option<f64>,
    ) -> PyResult<Self> {
        let s = PyDict::new(py);
        s.set_item("wavelength_m", wavelength_m)?;
        s.set_item("amplitude_m", amplitude_m)?;
        s.set_item("right_phase_deg", right_phase_deg)?;
        s.set_item("fade_m", fade_m)?;
        let h = header(py, name, Some(length_m), run_in_m, envelope_length_m)?;
        Self::of_section(&h, "sine", s.as_any())
    }

    /// Discrete bumps (`[[bumps]]`): a list of dicts with `shape`
    /// (`half-sine`, `half-round`, `trapezoid` with `top_length_m`),
    /// `height_m`, `length_m`, `position_m` and optionally `side`
    /// (`both`, `left`, `right`).
    #[staticmethod]
    #[pyo3(signature = (bumps, *, length_m, name = "bumps", run_in_m = None, envelope_length_m = None))]
    fn bumps(
        py: Python<'_>,
        bumps: &Bound<'_, PyAny>,
        length_m: f64,
        name: &str,
        run_in_m: Option<f64>,
        envelope_length_m: Option<f64>,
    ) -> PyResult<Self> {
        let h = header(py, name, Some(length_m), run_in_m, envelope_length_m)?;
        Self::of_section(&h, "bumps", bumps)
    }

    /// An ISO 8608 random road (`[iso8608]`): `road_class` `"A"`…`"H"` or
    /// `gd_n0_m3`, and optionally `waviness`, `band_cycles_per_m`, `seed`,
    /// `left_right` (`independent`, `identical`, `coherent` with
    /// `coherence_length_m`), `spacing_m`, `taper_m`.
    #[staticmethod]
    #[pyo3(signature = (*, length_m, road_class = None, gd_n0_m3 = None, seed = None, waviness = None, band_cycles_per_m = None, left_right = None, coherence_length_m = None, spacing_m = None, taper_m = None, name = "iso8608", run_in_m = None, envelope_length_m = None))]
    #[allow(clippy::too_many_arguments)]
    fn iso8608(
        py: Python<'_>,
        length_m: f64,
        road_class: Option<String>,
        gd_n0_m3: Option<f64>,
        seed: Option<i64>,
        waviness: Option<f64>,
        band_cycles_per_m: Option<(f64, f64)>,
        left_right: Option<String>,
        coherence_length_m: Option<f64>,
        spacing_m: Option<f64>,
        taper_m: Option<f64>,
        name: &str,
        run_in_m: Option<f64>,
        envelope_length_m: Option<f64>,
    ) -> PyResult<Self> {
        let s = PyDict::new(py);
        s.set_item("class", road_class)?;
        s.set_item("gd_n0_m3", gd_n0_m3)?;
        s.set_item("seed", seed)?;
        s.set_item("waviness", waviness)?;
        s.set_item(
            "band_cycles_per_m",
            band_cycles_per_m.map(|(a, b)| vec![a, b]),
        )?;
        s.set_item("left_right", left_right)?;
        s.set_item("coherence_length_m", coherence_length_m)?;
        s.set_item("spacing_m", spacing_m)?;
        s.set_item("taper_m", taper_m)?;
        let h = header(py, name, Some(length_m), run_in_m, envelope_length_m)?;
        Self::of_section(&h, "iso8608", s.as_any())
    }

    /// A measured profile from arrays: distances (m, strictly increasing)
    /// and left (and right; default the left) track heights, m, checked as
    /// a course file's `[profile]` CSV is.
    #[staticmethod]
    #[pyo3(signature = (distance_m, left_m, right_m = None, *, name = "profile", run_in_m = 20.0))]
    fn profile(
        distance_m: PyReadonlyArray1<'_, f64>,
        left_m: PyReadonlyArray1<'_, f64>,
        right_m: Option<PyReadonlyArray1<'_, f64>>,
        name: &str,
        run_in_m: f64,
    ) -> PyResult<Self> {
        let d = distance_m.as_slice()?;
        let l = left_m.as_slice()?;
        let r = match &right_m {
            Some(r) => r.as_slice()?,
            None => l,
        };
        if l.len() != d.len() || r.len() != d.len() {
            return Err(input_error(format!(
                "profile: distance_m, left_m and right_m must have one length, got {}, {} and {}",
                d.len(),
                l.len(),
                r.len()
            )));
        }
        if !(run_in_m.is_finite() && (0.0..=MAX_RUN_IN_M).contains(&run_in_m)) {
            return Err(input_error(format!(
                "profile: run_in_m must be within 0–{MAX_RUN_IN_M} m, got {run_in_m}"
            )));
        }
        // The arrays as the CSV a course file's [profile] names, read by
        // the same reader (shortest round-trip numbers: no value changes).
        let mut csv = String::from("distance_m,left_m,right_m\n");
        for k in 0..d.len() {
            csv.push_str(&format!("{:?},{:?},{:?}\n", d[k], l[k], r[k]));
        }
        let label = "<profile arrays>";
        guarded(|| {
            let t = Tabulated::from_csv_str(&csv, label).map_err(to_py)?;
            let length_m = t.length_m();
            Ok(Self {
                course: EngineCourse {
                    name: name.to_string(),
                    description: None,
                    kind: CourseKind::Measured(label.to_string()),
                    length_m,
                    run_in_m,
                    envelope_length_m: None,
                    surface: Surface::Tabulated(t),
                },
                label: label.to_string(),
            })
        })
    }

    /// Name.
    #[getter]
    fn name(&self) -> String {
        self.course.name.clone()
    }

    /// Where it came from: `NAME (embedded)`, the file, or `<sine>` etc.
    #[getter]
    fn label(&self) -> String {
        self.label.clone()
    }

    /// Course length, m.
    #[getter]
    fn length_m(&self) -> f64 {
        self.course.length_m
    }

    /// Flat run-in before the course, m.
    #[getter]
    fn run_in_m(&self) -> f64 {
        self.course.run_in_m
    }

    /// `sine`, `bumps`, `random bumps`, `ISO 8608` or `measured`.
    #[getter]
    fn kind(&self) -> &'static str {
        self.course.kind.label()
    }

    /// Heights of the left and right tracks at course distances `s_m`, m
    /// (after track enveloping, as the wheels see them).
    fn heights<'py>(
        &self,
        py: Python<'py>,
        s_m: PyReadonlyArray1<'_, f64>,
    ) -> PyResult<TrackPair<'py>> {
        let s = s_m.as_slice()?;
        let left: Vec<f64> = s.iter().map(|&x| self.course.height(false, x)).collect();
        let right: Vec<f64> = s.iter().map(|&x| self.course.height(true, x)).collect();
        Ok((convert::vector(py, left), convert::vector(py, right)))
    }

    fn __repr__(&self) -> String {
        format!(
            "<trackride.Course {:?} ({}, {} m) from {}>",
            self.course.name,
            self.course.kind.label(),
            self.course.length_m,
            self.label
        )
    }
}
