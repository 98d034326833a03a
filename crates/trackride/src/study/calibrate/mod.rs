//! Model updating: the parameter values that make the model match targets.
//!
//! - [`spec`]: the calibration file (vehicle, free parameters with bounds,
//!   targets) and its validation.
//! - [`targets`]: modes (tracked by shape) and measured channels as
//!   relative residuals.
//! - [`least_squares`]: the bounded Levenberg–Marquardt solver.
//! - [`calibrate`] (here): the fit and its [`Calibration`] result.
//!
//! **Coordinates.** Parameter k with bounds `[lo_k, hi_k]` (values, or
//! factors for `scale_bounds`) is fitted in the unit coordinate
//! `u_k = (x_k − lo_k) / (hi_k − lo_k)`, so that a wheel rate and a mass
//! take comparable steps; the finite-difference step is [`FD_STEP`] in `u`
//! (central, one-sided at a bound).
//!
//! **Statistics at the optimum**, from the Jacobian `J` of the residuals in
//! `u`: with `m` residuals and `n` parameters, `σ² = F / (m − n)` (`F` the
//! final sum of squares) and the covariance `C_u = σ² (JᵀJ)⁻¹`; the standard
//! error of `x_k` is `(hi_k − lo_k) √(C_u)_kk` and the correlation
//! `C_kl / √(C_kk C_ll)`. When `m ≤ n` there is no residual degree of
//! freedom: the standard errors are `None` (the correlation, which needs no
//! `σ²`, is still given). When `JᵀJ` is singular (a singular value of `J`
//! at most [`IDENTIFIABILITY_RCOND`] times the largest) neither exists.
//!
//! **Identifiability.** For each singular value `σ_k ≤`
//! [`IDENTIFIABILITY_RCOND`] `σ₁` of `J`, the parameters that dominate its
//! right singular vector `v_k` (those with `v_ik² ≥ 0.25`, and always the
//! largest) are named in a warning: the targets cannot tell them apart (or
//! do not depend on them). A fitted parameter within `1e-9` (in `u`) of a
//! bound is warned about too: the best fit wants it beyond.

pub mod least_squares;
pub mod spec;
pub mod targets;

use serde::Serialize;
use thiserror::Error;

use crate::input::InputError;
use crate::linalg::LinalgError;
use crate::model::Model;
use crate::study::design::parameters::{self, Domain, Parameter};
use crate::vehicle::{PathError, Vehicle, VehicleDocument};

pub use least_squares::{Options, Termination};
pub use spec::{CalibrationSpec, load, parse};
pub use targets::{MeasuredQuantity, Row, Target, TargetError, Tracker};

/// Finite-difference step in the unit coordinate of each parameter.
pub const FD_STEP: f64 = 1e-6;

/// Relative singular value at or below which a direction counts as not
/// identifiable.
pub const IDENTIFIABILITY_RCOND: f64 = 1e-6;

/// Distance to a bound, in the unit coordinate, within which a fitted
/// parameter counts as on it.
pub const ON_BOUND: f64 = 1e-9;

/// Why a calibration fails.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum CalibrationError {
    /// A file is invalid.
    #[error(transparent)]
    Input(#[from] InputError),
    /// A target could not be evaluated.
    #[error(transparent)]
    Target(#[from] TargetError),
    /// A parameter could not be set (cannot happen for a validated spec).
    #[error(transparent)]
    Path(#[from] PathError),
    /// The statistics at the optimum failed.
    #[error("singular values of the Jacobian: {0}")]
    Linalg(#[from] LinalgError),
    /// The solver refused its setup.
    #[error("least squares: {0}")]
    Solver(String),
}

/// A fitted parameter.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FittedParameter {
    /// The path as written.
    pub path: String,
    /// The concrete fields it sets.
    pub fields: Vec<String>,
    /// `value` (`bounds`: every field set to the value) or `scale`
    /// (`scale_bounds`: a factor on each field's file value).
    pub kind: &'static str,
    /// Lower and upper bound (values or factors).
    pub bounds: [f64; 2],
    /// Initial value (the file's) or factor (1).
    pub initial: f64,
    /// Fitted value or factor.
    pub fitted: f64,
    /// Standard error of `fitted`, same unit; `None` when undefined (see
    /// the module documentation).
    pub std_error: Option<f64>,
    /// `lower` or `upper` when the fitted value is on that bound.
    pub at_bound: Option<&'static str>,
}

/// A row of the before/after table.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FittedTarget {
    /// What is compared (`hull bounce frequency`, `hull_cg RMS`).
    pub name: String,
    /// Unit of `target`, `initial` and `fitted`.
    pub unit: &'static str,
    /// Target value.
    pub target: f64,
    /// The initial vehicle's value.
    pub initial: f64,
    /// The fitted vehicle's value.
    pub fitted: f64,
    /// The row's weighted relative residual at the start ([`Row::residual`]).
    pub residual_initial: f64,
    /// The same at the optimum.
    pub residual_fitted: f64,
}

/// The result of a calibration.
#[derive(Clone, Debug, Serialize)]
pub struct Calibration {
    /// The calibration file.
    pub file: String,
    /// The vehicle it names.
    pub vehicle: String,
    /// The free parameters.
    pub parameters: Vec<FittedParameter>,
    /// Every compared quantity before and after.
    pub targets: Vec<FittedTarget>,
    /// Correlation matrix of the parameters (rows in parameter order), when
    /// defined.
    pub correlation: Option<Vec<Vec<f64>>>,
    /// Singular values of the Jacobian in the unit coordinates, largest first.
    pub singular_values: Vec<f64>,
    /// Sum of squared residuals at the start.
    pub cost_initial: f64,
    /// Sum of squared residuals at the optimum.
    pub cost_final: f64,
    /// Whether the solver converged.
    pub converged: bool,
    /// Why it stopped.
    pub termination: Termination,
    /// Jacobians computed.
    pub iterations: usize,
    /// Model evaluations.
    pub evaluations: usize,
    /// Residuals `m`.
    pub residual_count: usize,
    /// Unidentifiable parameters, parameters on a bound, no convergence.
    pub warnings: Vec<String>,
    /// The fitted vehicle file, each fitted field with provenance
    /// `calibrated to FILE: TARGETS`.
    #[serde(skip)]
    pub document: VehicleDocument,
}

/// The lower and upper coordinate of a calibration parameter.
fn range(p: &Parameter) -> (f64, f64) {
    match p.domain {
        Domain::Range { lo, hi } | Domain::Scale { lo, hi } => (lo, hi),
        Domain::Values(_) => unreachable!("calibration parameters have bounds"),
    }
}

/// The coordinates of unit point `u`.
fn coordinates(params: &[Parameter], u: &[f64]) -> Vec<f64> {
    params
        .iter()
        .zip(u)
        .map(|(p, &uk)| {
            let (lo, hi) = range(p);
            lo + uk * (hi - lo)
        })
        .collect()
}

/// The vehicle (and its model) at coordinates `x`.
fn vehicle_at(
    doc: &VehicleDocument,
    params: &[Parameter],
    x: &[f64],
) -> Result<(Vehicle, Model), CalibrationError> {
    let v = parameters::apply(doc, params, x, None)?.vehicle()?;
    let model = Model::from_vehicle(&v);
    Ok((v, model))
}

/// "hull bounce 2.38 Hz, hull_cg, seat RMS (manifest)": the targets in a few words.
pub fn describe_targets(targets: &[Target]) -> String {
    targets
        .iter()
        .map(|t| match t {
            Target::Mode(m) => match m.damping_ratio {
                Some(z) => format!("{} {} Hz ζ {z}", m.mode, m.frequency_hz),
                None => format!("{} {} Hz", m.mode, m.frequency_hz),
            },
            Target::Measured(m) => format!(
                "{} {} of {}",
                m.channels.join(", "),
                m.quantity.as_str(),
                m.manifest
            ),
        })
        .collect::<Vec<_>>()
        .join("; ")
}

/// The vehicle, parameters and targets of a calibration, ready to fit (a
/// [`CalibrationSpec`] or one built in code).
#[derive(Clone, Debug)]
pub struct Problem<'a> {
    /// The vehicle file.
    pub document: &'a VehicleDocument,
    /// Free parameters, each with `Domain::Range` or `Domain::Scale`.
    pub parameters: &'a [Parameter],
    /// Targets.
    pub targets: &'a [Target],
    /// Most iterations.
    pub max_iterations: usize,
    /// Provenance of the fitted fields.
    pub provenance: String,
}

impl<'a> Problem<'a> {
    /// The problem of a validated calibration file.
    pub fn of(spec: &'a CalibrationSpec) -> Self {
        let name = std::path::Path::new(&spec.file)
            .file_name()
            .map_or(spec.file.clone(), |n| n.to_string_lossy().into_owned());
        Self {
            document: &spec.vehicle.document,
            parameters: &spec.parameters,
            targets: &spec.targets,
            max_iterations: spec.max_iterations,
            provenance: format!("calibrated to {name}: {}", describe_targets(&spec.targets)),
        }
    }
}

/// Fit a validated calibration file ([`fit`] of [`Problem::of`]).
///
/// # Errors
/// As [`fit`].
pub fn calibrate(spec: &CalibrationSpec) -> Result<Calibration, CalibrationError> {
    let mut c = fit(&Problem::of(spec))?;
    c.file = spec.file.clone();
    c.vehicle = spec.vehicle.label.clone();
    Ok(c)
}

/// Fit the parameters of `problem` to its targets by bounded least squares
/// (see the module documentation for the coordinates and statistics).
///
/// # Errors
/// [`CalibrationError::Target`] when a target cannot be evaluated at the
/// initial vehicle or at a point of a finite difference;
/// [`CalibrationError::Input`] when a parameter value makes the vehicle
/// invalid there; [`CalibrationError::Linalg`] when the singular values
/// cannot be computed.
pub fn fit(problem: &Problem) -> Result<Calibration, CalibrationError> {
    let (doc, params, targets) = (problem.document, problem.parameters, problem.targets);
    let x0: Vec<f64> = params.iter().map(Parameter::baseline).collect();
    let u0: Vec<f64> = params
        .iter()
        .zip(&x0)
        .map(|(p, &x)| {
            let (lo, hi) = range(p);
            (x - lo) / (hi - lo)
        })
        .collect();
    let (v0, m0) = vehicle_at(doc, params, &x0)?;
    let tracker = Tracker::new(targets, &v0, &m0)?;
    let rows_at = |u: &[f64]| -> Result<Vec<Row>, CalibrationError> {
        let (v, model) = vehicle_at(doc, params, &coordinates(params, u))?;
        Ok(tracker.rows(targets, &v, &model)?)
    };
    let residuals = |u: &[f64]| -> Result<Vec<f64>, CalibrationError> {
        Ok(rows_at(u)?.into_iter().flat_map(|r| r.residuals).collect())
    };
    let n = params.len();
    let options = Options {
        max_iterations: problem.max_iterations,
        fd_step: FD_STEP,
        ..Options::default()
    };
    let sol = least_squares::minimize(residuals, &u0, &vec![0.0; n], &vec![1.0; n], &options)
        .map_err(|e| match e {
            least_squares::SolveError::Setup(s) => CalibrationError::Solver(s),
            least_squares::SolveError::Residuals(e) => e,
        })?;
    let rows0 = rows_at(&u0)?;
    let rows1 = rows_at(&sol.x)?;
    let x1 = coordinates(params, &sol.x);
    let m = sol.residuals.len();
    let (sigma, vectors) = least_squares::singular_values(&sol.jacobian)?;
    let inverse = least_squares::normal_inverse(&sigma, &vectors, IDENTIFIABILITY_RCOND);
    let s2 = (m > n).then(|| sol.cost / (m - n) as f64);
    let mut warnings = Vec::new();
    let fitted: Vec<FittedParameter> = params
        .iter()
        .enumerate()
        .map(|(k, p)| {
            let (lo, hi) = range(p);
            let at_bound = if sol.x[k] <= ON_BOUND {
                Some("lower")
            } else if sol.x[k] >= 1.0 - ON_BOUND {
                Some("upper")
            } else {
                None
            };
            if let Some(b) = at_bound {
                warnings.push(format!(
                    "{} is on its {b} bound {}: the best fit lies beyond it",
                    p.path,
                    if b == "lower" { lo } else { hi }
                ));
            }
            FittedParameter {
                path: p.path.clone(),
                fields: p.fields.iter().map(|f| f.0.clone()).collect(),
                kind: if p.is_scale() { "scale" } else { "value" },
                bounds: [lo, hi],
                initial: x0[k],
                fitted: x1[k],
                std_error: match (&inverse, s2) {
                    (Some(c), Some(s2)) => Some((hi - lo) * (s2 * c[(k, k)]).sqrt()),
                    _ => None,
                },
                at_bound,
            }
        })
        .collect();
    let correlation = inverse.as_ref().map(|c| {
        (0..n)
            .map(|i| {
                (0..n)
                    .map(|j| c[(i, j)] / (c[(i, i)] * c[(j, j)]).sqrt())
                    .collect()
            })
            .collect()
    });
    identifiability(params, &sigma, &vectors, &mut warnings);
    if !sol.termination.converged() {
        warnings.push(format!(
            "the solver did not converge: {}",
            sol.termination.describe()
        ));
    }
    let document = parameters::apply(doc, params, &x1, Some(&problem.provenance))?;
    let targets = rows0
        .iter()
        .zip(&rows1)
        .map(|(a, b)| FittedTarget {
            name: a.name.clone(),
            unit: a.unit,
            target: a.target,
            initial: a.model,
            fitted: b.model,
            residual_initial: a.residual(),
            residual_fitted: b.residual(),
        })
        .collect();
    Ok(Calibration {
        file: String::new(),
        vehicle: String::new(),
        parameters: fitted,
        targets,
        correlation,
        singular_values: sigma,
        cost_initial: sol.cost_initial,
        cost_final: sol.cost,
        converged: sol.termination.converged(),
        termination: sol.termination,
        iterations: sol.iterations,
        evaluations: sol.evaluations + 2,
        residual_count: m,
        warnings,
        document,
    })
}

/// Warnings for the directions the targets do not identify.
fn identifiability(
    params: &[Parameter],
    sigma: &[f64],
    vectors: &crate::linalg::Matrix,
    warnings: &mut Vec<String>,
) {
    let s1 = sigma.first().copied().unwrap_or(0.0);
    for (k, &s) in sigma.iter().enumerate() {
        if s > IDENTIFIABILITY_RCOND * s1 && s1 > 0.0 {
            continue;
        }
        let n = params.len();
        let big = (0..n)
            .max_by(|&a, &b| vectors[(a, k)].abs().total_cmp(&vectors[(b, k)].abs()))
            .unwrap_or(0);
        let names: Vec<&str> = (0..n)
            .filter(|&i| i == big || vectors[(i, k)].powi(2) >= 0.25)
            .map(|i| params[i].path.as_str())
            .collect();
        warnings.push(format!(
            "the targets cannot identify {} (singular value {:.3e} of the scaled Jacobian, {:.1e} of the largest): fix {} or add targets that depend on {}",
            names.join(" and "),
            s,
            if s1 > 0.0 { s / s1 } else { 0.0 },
            if names.len() == 1 { "it" } else { "some of them" },
            if names.len() == 1 { "it" } else { "them" },
        ));
    }
}
