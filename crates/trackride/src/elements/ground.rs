//! The ground contact of a station: the track pad and, with the `parallel`
//! track-tension model, the equivalent track-tension spring beside it, merged
//! into one element between wheel i and the road under it (docs/model.md §2).
//!
//! Relative coordinate `δ = z_i − r_i` (δ < 0: compressed). Linear model:
//! `N = (k_pad + k_tt) δ + c_pad δ̇`. Nonlinear: the contact cannot pull, so
//! wherever the total tension `N₀ + N` would be positive the wheel lifts off
//! and `N = −N₀`.

use super::{
    Acting, Affine, AffineSwitch, Couplings, Dof, ForceLaw, Law, NonlinearOptions, Switch,
};
use crate::output::{ChannelKind, Output, Term};

/// A ground contact.
#[derive(Clone, Debug, PartialEq)]
pub struct GroundContact {
    /// 0-based station index.
    pub station: usize,
    /// Station name.
    pub station_name: String,
    /// `ground L1`.
    pub label: String,
    /// `z_i`.
    pub couplings: Couplings,
    /// Track-pad stiffness, N/m.
    pub pad_k_n_per_m: f64,
    /// Track-pad damping, N·s/m.
    pub pad_c_n_s_per_m: f64,
    /// Parallel track-tension stiffness, N/m (`None` without it).
    pub track_tension_k_n_per_m: Option<f64>,
}

impl GroundContact {
    /// The contact under wheel `station` (named `name`).
    pub fn new(
        station: usize,
        name: &str,
        pad_k_n_per_m: f64,
        pad_c_n_s_per_m: f64,
        track_tension_k_n_per_m: Option<f64>,
    ) -> Self {
        Self {
            station,
            station_name: name.to_string(),
            label: format!("ground {name}"),
            couplings: Couplings::new(&[(Dof::wheel(station), 1.0)]),
            pad_k_n_per_m,
            pad_c_n_s_per_m,
            track_tension_k_n_per_m,
        }
    }

    /// Road term `(station, b = −1)`.
    pub fn road(&self) -> (usize, f64) {
        (self.station, -1.0)
    }

    /// Pad, then track tension (`(k, c)` each).
    pub(super) fn parts(&self) -> ((f64, f64), Option<(f64, f64)>) {
        (
            (self.pad_k_n_per_m, self.pad_c_n_s_per_m),
            self.track_tension_k_n_per_m.map(|k| (k, 0.0)),
        )
    }

    /// Pad load and total wheel load at stretch `delta` (m), N, pushing up
    /// positive: `(−k_pad δ, −k_pad δ − k_tt δ)`.
    pub fn loads_n(&self, delta: f64) -> (f64, f64) {
        let pad = -(self.pad_k_n_per_m * delta);
        // Summed from +0.0, part after part.
        let mut wheel = 0.0 + pad;
        if let Some(k) = self.track_tension_k_n_per_m {
            wheel += -(k * delta);
        }
        (pad, wheel)
    }

    /// Unilateral linear contact of stiffness `k_pad + k_tt` and damping `c_pad`.
    pub fn force_law(&self) -> ContactLaw {
        let k = match self.track_tension_k_n_per_m {
            Some(k_tt) => self.pad_k_n_per_m + k_tt,
            None => self.pad_k_n_per_m,
        };
        let c = match self.track_tension_k_n_per_m {
            Some(_) => self.pad_c_n_s_per_m + 0.0,
            None => self.pad_c_n_s_per_m,
        };
        ContactLaw { k, c }
    }

    /// `ground contact stiffness (pad and track tension) of station L1`, ….
    pub fn describe(&self, law: Law) -> String {
        let st = &self.station_name;
        match law {
            Law::Spring => {
                format!("ground contact stiffness (pad and track tension) of station {st}")
            }
            Law::Damper => format!("ground contact damping of station {st}"),
            Law::LiftOff => format!("ground contact of station {st}"),
            _ => format!("{} of station {st}", law.word()),
        }
    }

    /// `contact_force_L1`: total contact force `−(N₀ + N)` of model element
    /// `element` (this contact), pushing up positive, N.
    pub fn force_output(&self, element: usize) -> Output {
        let st = &self.station_name;
        Output::new(
            format!("contact_force_{st}"),
            format!("ground contact force under {st} including static load"),
            ChannelKind::Force,
            vec![Term::Force {
                element,
                weight: -1.0,
                with_static: true,
            }],
        )
    }

    /// `lift_off_L1`: 1 where the contact force is not positive (lifted, or
    /// in the linear model would lift).
    pub fn lift_off_output(&self, element: usize) -> Output {
        let st = &self.station_name;
        Output {
            name: format!("lift_off_{st}"),
            description: format!(
                "1 when wheel {st} has no ground contact (linear model: would lift)"
            ),
            kind: ChannelKind::State,
            indicator: true,
            ..self.force_output(element)
        }
    }
}

/// The law of a ground contact: `N = k δ + c δ̇` while the wheel is on the
/// ground; the contact cannot pull, so with lift-off on, wherever the total
/// tension `N₀ + N` would be positive the wheel lifts and `N = −N₀` (total
/// tension zero).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactLaw {
    /// Stiffness (pad and parallel track tension), N/m.
    pub k: f64,
    /// Damping (pad), N·s/m.
    pub c: f64,
}

impl ForceLaw for ContactLaw {
    fn linear(&self) -> (f64, f64) {
        (self.k, self.c)
    }

    #[inline(always)]
    fn tension(&self, opts: NonlinearOptions, d: f64, dd: f64, n0: f64) -> f64 {
        let n = self.k * d + self.c * dd;
        if opts.lift_off && n0 + n > 0.0 {
            // The contact cannot pull: total tension is clamped at zero.
            -n0
        } else {
            n
        }
    }

    /// Lift-off.
    fn switches(&self) -> impl Iterator<Item = Switch> {
        std::iter::once(Law::LiftOff)
    }

    fn n_switches(&self) -> usize {
        1
    }

    /// The would-be total tension `N₀ + k δ + c δ̇` (−1 with lift-off off).
    fn switching(&self, opts: NonlinearOptions, d: f64, dd: f64, n0: f64, out: &mut [f64]) {
        out[0] = if opts.lift_off {
            n0 + self.k * d + self.c * dd
        } else {
            -1.0
        };
    }

    fn nominal(&self) -> (f64, f64) {
        (self.k, self.c)
    }

    fn acting(&self, opts: NonlinearOptions, d: f64, dd: f64, n0: f64) -> Acting {
        let lifted = opts.lift_off && n0 + self.k * d + self.c * dd > 0.0;
        let (k, c) = if lifted { (0.0, 0.0) } else { (self.k, self.c) };
        Acting {
            k_n_per_m: k,
            c_n_s_per_m: c,
            stop: None,
        }
    }

    /// Lifted (the would-be total tension positive): `N = −N₀`.
    fn regime(&self, opts: NonlinearOptions, n0: f64, positive: &[bool]) -> Option<Affine> {
        Some(if opts.lift_off && positive[0] {
            Affine {
                k: 0.0,
                c: 0.0,
                n: -n0,
            }
        } else {
            Affine {
                k: self.k,
                c: self.c,
                n: 0.0,
            }
        })
    }

    fn switching_affine(&self, opts: NonlinearOptions, n0: f64, out: &mut [AffineSwitch]) {
        out[0] = if opts.lift_off {
            AffineSwitch {
                alpha: self.k,
                beta: self.c,
                gamma: n0,
            }
        } else {
            AffineSwitch {
                alpha: 0.0,
                beta: 0.0,
                gamma: -1.0,
            }
        };
    }
}
