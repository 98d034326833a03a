//! Running a study: the variants of its plan evaluated in parallel, each
//! handed to the caller as soon as it is done (to be written before the
//! next), those a previous run finished taken as they are.
//!
//! The value of a variant depends only on its parameter coordinates, and a
//! plan only on the study file and its seed, so a study gives the same
//! variants whatever the number of threads and however often it was
//! interrupted and resumed.

use std::collections::HashMap;

use rayon::prelude::*;
use serde::Serialize;
use thiserror::Error;

use super::evaluate::{Evaluator, VariantError};
use super::optimize::cmaes::{Cmaes, CmaesSettings};
use super::optimize::nsga2::{Nsga2, Nsga2Settings};
use super::optimize::{Evaluation, OptimizeError};
use super::sampling::{self, SamplingError};
use super::sensitivity::{SaltelliDesign, SensitivityError};
use super::spec::{Sampling, StudySpec};

/// One evaluated variant.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Variant {
    /// Id, from 1 in plan order.
    pub id: usize,
    /// Parameter coordinates: values, or factors for a scale parameter.
    pub x: Vec<f64>,
    /// The criteria's values (objectives, then constraints), or why there
    /// are none.
    pub outcome: Result<Vec<f64>, VariantError>,
}

/// Why a study cannot run.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum ExecuteError {
    /// The plan cannot be made.
    #[error(transparent)]
    Sampling(#[from] SamplingError),
    /// A finished variant given to resume is not this study's.
    #[error(
        "variant {id} of the finished results has parameters {found:?}, but this study's plan gives {planned:?} (was the study file changed?)"
    )]
    Mismatch {
        /// The variant's id.
        id: usize,
        /// Its coordinates as recorded.
        found: Vec<f64>,
        /// Its coordinates in this plan.
        planned: Vec<f64>,
    },
    /// The Saltelli design cannot be made.
    #[error(transparent)]
    Sensitivity(#[from] SensitivityError),
    /// The search cannot be set up or refused a result.
    #[error(transparent)]
    Optimize(#[from] OptimizeError),
    /// The thread pool cannot be built.
    #[error("cannot start {jobs} worker threads: {reason}")]
    Threads {
        /// Threads asked for.
        jobs: usize,
        /// Why not.
        reason: String,
    },
}

/// The unit-cube points of a study's plan, in id order: the full
/// factorial (a list parameter's coordinate the middle of its level), the
/// Latin hypercube, or Saltelli's design on the scrambled Sobol' sequence
/// (A, B, then each AB_i, [`SaltelliDesign::points`]). A search
/// (`optimize`) has no plan: its points depend on the values found.
///
/// # Errors
/// [`ExecuteError::Sampling`] or [`ExecuteError::Sensitivity`] when the plan
/// is empty or too large.
pub fn plan(spec: &StudySpec) -> Result<Option<Vec<Vec<f64>>>, ExecuteError> {
    let d = spec.parameters.len();
    Ok(Some(match &spec.sampling {
        Sampling::Grid { levels } => {
            let mut points = sampling::full_factorial(levels)?;
            // full_factorial spaces levels i / (n − 1); a list parameter
            // reads its level from the middle of the stratum [i/n, (i+1)/n).
            for p in &mut points {
                for (k, u) in p.iter_mut().enumerate() {
                    if spec.parameters[k].levels().is_some() {
                        let n = levels[k];
                        let i = if n > 1 {
                            (*u * (n - 1) as f64).round()
                        } else {
                            0.0
                        };
                        *u = (i + 0.5) / n as f64;
                    }
                }
            }
            points
        }
        Sampling::Lhs { samples, seed } => sampling::latin_hypercube(*samples, d, *seed)?,
        Sampling::Sobol { samples, seed, .. } => SaltelliDesign::new(*samples, d, *seed)?.points(),
        Sampling::Optimize { .. } => return Ok(None),
    }))
}

/// The parameter coordinates of unit point `u`.
pub fn coordinates(spec: &StudySpec, u: &[f64]) -> Vec<f64> {
    spec.parameters
        .iter()
        .zip(u)
        .map(|(p, &uk)| p.coordinate(uk))
        .collect()
}

/// How to run.
pub struct Execution<'a> {
    /// Worker threads (at least 1).
    pub jobs: usize,
    /// Variants finished by an earlier run, by id: not evaluated again.
    pub done: HashMap<usize, Variant>,
    /// Called once for every variant evaluated now, from the worker that
    /// evaluated it, as soon as it is done.
    pub on_variant: &'a (dyn Fn(&Variant) + Sync),
}

/// Evaluate the variants of points `units` (ids `first_id`, `first_id + 1`,
/// …), taking those in `exec.done` as they are.
fn evaluate_points(
    spec: &StudySpec,
    evaluator: &Evaluator<'_>,
    units: &[Vec<f64>],
    first_id: usize,
    exec: &Execution<'_>,
) -> Result<Vec<Variant>, ExecuteError> {
    let planned: Vec<(usize, Vec<f64>)> = units
        .iter()
        .enumerate()
        .map(|(k, u)| (first_id + k, coordinates(spec, u)))
        .collect();
    for (id, x) in &planned {
        if let Some(v) = exec.done.get(id)
            && v.x != *x
        {
            return Err(ExecuteError::Mismatch {
                id: *id,
                found: v.x.clone(),
                planned: x.clone(),
            });
        }
    }
    Ok(planned
        .into_par_iter()
        .map(|(id, x)| {
            if let Some(v) = exec.done.get(&id) {
                return v.clone();
            }
            let outcome = evaluator.evaluate(&x);
            let v = Variant { id, x, outcome };
            (exec.on_variant)(&v);
            v
        })
        .collect())
}

/// Run the study on `exec.jobs` threads: every variant of its plan, or for
/// `optimize` every variant the search asks for (NSGA-II with several
/// objectives, CMA-ES from the vehicle file's values with one), in id order.
///
/// # Errors
/// [`ExecuteError`] when the plan or search cannot be made, a finished
/// variant does not belong to it, or the threads cannot start.
pub fn run(
    spec: &StudySpec,
    evaluator: &Evaluator<'_>,
    exec: &Execution<'_>,
) -> Result<Vec<Variant>, ExecuteError> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(exec.jobs.max(1))
        .build()
        .map_err(|e| ExecuteError::Threads {
            jobs: exec.jobs,
            reason: e.to_string(),
        })?;
    pool.install(|| match plan(spec)? {
        Some(units) => evaluate_points(spec, evaluator, &units, 1, exec),
        None => search(spec, evaluator, exec),
    })
}

/// A search in ask/tell form.
pub(super) enum Search {
    Many(Box<Nsga2>),
    One(Box<Cmaes>),
}

impl Search {
    pub(super) fn ask(&mut self) -> Option<Vec<Vec<f64>>> {
        match self {
            Search::Many(s) => s.ask(),
            Search::One(s) => s.ask(),
        }
    }

    pub(super) fn tell(&mut self, results: &[Evaluation]) -> Result<(), OptimizeError> {
        match self {
            Search::Many(s) => s.tell(results),
            Search::One(s) => s.tell(results),
        }
    }
}

/// What the search is told of a variant: its objectives (minimised) and
/// its total constraint violation (infinite for a failed variant).
pub fn evaluation(spec: &StudySpec, v: &Variant) -> Evaluation {
    match &v.outcome {
        Ok(vals) => Evaluation {
            objectives: spec
                .objectives
                .iter()
                .zip(vals)
                .map(|(c, &x)| c.minimised(x))
                .collect(),
            violation: spec
                .criteria()
                .zip(vals)
                .map(|(c, &x)| c.violation(x))
                .sum(),
        },
        Err(_) => Evaluation::failed(spec.objectives.len()),
    }
}

/// The search settings of `spec`: NSGA-II's population (the study's, or
/// `max(40, 4 d)`), or CMA-ES started at the vehicle file's values.
pub(super) fn start_search(spec: &StudySpec) -> Result<Search, ExecuteError> {
    let Sampling::Optimize {
        budget,
        population,
        seed,
    } = &spec.sampling
    else {
        unreachable!("a search is run for `optimize` only")
    };
    let d = spec.parameters.len();
    Ok(if spec.objectives.len() > 1 {
        let defaults = Nsga2Settings::for_dims(d);
        Search::Many(Box::new(Nsga2::new(
            d,
            spec.objectives.len(),
            Nsga2Settings {
                population: population.unwrap_or(defaults.population),
                budget: *budget,
                seed: *seed,
                ..defaults
            },
        )?))
    } else {
        let start: Vec<f64> = spec
            .parameters
            .iter()
            .map(|p| p.unit(p.baseline()))
            .collect();
        Search::One(Box::new(Cmaes::new(
            d,
            CmaesSettings {
                budget: *budget,
                seed: *seed,
                population: *population,
                start: Some(start),
                ..CmaesSettings::default()
            },
        )?))
    })
}

/// The search's batches, each evaluated in parallel and told back.
fn search(
    spec: &StudySpec,
    evaluator: &Evaluator<'_>,
    exec: &Execution<'_>,
) -> Result<Vec<Variant>, ExecuteError> {
    let mut s = start_search(spec)?;
    let mut all: Vec<Variant> = Vec::new();
    while let Some(batch) = s.ask() {
        let done = evaluate_points(spec, evaluator, &batch, all.len() + 1, exec)?;
        let told: Vec<Evaluation> = done.iter().map(|v| evaluation(spec, v)).collect();
        s.tell(&told)?;
        all.extend(done);
    }
    Ok(all)
}
