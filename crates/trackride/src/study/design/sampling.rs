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
//! - [`sobol()`]: the first `n` points of Sobol's sequence (Joe & Kuo 2008
//!   direction numbers) under a seeded random digital shift, a
//!   low-discrepancy set whose `2^m`-point prefixes are `(t, m, d)`-nets.

use sobol::Sobol;
use sobol::params::JoeKuoD6;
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
    /// More dimensions than the Sobol' direction numbers cover.
    #[error("a Sobol' sequence has at most {max} dimensions, {dims} were asked for")]
    TooManyDimensions {
        /// Dimensions asked for.
        dims: usize,
        /// [`SOBOL_MAX_DIMS`].
        max: usize,
    },
}

/// Most dimensions [`sobol()`] can make: the rows of Joe & Kuo's table
/// `new-joe-kuo-6.21201`, plus the first dimension, which needs none.
pub const SOBOL_MAX_DIMS: usize = 21_201;

/// Binary digits of every Sobol' coordinate: the 53 of an `f64` significand,
/// so that `x = k / 2^53` is exact.
const SOBOL_BITS: usize = 53;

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

/// The first `n` points of a scrambled Sobol' sequence in `[0, 1)^dims`.
///
/// **Sequence.** Dimension 1 is the van der Corput sequence in base 2;
/// dimension `k ≥ 2` uses the primitive polynomial and initial direction
/// numbers of row `k` of Joe & Kuo's `new-joe-kuo-6.21201` table (S. Joe and
/// F. Y. Kuo, "Constructing Sobol sequences with better two-dimensional
/// projections", SIAM J. Sci. Comput. 30 (2008) 2635–2654), the same table
/// as SciPy's `qmc.Sobol`. Points come in Gray-code order (Antonov & Saleev
/// 1979): `x_i = x_{i−1} ⊕ v_c`, `c` the position of the lowest zero bit of
/// `i − 1`, each coordinate a 53-bit binary fraction `k / 2^53`. The
/// generator and the table are the `sobol` crate's.
///
/// **Scrambling: a random digital shift** (e.g. Dick & Pillichshammer,
/// *Digital Nets and Sequences*, 2010, §4.4.1). Dimension `k` draws one
/// random 53-bit word `e_k` from SplitMix64(`seed`) and every coordinate's
/// digits are XOR-ed with it: `x'_k = (k_k ⊕ e_k) / 2^53`. XOR with a fixed
/// word permutes the binary intervals `[a/2^q, (a+1)/2^q)` of each length
/// (interval `a` goes to interval `a ⊕ ⌊e_k / 2^(53−q)⌋`), so every
/// elementary box of the shifted set holds exactly as many points as a box
/// of the same shape held before: the `(t, m, d)`-net property of every
/// `2^m`-point prefix, and with it the balance of each coordinate, is kept,
/// while each point becomes uniform on the cube (to 53 bits), which makes
/// the rule an unbiased randomised QMC rule that a seed reproduces. Owen's nested scrambling would also
/// randomise the correlation between digits, but the crate does not offer it,
/// and the shift is enough for unbiased estimates and a random first point.
///
/// **The first point is kept.** The unshifted sequence starts at the origin;
/// after the shift it is the random point `e`. Dropping it would break the
/// balance of every `2^m` prefix (A. B. Owen, "On dropping the first Sobol'
/// point", MCQMC 2020, 2022), so `n` should be a power of two for the net
/// properties; any `n ≥ 1` is accepted.
///
/// # Errors
/// [`SamplingError::Empty`] for `n = 0` or `dims = 0`,
/// [`SamplingError::TooMany`] for `n` above [`MAX_POINTS`],
/// [`SamplingError::TooManyDimensions`] for `dims` above [`SOBOL_MAX_DIMS`].
pub fn sobol(n: usize, dims: usize, seed: u64) -> Result<Vec<Vec<f64>>, SamplingError> {
    let digits = sobol_digits(n, dims)?;
    let mut rng = SplitMix64::new(seed);
    let shift: Vec<u64> = (0..dims)
        .map(|_| rng.next_u64() >> (64 - SOBOL_BITS))
        .collect();
    let scale = 1.0 / (1u64 << SOBOL_BITS) as f64;
    Ok(digits
        .into_iter()
        .map(|point| {
            point
                .iter()
                .zip(&shift)
                .map(|(&k, &e)| (k ^ e) as f64 * scale)
                .collect()
        })
        .collect())
}

/// The unscrambled Sobol' points of [`sobol()`] as 53-bit integers `k`
/// (`x = k / 2^53`).
fn sobol_digits(n: usize, dims: usize) -> Result<Vec<Vec<u64>>, SamplingError> {
    if n == 0 || dims == 0 {
        return Err(SamplingError::Empty);
    }
    if n > MAX_POINTS {
        return Err(SamplingError::TooMany { points: n });
    }
    if dims > SOBOL_MAX_DIMS {
        return Err(SamplingError::TooManyDimensions {
            dims,
            max: SOBOL_MAX_DIMS,
        });
    }
    // The 1,000-dimension table is the first 999 rows of the full one and
    // much quicker to unpack.
    let params = if dims <= 1000 {
        JoeKuoD6::standard()
    } else {
        JoeKuoD6::extended()
    };
    // u64 words with 53 significant bits at the top (the crate's layout).
    let sequence = Sobol::<u64>::new_with_resolution::<u32>(dims, &params, Some(SOBOL_BITS));
    let low_bits = 64 - SOBOL_BITS;
    Ok(sequence
        .take(n)
        .map(|point| point.into_iter().map(|w| w >> low_bits).collect())
        .collect())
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

    /// Rows `d = 2..=10` of Joe & Kuo's `new-joe-kuo-6.21201` table as
    /// published: `(s, a, m_1..m_s)`, degree, polynomial coefficients and
    /// initial direction numbers.
    const JOE_KUO_ROWS: [(usize, u64, &[u64]); 9] = [
        (1, 0, &[1]),
        (2, 1, &[1, 3]),
        (3, 1, &[1, 3, 1]),
        (3, 2, &[1, 1, 1]),
        (4, 1, &[1, 1, 3, 3]),
        (4, 4, &[1, 3, 5, 13]),
        (5, 2, &[1, 1, 5, 5, 17]),
        (5, 4, &[1, 1, 5, 5, 5]),
        (5, 7, &[1, 1, 7, 11, 19]),
    ];

    /// Direction numbers `v_1..v_53` (as 53-bit integers) of one dimension by
    /// Joe & Kuo's recurrence, written out from their paper, independently of
    /// the crate.
    fn reference_directions(row: Option<(usize, u64, &[u64])>) -> Vec<u64> {
        let bits = SOBOL_BITS;
        let mut v = vec![0u64; bits + 1]; // 1-based
        match row {
            None => {
                for (i, vi) in v.iter_mut().enumerate().skip(1) {
                    *vi = 1 << (bits - i);
                }
            }
            Some((s, a, m)) => {
                for i in 1..=bits.min(s) {
                    v[i] = m[i - 1] << (bits - i);
                }
                for i in s + 1..=bits {
                    v[i] = v[i - s] ^ (v[i - s] >> s);
                    for k in 1..s {
                        v[i] ^= ((a >> (s - 1 - k)) & 1) * v[i - k];
                    }
                }
            }
        }
        v
    }

    /// Point `i` in Gray-code order, directly: the XOR of `v_j` over the set
    /// bits `j` of `gray(i) = i ⊕ (i >> 1)` (no recursion over `i`).
    fn reference_point(i: u64, directions: &[Vec<u64>]) -> Vec<u64> {
        let gray = i ^ (i >> 1);
        directions
            .iter()
            .map(|v| {
                let mut x = 0;
                for (j, vj) in v.iter().enumerate().skip(1) {
                    if gray >> (j - 1) & 1 == 1 {
                        x ^= vj;
                    }
                }
                x
            })
            .collect()
    }

    /// The first 8 points in 3-D of Sobol's sequence with Joe & Kuo's
    /// direction numbers, in the Gray-code order of their reference
    /// generator.
    #[test]
    fn sobol_first_points_are_the_published_ones() {
        let want = [
            [0.0, 0.0, 0.0],
            [0.5, 0.5, 0.5],
            [0.75, 0.25, 0.25],
            [0.25, 0.75, 0.75],
            [0.375, 0.375, 0.625],
            [0.875, 0.875, 0.125],
            [0.625, 0.125, 0.875],
            [0.125, 0.625, 0.375],
        ];
        let got = sobol_digits(8, 3).unwrap();
        let scale = 1.0 / (1u64 << SOBOL_BITS) as f64;
        for (p, w) in got.iter().zip(want) {
            let x: Vec<f64> = p.iter().map(|&k| k as f64 * scale).collect();
            assert_eq!(x[..], w[..]);
        }
    }

    /// 4096 points in 10 dimensions equal the direct Gray-code sum over
    /// direction numbers computed from the published table.
    #[test]
    fn sobol_matches_a_direct_reference_from_the_joe_kuo_table() {
        let mut directions = vec![reference_directions(None)];
        directions.extend(JOE_KUO_ROWS.iter().map(|&r| reference_directions(Some(r))));
        let n = 4096;
        let got = sobol_digits(n, directions.len()).unwrap();
        for (i, p) in got.iter().enumerate() {
            assert_eq!(*p, reference_point(i as u64, &directions), "point {i}");
        }
    }

    /// Points in [0, 1); the same seed gives the same points, another seed
    /// other points (and a shifted first point, no longer the origin).
    #[test]
    fn sobol_is_reproducible_from_the_seed() {
        let p = sobol(256, 7, 3).unwrap();
        assert_eq!(p.len(), 256);
        assert!(
            p.iter()
                .flatten()
                .all(|x| (0.0..1.0).contains(x) && x.is_finite())
        );
        assert_eq!(p, sobol(256, 7, 3).unwrap());
        let q = sobol(256, 7, 4).unwrap();
        assert_ne!(p, q);
        assert!(p[0].iter().all(|&x| x != 0.0), "{:?}", p[0]);
        assert_ne!(p[0], q[0]);
        // A prefix of a longer plan is the shorter plan.
        assert_eq!(sobol(1024, 7, 3).unwrap()[..256], p[..]);
        // The shift is the same word for every point of a dimension: the
        // XOR of two points does not depend on the seed.
        let bits = |x: f64| (x * (1u64 << SOBOL_BITS) as f64) as u64;
        for (a, b) in p.iter().zip(&q).skip(1) {
            for k in 0..7 {
                assert_eq!(
                    bits(a[k]) ^ bits(p[0][k]),
                    bits(b[k]) ^ bits(q[0][k]),
                    "dimension {k}"
                );
            }
        }
    }

    /// For n = 2^m, every binary interval [a/2^q, (a+1)/2^q), q ≤ m, of every
    /// dimension holds exactly n/2^q points, and dimensions 1 and 2 form a
    /// (0, m, 2)-net (each box of area 2^−m exactly one point), before and
    /// after the digital shift.
    #[test]
    fn sobol_prefixes_are_balanced_nets_before_and_after_the_shift() {
        let m = 10;
        let n = 1usize << m;
        let d = 12;
        let scale = 1.0 / (1u64 << SOBOL_BITS) as f64;
        let plain: Vec<Vec<f64>> = sobol_digits(n, d)
            .unwrap()
            .iter()
            .map(|p| p.iter().map(|&k| k as f64 * scale).collect())
            .collect();
        for (name, points) in [("plain", plain), ("shifted", sobol(n, d, 11).unwrap())] {
            for k in 0..d {
                for q in 0..=m {
                    let mut count = vec![0usize; 1 << q];
                    for x in &points {
                        count[(x[k] * (1u64 << q) as f64) as usize] += 1;
                    }
                    assert!(
                        count.iter().all(|&c| c == n >> q),
                        "{name}: dimension {k}, 2^{q} intervals: {count:?}"
                    );
                }
            }
            for q1 in 0..=m {
                let q2 = m - q1;
                let mut count = vec![0usize; n];
                for x in &points {
                    let a1 = (x[0] * (1u64 << q1) as f64) as usize;
                    let a2 = (x[1] * (1u64 << q2) as f64) as usize;
                    count[(a1 << q2) | a2] += 1;
                }
                assert!(
                    count.iter().all(|&c| c == 1),
                    "{name}: boxes 2^-{q1} x 2^-{q2}"
                );
            }
        }
        // Not a net property of every pair: the stratification test above
        // must be able to fail, and it does for random points.
        let mut rng = SplitMix64::new(5);
        let mut count = vec![0usize; 16];
        for _ in 0..n {
            count[(rng.next_f64() * 16.0) as usize] += 1;
        }
        assert!(count.iter().any(|&c| c != n / 16), "{count:?}");
    }

    #[test]
    fn sobol_refuses_empty_and_oversized_plans() {
        assert_eq!(sobol(0, 3, 1), Err(SamplingError::Empty));
        assert_eq!(sobol(3, 0, 1), Err(SamplingError::Empty));
        assert!(matches!(
            sobol(MAX_POINTS + 1, 1, 1),
            Err(SamplingError::TooMany { .. })
        ));
        assert_eq!(
            sobol(2, SOBOL_MAX_DIMS + 1, 1),
            Err(SamplingError::TooManyDimensions {
                dims: SOBOL_MAX_DIMS + 1,
                max: SOBOL_MAX_DIMS
            })
        );
        // The largest table: its last dimension is there and balanced.
        let p = sobol(4, SOBOL_MAX_DIMS, 1).unwrap();
        assert_eq!(p[0].len(), SOBOL_MAX_DIMS);
        let last = SOBOL_MAX_DIMS - 1;
        let mut halves = [0; 2];
        for x in &p {
            halves[(x[last] * 2.0) as usize] += 1;
        }
        assert_eq!(halves, [2, 2]);
    }
}
