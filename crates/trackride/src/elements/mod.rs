//! The elements of the model, one file per element type: the suspension unit
//! ([`suspension`]), the ground contact ([`ground`]: track pad and parallel
//! track-tension spring), the seat mount ([`seat`]) and the belt span
//! ([`belt`]).
//!
//! Every element acts on its relative coordinate
//! `δ = Σ_j a_j q_j + b r_s` (positive δ = the element is stretched) with at
//! most [`MAX_COUPLINGS`] DOF couplings (an invariant checked when it is
//! built). An element file owns its parameters, its couplings, its linear
//! stiffness and damping (assembly: `K += k a aᵀ`, `C += c a aᵀ`,
//! `K_r[:, s] -= k b a`, `C_r[:, s] -= c b a`), its nonlinear force law and
//! switching functions (a [`ForceLaw`] implementor: [`SuspensionLaw`],
//! [`ContactLaw`], or the [`LinearLaw`] of the seat mount and belt spans)
//! and its named outputs. [`Element`] is the enum over the element types and
//! [`ElementLaw`] over their laws (static dispatch); the time simulation's
//! force loop runs one loop per law type, so it has no dispatch at all.
//!
//! Spring characteristics other than the linear rate (a suspension unit's
//! [`SpringLaw`]) are registered once in the `spring_characteristics!`
//! invocation below, each in its own file implementing [`SpringCharacteristic`].

pub mod belt;
pub mod ground;
pub mod seat;
pub mod suspension;

pub use belt::BeltSpan;
pub use ground::{ContactLaw, GroundContact};
pub use seat::SeatMount;
pub use suspension::{Stops, Suspension, SuspensionLaw};

use serde::Serialize;

pub use crate::dof::Dof;
use crate::linalg::Matrix;

/// Most DOF couplings of any element: a suspension couples hull bounce,
/// pitch, roll and its wheel.
pub const MAX_COUPLINGS: usize = 4;

/// Which nonlinearities the time simulation's force model applies.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct NonlinearOptions {
    /// Dampers use the compression rate when compressing and the rebound rate when extending.
    pub asymmetric_damping: bool,
    /// The ground contact (pad plus parallel track tension) cannot pull: the wheel lifts off.
    pub lift_off: bool,
    /// A stiff stop acts beyond the suspension travel limits.
    pub bump_stops: bool,
}

impl NonlinearOptions {
    /// Every nonlinearity off: forces equal the linear model's.
    pub const NONE: Self = Self {
        asymmetric_damping: false,
        lift_off: false,
        bump_stops: false,
    };
    /// Every nonlinearity on.
    pub const ALL: Self = Self {
        asymmetric_damping: true,
        lift_off: true,
        bump_stops: true,
    };

    /// Whether any nonlinearity is on.
    pub fn any(self) -> bool {
        self.asymmetric_damping || self.lift_off || self.bump_stops
    }
}

/// The DOF couplings `(dof, a_j)` of an element, at most [`MAX_COUPLINGS`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Couplings {
    len: usize,
    pairs: [(Dof, f64); MAX_COUPLINGS],
}

impl Couplings {
    /// The couplings `pairs`, in order.
    ///
    /// # Panics
    /// When there are more than [`MAX_COUPLINGS`]: every element type is built
    /// with at most that many, and the packed force loop relies on it.
    pub fn new(pairs: &[(Dof, f64)]) -> Self {
        assert!(
            pairs.len() <= MAX_COUPLINGS,
            "an element has {} DOF couplings, more than {MAX_COUPLINGS}",
            pairs.len()
        );
        let mut out = [(Dof::HULL_BOUNCE, 0.0); MAX_COUPLINGS];
        out[..pairs.len()].copy_from_slice(pairs);
        Self {
            len: pairs.len(),
            pairs: out,
        }
    }

    /// The pairs, in order.
    pub fn as_slice(&self) -> &[(Dof, f64)] {
        &self.pairs[..self.len]
    }

    /// Number of couplings.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether there is none.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Padded to [`MAX_COUPLINGS`] with coefficient 0 on index 0: `(indices, a)`.
    pub fn padded(&self) -> ([usize; MAX_COUPLINGS], [f64; MAX_COUPLINGS]) {
        let mut j = [0; MAX_COUPLINGS];
        let mut a = [0.0; MAX_COUPLINGS];
        for (k, &(dof, coef)) in self.as_slice().iter().enumerate() {
            j[k] = dof.index();
            a[k] = coef;
        }
        (j, a)
    }
}

/// Coupling of the hull point (x, y) scaled by `w`: `w (Z_h + x θ + y φ)`.
pub(crate) fn hull_point(x_m: f64, y_m: f64, w: f64) -> [(Dof, f64); 3] {
    [
        (Dof::HULL_BOUNCE, w),
        (Dof::HULL_PITCH, w * x_m),
        (Dof::HULL_ROLL, w * y_m),
    ]
}

/// One part of an element's force law, for messages and time scales.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Law {
    /// The spring rate k.
    Spring,
    /// The damping rate c.
    Damper,
    /// The bump stop (compression beyond the bump travel).
    BumpStop,
    /// The rebound stop (extension beyond the rebound travel).
    ReboundStop,
    /// Switching of the damper between its compression and rebound rates.
    DamperDirection,
    /// Switching of the ground contact between contact and lift-off.
    LiftOff,
}

impl Law {
    /// The part as a word: `spring`, `damper`, `bump stop`, ….
    pub fn word(self) -> &'static str {
        match self {
            Law::Spring => "spring",
            Law::Damper => "damper",
            Law::BumpStop => "bump stop",
            Law::ReboundStop => "rebound stop",
            Law::DamperDirection => "damper direction switch",
            Law::LiftOff => "lift-off",
        }
    }
}

/// A switching function of an element (a sign change marks a change of its
/// force law; see [`ForceLaw::switching`]).
pub type Switch = Law;

/// The stiffness and damping an element's law applies in one state (see
/// [`ForceLaw::acting`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Acting {
    /// Stiffness acting, N/m (the local `dN/dδ`, stops included).
    pub k_n_per_m: f64,
    /// Damping acting, N·s/m.
    pub c_n_s_per_m: f64,
    /// The stop that is engaged, if one is.
    pub stop: Option<Law>,
}

/// An element's law frozen in one regime (each switching function keeping
/// its sign): `N = k δ + c δ̇ + n`, the piecewise-affine form the exact
/// regime solver steps (`crate::sim::regime`).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Affine {
    /// Stiffness, N/m.
    pub k: f64,
    /// Damping, N·s/m.
    pub c: f64,
    /// Constant part, N.
    pub n: f64,
}

/// A switching function as an affine function of the element's stretch and
/// rate: `g = α δ + β δ̇ + γ`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct AffineSwitch {
    /// Coefficient of δ.
    pub alpha: f64,
    /// Coefficient of δ̇.
    pub beta: f64,
    /// Constant.
    pub gamma: f64,
}

impl AffineSwitch {
    /// `α δ + β δ̇ + γ`.
    pub fn at(&self, d: f64, dd: f64) -> f64 {
        self.alpha * d + self.beta * dd + self.gamma
    }
}

/// The force law of one element type in the time simulation, written in the
/// element's own file: the dynamic tension `N(δ, δ̇)` (a deviation from the
/// static tension `N₀`), its linear part (the values in K and C), and the
/// switching functions whose sign changes mark a change of law (for event
/// location). Implementors are small `Copy` structs of plain numbers, so the
/// time simulation's force loop, one loop per law type, has no dispatch.
pub trait ForceLaw: Copy + std::fmt::Debug {
    /// The linear stiffness and damping `(k N/m, c N·s/m)`: the values in K
    /// and C, and the law when every nonlinearity is off.
    fn linear(&self) -> (f64, f64);

    /// Dynamic tension N at stretch `d` (m) and rate `dd` (m/s) under the
    /// laws `opts` turns on, with static tension `n0` (N). With
    /// [`NonlinearOptions::NONE`] it is `k d + c δ̇` for a linear spring.
    fn tension(&self, opts: NonlinearOptions, d: f64, dd: f64, n0: f64) -> f64;

    /// The switching functions of the law, in the order
    /// [`ForceLaw::switching`] writes them.
    fn switches(&self) -> impl Iterator<Item = Switch>;

    /// Number of switching functions.
    fn n_switches(&self) -> usize {
        self.switches().count()
    }

    /// Write the switching functions at `(d, dd)` to `out` (length
    /// [`ForceLaw::n_switches`]); a switch whose nonlinearity `opts` turns
    /// off stays at a constant sign.
    fn switching(&self, opts: NonlinearOptions, d: f64, dd: f64, n0: f64, out: &mut [f64]);

    /// Stiffness and damping that act all the time: springs, dampers at the
    /// larger of their rates, contacts in contact (no stop).
    fn nominal(&self) -> (f64, f64);

    /// Stiffness and damping acting at `(d, dd)` under `opts`: a lifted
    /// contact has none, a damper its current direction's rate, a nonlinear
    /// spring its local stiffness, an engaged stop adds its stiffness.
    fn acting(&self, opts: NonlinearOptions, d: f64, dd: f64, n0: f64) -> Acting;

    /// The law in the regime where switching function `i` of this law is
    /// positive exactly when `positive[i]` (length
    /// [`ForceLaw::n_switches`]), as [`ForceLaw::tension`] gives it there:
    /// `N = k δ + c δ̇ + n`. `None` when the law is not affine between its
    /// switches (a nonlinear spring curve under `opts`).
    fn regime(&self, opts: NonlinearOptions, n0: f64, positive: &[bool]) -> Option<Affine>;

    /// The switching functions of [`ForceLaw::switching`] as affine
    /// functions of `(δ, δ̇)`, written to `out` (length
    /// [`ForceLaw::n_switches`]); every law's switching functions are affine.
    fn switching_affine(&self, opts: NonlinearOptions, n0: f64, out: &mut [AffineSwitch]);
}

/// The law of a linear spring–damper in every model (the seat mount, a belt
/// span): `N = k δ + c δ̇`, no switching.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinearLaw {
    /// Stiffness k, N/m.
    pub k: f64,
    /// Damping c, N·s/m.
    pub c: f64,
}

impl ForceLaw for LinearLaw {
    fn linear(&self) -> (f64, f64) {
        (self.k, self.c)
    }

    #[inline(always)]
    fn tension(&self, _opts: NonlinearOptions, d: f64, dd: f64, _n0: f64) -> f64 {
        self.k * d + self.c * dd
    }

    fn switches(&self) -> impl Iterator<Item = Switch> {
        std::iter::empty()
    }

    fn n_switches(&self) -> usize {
        0
    }

    fn switching(&self, _: NonlinearOptions, _: f64, _: f64, _: f64, out: &mut [f64]) {
        debug_assert!(out.is_empty());
    }

    fn nominal(&self) -> (f64, f64) {
        (self.k, self.c)
    }

    fn acting(&self, _: NonlinearOptions, _: f64, _: f64, _: f64) -> Acting {
        Acting {
            k_n_per_m: self.k,
            c_n_s_per_m: self.c,
            stop: None,
        }
    }

    fn regime(&self, _: NonlinearOptions, _: f64, _: &[bool]) -> Option<Affine> {
        Some(Affine {
            k: self.k,
            c: self.c,
            n: 0.0,
        })
    }

    fn switching_affine(&self, _: NonlinearOptions, _: f64, out: &mut [AffineSwitch]) {
        debug_assert!(out.is_empty());
    }
}

/// The force law of any element: the law of its type (static dispatch).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ElementLaw {
    /// A linear spring–damper (seat mount, belt span).
    Linear(LinearLaw),
    /// A suspension unit: spring curve, asymmetric damper, stops.
    Suspension(SuspensionLaw),
    /// A ground contact: linear, but it cannot pull (lift-off).
    Contact(ContactLaw),
}

/// `ElementLaw::$method(args)` forwarded to the law of the variant.
macro_rules! each_law {
    ($self:ident, $l:ident => $e:expr) => {
        match $self {
            ElementLaw::Linear($l) => $e,
            ElementLaw::Suspension($l) => $e,
            ElementLaw::Contact($l) => $e,
        }
    };
}

impl ForceLaw for ElementLaw {
    fn linear(&self) -> (f64, f64) {
        each_law!(self, l => l.linear())
    }

    fn tension(&self, opts: NonlinearOptions, d: f64, dd: f64, n0: f64) -> f64 {
        each_law!(self, l => l.tension(opts, d, dd, n0))
    }

    fn switches(&self) -> impl Iterator<Item = Switch> {
        let mut out = [Law::Spring; 4];
        let mut n = 0;
        each_law!(self, l => {
            for s in l.switches() {
                out[n] = s;
                n += 1;
            }
        });
        out.into_iter().take(n)
    }

    fn n_switches(&self) -> usize {
        each_law!(self, l => l.n_switches())
    }

    fn switching(&self, opts: NonlinearOptions, d: f64, dd: f64, n0: f64, out: &mut [f64]) {
        each_law!(self, l => l.switching(opts, d, dd, n0, out))
    }

    fn nominal(&self) -> (f64, f64) {
        each_law!(self, l => l.nominal())
    }

    fn acting(&self, opts: NonlinearOptions, d: f64, dd: f64, n0: f64) -> Acting {
        each_law!(self, l => l.acting(opts, d, dd, n0))
    }

    fn regime(&self, opts: NonlinearOptions, n0: f64, positive: &[bool]) -> Option<Affine> {
        each_law!(self, l => l.regime(opts, n0, positive))
    }

    fn switching_affine(&self, opts: NonlinearOptions, n0: f64, out: &mut [AffineSwitch]) {
        each_law!(self, l => l.switching_affine(opts, n0, out))
    }
}

/// A spring characteristic other than the linear rate, for the suspension
/// unit: one file per type, registered in the `spring_characteristics!`
/// invocation of this module.
pub trait SpringCharacteristic {
    /// The compact form the time simulation evaluates.
    type Curve: SpringCurveLaw;
    /// Tangent rate at the static position, N/m (the linear model's k).
    fn tangent_rate_n_per_m(&self) -> f64;
    /// The compact curve.
    fn curve(&self) -> Self::Curve;
    /// Parameters to list (`trackride params`), with their units and sources.
    fn parameters(&self) -> Vec<SpringParameter>;
    /// A warning when the unit does not suit the static load `static_load_n`
    /// (N, compression positive) the station carries.
    fn static_load_warning(&self, static_load_n: f64) -> Option<String>;
}

/// A spring curve as the time simulation evaluates it.
pub trait SpringCurveLaw: Copy + std::fmt::Debug + PartialEq {
    /// Dynamic tension at stretch `d` from the static position, N (δ < 0 is
    /// compression).
    fn tension_n(&self, d: f64) -> f64;
    /// Local stiffness `dN/dδ` at `d`, N/m.
    fn stiffness_n_per_m(&self, d: f64) -> f64;
}

/// One listed parameter of a spring characteristic.
#[derive(Clone, Debug, PartialEq)]
pub struct SpringParameter {
    /// Name relative to the spring (`hydropneumatic.piston_area_m2`).
    pub name: String,
    /// Value in `unit`.
    pub value: f64,
    /// Unit.
    pub unit: &'static str,
    /// Provenance or how it was derived.
    pub source: Option<String>,
}

/// Registers the spring characteristics: each `Variant(module::Type)` adds
/// the file `module.rs`, a variant of [`SpringLaw`] and of [`SpringCurve`],
/// and the dispatch (match) to its [`SpringCharacteristic`] impl.
macro_rules! spring_characteristics {
    ($($variant:ident($module:ident::$ty:ident)),* $(,)?) => {
        $(pub mod $module;)*

        /// The spring characteristic of a suspension unit.
        #[derive(Clone, Debug, PartialEq)]
        pub enum SpringLaw {
            /// A linear spring of the unit's wheel rate.
            Linear,
            $(
                #[doc = concat!("See [`", stringify!($module), "::", stringify!($ty), "`].")]
                $variant($module::$ty),
            )*
        }

        /// [`SpringLaw`] in the compact form the time simulation evaluates.
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub enum SpringCurve {
            /// `N = k δ`.
            Linear,
            $(
                #[doc = concat!("See [`", stringify!($module), "::", stringify!($ty), "`].")]
                $variant(<$module::$ty as SpringCharacteristic>::Curve),
            )*
        }

        impl SpringLaw {
            /// Tangent rate at the static position, N/m; `None` for a
            /// linear spring (its rate is the stated or derived wheel rate).
            pub fn tangent_rate_n_per_m(&self) -> Option<f64> {
                match self {
                    SpringLaw::Linear => None,
                    $(SpringLaw::$variant(s) => Some(s.tangent_rate_n_per_m()),)*
                }
            }

            /// The compact curve for the time simulation.
            pub fn curve(&self) -> SpringCurve {
                match self {
                    SpringLaw::Linear => SpringCurve::Linear,
                    $(SpringLaw::$variant(s) => SpringCurve::$variant(s.curve()),)*
                }
            }

            /// The characteristic's own parameters (none for a linear spring).
            pub fn parameters(&self) -> Vec<SpringParameter> {
                match self {
                    SpringLaw::Linear => Vec::new(),
                    $(SpringLaw::$variant(s) => s.parameters(),)*
                }
            }

            /// A warning when the characteristic does not suit the static
            /// load `static_load_n` (N, compression positive).
            pub fn static_load_warning(&self, static_load_n: f64) -> Option<String> {
                match self {
                    SpringLaw::Linear => {
                        let _ = static_load_n;
                        None
                    }
                    $(SpringLaw::$variant(s) => s.static_load_warning(static_load_n),)*
                }
            }
        }

        impl SpringCurve {
            /// Dynamic tension at stretch `d`, N: `k d` for a linear spring
            /// of rate `k`.
            #[inline(always)]
            pub fn tension_n(&self, k: f64, d: f64) -> f64 {
                match self {
                    SpringCurve::Linear => k * d,
                    $(SpringCurve::$variant(c) => c.tension_n(d),)*
                }
            }

            /// Local stiffness at `d`, N/m.
            pub fn stiffness_n_per_m(&self, k: f64, d: f64) -> f64 {
                match self {
                    SpringCurve::Linear => {
                        let _ = d;
                        k
                    }
                    $(SpringCurve::$variant(c) => c.stiffness_n_per_m(d),)*
                }
            }

            /// Whether the curve is `k δ`.
            pub fn is_linear(&self) -> bool {
                matches!(self, SpringCurve::Linear)
            }
        }
    };
}

spring_characteristics! { Hydropneumatic(hydropneumatic::Hydropneumatic) }

/// An element of the model.
#[derive(Clone, Debug, PartialEq)]
pub enum Element {
    /// Suspension unit between the hull and a wheel.
    Suspension(Suspension),
    /// Ground contact between a wheel and the road.
    Ground(GroundContact),
    /// Seat spring and damper between the hull and the seat mass.
    Seat(SeatMount),
    /// Belt span under tension.
    Belt(BeltSpan),
}

/// The matrices an element feeds (rows: DOFs; columns of `K_r`, `C_r`: stations).
#[allow(non_snake_case)]
pub(crate) struct LinearMatrices<'a> {
    pub K: &'a mut Matrix,
    pub C: &'a mut Matrix,
    pub K_r: &'a mut Matrix,
    pub C_r: &'a mut Matrix,
}

impl Element {
    /// Display label (`suspension L1`, `ground R3`, `belt left L2–L3`, `seat`).
    pub fn label(&self) -> &str {
        match self {
            Element::Suspension(e) => &e.label,
            Element::Ground(e) => &e.label,
            Element::Seat(e) => &e.label,
            Element::Belt(e) => &e.label,
        }
    }

    /// Coupling coefficients `(dof, a_j)` of δ.
    pub fn couplings(&self) -> &Couplings {
        match self {
            Element::Suspension(e) => &e.couplings,
            Element::Ground(e) => &e.couplings,
            Element::Seat(e) => &e.couplings,
            Element::Belt(e) => &e.couplings,
        }
    }

    /// Road input `(station, b)` of δ, if the element touches the road.
    pub fn road(&self) -> Option<(usize, f64)> {
        match self {
            Element::Ground(e) => Some(e.road()),
            Element::Suspension(_) | Element::Seat(_) | Element::Belt(_) => None,
        }
    }

    /// The station the element belongs to (suspension, ground contact).
    pub fn station(&self) -> Option<usize> {
        match self {
            Element::Suspension(e) => Some(e.station),
            Element::Ground(e) => Some(e.station),
            Element::Seat(_) | Element::Belt(_) => None,
        }
    }

    /// Linear stiffness k, N/m (the whole of it: pad plus track tension for
    /// a ground contact).
    pub fn stiffness_n_per_m(&self) -> f64 {
        self.linear_parts().fold(0.0, |s, (k, _)| s + k)
    }

    /// Linear damping c, N·s/m.
    pub fn damping_n_s_per_m(&self) -> f64 {
        self.linear_parts().fold(0.0, |s, (_, c)| s + c)
    }

    /// The parallel linear spring–dampers `(k N/m, c N·s/m)` that make the
    /// element (one, or pad and track tension of a ground contact), in the
    /// order assembly adds them.
    pub fn linear_parts(&self) -> impl Iterator<Item = (f64, f64)> {
        let (first, second) = match self {
            Element::Suspension(e) => ((e.k_n_per_m, e.c_linear_n_s_per_m), None),
            Element::Ground(e) => e.parts(),
            Element::Seat(e) => ((e.k_n_per_m, e.c_n_s_per_m), None),
            Element::Belt(e) => ((e.k_n_per_m(), 0.0), None),
        };
        std::iter::once(first).chain(second)
    }

    /// Relative coordinate δ for DOF values `q` and road inputs `r` (m).
    pub fn stretch(&self, q: &[f64], r: &[f64]) -> f64 {
        let mut d = 0.0;
        for &(j, a) in self.couplings().as_slice() {
            d += a * q[j.index()];
        }
        if let Some((s, b)) = self.road() {
            d += b * r[s];
        }
        d
    }

    /// Static tension `N₀ = Σ k δ₀` at the static displacement `q0`, N
    /// (summed over the element's parallel parts).
    pub fn static_tension_n(&self, q0: &[f64]) -> f64 {
        let r0 = vec![0.0; self.road().map_or(0, |(s, _)| s + 1)];
        let d = self.stretch(q0, &r0);
        let mut parts = self.linear_parts();
        let (k, _) = parts.next().expect("an element has a part");
        let mut n0 = k * d;
        for (k, _) in parts {
            n0 += k * d;
        }
        n0
    }

    /// The force law of the element in the time simulation.
    pub fn force_law(&self) -> ElementLaw {
        match self {
            Element::Suspension(e) => ElementLaw::Suspension(e.force_law()),
            Element::Ground(e) => ElementLaw::Contact(e.force_law()),
            Element::Seat(e) => ElementLaw::Linear(e.force_law()),
            Element::Belt(e) => ElementLaw::Linear(e.force_law()),
        }
    }

    /// Part `law` of the element as the user knows it: `seat damper`, `bump
    /// stop of station L3`, `lift-off of station R1`.
    pub fn describe(&self, law: Law) -> String {
        match self {
            Element::Suspension(e) => e.describe(law),
            Element::Ground(e) => e.describe(law),
            Element::Seat(_) => format!("seat {}", law.word()),
            Element::Belt(e) => format!("{} {}", e.label, law.word()),
        }
    }

    /// Add the element's linear stiffness and damping:
    /// `K += k a aᵀ`, `C += c a aᵀ`, `K_r[:, s] −= k b a`, `C_r[:, s] −= c b a`.
    pub(crate) fn assemble_into(&self, m: &mut LinearMatrices<'_>) {
        let cpl = self.couplings().as_slice();
        for (k, c) in self.linear_parts() {
            for &(i, ai) in cpl {
                let i = i.index();
                for &(j, aj) in cpl {
                    let j = j.index();
                    m.K[(i, j)] += k * ai * aj;
                    m.C[(i, j)] += c * ai * aj;
                }
                if let Some((s, b)) = self.road() {
                    m.K_r[(i, s)] -= k * b * ai;
                    m.C_r[(i, s)] -= c * b * ai;
                }
            }
        }
    }
}
