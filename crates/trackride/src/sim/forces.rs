//! Element forces for the time simulation, linear or with the nonlinear
//! laws of MODEL.md §2 (asymmetric dampers, unilateral ground contact with
//! the static preload, bump stops at the travel limits).
//!
//! All quantities are deviations from static equilibrium except where a name
//! says "total". Element tension convention as in [`crate::model::Element`]:
//! `N = k δ + c δ̇`, generalized force on DOF j is `−a_j N`.

use crate::model::{ElementKind, Model};
use crate::statics::StaticSolution;
use crate::vehicle::Vehicle;
use serde::Serialize;

/// Which nonlinearities the force model applies.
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

/// Positions and velocities of the DOFs and the road at one instant.
#[derive(Clone, Copy, Debug)]
pub struct Kinematics<'a> {
    /// DOF displacements from static equilibrium (m, rad).
    pub q: &'a [f64],
    /// DOF velocities (m/s, rad/s).
    pub qd: &'a [f64],
    /// Road heights under the stations, m.
    pub r: &'a [f64],
    /// Road vertical velocities, m/s.
    pub rd: &'a [f64],
}

/// Travel limits of a suspension element.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Stop {
    bump_m: f64,
    rebound_m: f64,
    stiffness_n_per_m: f64,
}

/// One element compiled for fast evaluation.
#[derive(Clone, Debug)]
pub(crate) struct ForceElement {
    /// Range of this element's `(dof, a_j)` pairs in [`ForceModel::couplings`].
    pub span: (usize, usize),
    pub road: Option<(usize, f64)>,
    pub k: f64,
    /// Linear damping (the value in C).
    pub c: f64,
    /// Compression / rebound wheel rates for asymmetric damping (suspension only).
    pub c_comp: f64,
    pub c_reb: f64,
    pub stop: Option<Stop>,
    /// Ground contact that may lift off.
    pub unilateral: bool,
    /// Static tension N₀ (negative = compressed), N.
    pub n0: f64,
    /// Inverse effective mass `w = Σ_j a_j² / m_j`, 1/kg (1/(kg m²) terms
    /// times the lever arms squared): `k w` and `c w` are the squared
    /// frequency and the rate of the element's own motion (see
    /// [`ForceModel::fastest_law`]).
    pub inv_mass_eff: f64,
    /// How the user knows it: `seat`, `station L3`, `belt left L2–L3`.
    pub what: ElementWhat,
}

/// Which part of the vehicle an element is, for messages.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum ElementWhat {
    /// The seat spring and damper.
    Seat,
    /// The suspension (torsion bar, damper, stops) of the named station.
    Suspension(String),
    /// The ground contact (pad and parallel track tension) of the named station.
    Contact(String),
    /// A belt span, with the model's label.
    Belt(String),
}

/// One force law of an element, for messages and time scales.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Law {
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

impl ElementWhat {
    /// The element's `law` as a phrase: `seat damper`, `bump stop of station
    /// L3`, `lift-off of station R1`.
    pub fn describe(&self, law: Law) -> String {
        let part = match law {
            Law::Spring => "spring",
            Law::Damper => "damper",
            Law::BumpStop => "bump stop",
            Law::ReboundStop => "rebound stop",
            Law::DamperDirection => "damper direction switch",
            Law::LiftOff => "lift-off",
        };
        match self {
            ElementWhat::Seat => format!("seat {part}"),
            ElementWhat::Suspension(st) => match law {
                Law::Spring => format!("suspension spring of station {st}"),
                _ => format!("{part} of station {st}"),
            },
            ElementWhat::Contact(st) => match law {
                Law::Spring => {
                    format!("ground contact stiffness (pad and track tension) of station {st}")
                }
                Law::Damper => format!("ground contact damping of station {st}"),
                Law::LiftOff => format!("ground contact of station {st}"),
                _ => format!("{part} of station {st}"),
            },
            ElementWhat::Belt(label) => format!("{label} {part}"),
        }
    }
}

/// Fastest rate of the one-DOF motion `ẍ + λ ẋ + ω² x = 0` with `λ = c w`,
/// `ω² = k w` (`w` the inverse effective mass, 1/kg): the largest root
/// magnitude `|s|` of `s² + λ s + ω² = 0`, 1/s. Overdamped (`λ ≥ 2ω`) it is
/// `(λ + √(λ² − 4ω²)) / 2 ≈ λ`; underdamped it is `ω`.
pub(crate) fn fastest_rate(k: f64, c: f64, w: f64) -> f64 {
    let lambda = (c * w).max(0.0);
    let omega2 = (k * w).max(0.0);
    let disc = lambda * lambda - 4.0 * omega2;
    if disc >= 0.0 {
        0.5 * (lambda + disc.sqrt())
    } else {
        omega2.sqrt()
    }
}

/// An element padded to exactly [`PACKED_COUPLINGS`] couplings and one road
/// term (padding: coefficient 0 on index 0), with its laws as plain numbers
/// (no stop: limits at infinity and zero stiffness), for a branch-light loop.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Packed {
    j: [usize; PACKED_COUPLINGS],
    a: [f64; PACKED_COUPLINGS],
    s: usize,
    b: f64,
    k: f64,
    c: f64,
    c_comp: f64,
    c_reb: f64,
    bump_m: f64,
    rebound_m: f64,
    k_stop: f64,
    n0: f64,
    unilateral: bool,
}

/// [`ForceModel::eval`] compiled for several instruction sets, dispatched at
/// run time.
#[multiversion::multiversion(targets(
    "x86_64+avx512f+avx2+fma",
    "x86_64+avx2+fma",
    "aarch64+neon"
))]
fn eval_dispatch(
    fm: &ForceModel,
    opts: NonlinearOptions,
    s: Kinematics,
    tension: &mut [f64],
    qdd: &mut [f64],
) {
    fm.eval_body(opts, s, tension, qdd);
}

/// Couplings of a [`Packed`] element: a suspension couples hull bounce,
/// pitch, roll and its wheel.
pub(crate) const PACKED_COUPLINGS: usize = 4;

/// The vehicle's elements ready for the time simulation.
#[derive(Clone, Debug)]
pub struct ForceModel {
    pub(crate) elements: Vec<ForceElement>,
    /// Every element's coupling `(dof, a_j)` pairs, element after element,
    /// in one array (one cache stream instead of a heap block per element).
    pub(crate) couplings: Vec<(usize, f64)>,
    pub(crate) inv_mass: Vec<f64>,
    /// Index into `elements` of the suspension of each station.
    pub(crate) suspension_of: Vec<usize>,
    /// Index into `elements` of the ground contact of each station.
    pub(crate) contact_of: Vec<usize>,
    /// The elements packed, when every one has at most
    /// [`PACKED_COUPLINGS`] couplings (belt spans may have more).
    pub(crate) packed: Option<Vec<Packed>>,
    /// Number of switching functions per element (for event location).
    pub(crate) switch_offsets: Vec<usize>,
    pub(crate) n_switch: usize,
}

impl ForceModel {
    /// Compile the model's elements. Pad and parallel track-tension springs of a
    /// station are merged into one ground contact; static tensions come from
    /// `statics` (the equilibrium the motion is measured from).
    pub fn new(vehicle: &Vehicle, model: &Model, statics: &StaticSolution) -> Self {
        let r0 = vec![0.0; model.n_stations()];
        let n_st = model.n_stations();
        let mut elements: Vec<ForceElement> = Vec::new();
        let mut couplings: Vec<(usize, f64)> = Vec::new();
        let mut suspension_of = vec![usize::MAX; n_st];
        let mut contact_of = vec![usize::MAX; n_st];
        let inv_mass: Vec<f64> = model.mass_diag.iter().map(|m| 1.0 / m).collect();
        for e in &model.elements {
            let n0 = e.stiffness_n_per_m * e.stretch(&statics.q, &r0);
            match e.kind {
                ElementKind::TrackTension { station } | ElementKind::Ground { station }
                    if contact_of[station] != usize::MAX =>
                {
                    let g = &mut elements[contact_of[station]];
                    debug_assert_eq!(&couplings[g.span.0..g.span.1], &e.coupling[..]);
                    g.k += e.stiffness_n_per_m;
                    g.c += e.damping_n_s_per_m;
                    g.n0 += n0;
                    continue;
                }
                _ => {}
            }
            let start = couplings.len();
            couplings.extend_from_slice(&e.coupling);
            let station_name = |i: usize| vehicle.stations[i].name.clone();
            let what = match &e.kind {
                ElementKind::Seat => ElementWhat::Seat,
                ElementKind::Suspension { station } => {
                    ElementWhat::Suspension(station_name(*station))
                }
                ElementKind::Ground { station } | ElementKind::TrackTension { station } => {
                    ElementWhat::Contact(station_name(*station))
                }
                ElementKind::BeltSpan { .. } => ElementWhat::Belt(e.label.clone()),
            };
            let mut fe = ForceElement {
                inv_mass_eff: e.coupling.iter().map(|&(j, a)| a * a * inv_mass[j]).sum(),
                what,
                span: (start, couplings.len()),
                road: e.road,
                k: e.stiffness_n_per_m,
                c: e.damping_n_s_per_m,
                c_comp: e.damping_n_s_per_m,
                c_reb: e.damping_n_s_per_m,
                stop: None,
                unilateral: false,
                n0,
            };
            match e.kind {
                ElementKind::Suspension { station } => {
                    let st = &vehicle.stations[station];
                    if let Some(d) = &st.damper {
                        fe.c_comp = d.compression_n_s_per_m.value;
                        fe.c_reb = d.rebound_n_s_per_m.value;
                    }
                    fe.stop = st.travel.as_ref().map(|t| Stop {
                        bump_m: t.bump_m.value,
                        rebound_m: t.rebound_m.value,
                        stiffness_n_per_m: t.stop_stiffness_n_per_m.value,
                    });
                    suspension_of[station] = elements.len();
                }
                ElementKind::Ground { station } | ElementKind::TrackTension { station } => {
                    fe.unilateral = true;
                    contact_of[station] = elements.len();
                }
                ElementKind::BeltSpan { .. } | ElementKind::Seat => {}
            }
            elements.push(fe);
        }
        let mut switch_offsets = Vec::with_capacity(elements.len() + 1);
        let mut n_switch = 0;
        for e in &elements {
            switch_offsets.push(n_switch);
            n_switch += usize::from(e.unilateral)
                + usize::from(e.c_comp != e.c_reb)
                + 2 * usize::from(e.stop.is_some());
        }
        switch_offsets.push(n_switch);
        let packed = elements
            .iter()
            .map(|e| {
                let cpl = &couplings[e.span.0..e.span.1];
                if cpl.len() > PACKED_COUPLINGS {
                    return None;
                }
                let mut j = [0; PACKED_COUPLINGS];
                let mut a = [0.0; PACKED_COUPLINGS];
                for (k, &(dof, coef)) in cpl.iter().enumerate() {
                    j[k] = dof;
                    a[k] = coef;
                }
                let (s, b) = e.road.unwrap_or((0, 0.0));
                let (bump_m, rebound_m, k_stop) =
                    e.stop.map_or((f64::INFINITY, f64::INFINITY, 0.0), |st| {
                        (st.bump_m, st.rebound_m, st.stiffness_n_per_m)
                    });
                Some(Packed {
                    j,
                    a,
                    s,
                    b,
                    k: e.k,
                    c: e.c,
                    c_comp: e.c_comp,
                    c_reb: e.c_reb,
                    bump_m,
                    rebound_m,
                    k_stop,
                    n0: e.n0,
                    unilateral: e.unilateral,
                })
            })
            .collect::<Option<Vec<_>>>();
        Self {
            packed,
            elements,
            couplings,
            inv_mass,
            suspension_of,
            contact_of,
            switch_offsets,
            n_switch,
        }
    }

    /// Number of DOFs.
    pub fn n_dofs(&self) -> usize {
        self.inv_mass.len()
    }

    /// The `(dof, a_j)` coupling pairs of element `e`.
    #[inline]
    pub(crate) fn coupling(&self, e: &ForceElement) -> &[(usize, f64)] {
        &self.couplings[e.span.0..e.span.1]
    }

    /// Element stretch and its rate `(δ, δ̇)`.
    #[inline(always)]
    fn stretch(
        &self,
        e: &ForceElement,
        q: &[f64],
        qd: &[f64],
        r: &[f64],
        rd: &[f64],
    ) -> (f64, f64) {
        let mut d = 0.0;
        let mut dd = 0.0;
        for &(j, a) in self.coupling(e) {
            d += a * q[j];
            dd += a * qd[j];
        }
        if let Some((s, b)) = e.road {
            d += b * r[s];
            dd += b * rd[s];
        }
        (d, dd)
    }

    /// Dynamic tension of every element, N (`tension[i]`), and the
    /// accelerations `qdd = M⁻¹ F(q, q̇, r, ṙ)`, m/s² and rad/s²: element by
    /// element, `N = k δ + c δ̇` (or the nonlinear law `opts` turns on) and
    /// `F_j −= a_j N` over its coupling.
    pub fn eval(
        &self,
        opts: NonlinearOptions,
        s: Kinematics,
        tension: &mut [f64],
        qdd: &mut [f64],
    ) {
        eval_dispatch(self, opts, s, tension, qdd);
    }

    /// [`ForceModel::eval`]'s body, compiled per instruction set by
    /// [`eval_dispatch`] (fused multiply-adds where the machine has them).
    #[inline(always)]
    fn eval_body(
        &self,
        opts: NonlinearOptions,
        s: Kinematics,
        tension: &mut [f64],
        qdd: &mut [f64],
    ) {
        let Kinematics { q, qd, r, rd } = s;
        // Cut the DOF slices to one length, and the road slices to another, so
        // that one bounds check per coupling covers q, q̇ and q̈ alike.
        let n = qdd.len();
        let (q, qd) = (&q[..n], &qd[..n]);
        let rd = &rd[..r.len()];
        let tension = &mut tension[..self.elements.len()];
        qdd.fill(0.0);
        let nonlinear = opts.any();
        if let Some(packed) = &self.packed {
            let r = &r[..rd.len()];
            for (p, t) in packed.iter().zip(tension.iter_mut()) {
                let mut d = 0.0;
                let mut dd = 0.0;
                for k in 0..PACKED_COUPLINGS {
                    d += p.a[k] * q[p.j[k]];
                    dd += p.a[k] * qd[p.j[k]];
                }
                d += p.b * r[p.s];
                dd += p.b * rd[p.s];
                let n_now = if nonlinear {
                    Self::packed_tension(opts, p, d, dd)
                } else {
                    p.k * d + p.c * dd
                };
                *t = n_now;
                for k in 0..PACKED_COUPLINGS {
                    qdd[p.j[k]] -= p.a[k] * n_now;
                }
            }
            let inv_mass = &self.inv_mass[..n];
            for (v, w) in qdd.iter_mut().zip(inv_mass) {
                *v *= w;
            }
            return;
        }
        for (e, t) in self.elements.iter().zip(tension.iter_mut()) {
            let (d, dd) = self.stretch(e, q, qd, r, rd);
            let n_now = if nonlinear {
                Self::nonlinear_tension(opts, e, d, dd)
            } else {
                e.k * d + e.c * dd
            };
            *t = n_now;
            for &(j, a) in self.coupling(e) {
                qdd[j] -= a * n_now;
            }
        }
        let inv_mass = &self.inv_mass[..n];
        for (v, w) in qdd.iter_mut().zip(inv_mass) {
            *v *= w;
        }
    }

    /// [`ForceModel::nonlinear_tension`] for a packed element: the same laws
    /// with the stop terms as `k_s max(0, −δ − bump)` and `k_s max(0, δ − rebound)`.
    #[inline(always)]
    fn packed_tension(opts: NonlinearOptions, p: &Packed, d: f64, dd: f64) -> f64 {
        let c = if opts.asymmetric_damping {
            if dd < 0.0 { p.c_comp } else { p.c_reb }
        } else {
            p.c
        };
        let mut n = p.k * d + c * dd;
        if opts.bump_stops {
            let over_bump = -d - p.bump_m;
            let over_rebound = d - p.rebound_m;
            if over_bump > 0.0 {
                n -= p.k_stop * over_bump;
            } else if over_rebound > 0.0 {
                n += p.k_stop * over_rebound;
            }
        }
        if opts.lift_off && p.unilateral && p.n0 + n > 0.0 {
            n = -p.n0;
        }
        n
    }

    /// Tension of element `e` at stretch `d` and rate `dd` under the
    /// nonlinear laws `opts` turns on.
    #[inline(always)]
    fn nonlinear_tension(opts: NonlinearOptions, e: &ForceElement, d: f64, dd: f64) -> f64 {
        let c = if opts.asymmetric_damping {
            // δ = u − z for a suspension: δ̇ < 0 is compression.
            if dd < 0.0 { e.c_comp } else { e.c_reb }
        } else {
            e.c
        };
        let mut n = e.k * d + c * dd;
        if opts.bump_stops {
            if let Some(s) = e.stop {
                let compression = -d;
                if compression > s.bump_m {
                    n -= s.stiffness_n_per_m * (compression - s.bump_m);
                } else if d > s.rebound_m {
                    n += s.stiffness_n_per_m * (d - s.rebound_m);
                }
            }
        }
        if opts.lift_off && e.unilateral && e.n0 + n > 0.0 {
            // The contact cannot pull: total tension is clamped at zero.
            n = -e.n0;
        }
        n
    }

    /// The element law with the fastest time scale, `(element, law, rate
    /// 1/s)`, the rate as [`fastest_rate`] gives it for the law's stiffness
    /// and damping over the element's effective mass (`Σ a_j²/m_j`): an
    /// explicit solver's step cannot much exceed 3.3 / rate (the real-axis
    /// stability limit of Dormand–Prince 5(4)).
    ///
    /// With `state = None`, the laws that act all the time: springs, dampers
    /// at the larger of their compression and rebound rates, contacts in
    /// contact (stops, which act only beyond the travel, are left out). With
    /// a state, the laws acting in it under `opts`: a lifted contact has no
    /// stiffness, a damper its current direction's rate and an engaged stop
    /// adds its stiffness to the spring.
    pub(crate) fn fastest_law(
        &self,
        opts: NonlinearOptions,
        state: Option<Kinematics>,
    ) -> Option<(usize, Law, f64)> {
        let mut best: Option<(usize, Law, f64)> = None;
        let mut consider = |i: usize, law: Law, rate: f64| {
            if rate.is_finite() && best.is_none_or(|b| rate > b.2) {
                best = Some((i, law, rate));
            }
        };
        for (i, e) in self.elements.iter().enumerate() {
            let w = e.inv_mass_eff;
            let (mut k, mut c) = (e.k, e.c_comp.max(e.c_reb).max(e.c));
            let mut stop_law = None;
            if let Some(s) = state {
                let (d, dd) = self.stretch(e, s.q, s.qd, s.r, s.rd);
                if opts.asymmetric_damping {
                    c = if dd < 0.0 { e.c_comp } else { e.c_reb };
                } else {
                    c = e.c;
                }
                if opts.bump_stops {
                    if let Some(st) = e.stop {
                        if -d > st.bump_m {
                            k += st.stiffness_n_per_m;
                            stop_law = Some(Law::BumpStop);
                        } else if d > st.rebound_m {
                            k += st.stiffness_n_per_m;
                            stop_law = Some(Law::ReboundStop);
                        }
                    }
                }
                if opts.lift_off && e.unilateral && e.n0 + e.k * d + e.c * dd > 0.0 {
                    (k, c) = (0.0, 0.0);
                }
            }
            let rate = fastest_rate(k, c, w);
            // Name the law that makes the rate: damping when overdamped, the
            // stiffness (an engaged stop if it is most of it) otherwise.
            let law = if (c * w) * (c * w) >= 4.0 * k * w {
                Law::Damper
            } else {
                match stop_law {
                    Some(l) if k > 2.0 * e.k => l,
                    _ => Law::Spring,
                }
            };
            consider(i, law, rate);
        }
        best
    }

    /// The element and law of switching function `index` (see
    /// [`ForceModel::switching`]).
    pub(crate) fn switch_law(&self, index: usize) -> (usize, Law) {
        let i = self
            .switch_offsets
            .partition_point(|&o| o <= index)
            .saturating_sub(1);
        let e = &self.elements[i];
        let mut k = index - self.switch_offsets[i];
        if e.unilateral {
            if k == 0 {
                return (i, Law::LiftOff);
            }
            k -= 1;
        }
        if e.c_comp != e.c_reb {
            if k == 0 {
                return (i, Law::DamperDirection);
            }
            k -= 1;
        }
        (
            i,
            if k == 0 {
                Law::BumpStop
            } else {
                Law::ReboundStop
            },
        )
    }

    /// Element `i`'s `law` as the user knows it, e.g. `bump stop of station L3`.
    pub(crate) fn describe(&self, i: usize, law: Law) -> String {
        self.elements[i].what.describe(law)
    }

    /// Switching functions whose sign changes mark a change of force law:
    /// contact (would-be total tension), damper direction (δ̇), stop
    /// engagement (compression − bump, extension − rebound).
    pub fn switching(
        &self,
        opts: NonlinearOptions,
        q: &[f64],
        qd: &[f64],
        r: &[f64],
        rd: &[f64],
        out: &mut [f64],
    ) {
        // As in `eval`: one bounds check per coupling.
        let n = q.len();
        let qd = &qd[..n];
        let rd = &rd[..r.len()];
        for (i, e) in self.elements.iter().enumerate() {
            let mut k = self.switch_offsets[i];
            if k == self.switch_offsets[i + 1] {
                continue;
            }
            let (d, dd) = self.stretch(e, q, qd, r, rd);
            if e.unilateral {
                out[k] = if opts.lift_off {
                    e.n0 + e.k * d + e.c * dd
                } else {
                    -1.0
                };
                k += 1;
            }
            if e.c_comp != e.c_reb {
                out[k] = if opts.asymmetric_damping { dd } else { 1.0 };
                k += 1;
            }
            if let Some(s) = e.stop {
                out[k] = if opts.bump_stops { -d - s.bump_m } else { -1.0 };
                out[k + 1] = if opts.bump_stops {
                    d - s.rebound_m
                } else {
                    -1.0
                };
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Model;
    use crate::statics;
    use crate::vehicle::Vehicle;

    fn bmp2() -> ForceModel {
        let v = Vehicle::bmp2();
        let m = Model::from_vehicle(&v);
        let s = statics::solve(&v, &m).unwrap();
        ForceModel::new(&v, &m, &s)
    }

    /// Every switching function maps back to its element, the laws of an
    /// element in the order [`ForceModel::switching`] writes them.
    #[test]
    fn switch_law_inverts_the_switching_layout() {
        let fm = bmp2();
        let mut seen = Vec::new();
        for index in 0..fm.n_switch {
            let (i, law) = fm.switch_law(index);
            assert!(
                (fm.switch_offsets[i]..fm.switch_offsets[i + 1]).contains(&index),
                "{index} → element {i}"
            );
            seen.push((i, law));
        }
        for (i, e) in fm.elements.iter().enumerate() {
            let mut want = Vec::new();
            if e.unilateral {
                want.push(Law::LiftOff);
            }
            if e.c_comp != e.c_reb {
                want.push(Law::DamperDirection);
            }
            if e.stop.is_some() {
                want.extend([Law::BumpStop, Law::ReboundStop]);
            }
            let got: Vec<Law> = seen.iter().filter(|s| s.0 == i).map(|s| s.1).collect();
            assert_eq!(got, want, "element {i} ({:?})", e.what);
        }
        assert_eq!(
            fm.describe(fm.suspension_of[2], Law::BumpStop),
            "bump stop of station L3"
        );
        assert_eq!(
            fm.describe(fm.contact_of[6], Law::LiftOff),
            "ground contact of station R1"
        );
    }

    /// The BMP-II's fastest always-acting law is far slower than the
    /// default largest step could resolve (it is never refused as stiff),
    /// and the rate is that of a one-DOF oscillator.
    #[test]
    fn fastest_law_of_the_bmp2_is_slow_and_fastest_rate_is_the_root() {
        let fm = bmp2();
        let (_, _, rate) = fm.fastest_law(NonlinearOptions::ALL, None).unwrap();
        assert!(rate > 1.0 && rate < 3.3 / 5e-3, "{rate}");
        // Underdamped: ω; overdamped: the larger real root.
        assert_eq!(fastest_rate(100.0, 0.0, 1.0), 10.0);
        let r = fastest_rate(1.0, 10.0, 1.0);
        assert!((r * r - 10.0 * r + 1.0).abs() < 1e-12, "{r}");
    }
}
