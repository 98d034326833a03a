//! The seat mount: spring and damper between the hull point `u(x_s, y_s)`
//! and the seat mass (docs/model.md §2), linear in every model.
//!
//! Relative coordinate `δ = Z_s − u(x_s, y_s)`; `N = k_s δ + c_s δ̇`.

use super::{Couplings, Dof, LinearLaw, hull_point};
use crate::output::{ChannelKind, Output, Term};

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
    /// Hull point of the mount (the seat floor), m from the CG.
    pub x_m: f64,
    /// See `x_m`.
    pub y_m: f64,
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
            x_m,
            y_m,
        }
    }

    /// The seat's own outputs of one quantity, `make` (`Term::Qdd` or
    /// `Term::Q`): the seat mass, then the hull floor under it
    /// (`Z_h + x_s θ + y_s φ`).
    fn seat_and_floor(
        &self,
        make: fn(Dof, f64) -> Term,
        kind: ChannelKind,
        [seat, floor]: [(&str, &str); 2],
    ) -> [Output; 2] {
        let floor_terms = hull_point(self.x_m, self.y_m, 1.0)
            .iter()
            .map(|&(j, a)| make(j, a))
            .collect();
        [
            Output::new(
                seat.0.into(),
                seat.1.into(),
                kind,
                vec![make(Dof::SEAT_BOUNCE, 1.0)],
            ),
            Output::new(floor.0.into(), floor.1.into(), kind, floor_terms),
        ]
    }

    /// `accel_seat` and `accel_seat_floor`, m/s².
    pub fn acceleration_outputs(&self) -> [Output; 2] {
        self.seat_and_floor(
            Term::Qdd,
            ChannelKind::Acceleration,
            [
                ("accel_seat", "vertical acceleration of the driver seat"),
                (
                    "accel_seat_floor",
                    "vertical acceleration of the hull floor under the seat",
                ),
            ],
        )
    }

    /// `disp_seat` and `disp_seat_floor`, m from static.
    pub fn displacement_outputs(&self) -> [Output; 2] {
        self.seat_and_floor(
            Term::Q,
            ChannelKind::Displacement,
            [
                ("disp_seat", "seat vertical displacement from static"),
                (
                    "disp_seat_floor",
                    "hull floor under the seat, vertical displacement from static",
                ),
            ],
        )
    }

    /// Linear spring–damper.
    pub fn force_law(&self) -> LinearLaw {
        LinearLaw {
            k: self.k_n_per_m,
            c: self.c_n_s_per_m,
        }
    }
}
