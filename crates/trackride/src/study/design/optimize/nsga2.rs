//! NSGA-II (Deb, Pratap, Agarwal & Meyarivan 2002, "A fast and elitist
//! multiobjective genetic algorithm: NSGA-II", IEEE Trans. Evol. Comput.
//! 6(2)) on the unit cube, in ask/tell form.
//!
//! - The first batch is a Latin hypercube of `population` points
//!   ([`super::super::sampling::latin_hypercube`]).
//! - Every later batch is `population` offspring (the last one cut to the
//!   budget left): parents by binary tournament on the crowded comparison
//!   (lower constrained rank wins, then larger crowding distance, then a
//!   coin), bred pairwise by simulated binary crossover (SBX, Deb &
//!   Agrawal 1995, the bounded form of Deb's reference code `nsga2-v1.1`)
//!   with probability `crossover_probability`, and each coordinate mutated
//!   with probability `pₘ` by bounded polynomial mutation (Deb & Goyal
//!   1996, the same code).
//! - Survival is elitist (μ + λ): parents and offspring are sorted into
//!   constrained non-dominated fronts ([`super::pareto::pareto_ranks`]) and
//!   the fronts fill the next population in order, the last one to fit by
//!   decreasing crowding distance ([`super::pareto::crowding_distance`]).
//!
//! Constraints enter through constrained domination only (Deb 2002, §VI):
//! no penalty parameter. Failed evaluations (violation ∞) rank last and
//! die out as soon as enough other points exist.

use crate::terrain::rng::SplitMix64;

use super::super::sampling::{MAX_POINTS, latin_hypercube};
use super::pareto::{crowding_distance, pareto_ranks};
use super::{Evaluation, OptimizeError, check_results};

/// Settings of an NSGA-II search.
#[derive(Debug, Clone, PartialEq)]
pub struct Nsga2Settings {
    /// Points per generation: even, at least 4 (and at most
    /// [`MAX_POINTS`]).
    pub population: usize,
    /// Total evaluations, the initial population included; at least one
    /// population.
    pub budget: usize,
    /// Seed of the initial Latin hypercube and of the variation operators.
    pub seed: u64,
    /// SBX distribution index `η_c` ≥ 0 (large: children near parents).
    pub crossover_eta: f64,
    /// Polynomial-mutation distribution index `η_m` ≥ 0.
    pub mutation_eta: f64,
    /// Probability that a pair of parents is crossed, in [0, 1].
    pub crossover_probability: f64,
    /// Probability that a coordinate is mutated, in [0, 1]; `None` for
    /// `1/d`.
    pub mutation_probability: Option<f64>,
}

impl Default for Nsga2Settings {
    /// Population 40, budget 4 000, seed 1, `η_c = η_m = 20`,
    /// `p_c = 0.9`, `pₘ = 1/d` (Deb 2002, §V).
    fn default() -> Self {
        Self {
            population: 40,
            budget: 4000,
            seed: 1,
            crossover_eta: 20.0,
            mutation_eta: 20.0,
            crossover_probability: 0.9,
            mutation_probability: None,
        }
    }
}

impl Nsga2Settings {
    /// The defaults with a population of `max(40, 4 d)` for `dims`
    /// dimensions, and a budget of 100 generations of it.
    pub fn for_dims(dims: usize) -> Self {
        let population = (4 * dims).max(40);
        Self {
            population,
            budget: 100 * population,
            ..Self::default()
        }
    }
}

/// A point of the current non-dominated feasible set.
#[derive(Debug, Clone, PartialEq)]
pub struct FrontPoint {
    /// Coordinates on the unit cube.
    pub point: Vec<f64>,
    /// Its objectives.
    pub objectives: Vec<f64>,
}

/// A member of the population with its rank and crowding distance from
/// the sort that let it survive.
#[derive(Debug, Clone)]
struct Member {
    point: Vec<f64>,
    evaluation: Evaluation,
    rank: usize,
    crowding: f64,
}

/// An NSGA-II search in ask/tell form (see the module docs).
#[derive(Debug, Clone)]
pub struct Nsga2 {
    dims: usize,
    objectives: usize,
    settings: Nsga2Settings,
    mutation_probability: f64,
    lhs_seed: u64,
    rng: SplitMix64,
    population: Vec<Member>,
    pending: Option<Vec<Vec<f64>>>,
    asked: usize,
}

/// Checks that `value` is finite and at least `min` (and at most `max`).
fn check_setting(name: &'static str, value: f64, min: f64, max: f64) -> Result<(), OptimizeError> {
    if value.is_finite() && value >= min && value <= max {
        Ok(())
    } else {
        Err(OptimizeError::Setting {
            name,
            value,
            reason: if max.is_finite() {
                "must lie in [0, 1]"
            } else {
                "must be finite and ≥ 0"
            },
        })
    }
}

impl Nsga2 {
    /// A search over `[0, 1]^dims` for `objectives` minimised objectives.
    ///
    /// # Errors
    /// [`OptimizeError::NoDimensions`], [`OptimizeError::NoObjectives`],
    /// [`OptimizeError::Population`] for a population that is odd, below
    /// 4 or above [`MAX_POINTS`], [`OptimizeError::Budget`] for a budget
    /// below one population,
    /// [`OptimizeError::Setting`] for a negative or non-finite distribution
    /// index or a probability outside [0, 1].
    pub fn new(
        dims: usize,
        objectives: usize,
        settings: Nsga2Settings,
    ) -> Result<Self, OptimizeError> {
        if dims == 0 {
            return Err(OptimizeError::NoDimensions);
        }
        if objectives == 0 {
            return Err(OptimizeError::NoObjectives);
        }
        let population = settings.population;
        if population < 4 || population % 2 != 0 || population > MAX_POINTS {
            return Err(OptimizeError::Population { population });
        }
        if settings.budget < population {
            return Err(OptimizeError::Budget {
                budget: settings.budget,
                batch: population,
            });
        }
        check_setting("crossover_eta", settings.crossover_eta, 0.0, f64::INFINITY)?;
        check_setting("mutation_eta", settings.mutation_eta, 0.0, f64::INFINITY)?;
        check_setting(
            "crossover_probability",
            settings.crossover_probability,
            0.0,
            1.0,
        )?;
        let mutation_probability = settings.mutation_probability.unwrap_or(1.0 / dims as f64);
        check_setting("mutation_probability", mutation_probability, 0.0, 1.0)?;
        // Two independent streams from the seed: the hypercube's and the
        // variation operators'.
        let mut seeder = SplitMix64::new(settings.seed);
        let lhs_seed = seeder.next_u64();
        let rng = SplitMix64::new(seeder.next_u64());
        Ok(Self {
            dims,
            objectives,
            settings,
            mutation_probability,
            lhs_seed,
            rng,
            population: Vec::new(),
            pending: None,
            asked: 0,
        })
    }

    /// The next batch of points to evaluate: the initial Latin hypercube,
    /// then one generation of offspring, the last cut to the budget left;
    /// `None` once the budget is spent. Until the batch is told, asking
    /// again returns the same batch.
    pub fn ask(&mut self) -> Option<Vec<Vec<f64>>> {
        if let Some(batch) = &self.pending {
            return Some(batch.clone());
        }
        let left = self.settings.budget - self.asked;
        if left == 0 {
            return None;
        }
        let batch = if self.population.is_empty() {
            latin_hypercube(self.settings.population, self.dims, self.lhs_seed)
                .expect("a population of at least 4 and at most the budget is a valid plan")
        } else {
            self.offspring(left.min(self.settings.population))
        };
        self.asked += batch.len();
        self.pending = Some(batch.clone());
        Some(batch)
    }

    /// Takes the results of the last batch, in its order, and selects the
    /// next population.
    ///
    /// # Errors
    /// [`OptimizeError::NoBatch`] without a batch waiting,
    /// [`OptimizeError::BatchLength`] for a different number of results,
    /// [`OptimizeError::ObjectiveCount`] for a result (other than a failed
    /// one) with the wrong number of objectives,
    /// [`OptimizeError::Violation`] for a negative violation. After an
    /// error the batch is still waiting.
    pub fn tell(&mut self, results: &[Evaluation]) -> Result<(), OptimizeError> {
        let batch = self.pending.as_ref().ok_or(OptimizeError::NoBatch)?;
        check_results(results, batch.len(), self.objectives)?;
        let batch = self.pending.take().expect("checked above");
        let mut merged = std::mem::take(&mut self.population);
        for (point, r) in batch.into_iter().zip(results) {
            let evaluation = if r.is_failed() {
                Evaluation::failed(self.objectives)
            } else {
                r.clone()
            };
            merged.push(Member {
                point,
                evaluation,
                rank: 0,
                crowding: 0.0,
            });
        }
        self.population = survivors(merged, self.settings.population);
        Ok(())
    }

    /// The non-dominated feasible members of the current population
    /// (rank 1 with violation 0), sorted by their objectives, duplicates
    /// removed. Empty before the first `tell` and while no feasible point
    /// has been found.
    pub fn front(&self) -> Vec<FrontPoint> {
        let mut front: Vec<FrontPoint> = self
            .population
            .iter()
            .filter(|m| m.rank == 1 && m.evaluation.violation == 0.0)
            .map(|m| FrontPoint {
                point: m.point.clone(),
                objectives: m.evaluation.objectives.clone(),
            })
            .collect();
        front.sort_by(|a, b| {
            let key = |p: &FrontPoint| {
                p.objectives
                    .iter()
                    .chain(&p.point)
                    .copied()
                    .collect::<Vec<_>>()
            };
            key(a)
                .iter()
                .zip(&key(b))
                .map(|(x, y)| x.total_cmp(y))
                .find(|o| o.is_ne())
                .unwrap_or(std::cmp::Ordering::Equal)
        });
        front.dedup();
        front
    }

    /// Evaluations asked so far (the batch waiting included).
    pub fn evaluations(&self) -> usize {
        self.asked
    }

    /// `count` offspring of the current population (`count` ≤ population).
    fn offspring(&mut self, count: usize) -> Vec<Vec<f64>> {
        let mut children = Vec::with_capacity(count + 1);
        while children.len() < count {
            let a = self.tournament();
            let b = self.tournament();
            let (mut c1, mut c2) = self.crossover(a, b);
            self.mutate(&mut c1);
            self.mutate(&mut c2);
            children.push(c1);
            children.push(c2);
        }
        children.truncate(count);
        children
    }

    /// Binary tournament on the crowded comparison (Deb 2002, §III-C):
    /// the index of the winner of two members drawn at random.
    fn tournament(&mut self) -> usize {
        let n = self.population.len();
        let a = self.rng.index(n);
        let b = self.rng.index(n);
        let (ma, mb) = (&self.population[a], &self.population[b]);
        if ma.rank != mb.rank {
            return if ma.rank < mb.rank { a } else { b };
        }
        if ma.crowding != mb.crowding {
            return if ma.crowding > mb.crowding { a } else { b };
        }
        if self.rng.next_f64() < 0.5 { a } else { b }
    }

    /// Simulated binary crossover of members `a` and `b` on [0, 1] (Deb &
    /// Agrawal 1995; bounded form of `nsga2-v1.1`'s `realcross`): with
    /// probability `p_c`, each coordinate with probability 1/2 becomes
    /// `½[(y₁ + y₂) ∓ β_q (y₂ − y₁)]`, `β_q` drawn from the spread
    /// distribution of index `η_c` truncated to the bounds.
    fn crossover(&mut self, a: usize, b: usize) -> (Vec<f64>, Vec<f64>) {
        let mut c1 = self.population[a].point.clone();
        let mut c2 = self.population[b].point.clone();
        if self.rng.next_f64() > self.settings.crossover_probability {
            return (c1, c2);
        }
        let eta = self.settings.crossover_eta;
        let spread = |beta: f64, u: f64| {
            let alpha = 2.0 - libm::pow(beta, -(eta + 1.0));
            if u <= 1.0 / alpha {
                libm::pow(u * alpha, 1.0 / (eta + 1.0))
            } else {
                libm::pow(1.0 / (2.0 - u * alpha), 1.0 / (eta + 1.0))
            }
        };
        for j in 0..self.dims {
            if self.rng.next_f64() > 0.5 {
                continue;
            }
            let (p1, p2) = (c1[j], c2[j]);
            if (p1 - p2).abs() <= 1e-14 {
                continue;
            }
            let (y1, y2) = (p1.min(p2), p1.max(p2));
            let u = self.rng.next_f64();
            let low = 0.5 * ((y1 + y2) - spread(1.0 + 2.0 * y1 / (y2 - y1), u) * (y2 - y1));
            let high =
                0.5 * ((y1 + y2) + spread(1.0 + 2.0 * (1.0 - y2) / (y2 - y1), u) * (y2 - y1));
            let (low, high) = (low.clamp(0.0, 1.0), high.clamp(0.0, 1.0));
            if self.rng.next_f64() <= 0.5 {
                (c1[j], c2[j]) = (high, low);
            } else {
                (c1[j], c2[j]) = (low, high);
            }
        }
        (c1, c2)
    }

    /// Bounded polynomial mutation on [0, 1] (Deb & Goyal 1996; the form of
    /// `nsga2-v1.1`'s `real_mutate_ind`): each coordinate with probability
    /// `pₘ` moves by `δ_q`, drawn with distribution index `η_m` so that it
    /// stays within the bounds.
    fn mutate(&mut self, x: &mut [f64]) {
        let eta = self.settings.mutation_eta;
        let power = 1.0 / (eta + 1.0);
        for y in x.iter_mut() {
            if self.rng.next_f64() > self.mutation_probability {
                continue;
            }
            let u = self.rng.next_f64();
            let delta = if u <= 0.5 {
                let xy = 1.0 - *y;
                let val = 2.0 * u + (1.0 - 2.0 * u) * libm::pow(xy, eta + 1.0);
                libm::pow(val, power) - 1.0
            } else {
                let xy = *y;
                let val = 2.0 * (1.0 - u) + 2.0 * (u - 0.5) * libm::pow(xy, eta + 1.0);
                1.0 - libm::pow(val, power)
            };
            *y = (*y + delta).clamp(0.0, 1.0);
        }
    }
}

/// Elitist survival (Deb 2002, §III-C): the `n` best of `merged` by
/// constrained rank, the last front to fit by decreasing crowding
/// distance (ties by position). Each survivor keeps the rank and crowding
/// distance of this sort.
fn survivors(mut merged: Vec<Member>, n: usize) -> Vec<Member> {
    let objectives: Vec<Vec<f64>> = merged
        .iter()
        .map(|m| m.evaluation.objectives.clone())
        .collect();
    let violation: Vec<f64> = merged.iter().map(|m| m.evaluation.violation).collect();
    let ranks = pareto_ranks(&objectives, &violation);
    let worst = ranks.iter().copied().max().unwrap_or(0);
    let mut fronts: Vec<Vec<usize>> = vec![Vec::new(); worst + 1];
    for (i, &r) in ranks.iter().enumerate() {
        fronts[r].push(i);
    }
    let mut keep: Vec<usize> = Vec::with_capacity(n);
    for front in fronts.iter().filter(|f| !f.is_empty()) {
        let crowding = crowding_distance(&objectives, front);
        for (&i, &c) in front.iter().zip(&crowding) {
            merged[i].rank = ranks[i];
            merged[i].crowding = c;
        }
        if keep.len() + front.len() <= n {
            keep.extend(front);
        } else {
            let mut order: Vec<usize> = (0..front.len()).collect();
            order.sort_by(|&a, &b| crowding[b].total_cmp(&crowding[a]).then(a.cmp(&b)));
            keep.extend(order.iter().take(n - keep.len()).map(|&k| front[k]));
        }
        if keep.len() == n {
            break;
        }
    }
    keep.sort_unstable();
    let mut slots: Vec<Option<Member>> = merged.into_iter().map(Some).collect();
    keep.iter()
        .map(|&i| slots[i].take().expect("each index kept once"))
        .collect()
}
