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
use super::sampling::{self, SamplingError};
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
    /// The thread pool cannot be built.
    #[error("cannot start {jobs} worker threads: {reason}")]
    Threads {
        /// Threads asked for.
        jobs: usize,
        /// Why not.
        reason: String,
    },
}

/// The unit-cube points of a study's plan, in id order (grid, Latin
/// hypercube; a list parameter's coordinate is the middle of its level).
///
/// # Errors
/// [`ExecuteError::Sampling`] when the plan is empty or too large.
pub fn plan(spec: &StudySpec) -> Result<Vec<Vec<f64>>, ExecuteError> {
    let d = spec.parameters.len();
    Ok(match &spec.sampling {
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
        Sampling::Sobol { .. } | Sampling::Optimize { .. } => {
            unreachable!("planned by their own drivers")
        }
    })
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

/// Run the study's plan (grid or Latin hypercube) on `exec.jobs` threads:
/// every variant, in id order.
///
/// # Errors
/// [`ExecuteError`] when the plan cannot be made, a finished variant does
/// not belong to it, or the threads cannot start.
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
    pool.install(|| {
        let units = plan(spec)?;
        evaluate_points(spec, evaluator, &units, 1, exec)
    })
}
