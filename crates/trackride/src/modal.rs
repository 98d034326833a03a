//! Modal analysis (docs/model.md §4.2, paper Eq. 5): undamped generalized symmetric
//! eigenproblem and damped complex eigenvalues of the first-order system.

use serde::Serialize;
use std::f64::consts::TAU;

use num_complex::Complex64;
use thiserror::Error;

use crate::linalg::{self, LinalgError, Matrix};
use crate::model::{Dof, Model};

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
    /// Name after the dominant DOF by kinetic-energy share (`hull bounce`,
    /// `wheel L3 bounce`), or `wheel hop (k wheels) with hull bounce` when
    /// the wheels together hold more energy than the dominant hull or seat
    /// DOF.
    pub name: String,
    /// The DOF with the largest share (serialised as its index in `q`).
    pub dominant_dof: Dof,
    /// Kinetic-energy share of what `name` names (the dominant DOF, or all
    /// wheels together), 0–1.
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
    pub eigenvalue: Complex64,
    /// Damped frequency |Im λ| / 2π, Hz (0 for a non-oscillatory mode).
    pub frequency_hz: f64,
    /// Undamped natural frequency |λ| / 2π, Hz.
    pub natural_frequency_hz: f64,
    /// Damping ratio ζ = -Re λ / |λ| (1 for a real negative eigenvalue, 0 for λ = 0).
    pub damping_ratio: f64,
    /// Whether the mode oscillates (Im λ ≠ 0).
    pub oscillatory: bool,
    /// Name after the dominant DOF by kinetic-energy share of the
    /// displacement part, as [`UndampedMode::name`].
    pub name: String,
    /// The DOF with the largest share (serialised as its index in `q`).
    pub dominant_dof: Dof,
    /// Energy share of what `name` names, 0–1.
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
        let (dominant_dof, _, energy_shares) = dominant(shares);
        let (name, energy_share) = mode_name(&energy_shares, dominant_dof, &model.station_names);
        let omega = lam.sqrt();
        modes.push(UndampedMode {
            frequency_hz: omega / TAU,
            omega_rad_per_s: omega,
            name,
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
    let a = state_matrix(model);
    let e = linalg::eig(&a)?;
    let scale = e.values.iter().fold(0.0_f64, |m, v| m.max(v.norm()));
    let a_scale = a.max_abs().max(scale);
    let mut modes = Vec::with_capacity(n);
    // Accepted displacement shapes (λ, q), to spot a repeated vector in a
    // cluster of equal eigenvalues; the undamped modes that seed recomputed
    // shapes, computed when first needed, and which of them are used.
    let mut accepted: Vec<(Complex64, Vec<Complex64>)> = Vec::new();
    let mut seeds: Option<(Vec<UndampedMode>, Vec<bool>)> = None;
    for (lam, vec) in e.values.iter().zip(&e.vectors) {
        let oscillatory = lam.im.abs() > 1e-9 * scale.max(1.0);
        if oscillatory && lam.im < 0.0 {
            continue;
        }
        // In a cluster of equal eigenvalues (many identical stations) the
        // general eigensolver may return vectors that are not eigenvectors
        // (entries growing to 1e300 and beyond) or the same vector for
        // several members: such a shape is recomputed from its eigenvalue.
        let recomputed;
        let vec = if state_residual(&a, *lam, vec) <= 1e-9 * a_scale
            && !repeats(model, &accepted, *lam, &vec[..n])
        {
            vec
        } else {
            let (und, used) = match &mut seeds {
                Some(s) => s,
                None => {
                    let und = undamped(model)?;
                    let used = vec![false; und.len()];
                    seeds.insert((und, used))
                }
            };
            // The unused undamped mode nearest in frequency starts it.
            let seed = (0..und.len()).filter(|&k| !used[k]).min_by(|&p, &q| {
                let d = |k: usize| (und[k].omega_rad_per_s - lam.norm()).abs();
                d(p).total_cmp(&d(q))
            });
            let start = seed.map(|k| {
                used[k] = true;
                und[k].shape.as_slice()
            });
            recomputed = shape_by_inverse_iteration(model, *lam, start)?;
            &recomputed
        };
        accepted.push((*lam, vec[..n].to_vec()));
        let mag = lam.norm();
        let damping_ratio = if mag == 0.0 {
            0.0
        } else {
            (-lam.re / mag).clamp(-1.0, 1.0)
        };
        let shares: Vec<f64> = (0..n)
            .map(|j| model.mass_diag[j] * (vec[j].re * vec[j].re + vec[j].im * vec[j].im))
            .collect();
        let (dominant_dof, _, energy_shares) = dominant(shares);
        let (name, energy_share) = mode_name(&energy_shares, dominant_dof, &model.station_names);
        modes.push(DampedMode {
            eigenvalue: Complex64 {
                re: lam.re,
                im: if oscillatory { lam.im } else { 0.0 },
            },
            frequency_hz: if oscillatory { lam.im.abs() / TAU } else { 0.0 },
            natural_frequency_hz: mag / TAU,
            damping_ratio,
            oscillatory,
            name,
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

/// `‖A v − λ v‖∞ / ‖v‖∞` (infinity for a vector that is not finite or zero).
fn state_residual(a: &Matrix, lam: Complex64, v: &[Complex64]) -> f64 {
    let big = v
        .iter()
        .fold(0.0_f64, |m, c| m.max(c.re.abs()).max(c.im.abs()));
    if !(big.is_finite() && big > 0.0) {
        return f64::INFINITY;
    }
    let mut worst = 0.0_f64;
    for (i, vi) in v.iter().enumerate() {
        let mut av = Complex64 { re: 0.0, im: 0.0 };
        for (&aij, vj) in a.row(i).iter().zip(v) {
            av += vj.scale(aij / big);
        }
        let r = av - lam * vi.scale(1.0 / big);
        worst = worst.max(r.norm());
    }
    if worst.is_finite() {
        worst
    } else {
        f64::INFINITY
    }
}

/// Whether the displacement shape `q` of eigenvalue `λ` is (to 1e-3) a
/// multiple of one already accepted for an equal eigenvalue (within 1e-6
/// of |λ|), in the mass inner product.
fn repeats(
    model: &Model,
    accepted: &[(Complex64, Vec<Complex64>)],
    lam: Complex64,
    q: &[Complex64],
) -> bool {
    let dot = |a: &[Complex64], b: &[Complex64]| {
        let mut s = Complex64 { re: 0.0, im: 0.0 };
        for ((x, y), &m) in a.iter().zip(b).zip(&model.mass_diag) {
            s += x.conj() * y.scale(m);
        }
        s
    };
    let qq = dot(q, q).re;
    accepted.iter().any(|(l, p)| {
        (*l - lam).norm() <= 1e-6 * lam.norm().max(1e-12) && {
            let pq = dot(p, q).norm();
            let pp = dot(p, p).re;
            pq * pq >= (1.0 - 1e-3) * pp * qq
        }
    })
}
/// The displacement shape `q` of the damped mode with eigenvalue `λ`, from
/// `(λ² M + λ C + K) q = 0` by two steps of inverse iteration at the shift
/// `λ̃ = λ (1 + 1e-9) + 1e-9 |λ| i` (the near-singular solve amplifies the
/// eigenvector), from `start` (an undamped shape) or else a fixed vector of
/// no special structure: for a mode whose vector from the general
/// eigensolver is unusable. Started from distinct undamped shapes, the
/// members of a cluster of equal eigenvalues get distinct shapes of their
/// common eigenspace, each near the undamped one.
///
/// # Errors
/// [`ModalError::Linalg`] when no finite shape results.
fn shape_by_inverse_iteration(
    model: &Model,
    lam: Complex64,
    start: Option<&[f64]>,
) -> Result<Vec<Complex64>, ModalError> {
    let n = model.n_dofs();
    let shift = Complex64 {
        re: lam.re * (1.0 + 1e-9),
        im: lam.im * (1.0 + 1e-9) + 1e-9 * lam.norm().max(1.0),
    };
    let s2 = shift * shift;
    let mut a_re = Matrix::zeros(n, n);
    let mut a_im = Matrix::zeros(n, n);
    for i in 0..n {
        for j in 0..n {
            a_re[(i, j)] = s2.re * model.M[(i, j)] + shift.re * model.C[(i, j)] + model.K[(i, j)];
            a_im[(i, j)] = s2.im * model.M[(i, j)] + shift.im * model.C[(i, j)];
        }
    }
    let lu = linalg::ComplexLu::new(&a_re, &a_im)?;
    let mut state = 0x9E37_79B9_7F4A_7C15_u64;
    let mut q: Vec<Complex64> = (0..n)
        .map(|j| Complex64 {
            re: match start {
                Some(s) => s[j],
                None => {
                    state ^= state << 13;
                    state ^= state >> 7;
                    state ^= state << 17;
                    (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
                }
            },
            im: 0.0,
        })
        .collect();
    for _ in 0..2 {
        q = lu.solve(&q)?;
        let norm = q.iter().map(|c| c.norm_sqr()).sum::<f64>().sqrt();
        if !(norm.is_finite() && norm > 0.0) {
            return Err(ModalError::Linalg(LinalgError::Singular));
        }
        for c in &mut q {
            *c = c.scale(1.0 / norm);
        }
    }
    Ok(q)
}

/// Name of a mode from its energy shares and dominant DOF, with the share
/// the name stands for: the dominant DOF's motion (`hull bounce`, `wheel L3
/// bounce`) and its share; but when the dominant DOF is a hull or seat DOF
/// and the road wheels together hold more energy than it (the collective
/// wheel modes of a vehicle with many stations, where each wheel holds a few
/// per cent), `wheel hop (k wheels) with hull bounce` and the wheels' total
/// share, k counting the wheels that hold at least 1 % of it.
fn mode_name(shares: &[f64], dominant_dof: Dof, station_names: &[String]) -> (String, f64) {
    let own = shares[dominant_dof.index()];
    let motion = dominant_dof.motion_name(station_names);
    if dominant_dof.is_wheel() {
        return (motion, own);
    }
    let wheels = &shares[Dof::wheel(0).index().min(shares.len())..];
    let total: f64 = wheels.iter().sum();
    if total <= own {
        return (motion, own);
    }
    let k = wheels.iter().filter(|&&w| w >= 0.01 * total).count();
    let plural = if k == 1 { "wheel" } else { "wheels" };
    (format!("wheel hop ({k} {plural}) with {motion}"), total)
}

/// Normalise shares (indexed by [`Dof::index`]) to sum 1 and pick the largest.
fn dominant(mut shares: Vec<f64>) -> (Dof, f64, Vec<f64>) {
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
    (Dof::from_index(best), shares[best], shares)
}

/// Pair each requested DOF with a distinct mode: greedily by the largest
/// energy share of that DOF in a mode. `shares[m][d.index()]` is the share of
/// DOF d in mode m. Returns, per requested DOF, the mode index (or `None` when
/// there are fewer modes than requests).
///
/// # Panics
/// When a requested DOF is beyond a mode's shares.
pub fn assign_modes_to_dofs(shares: &[&[f64]], dofs: &[Dof]) -> Vec<Option<usize>> {
    let mut cand: Vec<(f64, usize, usize)> = Vec::new();
    for (r, &d) in dofs.iter().enumerate() {
        for (m, s) in shares.iter().enumerate() {
            cand.push((s[d.index()], r, m));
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

/// Modal assurance criterion of two shapes in the mass inner product:
/// `MAC(a, b) = (aᵀ M b)² / ((aᵀ M a)(bᵀ M b))`, with `M = diag(mass_diag)`;
/// 1 for parallel shapes, 0 for M-orthogonal ones (and 0 when either shape
/// is zero). Dimensionless; the shapes in DOF units (m, rad).
///
/// # Panics
/// When the three slices differ in length.
pub fn mac(a: &[f64], b: &[f64], mass_diag: &[f64]) -> f64 {
    assert!(
        a.len() == b.len() && a.len() == mass_diag.len(),
        "MAC of shapes of different lengths"
    );
    let (mut ab, mut aa, mut bb) = (0.0, 0.0, 0.0);
    for j in 0..a.len() {
        ab += a[j] * mass_diag[j] * b[j];
        aa += a[j] * mass_diag[j] * a[j];
        bb += b[j] * mass_diag[j] * b[j];
    }
    if aa > 0.0 && bb > 0.0 {
        ab * ab / (aa * bb)
    } else {
        0.0
    }
}

/// Fewest output samples per period of the highest undamped mode that a
/// simulation's output step must give (`dt ≤ 1 / (N f_max)`).
pub const MIN_SAMPLES_PER_PERIOD: f64 = 10.0;

/// The step limit of a time simulation of a model: the linear solver needs
/// at least [`MIN_SAMPLES_PER_PERIOD`] samples per period of the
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
            dt_max_s: 1.0 / (MIN_SAMPLES_PER_PERIOD * f_max_hz),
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
