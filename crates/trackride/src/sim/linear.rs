//! Exact discretisation of the linear model for a piecewise-linear road input
//! (first-order hold), docs/model.md §4.3.
//!
//! The road-velocity term is removed by the state `x = [q, p]`,
//! `p = q̇ − M⁻¹ C_r r`:
//!
//! ```text
//! ẋ = A x + B r,   A = [[0, I], [−M⁻¹K, −M⁻¹C]],
//!                  B = [[M⁻¹C_r], [M⁻¹(K_r − C M⁻¹ C_r)]].
//! ```
//!
//! With `r` linear over each step h, the block exponential
//! `exp([[A h, B h, 0], [0, 0, I], [0, 0, 0]]) = [[Φ, Γ₁, Γ₂], …]` gives
//! `x_{k+1} = Φ x_k + (Γ₁ − Γ₂) r_k + Γ₂ r_{k+1}` exactly. Work per step is
//! one dense (2n) × (2n + 2m) product. `A`, `B` and the exponential are
//! [`crate::model::state_space`]'s ([`state_space::p_form`],
//! [`state_space::first_order_hold`]), which also exports them.

#![allow(non_snake_case)]

use crate::linalg::{CacheAligned, LinalgError};
use crate::model::Model;
use crate::model::state_space;

/// The discrete-time linear system for one step size.
#[derive(Clone, Debug)]
pub struct LinearDiscretization {
    n: usize,
    m: usize,
    /// `[Φ | Γ₁ − Γ₂ | Γ₂]`, column-major, 2n rows, on a cache-line boundary.
    step_matrix: CacheAligned,
    /// Non-zero entries `(dof, station, value)` of `M⁻¹ C_r` (recovers
    /// q̇ = p + M⁻¹ C_r r); C_r has one entry per damped ground contact.
    minv_cr: Vec<(usize, usize, f64)>,
    /// Step h, s.
    pub dt_s: f64,
}

impl LinearDiscretization {
    /// Discretise `model` for step `dt_s`.
    ///
    /// # Errors
    /// [`LinalgError`] if the matrix exponential fails.
    pub fn new(model: &Model, dt_s: f64) -> Result<Self, LinalgError> {
        let n = model.n_dofs();
        let m = model.n_stations();
        let ns = 2 * n;
        // A and the road columns B_r = [M⁻¹ C_r; M⁻¹(K_r − C M⁻¹ C_r)], and
        // their first-order-hold exponential.
        let (A, B_r) = state_space::p_form(model);
        let foh = state_space::first_order_hold(&A, &B_r, dt_s)?;
        let cols = ns + 2 * m;
        let mut step_matrix = vec![0.0; ns * cols];
        for i in 0..ns {
            for j in 0..ns {
                step_matrix[j * ns + i] = foh.phi[(i, j)];
            }
            for s in 0..m {
                let g1 = foh.gamma1[(i, s)];
                let g2 = foh.gamma2[(i, s)];
                step_matrix[(ns + s) * ns + i] = g1 - g2;
                step_matrix[(ns + m + s) * ns + i] = g2;
            }
        }
        // Coefficients too small to matter (decayed stiff modes) set to zero,
        // so that no product with a state entry is a subnormal number.
        for v in &mut step_matrix {
            if v.abs() < TINY_COEFFICIENT {
                *v = 0.0;
            }
        }
        // M⁻¹ C_r is the top block of B_r.
        let mut sparse = Vec::new();
        for i in 0..n {
            for k in 0..m {
                if B_r[(i, k)] != 0.0 {
                    sparse.push((i, k, B_r[(i, k)]));
                }
            }
        }
        Ok(Self {
            n,
            m,
            step_matrix: CacheAligned::new(&step_matrix),
            minv_cr: sparse,
            dt_s,
        })
    }

    /// Number of DOFs n (the state has 2n entries).
    pub fn n_dofs(&self) -> usize {
        self.n
    }

    /// One step: `x_next = Φ x + (Γ₁ − Γ₂) r0 + Γ₂ r1`. `work` is the
    /// concatenation buffer of length 2n + 2m (reused to avoid allocation).
    pub fn step(&self, x: &[f64], r0: &[f64], r1: &[f64], work: &mut [f64], x_next: &mut [f64]) {
        let ns = 2 * self.n;
        work[..ns].copy_from_slice(x);
        work[ns..ns + self.m].copy_from_slice(r0);
        work[ns + self.m..].copy_from_slice(r1);
        gemv_col_major(self.step_matrix.as_slice(), work, &mut x_next[..ns]);
        flush_tiny(&mut x_next[..ns]);
    }

    /// Whether a time march should use [`LinearDiscretization::road_terms`]
    /// and [`LinearDiscretization::step_with`] rather than
    /// [`LinearDiscretization::step`]: for states larger than one register
    /// panel (2n > 32, bigger than the BMP-II's), whose step matrix no longer
    /// fits the L1 cache. Each step then reads only Φ (2n × 2n) and the road
    /// columns (2n × 2m) are read once per four steps, in a product over a
    /// block of steps whose road inputs are known beforehand; the sums are
    /// grouped differently, so the results differ from
    /// [`LinearDiscretization::step`]'s in the last bits.
    pub(crate) fn batched(&self) -> bool {
        2 * self.n > PANEL
    }

    /// The road terms `u_j = (Γ₁ − Γ₂) r_j + Γ₂ r_{j+1}` of `count` steps:
    /// `roads` holds `count + 1` road vectors of m entries one after the
    /// other, `out` receives `count` vectors of 2n entries.
    pub(crate) fn road_terms(&self, roads: &[f64], count: usize, out: &mut [f64]) {
        let ns = 2 * self.n;
        road_terms_kernel(
            &self.step_matrix.as_slice()[ns * ns..],
            ns,
            self.m,
            &roads[..(count + 1) * self.m],
            &mut out[..count * ns],
        );
    }

    /// One step with its road terms `u` from
    /// [`LinearDiscretization::road_terms`]: `x_next = Φ x + u`.
    pub(crate) fn step_with(&self, x: &[f64], u: &[f64], x_next: &mut [f64]) {
        let ns = 2 * self.n;
        let x_next = &mut x_next[..ns];
        gemv_col_major(&self.step_matrix.as_slice()[..ns * ns], &x[..ns], x_next);
        for (v, &ui) in x_next.iter_mut().zip(&u[..ns]) {
            *v += ui;
        }
        flush_tiny(x_next);
    }

    /// Non-zero entries `(dof, station, value)` of `M⁻¹ C_r`, 1/s · (N s/m)/kg.
    pub(crate) fn minv_cr(&self) -> &[(usize, usize, f64)] {
        &self.minv_cr
    }

    /// Split a state into `q` and `q̇ = p + M⁻¹ C_r r`.
    pub fn q_and_qd(&self, x: &[f64], r: &[f64], q: &mut [f64], qd: &mut [f64]) {
        let n = self.n;
        q.copy_from_slice(&x[..n]);
        qd.copy_from_slice(&x[n..]);
        for &(i, k, v) in &self.minv_cr {
            qd[i] += v * r[k];
        }
    }
}

super::targets::multiversioned! {
/// `y = A v` for a column-major A with `y.len()` rows and `v.len()` columns.
///
/// Rows in panels of [`PANEL`] held in registers across every column, so
/// each entry costs one load and one fused multiply-add and the panel's
/// accumulators form independent chains (the adds do not wait on each
/// other); the rows past the last whole panel in blocks of eight, then one
/// at a time. `mul_add` rounds once, so the result is the same on every
/// machine. Compiled for several instruction sets and dispatched at run
/// time (multiversion).
pub(crate) fn gemv_col_major(a: &[f64], v: &[f64], y: &mut [f64]) {
    let ns = y.len();
    let mut row = 0;
    while row + PANEL <= ns {
        let mut acc = [0.0; PANEL];
        for (col, &w) in a.chunks_exact(ns).zip(v) {
            let c: &[f64; PANEL] = col[row..row + PANEL].try_into().expect("a whole panel");
            for i in 0..PANEL {
                acc[i] = c[i].mul_add(w, acc[i]);
            }
        }
        y[row..row + PANEL].copy_from_slice(&acc);
        row += PANEL;
    }
    while row + 8 <= ns {
        let mut acc = [0.0; 8];
        for (col, &w) in a.chunks_exact(ns).zip(v) {
            let c: &[f64; 8] = col[row..row + 8].try_into().expect("a whole block");
            for i in 0..8 {
                acc[i] = c[i].mul_add(w, acc[i]);
            }
        }
        y[row..row + 8].copy_from_slice(&acc);
        row += 8;
    }
    for r in row..ns {
        let mut acc = 0.0;
        for (col, &w) in a.chunks_exact(ns).zip(v) {
            acc = col[r].mul_add(w, acc);
        }
        y[r] = acc;
    }
}
}

/// Rows of one register panel of [`gemv_col_major`]: the whole state of a
/// six-wheel-a-side vehicle (2n = 32).
const PANEL: usize = 32;

/// Steps per register tile of [`road_terms_kernel`].
const TILE_STEPS: usize = 4;

super::targets::multiversioned! {
/// `out_j = G₀ r_j + G₁ r_{j+1}` for the steps j of `out` (ns entries
/// each), `g = [G₀ | G₁]` column-major with ns rows and 2m columns, `roads`
/// the m-entry road vectors one after the other. Tiles of [`PANEL`] rows
/// (then 8, then 1) by [`TILE_STEPS`] steps: each column of `g` is loaded
/// once per tile and feeds `TILE_STEPS` independent accumulator chains, so
/// the product runs at the multiply-add rate rather than the cache's. The
/// sum over columns is in column order with fused multiply-adds, the same
/// on every machine.
fn road_terms_kernel(g: &[f64], ns: usize, m: usize, roads: &[f64], out: &mut [f64]) {
    let count = out.len() / ns;
    // The tile's road weights column after column of g, TILE_STEPS (or 1)
    // steps each: w[c * T + t] multiplies column c for step j0 + t.
    let mut w = vec![0.0; 2 * m * TILE_STEPS];
    let mut j = 0;
    while j < count {
        let t_len = if j + TILE_STEPS <= count {
            TILE_STEPS
        } else {
            1
        };
        for c in 0..2 * m {
            // Columns 0..m multiply r_j, columns m..2m multiply r_{j+1}.
            let (s, lag) = if c < m { (c, 0) } else { (c - m, 1) };
            for t in 0..t_len {
                w[c * t_len + t] = roads[(j + t + lag) * m + s];
            }
        }
        let w = &w[..2 * m * t_len];
        if t_len == TILE_STEPS {
            road_tile::<TILE_STEPS>(g, ns, w, j, out);
        } else {
            road_tile::<1>(g, ns, w, j, out);
        }
        j += t_len;
    }
}
}

/// Steps `j0 .. j0 + T` of [`road_terms_kernel`], every row.
#[inline(always)]
fn road_tile<const T: usize>(g: &[f64], ns: usize, w: &[f64], j0: usize, out: &mut [f64]) {
    let mut row = 0;
    while row + PANEL <= ns {
        road_rows::<PANEL, T>(g, ns, w, j0, row, out);
        row += PANEL;
    }
    while row + 8 <= ns {
        road_rows::<8, T>(g, ns, w, j0, row, out);
        row += 8;
    }
    while row < ns {
        road_rows::<1, T>(g, ns, w, j0, row, out);
        row += 1;
    }
}

/// Rows `row .. row + R` of steps `j0 .. j0 + T` of [`road_terms_kernel`].
#[inline(always)]
fn road_rows<const R: usize, const T: usize>(
    g: &[f64],
    ns: usize,
    w: &[f64],
    j0: usize,
    row: usize,
    out: &mut [f64],
) {
    let mut acc = [[0.0; R]; T];
    for (col, wc) in g.chunks_exact(ns).zip(w.chunks_exact(T)) {
        let col: &[f64; R] = col[row..row + R].try_into().expect("whole rows");
        for (acc_t, &w) in acc.iter_mut().zip(wc) {
            for i in 0..R {
                acc_t[i] = col[i].mul_add(w, acc_t[i]);
            }
        }
    }
    for (t, acc_t) in acc.iter().enumerate() {
        out[(j0 + t) * ns + row..(j0 + t) * ns + row + R].copy_from_slice(acc_t);
    }
}

/// Magnitude below which a state entry is set to zero (m, rad, m/s, rad/s).
///
/// After the road ends the state decays towards zero and, left alone, would
/// reach the subnormal numbers below 2.2e-308, on which every multiply-add
/// costs a hundred times more (a seat-only run of 8,000 s took 40 times as
/// long as one of 2,000 s). No motion of a vehicle is 1e-150 m; products of
/// entries above it with step-matrix entries above [`TINY_COEFFICIENT`] stay
/// normal numbers.
pub const TINY_STATE: f64 = 1e-150;

/// Magnitude below which an entry of the step matrix is set to zero (in the
/// units of its block: 1, s, 1/s): the contribution of such an entry is
/// 1e-150 times the state entry it multiplies, and its product with an entry
/// above [`TINY_STATE`] stays a normal number.
pub const TINY_COEFFICIENT: f64 = 1e-150;

/// Set the entries of `x` smaller in magnitude than [`TINY_STATE`] to zero.
pub(crate) fn flush_tiny(x: &mut [f64]) {
    // A select rather than a branch, so the loop vectorises.
    for v in x {
        *v = if v.abs() < TINY_STATE { 0.0 } else { *v };
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A column-major `rows × cols` matrix of made-up entries.
    fn matrix(rows: usize, cols: usize) -> Vec<f64> {
        (0..rows * cols)
            .map(|i| ((i * 7919) % 1000) as f64 / 500.0 - 1.0)
            .collect()
    }

    /// The register-panel product equals the plain sum `y_i = Σ_j A_ij v_j`
    /// for sizes with whole panels, blocks of eight and single rows.
    #[test]
    fn gemv_panels_match_the_plain_product() {
        for rows in [1, 7, 8, 13, 32, 33, 45, 64, 70] {
            let cols = rows + 5;
            let a = matrix(rows, cols);
            let v: Vec<f64> = (0..cols).map(|j| (j as f64 * 0.3).sin()).collect();
            let mut y = vec![f64::NAN; rows];
            gemv_col_major(&a, &v, &mut y);
            for i in 0..rows {
                let want: f64 = (0..cols).map(|j| a[j * rows + i] * v[j]).sum();
                assert!(
                    (y[i] - want).abs() <= 1e-13 * cols as f64,
                    "{rows}: row {i}"
                );
            }
        }
    }

    /// The tiled road-term product equals `u_j = G₀ r_j + G₁ r_{j+1}` summed
    /// plainly, for step counts with whole tiles and a remainder.
    #[test]
    fn road_terms_match_the_plain_product() {
        for (ns, m, count) in [(16, 3, 1), (34, 12, 9), (70, 5, 4), (9, 2, 7)] {
            let g = matrix(ns, 2 * m);
            let roads: Vec<f64> = (0..(count + 1) * m)
                .map(|i| (i as f64 * 0.7).cos())
                .collect();
            let mut out = vec![f64::NAN; count * ns];
            road_terms_kernel(&g, ns, m, &roads, &mut out);
            for j in 0..count {
                for i in 0..ns {
                    let mut want = 0.0;
                    for s in 0..m {
                        want += g[s * ns + i] * roads[j * m + s];
                        want += g[(m + s) * ns + i] * roads[(j + 1) * m + s];
                    }
                    let got = out[j * ns + i];
                    assert!(
                        (got - want).abs() <= 1e-13 * m as f64,
                        "{ns} {m} {count}: {j} {i}"
                    );
                }
            }
        }
    }
}
