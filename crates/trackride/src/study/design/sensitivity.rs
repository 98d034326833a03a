//! How much each input of a design study moves an output.
//!
//! - [`SaltelliDesign`]: the sampling design of Saltelli's scheme (matrices
//!   `A`, `B` and the `d` matrices `AB_i`) on one scrambled Sobol' sequence,
//!   and [`SaltelliDesign::indices`], first-order and total Sobol' indices
//!   (Saltelli et al. 2010, Jansen 1999) with bootstrap percentile intervals.
//! - [`srrc`]: standardised rank-regression coefficients from any sample
//!   (Iman & Conover 1979; Saltelli et al., *Global Sensitivity Analysis:
//!   The Primer*, 2008, §1.2.4).
//!
//! Inputs are coordinates on the unit cube as [`super::sampling`] makes
//! them; the indices do not depend on how a study maps them onto parameter
//! ranges (any monotone map of one coordinate at a time).

use serde::Serialize;
use thiserror::Error;

use super::sampling::{MAX_POINTS, SamplingError, sobol};
use crate::linalg::{Matrix, solve};
use crate::terrain::rng::SplitMix64;

/// Fewest base rows with finite outputs that [`SaltelliDesign::indices`]
/// accepts: below this, the variance and the bootstrap are meaningless.
pub const MIN_BASE_ROWS: usize = 8;

/// Why sensitivity indices cannot be computed.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum SensitivityError {
    /// The Sobol' sequence under the design cannot be made.
    #[error(transparent)]
    Sampling(#[from] SamplingError),
    /// The outputs do not match the design's points one to one.
    #[error("the design has {expected} points but {got} outputs were given")]
    OutputCount {
        /// Points of the design, `N (d + 2)`.
        expected: usize,
        /// Outputs given.
        got: usize,
    },
    /// Too many base rows were dropped for non-finite outputs.
    #[error(
        "only {usable} of {base} base rows have a finite output at every point of the row, \
         fewer than {min}"
    )]
    TooFewBaseRows {
        /// Base rows whose `A`, `B` and every `AB_i` output are finite.
        usable: usize,
        /// Base rows of the design, `N`.
        base: usize,
        /// [`MIN_BASE_ROWS`].
        min: usize,
    },
    /// The output does not vary over the usable rows of `A` and `B`, so
    /// the indices `V_i / V` are undefined.
    #[error("the output has zero variance over the usable rows of A and B")]
    ZeroVariance,
    /// The confidence level is not strictly between 0 and 1.
    #[error("confidence {confidence} is not strictly between 0 and 1")]
    BadConfidence {
        /// The level given.
        confidence: f64,
    },
    /// No bootstrap resample was asked for.
    #[error("the bootstrap needs at least one resample")]
    NoResamples,
    /// [`srrc`] was given a different number of points and outputs.
    #[error("{points} points but {outputs} outputs")]
    LengthMismatch {
        /// Points given.
        points: usize,
        /// Outputs given.
        outputs: usize,
    },
    /// [`srrc`] was given points without coordinates.
    #[error("the points have no coordinates")]
    NoInputs,
    /// [`srrc`] was given points with different numbers of coordinates.
    #[error("point {row} has {got} coordinates, point 0 has {expected}")]
    Ragged {
        /// The first point that differs.
        row: usize,
        /// Coordinates of point 0.
        expected: usize,
        /// Coordinates of point `row`.
        got: usize,
    },
    /// An input coordinate is NaN or infinite.
    #[error("input {column} of point {row} is {value}, not finite")]
    NonFiniteInput {
        /// Point.
        row: usize,
        /// Input (0-based).
        column: usize,
        /// The value.
        value: f64,
    },
    /// Too few rows with a finite output for the rank regression.
    #[error("{usable} rows with a finite output for {dims} inputs; the regression needs {min}")]
    TooFewRows {
        /// Rows with a finite output.
        usable: usize,
        /// Inputs.
        dims: usize,
        /// `dims + 2`.
        min: usize,
    },
    /// An input takes one value on every usable row.
    #[error("input {column} is constant over the usable rows")]
    ConstantInput {
        /// Input (0-based).
        column: usize,
    },
    /// The output takes one value on every usable row.
    #[error("the output is constant over the usable rows")]
    ConstantOutput,
    /// The rank-transformed inputs are linearly dependent.
    #[error("the ranks of the inputs are collinear: no unique regression")]
    Collinear,
}

/// Sobol' indices of one input, with bootstrap percentile intervals.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct SobolIndex {
    /// First-order index `S_i = V[E(f | x_i)] / V(f)`.
    pub first_order: f64,
    /// Total index `S_Ti = E[V(f | x_~i)] / V(f)`.
    pub total: f64,
    /// Percentile interval of `S_i` at [`SobolIndices::confidence`].
    pub first_order_ci: [f64; 2],
    /// Percentile interval of `S_Ti` at [`SobolIndices::confidence`].
    pub total_ci: [f64; 2],
}

/// What [`SaltelliDesign::indices`] found.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SobolIndices {
    /// One entry per input, in the design's dimension order.
    pub indices: Vec<SobolIndex>,
    /// `V(f)` over the usable rows of `A` and `B` (output units squared).
    pub variance: f64,
    /// Base rows used (all their `d + 2` outputs finite).
    pub base_rows_used: usize,
    /// Base rows dropped for a non-finite output.
    pub base_rows_dropped: usize,
    /// Bootstrap resamples behind the intervals (a resample whose output
    /// happens to have zero variance gives no estimate and is not counted).
    pub resamples: usize,
    /// Confidence level of the intervals.
    pub confidence: f64,
}

/// Saltelli's sampling design for `N` base points in `d` dimensions.
///
/// One scrambled Sobol' sequence of `N` points in `2d` dimensions
/// ([`sobol()`], seeded) gives `A` (its first `d` coordinates) and `B` (the
/// last `d`); `AB_i` is `A` with column `i` taken from `B` (A. Saltelli et
/// al., "Variance based sensitivity analysis of model output. Design and
/// estimator for the total sensitivity index", Comput. Phys. Commun. 181
/// (2010) 259–270). The model is evaluated at the `N (d + 2)` points of
/// [`SaltelliDesign::points`]. `N` a power of two keeps the Sobol' nets
/// balanced.
#[derive(Clone, Debug)]
pub struct SaltelliDesign {
    /// Base points `N`.
    pub base: usize,
    /// Inputs `d`.
    pub dims: usize,
    a: Vec<Vec<f64>>,
    b: Vec<Vec<f64>>,
}

impl SaltelliDesign {
    /// The design for `base` points in `dims` dimensions from `seed`.
    ///
    /// # Errors
    /// [`SensitivityError::Sampling`] with [`SamplingError::Empty`] for
    /// `base = 0` or `dims = 0`, [`SamplingError::TooMany`] when
    /// `N (d + 2)` exceeds [`MAX_POINTS`], or
    /// [`SamplingError::TooManyDimensions`] when `2d` exceeds the Sobol'
    /// table.
    pub fn new(base: usize, dims: usize, seed: u64) -> Result<Self, SensitivityError> {
        if base == 0 || dims == 0 {
            return Err(SamplingError::Empty.into());
        }
        let points = dims
            .checked_add(2)
            .and_then(|groups| groups.checked_mul(base))
            .unwrap_or(usize::MAX);
        if points > MAX_POINTS {
            return Err(SamplingError::TooMany { points }.into());
        }
        let joint = sobol(base, 2 * dims, seed)?;
        let a = joint.iter().map(|p| p[..dims].to_vec()).collect();
        let b = joint.iter().map(|p| p[dims..].to_vec()).collect();
        Ok(Self { base, dims, a, b })
    }

    /// Points of the design, `N (d + 2)`.
    pub fn point_count(&self) -> usize {
        self.base * (self.dims + 2)
    }

    /// Every point of the design on `[0, 1)^d`, in this order: the `N` rows
    /// of `A`, the `N` rows of `B`, then the `N` rows of `AB_1`, …, `AB_d`
    /// (point `(2 + i) N + j` is row `j` of `A` with coordinate `i` from row
    /// `j` of `B`, `i` 0-based). [`SaltelliDesign::indices`] reads outputs in
    /// the same order.
    pub fn points(&self) -> Vec<Vec<f64>> {
        let mut out = Vec::with_capacity(self.point_count());
        out.extend(self.a.iter().cloned());
        out.extend(self.b.iter().cloned());
        for i in 0..self.dims {
            for (a, b) in self.a.iter().zip(&self.b) {
                let mut p = a.clone();
                p[i] = b[i];
                out.push(p);
            }
        }
        out
    }

    /// First-order and total Sobol' indices of the output `f` from its
    /// values at [`SaltelliDesign::points`] (same order), with bootstrap
    /// percentile intervals.
    ///
    /// With `f_A`, `f_B`, `f_ABi` the outputs of base row `j` in `A`, `B`,
    /// `AB_i`, over the `N'` usable rows:
    ///
    /// - `V = (1 / 2N') Σ_j [(f_A − f_0)² + (f_B − f_0)²]`, the variance
    ///   over `A` and `B` together, `f_0` their mean;
    /// - first order (Saltelli et al. 2010, Table 2 (b)):
    ///   `S_i = (1/N') Σ_j (f_B − f_0) (f_ABi − f_A) / V`;
    /// - total (M. J. W. Jansen, "Analysis of variance designs for model
    ///   output", Comput. Phys. Commun. 117 (1999) 35–43; Saltelli et al.
    ///   2010, Table 2 (f)): `S_Ti = (1/2N') Σ_j (f_A − f_ABi)² / V`.
    ///
    /// Centring `f_B` by `f_0` leaves the expectation of the first-order sum
    /// unchanged (`E[f_ABi − f_A] = 0`) and removes the variance that a
    /// large mean output would add; the total index is shift-invariant as
    /// written. The estimates are not clipped to `[0, 1]`: a small negative
    /// `S_i` says the index is zero within the sampling error.
    ///
    /// **Intervals:** `bootstrap` resamples of the `N'` usable base rows
    /// with replacement (whole rows, so `A`, `B` and every `AB_i` stay
    /// paired), drawn from SplitMix64(`seed`); each resample re-estimates
    /// `f_0`, `V`, `S_i` and `S_Ti`, and the interval is the
    /// `[(1 − c)/2, (1 + c)/2]` percentiles (linear interpolation between
    /// order statistics) at `c = confidence`. The bootstrap treats the rows
    /// as independent, which overstates the error of a Sobol' design: the
    /// intervals are conservative.
    ///
    /// **Failed outputs:** a base row `j` is dropped whole when any of its
    /// `d + 2` outputs (`A_j`, `B_j`, each `AB_i,j`) is NaN or infinite,
    /// since every estimator pairs them; the count is reported in
    /// [`SobolIndices::base_rows_dropped`].
    ///
    /// # Errors
    /// [`SensitivityError::OutputCount`] unless there are `N (d + 2)`
    /// outputs, [`SensitivityError::BadConfidence`] unless
    /// `0 < confidence < 1`, [`SensitivityError::NoResamples`] for
    /// `bootstrap = 0`, [`SensitivityError::TooFewBaseRows`] when fewer than
    /// [`MIN_BASE_ROWS`] rows remain, and [`SensitivityError::ZeroVariance`]
    /// when the output is constant (to 1e-12 of its magnitude) over them.
    pub fn indices(
        &self,
        outputs: &[f64],
        bootstrap: usize,
        confidence: f64,
        seed: u64,
    ) -> Result<SobolIndices, SensitivityError> {
        let (n, d) = (self.base, self.dims);
        if outputs.len() != self.point_count() {
            return Err(SensitivityError::OutputCount {
                expected: self.point_count(),
                got: outputs.len(),
            });
        }
        if !(confidence > 0.0 && confidence < 1.0) {
            return Err(SensitivityError::BadConfidence { confidence });
        }
        if bootstrap == 0 {
            return Err(SensitivityError::NoResamples);
        }
        let outputs = SaltelliOutputs {
            f_a: &outputs[..n],
            f_b: &outputs[n..2 * n],
            f_ab: outputs[2 * n..].chunks_exact(n).collect(),
        };
        let usable: Vec<usize> = (0..n).filter(|&j| outputs.row_is_finite(j)).collect();
        if usable.len() < MIN_BASE_ROWS {
            return Err(SensitivityError::TooFewBaseRows {
                usable: usable.len(),
                base: n,
                min: MIN_BASE_ROWS,
            });
        }
        let point = outputs
            .estimate(&usable)
            .ok_or(SensitivityError::ZeroVariance)?;

        let mut rng = SplitMix64::new(seed);
        let mut first = vec![Vec::with_capacity(bootstrap); d];
        let mut total = vec![Vec::with_capacity(bootstrap); d];
        let mut rows = vec![0usize; usable.len()];
        let mut resamples = 0;
        for _ in 0..bootstrap {
            for r in rows.iter_mut() {
                *r = usable[rng.index(usable.len())];
            }
            if let Some(e) = outputs.estimate(&rows) {
                resamples += 1;
                for i in 0..d {
                    first[i].push(e.first[i]);
                    total[i].push(e.total[i]);
                }
            }
        }
        let indices = (0..d)
            .map(|i| SobolIndex {
                first_order: point.first[i],
                total: point.total[i],
                first_order_ci: percentile_interval(&mut first[i], confidence),
                total_ci: percentile_interval(&mut total[i], confidence),
            })
            .collect();
        Ok(SobolIndices {
            indices,
            variance: point.variance,
            base_rows_used: usable.len(),
            base_rows_dropped: n - usable.len(),
            resamples,
            confidence,
        })
    }
}

/// The outputs of a Saltelli design split by matrix.
struct SaltelliOutputs<'a> {
    f_a: &'a [f64],
    f_b: &'a [f64],
    /// `f_ab[i][j]`: row `j` of `AB_i`.
    f_ab: Vec<&'a [f64]>,
}

/// Estimates from one set of base rows.
struct Estimate {
    variance: f64,
    first: Vec<f64>,
    total: Vec<f64>,
}

impl SaltelliOutputs<'_> {
    fn row_is_finite(&self, j: usize) -> bool {
        self.f_a[j].is_finite()
            && self.f_b[j].is_finite()
            && self.f_ab.iter().all(|f| f[j].is_finite())
    }

    /// The estimators of [`SaltelliDesign::indices`] over `rows` (repeats
    /// allowed); `None` when the output has zero variance over them.
    fn estimate(&self, rows: &[usize]) -> Option<Estimate> {
        let count = rows.len() as f64;
        let mut sum = 0.0;
        let mut magnitude = 0.0_f64;
        for &j in rows {
            sum += self.f_a[j] + self.f_b[j];
            magnitude = magnitude.max(self.f_a[j].abs()).max(self.f_b[j].abs());
        }
        let f_0 = sum / (2.0 * count);
        let mut squares = 0.0;
        for &j in rows {
            squares += (self.f_a[j] - f_0).powi(2) + (self.f_b[j] - f_0).powi(2);
        }
        let variance = squares / (2.0 * count);
        if variance.is_nan() || variance <= (1e-12 * magnitude).powi(2) {
            return None;
        }
        let mut first = Vec::with_capacity(self.f_ab.len());
        let mut total = Vec::with_capacity(self.f_ab.len());
        for f_ab in &self.f_ab {
            let (mut s, mut st) = (0.0, 0.0);
            for &j in rows {
                let step = f_ab[j] - self.f_a[j];
                s += (self.f_b[j] - f_0) * step;
                st += step * step;
            }
            first.push(s / count / variance);
            total.push(st / (2.0 * count) / variance);
        }
        Some(Estimate {
            variance,
            first,
            total,
        })
    }
}

/// The `[(1 − c)/2, (1 + c)/2]` percentiles of `values` (sorted in place),
/// linear between order statistics (Hyndman & Fan type 7); NaN bounds for
/// no values.
fn percentile_interval(values: &mut [f64], confidence: f64) -> [f64; 2] {
    values.sort_by(f64::total_cmp);
    let tail = (1.0 - confidence) / 2.0;
    [quantile(values, tail), quantile(values, 1.0 - tail)]
}

/// Type-7 quantile of sorted `values` at probability `p`.
fn quantile(sorted: &[f64], p: f64) -> f64 {
    match sorted.len() {
        0 => f64::NAN,
        1 => sorted[0],
        len => {
            let h = (len - 1) as f64 * p;
            let lo = (h.floor() as usize).min(len - 2);
            sorted[lo] + (h - lo as f64) * (sorted[lo + 1] - sorted[lo])
        }
    }
}

/// Standardised rank-regression coefficients of one output.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Srrc {
    /// `β_k`, one per input: the change of the output's standardised rank
    /// per standard deviation of input `k`'s rank, the others held fixed
    /// (dimensionless, in about `[−1, 1]`; sign = direction of the trend).
    pub coefficients: Vec<f64>,
    /// `R²` of the rank regression: the share of the variance of the
    /// output's ranks that a linear function of the input ranks explains;
    /// the coefficients describe the model only when it is high (say above
    /// 0.7, Saltelli et al. 2008).
    pub r_squared: f64,
    /// Rows used.
    pub rows_used: usize,
    /// Rows dropped for a non-finite output.
    pub rows_dropped: usize,
}

/// Standardised rank-regression coefficients (SRRC) of `outputs` on the
/// inputs `points` (R. L. Iman and W. J. Conover, "The use of the rank
/// transform in regression", Technometrics 21 (1979) 499–509; Saltelli et
/// al., *Global Sensitivity Analysis: The Primer*, 2008, §1.2.4).
///
/// Rows whose output is NaN or infinite are dropped. Each input column and
/// the output are replaced by their ranks (1 … n, ties by their average
/// rank), centred and scaled to unit norm, `z_k = (r_k − r̄_k) / ‖r_k − r̄_k‖`,
/// so that `ZᵀZ = R` is the rank-correlation matrix; the coefficients
/// solve the least-squares normal equations `R β = Zᵀ y` (LU,
/// [`crate::linalg::solve`]), and `R² = 1 − ‖y − Z β‖²` (as `‖y‖ = 1`).
/// Any sample will do (Latin hypercube, Sobol', grid, a Saltelli design);
/// a monotone transform of an input or of the output changes nothing.
///
/// # Errors
/// [`SensitivityError::LengthMismatch`] when points and outputs differ in
/// number, [`SensitivityError::Ragged`] when points have different numbers
/// of coordinates, [`SensitivityError::NoInputs`] when they have none,
/// [`SensitivityError::NonFiniteInput`] for a NaN
/// or infinite coordinate, [`SensitivityError::TooFewRows`] for fewer than
/// `d + 2` rows with a finite output, [`SensitivityError::ConstantInput`] /
/// [`SensitivityError::ConstantOutput`] for a column that does not vary, and
/// [`SensitivityError::Collinear`] when the ranked inputs are linearly
/// dependent.
pub fn srrc(points: &[Vec<f64>], outputs: &[f64]) -> Result<Srrc, SensitivityError> {
    if points.len() != outputs.len() {
        return Err(SensitivityError::LengthMismatch {
            points: points.len(),
            outputs: outputs.len(),
        });
    }
    let dims = points.first().map_or(0, Vec::len);
    if dims == 0 && !points.is_empty() {
        return Err(SensitivityError::NoInputs);
    }
    for (row, p) in points.iter().enumerate() {
        if p.len() != dims {
            return Err(SensitivityError::Ragged {
                row,
                expected: dims,
                got: p.len(),
            });
        }
        if let Some(column) = p.iter().position(|x| !x.is_finite()) {
            return Err(SensitivityError::NonFiniteInput {
                row,
                column,
                value: p[column],
            });
        }
    }
    let rows: Vec<usize> = (0..outputs.len())
        .filter(|&j| outputs[j].is_finite())
        .collect();
    let min = dims + 2;
    if rows.len() < min {
        return Err(SensitivityError::TooFewRows {
            usable: rows.len(),
            dims,
            min,
        });
    }
    let mut z = Vec::with_capacity(dims);
    for column in 0..dims {
        let values: Vec<f64> = rows.iter().map(|&j| points[j][column]).collect();
        z.push(standardised_ranks(&values).ok_or(SensitivityError::ConstantInput { column })?);
    }
    let y_values: Vec<f64> = rows.iter().map(|&j| outputs[j]).collect();
    let y = standardised_ranks(&y_values).ok_or(SensitivityError::ConstantOutput)?;
    let coefficients = least_squares_standardised(&z, &y)?;
    let mut residual = 0.0;
    for (j, yj) in y.iter().enumerate() {
        let mut fit = 0.0;
        for (zk, bk) in z.iter().zip(&coefficients) {
            fit += zk[j] * bk;
        }
        residual += (yj - fit).powi(2);
    }
    Ok(Srrc {
        coefficients,
        r_squared: 1.0 - residual,
        rows_used: rows.len(),
        rows_dropped: outputs.len() - rows.len(),
    })
}

/// Ranks `1 … n` of `values` (finite), ties sharing their average rank.
fn ranks(values: &[f64]) -> Vec<f64> {
    let mut order: Vec<usize> = (0..values.len()).collect();
    order.sort_by(|&a, &b| values[a].total_cmp(&values[b]));
    let mut out = vec![0.0; values.len()];
    let mut start = 0;
    while start < order.len() {
        let mut end = start + 1;
        while end < order.len() && values[order[end]] == values[order[start]] {
            end += 1;
        }
        // Positions start..end (0-based) share ranks start+1 ..= end.
        let rank = (start + 1 + end) as f64 / 2.0;
        for &i in &order[start..end] {
            out[i] = rank;
        }
        start = end;
    }
    out
}

/// Ranks of `values`, centred and scaled to unit norm; `None` when every
/// value is the same.
fn standardised_ranks(values: &[f64]) -> Option<Vec<f64>> {
    if values.iter().all(|&v| v == values[0]) {
        return None;
    }
    let mut r = ranks(values);
    let mean = r.iter().sum::<f64>() / r.len() as f64;
    let mut norm = 0.0;
    for v in r.iter_mut() {
        *v -= mean;
        norm += *v * *v;
    }
    let norm = norm.sqrt();
    for v in r.iter_mut() {
        *v /= norm;
    }
    Some(r)
}

/// Least-squares `β` of `y ≈ Σ_k β_k z_k` for centred columns `z` by the
/// normal equations `(ZᵀZ) β = Zᵀ y`.
fn least_squares_standardised(z: &[Vec<f64>], y: &[f64]) -> Result<Vec<f64>, SensitivityError> {
    let d = z.len();
    let mut gram = Matrix::zeros(d, d);
    let mut rhs = vec![0.0; d];
    for k in 0..d {
        for l in 0..=k {
            let mut s = 0.0;
            for (a, b) in z[k].iter().zip(&z[l]) {
                s += a * b;
            }
            gram[(k, l)] = s;
            gram[(l, k)] = s;
        }
        let mut s = 0.0;
        for (a, b) in z[k].iter().zip(y) {
            s += a * b;
        }
        rhs[k] = s;
    }
    // The system is square by construction: the one failure is a singular
    // (or numerically singular) Gram matrix.
    solve(&gram, &rhs).map_err(|_| SensitivityError::Collinear)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranks_average_ties() {
        assert_eq!(ranks(&[3.0, 1.0, 3.0, 2.0]), [3.5, 1.0, 3.5, 2.0]);
        assert_eq!(ranks(&[5.0, 5.0, 5.0]), [2.0, 2.0, 2.0]);
        assert_eq!(ranks(&[-1.0, 4.0, 0.5]), [1.0, 3.0, 2.0]);
        assert_eq!(standardised_ranks(&[2.0, 2.0]), None);
        let z = standardised_ranks(&[0.3, 0.1, 0.2, 0.2]).unwrap();
        assert!(z.iter().sum::<f64>().abs() < 1e-15);
        assert!((z.iter().map(|v| v * v).sum::<f64>() - 1.0).abs() < 1e-15);
    }

    /// The normal-equation solve against the closed form for two
    /// standardised regressors, `β_1 = (r_1y − r_12 r_2y) / (1 − r_12²)`,
    /// and an exact fit recovered exactly.
    #[test]
    fn least_squares_matches_the_two_variable_closed_form() {
        let mut rng = SplitMix64::new(9);
        let n = 50;
        let unit = |v: Vec<f64>| {
            let mean = v.iter().sum::<f64>() / v.len() as f64;
            let c: Vec<f64> = v.iter().map(|x| x - mean).collect();
            let norm = c.iter().map(|x| x * x).sum::<f64>().sqrt();
            c.into_iter().map(|x| x / norm).collect::<Vec<f64>>()
        };
        let z1 = unit((0..n).map(|_| rng.next_f64()).collect());
        let z2 = unit(z1.iter().map(|x| x + 0.1 * rng.next_f64()).collect());
        let y = unit(
            (0..n)
                .map(|i| z1[i] - 2.0 * z2[i] + rng.next_f64())
                .collect(),
        );
        let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
        let (r12, r1y, r2y) = (dot(&z1, &z2), dot(&z1, &y), dot(&z2, &y));
        let beta = least_squares_standardised(&[z1.clone(), z2.clone()], &y).unwrap();
        let want = [
            (r1y - r12 * r2y) / (1.0 - r12 * r12),
            (r2y - r12 * r1y) / (1.0 - r12 * r12),
        ];
        for (b, w) in beta.iter().zip(want) {
            assert!((b - w).abs() < 1e-9 * w.abs().max(1.0), "{b} vs {w}");
        }
        let exact: Vec<f64> = (0..n).map(|i| 0.3 * z1[i] - 0.7 * z2[i]).collect();
        let beta = least_squares_standardised(&[z1.clone(), z2], &exact).unwrap();
        assert!((beta[0] - 0.3).abs() < 1e-9 && (beta[1] + 0.7).abs() < 1e-9);
        assert_eq!(
            least_squares_standardised(&[z1.clone(), z1], &y),
            Err(SensitivityError::Collinear)
        );
    }

    #[test]
    fn quantiles_interpolate_between_order_statistics() {
        let v = [1.0, 2.0, 3.0, 4.0, 5.0];
        assert_eq!(quantile(&v, 0.0), 1.0);
        assert_eq!(quantile(&v, 1.0), 5.0);
        assert_eq!(quantile(&v, 0.5), 3.0);
        assert!((quantile(&v, 0.1) - 1.4).abs() < 1e-15);
        assert!(quantile(&[], 0.5).is_nan());
        let mut w = [5.0, 1.0, 4.0, 2.0, 3.0];
        assert_eq!(percentile_interval(&mut w, 0.5), [2.0, 4.0]);
    }
}
