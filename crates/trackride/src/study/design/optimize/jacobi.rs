//! Eigen-decomposition of a small symmetric matrix by cyclic Jacobi
//! rotations (Golub & Van Loan, Matrix Computations, 4th ed., §8.5.3;
//! the rotation of Press et al., Numerical Recipes, §11.1).
//!
//! CMA-ES needs `C = B D² Bᵀ` of its d × d covariance every generation.
//! The crate's `linalg` goes through faer, which picks SIMD kernels at run
//! time, so its last bits may differ between machines; a search must ask
//! the same points for the same seed everywhere. Plain Jacobi sweeps in
//! scalar code are exact to the bit on every IEEE machine, and for the few
//! dimensions of a design study (d ≲ 30) their O(d³) per sweep is nothing
//! next to one evaluation.

/// Eigenvalues and eigenvectors of the symmetric `n × n` matrix `a`
/// (row-major): returns `(λ, V)` with `A V = V diag(λ)`, V orthogonal
/// (row-major, eigenvector k in column k). Only the upper triangle's
/// symmetry is assumed; sweeps stop when the off-diagonal mass is below
/// `ε²` of the diagonal's, or after 64 sweeps.
pub(super) fn symmetric_eigen(a: &[f64], n: usize) -> (Vec<f64>, Vec<f64>) {
    debug_assert_eq!(a.len(), n * n);
    let mut a = a.to_vec();
    let mut v = vec![0.0; n * n];
    for i in 0..n {
        v[i * n + i] = 1.0;
    }
    for _sweep in 0..64 {
        let mut off = 0.0;
        let mut diag = 0.0;
        for p in 0..n {
            diag += a[p * n + p] * a[p * n + p];
            for q in p + 1..n {
                off += a[p * n + q] * a[p * n + q];
            }
        }
        if off <= f64::EPSILON * f64::EPSILON * diag || off == 0.0 {
            break;
        }
        for p in 0..n {
            for q in p + 1..n {
                let apq = a[p * n + q];
                if apq == 0.0 {
                    continue;
                }
                // Rotation zeroing a[p][q]: t = tan φ, the smaller root of
                // t² + 2θt − 1 = 0.
                let theta = (a[q * n + q] - a[p * n + p]) / (2.0 * apq);
                let t = if theta.abs() > 1e150 {
                    0.5 / theta
                } else {
                    theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt())
                };
                let c = 1.0 / (t * t + 1.0).sqrt();
                let s = t * c;
                for k in 0..n {
                    let (akp, akq) = (a[k * n + p], a[k * n + q]);
                    a[k * n + p] = c * akp - s * akq;
                    a[k * n + q] = s * akp + c * akq;
                }
                for k in 0..n {
                    let (apk, aqk) = (a[p * n + k], a[q * n + k]);
                    a[p * n + k] = c * apk - s * aqk;
                    a[q * n + k] = s * apk + c * aqk;
                }
                for k in 0..n {
                    let (vkp, vkq) = (v[k * n + p], v[k * n + q]);
                    v[k * n + p] = c * vkp - s * vkq;
                    v[k * n + q] = s * vkp + c * vkq;
                }
            }
        }
    }
    ((0..n).map(|i| a[i * n + i]).collect(), v)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::terrain::rng::SplitMix64;

    /// Residual ‖A V − V Λ‖ and orthogonality ‖VᵀV − I‖ at round-off for
    /// random symmetric matrices, a diagonal one and a repeated eigenvalue.
    #[test]
    fn jacobi_diagonalises_symmetric_matrices() {
        let mut rng = SplitMix64::new(3);
        let mut cases = Vec::new();
        for n in [1, 2, 3, 5, 8, 13] {
            let mut a = vec![0.0; n * n];
            for i in 0..n {
                for j in i..n {
                    let x = rng.uniform(-1.0, 1.0);
                    a[i * n + j] = x;
                    a[j * n + i] = x;
                }
            }
            cases.push((n, a));
        }
        cases.push((3, vec![2.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, 5.0]));
        cases.push((3, vec![2.0, 1.0, 0.0, 1.0, 2.0, 0.0, 0.0, 0.0, 3.0]));
        for (n, a) in cases {
            let (lambda, v) = symmetric_eigen(&a, n);
            let scale = a.iter().fold(1.0f64, |m, x| m.max(x.abs()));
            for k in 0..n {
                for i in 0..n {
                    let av: f64 = (0..n).map(|j| a[i * n + j] * v[j * n + k]).sum();
                    let r = av - lambda[k] * v[i * n + k];
                    assert!(r.abs() < 1e-13 * scale * n as f64, "n {n}: residual {r}");
                }
                for l in 0..n {
                    let dot: f64 = (0..n).map(|i| v[i * n + k] * v[i * n + l]).sum();
                    let want = if k == l { 1.0 } else { 0.0 };
                    assert!((dot - want).abs() < 1e-13 * n as f64, "n {n}: VᵀV {dot}");
                }
            }
            let trace: f64 = (0..n).map(|i| a[i * n + i]).sum();
            assert!((lambda.iter().sum::<f64>() - trace).abs() < 1e-12 * scale * n as f64);
        }
    }
}
