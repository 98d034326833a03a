//! Sampling plans on the unit cube `[0, 1]^d`, reproducible from a seed on
//! every machine (the generator is the crate's own SplitMix64).
//!
//! - [`full_factorial`]: every combination of `levels_k` evenly spaced
//!   levels per dimension, `x = i / (levels_k − 1)` (the centre, 0.5, for a
//!   single level), in lexicographic order, the last dimension fastest.
//! - [`latin_hypercube`]: `n` points such that in every dimension each of
//!   the `n` strata `[j/n, (j+1)/n)` holds exactly one point (McKay,
//!   Beckman & Conover 1979), the point uniform within its stratum and the
//!   strata of each dimension in an independent random order.

use thiserror::Error;

use crate::terrain::rng::SplitMix64;

/// Largest number of points a plan may have (a study of more variants is
/// refused before anything runs).
pub const MAX_POINTS: usize = 10_000_000;

/// Why a plan cannot be made.
#[derive(Debug, Error, Clone, PartialEq, Eq)]
pub enum SamplingError {
    /// No dimension, or a dimension with no level.
    #[error("a sampling plan needs at least one parameter and one level (or sample) each")]
    Empty,
    /// The plan would exceed [`MAX_POINTS`].
    #[error("the plan has {points} points, more than {MAX_POINTS}")]
    TooMany {
        /// Points asked for (saturated at `usize::MAX`).
        points: usize,
    },
}

/// Every combination of `levels[k]` evenly spaced levels of each dimension
/// k: point `(i_1, …, i_d)` is `x_k = i_k / (levels[k] − 1)`, or 0.5 when
/// `levels[k] = 1`; the last dimension varies fastest.
///
/// # Errors
/// [`SamplingError::Empty`] without a dimension or with a zero level count,
/// [`SamplingError::TooMany`] when `Π levels[k]` exceeds [`MAX_POINTS`].
pub fn full_factorial(levels: &[usize]) -> Result<Vec<Vec<f64>>, SamplingError> {
    if levels.is_empty() || levels.contains(&0) {
        return Err(SamplingError::Empty);
    }
    let points = levels
        .iter()
        .try_fold(1usize, |p, &l| p.checked_mul(l))
        .unwrap_or(usize::MAX);
    if points > MAX_POINTS {
        return Err(SamplingError::TooMany { points });
    }
    let level = |i: usize, n: usize| {
        if n == 1 {
            0.5
        } else {
            i as f64 / (n - 1) as f64
        }
    };
    let mut out = Vec::with_capacity(points);
    let mut index = vec![0usize; levels.len()];
    for _ in 0..points {
        out.push(
            index
                .iter()
                .zip(levels)
                .map(|(&i, &n)| level(i, n))
                .collect(),
        );
        // Advance the mixed-radix counter, last digit fastest.
        for k in (0..levels.len()).rev() {
            index[k] += 1;
            if index[k] < levels[k] {
                break;
            }
            index[k] = 0;
        }
    }
    Ok(out)
}

/// `n` points of a Latin hypercube in `dims` dimensions from `seed`: in
/// dimension k, point i lies in stratum `π_k(i)` (a random permutation of
/// `0..n`, Fisher–Yates), at `x = (π_k(i) + u) / n` with `u` uniform in
/// [0, 1).
///
/// # Errors
/// [`SamplingError::Empty`] for `n = 0` or `dims = 0`,
/// [`SamplingError::TooMany`] for `n` above [`MAX_POINTS`].
pub fn latin_hypercube(n: usize, dims: usize, seed: u64) -> Result<Vec<Vec<f64>>, SamplingError> {
    if n == 0 || dims == 0 {
        return Err(SamplingError::Empty);
    }
    if n > MAX_POINTS {
        return Err(SamplingError::TooMany { points: n });
    }
    let mut rng = SplitMix64::new(seed);
    let mut out = vec![vec![0.0; dims]; n];
    let mut strata: Vec<usize> = (0..n).collect();
    for k in 0..dims {
        for (i, s) in strata.iter_mut().enumerate() {
            *s = i;
        }
        for i in (1..n).rev() {
            strata.swap(i, rng.index(i + 1));
        }
        for (point, &s) in out.iter_mut().zip(&strata) {
            point[k] = (s as f64 + rng.next_f64()) / n as f64;
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn full_factorial_lists_every_combination_last_dimension_fastest() {
        let p = full_factorial(&[2, 3]).unwrap();
        let want = [
            [0.0, 0.0],
            [0.0, 0.5],
            [0.0, 1.0],
            [1.0, 0.0],
            [1.0, 0.5],
            [1.0, 1.0],
        ];
        assert_eq!(p.len(), want.len());
        for (a, b) in p.iter().zip(want) {
            assert_eq!(a[..], b[..]);
        }
        assert_eq!(full_factorial(&[1]).unwrap(), vec![vec![0.5]]);
        assert_eq!(full_factorial(&[]), Err(SamplingError::Empty));
        assert_eq!(full_factorial(&[3, 0]), Err(SamplingError::Empty));
        assert!(matches!(
            full_factorial(&[1000; 4]),
            Err(SamplingError::TooMany { .. })
        ));
        assert!(matches!(
            full_factorial(&[usize::MAX, 2]),
            Err(SamplingError::TooMany { points: usize::MAX })
        ));
    }

    /// Every stratum of every dimension holds exactly one point, points are
    /// in [0, 1), the seed reproduces the plan and another seed changes it,
    /// and the dimensions are not the same permutation.
    #[test]
    fn latin_hypercube_fills_each_stratum_once() {
        let (n, d) = (97, 5);
        let p = latin_hypercube(n, d, 7).unwrap();
        assert_eq!(p.len(), n);
        for k in 0..d {
            let mut seen = vec![0; n];
            for x in &p {
                assert!((0.0..1.0).contains(&x[k]), "{}", x[k]);
                seen[(x[k] * n as f64) as usize] += 1;
            }
            assert!(seen.iter().all(|&c| c == 1), "dimension {k}: {seen:?}");
        }
        assert_eq!(p, latin_hypercube(n, d, 7).unwrap());
        assert_ne!(p, latin_hypercube(n, d, 8).unwrap());
        let stratum =
            |k: usize| -> Vec<usize> { p.iter().map(|x| (x[k] * n as f64) as usize).collect() };
        assert_ne!(stratum(0), stratum(1));
        // The sample mean of a stratified uniform is close to 1/2 (within
        // about 1/n, far tighter than the 1/√(12 n) of plain random points).
        for k in 0..d {
            let mean = p.iter().map(|x| x[k]).sum::<f64>() / n as f64;
            assert!((mean - 0.5).abs() < 1.0 / n as f64, "{mean}");
        }
        assert_eq!(latin_hypercube(0, 3, 1), Err(SamplingError::Empty));
        assert_eq!(latin_hypercube(3, 0, 1), Err(SamplingError::Empty));
        assert!(matches!(
            latin_hypercube(MAX_POINTS + 1, 1, 1),
            Err(SamplingError::TooMany { .. })
        ));
    }
}
