//! The one place that talks to the decomposition crate (faer).
//!
//! The engine stores matrices in its own small dense type [`Matrix`] and calls
//! the functions here for decompositions, so a version bump of faer touches
//! this file only.

use faer::linalg::solvers::Solve;
use faer::{Mat, Side};
use num_complex::Complex64;
use thiserror::Error;

/// A dense, row-major matrix of `f64`.
#[derive(Clone, Debug, PartialEq)]
pub struct Matrix {
    rows: usize,
    cols: usize,
    data: Vec<f64>,
}

impl Matrix {
    /// An all-zero `rows × cols` matrix.
    pub fn zeros(rows: usize, cols: usize) -> Self {
        Self {
            rows,
            cols,
            data: vec![0.0; rows * cols],
        }
    }

    /// The `n × n` identity.
    pub fn identity(n: usize) -> Self {
        let mut m = Self::zeros(n, n);
        for i in 0..n {
            m[(i, i)] = 1.0;
        }
        m
    }

    /// A matrix from nested rows; every row must have the same length.
    ///
    /// # Panics
    /// Panics when the rows are ragged (a programming error, not an input error).
    pub fn from_rows(rows: &[Vec<f64>]) -> Self {
        let r = rows.len();
        let c = rows.first().map_or(0, Vec::len);
        let mut m = Self::zeros(r, c);
        for (i, row) in rows.iter().enumerate() {
            assert_eq!(row.len(), c, "ragged rows in Matrix::from_rows");
            m.data[i * c..(i + 1) * c].copy_from_slice(row);
        }
        m
    }

    /// Number of rows.
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// Number of columns.
    pub fn cols(&self) -> usize {
        self.cols
    }

    /// Row `i` as a slice.
    pub fn row(&self, i: usize) -> &[f64] {
        &self.data[i * self.cols..(i + 1) * self.cols]
    }

    /// The matrix as nested rows (for JSON export).
    pub fn to_rows(&self) -> Vec<Vec<f64>> {
        (0..self.rows).map(|i| self.row(i).to_vec()).collect()
    }

    /// Column `j` copied into a vector.
    pub fn col(&self, j: usize) -> Vec<f64> {
        (0..self.rows).map(|i| self[(i, j)]).collect()
    }

    /// The transpose.
    pub fn transpose(&self) -> Self {
        let mut t = Self::zeros(self.cols, self.rows);
        for i in 0..self.rows {
            for j in 0..self.cols {
                t[(j, i)] = self[(i, j)];
            }
        }
        t
    }

    /// Matrix product `self · rhs`.
    ///
    /// # Panics
    /// Panics when the inner dimensions differ.
    pub fn matmul(&self, rhs: &Matrix) -> Matrix {
        assert_eq!(self.cols, rhs.rows, "matmul dimension mismatch");
        let mut out = Matrix::zeros(self.rows, rhs.cols);
        for i in 0..self.rows {
            for k in 0..self.cols {
                let a = self[(i, k)];
                if a == 0.0 {
                    continue;
                }
                for j in 0..rhs.cols {
                    out[(i, j)] += a * rhs[(k, j)];
                }
            }
        }
        out
    }

    /// Matrix–vector product `self · x`.
    ///
    /// # Panics
    /// Panics when `x.len() != self.cols()`.
    pub fn mul_vec(&self, x: &[f64]) -> Vec<f64> {
        assert_eq!(self.cols, x.len(), "mul_vec dimension mismatch");
        let mut y = vec![0.0; self.rows];
        for (i, yi) in y.iter_mut().enumerate() {
            let mut s = 0.0;
            for (a, b) in self.row(i).iter().zip(x) {
                s += a * b;
            }
            *yi = s;
        }
        y
    }

    /// Largest absolute entry (the max norm).
    pub fn max_abs(&self) -> f64 {
        self.data.iter().fold(0.0_f64, |m, v| m.max(v.abs()))
    }

    /// Largest `|a_ij - a_ji|`; zero for a symmetric matrix.
    pub fn asymmetry(&self) -> f64 {
        let mut worst = 0.0_f64;
        for i in 0..self.rows {
            for j in 0..i.min(self.cols) {
                worst = worst.max((self[(i, j)] - self[(j, i)]).abs());
            }
        }
        worst
    }

    fn to_faer(&self) -> Mat<f64> {
        Mat::from_fn(self.rows, self.cols, |i, j| self[(i, j)])
    }
}

impl std::ops::Index<(usize, usize)> for Matrix {
    type Output = f64;
    fn index(&self, (i, j): (usize, usize)) -> &f64 {
        debug_assert!(i < self.rows && j < self.cols);
        &self.data[i * self.cols + j]
    }
}

impl std::ops::IndexMut<(usize, usize)> for Matrix {
    fn index_mut(&mut self, (i, j): (usize, usize)) -> &mut f64 {
        debug_assert!(i < self.rows && j < self.cols);
        &mut self.data[i * self.cols + j]
    }
}

/// Failures of the decompositions.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum LinalgError {
    /// The eigenvalue iteration did not converge.
    #[error("eigenvalue iteration did not converge")]
    NoConvergence,
    /// The mass matrix has a non-positive or non-finite diagonal entry.
    #[error("mass matrix entry {index} is {value}, not positive")]
    MassNotPositive {
        /// DOF index.
        index: usize,
        /// The offending value.
        value: f64,
    },
    /// A linear system is singular to working precision.
    #[error("matrix is singular to working precision")]
    Singular,
    /// Dimensions do not agree.
    #[error("dimension mismatch: {0}")]
    Dimension(&'static str),
}

/// Solution of the generalized symmetric eigenproblem `K φ = ω² M φ`.
#[derive(Clone, Debug)]
pub struct GenSymEig {
    /// Eigenvalues `λ = ω²` in ascending order (rad²/s²).
    pub eigenvalues: Vec<f64>,
    /// Mass-normalised eigenvectors as columns: `Φᵀ M Φ = I`, `Φᵀ K Φ = diag(λ)`.
    pub vectors: Matrix,
}

/// Generalized symmetric eigenproblem `K φ = λ M φ` for a **diagonal** positive
/// mass matrix `M` (given as its diagonal) and a symmetric `K`.
///
/// Method: the congruence `A = M^{-1/2} K M^{-1/2}` is symmetric with the same
/// eigenvalues; its orthonormal eigenvectors `v` give the mass-normalised
/// `φ = M^{-1/2} v`. Only the lower triangle of `K` is read.
///
/// # Errors
/// [`LinalgError::MassNotPositive`] for a non-positive mass entry,
/// [`LinalgError::Dimension`] for mismatched sizes,
/// [`LinalgError::NoConvergence`] when the symmetric eigensolver fails.
pub fn gen_sym_eig_diag_mass(k: &Matrix, mass_diag: &[f64]) -> Result<GenSymEig, LinalgError> {
    let n = mass_diag.len();
    if k.rows() != n || k.cols() != n {
        return Err(LinalgError::Dimension("K must be n×n with n = len(M)"));
    }
    let mut inv_sqrt = vec![0.0; n];
    for (i, &m) in mass_diag.iter().enumerate() {
        if !(m.is_finite() && m > 0.0) {
            return Err(LinalgError::MassNotPositive { index: i, value: m });
        }
        inv_sqrt[i] = 1.0 / m.sqrt();
    }
    let a = Mat::<f64>::from_fn(n, n, |i, j| {
        let (r, c) = if i >= j { (i, j) } else { (j, i) };
        k[(r, c)] * inv_sqrt[i] * inv_sqrt[j]
    });
    let evd = a
        .self_adjoint_eigen(Side::Lower)
        .map_err(|_| LinalgError::NoConvergence)?;
    let s = evd.S();
    let u = evd.U();
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&p, &q| s[p].total_cmp(&s[q]));
    let mut eigenvalues = Vec::with_capacity(n);
    let mut vectors = Matrix::zeros(n, n);
    for (col, &src) in order.iter().enumerate() {
        eigenvalues.push(s[src]);
        // Fix the sign so the largest-magnitude component is positive:
        // makes shapes reproducible across platforms and versions.
        let mut big = 0.0_f64;
        for i in 0..n {
            let v = u[(i, src)];
            if v.abs() > big.abs() {
                big = v;
            }
        }
        let sign = if big < 0.0 { -1.0 } else { 1.0 };
        for i in 0..n {
            vectors[(i, col)] = sign * u[(i, src)] * inv_sqrt[i];
        }
    }
    Ok(GenSymEig {
        eigenvalues,
        vectors,
    })
}

/// Eigenvalues and right eigenvectors of a general real square matrix.
#[derive(Clone, Debug)]
pub struct Eig {
    /// Eigenvalues (unordered, conjugate pairs both present).
    pub values: Vec<Complex64>,
    /// Right eigenvectors, `vectors[k]` belongs to `values[k]`.
    pub vectors: Vec<Vec<Complex64>>,
}

/// Eigen-decomposition `A v = λ v` of a general real matrix.
///
/// # Errors
/// [`LinalgError::Dimension`] when `A` is not square,
/// [`LinalgError::NoConvergence`] when the QR iteration fails.
pub fn eig(a: &Matrix) -> Result<Eig, LinalgError> {
    if a.rows() != a.cols() {
        return Err(LinalgError::Dimension("eig needs a square matrix"));
    }
    let n = a.rows();
    let evd = a
        .to_faer()
        .eigen()
        .map_err(|_| LinalgError::NoConvergence)?;
    let s = evd.S();
    let u = evd.U();
    let mut values = Vec::with_capacity(n);
    let mut vectors = Vec::with_capacity(n);
    for k in 0..n {
        values.push(Complex64 {
            re: s[k].re,
            im: s[k].im,
        });
        vectors.push(
            (0..n)
                .map(|i| Complex64 {
                    re: u[(i, k)].re,
                    im: u[(i, k)].im,
                })
                .collect(),
        );
    }
    Ok(Eig { values, vectors })
}

/// Solve the complex system `A x = b` by LU with partial pivoting, with
/// `A = a_re + i a_im` given as real and imaginary parts.
///
/// # Errors
/// [`LinalgError::Dimension`] for mismatched sizes, [`LinalgError::Singular`]
/// when the solution is not finite.
pub fn solve_complex(
    a_re: &Matrix,
    a_im: &Matrix,
    b: &[Complex64],
) -> Result<Vec<Complex64>, LinalgError> {
    if b.len() != a_re.rows() {
        return Err(LinalgError::Dimension(
            "solve_complex needs square A and len(b) = n",
        ));
    }
    ComplexLu::new(a_re, a_im)?.solve(b)
}

/// The LU factorisation (partial pivoting) of a complex square matrix
/// `A = a_re + i a_im`, for solving `A x = b` with many right-hand sides at
/// the cost of one factorisation (O(n³)) and one O(n²) solve each. Each
/// solve gives exactly what [`solve_complex`] gives for that `b`.
pub struct ComplexLu {
    lu: faer::linalg::solvers::PartialPivLu<faer::c64>,
    n: usize,
}

impl ComplexLu {
    /// Factorise `a_re + i a_im`.
    ///
    /// # Errors
    /// [`LinalgError::Dimension`] unless both parts are square of one size.
    pub fn new(a_re: &Matrix, a_im: &Matrix) -> Result<Self, LinalgError> {
        let n = a_re.rows();
        if a_re.cols() != n || a_im.rows() != n || a_im.cols() != n {
            return Err(LinalgError::Dimension(
                "solve_complex needs square A and len(b) = n",
            ));
        }
        let a = Mat::<faer::c64>::from_fn(n, n, |i, j| faer::c64::new(a_re[(i, j)], a_im[(i, j)]));
        Ok(Self {
            lu: a.partial_piv_lu(),
            n,
        })
    }

    /// `x` with `A x = b`.
    ///
    /// # Errors
    /// [`LinalgError::Dimension`] unless `len(b) = n`; [`LinalgError::Singular`]
    /// when the solution is not finite.
    pub fn solve(&self, b: &[Complex64]) -> Result<Vec<Complex64>, LinalgError> {
        let n = self.n;
        if b.len() != n {
            return Err(LinalgError::Dimension(
                "solve_complex needs square A and len(b) = n",
            ));
        }
        let rhs = Mat::<faer::c64>::from_fn(n, 1, |i, _| faer::c64::new(b[i].re, b[i].im));
        let x = self.lu.solve(&rhs);
        let out: Vec<Complex64> = (0..n)
            .map(|i| Complex64 {
                re: x[(i, 0)].re,
                im: x[(i, 0)].im,
            })
            .collect();
        if out.iter().any(|c| !(c.re.is_finite() && c.im.is_finite())) {
            return Err(LinalgError::Singular);
        }
        Ok(out)
    }
}

/// Matrix exponential `e^A` of a square matrix (nalgebra: scaling and
/// squaring with Padé approximants).
///
/// # Errors
/// [`LinalgError::Dimension`] when `A` is not square.
pub fn expm(a: &Matrix) -> Result<Matrix, LinalgError> {
    if a.rows() != a.cols() {
        return Err(LinalgError::Dimension("expm needs a square matrix"));
    }
    let n = a.rows();
    let m = nalgebra::DMatrix::<f64>::from_fn(n, n, |i, j| a[(i, j)]);
    let e = m.exp();
    let mut out = Matrix::zeros(n, n);
    for i in 0..n {
        for j in 0..n {
            out[(i, j)] = e[(i, j)];
        }
    }
    Ok(out)
}

/// Solve `A x = b` by LU with partial pivoting.
///
/// # Errors
/// [`LinalgError::Dimension`] for mismatched sizes, [`LinalgError::Singular`]
/// when the solution is not finite or its residual is not small
/// (relative residual above `1e-8`).
pub fn solve(a: &Matrix, b: &[f64]) -> Result<Vec<f64>, LinalgError> {
    let n = a.rows();
    if a.cols() != n || b.len() != n {
        return Err(LinalgError::Dimension(
            "solve needs square A and len(b) = n",
        ));
    }
    let lu = a.to_faer().partial_piv_lu();
    let rhs = Mat::<f64>::from_fn(n, 1, |i, _| b[i]);
    let x = lu.solve(&rhs);
    let x: Vec<f64> = (0..n).map(|i| x[(i, 0)]).collect();
    if x.iter().any(|v| !v.is_finite()) {
        return Err(LinalgError::Singular);
    }
    let r = a.mul_vec(&x);
    let scale = a.max_abs() * x.iter().fold(0.0_f64, |m, v| m.max(v.abs()))
        + b.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    let resid = r
        .iter()
        .zip(b)
        .fold(0.0_f64, |m, (ri, bi)| m.max((ri - bi).abs()));
    if scale > 0.0 && resid > 1e-8 * scale {
        return Err(LinalgError::Singular);
    }
    Ok(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gen_sym_eig_two_dof_chain_matches_closed_form() {
        // m1 = 2, m2 = 1, k1 = 3 (to ground), k2 = 1 between.
        let k = Matrix::from_rows(&[vec![4.0, -1.0], vec![-1.0, 1.0]]);
        let m = [2.0, 1.0];
        let e = gen_sym_eig_diag_mass(&k, &m).unwrap();
        // det(K - λM) = (4-2λ)(1-λ) - 1 = 2λ² - 6λ + 3
        let disc = (36.0_f64 - 24.0).sqrt();
        let l1 = (6.0 - disc) / 4.0;
        let l2 = (6.0 + disc) / 4.0;
        assert!((e.eigenvalues[0] - l1).abs() < 1e-13);
        assert!((e.eigenvalues[1] - l2).abs() < 1e-13);
        // Mass normalisation
        for c in 0..2 {
            let phi = e.vectors.col(c);
            let mm: f64 = phi.iter().zip(&m).map(|(p, mi)| p * p * mi).sum();
            assert!((mm - 1.0).abs() < 1e-13);
        }
    }

    #[test]
    fn non_positive_mass_is_an_error() {
        let k = Matrix::identity(2);
        assert!(matches!(
            gen_sym_eig_diag_mass(&k, &[1.0, 0.0]),
            Err(LinalgError::MassNotPositive { index: 1, .. })
        ));
    }

    #[test]
    fn eig_of_rotation_generator_is_pure_imaginary() {
        let a = Matrix::from_rows(&[vec![0.0, 1.0], vec![-4.0, 0.0]]);
        let e = eig(&a).unwrap();
        for v in &e.values {
            assert!(v.re.abs() < 1e-12);
            assert!((v.im.abs() - 2.0).abs() < 1e-12);
        }
    }

    #[test]
    fn expm_of_a_rotation_generator_is_a_rotation() {
        let t = 0.7_f64;
        let a = Matrix::from_rows(&[vec![0.0, t], vec![-t, 0.0]]);
        let e = expm(&a).unwrap();
        assert!((e[(0, 0)] - t.cos()).abs() < 1e-14);
        assert!((e[(0, 1)] - t.sin()).abs() < 1e-14);
        assert!((e[(1, 0)] + t.sin()).abs() < 1e-14);
        // Nilpotent: e^N = I + N.
        let n = Matrix::from_rows(&[vec![0.0, 3.0], vec![0.0, 0.0]]);
        let e = expm(&n).unwrap();
        assert_eq!(e.to_rows(), vec![vec![1.0, 3.0], vec![0.0, 1.0]]);
    }

    #[test]
    fn solve_detects_singular() {
        let a = Matrix::from_rows(&[vec![1.0, 2.0], vec![2.0, 4.0]]);
        assert!(solve(&a, &[1.0, 0.0]).is_err());
        let b = Matrix::from_rows(&[vec![2.0, 1.0], vec![1.0, 3.0]]);
        let x = solve(&b, &[3.0, 5.0]).unwrap();
        assert!((x[0] - 0.8).abs() < 1e-14 && (x[1] - 1.4).abs() < 1e-14);
    }
}

/// A read-only `f64` buffer whose first element sits on a 64-byte boundary
/// (a cache line), so the vector loads of a column-major matrix's columns
/// never straddle two lines wherever the allocator put it. A clone is
/// aligned again.
#[derive(Debug)]
pub(crate) struct CacheAligned {
    buf: Vec<f64>,
    start: usize,
    len: usize,
}

/// `f64`s per cache line.
const LINE: usize = 8;

impl CacheAligned {
    /// A cache-aligned copy of `data`.
    pub(crate) fn new(data: &[f64]) -> Self {
        let mut buf = vec![0.0; data.len() + LINE - 1];
        // An f64 allocation is 8-byte aligned: count the misalignment in f64s.
        let misaligned = (buf.as_ptr() as usize / std::mem::size_of::<f64>()) % LINE;
        let start = (LINE - misaligned) % LINE;
        buf[start..start + data.len()].copy_from_slice(data);
        Self {
            buf,
            start,
            len: data.len(),
        }
    }

    /// The data.
    #[inline]
    pub(crate) fn as_slice(&self) -> &[f64] {
        &self.buf[self.start..self.start + self.len]
    }
}

impl Clone for CacheAligned {
    fn clone(&self) -> Self {
        Self::new(self.as_slice())
    }
}

#[cfg(test)]
mod cache_aligned_tests {
    use super::CacheAligned;

    /// The copy holds the data, starts on a 64-byte boundary, and so does a
    /// clone.
    #[test]
    fn copies_start_on_a_cache_line() {
        for len in [0, 1, 7, 8, 33, 1792] {
            let data: Vec<f64> = (0..len).map(|i| i as f64 * 0.5 - 3.0).collect();
            let a = CacheAligned::new(&data);
            let b = a.clone();
            for c in [&a, &b] {
                assert_eq!(c.as_slice(), &data[..]);
                assert_eq!(c.as_slice().as_ptr() as usize % 64, 0, "{len}");
            }
        }
    }
}
