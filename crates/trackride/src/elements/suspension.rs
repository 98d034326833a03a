//! The suspension unit of a station: spring (torsion bar, or another
//! [`SpringLaw`]) and damper between the hull point `u(x_i, y_i)` and wheel i,
//! with bump and rebound stops (docs/model.md §2).
//!
//! Relative coordinate `δ = u(x_i, y_i) − z_i = Z_h + x_i θ + y_i φ − z_i`
//! (δ < 0: compressed). Linear model: `N = k δ + c δ̇` with the linear
//! damper rate. Nonlinear: the compression rate when `δ̇ < 0`, the rebound
//! rate otherwise; a stop of stiffness `k_s` beyond `bump` of compression and
//! `rebound` of extension from the static position; the spring curve of its
//! [`SpringLaw`].

use super::{Couplings, Dof, ForceLaw, Law, SpringCurve, SpringLaw, hull_point};
use crate::output::{ChannelKind, Output, Term};

/// Travel limits of a suspension unit, from the static position.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stops {
    /// Compression to the bump stop, m.
    pub bump_m: f64,
    /// Extension to the rebound stop, m.
    pub rebound_m: f64,
    /// Stop stiffness beyond either limit, N/m.
    pub stiffness_n_per_m: f64,
}

/// Damper rates of a suspension unit, wheel-referred, N·s/m.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DamperRates {
    /// The rate in the linear model.
    pub linear_n_s_per_m: f64,
    /// The rate when compressing.
    pub compression_n_s_per_m: f64,
    /// The rate when extending.
    pub rebound_n_s_per_m: f64,
}

/// A suspension unit.
#[derive(Clone, Debug, PartialEq)]
pub struct Suspension {
    /// 0-based station index.
    pub station: usize,
    /// Station name (`L1`).
    pub station_name: String,
    /// `suspension L1`.
    pub label: String,
    /// `u(x_i, y_i) − z_i`.
    pub couplings: Couplings,
    /// Wheel rate (the tangent rate of a nonlinear spring), N/m.
    pub k_n_per_m: f64,
    /// Spring characteristic.
    pub spring: SpringCurve,
    /// Damper rate in the linear model (0 without a damper), N·s/m.
    pub c_linear_n_s_per_m: f64,
    /// Rate when compressing, N·s/m.
    pub c_compression_n_s_per_m: f64,
    /// Rate when extending, N·s/m.
    pub c_rebound_n_s_per_m: f64,
    /// Stops, if the station has travel limits.
    pub stops: Option<Stops>,
}

impl Suspension {
    /// The unit of station `station` (named `name`) at hull point
    /// `(x_m, y_m)`, spring of wheel rate `k_n_per_m` (N/m) and
    /// characteristic `spring`, damper `damper` (none: no damping).
    pub fn new(
        station: usize,
        name: &str,
        (x_m, y_m): (f64, f64),
        k_n_per_m: f64,
        spring: &SpringLaw,
        damper: Option<DamperRates>,
        stops: Option<Stops>,
    ) -> Self {
        let [b, p, r] = hull_point(x_m, y_m, 1.0);
        let d = damper.unwrap_or(DamperRates {
            linear_n_s_per_m: 0.0,
            compression_n_s_per_m: 0.0,
            rebound_n_s_per_m: 0.0,
        });
        Self {
            station,
            station_name: name.to_string(),
            label: format!("suspension {name}"),
            couplings: Couplings::new(&[b, p, r, (Dof::wheel(station), -1.0)]),
            k_n_per_m,
            spring: spring.curve(),
            c_linear_n_s_per_m: d.linear_n_s_per_m,
            c_compression_n_s_per_m: d.compression_n_s_per_m,
            c_rebound_n_s_per_m: d.rebound_n_s_per_m,
            stops,
        }
    }

    /// Asymmetric damping, stops and the spring curve.
    pub fn force_law(&self) -> ForceLaw {
        let (bump_m, rebound_m, k_stop) =
            self.stops.map_or((f64::INFINITY, f64::INFINITY, 0.0), |s| {
                (s.bump_m, s.rebound_m, s.stiffness_n_per_m)
            });
        ForceLaw {
            c_comp: self.c_compression_n_s_per_m,
            c_reb: self.c_rebound_n_s_per_m,
            bump_m,
            rebound_m,
            k_stop,
            spring: self.spring,
            ..ForceLaw::linear(self.k_n_per_m, self.c_linear_n_s_per_m)
        }
    }

    /// `suspension spring of station L1`, `bump stop of station L1`, ….
    pub fn describe(&self, law: Law) -> String {
        let st = &self.station_name;
        match law {
            Law::Spring => format!("suspension spring of station {st}"),
            _ => format!("{} of station {st}", law.word()),
        }
    }

    /// `susp_defl_L1`: dynamic compression `−δ` from static, m (summed from 0).
    pub fn deflection_output(&self) -> Output {
        let st = &self.station_name;
        let terms = self
            .couplings
            .as_slice()
            .iter()
            .map(|&(j, a)| Term::Q(j, -a))
            .collect();
        Output::new(
            format!("susp_defl_{st}"),
            format!("suspension deflection at {st} from static, compression positive"),
            ChannelKind::Displacement,
            terms,
        )
        .starting_at(0.0)
    }

    /// `susp_force_L1`: total force `−(N₀ + N)` of model element `element`
    /// (this unit), compression positive, N.
    pub fn force_output(&self, element: usize) -> Output {
        let st = &self.station_name;
        Output::new(
            format!("susp_force_{st}"),
            format!("suspension force at {st} including static preload, compression positive"),
            ChannelKind::Force,
            vec![Term::Force {
                element,
                weight: -1.0,
                with_static: true,
            }],
        )
    }
}
