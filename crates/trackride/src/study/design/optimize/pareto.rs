//! Constrained non-dominated sorting and crowding distance (Deb, Pratap,
//! Agarwal & Meyarivan 2002, "A fast and elitist multiobjective genetic
//! algorithm: NSGA-II", IEEE Trans. Evol. Comput. 6(2), §III-A, §III-B and
//! §VI), beside the brute-force filter [`non_dominated`] that tests hold
//! the fast sort to.
//!
//! All objectives are minimised. Point `a` *constrained-dominates* `b`
//! (Deb 2002, §VI, Definition 1) when
//! 1. `a` is feasible (violation 0) and `b` is not, or
//! 2. both are infeasible and `a` has the smaller total violation, or
//! 3. both are feasible and `a` Pareto-dominates `b`: `f_m(a) ≤ f_m(b)` for
//!    every objective and `<` for at least one.
//!
//! A point with a NaN objective or a NaN violation is treated as failed
//! (violation ∞), and two failed points do not dominate each other, so the
//! failed points share the last rank and never reach a better one.

use std::cmp::Ordering;

/// The violation a point sorts by: ∞ for a failed point (NaN objective or
/// NaN or ∞ violation), 0 for a negative violation, else the violation.
fn effective_violation(objectives: &[f64], violation: f64) -> f64 {
    if violation.is_nan() || objectives.iter().any(|f| f.is_nan()) {
        f64::INFINITY
    } else {
        violation.max(0.0)
    }
}

/// Pareto dominance of two objective vectors (minimisation): `a ≤ b` in
/// every component and `a < b` in at least one.
pub fn dominates(a: &[f64], b: &[f64]) -> bool {
    let mut strictly = false;
    for (x, y) in a.iter().zip(b) {
        if x > y {
            return false;
        }
        if x < y {
            strictly = true;
        }
    }
    strictly
}

/// Constrained domination (Deb 2002, §VI) of `a` over `b`, given their
/// objectives and effective violations (see the module docs).
fn constrained_dominates(a: &[f64], va: f64, b: &[f64], vb: f64) -> bool {
    match (va > 0.0, vb > 0.0) {
        (false, true) => true,
        (true, false) => false,
        (true, true) => va < vb,
        (false, false) => dominates(a, b),
    }
}

/// Pareto rank of every point under constrained domination by Deb's fast
/// non-dominated sort (Deb 2002, §III-A, O(M N²)): rank 1 is the set of
/// points no other point constrained-dominates, rank k + 1 the set
/// dominated only by points of ranks ≤ k.
///
/// `objectives[i]` are point i's minimised objectives and `violation[i]`
/// its total constraint violation (0 = feasible; `f64::INFINITY` with NaN
/// objectives for a failed evaluation). Failed points (NaN anywhere, or an
/// infinite violation) all get the last rank. Infeasible points rank after
/// every feasible one, ordered by their violation.
///
/// # Panics
/// When `objectives` and `violation` differ in length.
pub fn pareto_ranks(objectives: &[Vec<f64>], violation: &[f64]) -> Vec<usize> {
    assert_eq!(objectives.len(), violation.len(), "one violation per point");
    let n = objectives.len();
    let v: Vec<f64> = objectives
        .iter()
        .zip(violation)
        .map(|(f, &v)| effective_violation(f, v))
        .collect();
    // dominated[p]: the points p dominates; count[q]: how many dominate q.
    let mut dominated: Vec<Vec<usize>> = vec![Vec::new(); n];
    let mut count = vec![0usize; n];
    for p in 0..n {
        for q in p + 1..n {
            if constrained_dominates(&objectives[p], v[p], &objectives[q], v[q]) {
                dominated[p].push(q);
                count[q] += 1;
            } else if constrained_dominates(&objectives[q], v[q], &objectives[p], v[p]) {
                dominated[q].push(p);
                count[p] += 1;
            }
        }
    }
    let mut rank = vec![0usize; n];
    let mut front: Vec<usize> = (0..n).filter(|&p| count[p] == 0).collect();
    let mut r = 1;
    while !front.is_empty() {
        let mut next = Vec::new();
        for &p in &front {
            rank[p] = r;
            for &q in &dominated[p] {
                count[q] -= 1;
                if count[q] == 0 {
                    next.push(q);
                }
            }
        }
        next.sort_unstable();
        front = next;
        r += 1;
    }
    rank
}

/// Crowding distance of each member of one front (Deb 2002, §III-B): for
/// every objective m, the members sorted by `f_m`, the two extremes get ∞
/// and an interior member adds `(f_m[next] − f_m[previous]) / (f_m,max −
/// f_m,min)`, the normalised side of the cuboid its neighbours span.
///
/// `front` holds indices into `objectives`; the result is in `front`'s
/// order. Ties sort by index, so the result does not depend on the sort
/// algorithm. An objective whose range over the front is zero or not
/// finite (a front of failed points) adds nothing. Fronts of one or two
/// members are all ∞.
pub fn crowding_distance(objectives: &[Vec<f64>], front: &[usize]) -> Vec<f64> {
    let n = front.len();
    let mut distance = vec![0.0; n];
    if n <= 2 {
        return vec![f64::INFINITY; n];
    }
    let m = objectives[front[0]].len();
    let mut order: Vec<usize> = (0..n).collect();
    for k in 0..m {
        let value = |i: usize| objectives[front[i]].get(k).copied().unwrap_or(f64::NAN);
        order.sort_by(|&a, &b| match value(a).total_cmp(&value(b)) {
            Ordering::Equal => front[a].cmp(&front[b]),
            o => o,
        });
        distance[order[0]] = f64::INFINITY;
        distance[order[n - 1]] = f64::INFINITY;
        let range = value(order[n - 1]) - value(order[0]);
        if !(range > 0.0 && range.is_finite()) {
            continue;
        }
        for w in 1..n - 1 {
            let step = (value(order[w + 1]) - value(order[w - 1])) / range;
            if step.is_finite() {
                distance[order[w]] += step;
            }
        }
    }
    distance
}

/// The brute-force non-dominated filter, the slow reference of
/// [`pareto_ranks`]: point i is non-dominated when no point j Pareto-
/// dominates it (every objective ≤, one <), checked against all n points
/// (O(M n²)). A point with a NaN objective is never non-dominated and
/// never dominates. No constraints: filter the feasible points first.
pub fn non_dominated(objectives: &[Vec<f64>]) -> Vec<bool> {
    let valid = |f: &[f64]| !f.iter().any(|x| x.is_nan());
    objectives
        .iter()
        .map(|a| {
            valid(a)
                && !objectives.iter().any(|b| {
                    valid(b)
                        && b.iter().zip(a).all(|(x, y)| x <= y)
                        && b.iter().zip(a).any(|(x, y)| x < y)
                })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// Constrained ranks by peeling with the brute-force filter: the
    /// feasible points front by front, then the infeasible ones by
    /// increasing violation, failed points last.
    fn ranks_by_peeling(objectives: &[Vec<f64>], violation: &[f64]) -> Vec<usize> {
        let n = objectives.len();
        let v: Vec<f64> = objectives
            .iter()
            .zip(violation)
            .map(|(f, &v)| effective_violation(f, v))
            .collect();
        let mut rank = vec![0; n];
        let mut r = 0;
        let mut left: Vec<usize> = (0..n).filter(|&i| v[i] == 0.0).collect();
        while !left.is_empty() {
            r += 1;
            let sub: Vec<Vec<f64>> = left.iter().map(|&i| objectives[i].clone()).collect();
            let nd = non_dominated(&sub);
            let mut rest = Vec::new();
            for (&i, keep) in left.iter().zip(nd) {
                if keep {
                    rank[i] = r;
                } else {
                    rest.push(i);
                }
            }
            left = rest;
        }
        let mut levels: Vec<f64> = v.iter().copied().filter(|&x| x > 0.0).collect();
        levels.sort_by(f64::total_cmp);
        levels.dedup();
        for level in levels {
            r += 1;
            for i in 0..n {
                if v[i] == level {
                    rank[i] = r;
                }
            }
        }
        rank
    }

    /// Objectives on a coarse grid (so ties and duplicates occur), a third
    /// of the points infeasible, some failed.
    fn points() -> impl Strategy<Value = (Vec<Vec<f64>>, Vec<f64>)> {
        (1usize..4).prop_flat_map(|m| {
            prop::collection::vec(
                (
                    prop::collection::vec(0u8..6, m),
                    prop_oneof![4 => Just(0.0), 1 => (1u8..4).prop_map(f64::from), 1 => Just(f64::INFINITY)],
                ),
                0..40,
            )
            .prop_map(|pts| {
                let mut objectives = Vec::new();
                let mut violation = Vec::new();
                for (f, v) in pts {
                    if v.is_infinite() {
                        objectives.push(vec![f64::NAN; f.len()]);
                    } else {
                        objectives.push(f.into_iter().map(f64::from).collect());
                    }
                    violation.push(v);
                }
                (objectives, violation)
            })
        })
    }

    proptest! {
        /// The fast sort gives the ranks of peeling with the brute-force
        /// filter; within one rank no point dominates another; every point
        /// of rank k > 1 is dominated by one of rank k − 1.
        #[test]
        fn fast_sort_matches_brute_force((objectives, violation) in points()) {
            let ranks = pareto_ranks(&objectives, &violation);
            prop_assert_eq!(&ranks, &ranks_by_peeling(&objectives, &violation));
            let n = objectives.len();
            let v: Vec<f64> = (0..n).map(|i| effective_violation(&objectives[i], violation[i])).collect();
            let cd = |a: usize, b: usize| constrained_dominates(&objectives[a], v[a], &objectives[b], v[b]);
            for a in 0..n {
                for b in 0..n {
                    if ranks[a] == ranks[b] {
                        prop_assert!(!cd(a, b));
                    }
                }
                if ranks[a] > 1 {
                    prop_assert!((0..n).any(|b| ranks[b] == ranks[a] - 1 && cd(b, a)));
                }
            }
            // Unconstrained: rank 1 is exactly the brute-force filter.
            let feasible: Vec<Vec<f64>> = objectives.iter().zip(&violation)
                .filter(|(_, v)| **v == 0.0).map(|(f, _)| f.clone()).collect();
            let ranks = pareto_ranks(&feasible, &vec![0.0; feasible.len()]);
            let nd = non_dominated(&feasible);
            for (r, keep) in ranks.iter().zip(nd) {
                prop_assert_eq!(*r == 1, keep);
            }
        }
    }

    #[test]
    fn failed_points_take_the_last_rank_without_panicking() {
        let objectives = vec![
            vec![f64::NAN, 1.0],
            vec![1.0, 2.0],
            vec![2.0, 1.0],
            vec![3.0, 3.0],
            vec![0.0, 0.0],
            vec![f64::NAN, f64::NAN],
            vec![5.0, 5.0],
        ];
        // Point 0: a NaN objective with violation 0 counts as failed;
        // point 4 dominates everything but is infeasible; point 6 failed
        // by its violation though its objectives are numbers.
        let violation = [0.0, 0.0, 0.0, 0.0, 0.5, f64::INFINITY, f64::NAN];
        let ranks = pareto_ranks(&objectives, &violation);
        assert_eq!(ranks, vec![4, 1, 1, 2, 3, 4, 4]);
        assert_eq!(pareto_ranks(&[], &[]), Vec::<usize>::new());
        // Only failed points: one front.
        let ranks = pareto_ranks(&[vec![f64::NAN], vec![f64::NAN]], &[f64::INFINITY; 2]);
        assert_eq!(ranks, vec![1, 1]);
        assert_eq!(
            non_dominated(&objectives),
            vec![false, false, false, false, true, false, false]
        );
    }

    #[test]
    fn crowding_distance_follows_deb() {
        // Four points on a line f2 = 3 − f1, given out of order.
        let objectives = vec![
            vec![0.0, 3.0],
            vec![2.0, 1.0],
            vec![1.0, 2.0],
            vec![3.0, 0.0],
            vec![9.0, 9.0],
        ];
        let d = crowding_distance(&objectives, &[1, 0, 3, 2]);
        // Point 1 (f1 = 2): neighbours at f1 = 1 and 3 → 2/3 per objective.
        assert_eq!(d[0], 4.0 / 3.0);
        assert_eq!(d[3], 4.0 / 3.0);
        assert!(d[1].is_infinite() && d[2].is_infinite());
        assert_eq!(
            crowding_distance(&objectives, &[4, 2]),
            vec![f64::INFINITY; 2]
        );
        let failed = vec![vec![f64::NAN]; 3];
        let d = crowding_distance(&failed, &[0, 1, 2]);
        assert_eq!(d[1], 0.0);
    }
}
