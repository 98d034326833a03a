//! Search of the unit cube `[0, 1]^d` for the best designs, in ask/tell
//! form: the optimiser hands out a batch of points, the caller evaluates
//! them (in parallel, recording each one) and tells the results back in
//! the batch's order. Every objective is minimised (a study negates the
//! goals it maximises); a study maps the cube onto its parameters' ranges.
//! Coordinates and objectives carry no units here.
//!
//! - [`pareto`]: constrained non-dominated sorting and crowding distance
//!   (Deb, Pratap, Agarwal & Meyarivan 2002), beside a brute-force
//!   reference filter.
//! - [`nsga2`]: NSGA-II for two or more objectives with constraints.
//! - [`cmaes`]: CMA-ES for one objective on the cube (Hansen 2016), with a
//!   closure driver [`cmaes::minimize`].
//!
//! The sequence of asked points depends only on the seed and on the values
//! told back, never on the order in which the caller's threads finish. The
//! random numbers come from the crate's SplitMix64 and the transcendental
//! functions from the pure-Rust `libm`, so a seed gives the same points on
//! every platform, and a resumed study that tells the recorded values again
//! is asked the same points.

use thiserror::Error;

use super::sampling::MAX_POINTS;

pub mod cmaes;
mod jacobi;
pub mod nsga2;
pub mod pareto;

/// Why an optimiser cannot be made, or cannot take the results it is told.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum OptimizeError {
    /// A search needs at least one dimension.
    #[error("a search needs at least one parameter")]
    NoDimensions,
    /// A multi-objective search needs at least one objective.
    #[error("a search needs at least one objective")]
    NoObjectives,
    /// A population out of range: NSGA-II's must be even (offspring come
    /// in pairs), at least 4 (a binary tournament needs a choice) and at
    /// most [`MAX_POINTS`]; CMA-ES's λ at least 2.
    #[error(
        "a population of {population} points: NSGA-II needs an even number from 4 to {MAX_POINTS}, CMA-ES at least 2"
    )]
    Population {
        /// The population asked for.
        population: usize,
    },
    /// The budget does not cover the first batch.
    #[error("a budget of {budget} evaluations is smaller than one batch of {batch}")]
    Budget {
        /// Evaluations allowed.
        budget: usize,
        /// Size of the first batch.
        batch: usize,
    },
    /// A setting outside its domain (a negative distribution index, a
    /// probability outside [0, 1], a non-positive step size, …).
    #[error("setting {name} = {value} is out of range: {reason}")]
    Setting {
        /// Name of the setting.
        name: &'static str,
        /// Its value.
        value: f64,
        /// What it should be.
        reason: &'static str,
    },
    /// A start point outside the cube or of the wrong length.
    #[error("the start point must have {dims} coordinates in [0, 1]")]
    StartPoint {
        /// Dimensions of the search.
        dims: usize,
    },
    /// `tell` without a batch asked and not yet told.
    #[error("no batch is waiting for results: call ask first")]
    NoBatch,
    /// `tell` with a different number of results than points asked.
    #[error("the batch has {expected} points but {got} results were told")]
    BatchLength {
        /// Points in the batch.
        expected: usize,
        /// Results told.
        got: usize,
    },
    /// A result with the wrong number of objectives.
    #[error("result {index} has {got} objectives, the search has {expected}")]
    ObjectiveCount {
        /// Position of the result in the batch.
        index: usize,
        /// Objectives of the search.
        expected: usize,
        /// Objectives in the result.
        got: usize,
    },
    /// A negative constraint violation.
    #[error("result {index} has a negative constraint violation {value}")]
    Violation {
        /// Position of the result in the batch.
        index: usize,
        /// The violation told.
        value: f64,
    },
}

/// The result of evaluating one point: its objectives (all minimised) and
/// its total constraint violation `Σ_j max(0, g_j)` over the constraints
/// `g_j ≤ 0` (0 for a feasible point; `f64::INFINITY` for a point whose
/// evaluation failed, whose objectives are then ignored).
///
/// A NaN objective or a NaN violation makes the point count as failed.
#[derive(Debug, Clone, PartialEq)]
pub struct Evaluation {
    /// Objective values, to be minimised.
    pub objectives: Vec<f64>,
    /// Total constraint violation, ≥ 0; 0 = feasible, ∞ = failed.
    pub violation: f64,
}

impl Evaluation {
    /// A feasible point with these objectives.
    pub fn feasible(objectives: Vec<f64>) -> Self {
        Self {
            objectives,
            violation: 0.0,
        }
    }

    /// A point whose evaluation failed (unstable, refused): `objectives`
    /// NaN values and an infinite violation, so it ranks behind every
    /// other point.
    pub fn failed(objectives: usize) -> Self {
        Self {
            objectives: vec![f64::NAN; objectives],
            violation: f64::INFINITY,
        }
    }

    /// True when the evaluation failed: an infinite or NaN violation, or a
    /// NaN objective.
    pub fn is_failed(&self) -> bool {
        self.violation.is_nan()
            || self.violation == f64::INFINITY
            || self.objectives.iter().any(|f| f.is_nan())
    }
}

/// Checks a batch of results against the batch asked: its length, the
/// objective count of every result that did not fail, and the sign of
/// every violation.
fn check_results(
    results: &[Evaluation],
    batch: usize,
    objectives: usize,
) -> Result<(), OptimizeError> {
    if results.len() != batch {
        return Err(OptimizeError::BatchLength {
            expected: batch,
            got: results.len(),
        });
    }
    for (index, r) in results.iter().enumerate() {
        if r.violation < 0.0 {
            return Err(OptimizeError::Violation {
                index,
                value: r.violation,
            });
        }
        if !r.is_failed() && r.objectives.len() != objectives {
            return Err(OptimizeError::ObjectiveCount {
                index,
                expected: objectives,
                got: r.objectives.len(),
            });
        }
    }
    Ok(())
}

/// A standard normal variate by the Box–Muller transform (Box & Muller
/// 1958): `√(−2 ln u₁) cos(2π u₂)` with `u₁` in (0, 1].
fn standard_normal(rng: &mut crate::terrain::rng::SplitMix64) -> f64 {
    let u1 = 1.0 - rng.next_f64();
    let u2 = rng.next_f64();
    libm::sqrt(-2.0 * libm::log(u1)) * libm::cos(std::f64::consts::TAU * u2)
}
