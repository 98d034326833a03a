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

use super::{
    Acting, Affine, AffineSwitch, Couplings, Dof, ForceLaw, Law, NonlinearOptions, SpringCurve,
    SpringLaw, Switch, hull_point,
};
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

    /// The unit's law: asymmetric damping, stops and the spring curve.
    pub fn force_law(&self) -> SuspensionLaw {
        let (bump_m, rebound_m, k_stop) =
            self.stops.map_or((f64::INFINITY, f64::INFINITY, 0.0), |s| {
                (s.bump_m, s.rebound_m, s.stiffness_n_per_m)
            });
        SuspensionLaw {
            k: self.k_n_per_m,
            c: self.c_linear_n_s_per_m,
            c_comp: self.c_compression_n_s_per_m,
            c_reb: self.c_rebound_n_s_per_m,
            bump_m,
            rebound_m,
            k_stop,
            spring: self.spring,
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

/// The law of a suspension unit, as plain numbers (no stop: limits at
/// infinity and zero stiffness), deviations from static equilibrium:
/// `N = S(δ) + c(δ̇) δ̇ − k_s max(0, −δ − bump) + k_s max(0, δ − rebound)`,
/// with `S(δ) = k δ` for a linear spring and `c(δ̇)` the compression rate
/// when `δ̇ < 0` (δ = u − z: compressing), the rebound rate otherwise.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SuspensionLaw {
    /// Wheel rate (tangent rate of a nonlinear spring), N/m: the value in K.
    pub k: f64,
    /// Damper rate of the linear model, N·s/m: the value in C.
    pub c: f64,
    /// Damping when compressing (δ̇ < 0), N·s/m.
    pub c_comp: f64,
    /// Damping when extending, N·s/m.
    pub c_reb: f64,
    /// Compression from static to the bump stop, m (infinite: no stop).
    pub bump_m: f64,
    /// Extension from static to the rebound stop, m (infinite: no stop).
    pub rebound_m: f64,
    /// Stop stiffness, N/m (0: no stop).
    pub k_stop: f64,
    /// The spring characteristic `S(δ)`.
    pub spring: SpringCurve,
}

impl SuspensionLaw {
    /// Whether the unit has stops.
    pub fn has_stops(&self) -> bool {
        self.k_stop != 0.0 || self.bump_m.is_finite() || self.rebound_m.is_finite()
    }

    /// Whether the damper has two rates (a direction switch).
    fn asymmetric(&self) -> bool {
        self.c_comp != self.c_reb
    }

    /// [`ForceLaw::tension`] with the spring term `k δ` unless `CURVED`,
    /// when it is [`SpringCurve::tension_n`] (the time simulation's loop
    /// takes `CURVED = false` when every spring of the model is linear).
    #[inline(always)]
    pub fn tension_with<const CURVED: bool>(&self, opts: NonlinearOptions, d: f64, dd: f64) -> f64 {
        let c = if opts.asymmetric_damping {
            if dd < 0.0 { self.c_comp } else { self.c_reb }
        } else {
            self.c
        };
        let spring = if CURVED {
            self.spring.tension_n(self.k, d)
        } else {
            self.k * d
        };
        let mut n = spring + c * dd;
        if opts.bump_stops {
            let over_bump = -d - self.bump_m;
            let over_rebound = d - self.rebound_m;
            if over_bump > 0.0 {
                n -= self.k_stop * over_bump;
            } else if over_rebound > 0.0 {
                n += self.k_stop * over_rebound;
            }
        }
        n
    }
}

impl ForceLaw for SuspensionLaw {
    fn linear(&self) -> (f64, f64) {
        (self.k, self.c)
    }

    #[inline(always)]
    fn tension(&self, opts: NonlinearOptions, d: f64, dd: f64, _n0: f64) -> f64 {
        if opts.any() {
            self.tension_with::<true>(opts, d, dd)
        } else {
            self.k * d + self.c * dd
        }
    }

    /// Damper direction where the rates differ, then bump and rebound stop
    /// where there are stops.
    fn switches(&self) -> impl Iterator<Item = Switch> {
        let stops = self.has_stops();
        (self.asymmetric().then_some(Law::DamperDirection))
            .into_iter()
            .chain(stops.then_some(Law::BumpStop))
            .chain(stops.then_some(Law::ReboundStop))
    }

    fn n_switches(&self) -> usize {
        usize::from(self.asymmetric()) + 2 * usize::from(self.has_stops())
    }

    /// δ̇ for the damper direction, `−δ − bump` and `δ − rebound` for the stops.
    fn switching(&self, opts: NonlinearOptions, d: f64, dd: f64, _n0: f64, out: &mut [f64]) {
        let mut k = 0;
        if self.asymmetric() {
            out[k] = if opts.asymmetric_damping { dd } else { 1.0 };
            k += 1;
        }
        if self.has_stops() {
            out[k] = if opts.bump_stops {
                -d - self.bump_m
            } else {
                -1.0
            };
            out[k + 1] = if opts.bump_stops {
                d - self.rebound_m
            } else {
                -1.0
            };
        }
    }

    fn nominal(&self) -> (f64, f64) {
        (self.k, self.c_comp.max(self.c_reb).max(self.c))
    }

    fn acting(&self, opts: NonlinearOptions, d: f64, dd: f64, _n0: f64) -> Acting {
        let c = match (opts.asymmetric_damping, dd < 0.0) {
            (false, _) => self.c,
            (true, true) => self.c_comp,
            (true, false) => self.c_reb,
        };
        let mut k = self.spring.stiffness_n_per_m(self.k, d);
        let mut stop = None;
        if opts.bump_stops && self.has_stops() {
            if -d > self.bump_m {
                k += self.k_stop;
                stop = Some(Law::BumpStop);
            } else if d > self.rebound_m {
                k += self.k_stop;
                stop = Some(Law::ReboundStop);
            }
        }
        Acting {
            k_n_per_m: k,
            c_n_s_per_m: c,
            stop,
        }
    }

    /// The damper rate of the direction `positive` gives (rebound when δ̇ >
    /// 0), a stop's stiffness and offset added when its function is
    /// positive: `−k_s(−δ − bump) = k_s δ + k_s bump` beyond the bump stop,
    /// `k_s(δ − rebound)` beyond the rebound stop.
    fn regime(&self, opts: NonlinearOptions, _n0: f64, positive: &[bool]) -> Option<Affine> {
        if opts.any() && !self.spring.is_linear() {
            return None;
        }
        let mut i = 0;
        let mut c = self.c;
        if self.asymmetric() {
            if opts.asymmetric_damping {
                c = if positive[0] { self.c_reb } else { self.c_comp };
            }
            i += 1;
        } else if opts.asymmetric_damping {
            c = self.c_comp;
        }
        let mut k = self.k;
        let mut n = 0.0;
        if self.has_stops() && opts.bump_stops {
            if positive[i] {
                k += self.k_stop;
                n += self.k_stop * self.bump_m;
            } else if positive[i + 1] {
                k += self.k_stop;
                n -= self.k_stop * self.rebound_m;
            }
        }
        Some(Affine { k, c, n })
    }

    fn switching_affine(&self, opts: NonlinearOptions, _n0: f64, out: &mut [AffineSwitch]) {
        let constant = |gamma| AffineSwitch {
            alpha: 0.0,
            beta: 0.0,
            gamma,
        };
        let mut k = 0;
        if self.asymmetric() {
            out[k] = if opts.asymmetric_damping {
                AffineSwitch {
                    alpha: 0.0,
                    beta: 1.0,
                    gamma: 0.0,
                }
            } else {
                constant(1.0)
            };
            k += 1;
        }
        if self.has_stops() {
            if opts.bump_stops {
                out[k] = AffineSwitch {
                    alpha: -1.0,
                    beta: 0.0,
                    gamma: -self.bump_m,
                };
                out[k + 1] = AffineSwitch {
                    alpha: 1.0,
                    beta: 0.0,
                    gamma: -self.rebound_m,
                };
            } else {
                out[k] = constant(-1.0);
                out[k + 1] = constant(-1.0);
            }
        }
    }
}
