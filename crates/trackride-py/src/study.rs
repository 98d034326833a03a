//! Design studies from Python: a validated study, its plan, slices of it
//! evaluated by the engine's study loop (on a Dask worker, from the
//! self-contained portable text), the search one generation at a time, and
//! the findings of a complete list of variants
//! (`trackride::study::design::batch`).
//!
//! A variant crosses to Python as `(id, x, values, error)`: `values` the
//! criteria's values (objectives, then constraints) or `None`, `error` the
//! reason there are none.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use pyo3::prelude::*;
use pyo3::types::PyDict;
use trackride::study::design::batch::{
    self, Generations as EngineGenerations, PlannedVariant, PortableStudy,
};
use trackride::study::design::evaluate::Evaluator;
use trackride::study::design::execute::{self, Execution, Variant};
use trackride::study::design::spec::StudySpec;

use crate::convert;
use crate::errors::{SimulationError, detached, guarded, to_py};

/// A variant as Python sees it.
pub type VariantTuple = (usize, Vec<f64>, Option<Vec<f64>>, Option<String>);

fn to_tuple(v: Variant) -> VariantTuple {
    match v.outcome {
        Ok(vals) => (v.id, v.x, Some(vals), None),
        Err(e) => (v.id, v.x, None, Some(e)),
    }
}

fn from_tuple((id, x, values, error): VariantTuple) -> Variant {
    Variant {
        id,
        x,
        outcome: match values {
            Some(v) => Ok(v),
            None => Err(error.unwrap_or_else(|| "no values".into())),
        },
    }
}

/// A validated design study (immutable; safe to share between threads).
#[pyclass(frozen, module = "trackride", name = "_Study")]
pub struct Study {
    spec: StudySpec,
    base_dir: PathBuf,
}

impl Study {
    fn parse(text: &str, file: &str, base_dir: &Path) -> PyResult<Self> {
        guarded(|| {
            let spec = StudySpec::from_toml_str(text, file, base_dir).map_err(to_py)?;
            Ok(Self {
                spec,
                base_dir: base_dir.to_path_buf(),
            })
        })
    }
}

#[pymethods]
impl Study {
    /// Read a study file (its vehicle and course files relative to it).
    #[staticmethod]
    fn from_file(path: PathBuf) -> PyResult<Self> {
        let text =
            trackride::input::read_text(&path, trackride::input::FileKind::Toml).map_err(to_py)?;
        let dir = path.parent().unwrap_or(Path::new(".")).to_path_buf();
        Self::parse(&text, &path.display().to_string(), &dir)
    }

    /// Study TOML text named `name`, files relative to `base_dir`.
    #[staticmethod]
    #[pyo3(signature = (text, name = "<string>", base_dir = None))]
    fn from_toml(text: &str, name: &str, base_dir: Option<PathBuf>) -> PyResult<Self> {
        Self::parse(text, name, &base_dir.unwrap_or_else(|| PathBuf::from(".")))
    }

    /// The study from the text of [`Study::portable`]: no file is read.
    #[staticmethod]
    fn from_portable(text: &str) -> PyResult<Self> {
        guarded(|| {
            let p = PortableStudy::from_toml(text, "<portable study>").map_err(to_py)?;
            let spec = p.spec().map_err(to_py)?;
            Ok(Self {
                spec,
                base_dir: PathBuf::from(p.base_dir),
            })
        })
    }

    /// The study with the text of every file it names, for workers that
    /// do not share its files.
    fn portable(&self) -> String {
        PortableStudy::of(&self.spec, &self.base_dir).to_toml()
    }

    /// Name.
    #[getter]
    fn name(&self) -> String {
        self.spec.name.clone()
    }

    /// The parameters' result columns (a scale parameter as `PATH (scale)`).
    #[getter]
    fn parameters(&self) -> Vec<String> {
        self.spec.parameters.iter().map(|p| p.column()).collect()
    }

    /// The criteria's names: objectives, then constraints.
    #[getter]
    fn criteria(&self) -> Vec<String> {
        self.spec.criteria().map(|c| c.name.clone()).collect()
    }

    /// Variants of the plan (the budget of a search).
    #[getter]
    fn variant_count(&self) -> usize {
        self.spec.variant_count()
    }

    /// The plan as `(id, x)` pairs; `None` for a search (`optimize`).
    fn plan(&self) -> PyResult<Option<Vec<PlannedVariant>>> {
        guarded(|| batch::planned(&self.spec).map_err(to_py))
    }

    /// Evaluate `(id, x)` pairs on `jobs` threads (the interpreter
    /// released meanwhile).
    #[pyo3(signature = (pairs, jobs = 1))]
    fn evaluate(
        &self,
        py: Python<'_>,
        pairs: Vec<(usize, Vec<f64>)>,
        jobs: usize,
    ) -> PyResult<Vec<VariantTuple>> {
        let done = detached(py, || {
            batch::evaluate_slice(&self.spec, &pairs, jobs).map_err(to_py)
        })?;
        Ok(done.into_iter().map(to_tuple).collect())
    }

    /// The whole study on `jobs` threads, as `trackride study` runs it.
    #[pyo3(signature = (jobs = 1))]
    fn run(&self, py: Python<'_>, jobs: usize) -> PyResult<Vec<VariantTuple>> {
        let done = detached(py, || {
            let evaluator = Evaluator::new(&self.spec).map_err(SimulationError::new_err)?;
            execute::run(
                &self.spec,
                &evaluator,
                &Execution {
                    jobs,
                    done: HashMap::new(),
                    on_variant: &|_| {},
                },
            )
            .map_err(to_py)
        })?;
        Ok(done.into_iter().map(to_tuple).collect())
    }

    /// The search, one generation at a time; `None` for a study with a plan.
    fn generations(&self) -> PyResult<Option<Generations>> {
        guarded(|| {
            Ok(EngineGenerations::new(&self.spec)
                .map_err(to_py)?
                .map(|inner| Generations { inner }))
        })
    }

    /// The variants in id order and the study's findings (feasible, rank,
    /// pareto, best, recommended, sensitivity, notes) from every variant.
    fn results<'py>(
        &self,
        py: Python<'py>,
        variants: Vec<VariantTuple>,
    ) -> PyResult<(Vec<VariantTuple>, Bound<'py, PyDict>)> {
        let variants: Vec<Variant> = variants.into_iter().map(from_tuple).collect();
        let (ordered, found) =
            detached(py, || batch::results(&self.spec, variants).map_err(to_py))?;
        let d = convert::to_py(py, &found)?.cast_into::<PyDict>()?;
        Ok((ordered.into_iter().map(to_tuple).collect(), d))
    }

    fn __repr__(&self) -> String {
        format!(
            "<trackride study {:?}: {} parameters, {} variants>",
            self.spec.name,
            self.spec.parameters.len(),
            self.spec.variant_count()
        )
    }
}

/// A search handed out one generation at a time.
#[pyclass(module = "trackride", name = "_Generations")]
pub struct Generations {
    inner: EngineGenerations,
}

#[pymethods]
impl Generations {
    /// The next generation's `(id, x)` pairs, `None` when the budget is
    /// spent.
    fn ask(&mut self, study: &Study) -> PyResult<Option<Vec<PlannedVariant>>> {
        guarded(|| Ok(self.inner.ask(&study.spec)))
    }

    /// Tell the search the evaluated variants of the generation asked.
    fn tell(&mut self, study: &Study, variants: Vec<VariantTuple>) -> PyResult<()> {
        let variants: Vec<Variant> = variants.into_iter().map(from_tuple).collect();
        guarded(|| self.inner.tell(&study.spec, &variants).map_err(to_py))
    }
}
