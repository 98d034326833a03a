//! The seat mount: spring and damper between the hull point `u(x_s, y_s)`
//! and the seat mass (docs/model.md §2), linear in every model.
//!
//! Relative coordinate `δ = Z_s − u(x_s, y_s)`; `N = k_s δ + c_s δ̇`.

use super::{Couplings, Dof, LinearLaw, hull_point};

/// The seat mount.
#[derive(Clone, Debug, PartialEq)]
pub struct SeatMount {
    /// `seat`.
    pub label: String,
    /// `Z_s − u(x_s, y_s)`.
    pub couplings: Couplings,
    /// Seat spring k_s, N/m.
    pub k_n_per_m: f64,
    /// Seat damper c_s, N·s/m.
    pub c_n_s_per_m: f64,
}

impl SeatMount {
    /// The seat at hull point `(x_m, y_m)` with spring `k_n_per_m` and damper `c_n_s_per_m`.
    pub fn new((x_m, y_m): (f64, f64), k_n_per_m: f64, c_n_s_per_m: f64) -> Self {
        let [b, p, r] = hull_point(x_m, y_m, 1.0);
        let neg = |(j, a): (Dof, f64)| (j, -a);
        Self {
            label: "seat".into(),
            couplings: Couplings::new(&[(Dof::SEAT_BOUNCE, 1.0), neg(b), neg(p), neg(r)]),
            k_n_per_m,
            c_n_s_per_m,
        }
    }

    /// Linear spring–damper.
    pub fn force_law(&self) -> LinearLaw {
        LinearLaw {
            k: self.k_n_per_m,
            c: self.c_n_s_per_m,
        }
    }
}
