//! What a finished study found: feasibility, Pareto ranks, the best
//! variant of each objective, the recommended variant, and the sensitivity
//! of every criterion to every parameter.

use serde::Serialize;

use super::execute::Variant;
use super::optimize::pareto::pareto_ranks;
use super::sensitivity::{self, SaltelliDesign};
use super::spec::{Sampling, StudySpec};

/// The best feasible variant of one objective.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Best {
    /// The objective's name.
    pub objective: String,
    /// The variant's id.
    pub id: usize,
    /// Its value of the objective.
    pub value: f64,
    /// Its parameter coordinates, by column name (path, or `PATH (scale)`).
    pub parameters: Vec<(String, f64)>,
}

/// The sensitivity of one criterion to one parameter.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Sensitivity {
    /// Parameter column.
    pub parameter: String,
    /// Objective or constraint name.
    pub objective: String,
    /// First-order Sobol' index (Sobol' sampling only).
    pub first_order: Option<f64>,
    /// Total Sobol' index (Sobol' sampling only).
    pub total: Option<f64>,
    /// Bootstrap confidence intervals `{first_order: [lo, hi], total: [lo,
    /// hi]}` (Sobol' sampling only).
    pub ci: Option<Intervals>,
    /// Standardised rank-regression coefficient (any sample; `None` when
    /// the regression is not defined, e.g. a constant criterion).
    pub srrc: Option<f64>,
    /// R² of the rank regression the coefficient comes from.
    pub srrc_r2: Option<f64>,
}

/// Bootstrap confidence intervals of the two Sobol' indices.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Intervals {
    /// Of the first-order index.
    pub first_order: [f64; 2],
    /// Of the total index.
    pub total: [f64; 2],
}

/// A finished study's findings.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct StudyResults {
    /// Per variant (id order): values present and every constraint met.
    pub feasible: Vec<bool>,
    /// Per variant: Pareto rank under constrained domination (Deb 2002:
    /// feasible before infeasible, infeasible by total violation), 1 = the
    /// first front; `None` for a failed variant.
    pub rank: Vec<Option<usize>>,
    /// Ids of the feasible non-dominated variants (the Pareto set), in id
    /// order.
    pub pareto: Vec<usize>,
    /// The best feasible variant of each objective, in objective order
    /// (ties to the lowest id); an objective with no feasible variant is
    /// left out.
    pub best: Vec<Best>,
    /// The recommended variant: with one objective its best; with several,
    /// the Pareto variant nearest the ideal point once each objective is
    /// scaled to [0, 1] over the Pareto set (ties to the lowest id).
    pub recommended: Option<usize>,
    /// Sensitivity of every criterion to every parameter (criterion-major).
    pub sensitivity: Vec<Sensitivity>,
    /// Notes on what could not be computed (indices of a constant
    /// criterion, failed variants left out of the Sobol' estimate).
    pub notes: Vec<String>,
}

/// Analyse `variants` (in id order, as [`super::execute::run`] returns
/// them) of `spec`.
pub fn analyse(spec: &StudySpec, variants: &[Variant]) -> StudyResults {
    let criteria: Vec<_> = spec.criteria().collect();
    let n_obj = spec.objectives.len();
    let feasible: Vec<bool> = variants
        .iter()
        .map(|v| {
            v.outcome.as_ref().is_ok_and(|vals| {
                criteria
                    .iter()
                    .zip(vals)
                    .all(|(c, &x)| c.violation(x) == 0.0)
            })
        })
        .collect();
    let objectives: Vec<Vec<f64>> = variants
        .iter()
        .map(|v| match &v.outcome {
            Ok(vals) => spec
                .objectives
                .iter()
                .zip(vals)
                .map(|(c, &x)| c.minimised(x))
                .collect(),
            Err(_) => vec![f64::NAN; n_obj],
        })
        .collect();
    let violation: Vec<f64> = variants
        .iter()
        .map(|v| match &v.outcome {
            Ok(vals) => criteria
                .iter()
                .zip(vals)
                .map(|(c, &x)| c.violation(x))
                .sum(),
            Err(_) => f64::INFINITY,
        })
        .collect();
    let ranks = pareto_ranks(&objectives, &violation);
    let rank: Vec<Option<usize>> = variants
        .iter()
        .zip(&ranks)
        .map(|(v, &r)| v.outcome.is_ok().then_some(r))
        .collect();
    let pareto: Vec<usize> = variants
        .iter()
        .enumerate()
        .filter(|(k, _)| feasible[*k] && rank[*k] == Some(1))
        .map(|(_, v)| v.id)
        .collect();
    let columns: Vec<String> = spec.parameters.iter().map(|p| p.column()).collect();
    let mut best = Vec::new();
    for (j, c) in spec.objectives.iter().enumerate() {
        let pick = (0..variants.len())
            .filter(|&k| feasible[k])
            .min_by(|&a, &b| {
                objectives[a][j]
                    .total_cmp(&objectives[b][j])
                    .then(a.cmp(&b))
            });
        if let Some(k) = pick {
            let v = &variants[k];
            best.push(Best {
                objective: c.name.clone(),
                id: v.id,
                value: v.outcome.as_ref().expect("feasible")[j],
                parameters: columns.iter().cloned().zip(v.x.iter().copied()).collect(),
            });
        }
    }
    let recommended = recommend(variants, &objectives, &feasible, &pareto);
    let (sensitivity, notes) = sensitivities(spec, variants, &columns);
    StudyResults {
        feasible,
        rank,
        pareto,
        best,
        recommended,
        sensitivity,
        notes,
    }
}

/// The Pareto variant nearest the ideal point in objectives scaled to
/// [0, 1] over the Pareto set.
fn recommend(
    variants: &[Variant],
    objectives: &[Vec<f64>],
    feasible: &[bool],
    pareto: &[usize],
) -> Option<usize> {
    let idx: Vec<usize> = (0..variants.len())
        .filter(|&k| feasible[k] && pareto.contains(&variants[k].id))
        .collect();
    let m = objectives.first().map_or(0, Vec::len);
    let (lo, hi): (Vec<f64>, Vec<f64>) = (0..m)
        .map(|j| {
            idx.iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &k| {
                    (l.min(objectives[k][j]), h.max(objectives[k][j]))
                })
        })
        .unzip();
    let distance = |k: usize| -> f64 {
        (0..m)
            .map(|j| {
                let span = hi[j] - lo[j];
                if span > 0.0 {
                    ((objectives[k][j] - lo[j]) / span).powi(2)
                } else {
                    0.0
                }
            })
            .sum()
    };
    idx.into_iter()
        .min_by(|&a, &b| distance(a).total_cmp(&distance(b)).then(a.cmp(&b)))
        .map(|k| variants[k].id)
}

/// Sobol' indices (Sobol' sampling) and SRRC (every sample) of every
/// criterion, with notes on what was left out.
fn sensitivities(
    spec: &StudySpec,
    variants: &[Variant],
    columns: &[String],
) -> (Vec<Sensitivity>, Vec<String>) {
    let mut out = Vec::new();
    let mut notes = Vec::new();
    let d = spec.parameters.len();
    let units: Vec<Vec<f64>> = variants
        .iter()
        .map(|v| {
            spec.parameters
                .iter()
                .zip(&v.x)
                .map(|(p, &x)| p.unit(x))
                .collect()
        })
        .collect();
    for (j, c) in spec.criteria().enumerate() {
        let y: Vec<f64> = variants
            .iter()
            .map(|v| v.outcome.as_ref().map_or(f64::NAN, |vals| vals[j]))
            .collect();
        let sobol = match &spec.sampling {
            Sampling::Sobol {
                samples,
                seed,
                bootstrap,
            } => match SaltelliDesign::new(*samples, d, *seed)
                .map_err(|e| e.to_string())
                .and_then(|design| {
                    design
                        .indices(&y, *bootstrap, 0.95, *seed)
                        .map_err(|e| e.to_string())
                }) {
                Ok(ix) => Some(ix),
                Err(e) => {
                    notes.push(format!("{}: no Sobol' indices: {e}", c.name));
                    None
                }
            },
            _ => None,
        };
        let srrc = match sensitivity::srrc(&units, &y) {
            Ok(s) => Some(s),
            Err(e) => {
                notes.push(format!("{}: no rank-regression coefficients: {e}", c.name));
                None
            }
        };
        for (k, col) in columns.iter().enumerate() {
            let s = sobol.as_ref().map(|ix| &ix.indices[k]);
            out.push(Sensitivity {
                parameter: col.clone(),
                objective: c.name.clone(),
                first_order: s.map(|s| s.first_order),
                total: s.map(|s| s.total),
                ci: s.map(|s| Intervals {
                    first_order: s.first_order_ci,
                    total: s.total_ci,
                }),
                srrc: srrc.as_ref().map(|r| r.coefficients[k]),
                srrc_r2: srrc.as_ref().map(|r| r.r_squared),
            });
        }
    }
    (out, notes)
}
