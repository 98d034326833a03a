//! Modal analysis (MODEL.md §4.2, paper Eq. 5): undamped generalized symmetric
//! eigenproblem and damped complex eigenvalues of the first-order system.

use serde::Serialize;
use std::f64::consts::TAU;

use thiserror::Error;

use crate::linalg::{self, Complex, LinalgError, Matrix};
use crate::model::{Model, dof};

/// Errors of the modal analysis.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum ModalError {
    /// The eigensolver failed.
    #[error("eigenvalue analysis failed: {0}")]
    Linalg(#[from] LinalgError),
    /// K has a clearly negative eigenvalue (cannot happen for an assembled model).
    #[error(
        "stiffness matrix is not positive semi-definite: eigenvalue {eigenvalue} (1/s²) in mode {mode}"
    )]
    NotPositiveSemiDefinite {
        /// Mode index.
        mode: usize,
        /// The eigenvalue ω².
        eigenvalue: f64,
    },
}

/// One undamped mode.
#[derive(Clone, Debug, Serialize)]
pub struct UndampedMode {
    /// Natural frequency f = ω / 2π, Hz.
    pub frequency_hz: f64,
    /// Circular frequency ω, rad/s.
    pub omega_rad_per_s: f64,
    /// Name after the dominant DOF by kinetic-energy share (`hull bounce`, `wheel L3 bounce`).
    pub name: String,
    /// Index of the dominant DOF.
    pub dominant_dof: usize,
    /// Kinetic-energy share of the dominant DOF, 0–1.
    pub energy_share: f64,
    /// Kinetic-energy share of every DOF: `m_j φ_j²` (sums to 1).
    pub energy_shares: Vec<f64>,
    /// Mass-normalised shape φ (`φᵀ M φ = 1`), DOF units (m, rad).
    pub shape: Vec<f64>,
}

/// One damped mode (a complex-conjugate pair counted once, or a real eigenvalue).
#[derive(Clone, Debug, Serialize)]
pub struct DampedMode {
    /// Eigenvalue λ of the first-order system (Im ≥ 0 member of a pair), 1/s.
    pub eigenvalue: Complex,
    /// Damped frequency |Im λ| / 2π, Hz (0 for a non-oscillatory mode).
    pub frequency_hz: f64,
    /// Undamped natural frequency |λ| / 2π, Hz.
    pub natural_frequency_hz: f64,
    /// Damping ratio ζ = -Re λ / |λ| (1 for a real negative eigenvalue, 0 for λ = 0).
    pub damping_ratio: f64,
    /// Whether the mode oscillates (Im λ ≠ 0).
    pub oscillatory: bool,
    /// Name after the dominant DOF by kinetic-energy share of the displacement part.
    pub name: String,
    /// Index of the dominant DOF.
    pub dominant_dof: usize,
    /// Energy share of the dominant DOF, 0–1.
    pub energy_share: f64,
    /// Energy share of every DOF (sums to 1).
    pub energy_shares: Vec<f64>,
}

/// Undamped modes `K φ = ω² M φ`, ascending in frequency, mass-normalised.
///
/// Eigenvalues within `1e-10 · λ_max` of zero (mechanisms) are set to 0.
///
/// # Errors
/// [`ModalError::Linalg`] if the eigensolver fails,
/// [`ModalError::NotPositiveSemiDefinite`] for a clearly negative eigenvalue.
pub fn undamped(model: &Model) -> Result<Vec<UndampedMode>, ModalError> {
    let e = linalg::gen_sym_eig_diag_mass(&model.K, &model.mass_diag)?;
    let n = model.n_dofs();
    let lmax = e.eigenvalues.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    let mut modes = Vec::with_capacity(n);
    for (k, &lam) in e.eigenvalues.iter().enumerate() {
        let lam = if lam.abs() <= 1e-10 * lmax {
            0.0
        } else if lam < 0.0 {
            return Err(ModalError::NotPositiveSemiDefinite {
                mode: k,
                eigenvalue: lam,
            });
        } else {
            lam
        };
        let shape = e.vectors.col(k);
        let shares: Vec<f64> = (0..n)
            .map(|j| model.mass_diag[j] * shape[j] * shape[j])
            .collect();
        let (dominant_dof, energy_share, energy_shares) = dominant(shares);
        let omega = lam.sqrt();
        modes.push(UndampedMode {
            frequency_hz: omega / TAU,
            omega_rad_per_s: omega,
            name: dof::dof_motion_name(dominant_dof, &model.station_names),
            dominant_dof,
            energy_share,
            energy_shares,
            shape,
        });
    }
    Ok(modes)
}

/// The first-order state matrix `A = [[0, I], [-M⁻¹K, -M⁻¹C]]` (state `[q, q̇]`).
pub fn state_matrix(model: &Model) -> Matrix {
    let n = model.n_dofs();
    let mut a = Matrix::zeros(2 * n, 2 * n);
    for i in 0..n {
        a[(i, n + i)] = 1.0;
        let inv_m = 1.0 / model.mass_diag[i];
        for j in 0..n {
            a[(n + i, j)] = -inv_m * model.K[(i, j)];
            a[(n + i, n + j)] = -inv_m * model.C[(i, j)];
        }
    }
    a
}

/// Damped modes: eigenvalues of the first-order system, sorted by natural
/// frequency. A conjugate pair is reported once; real eigenvalues
/// (over-damped or rigid-body) are reported one by one.
///
/// # Errors
/// [`ModalError::Linalg`] if the eigensolver fails.
pub fn damped(model: &Model) -> Result<Vec<DampedMode>, ModalError> {
    let n = model.n_dofs();
    let e = linalg::eig(&state_matrix(model))?;
    let scale = e.values.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    let mut modes = Vec::with_capacity(n);
    for (lam, vec) in e.values.iter().zip(&e.vectors) {
        let oscillatory = lam.im.abs() > 1e-9 * scale.max(1.0);
        if oscillatory && lam.im < 0.0 {
            continue;
        }
        let mag = lam.abs();
        let damping_ratio = if mag == 0.0 {
            0.0
        } else {
            (-lam.re / mag).clamp(-1.0, 1.0)
        };
        let shares: Vec<f64> = (0..n)
            .map(|j| model.mass_diag[j] * (vec[j].re * vec[j].re + vec[j].im * vec[j].im))
            .collect();
        let (dominant_dof, energy_share, energy_shares) = dominant(shares);
        modes.push(DampedMode {
            eigenvalue: Complex {
                re: lam.re,
                im: if oscillatory { lam.im } else { 0.0 },
            },
            frequency_hz: if oscillatory { lam.im.abs() / TAU } else { 0.0 },
            natural_frequency_hz: mag / TAU,
            damping_ratio,
            oscillatory,
            name: dof::dof_motion_name(dominant_dof, &model.station_names),
            dominant_dof,
            energy_share,
            energy_shares,
        });
    }
    modes.sort_by(|a, b| {
        a.natural_frequency_hz
            .total_cmp(&b.natural_frequency_hz)
            .then(a.damping_ratio.total_cmp(&b.damping_ratio))
    });
    Ok(modes)
}

/// Normalise shares to sum 1 and pick the largest.
fn dominant(mut shares: Vec<f64>) -> (usize, f64, Vec<f64>) {
    let total: f64 = shares.iter().sum();
    if total > 0.0 {
        for s in &mut shares {
            *s /= total;
        }
    }
    let mut best = 0;
    for (j, &s) in shares.iter().enumerate() {
        if s > shares[best] {
            best = j;
        }
    }
    (best, shares[best], shares)
}

/// Pair each requested DOF with a distinct mode: greedily by the largest
/// energy share of that DOF in a mode. `shares[m][d]` is the share of DOF d in
/// mode m. Returns, per requested DOF, the mode index (or `None` when there
/// are fewer modes than requests).
pub fn assign_modes_to_dofs(shares: &[&[f64]], dofs: &[usize]) -> Vec<Option<usize>> {
    let mut cand: Vec<(f64, usize, usize)> = Vec::new();
    for (r, &d) in dofs.iter().enumerate() {
        for (m, s) in shares.iter().enumerate() {
            cand.push((s[d], r, m));
        }
    }
    cand.sort_by(|a, b| b.0.total_cmp(&a.0));
    let mut out = vec![None; dofs.len()];
    let mut used = vec![false; shares.len()];
    for (_, r, m) in cand {
        if out[r].is_none() && !used[m] {
            out[r] = Some(m);
            used[m] = true;
        }
    }
    out
}

/// The step limit of a time simulation of a model: the linear solver needs
/// at least [`crate::sim::MIN_SAMPLES_PER_PERIOD`] samples per period of the
/// highest undamped mode, `dt ≤ dt_max = 1 / (N f_max)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepLimit {
    /// Highest undamped natural frequency, Hz.
    pub f_max_hz: f64,
    /// Largest step that resolves it, s.
    pub dt_max_s: f64,
}

impl StepLimit {
    /// The limit of `model` from its undamped modes.
    ///
    /// # Errors
    /// As [`undamped`].
    pub fn of(model: &Model) -> Result<Self, ModalError> {
        let f_max_hz = undamped(model)?.last().map_or(0.0, |m| m.frequency_hz);
        Ok(Self {
            f_max_hz,
            dt_max_s: 1.0 / (crate::sim::MIN_SAMPLES_PER_PERIOD * f_max_hz),
        })
    }

    /// Whether `dt_s` resolves the highest mode (with the simulator's own
    /// relative tolerance of 1e-9).
    pub fn admits(&self, dt_s: f64) -> bool {
        dt_s <= self.dt_max_s * (1.0 + 1e-9)
    }

    /// The step to use when none is given: `preferred_s` when it resolves
    /// the highest mode (so the defaults' numbers stay as they are), else the
    /// largest step of the 1–2–5 series (…, 5 ms, 2 ms, 1 ms, 0.5 ms, …)
    /// not above `dt_max`. Never above `preferred_s`.
    pub fn step(&self, preferred_s: f64) -> f64 {
        if self.admits(preferred_s) {
            return preferred_s;
        }
        // 10^⌊log10 dt_max⌋ ≤ dt_max < preferred (to round-off, which
        // `admits` allows for).
        let decade = 10f64.powf(self.dt_max_s.log10().floor());
        let m = [5.0, 2.0]
            .into_iter()
            .find(|m| self.admits(m * decade))
            .unwrap_or(1.0);
        m * decade
    }
}
