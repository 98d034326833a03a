//! Element forces for the time simulation, linear or with the nonlinear
//! laws of docs/model.md §2 (asymmetric dampers, unilateral ground contact with
//! the static preload, bump stops at the travel limits).
//!
//! All quantities are deviations from static equilibrium except where a name
//! says "total". Element tension convention as in [`crate::model::Element`]:
//! `N = k δ + c δ̇`, generalized force on DOF j is `−a_j N`.

use crate::model::Model;
use crate::model::elements::{
    ContactLaw, Element, ElementLaw, ForceLaw, LinearLaw, MAX_COUPLINGS, SuspensionLaw,
};
use crate::statics::StaticSolution;

pub(crate) use crate::model::elements::Law;
pub use crate::model::elements::NonlinearOptions;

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

/// An element padded to exactly `N` couplings and one road term (padding:
/// coefficient 0 on index 0), with its law `L`, its static tension and its
/// index in the model, for a branch-light loop over one element type.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Packed<L, const N: usize> {
    pub j: [usize; N],
    pub a: [f64; N],
    pub s: usize,
    pub b: f64,
    pub law: L,
    /// Static tension N₀ (negative = compressed), N.
    pub n0: f64,
    /// Index of the element in the model (and in a tension buffer).
    pub element: usize,
}

impl<L: ForceLaw, const N: usize> Packed<L, N> {
    /// Element `element` of the model, `e`, with law `law` and static
    /// tension `n0`.
    ///
    /// # Panics
    /// When `e` has more than `N` couplings (each element type is built with
    /// a fixed most).
    fn new(e: &Element, law: L, n0: f64, element: usize) -> Self {
        let cpl = e.couplings().as_slice();
        assert!(
            cpl.len() <= N,
            "{} has {} couplings, its loop takes {N}",
            e.label(),
            cpl.len()
        );
        let mut j = [0; N];
        let mut a = [0.0; N];
        for (k, &(dof, coef)) in cpl.iter().enumerate() {
            j[k] = dof.index();
            a[k] = coef;
        }
        let (s, b) = e.road().unwrap_or((0, 0.0));
        Self {
            j,
            a,
            s,
            b,
            law,
            n0,
            element,
        }
    }

    /// Stretch and rate `(δ, δ̇)` over the padded couplings, with the road
    /// term when `ROAD`.
    #[inline(always)]
    fn stretch<const ROAD: bool>(&self, s: &Sliced<'_>) -> (f64, f64) {
        let mut d = 0.0;
        let mut dd = 0.0;
        for k in 0..N {
            d += self.a[k] * s.q[self.j[k]];
            dd += self.a[k] * s.qd[self.j[k]];
        }
        if ROAD {
            d += self.b * s.r[self.s];
            dd += self.b * s.rd[self.s];
        }
        (d, dd)
    }
}

/// [`Kinematics`] with the DOF slices cut to one length and the road slices
/// to another, so that one bounds check per coupling covers q, q̇ and q̈.
struct Sliced<'a> {
    q: &'a [f64],
    qd: &'a [f64],
    r: &'a [f64],
    rd: &'a [f64],
}

/// One element type's loop: stretch, `N = law(p, δ, δ̇)`, `tension[element]
/// = N`, `q̈_j −= a_j N` over the couplings.
#[inline(always)]
fn run_group<L: ForceLaw, const N: usize, const ROAD: bool>(
    group: &[Packed<L, N>],
    s: &Sliced<'_>,
    tension: &mut [f64],
    qdd: &mut [f64],
    law: impl Fn(&Packed<L, N>, f64, f64) -> f64,
) {
    for p in group {
        let (d, dd) = p.stretch::<ROAD>(s);
        let n_now = law(p, d, dd);
        tension[p.element] = n_now;
        for k in 0..N {
            qdd[p.j[k]] -= p.a[k] * n_now;
        }
    }
}

/// One element type's switching functions into `out`, each element's at
/// its offset in `offsets` (by model index).
#[inline(always)]
fn switch_group<L: ForceLaw, const N: usize, const ROAD: bool>(
    group: &[Packed<L, N>],
    s: &Sliced<'_>,
    opts: NonlinearOptions,
    offsets: &[usize],
    out: &mut [f64],
) {
    for p in group {
        let n = p.law.n_switches();
        if n == 0 {
            continue;
        }
        let k0 = offsets[p.element];
        let (d, dd) = p.stretch::<ROAD>(s);
        p.law.switching(opts, d, dd, p.n0, &mut out[k0..k0 + n]);
    }
}

/// `k δ + c δ̇` with the law's linear rates.
#[inline(always)]
fn linear_tension<L: ForceLaw, const N: usize>(p: &Packed<L, N>, d: f64, dd: f64) -> f64 {
    let (k, c) = p.law.linear();
    k * d + c * dd
}

super::targets::multiversioned! {
/// [`ForceModel::eval`] compiled for several instruction sets, dispatched at
/// run time.
fn eval_dispatch(
    fm: &ForceModel,
    opts: NonlinearOptions,
    s: Kinematics,
    tension: &mut [f64],
    qdd: &mut [f64],
) {
    if fm.curved {
        fm.eval_body::<true>(opts, s, tension, qdd);
    } else {
        fm.eval_body::<false>(opts, s, tension, qdd);
    }
}
}

/// The vehicle's elements ready for the time simulation: the model's
/// elements with their laws, and one packed loop per element type.
#[derive(Clone, Debug)]
pub struct ForceModel {
    /// The model's elements (couplings, names for messages).
    pub(crate) elements: Vec<Element>,
    /// Each element's law, by model index.
    pub(crate) laws: Vec<ElementLaw>,
    /// Each element's static tension N₀, N, by model index.
    pub(crate) n0: Vec<f64>,
    /// The seat mount (linear; none in a model without one).
    seats: Vec<Packed<LinearLaw, MAX_COUPLINGS>>,
    /// The suspension units.
    suspensions: Vec<Packed<SuspensionLaw, MAX_COUPLINGS>>,
    /// The ground contacts (each couples its wheel only, and the road).
    contacts: Vec<Packed<ContactLaw, 1>>,
    /// The belt spans (linear).
    belts: Vec<Packed<LinearLaw, MAX_COUPLINGS>>,
    pub(crate) inv_mass: Vec<f64>,
    /// Inverse effective mass of each element, `w = Σ_j a_j² / m_j`, 1/kg
    /// (1/(kg m²) terms times the lever arms squared): `k w` and `c w` are
    /// the squared frequency and the rate of the element's own motion (see
    /// [`ForceModel::fastest_law`]).
    pub(crate) inv_mass_eff: Vec<f64>,
    /// Index into `elements` of the suspension of each station.
    pub(crate) suspension_of: Vec<usize>,
    /// Number of switching functions before each element (for event location).
    pub(crate) switch_offsets: Vec<usize>,
    pub(crate) n_switch: usize,
    /// Whether some spring is not linear (the force loop then evaluates
    /// the spring curves).
    pub(crate) curved: bool,
}

impl ForceModel {
    /// Compile the model's elements, each with its own force law; static
    /// tensions come from `statics` (the equilibrium the motion is measured
    /// from).
    pub fn new(model: &Model, statics: &StaticSolution) -> Self {
        let n_st = model.n_stations();
        let n_el = model.elements.len();
        let mut fm = Self {
            elements: model.elements.clone(),
            laws: Vec::with_capacity(n_el),
            n0: Vec::with_capacity(n_el),
            seats: Vec::new(),
            suspensions: Vec::with_capacity(n_st),
            contacts: Vec::with_capacity(n_st),
            belts: Vec::new(),
            inv_mass: model.mass_diag.iter().map(|m| 1.0 / m).collect(),
            inv_mass_eff: Vec::with_capacity(n_el),
            suspension_of: vec![usize::MAX; n_st],
            switch_offsets: Vec::with_capacity(n_el + 1),
            n_switch: 0,
            curved: false,
        };
        for (i, e) in model.elements.iter().enumerate() {
            let law = e.force_law();
            let n0 = e.static_tension_n(&statics.q);
            match (e, law) {
                (Element::Suspension(s), ElementLaw::Suspension(l)) => {
                    fm.suspension_of[s.station] = i;
                    fm.curved |= !l.spring.is_linear();
                    fm.suspensions.push(Packed::new(e, l, n0, i));
                }
                (Element::Ground(_), ElementLaw::Contact(l)) => {
                    fm.contacts.push(Packed::new(e, l, n0, i));
                }
                (Element::Seat(_), ElementLaw::Linear(l)) => {
                    fm.seats.push(Packed::new(e, l, n0, i));
                }
                (Element::Belt(_), ElementLaw::Linear(l)) => {
                    fm.belts.push(Packed::new(e, l, n0, i));
                }
                _ => unreachable!("Element::force_law gives each type its own law"),
            }
            fm.switch_offsets.push(fm.n_switch);
            fm.n_switch += law.n_switches();
            fm.inv_mass_eff.push(
                e.couplings()
                    .as_slice()
                    .iter()
                    .map(|&(j, a)| a * a * fm.inv_mass[j.index()])
                    .sum(),
            );
            fm.laws.push(law);
            fm.n0.push(n0);
        }
        fm.switch_offsets.push(fm.n_switch);
        fm
    }

    /// Number of DOFs.
    pub fn n_dofs(&self) -> usize {
        self.inv_mass.len()
    }

    /// Number of elements (the length of a tension buffer).
    pub fn n_elements(&self) -> usize {
        self.laws.len()
    }

    /// Element `i`'s stretch and its rate `(δ, δ̇)` over its own couplings.
    #[inline]
    fn stretch(&self, i: usize, s: Kinematics) -> (f64, f64) {
        let e = &self.elements[i];
        let mut d = 0.0;
        let mut dd = 0.0;
        for &(j, a) in e.couplings().as_slice() {
            d += a * s.q[j.index()];
            dd += a * s.qd[j.index()];
        }
        if let Some((st, b)) = e.road() {
            d += b * s.r[st];
            dd += b * s.rd[st];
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
    /// [`eval_dispatch`] (fused multiply-adds where the machine has them):
    /// one loop per element type, in the model's order of types (seat,
    /// suspensions, contacts, belts), so each DOF sums its forces in the
    /// model's element order; `CURVED` when some spring is not linear.
    #[inline(always)]
    fn eval_body<const CURVED: bool>(
        &self,
        opts: NonlinearOptions,
        s: Kinematics,
        tension: &mut [f64],
        qdd: &mut [f64],
    ) {
        let n = qdd.len();
        let m = s.rd.len();
        let s = Sliced {
            q: &s.q[..n],
            qd: &s.qd[..n],
            r: &s.r[..m],
            rd: &s.rd[..m],
        };
        let tension = &mut tension[..self.laws.len()];
        qdd.fill(0.0);
        run_group::<_, MAX_COUPLINGS, false>(&self.seats, &s, tension, qdd, linear_tension);
        if opts.any() {
            run_group::<_, MAX_COUPLINGS, false>(
                &self.suspensions,
                &s,
                tension,
                qdd,
                |p, d, dd| p.law.tension_with::<CURVED>(opts, d, dd),
            );
            run_group::<_, 1, true>(&self.contacts, &s, tension, qdd, |p, d, dd| {
                p.law.tension(opts, d, dd, p.n0)
            });
        } else {
            run_group::<_, MAX_COUPLINGS, false>(
                &self.suspensions,
                &s,
                tension,
                qdd,
                linear_tension,
            );
            run_group::<_, 1, true>(&self.contacts, &s, tension, qdd, linear_tension);
        }
        run_group::<_, MAX_COUPLINGS, false>(&self.belts, &s, tension, qdd, linear_tension);
        let inv_mass = &self.inv_mass[..n];
        for (v, w) in qdd.iter_mut().zip(inv_mass) {
            *v *= w;
        }
    }

    /// Add a force `f_n[s]` (N, compression positive, as `susp_force_*`)
    /// acting in the suspension unit of each station `s`, in parallel with
    /// its spring and damper (an actuator or a controlled damper): the unit's
    /// tension becomes `N − f` and every DOF `j` it couples gets
    /// `q̈_j += a_j f / m_j` (generalized force `−a_j (N − f)`). `tension`
    /// and `qdd` are [`ForceModel::eval`]'s outputs; `f_n` has one entry per
    /// station.
    pub fn add_unit_forces(&self, f_n: &[f64], tension: &mut [f64], qdd: &mut [f64]) {
        for (&element, &f) in self.suspension_of.iter().zip(f_n) {
            if f == 0.0 || element == usize::MAX {
                continue;
            }
            tension[element] -= f;
            for &(j, a) in self.elements[element].couplings().as_slice() {
                let j = j.index();
                qdd[j] += a * f * self.inv_mass[j];
            }
        }
    }

    /// The element law with the fastest time scale, `(element, law, rate
    /// 1/s)`, the rate as [`fastest_rate`] gives it for the law's stiffness
    /// and damping over the element's effective mass (`Σ a_j²/m_j`): an
    /// explicit solver's step cannot much exceed 3.3 / rate (the real-axis
    /// stability limit of Dormand–Prince 5(4)).
    ///
    /// With `state = None`, the laws that act all the time
    /// ([`ForceLaw::nominal`]); with a state, the laws acting in it under
    /// `opts` ([`ForceLaw::acting`]).
    pub(crate) fn fastest_law(
        &self,
        opts: NonlinearOptions,
        state: Option<Kinematics>,
    ) -> Option<(usize, Law, f64)> {
        let mut best: Option<(usize, Law, f64)> = None;
        for (i, law) in self.laws.iter().enumerate() {
            let w = self.inv_mass_eff[i];
            let (k_nominal, _) = law.nominal();
            let (k, c, stop_law) = match state {
                None => {
                    let (k, c) = law.nominal();
                    (k, c, None)
                }
                Some(s) => {
                    let (d, dd) = self.stretch(i, s);
                    let a = law.acting(opts, d, dd, self.n0[i]);
                    (a.k_n_per_m, a.c_n_s_per_m, a.stop)
                }
            };
            let rate = fastest_rate(k, c, w);
            // Name the law that makes the rate: damping when overdamped, the
            // stiffness (an engaged stop if it is most of it) otherwise.
            let named = if (c * w) * (c * w) >= 4.0 * k * w {
                Law::Damper
            } else {
                match stop_law {
                    Some(l) if k > 2.0 * k_nominal => l,
                    _ => Law::Spring,
                }
            };
            if rate.is_finite() && best.is_none_or(|b| rate > b.2) {
                best = Some((i, named, rate));
            }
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
        let k = index - self.switch_offsets[i];
        let law = self.laws[i]
            .switches()
            .nth(k)
            .expect("a switching function of the element");
        (i, law)
    }

    /// Element `i`'s `law` as the user knows it, e.g. `bump stop of station L3`.
    pub(crate) fn describe(&self, i: usize, law: Law) -> String {
        self.elements[i].describe(law)
    }

    /// Switching functions whose sign changes mark a change of force law
    /// (each element's [`ForceLaw::switching`]): contact (would-be total
    /// tension), damper direction (δ̇), stop engagement (compression − bump,
    /// extension − rebound).
    pub fn switching(
        &self,
        opts: NonlinearOptions,
        q: &[f64],
        qd: &[f64],
        r: &[f64],
        rd: &[f64],
        out: &mut [f64],
    ) {
        let n = self.n_dofs();
        let m = rd.len();
        let s = Sliced {
            q: &q[..n],
            qd: &qd[..n],
            r: &r[..m],
            rd: &rd[..m],
        };
        let offsets = &self.switch_offsets;
        switch_group::<_, MAX_COUPLINGS, false>(&self.seats, &s, opts, offsets, out);
        switch_group::<_, MAX_COUPLINGS, false>(&self.suspensions, &s, opts, offsets, out);
        switch_group::<_, 1, true>(&self.contacts, &s, opts, offsets, out);
        switch_group::<_, MAX_COUPLINGS, false>(&self.belts, &s, opts, offsets, out);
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
        ForceModel::new(&m, &s)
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
        for (i, law) in fm.laws.iter().enumerate() {
            let mut want = Vec::new();
            match law {
                ElementLaw::Contact(_) => want.push(Law::LiftOff),
                ElementLaw::Suspension(e) => {
                    if e.c_comp != e.c_reb {
                        want.push(Law::DamperDirection);
                    }
                    if e.has_stops() {
                        want.extend([Law::BumpStop, Law::ReboundStop]);
                    }
                }
                ElementLaw::Linear(_) => {}
            }
            let got: Vec<Law> = seen.iter().filter(|s| s.0 == i).map(|s| s.1).collect();
            assert_eq!(got, want, "element {i} ({})", fm.elements[i].label());
        }
        assert_eq!(
            fm.describe(fm.suspension_of[2], Law::BumpStop),
            "bump stop of station L3"
        );
        let contact_r1 = fm
            .elements
            .iter()
            .position(|e| matches!(e, Element::Ground(g) if g.station == 6))
            .unwrap();
        assert_eq!(
            fm.describe(contact_r1, Law::LiftOff),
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

    /// A made-up state of a few centimetres and tenths of a metre per second
    /// (dampers change direction, contacts lift, stops engage).
    fn state(k: usize, n: usize, m: usize) -> [Vec<f64>; 4] {
        let phase = k as f64 * 0.37;
        let q = (0..n).map(|j| 0.2 * (phase + j as f64).sin()).collect();
        let qd = (0..n)
            .map(|j| 0.5 * (phase + 1.3 * j as f64).cos())
            .collect();
        let r = (0..m)
            .map(|i| 0.08 * (phase + 0.7 * i as f64).sin().max(0.0))
            .collect();
        let rd = (0..m)
            .map(|i| 0.6 * (phase + 0.7 * i as f64).cos())
            .collect();
        [q, qd, r, rd]
    }

    /// The element laws written out plainly from the model's elements, one
    /// element type at a time: the reference for the packed loop.
    fn reference_tension(
        e: &Element,
        opts: NonlinearOptions,
        n0: f64,
        [q, qd, r, rd]: &[Vec<f64>; 4],
    ) -> f64 {
        let d = e.stretch(q, r);
        let dd = e.stretch(qd, rd);
        match e {
            Element::Suspension(s) => {
                let c = match (opts.asymmetric_damping, dd < 0.0) {
                    (false, _) => s.c_linear_n_s_per_m,
                    (true, true) => s.c_compression_n_s_per_m,
                    (true, false) => s.c_rebound_n_s_per_m,
                };
                let mut n = s.k_n_per_m * d + c * dd;
                if let (true, Some(st)) = (opts.bump_stops, s.stops) {
                    let compression = -d;
                    if compression > st.bump_m {
                        n -= st.stiffness_n_per_m * (compression - st.bump_m);
                    } else if d > st.rebound_m {
                        n += st.stiffness_n_per_m * (d - st.rebound_m);
                    }
                }
                n
            }
            Element::Ground(g) => {
                let k = g.pad_k_n_per_m + g.track_tension_k_n_per_m.unwrap_or(0.0);
                let n = k * d + g.pad_c_n_s_per_m * dd;
                if opts.lift_off && n0 + n > 0.0 {
                    -n0
                } else {
                    n
                }
            }
            Element::Seat(s) => s.k_n_per_m * d + s.c_n_s_per_m * dd,
            Element::Belt(b) => b.tension_n / b.length_m * d,
        }
    }

    /// The packed force evaluation gives the tensions and accelerations of
    /// the plain one (to rounding), for every combination of nonlinearities.
    #[test]
    fn packed_force_evaluation_matches_the_plain_reference() {
        let v = Vehicle::bmp2();
        let m = Model::from_vehicle(&v);
        let st = statics::solve(&v, &m).unwrap();
        let fm = ForceModel::new(&m, &st);
        let (n, ns) = (m.n_dofs(), m.n_stations());
        let mut tension = vec![0.0; fm.n_elements()];
        let mut qdd = vec![0.0; n];
        let mut lifted = 0;
        for bits in 0..8u8 {
            let opts = NonlinearOptions {
                asymmetric_damping: bits & 1 != 0,
                lift_off: bits & 2 != 0,
                bump_stops: bits & 4 != 0,
            };
            for k in 0..40 {
                let x = state(k, n, ns);
                let s = Kinematics {
                    q: &x[0],
                    qd: &x[1],
                    r: &x[2],
                    rd: &x[3],
                };
                fm.eval(opts, s, &mut tension, &mut qdd);
                let mut force = vec![0.0; n];
                for (i, e) in m.elements.iter().enumerate() {
                    let n0 = e.static_tension_n(&st.q);
                    let want = reference_tension(e, opts, n0, &x);
                    lifted += usize::from(want == -n0 && matches!(e, Element::Ground(_)));
                    let tol = 1e-12 * (1.0 + want.abs() + n0.abs());
                    assert!(
                        (tension[i] - want).abs() <= tol,
                        "{} {opts:?}: {} vs {want}",
                        e.label(),
                        tension[i]
                    );
                    for &(j, a) in e.couplings().as_slice() {
                        force[j.index()] -= a * want;
                    }
                }
                for j in 0..n {
                    let want = force[j] / m.mass_diag[j];
                    assert!(
                        (qdd[j] - want).abs() <= 1e-11 * (1.0 + want.abs()),
                        "q̈[{j}]"
                    );
                }
            }
        }
        assert!(lifted > 0, "the states lift some wheel");
    }
}
