//! Bounded nonlinear least squares: a projected Levenberg–Marquardt method
//! with a finite-difference Jacobian.
//!
//! Minimise the sum of squares `F(x) = Σᵢ rᵢ(x)²` over the box
//! `lo ≤ x ≤ hi` (an end may be infinite). At the iterate `x` with residuals
//! `r` and Jacobian `J`:
//!
//! 1. **Active set.** A variable on a bound whose gradient `g = Jᵀr` points
//!    out of the box (`x_k = lo_k, g_k > 0` or `x_k = hi_k, g_k < 0`) is held
//!    fixed; the others are free.
//! 2. **Step.** For the free variables solve the damped normal equations
//!    `(JᵀJ + λ D) δ = −Jᵀr`, with Marquardt's scaling `D = diag(JᵀJ)`
//!    (each entry at least `1e-12 ×` the largest), and project the trial
//!    point onto the box: `x_t = clamp(x + δ, lo, hi)`, `p = x_t − x`.
//! 3. **Gain ratio** `ρ = (F(x) − F(x_t)) / (F(x) − ‖r + J p‖²)`. A step with
//!    `ρ > 1e-4` is taken and `λ ← λ max(1/3, 1 − (2ρ − 1)³)`, `ν ← 2`
//!    (Nielsen's update); otherwise `λ ← λ ν`, `ν ← 2ν`. `λ₀ = 1e-3 ×
//!    max diag(JᵀJ)`. A trial point whose residuals cannot be computed is
//!    treated as a rejected step.
//! 4. **Stop** ([`Termination`]) when the projected gradient
//!    `‖clamp(x − g, lo, hi) − x‖∞ ≤ gtol`, when a taken step is small
//!    (`‖p‖∞ ≤ xtol (‖x‖∞ + xtol)`), when a taken step lowers `F` by at most
//!    `ftol F`, when `F ≤ 1e-30` (an exact fit), or, without convergence,
//!    after `max_iterations` Jacobians or when `λ` exceeds `1e16 ×` its
//!    start (no step lowers `F`).
//!
//! **Jacobian** by central differences `(r(x + h e_k) − r(x − h e_k)) / 2h`
//! with the absolute step `h = fd_step` (the caller works in scaled
//! coordinates, so one step suits every variable); where `x ± h` would leave
//! the box the one-sided difference of the same `h` is used.
//!
//! The caller is expected to work in scaled coordinates (the calibration
//! driver uses the unit box of each parameter's bounds), so that the
//! variables have comparable steps.

use thiserror::Error;

use crate::linalg::{self, Matrix};

/// Settings of [`minimize`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Options {
    /// Most Jacobian evaluations (iterations).
    pub max_iterations: usize,
    /// Relative decrease of `F` below which a taken step ends the search.
    pub ftol: f64,
    /// Relative step below which the search ends.
    pub xtol: f64,
    /// Projected-gradient size below which the search ends.
    pub gtol: f64,
    /// Finite-difference step `h`, in the variables' units.
    pub fd_step: f64,
}

impl Default for Options {
    /// 100 iterations, `ftol = 1e-12`, `xtol = 1e-10`, `gtol = 1e-12`,
    /// `fd_step = 1e-6`.
    fn default() -> Self {
        Self {
            max_iterations: 100,
            ftol: 1e-12,
            xtol: 1e-10,
            gtol: 1e-12,
            fd_step: 1e-6,
        }
    }
}

/// Why the search stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Termination {
    /// The projected gradient vanished.
    Gradient,
    /// The step became negligible.
    Step,
    /// The cost stopped decreasing.
    Cost,
    /// The residuals are zero.
    ExactFit,
    /// The iteration limit was reached.
    MaxIterations,
    /// No step lowers the cost (λ grew without bound).
    NoDescent,
}

impl Termination {
    /// Whether this counts as convergence.
    pub fn converged(self) -> bool {
        !matches!(self, Termination::MaxIterations | Termination::NoDescent)
    }

    /// A few words for tables.
    pub fn describe(self) -> &'static str {
        match self {
            Termination::Gradient => "projected gradient below tolerance",
            Termination::Step => "step below tolerance",
            Termination::Cost => "cost no longer decreasing",
            Termination::ExactFit => "residuals zero",
            Termination::MaxIterations => "iteration limit reached",
            Termination::NoDescent => "no step lowers the cost",
        }
    }
}

/// Why [`minimize`] could not run.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum SolveError<E> {
    /// The start, the bounds or the options are not usable.
    #[error("{0}")]
    Setup(String),
    /// The residuals could not be computed at the start or for the Jacobian.
    #[error(transparent)]
    Residuals(E),
}

/// The result of [`minimize`].
#[derive(Clone, Debug)]
pub struct Solution {
    /// The solution.
    pub x: Vec<f64>,
    /// Residuals at `x`.
    pub residuals: Vec<f64>,
    /// Residuals at the start.
    pub residuals_initial: Vec<f64>,
    /// Jacobian at `x` (m × n), by the same differences as the search.
    pub jacobian: Matrix,
    /// `F(x₀) = Σ r² ` at the start.
    pub cost_initial: f64,
    /// `F(x)` at the solution.
    pub cost: f64,
    /// Jacobians computed (iterations).
    pub iterations: usize,
    /// Residual evaluations, Jacobians included.
    pub evaluations: usize,
    /// Why it stopped.
    pub termination: Termination,
}

fn sum_sq(r: &[f64]) -> f64 {
    r.iter().map(|v| v * v).sum()
}

/// The finite-difference Jacobian of `f` at `x` (residuals `r0` there): see
/// the module documentation.
///
/// # Errors
/// The error of `f` at a displaced point, or a residual count that differs.
pub fn jacobian<E, F>(
    f: &mut F,
    x: &[f64],
    r0: &[f64],
    lo: &[f64],
    hi: &[f64],
    h: f64,
    evaluations: &mut usize,
) -> Result<Matrix, SolveError<E>>
where
    F: FnMut(&[f64]) -> Result<Vec<f64>, E>,
{
    let (m, n) = (r0.len(), x.len());
    let mut jac = Matrix::zeros(m, n);
    let mut xp = x.to_vec();
    let mut eval = |xp: &[f64], evaluations: &mut usize| -> Result<Vec<f64>, SolveError<E>> {
        *evaluations += 1;
        let r = f(xp).map_err(SolveError::Residuals)?;
        if r.len() != m {
            return Err(SolveError::Setup(format!(
                "the residual count changed from {m} to {}",
                r.len()
            )));
        }
        Ok(r)
    };
    for k in 0..n {
        let up = x[k] + h <= hi[k];
        let down = x[k] - h >= lo[k];
        let (plus, minus) = match (up, down) {
            (true, true) => {
                xp[k] = x[k] + h;
                let a = eval(&xp, evaluations)?;
                xp[k] = x[k] - h;
                let b = eval(&xp, evaluations)?;
                (a, b)
            }
            (true, false) => {
                xp[k] = x[k] + h;
                (eval(&xp, evaluations)?, r0.to_vec())
            }
            (false, true) => {
                xp[k] = x[k] - h;
                (r0.to_vec(), eval(&xp, evaluations)?)
            }
            (false, false) => {
                return Err(SolveError::Setup(format!(
                    "variable {k}: the box [{}, {}] is narrower than the difference step {h}",
                    lo[k], hi[k]
                )));
            }
        };
        let width = if up && down { 2.0 * h } else { h };
        for i in 0..m {
            jac[(i, k)] = (plus[i] - minus[i]) / width;
        }
        xp[k] = x[k];
    }
    Ok(jac)
}

/// `JᵀJ` (n × n) and `Jᵀr`.
fn normal_equations(jac: &Matrix, r: &[f64]) -> (Matrix, Vec<f64>) {
    let (m, n) = (jac.rows(), jac.cols());
    let mut a = Matrix::zeros(n, n);
    let mut g = vec![0.0; n];
    for i in 0..m {
        let row = jac.row(i);
        for p in 0..n {
            g[p] += row[p] * r[i];
            for q in 0..n {
                a[(p, q)] += row[p] * row[q];
            }
        }
    }
    (a, g)
}

/// The variables held fixed: on a bound with the gradient pointing out.
fn active(x: &[f64], g: &[f64], lo: &[f64], hi: &[f64]) -> Vec<bool> {
    (0..x.len())
        .map(|k| (x[k] <= lo[k] && g[k] > 0.0) || (x[k] >= hi[k] && g[k] < 0.0))
        .collect()
}

/// The damped step for the free variables (zero for the fixed ones), or
/// `None` if the system cannot be solved.
fn damped_step(a: &Matrix, g: &[f64], d: &[f64], lambda: f64, fixed: &[bool]) -> Option<Vec<f64>> {
    let free: Vec<usize> = (0..g.len()).filter(|&k| !fixed[k]).collect();
    let mut step = vec![0.0; g.len()];
    if free.is_empty() {
        return Some(step);
    }
    let nf = free.len();
    let mut af = Matrix::zeros(nf, nf);
    let mut bf = vec![0.0; nf];
    for (p, &i) in free.iter().enumerate() {
        bf[p] = -g[i];
        for (q, &j) in free.iter().enumerate() {
            af[(p, q)] = a[(i, j)];
        }
        af[(p, p)] += lambda * d[i];
    }
    let s = linalg::solve(&af, &bf).ok()?;
    for (p, &i) in free.iter().enumerate() {
        step[i] = s[p];
    }
    Some(step)
}

/// `‖clamp(x − g, lo, hi) − x‖∞`.
fn projected_gradient(x: &[f64], g: &[f64], lo: &[f64], hi: &[f64]) -> f64 {
    (0..x.len())
        .map(|k| ((x[k] - g[k]).clamp(lo[k], hi[k]) - x[k]).abs())
        .fold(0.0, f64::max)
}

fn check_setup<E>(x0: &[f64], lo: &[f64], hi: &[f64], o: &Options) -> Result<(), SolveError<E>> {
    if x0.is_empty() || lo.len() != x0.len() || hi.len() != x0.len() {
        return Err(SolveError::Setup(
            "the start and both bounds need one entry per variable (at least one)".into(),
        ));
    }
    for k in 0..x0.len() {
        if !x0[k].is_finite() || lo[k].is_nan() || hi[k].is_nan() || lo[k] > hi[k] {
            return Err(SolveError::Setup(format!(
                "variable {k}: start {} with bounds [{}, {}]",
                x0[k], lo[k], hi[k]
            )));
        }
        if x0[k] < lo[k] || x0[k] > hi[k] {
            return Err(SolveError::Setup(format!(
                "variable {k}: the start {} lies outside [{}, {}]",
                x0[k], lo[k], hi[k]
            )));
        }
    }
    if !(o.fd_step > 0.0 && o.fd_step.is_finite()) || o.max_iterations == 0 {
        return Err(SolveError::Setup(
            "the difference step must be positive and at least one iteration allowed".into(),
        ));
    }
    Ok(())
}

/// Minimise `Σ f(x)ᵢ²` over `lo ≤ x ≤ hi` from `x0` (inside the box) by the
/// projected Levenberg–Marquardt method of the module documentation.
///
/// # Errors
/// [`SolveError::Setup`] for a start outside the box, mismatched lengths,
/// a box narrower than the difference step, or a residual count that
/// changes; [`SolveError::Residuals`] when `f` fails at the start or at a
/// point of a difference (a failing trial point is only a rejected step).
pub fn minimize<E, F>(
    mut f: F,
    x0: &[f64],
    lo: &[f64],
    hi: &[f64],
    options: &Options,
) -> Result<Solution, SolveError<E>>
where
    F: FnMut(&[f64]) -> Result<Vec<f64>, E>,
{
    check_setup(x0, lo, hi, options)?;
    let mut x = x0.to_vec();
    let mut evaluations = 1;
    let mut r = f(&x).map_err(SolveError::Residuals)?;
    let residuals_initial = r.clone();
    let cost_initial = sum_sq(&r);
    let mut cost = cost_initial;
    let mut iterations = 0;
    let mut lambda = f64::NAN;
    let mut lambda0 = f64::NAN;
    let mut nu = 2.0;
    let h = options.fd_step;
    let termination = loop {
        if cost <= 1e-30 {
            break Termination::ExactFit;
        }
        if iterations >= options.max_iterations {
            break Termination::MaxIterations;
        }
        iterations += 1;
        let jac = jacobian(&mut f, &x, &r, lo, hi, h, &mut evaluations)?;
        let (a, g) = normal_equations(&jac, &r);
        if projected_gradient(&x, &g, lo, hi) <= options.gtol {
            break Termination::Gradient;
        }
        let dmax = (0..a.rows()).map(|k| a[(k, k)]).fold(0.0, f64::max);
        let d: Vec<f64> = (0..a.rows())
            .map(|k| a[(k, k)].max(1e-12 * dmax).max(f64::MIN_POSITIVE))
            .collect();
        if lambda.is_nan() {
            lambda = 1e-3 * dmax.max(f64::MIN_POSITIVE);
            lambda0 = lambda;
        }
        let fixed = active(&x, &g, lo, hi);
        // Inner loop: raise λ until a step is taken.
        let taken = loop {
            if lambda > 1e16 * lambda0 {
                break None;
            }
            let Some(delta) = damped_step(&a, &g, &d, lambda, &fixed) else {
                lambda *= nu;
                nu *= 2.0;
                continue;
            };
            let xt: Vec<f64> = (0..x.len())
                .map(|k| (x[k] + delta[k]).clamp(lo[k], hi[k]))
                .collect();
            let p: Vec<f64> = (0..x.len()).map(|k| xt[k] - x[k]).collect();
            // Predicted cost ‖r + J p‖².
            let jp = jac.mul_vec(&p);
            let predicted: f64 = r.iter().zip(&jp).map(|(a, b)| (a + b) * (a + b)).sum();
            evaluations += 1;
            let trial = f(&xt).ok().filter(|rt| rt.len() == r.len());
            let rho = match &trial {
                Some(rt) if sum_sq(rt).is_finite() => {
                    let pred = cost - predicted;
                    if pred > 0.0 {
                        (cost - sum_sq(rt)) / pred
                    } else {
                        -1.0
                    }
                }
                _ => -1.0,
            };
            if rho > 1e-4 {
                lambda *= (1.0 - (2.0 * rho - 1.0).powi(3)).max(1.0 / 3.0);
                nu = 2.0;
                break Some((xt, p, trial.expect("a taken step has residuals")));
            }
            // A step too small to change x cannot help: stop at x.
            let xnorm = x.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
            let pnorm = p.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
            if pnorm <= options.xtol * (xnorm + options.xtol) {
                break Some((x.clone(), vec![0.0; x.len()], r.clone()));
            }
            lambda *= nu;
            nu *= 2.0;
        };
        let Some((xt, p, rt)) = taken else {
            break Termination::NoDescent;
        };
        let new_cost = sum_sq(&rt);
        let xnorm = x.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        let pnorm = p.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        let decrease = cost - new_cost;
        x = xt;
        r = rt;
        cost = new_cost;
        if pnorm <= options.xtol * (xnorm + options.xtol) {
            break Termination::Step;
        }
        if decrease <= options.ftol * (cost + decrease) {
            break Termination::Cost;
        }
    };
    let jac = jacobian(&mut f, &x, &r, lo, hi, h, &mut evaluations)?;
    Ok(Solution {
        x,
        residuals: r,
        residuals_initial,
        jacobian: jac,
        cost_initial,
        cost,
        iterations,
        evaluations,
        termination,
    })
}

/// Singular values `σ₁ ≥ … ≥ σ_n` of `J` (m × n) with the right singular
/// vectors as columns of `V` (n × n): from the symmetric eigenproblem
/// `JᵀJ v = σ² v` (accurate to about `1e-8 σ₁`, enough for the
/// identifiability threshold of the calibration). Negative round-off
/// eigenvalues give `σ = 0`.
///
/// # Errors
/// [`linalg::LinalgError`] when the eigensolver fails.
pub fn singular_values(jac: &Matrix) -> Result<(Vec<f64>, Matrix), linalg::LinalgError> {
    let n = jac.cols();
    let (a, _) = normal_equations(jac, &vec![0.0; jac.rows()]);
    let e = linalg::gen_sym_eig_diag_mass(&a, &vec![1.0; n])?;
    let mut sigma = Vec::with_capacity(n);
    let mut v = Matrix::zeros(n, n);
    for (col, k) in (0..n).rev().enumerate() {
        sigma.push(e.eigenvalues[k].max(0.0).sqrt());
        for i in 0..n {
            v[(i, col)] = e.vectors[(i, k)];
        }
    }
    Ok((sigma, v))
}

/// `(JᵀJ)⁻¹` from the singular values and vectors of `J`, or `None` when
/// some `σ_k ≤ rcond σ₁` (the inverse does not exist numerically).
pub fn normal_inverse(sigma: &[f64], v: &Matrix, rcond: f64) -> Option<Matrix> {
    let n = sigma.len();
    let s1 = sigma.first().copied().unwrap_or(0.0);
    if s1 <= 0.0 || sigma.iter().any(|&s| s <= rcond * s1) {
        return None;
    }
    let mut inv = Matrix::zeros(n, n);
    for p in 0..n {
        for q in 0..n {
            let mut s = 0.0;
            for k in 0..n {
                s += v[(p, k)] * v[(q, k)] / (sigma[k] * sigma[k]);
            }
            inv[(p, q)] = s;
        }
    }
    Some(inv)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_linear_problem_is_solved_in_one_step_to_round_off() {
        // r = A x − b with a full-rank A: the Gauss–Newton point.
        let f = |x: &[f64]| -> Result<Vec<f64>, ()> {
            Ok(vec![x[0] + x[1] - 3.0, x[0] - x[1] - 1.0, 2.0 * x[0] - 4.0])
        };
        let inf = f64::INFINITY;
        let s = minimize(
            f,
            &[0.0, 0.0],
            &[-inf, -inf],
            &[inf, inf],
            &Options::default(),
        )
        .unwrap();
        assert!(
            (s.x[0] - 2.0).abs() < 1e-8 && (s.x[1] - 1.0).abs() < 1e-8,
            "{:?}",
            s.x
        );
        assert!(s.termination.converged());
    }

    #[test]
    fn a_start_outside_the_box_is_refused() {
        let f = |x: &[f64]| -> Result<Vec<f64>, ()> { Ok(vec![x[0]]) };
        assert!(matches!(
            minimize(f, &[2.0], &[0.0], &[1.0], &Options::default()),
            Err(SolveError::Setup(_))
        ));
    }

    #[test]
    fn singular_values_of_a_diagonal_matrix() {
        let j = Matrix::from_rows(&[vec![3.0, 0.0], vec![0.0, 0.5], vec![0.0, 0.0]]);
        let (s, v) = singular_values(&j).unwrap();
        assert!(
            (s[0] - 3.0).abs() < 1e-12 && (s[1] - 0.5).abs() < 1e-12,
            "{s:?}"
        );
        assert!((v[(0, 0)].abs() - 1.0).abs() < 1e-12);
        let inv = normal_inverse(&s, &v, 1e-6).unwrap();
        assert!((inv[(0, 0)] - 1.0 / 9.0).abs() < 1e-12 && (inv[(1, 1)] - 4.0).abs() < 1e-10);
        assert!(normal_inverse(&[1.0, 1e-9], &v, 1e-6).is_none());
    }
}
