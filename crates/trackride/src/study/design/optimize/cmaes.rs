//! CMA-ES for one objective on the unit cube, in ask/tell form (Hansen
//! 2016, "The CMA Evolution Strategy: A Tutorial", arXiv:1604.00772: the
//! algorithm of its Appendix A, with the default parameters of its
//! Table 1 for positive recombination weights), with [`minimize`] to drive
//! it from a closure.
//!
//! **Bounds.** The strategy searches the whole of ℝ^d and each sample `y`
//! is evaluated at its reflection `x = r(y)` into the cube, `r` the
//! triangle wave of period 2 in every coordinate (`r(y) = y` on [0, 1],
//! `r(−y) = r(y)`, `r(1 + y) = r(1 − y)`). `f ∘ r` is continuous, so the
//! strategy minimises a continuous function of ℝ^d whose minima are those
//! of `f` on the cube; a minimum on a face becomes an interior minimum of
//! `f ∘ r` (a kink where `∂f/∂x ≠ 0` there), to which the rank-based
//! strategy converges like to any other.
//!
//! **Constraints and failures.** The λ samples of a generation are ranked
//! by Deb's feasibility rules (Deb 2000, "An efficient constraint handling
//! method for genetic algorithms", CMAME 186): feasible points by their
//! value, then infeasible ones by their violation, then failed ones (an
//! `Err` of the closure, NaN or ∞), ties by position. A generation in
//! which every point failed leaves the distribution as it was.
//!
//! **Why not argmin.** argmin 0.11 was the first choice. Its solvers pull
//! costs through `CostFunction::cost(&self, …)` inside `Executor::run`,
//! so a study could not hand a generation to its own rayon pool, record
//! each evaluation as it finishes and resume by replaying recorded values;
//! its Nelder–Mead has no bounds (and evaluates one point at a time), and
//! its particle swarm draws by default from `rand`'s `StdRng`, whose
//! stream `rand` does not promise to keep across versions, and has no
//! convergence theory to speak of. CMA-ES batches naturally (λ points per generation), is
//! invariant to monotone transforms of `f` and to rotations of the
//! parameter space, is a standard method for derivative-free problems of a
//! few to a few tens of dimensions, and its update is a
//! page of code written here against the tutorial.
//!
//! Every random number comes from SplitMix64 and every transcendental
//! function from `libm`; the covariance is decomposed by plain Jacobi
//! sweeps (`super::jacobi`), so a seed gives bit-identical points on every
//! machine.

use crate::terrain::rng::SplitMix64;

use super::jacobi::symmetric_eigen;
use super::{Evaluation, OptimizeError, check_results, standard_normal};

/// Settings of a CMA-ES search on the unit cube.
#[derive(Debug, Clone, PartialEq)]
pub struct CmaesSettings {
    /// Total evaluations.
    pub budget: usize,
    /// Seed of the samples.
    pub seed: u64,
    /// Points per generation λ ≥ 2; `None` for `4 + ⌊3 ln d⌋` (Hansen
    /// 2016, Table 1).
    pub population: Option<usize>,
    /// Initial step size σ₀ in cube units (> 0): about a quarter of the
    /// range where the optimum is expected.
    pub sigma: f64,
    /// Initial mean in the cube; `None` for its centre.
    pub start: Option<Vec<f64>>,
    /// The search stops, before the budget is spent, once the largest
    /// standard deviation of its distribution, `σ √λ_max(C)`, falls below
    /// this (cube units, ≥ 0).
    pub tolerance: f64,
}

impl Default for CmaesSettings {
    /// Budget 1 000, seed 1, the default λ, σ₀ = 0.3, start at the
    /// centre, tolerance 10⁻¹⁰.
    fn default() -> Self {
        Self {
            budget: 1000,
            seed: 1,
            population: None,
            sigma: 0.3,
            start: None,
            tolerance: 1e-10,
        }
    }
}

/// The best point found by [`minimize`].
#[derive(Debug, Clone, PartialEq)]
pub struct Minimum {
    /// Coordinates on the unit cube (the start point when every
    /// evaluation failed).
    pub point: Vec<f64>,
    /// Its value (∞ when every evaluation failed).
    pub value: f64,
    /// Evaluations made.
    pub evaluations: usize,
    /// Evaluations that failed (`Err` or NaN).
    pub failed: usize,
}

/// The strategy parameters of Hansen (2016), Table 1 (positive weights).
#[derive(Debug, Clone)]
struct Parameters {
    lambda: usize,
    weights: Vec<f64>,
    mu_eff: f64,
    c_sigma: f64,
    d_sigma: f64,
    c_c: f64,
    c_1: f64,
    c_mu: f64,
    /// E‖N(0, I)‖ ≈ √d (1 − 1/(4d) + 1/(21d²)).
    chi_n: f64,
}

impl Parameters {
    fn new(n: usize, lambda: usize) -> Self {
        let nf = n as f64;
        let mu = lambda / 2;
        let raw: Vec<f64> = (1..=mu)
            .map(|i| libm::log((lambda as f64 + 1.0) / 2.0) - libm::log(i as f64))
            .collect();
        let total: f64 = raw.iter().sum();
        let weights: Vec<f64> = raw.iter().map(|w| w / total).collect();
        let mu_eff = 1.0 / weights.iter().map(|w| w * w).sum::<f64>();
        let c_sigma = (mu_eff + 2.0) / (nf + mu_eff + 5.0);
        let d_sigma =
            1.0 + 2.0 * (libm::sqrt((mu_eff - 1.0) / (nf + 1.0)) - 1.0).max(0.0) + c_sigma;
        let c_c = (4.0 + mu_eff / nf) / (nf + 4.0 + 2.0 * mu_eff / nf);
        let c_1 = 2.0 / ((nf + 1.3) * (nf + 1.3) + mu_eff);
        let c_mu = (1.0 - c_1)
            .min(2.0 * (mu_eff - 2.0 + 1.0 / mu_eff) / ((nf + 2.0) * (nf + 2.0) + mu_eff));
        let chi_n = libm::sqrt(nf) * (1.0 - 1.0 / (4.0 * nf) + 1.0 / (21.0 * nf * nf));
        Self {
            lambda,
            weights,
            mu_eff,
            c_sigma,
            d_sigma,
            c_c,
            c_1,
            c_mu,
            chi_n,
        }
    }
}

/// A generation asked and not yet told: the samples in ℝ^d and their
/// reflections into the cube.
#[derive(Debug, Clone)]
struct Batch {
    samples: Vec<Vec<f64>>,
    points: Vec<Vec<f64>>,
}

/// A CMA-ES search in ask/tell form (see the module docs).
#[derive(Debug, Clone)]
pub struct Cmaes {
    n: usize,
    p: Parameters,
    budget: usize,
    tolerance: f64,
    rng: SplitMix64,
    mean: Vec<f64>,
    sigma: f64,
    /// Covariance C (row-major n × n), its eigenvectors B (columns) and
    /// the square roots D of its eigenvalues.
    c: Vec<f64>,
    b: Vec<f64>,
    d: Vec<f64>,
    p_c: Vec<f64>,
    p_sigma: Vec<f64>,
    generation: usize,
    asked: usize,
    pending: Option<Batch>,
    best: Option<(Vec<f64>, Evaluation)>,
    start: Vec<f64>,
}

/// The triangle wave of period 2 that folds ℝ onto [0, 1]: `r(y) = y` on
/// [0, 1], mirrored at every integer.
fn reflect(y: f64) -> f64 {
    let r = y.rem_euclid(2.0);
    if r <= 1.0 { r } else { 2.0 - r }
}

/// Deb's feasibility order of two results of one objective: feasible by
/// value, then infeasible by violation, then failed.
fn feasibility_order(a: &Evaluation, b: &Evaluation) -> std::cmp::Ordering {
    let class = |e: &Evaluation| {
        if e.is_failed() {
            2
        } else if e.violation > 0.0 {
            1
        } else {
            0
        }
    };
    let (ca, cb) = (class(a), class(b));
    ca.cmp(&cb).then_with(|| match ca {
        0 => a.objectives[0].total_cmp(&b.objectives[0]),
        1 => a.violation.total_cmp(&b.violation),
        _ => std::cmp::Ordering::Equal,
    })
}

impl Cmaes {
    /// A search of `[0, 1]^dims`.
    ///
    /// # Errors
    /// [`OptimizeError::NoDimensions`]; [`OptimizeError::Population`] for
    /// λ < 2; [`OptimizeError::Budget`] for a budget below one generation;
    /// [`OptimizeError::Setting`] for a σ₀ that is not positive and finite
    /// or a negative tolerance; [`OptimizeError::StartPoint`] for a start
    /// of the wrong length or outside the cube.
    pub fn new(dims: usize, settings: CmaesSettings) -> Result<Self, OptimizeError> {
        if dims == 0 {
            return Err(OptimizeError::NoDimensions);
        }
        let lambda = settings
            .population
            .unwrap_or(4 + libm::floor(3.0 * libm::log(dims as f64)) as usize);
        if lambda < 2 {
            return Err(OptimizeError::Population { population: lambda });
        }
        if settings.budget < lambda {
            return Err(OptimizeError::Budget {
                budget: settings.budget,
                batch: lambda,
            });
        }
        if !(settings.sigma > 0.0 && settings.sigma.is_finite()) {
            return Err(OptimizeError::Setting {
                name: "sigma",
                value: settings.sigma,
                reason: "must be positive and finite",
            });
        }
        if settings.tolerance.is_nan() || settings.tolerance < 0.0 {
            return Err(OptimizeError::Setting {
                name: "tolerance",
                value: settings.tolerance,
                reason: "must be ≥ 0",
            });
        }
        let start = settings.start.unwrap_or_else(|| vec![0.5; dims]);
        if start.len() != dims || !start.iter().all(|x| (0.0..=1.0).contains(x)) {
            return Err(OptimizeError::StartPoint { dims });
        }
        let mut identity = vec![0.0; dims * dims];
        for i in 0..dims {
            identity[i * dims + i] = 1.0;
        }
        Ok(Self {
            n: dims,
            p: Parameters::new(dims, lambda),
            budget: settings.budget,
            tolerance: settings.tolerance,
            rng: SplitMix64::new(settings.seed),
            mean: start.clone(),
            sigma: settings.sigma,
            c: identity.clone(),
            b: identity,
            d: vec![1.0; dims],
            p_c: vec![0.0; dims],
            p_sigma: vec![0.0; dims],
            generation: 0,
            asked: 0,
            pending: None,
            best: None,
            start,
        })
    }

    /// The next generation of points to evaluate: λ samples
    /// `y = m + σ B D z`, `z ~ N(0, I)`, reflected into the cube (the last
    /// generation cut to the budget left); `None` once the budget is spent
    /// or the distribution has shrunk below the tolerance. Until the batch
    /// is told, asking again returns the same batch.
    pub fn ask(&mut self) -> Option<Vec<Vec<f64>>> {
        if let Some(batch) = &self.pending {
            return Some(batch.points.clone());
        }
        let left = self.budget - self.asked;
        if left == 0 || self.spread() < self.tolerance {
            return None;
        }
        let n = self.n;
        let count = left.min(self.p.lambda);
        let mut samples = Vec::with_capacity(count);
        let mut points = Vec::with_capacity(count);
        for _ in 0..count {
            let z: Vec<f64> = (0..n).map(|_| standard_normal(&mut self.rng)).collect();
            let mut y = self.mean.clone();
            for (i, yi) in y.iter_mut().enumerate() {
                let mut bdz = 0.0;
                for k in 0..n {
                    bdz += self.b[i * n + k] * self.d[k] * z[k];
                }
                *yi += self.sigma * bdz;
            }
            points.push(y.iter().map(|&v| reflect(v)).collect());
            samples.push(y);
        }
        self.asked += count;
        self.pending = Some(Batch {
            samples,
            points: points.clone(),
        });
        Some(points)
    }

    /// Takes the results of the last batch, in its order (one objective
    /// each; a violation for constraints), and updates the distribution
    /// (Hansen 2016, Appendix A, eqs. 41–47). A generation cut short by
    /// the budget only updates the best point.
    ///
    /// # Errors
    /// [`OptimizeError::NoBatch`] without a batch waiting,
    /// [`OptimizeError::BatchLength`] for a different number of results,
    /// [`OptimizeError::ObjectiveCount`] for a result (other than a failed
    /// one) without exactly one objective, [`OptimizeError::Violation`]
    /// for a negative violation. After an error the batch is still
    /// waiting.
    pub fn tell(&mut self, results: &[Evaluation]) -> Result<(), OptimizeError> {
        let batch = self.pending.as_ref().ok_or(OptimizeError::NoBatch)?;
        check_results(results, batch.points.len(), 1)?;
        let batch = self.pending.take().expect("checked above");
        let mut order: Vec<usize> = (0..results.len()).collect();
        order.sort_by(|&a, &b| feasibility_order(&results[a], &results[b]).then(a.cmp(&b)));
        let first = order[0];
        let better = match &self.best {
            None => true,
            Some((_, e)) => feasibility_order(&results[first], e).is_lt(),
        };
        if better {
            self.best = Some((batch.points[first].clone(), results[first].clone()));
        }
        if results.len() == self.p.lambda && !results[first].is_failed() {
            self.update(&batch.samples, &order);
        }
        Ok(())
    }

    /// The best point told so far (on the cube) and its result, by Deb's
    /// feasibility order; `None` before the first `tell`.
    pub fn best(&self) -> Option<(&[f64], &Evaluation)> {
        self.best.as_ref().map(|(x, e)| (x.as_slice(), e))
    }

    /// Evaluations asked so far (the batch waiting included).
    pub fn evaluations(&self) -> usize {
        self.asked
    }

    /// The largest standard deviation of the distribution, `σ max_k D_k`
    /// (cube units).
    pub fn spread(&self) -> f64 {
        self.sigma * self.d.iter().copied().fold(0.0, f64::max)
    }

    /// One update of mean, evolution paths, covariance and step size from
    /// the samples ranked by `order` (Hansen 2016, eqs. 41–47, c_m = 1).
    #[allow(non_snake_case)]
    fn update(&mut self, samples: &[Vec<f64>], order: &[usize]) {
        let n = self.n;
        let p = &self.p;
        // Steps y_i = (x_i:λ − m)/σ of the μ best, and their weighted mean.
        let steps: Vec<Vec<f64>> = order[..p.weights.len()]
            .iter()
            .map(|&k| {
                (0..n)
                    .map(|i| (samples[k][i] - self.mean[i]) / self.sigma)
                    .collect()
            })
            .collect();
        let mut y_w = vec![0.0; n];
        for (w, y) in p.weights.iter().zip(&steps) {
            for i in 0..n {
                y_w[i] += w * y[i];
            }
        }
        for i in 0..n {
            self.mean[i] += self.sigma * y_w[i];
        }
        // C^{-1/2} y_w = B D⁻¹ Bᵀ y_w.
        let mut bt_y = vec![0.0; n];
        for k in 0..n {
            for i in 0..n {
                bt_y[k] += self.b[i * n + k] * y_w[i];
            }
            bt_y[k] /= self.d[k];
        }
        let cs = p.c_sigma;
        let ps_gain = libm::sqrt(cs * (2.0 - cs) * p.mu_eff);
        for i in 0..n {
            let mut inv_sqrt_c_y = 0.0;
            for k in 0..n {
                inv_sqrt_c_y += self.b[i * n + k] * bt_y[k];
            }
            self.p_sigma[i] = (1.0 - cs) * self.p_sigma[i] + ps_gain * inv_sqrt_c_y;
        }
        let ps_norm = libm::sqrt(self.p_sigma.iter().map(|x| x * x).sum::<f64>());
        self.generation += 1;
        let ps_bias = libm::sqrt(1.0 - libm::pow(1.0 - cs, 2.0 * self.generation as f64));
        let h_sigma = ps_norm / ps_bias < (1.4 + 2.0 / (n as f64 + 1.0)) * p.chi_n;
        let cc = p.c_c;
        let pc_gain = if h_sigma {
            libm::sqrt(cc * (2.0 - cc) * p.mu_eff)
        } else {
            0.0
        };
        for i in 0..n {
            self.p_c[i] = (1.0 - cc) * self.p_c[i] + pc_gain * y_w[i];
        }
        // C ← (1 − c₁ − c_μ + c₁ δ(h_σ)) C + c₁ p_c p_cᵀ + c_μ Σ wᵢ yᵢ yᵢᵀ.
        let delta = if h_sigma { 0.0 } else { cc * (2.0 - cc) };
        let keep = 1.0 - p.c_1 - p.c_mu + p.c_1 * delta;
        for i in 0..n {
            for j in 0..=i {
                let mut rank_mu = 0.0;
                for (w, y) in p.weights.iter().zip(&steps) {
                    rank_mu += w * y[i] * y[j];
                }
                let cij =
                    keep * self.c[i * n + j] + p.c_1 * self.p_c[i] * self.p_c[j] + p.c_mu * rank_mu;
                self.c[i * n + j] = cij;
                self.c[j * n + i] = cij;
            }
        }
        let exponent = (cs / p.d_sigma) * (ps_norm / p.chi_n - 1.0);
        // σ beyond a few cube widths only folds samples again: cap it.
        self.sigma = (self.sigma * libm::exp(exponent.min(1.0))).min(10.0);
        let (lambda, B) = symmetric_eigen(&self.c, n);
        self.b = B;
        self.d = lambda
            .iter()
            .map(|&l| libm::sqrt(l.max(f64::MIN_POSITIVE)))
            .collect();
    }

    fn start(&self) -> &[f64] {
        &self.start
    }
}

/// Minimises `f` over `[0, 1]^dims` with [`Cmaes`], one point at a time:
/// `Err` or NaN from `f` counts as a failed evaluation (ranked last) and
/// never stops the search. Stops when the budget is spent or the
/// distribution is below the tolerance.
///
/// # Errors
/// Those of [`Cmaes::new`].
pub fn minimize<F>(dims: usize, settings: CmaesSettings, mut f: F) -> Result<Minimum, OptimizeError>
where
    F: FnMut(&[f64]) -> Result<f64, String>,
{
    let mut search = Cmaes::new(dims, settings)?;
    let mut failed = 0;
    while let Some(batch) = search.ask() {
        let results: Vec<Evaluation> = batch
            .iter()
            .map(|x| match f(x) {
                Ok(v) if !v.is_nan() => Evaluation::feasible(vec![v]),
                _ => {
                    failed += 1;
                    Evaluation::failed(1)
                }
            })
            .collect();
        search.tell(&results)?;
    }
    let evaluations = search.evaluations();
    Ok(match search.best() {
        Some((x, e)) if !e.is_failed() => Minimum {
            point: x.to_vec(),
            value: e.objectives[0],
            evaluations,
            failed,
        },
        _ => Minimum {
            point: search.start().to_vec(),
            value: f64::INFINITY,
            evaluations,
            failed,
        },
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reflection_folds_the_line_onto_the_cube() {
        for (y, x) in [
            (0.25, 0.25),
            (-0.25, 0.25),
            (1.25, 0.75),
            (2.25, 0.25),
            (-1.75, 0.25),
            (1.0, 1.0),
            (0.0, 0.0),
        ] {
            assert!((reflect(y) - x).abs() < 1e-15, "r({y}) = {}", reflect(y));
        }
    }

    #[test]
    fn default_parameters_follow_hansen_table_1() {
        // d = 10: λ = 4 + ⌊3 ln 10⌋ = 10, μ = 5, μ_eff ≈ 3.17 (Hansen
        // 2016, Table 1 and the remark below it).
        let s = Cmaes::new(10, CmaesSettings::default()).unwrap();
        assert_eq!(s.p.lambda, 10);
        assert_eq!(s.p.weights.len(), 5);
        assert!((s.p.weights.iter().sum::<f64>() - 1.0).abs() < 1e-15);
        assert!(s.p.weights.windows(2).all(|w| w[0] > w[1]));
        assert!((s.p.mu_eff - 3.1672).abs() < 1e-3, "{}", s.p.mu_eff);
        assert!(s.p.c_1 + s.p.c_mu <= 1.0);
        assert!((s.p.chi_n - 3.0847).abs() < 1e-3, "{}", s.p.chi_n);
    }
}
