//! Static equilibrium under gravity (docs/model.md §4.1): `K q = f_g`, and the
//! test of whether every motion is supported at all.

use serde::Serialize;
use thiserror::Error;

use crate::linalg::{self, LinalgError};
use crate::modal::{self, ModalError, UndampedMode};
use crate::model::{Element, Model};
use crate::vehicle::{Side, Vehicle};

/// Lowest natural frequency of a supported motion, Hz.
///
/// A mode below it (a period longer than 100 s) is a mechanism or so close
/// to one that K is numerically singular: nothing holds that motion, and a
/// static or dynamic answer along it is round-off. The test is on
/// `λ = ω²`, the eigenvalues of `M^{-1/2} K M^{-1/2}`, which are scaled by
/// the masses, so it does not depend on the units of a DOF; modes with
/// `|λ| ≤ 1e-10 λ_max` are zero already ([`modal::undamped`]), which covers
/// round-off in very stiff models.
pub const MIN_SUPPORTED_FREQUENCY_HZ: f64 = 0.01;

/// Errors of the static analysis.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum StaticError {
    /// The gravity load drives a mode without stiffness: no equilibrium exists.
    #[error(
        "no static equilibrium: gravity loads `{mode}`, a motion that nothing supports \
         (mode at {frequency_hz:.3e} Hz, below {MIN_SUPPORTED_FREQUENCY_HZ} Hz: the vehicle is a mechanism)"
    )]
    Mechanism {
        /// Name of the unsupported mode (`hull pitch`, …).
        mode: String,
        /// Its natural frequency, Hz (0 for an exact mechanism).
        frequency_hz: f64,
    },
    /// Eigen-decomposition of the fallback path failed.
    #[error(transparent)]
    Modal(#[from] ModalError),
}

/// Static state of one station.
#[derive(Clone, Debug, Serialize)]
pub struct StationStatic {
    /// Station name (`L1`, …).
    pub name: String,
    /// Paper number (1..2N).
    pub number: usize,
    /// Side.
    pub side: Side,
    /// Total vertical ground reaction under the wheel (track pad plus parallel
    /// track-tension spring), N, positive = pushing up: the weighbridge load.
    pub wheel_load_n: f64,
    /// Part of the wheel load carried by the track pad, N.
    pub pad_load_n: f64,
    /// Suspension force, N, positive = compression (pushing the hull up).
    pub suspension_force_n: f64,
    /// Suspension static deflection, m, positive = compressed.
    pub suspension_deflection_m: f64,
    /// Track-pad static deflection, m, positive = compressed.
    pub ground_deflection_m: f64,
}

/// Static equilibrium of a vehicle.
#[derive(Clone, Debug, Serialize)]
pub struct StaticSolution {
    /// Static displacement of every DOF from the unloaded state (m, rad).
    pub q: Vec<f64>,
    /// Per-station results, paper order.
    pub stations: Vec<StationStatic>,
    /// Total weight `g Σ m`, N.
    pub total_weight_n: f64,
    /// Sum of every wheel load, N (equals the weight at equilibrium).
    pub sum_wheel_loads_n: f64,
    /// Whether K had a mode below [`MIN_SUPPORTED_FREQUENCY_HZ`] (or LU found
    /// it singular) and the modal pseudo-inverse was used.
    pub used_pseudo_inverse: bool,
}

/// The undamped modes that nothing supports: natural frequency below
/// [`MIN_SUPPORTED_FREQUENCY_HZ`] (zero for an exact mechanism, e.g. pitch
/// when each side has one station and both stand at the same x), lowest first.
///
/// # Errors
/// [`ModalError`] when the eigen-decomposition fails.
pub fn unsupported_modes(model: &Model) -> Result<Vec<UndampedMode>, ModalError> {
    Ok(modal::undamped(model)?
        .into_iter()
        .filter(|m| m.frequency_hz < MIN_SUPPORTED_FREQUENCY_HZ)
        .collect())
}

/// Solve `K q = f_g` (f_g = −m g on translational DOFs) and recover element forces.
///
/// The undamped modes are computed first. When every natural frequency is
/// at least [`MIN_SUPPORTED_FREQUENCY_HZ`], K is regular and LU solves the
/// system. Otherwise (a mechanism, or a K so close to singular that LU would
/// return round-off, e.g. Z_h ≈ 1e18 m) the modal pseudo-inverse
/// `q = Σ φ_k φ_kᵀ f / ω_k²` over the supported modes is used, provided
/// gravity does not load an unsupported mode.
///
/// # Errors
/// [`StaticError::Mechanism`] when gravity loads an unsupported mode,
/// [`StaticError::Modal`] when the eigen-decomposition or LU fails.
pub fn solve(vehicle: &Vehicle, model: &Model) -> Result<StaticSolution, StaticError> {
    let f = model.gravity_load();
    let modes = modal::undamped(model)?;
    let supported = modes
        .iter()
        .all(|m| m.frequency_hz >= MIN_SUPPORTED_FREQUENCY_HZ);
    let (q, used_pseudo_inverse) = if supported {
        match linalg::solve(&model.K, &f) {
            Ok(q) => (q, false),
            Err(LinalgError::Singular) => (pseudo_inverse_solve(&modes, &f)?, true),
            Err(e) => return Err(StaticError::Modal(ModalError::Linalg(e))),
        }
    } else {
        (pseudo_inverse_solve(&modes, &f)?, true)
    };
    let r = vec![0.0; model.n_stations()];
    let mut stations: Vec<StationStatic> = vehicle
        .stations
        .iter()
        .map(|s| StationStatic {
            name: s.name.clone(),
            number: s.number,
            side: s.side,
            wheel_load_n: 0.0,
            pad_load_n: 0.0,
            suspension_force_n: 0.0,
            suspension_deflection_m: 0.0,
            ground_deflection_m: 0.0,
        })
        .collect();
    for e in &model.elements {
        let delta = e.stretch(&q, &r);
        match e {
            Element::Suspension(s) => {
                let tension = s.k_n_per_m * delta;
                stations[s.station].suspension_force_n = -tension;
                stations[s.station].suspension_deflection_m = -delta;
            }
            Element::Ground(g) => {
                let (pad, wheel) = g.loads_n(delta);
                stations[g.station].pad_load_n = pad;
                stations[g.station].wheel_load_n = wheel;
                stations[g.station].ground_deflection_m = -delta;
            }
            Element::Belt(_) | Element::Seat(_) => {}
        }
    }
    let total_weight_n = model.gravity_m_per_s2
        * model.dofs().fold(0.0, |s, d| {
            if d.is_rotation() {
                s
            } else {
                s + model.mass_diag[d.index()]
            }
        });
    let sum_wheel_loads_n = stations.iter().map(|s| s.wheel_load_n).sum();
    Ok(StaticSolution {
        q,
        stations,
        total_weight_n,
        sum_wheel_loads_n,
        used_pseudo_inverse,
    })
}

/// `q = Σ φ_k φ_kᵀ f / ω_k²` over the supported modes; an unsupported mode
/// that `f` loads is an error.
fn pseudo_inverse_solve(modes: &[UndampedMode], f: &[f64]) -> Result<Vec<f64>, StaticError> {
    let n = f.len();
    let f_norm = f.iter().map(|v| v * v).sum::<f64>().sqrt();
    let mut q = vec![0.0; n];
    for m in modes {
        let p: f64 = m.shape.iter().zip(f).map(|(a, b)| a * b).sum();
        if m.frequency_hz < MIN_SUPPORTED_FREQUENCY_HZ {
            let phi_norm = m.shape.iter().map(|v| v * v).sum::<f64>().sqrt();
            if p.abs() > 1e-9 * phi_norm * f_norm {
                return Err(StaticError::Mechanism {
                    mode: m.name.clone(),
                    frequency_hz: m.frequency_hz,
                });
            }
            continue;
        }
        let lam = m.omega_rad_per_s * m.omega_rad_per_s;
        for j in 0..n {
            q[j] += m.shape[j] * p / lam;
        }
    }
    Ok(q)
}
