//! A study in pieces, for a caller that spreads its variants over
//! processes or machines (the Python package's Dask path): the study as a
//! self-contained text a worker parses without the study's files, the plan
//! as `(id, x)` pairs, a slice of them evaluated by the engine's study loop,
//! a search handed out one generation at a time, and the results of a
//! complete list of variants.
//!
//! A variant's value depends only on its coordinates, so evaluating the
//! plan in slices, in any order and on any machine, gives the variants
//! [`super::execute::run`] gives, and [`results()`] the same
//! [`StudyResults`].

use std::path::Path;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use thiserror::Error;

use super::evaluate::Evaluator;
use super::execute::{self, ExecuteError, Search, Variant};
use super::optimize::Evaluation;
use super::results::{self, StudyResults};
use super::source::VehicleSource;
use super::spec::{Preloaded, StudySpec};
use crate::input::{FileCtx, InputError};
use crate::study::course::{self, LoadedCourse};
use crate::terrain::Course;
use crate::vehicle::VehicleDocument;

/// A study with the text of every file it names: what a worker needs to
/// evaluate its variants with no shared file system.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PortableStudy {
    /// The study file as named (in messages).
    pub file: String,
    /// The folder its relative paths start from.
    pub base_dir: String,
    /// The study file's text.
    pub text: String,
    /// The vehicle's label (`vehicles/bmp2.toml (embedded)` or its path).
    pub vehicle_label: String,
    /// The vehicle file's text.
    pub vehicle_text: String,
    /// The courses of its run metrics.
    pub courses: Vec<PortableCourse>,
}

/// A course of a [`PortableStudy`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PortableCourse {
    /// The name as the study file writes it.
    pub name: String,
    /// `NAME (embedded)` or the course file's path.
    pub label: String,
    /// The course file's text.
    pub text: String,
}

/// Why the pieces of a study do not fit together.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum BatchError {
    /// The plan or search cannot be made or refused a result.
    #[error(transparent)]
    Execute(#[from] ExecuteError),
    /// A variant of the plan (or of the generation told) is missing.
    #[error("variant {id} of the study is missing from the results given")]
    Missing {
        /// Its id.
        id: usize,
    },
    /// A variant that is not the study's (an id outside the plan, or twice).
    #[error("variant {id} is not one of the study's (outside the plan, or given twice)")]
    Unexpected {
        /// Its id.
        id: usize,
    },
    /// The evaluator cannot be prepared (the Wk filter at a run's rate).
    #[error("cannot prepare the study's evaluation: {0}")]
    Evaluator(String),
}

/// The label [`course::load_course`] gives an embedded course.
fn embedded_label(name: &str) -> String {
    format!("{name} (embedded)")
}

impl PortableStudy {
    /// The study and the text of every file it read.
    pub fn of(spec: &StudySpec, base_dir: &Path) -> Self {
        Self {
            file: spec.file.clone(),
            base_dir: base_dir.display().to_string(),
            text: spec.text.clone(),
            vehicle_label: spec.vehicle.label.clone(),
            vehicle_text: spec.vehicle.text.clone(),
            courses: spec
                .courses
                .iter()
                .map(|(name, c)| PortableCourse {
                    name: name.clone(),
                    label: c.label.clone(),
                    text: c.text.clone(),
                })
                .collect(),
        }
    }

    /// As TOML text.
    pub fn to_toml(&self) -> String {
        toml::to_string(self).expect("strings serialize")
    }

    /// From the text [`PortableStudy::to_toml`] wrote (`file` names it in
    /// messages).
    ///
    /// # Errors
    /// [`InputError`] when the text is not such a study.
    pub fn from_toml(text: &str, file: &str) -> Result<Self, InputError> {
        FileCtx::new(file, text).parse_toml()
    }

    /// The validated study, its vehicle and courses parsed from the texts
    /// carried (a course file's profile CSV, if any, is still read from
    /// its path).
    ///
    /// # Errors
    /// [`InputError`] when a text is not valid (it was when it was made,
    /// so only a changed text or engine fails here).
    pub fn spec(&self) -> Result<StudySpec, InputError> {
        let document = VehicleDocument::from_toml_str(&self.vehicle_text, &self.vehicle_label)?;
        let mut courses = Vec::new();
        for c in &self.courses {
            let loaded = if c.label == embedded_label(&c.name) {
                course::load_course(&c.name).map_err(|e| match e {
                    course::CourseError::Input(i) => i,
                    other => InputError::Invalid {
                        file: c.label.clone(),
                        path: "course".into(),
                        line: 0,
                        column: 0,
                        reason: other.to_string(),
                    },
                })?
            } else {
                LoadedCourse {
                    course: Course::from_toml_str(&c.text, &c.label, Path::new(&c.label).parent())?,
                    label: c.label.clone(),
                    text: c.text.clone(),
                }
            };
            courses.push((c.name.clone(), loaded));
        }
        let preloaded = Preloaded {
            vehicle: Some(VehicleSource {
                document,
                text: self.vehicle_text.clone(),
                label: self.vehicle_label.clone(),
            }),
            courses,
        };
        StudySpec::from_toml_with(
            &self.text,
            &self.file,
            Path::new(&self.base_dir),
            &preloaded,
        )
    }
}

/// A planned variant: its id (from 1) and its parameter coordinates.
pub type PlannedVariant = (usize, Vec<f64>);

/// The plan as `(id, x)` pairs in id order (ids from 1, `x` the parameter
/// coordinates of [`execute::coordinates`]); `None` for a search
/// (`optimize`), whose points come from [`Generations`].
///
/// # Errors
/// As [`execute::plan`].
pub fn planned(spec: &StudySpec) -> Result<Option<Vec<PlannedVariant>>, ExecuteError> {
    Ok(execute::plan(spec)?.map(|units| {
        units
            .iter()
            .enumerate()
            .map(|(k, u)| (k + 1, execute::coordinates(spec, u)))
            .collect()
    }))
}

/// Evaluate the variants `slice` (pairs of [`planned`] or of a
/// [`Generations::ask`]) on `jobs` threads, in the slice's order.
///
/// # Errors
/// [`BatchError::Evaluator`] when the evaluation cannot be prepared,
/// [`ExecuteError::Threads`] when the threads cannot start. A variant that
/// fails is a variant with an error, not an error of the slice.
pub fn evaluate_slice(
    spec: &StudySpec,
    slice: &[(usize, Vec<f64>)],
    jobs: usize,
) -> Result<Vec<Variant>, BatchError> {
    let evaluator = Evaluator::new(spec).map_err(BatchError::Evaluator)?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs.max(1))
        .build()
        .map_err(|e| ExecuteError::Threads {
            jobs,
            reason: e.to_string(),
        })?;
    Ok(pool.install(|| {
        slice
            .par_iter()
            .map(|(id, x)| Variant {
                id: *id,
                x: x.clone(),
                outcome: evaluator.evaluate(x),
            })
            .collect()
    }))
}

/// An `optimize` study's search, one generation at a time: ask for the
/// generation's `(id, x)` pairs, evaluate them anywhere, tell the
/// variants back. The generations, and so the variants, are those of
/// [`execute::run`].
pub struct Generations {
    search: Search,
    /// The pairs asked and not yet told.
    pending: Vec<(usize, Vec<f64>)>,
    /// Variants asked so far.
    asked: usize,
}

impl Generations {
    /// The search of `spec`; `None` for a study with a plan.
    ///
    /// # Errors
    /// [`ExecuteError::Optimize`] when the search cannot be set up.
    pub fn new(spec: &StudySpec) -> Result<Option<Self>, ExecuteError> {
        if execute::plan(spec)?.is_some() {
            return Ok(None);
        }
        Ok(Some(Self {
            search: execute::start_search(spec)?,
            pending: Vec::new(),
            asked: 0,
        }))
    }

    /// The next generation as `(id, x)` pairs, `None` when the budget is
    /// spent. A generation asked must be told before the next is asked; a
    /// second ask hands out the pending one again.
    pub fn ask(&mut self, spec: &StudySpec) -> Option<Vec<(usize, Vec<f64>)>> {
        if !self.pending.is_empty() {
            return Some(self.pending.clone());
        }
        let units = self.search.ask()?;
        self.pending = units
            .iter()
            .enumerate()
            .map(|(k, u)| (self.asked + k + 1, execute::coordinates(spec, u)))
            .collect();
        self.asked += units.len();
        Some(self.pending.clone())
    }

    /// Tell the search the evaluated variants of the pending generation
    /// (in any order).
    ///
    /// # Errors
    /// [`BatchError::Missing`] or [`BatchError::Unexpected`] when the
    /// variants are not exactly the generation's, [`ExecuteError::Mismatch`]
    /// when one has other coordinates, [`ExecuteError::Optimize`] when the
    /// search refuses them.
    pub fn tell(&mut self, spec: &StudySpec, variants: &[Variant]) -> Result<(), BatchError> {
        let ordered = in_order(&self.pending, variants)?;
        let told: Vec<Evaluation> = ordered
            .iter()
            .map(|v| execute::evaluation(spec, v))
            .collect();
        self.search.tell(&told).map_err(ExecuteError::from)?;
        self.pending.clear();
        Ok(())
    }
}

/// `variants` in the order of `expected`, each checked against its pair.
fn in_order<'v>(
    expected: &[(usize, Vec<f64>)],
    variants: &'v [Variant],
) -> Result<Vec<&'v Variant>, BatchError> {
    let first = expected.first().map_or(1, |p| p.0);
    let mut slots: Vec<Option<&Variant>> = vec![None; expected.len()];
    for v in variants {
        let k = v.id.wrapping_sub(first);
        if v.id < first || k >= expected.len() || slots[k].is_some() {
            return Err(BatchError::Unexpected { id: v.id });
        }
        if v.x != expected[k].1 {
            return Err(ExecuteError::Mismatch {
                id: v.id,
                found: v.x.clone(),
                planned: expected[k].1.clone(),
            }
            .into());
        }
        slots[k] = Some(v);
    }
    slots
        .into_iter()
        .zip(expected)
        .map(|(s, (id, _))| s.ok_or(BatchError::Missing { id: *id }))
        .collect()
}

/// The findings of a study from every one of its variants (in any order):
/// for a plan, each of its variants once with its planned coordinates; for
/// a search, the variants of every generation. The same
/// [`StudyResults`] as [`results::analyse`] of [`execute::run`]'s variants;
/// the variants are returned in id order beside them.
///
/// # Errors
/// [`BatchError::Missing`], [`BatchError::Unexpected`] or
/// [`ExecuteError::Mismatch`] when the variants are not the plan's.
pub fn results(
    spec: &StudySpec,
    mut variants: Vec<Variant>,
) -> Result<(Vec<Variant>, StudyResults), BatchError> {
    match planned(spec)? {
        Some(plan) => {
            let ordered: Vec<Variant> = in_order(&plan, &variants)?.into_iter().cloned().collect();
            variants = ordered;
        }
        None => {
            variants.sort_by_key(|v| v.id);
            for (k, v) in variants.iter().enumerate() {
                if v.id != k + 1 {
                    return Err(if v.id > k + 1 {
                        BatchError::Missing { id: k + 1 }
                    } else {
                        BatchError::Unexpected { id: v.id }
                    });
                }
            }
        }
    }
    let found = results::analyse(spec, &variants);
    Ok((variants, found))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::study::design::execute::Execution;
    use std::collections::HashMap;

    const STUDY: &str = r#"
name = "batch"
vehicle = "bmp2"

[[parameters]]
path = "suspensions.front_damped.damper.compression_n_s_per_m"
range = [2000, 9000]

[[parameters]]
path = "hull.mass_kg"
scale = [0.9, 1.1]

[sampling]
method = "lhs"
samples = 6
seed = 3

[[objectives]]
name = "seat_rms"
metric = "rms"
channel = "accel_seat"
course = "sine-7m"
speed_kmh = 15
duration_s = 4
dt_s = 0.002

[[objectives]]
name = "pitch_hz"
metric = "mode_frequency_hz"
mode = "hull pitch"
goal = "maximize"
"#;

    fn serial(spec: &StudySpec) -> Vec<Variant> {
        let evaluator = Evaluator::new(spec).unwrap();
        execute::run(
            spec,
            &evaluator,
            &Execution {
                jobs: 1,
                done: HashMap::new(),
                on_variant: &|_| {},
            },
        )
        .unwrap()
    }

    #[test]
    fn slices_in_any_order_give_the_serial_study() {
        let spec = StudySpec::from_toml_str(STUDY, "batch.toml", Path::new(".")).unwrap();
        let want = serial(&spec);
        let plan = planned(&spec).unwrap().unwrap();
        assert_eq!(plan.len(), 6);
        // A worker parses the portable text alone.
        let portable = PortableStudy::of(&spec, Path::new("."));
        let back = PortableStudy::from_toml(&portable.to_toml(), "<portable>").unwrap();
        assert_eq!(back, portable);
        let worker = back.spec().unwrap();
        let mut got = evaluate_slice(&worker, &plan[3..], 2).unwrap();
        got.extend(evaluate_slice(&worker, &plan[..3], 1).unwrap());
        let (ordered, found) = results(&spec, got).unwrap();
        assert_eq!(ordered, want);
        assert_eq!(found, results::analyse(&spec, &want));
    }

    #[test]
    fn incomplete_or_foreign_variants_are_refused() {
        let spec = StudySpec::from_toml_str(STUDY, "batch.toml", Path::new(".")).unwrap();
        let plan = planned(&spec).unwrap().unwrap();
        let mut got = evaluate_slice(&spec, &plan[..5], 1).unwrap();
        assert_eq!(
            results(&spec, got.clone()).unwrap_err(),
            BatchError::Missing { id: 6 }
        );
        got.push(got[0].clone());
        assert_eq!(
            results(&spec, got.clone()).unwrap_err(),
            BatchError::Unexpected { id: 1 }
        );
        got.pop();
        got[0].x[0] += 1.0;
        assert!(matches!(
            results(&spec, got).unwrap_err(),
            BatchError::Execute(ExecuteError::Mismatch { id: 1, .. })
        ));
    }

    #[test]
    fn generations_give_the_serial_search() {
        let text = STUDY.replace(
            "method = \"lhs\"\nsamples = 6\nseed = 3",
            "method = \"optimize\"\nbudget = 12\npopulation = 6\nseed = 5",
        );
        // One objective: CMA-ES.
        let text = text.replace(
            "[[objectives]]\nname = \"pitch_hz\"",
            "[[constraints]]\nname = \"pitch_hz\"\nmin = 0.1",
        );
        let text = text.replace("goal = \"maximize\"\n", "");
        let spec = StudySpec::from_toml_str(&text, "opt.toml", Path::new(".")).unwrap();
        let want = serial(&spec);
        assert_eq!(want.len(), 12);
        let mut g = Generations::new(&spec).unwrap().expect("a search");
        let mut all = Vec::new();
        while let Some(batch) = g.ask(&spec) {
            let mut done = evaluate_slice(&spec, &batch, 2).unwrap();
            done.reverse();
            g.tell(&spec, &done).unwrap();
            all.extend(done);
        }
        let (ordered, found) = results(&spec, all).unwrap();
        assert_eq!(ordered, want);
        assert_eq!(found, results::analyse(&spec, &want));
        assert!(
            Generations::new(&StudySpec::from_toml_str(STUDY, "b.toml", Path::new(".")).unwrap())
                .unwrap()
                .is_none()
        );
    }
}
