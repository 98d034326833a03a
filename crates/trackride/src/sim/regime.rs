//! Exact stepping of the piecewise-linear model (docs/model.md §4.3): between
//! two force-law switches every element law is affine, `N = k δ + c δ̇ + n`
//! ([`ForceLaw::regime`]), so the motion in one regime is the solution of a
//! linear time-invariant system driven by the road.
//!
//! Over a piece `[t_a, t_b]` with no switch and no road kink, the road under
//! each station is the cubic Hermite interpolant of its heights and
//! velocities at both ends (exact for the straight segments of a tabulated
//! profile; error `h⁴ r⁗ / 384` on a smooth road, 1e-13 m on the embedded
//! courses at 1 ms). The motion is then an entire function of time, summed
//! as its Taylor series at `t_a`:
//!
//! ```text
//! q(τ) = Σ_k q⁽ᵏ⁾ τᵏ / k!,   q⁽ᵏ⁺²⁾ = −M⁻¹ Σ_e a_e (k_e δ_e⁽ᵏ⁾ + c_e δ_e⁽ᵏ⁺¹⁾ + [k = 0] n_e),
//! δ_e⁽ᵏ⁾ = a_e · q⁽ᵏ⁾ + b_e r⁽ᵏ⁾
//! ```
//!
//! each derivative one pass over the elements with their regime laws, the
//! series cut when two terms in a row fall below [`SERIES_EPS`] of the
//! largest (machine precision: the result is the exact solution to
//! rounding), and the step halved when the series would need more than
//! [`MAX_ORDER`] terms (a stiff element). The switching functions are affine
//! in `(δ, δ̇)` ([`ForceLaw::switching_affine`]), so along the piece they are
//! polynomials with coefficients from the same derivatives: a sign change at
//! the piece end is located on that polynomial by bisection to the time
//! resolution, the state is evaluated there exactly, the element's law
//! changes, and the piece goes on from the switch. No error control, no
//! rejected step.
//!
//! A law that is not affine between switches (a nonlinear spring curve) has
//! no regime form: `Regimes::compile` gives `None` and the caller uses the
//! adaptive solver of [`super::nonlinear`].

use super::forces::{ForceModel, NonlinearOptions};
use super::linear::gemv_col_major;
use super::nonlinear::{Stall, StallKind, StepStats};
use super::road::{KinkTimes, RoadInput};
use crate::model::elements::{Affine, AffineSwitch, ElementLaw, ForceLaw, MAX_COUPLINGS};

/// Most Taylor terms of one piece; a piece whose series needs more is
/// halved.
pub const MAX_ORDER: usize = 40;

/// Relative size below which two Taylor terms in a row end the series (half
/// the unit roundoff: later terms cannot change the sum).
pub const SERIES_EPS: f64 = 1.1e-16;

/// Fewest Taylor terms: the road's cubic enters the accelerations up to the
/// fifth derivative, so the series never stops before it has seen the road.
const MIN_ORDER: usize = 6;

/// Most force-law switches within one output step; more is chattering (a
/// switch of a regime that crosses back at once, without end).
pub const MAX_EVENTS_PER_STEP: usize = 10_000;

/// Pieces of the output step a regime must have taken before its step
/// matrix is built (building costs about as much as 80 pieces by series).
pub const CACHE_AFTER_PIECES: u32 = 64;

/// Most step matrices kept (about 21 kB each for the BMP-II); beyond it the
/// least recently used is dropped.
pub const CACHE_MATRICES: usize = 256;

/// Most regimes whose pieces are counted; beyond it the counts of regimes
/// without a matrix start again from zero.
pub const CACHE_COUNTED: usize = 4096;

/// Pieces cut short by halving a run may take besides
/// [`HALVED_PER_SAMPLE`] per output sample before it stops: a regime too
/// stiff for its steps (an engaged stop of a wheel of a few grams) halves
/// without end.
pub const HALVED_BASE: usize = 1_000_000;

/// See [`HALVED_BASE`].
pub const HALVED_PER_SAMPLE: usize = 20;

/// Shortest piece, relative to the time reached: a piece that must be
/// halved below it (an element too stiff for any step) stops the run.
const MIN_PIECE_REL: f64 = 1e-12;

/// One element, padded to [`MAX_COUPLINGS`] couplings (padding: coefficient
/// 0 on DOF 0) and one road term, with its law and the law of its regime.
#[derive(Clone, Debug)]
struct Elem {
    j: [usize; MAX_COUPLINGS],
    a: [f64; MAX_COUPLINGS],
    s: usize,
    b: f64,
    law: ElementLaw,
    n0: f64,
    /// First switching function of the element and how many it has.
    sw0: usize,
    nsw: usize,
    /// The law in the current regime.
    frozen: Affine,
}

/// The model in its piecewise-affine form, the current regime, and the
/// scratch of the Taylor series.
#[derive(Clone, Debug)]
pub(crate) struct Regimes {
    opts: NonlinearOptions,
    n: usize,
    m: usize,
    inv_mass: Vec<f64>,
    elems: Vec<Elem>,
    /// Each switching function: its element and its affine form.
    switches: Vec<(usize, AffineSwitch)>,
    /// Whether each switching function is positive in the current regime.
    positive: Vec<bool>,
    /// The couplings of the elements with a road term: `(element, DOF j,
    /// a_j b / m_j)`.
    road_terms: Vec<(usize, usize, f64)>,
    /// `W = −M⁻¹ [K | C]` of the current regime, column-major (n rows, 2n
    /// columns): `q̈ = W [q; q̇] + f₀ + road terms`.
    w: Vec<f64>,
    /// `f₀ = −M⁻¹ Σ_e a_e n_e`, the regime's constant accelerations.
    f0: Vec<f64>,
    /// Derivatives `q⁽ᵏ⁾`, `k = 0 ..= order`, n entries each.
    qs: Vec<f64>,
    /// Highest derivative of q in the series.
    order: usize,
    /// Road Taylor coefficients at the piece start, `[r, ṙ, r̈, r⃛]` per station.
    rho: Vec<[f64; 4]>,
    /// Switching-function polynomial coefficients (scratch).
    g: Vec<f64>,
    /// Each element's `(δ, δ̇)` at the last state checked (scratch).
    stretches: Vec<(f64, f64)>,
    /// The elements with switching functions.
    switching_elems: Vec<usize>,
    /// Road heights then velocities at the last state checked (scratch).
    road_now: Vec<f64>,
    /// The current regime's key, while it is known.
    key: Option<u128>,
    /// Step matrices of the regimes visited most, for the output step.
    cache: StepCache,
}

/// The exact step of a regime over the output step `h` as one matrix:
/// `y(h) = S [y(0); ρ; 1]`, `ρ` the road's Taylor coefficients
/// `[r, ṙ, r̈, r⃛]` station after station, the columns of `S` the series
/// solutions for each unit input (2n rows, 2n + 4m + 1 columns,
/// column-major). Kept for the regimes that take many pieces, keyed by
/// the signs of the switching functions (bit i: function i positive), at
/// most [`CACHE_MATRICES`] matrices and [`CACHE_COUNTED`] counts.
#[derive(Clone, Debug, Default)]
struct StepCache {
    /// The output step the matrices are for, s (0: none yet).
    h_s: f64,
    /// Whether regimes can be keyed (at most 128 switching functions).
    enabled: bool,
    entries: std::collections::HashMap<u128, CacheEntry, KeyHash>,
    matrices: usize,
    /// Use counter, for the least-recently-used eviction.
    clock: u64,
    /// The input vector `[y; ρ; 1]` (scratch).
    input: Vec<f64>,
}

/// A multiplicative hash of a regime key (the keys are bit sets, not
/// chosen by an adversary).
#[derive(Clone, Copy, Debug, Default)]
struct KeyHash;

impl std::hash::BuildHasher for KeyHash {
    type Hasher = KeyHasher;
    fn build_hasher(&self) -> KeyHasher {
        KeyHasher(0)
    }
}

/// The hasher of [`KeyHash`].
#[derive(Clone, Copy, Debug, Default)]
struct KeyHasher(u64);

impl std::hash::Hasher for KeyHasher {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.0 = (self.0.rotate_left(5) ^ u64::from(b)).wrapping_mul(0x9E37_79B9_7F4A_7C15);
        }
    }
    fn write_u128(&mut self, v: u128) {
        let folded = (v as u64) ^ ((v >> 64) as u64).rotate_left(29);
        self.0 = (self.0 ^ folded).wrapping_mul(0x9E37_79B9_7F4A_7C15);
        self.0 ^= self.0 >> 32;
    }
}

#[derive(Clone, Debug, Default)]
struct CacheEntry {
    pieces: u32,
    last_use: u64,
    matrix: Option<Box<[f64]>>,
}

impl Regimes {
    /// The piecewise-affine form of `fm` under `opts`; `None` when some law
    /// is not affine between its switches.
    pub(crate) fn compile(fm: &ForceModel, opts: NonlinearOptions) -> Option<Self> {
        let n = fm.n_dofs();
        let mut elems = Vec::with_capacity(fm.n_elements());
        let mut switches = Vec::with_capacity(fm.n_switch);
        for (i, e) in fm.elements.iter().enumerate() {
            let law = fm.laws[i];
            let n0 = fm.n0[i];
            let nsw = law.n_switches();
            let sw0 = fm.switch_offsets[i];
            let frozen = law.regime(opts, n0, &vec![false; nsw])?;
            let mut aff = vec![AffineSwitch::default(); nsw];
            law.switching_affine(opts, n0, &mut aff);
            switches.extend(aff.into_iter().map(|a| (i, a)));
            let (j, a) = e.couplings().padded();
            let (s, b) = e.road().unwrap_or((0, 0.0));
            elems.push(Elem {
                j,
                a,
                s,
                b,
                law,
                n0,
                sw0,
                nsw,
                frozen,
            });
        }
        debug_assert_eq!(switches.len(), fm.n_switch);
        let m = fm.suspension_of.len();
        let mut road_terms = Vec::new();
        for (e, el) in elems.iter().enumerate() {
            if el.b == 0.0 {
                continue;
            }
            for c in 0..MAX_COUPLINGS {
                if el.a[c] != 0.0 {
                    let j = el.j[c];
                    road_terms.push((e, j, el.a[c] * el.b * fm.inv_mass[j]));
                }
            }
        }
        let mut reg = Self {
            opts,
            n,
            m,
            inv_mass: fm.inv_mass.clone(),
            elems,
            positive: vec![false; switches.len()],
            switches,
            road_terms,
            w: vec![0.0; 2 * n * n],
            f0: vec![0.0; n],
            qs: vec![0.0; (MAX_ORDER + 3) * n],
            order: 0,
            rho: vec![[0.0; 4]; m],
            g: vec![0.0; MAX_ORDER + 3],
            stretches: vec![(0.0, 0.0); fm.n_elements()],
            switching_elems: Vec::new(),
            road_now: vec![0.0; 2 * m],
            key: None,
            cache: StepCache::default(),
        };
        reg.cache.enabled = reg.switches.len() <= 128;
        reg.switching_elems = (0..reg.elems.len())
            .filter(|&e| reg.elems[e].nsw > 0)
            .collect();
        reg.cache.input = vec![0.0; 2 * n + 4 * m + 1];
        reg.assemble();
        Some(reg)
    }

    /// `W` and `f₀` of the current regime from the element laws:
    /// `W[:, j] −= M⁻¹ a (k a_j)`, `W[:, n + j] −= M⁻¹ a (c a_j)`,
    /// `f₀ −= M⁻¹ a n`.
    fn assemble(&mut self) {
        let n = self.n;
        self.w.fill(0.0);
        self.f0.fill(0.0);
        for el in &self.elems {
            let f = el.frozen;
            for c in 0..MAX_COUPLINGS {
                let (jc, ac) = (el.j[c], el.a[c]);
                if ac == 0.0 {
                    continue;
                }
                for r in 0..MAX_COUPLINGS {
                    let (jr, ar) = (el.j[r], el.a[r]);
                    let wr = ar * self.inv_mass[jr];
                    self.w[jc * n + jr] -= wr * f.k * ac;
                    self.w[(n + jc) * n + jr] -= wr * f.c * ac;
                }
                self.f0[jc] -= ac * self.inv_mass[jc] * f.n;
            }
        }
    }

    /// Number of switching functions.
    pub(crate) fn n_switches(&self) -> usize {
        self.switches.len()
    }

    /// Set the regime from the state: each switching function's sign at
    /// `(q, q̇, r, ṙ)` (zero counts as not positive, as in
    /// [`ForceModel::switching`]).
    pub(crate) fn set_regime(&mut self, q: &[f64], qd: &[f64], r: &[f64], rd: &[f64]) {
        for (k, &(e, sw)) in self.switches.iter().enumerate() {
            let el = &self.elems[e];
            let (d, dd) = stretch(el, q, qd, r[el.s], rd[el.s]);
            self.positive[k] = sw.at(d, dd) > 0.0;
        }
        for e in 0..self.elems.len() {
            self.refreeze(e);
        }
        self.assemble();
    }

    /// Element `e`'s law in the current regime (the regime's key is
    /// forgotten: a sign has changed).
    fn refreeze(&mut self, e: usize) {
        self.key = None;
        let el = &self.elems[e];
        let positive = &self.positive[el.sw0..el.sw0 + el.nsw];
        self.elems[e].frozen = el
            .law
            .regime(self.opts, el.n0, positive)
            .expect("compiled laws have a regime form");
    }

    /// The road of a piece of length `h_s` under each station: the cubic
    /// with heights `ra`, `rb` (m) and velocities `va`, `vb` (m/s) at its
    /// ends, as Taylor coefficients at its start.
    pub(crate) fn set_road(&mut self, h_s: f64, ra: &[f64], va: &[f64], rb: &[f64], vb: &[f64]) {
        for s in 0..self.m {
            // p(τ) = ra + va τ + c₂ τ² + c₃ τ³ with p(h) = rb, p'(h) = vb.
            let delta = rb[s] - ra[s] - va[s] * h_s;
            let c2 = (3.0 * delta / h_s - (vb[s] - va[s])) / h_s;
            let c3 = (delta - c2 * h_s * h_s) / (h_s * h_s * h_s);
            self.rho[s] = [ra[s], va[s], 2.0 * c2, 6.0 * c3];
        }
    }

    /// Move the road's Taylor coefficients forward by `tau_s`.
    fn shift_road(&mut self, tau_s: f64) {
        for p in &mut self.rho {
            let [r0, r1, r2, r3] = *p;
            *p = [
                r0 + tau_s * (r1 + tau_s * (r2 / 2.0 + tau_s * r3 / 6.0)),
                r1 + tau_s * (r2 + tau_s * r3 / 2.0),
                r2 + tau_s * r3,
                r3,
            ];
        }
    }

    /// The Taylor series of the motion from `(q, q̇)` in the current regime
    /// with the current road, cut for a piece of `h_s`:
    /// `q⁽ᵏ⁺²⁾ = W [q⁽ᵏ⁾; q⁽ᵏ⁺¹⁾] + [k = 0] f₀ − M⁻¹ Σ_road a (k b r⁽ᵏ⁾ + c b r⁽ᵏ⁺¹⁾)`;
    /// `false` when it needs more than [`MAX_ORDER`] terms or is not finite
    /// (the piece is too long for the regime's fastest motion).
    fn series(&mut self, q: &[f64], qd: &[f64], h_s: f64) -> bool {
        self.series_with(q, qd, h_s, true)
    }

    /// [`Regimes::series`], the regime's constant forces `f₀` included when
    /// `constant`.
    fn series_with(&mut self, q: &[f64], qd: &[f64], h_s: f64, constant: bool) -> bool {
        let n = self.n;
        self.qs[..n].copy_from_slice(q);
        self.qs[n..2 * n].copy_from_slice(qd);
        let mut largest = qd.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
        let mut small_before = false;
        // Velocity weight h^(k+1) / (k+1)! of q⁽ᵏ⁺²⁾.
        let mut w = 1.0;
        for k in 0..MAX_ORDER {
            let (lo, hi) = self.qs.split_at_mut((k + 2) * n);
            let out = &mut hi[..n];
            gemv_col_major(&self.w, &lo[k * n..(k + 2) * n], out);
            if k == 0 && constant {
                for (v, &f) in out.iter_mut().zip(&self.f0) {
                    *v += f;
                }
            }
            if k <= 3 {
                for &(e, j, wa) in &self.road_terms {
                    let el = &self.elems[e];
                    let rho = &self.rho[el.s];
                    let next = if k < 3 { rho[k + 1] } else { 0.0 };
                    out[j] -= wa * (el.frozen.k * rho[k] + el.frozen.c * next);
                }
            }
            let size = out.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
            w *= h_s / (k + 1) as f64;
            let term = size * w;
            if !term.is_finite() {
                return false;
            }
            largest = largest.max(term);
            let small = term <= SERIES_EPS * largest;
            if small && small_before && k + 2 >= MIN_ORDER {
                self.order = k + 2;
                return true;
            }
            small_before = small;
        }
        false
    }

    /// The key of the current regime (bit i: function i positive).
    fn key(&mut self) -> u128 {
        *self.key.get_or_insert_with(|| {
            self.positive
                .iter()
                .enumerate()
                .fold(0, |k, (i, &p)| k | (u128::from(p) << i))
        })
    }

    /// The step over `h_s` (the output step) by the current regime's step
    /// matrix, into `y_new`, if the regime has one; counts the piece and
    /// builds the matrix once the regime has taken [`CACHE_AFTER_PIECES`].
    fn cached_step(&mut self, y: &[f64], h_s: f64, y_new: &mut [f64]) -> bool {
        if !self.cache.enabled {
            return false;
        }
        if self.cache.h_s != h_s {
            if self.cache.h_s != 0.0 {
                return false; // the matrices are for another step
            }
            self.cache.h_s = h_s;
        }
        let key = self.key();
        self.cache.clock += 1;
        let clock = self.cache.clock;
        if self.cache.entries.len() >= CACHE_COUNTED && !self.cache.entries.contains_key(&key) {
            self.cache.entries.retain(|_, e| e.matrix.is_some());
        }
        let entry = self.cache.entries.entry(key).or_default();
        entry.pieces = entry.pieces.saturating_add(1);
        entry.last_use = clock;
        if entry.matrix.is_none() {
            if entry.pieces < CACHE_AFTER_PIECES {
                return false;
            }
            let Some(matrix) = self.step_matrix(h_s) else {
                return false;
            };
            if self.cache.matrices >= CACHE_MATRICES {
                self.evict();
            }
            self.cache.matrices += 1;
            self.cache
                .entries
                .get_mut(&key)
                .expect("just counted")
                .matrix = Some(matrix);
        }
        let ns = 2 * self.n;
        let input = &mut self.cache.input;
        input[..ns].copy_from_slice(y);
        input[ns..ns + 4 * self.m].copy_from_slice(self.rho.as_flattened());
        input[ns + 4 * self.m] = 1.0;
        let matrix = self.cache.entries[&key].matrix.as_deref().expect("built");
        gemv_col_major(matrix, input, &mut y_new[..ns]);
        true
    }

    /// Drop the least recently used step matrix.
    fn evict(&mut self) {
        let oldest = self
            .cache
            .entries
            .iter()
            .filter(|(_, e)| e.matrix.is_some())
            .min_by_key(|(_, e)| e.last_use)
            .map(|(&k, _)| k);
        if let Some(k) = oldest {
            self.cache.entries.get_mut(&k).expect("found").matrix = None;
            self.cache.matrices -= 1;
        }
    }

    /// The current regime's step matrix for `h_s` ([`StepCache`]): column
    /// by column, the series solution for one unit input; `None` when a
    /// series does not converge within [`MAX_ORDER`] terms.
    fn step_matrix(&mut self, h_s: f64) -> Option<Box<[f64]>> {
        let (n, m) = (self.n, self.m);
        let ns = 2 * n;
        let cols = ns + 4 * m + 1;
        let saved = std::mem::replace(&mut self.rho, vec![[0.0; 4]; m]);
        let mut out = vec![0.0; ns * cols];
        let mut y0 = vec![0.0; ns];
        let mut ok = true;
        for c in 0..cols {
            y0.fill(0.0);
            if c < ns {
                y0[c] = 1.0;
            } else if c < ns + 4 * m {
                let k = c - ns;
                self.rho[k / 4][k % 4] = 1.0;
            }
            if !self.series_with(&y0[..n], &y0[n..], h_s, c == cols - 1) {
                ok = false;
                break;
            }
            let (q, qd) = out[c * ns..(c + 1) * ns].split_at_mut(n);
            self.state_at(h_s, q, qd);
            if (ns..ns + 4 * m).contains(&c) {
                let k = c - ns;
                self.rho[k / 4][k % 4] = 0.0;
            }
        }
        self.rho = saved;
        ok.then(|| out.into_boxed_slice())
    }

    /// Road height and velocity under station `s` at `tau_s` into the piece.
    fn road_at(&self, s: usize, tau_s: f64) -> (f64, f64) {
        let [r0, r1, r2, r3] = self.rho[s];
        (
            r0 + tau_s * (r1 + tau_s * (r2 / 2.0 + tau_s * r3 / 6.0)),
            r1 + tau_s * (r2 + tau_s * r3 / 2.0),
        )
    }

    /// `(q, q̇)` at `tau_s` into the series.
    fn state_at(&self, tau_s: f64, q: &mut [f64], qd: &mut [f64]) {
        let n = self.n;
        let qs = &self.qs;
        let top = self.order;
        q.copy_from_slice(&qs[top * n..(top + 1) * n]);
        qd.copy_from_slice(&qs[top * n..(top + 1) * n]);
        for k in (0..top).rev() {
            let f = tau_s / (k + 1) as f64;
            let level = &qs[k * n..(k + 1) * n];
            for (v, &c) in q.iter_mut().zip(level) {
                *v = c + *v * f;
            }
        }
        for k in (0..top - 1).rev() {
            let f = tau_s / (k + 1) as f64;
            let level = &qs[(k + 1) * n..(k + 2) * n];
            for (v, &c) in qd.iter_mut().zip(level) {
                *v = c + *v * f;
            }
        }
    }

    /// The coefficients `g⁽ᵏ⁾` of switching function `i` along the series,
    /// into `self.g`: `g⁽ᵏ⁾ = α δ⁽ᵏ⁾ + β δ⁽ᵏ⁺¹⁾ (+ γ at k = 0)` with
    /// `δ⁽ᵏ⁾ = a · q⁽ᵏ⁾ + b r⁽ᵏ⁾`; returns how many.
    fn switch_poly(&mut self, i: usize) -> usize {
        let n = self.n;
        let (e, sw) = self.switches[i];
        let el = &self.elems[e];
        let rho = self.rho[el.s];
        let delta = |k: usize| {
            let road = if k < 4 { rho[k] } else { 0.0 };
            level_stretch(el, &self.qs[k * n..(k + 1) * n], road)
        };
        // q is known to derivative `order`, so g (with δ̇) to order − 1.
        let len = self.order;
        let mut d = delta(0);
        for k in 0..len {
            let d1 = delta(k + 1);
            self.g[k] = sw.alpha * d + sw.beta * d1;
            d = d1;
        }
        self.g[0] += sw.gamma;
        len
    }

    /// Whether some switching function has left its regime's sign at the
    /// state `(q, q̇)` reached `tau_s` into the piece; each element's
    /// `(δ, δ̇)` there are left in `self.stretches`.
    fn any_left(&mut self, q: &[f64], qd: &[f64], tau_s: f64) -> bool {
        for s in 0..self.m {
            let (r, rd) = self.road_at(s, tau_s);
            self.road_now[s] = r;
            self.road_now[self.m + s] = rd;
        }
        let (r, rd) = self.road_now.split_at(self.m);
        let mut left = false;
        for &e in &self.switching_elems {
            let el = &self.elems[e];
            let (d, dd) = stretch(el, q, qd, r[el.s], rd[el.s]);
            self.stretches[e] = (d, dd);
            for k in el.sw0..el.sw0 + el.nsw {
                let sw = self.switches[k].1;
                left |= (sw.at(d, dd) > 0.0) != self.positive[k];
            }
        }
        left
    }

    /// Whether switching function `i` has left its regime's sign, by the
    /// stretches [`Regimes::any_left`] left.
    fn left_regime(&self, i: usize) -> bool {
        let (e, sw) = self.switches[i];
        let (d, dd) = self.stretches[e];
        (sw.at(d, dd) > 0.0) != self.positive[i]
    }

    /// The first switch in `(0, h_s]`, given the state `(q, q̇)` at `h_s`:
    /// `(τ, function)` for the switching function that has left its
    /// regime's sign there and whose crossing, located by bisection on its
    /// polynomial to 1e-16 of the piece, comes first.
    fn first_switch(&mut self, h_s: f64, q: &[f64], qd: &[f64]) -> Option<(f64, usize)> {
        if !self.any_left(q, qd, h_s) {
            return None;
        }
        let mut best: Option<(f64, usize)> = None;
        for i in 0..self.switches.len() {
            if !self.left_regime(i) {
                continue;
            }
            let len = self.switch_poly(i);
            let g = &self.g[..len];
            let want = self.positive[i];
            // g(lo) on the regime's side, g(hi) across.
            let (mut lo, mut hi) = (0.0_f64, best.map_or(h_s, |b| b.0));
            if (poly(g, hi) > 0.0) == want {
                continue; // across only after the best found so far (or by rounding)
            }
            let resolution = 1e-16 * h_s;
            while hi - lo > resolution {
                let mid = 0.5 * (lo + hi);
                if mid <= lo || mid >= hi {
                    break; // the floating-point resolution of τ
                }
                if (poly(g, mid) > 0.0) == want {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            best = Some((hi, i));
        }
        best
    }
}

/// Stretch and rate `(δ, δ̇)` of `el` at `(q, q̇)` with road `(r, ṙ)` under
/// its station.
#[inline(always)]
fn stretch(el: &Elem, q: &[f64], qd: &[f64], r: f64, rd: f64) -> (f64, f64) {
    let mut d = el.b * r;
    let mut dd = el.b * rd;
    for c in 0..MAX_COUPLINGS {
        d += el.a[c] * q[el.j[c]];
        dd += el.a[c] * qd[el.j[c]];
    }
    (d, dd)
}

/// `a · q⁽ᵏ⁾ + b r⁽ᵏ⁾` for one derivative level.
#[inline(always)]
fn level_stretch(el: &Elem, level: &[f64], road: f64) -> f64 {
    let mut d = el.b * road;
    for c in 0..MAX_COUPLINGS {
        d += el.a[c] * level[el.j[c]];
    }
    d
}

/// `Σ_k g_k τᵏ / k!` (Horner).
fn poly(g: &[f64], tau: f64) -> f64 {
    let mut acc = 0.0;
    for k in (0..g.len()).rev() {
        acc = g[k] + acc * tau / (k + 1) as f64;
    }
    acc
}

/// Offset from a road kink at which its one-sided velocities are read, s
/// (relative to the time, at least the time resolution).
fn kink_offset_s(t_s: f64) -> f64 {
    1e-11 * t_s.abs().max(1.0)
}

/// The march of the exact regime solver from rest over `[0, t_end]`,
/// `sample(t, y, r, ṙ)` at every output time `k · dt_out`, `y = [q, q̇]`,
/// with the road under the stations then.
///
/// # Errors
/// A [`Stall`] when a piece would have to be shorter than the time
/// resolution (an element too stiff) or a step switches more than
/// [`MAX_EVENTS_PER_STEP`] times (chattering).
pub(crate) fn integrate(
    reg: &mut Regimes,
    road: &RoadInput<'_>,
    dt_out: f64,
    n_samples: usize,
    mut sample: impl FnMut(f64, &[f64], &[f64], &[f64]),
) -> Result<StepStats, Box<Stall>> {
    let (n, m) = (reg.n, reg.m);
    let mut y = vec![0.0; 2 * n];
    let mut y_new = vec![0.0; 2 * n];
    let mut cursor = road.cursor();
    let mut kinks = KinkTimes::new(road, 0.0);
    let (mut ra, mut va) = (vec![0.0; m], vec![0.0; m]);
    let (mut rb, mut vb) = (vec![0.0; m], vec![0.0; m]);
    let mut scratch = vec![0.0; m];
    let mut stats = StepStats {
        h_min_s: f64::INFINITY,
        ..StepStats::default()
    };
    let mut switch_counts = vec![0usize; reg.n_switches()];
    let mut halved = 0usize;
    cursor.eval(0.0, &mut ra, &mut va);
    {
        let (q, qd) = y.split_at(n);
        reg.set_regime(q, qd, &ra, &va);
    }
    sample(0.0, &y, &ra, &va);
    let mut next_kink = kinks.next_after(0.0);
    let mut t = 0.0_f64;
    for k in 1..n_samples {
        let t_out = k as f64 * dt_out;
        let mut events = 0usize;
        let mut va_is_past_kink = false;
        let t_start = t;
        switch_counts.fill(0);
        while t < t_out {
            // The piece ends at the next kink or at the output time (a kink
            // within the offset of it counts as on it).
            let off = kink_offset_s(t_out);
            let (tb, at_kink) = match next_kink {
                Some(tk) if tk < t_out - off => (tk.max(t), true),
                Some(tk) if tk <= t_out + off => (t_out, true),
                _ => (t_out, false),
            };
            cursor.eval(tb, &mut rb, &mut vb);
            if at_kink {
                // The velocity just before the kink.
                cursor.eval(tb - kink_offset_s(tb), &mut scratch, &mut vb);
            }
            let h = tb - t;
            reg.set_road(h, &ra, &va, &rb, &vb);
            stats.h_min_s = stats.h_min_s.min(h);
            stats.h_max_s = stats.h_max_s.max(h);
            // A whole output step (to rounding of the times).
            let grid = !at_kink && (h - dt_out).abs() <= 1e-9 * dt_out;
            let h = if grid { dt_out } else { h };
            let mut piece = Piece {
                h_s: h,
                t_s: t,
                grid,
                events: &mut events,
                counts: &mut switch_counts,
                halved: &mut halved,
                halved_budget: HALVED_BASE + HALVED_PER_SAMPLE * k,
            };
            advance(reg, &mut y, &mut y_new, &mut piece, &mut stats)
                .map_err(|kind| stall(kind, t, &y, &ra, &va, None))?;
            if events > MAX_EVENTS_PER_STEP {
                let worst = switch_counts
                    .iter()
                    .enumerate()
                    .max_by_key(|&(_, &c)| c)
                    .map(|(i, &c)| (i, c, t_out - t_start));
                return Err(stall(StallKind::StepCollapse, t, &y, &ra, &va, worst));
            }
            t = tb;
            ra.copy_from_slice(&rb);
            if at_kink {
                // Past the kink: its velocity after, and the regime the
                // state is in there (a contact's would-be tension jumps
                // with the road velocity).
                cursor.eval(tb + kink_offset_s(tb), &mut scratch, &mut va);
                let (q, qd) = y.split_at(n);
                reg.set_regime(q, qd, &ra, &va);
                stats.breaks += 1;
                next_kink = kinks.next_after(tb + kink_offset_s(tb));
                va_is_past_kink = tb == t_out;
            } else {
                va.copy_from_slice(&vb);
                va_is_past_kink = false;
            }
        }
        if va_is_past_kink {
            // A kink on the output time: the sample reads the road at that
            // time, as every other solver's (whichever side it falls).
            cursor.eval(t_out, &mut scratch, &mut vb);
            sample(t_out, &y, &ra, &vb);
        } else {
            sample(t_out, &y, &ra, &va);
        }
    }
    Ok(stats)
}

/// One piece of [`advance`]: its length `h_s` from time `t_s`, whether it
/// is a whole output step (`grid`: the regime's step matrix may serve), and
/// the switch counters of the output step (all switches, and per switching
/// function).
struct Piece<'c> {
    h_s: f64,
    t_s: f64,
    grid: bool,
    events: &'c mut usize,
    counts: &'c mut [usize],
    /// Pieces of the run cut short by halving so far, and how many are
    /// allowed.
    halved: &'c mut usize,
    halved_budget: usize,
}

/// Advance `y` over `piece` (road set by [`Regimes::set_road`]), switching
/// regimes where a switching function crosses zero; stops early once the
/// output step has more than [`MAX_EVENTS_PER_STEP`] switches.
fn advance(
    reg: &mut Regimes,
    y: &mut Vec<f64>,
    y_new: &mut Vec<f64>,
    piece: &mut Piece<'_>,
    stats: &mut StepStats,
) -> Result<(), StallKind> {
    let n = reg.n;
    let h_s = piece.h_s;
    let mut left = h_s;
    let mut elapsed = 0.0;
    while left > 0.0 {
        let mut h = left;
        // A whole output step of a frequent regime: its step matrix, unless
        // a switching function leaves the regime's sign on the way.
        if left == h_s && piece.grid && reg.cached_step(y, h, y_new) {
            let (q, qd) = y_new.split_at(n);
            if !reg.any_left(q, qd, h) {
                std::mem::swap(y, y_new);
                stats.accepted += 1;
                break;
            }
        }
        loop {
            let (q, qd) = y.split_at(n);
            if reg.series(q, qd, h) {
                break;
            }
            stats.rejected += 1;
            h *= 0.5;
            if h <= MIN_PIECE_REL * (piece.t_s + elapsed).abs().max(1.0) {
                return Err(StallKind::StepCollapse);
            }
        }
        if h < left {
            *piece.halved += 1;
            if *piece.halved > piece.halved_budget {
                return Err(StallKind::Budget {
                    projected_steps: *piece.halved as f64,
                    budget: piece.halved_budget,
                });
            }
        }
        stats.rhs_evals += reg.order;
        let (q, qd) = y_new.split_at_mut(n);
        reg.state_at(h, q, qd);
        let (tau, switch) = match reg.first_switch(h, q, qd) {
            Some((tau, i)) => {
                reg.state_at(tau, q, qd);
                (tau, Some(i))
            }
            None => (h, None),
        };
        std::mem::swap(y, y_new);
        reg.shift_road(tau);
        stats.accepted += 1;
        if let Some(i) = switch {
            reg.positive[i] = !reg.positive[i];
            let e = reg.switches[i].0;
            reg.refreeze(e);
            reg.assemble();
            stats.events += 1;
            *piece.events += 1;
            piece.counts[i] += 1;
            if *piece.events > MAX_EVENTS_PER_STEP {
                return Ok(());
            }
        }
        if tau >= left {
            break;
        }
        left -= tau;
        elapsed += tau;
    }
    Ok(())
}

/// The [`Stall`] of a run stopped at `(t, y)` with road `(r, ṙ)`; the
/// switching function that switched most in the output step, with its
/// count and the time the step had covered, when it chattered.
fn stall(
    kind: StallKind,
    t_s: f64,
    y: &[f64],
    r: &[f64],
    rd: &[f64],
    chattering: Option<(usize, usize, f64)>,
) -> Box<Stall> {
    Box::new(Stall {
        t_s,
        kind,
        mean_step_s: 0.0,
        chattering,
        y: y.to_vec(),
        r: r.to_vec(),
        rd: rd.to_vec(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linalg::Matrix;
    use crate::model::elements::{Element, GroundContact};
    use crate::model::{Dof, Model};
    use crate::statics::{self, StaticSolution};
    use crate::vehicle::Vehicle;

    /// One wheel of mass `m_kg` on a pad of stiffness `k` (no damping), the
    /// four hull and seat DOFs unit masses with no element (they stay at
    /// rest), in static equilibrium under gravity.
    fn wheel_on_pad(m_kg: f64, k: f64) -> Regimes {
        let n = Dof::count(1);
        let g = 9.80665;
        let mut mass_diag = vec![1.0; n];
        mass_diag[Dof::wheel(0).index()] = m_kg;
        let model = Model {
            dof_ids: (0..n).map(|i| format!("dof{i}")).collect(),
            station_names: vec!["W1".to_string()],
            M: Matrix::zeros(n, n),
            C: Matrix::zeros(n, n),
            K: Matrix::zeros(n, n),
            K_r: Matrix::zeros(n, 1),
            C_r: Matrix::zeros(n, 1),
            mass_diag,
            elements: vec![Element::Ground(GroundContact::new(0, "W1", k, 0.0, None))],
            gravity_m_per_s2: g,
        };
        let mut q = vec![0.0; n];
        q[Dof::wheel(0).index()] = -m_kg * g / k;
        let st = StaticSolution {
            q,
            stations: Vec::new(),
            total_weight_n: m_kg * g,
            sum_wheel_loads_n: m_kg * g,
            used_pseudo_inverse: false,
        };
        let fm = ForceModel::new(&model, &st);
        Regimes::compile(&fm, NonlinearOptions::ALL).expect("affine laws")
    }

    /// The closed-form lift-off: a wheel on an undamped pad whose road
    /// starts falling at V from rest follows `z = −V t + (V/ω) sin ωt` while
    /// in contact; the contact force `m g − k (V/ω) sin ωt` reaches zero at
    /// `t* = asin(g / (ω V)) / ω`, and after it the wheel falls freely. The
    /// switch is found on the exact solution to 1e-13 s, and the state 5 ms
    /// later is free fall from the state at t* to 1e-12 m.
    #[test]
    fn lift_off_time_is_the_closed_form() {
        let (m_kg, k, v): (f64, f64, f64) = (100.0, 1e5, 0.5);
        let g = 9.80665;
        let omega = (k / m_kg).sqrt();
        let t_star = (g / (omega * v)).asin() / omega;
        let mut reg = wheel_on_pad(m_kg, k);
        let n = reg.n;
        let w = Dof::wheel(0).index();
        let (mut q, mut qd) = (vec![0.0; n], vec![0.0; n]);
        let (mut q1, mut qd1) = (vec![0.0; n], vec![0.0; n]);
        reg.set_regime(&q, &qd, &[0.0], &[-v]);
        assert!(!reg.positive[0], "in contact at rest");
        let h = 1e-3;
        let mut t = 0.0;
        let found = loop {
            reg.set_road(h, &[-v * t], &[-v], &[-v * (t + h)], &[-v]);
            assert!(reg.series(&q, &qd, h));
            reg.state_at(h, &mut q1, &mut qd1);
            if let Some((tau, i)) = reg.first_switch(h, &q1, &qd1) {
                assert_eq!(i, 0);
                break t + tau;
            }
            std::mem::swap(&mut q, &mut q1);
            std::mem::swap(&mut qd, &mut qd1);
            t += h;
            assert!(t < 0.1, "no lift-off found");
        };
        assert!((found - t_star).abs() < 1e-13, "{found} vs {t_star}");
        // The state at the switch, then 5 ms of free fall in the new regime.
        let tau = found - t;
        reg.state_at(tau, &mut q1, &mut qd1);
        let z_star = -v * t_star + v / omega * (omega * t_star).sin();
        let zd_star = -v + v * (omega * t_star).cos();
        assert!((q1[w] - z_star).abs() < 1e-14 && (qd1[w] - zd_star).abs() < 1e-11);
        reg.shift_road(tau);
        reg.positive[0] = true;
        reg.refreeze(0);
        reg.assemble();
        let dt = 5e-3;
        assert!(reg.series(&q1, &qd1, dt));
        reg.state_at(dt, &mut q, &mut qd);
        let z = z_star + zd_star * dt - 0.5 * g * dt * dt;
        assert!((q[w] - z).abs() < 1e-12, "{} vs {z}", q[w]);
        assert!((qd[w] - (zd_star - g * dt)).abs() < 1e-11);
    }

    fn bmp2() -> Regimes {
        let v = Vehicle::bmp2();
        let m = Model::from_vehicle(&v);
        let st = statics::solve(&v, &m).unwrap();
        let fm = ForceModel::new(&m, &st);
        Regimes::compile(&fm, NonlinearOptions::ALL).expect("the BMP-II is piecewise affine")
    }

    /// A made-up regime: switching function i positive when bit i of `bits`.
    fn set_bits(reg: &mut Regimes, bits: u128) {
        for i in 0..reg.positive.len() {
            reg.positive[i] = bits >> i & 1 == 1;
        }
        for e in 0..reg.elems.len() {
            reg.refreeze(e);
        }
        reg.assemble();
    }

    /// The fast path against its reference: the step matrix of a regime
    /// gives the series solution of the same step, to rounding, for states
    /// and road inputs of any kind.
    #[test]
    fn step_matrix_reproduces_the_series_step() {
        let mut reg = bmp2();
        let (n, m) = (reg.n, reg.m);
        let h = 1e-3;
        for (case, bits) in [0u128, 0b1011, 1 << 20 | 1 << 7, 0x3_0000_0000]
            .into_iter()
            .enumerate()
        {
            set_bits(&mut reg, bits);
            let y: Vec<f64> = (0..2 * n)
                .map(|i| 0.01 * ((i + case) as f64 * 0.7).sin())
                .collect();
            let ra: Vec<f64> = (0..m).map(|s| 0.05 * (s as f64).cos()).collect();
            let va: Vec<f64> = (0..m).map(|s| 0.3 * (s as f64 * 1.3).sin()).collect();
            let rb: Vec<f64> = ra.iter().map(|r| r * 1.1 + 0.001).collect();
            let vb: Vec<f64> = va.iter().map(|v| v * 0.9 - 0.02).collect();
            reg.set_road(h, &ra, &va, &rb, &vb);
            assert!(reg.series(&y[..n], &y[n..], h));
            let mut want = vec![0.0; 2 * n];
            {
                let (q, qd) = want.split_at_mut(n);
                reg.state_at(h, q, qd);
            }
            let matrix = reg.step_matrix(h).expect("converges");
            let mut input = y.clone();
            input.extend_from_slice(reg.rho.as_flattened());
            input.push(1.0);
            let mut got = vec![0.0; 2 * n];
            gemv_col_major(&matrix, &input, &mut got);
            for i in 0..2 * n {
                let tol = 1e-13 * (1.0 + want[i].abs()) * 10.0;
                assert!(
                    (got[i] - want[i]).abs() <= tol,
                    "regime {bits:#x}, entry {i}: {} vs {}",
                    got[i],
                    want[i]
                );
            }
        }
    }

    /// The cache stays within its bounds however many regimes a run visits:
    /// at most [`CACHE_MATRICES`] matrices and [`CACHE_COUNTED`] counted
    /// regimes (plus the one being counted).
    #[test]
    fn regime_cache_is_bounded() {
        let mut reg = bmp2();
        let n = reg.n;
        let h = 1e-3;
        let y = vec![0.0; 2 * n];
        let mut y_new = vec![0.0; 2 * n];
        reg.set_road(h, &[0.0; 12], &[0.0; 12], &[0.0; 12], &[0.0; 12]);
        // Regimes of the six damper directions and a few lifted wheels: many
        // more than the matrices kept, each visited often enough to build.
        for r in 0..(CACHE_MATRICES as u128 + 40) {
            set_bits(&mut reg, r * 0x1_0001);
            for _ in 0..CACHE_AFTER_PIECES {
                reg.cached_step(&y, h, &mut y_new);
            }
            assert!(reg.cache.matrices <= CACHE_MATRICES);
        }
        assert_eq!(reg.cache.matrices, CACHE_MATRICES);
        let built = reg
            .cache
            .entries
            .values()
            .filter(|e| e.matrix.is_some())
            .count();
        assert_eq!(built, CACHE_MATRICES);
        // Many regimes visited once: the counts are bounded too.
        for r in 0..(CACHE_COUNTED as u128 + 500) {
            set_bits(&mut reg, r << 3);
            reg.cached_step(&y, h, &mut y_new);
            assert!(reg.cache.entries.len() <= CACHE_COUNTED + 1);
        }
        assert!(reg.cache.matrices <= CACHE_MATRICES);
        // A matrix of another step is never used.
        assert!(!reg.cached_step(&y, 2e-3, &mut y_new));
    }

    /// Each law's regime form is its tension where the state is in that
    /// regime, and its affine switching functions are its switching
    /// functions, for every element of the BMP-II and every combination of
    /// nonlinearities.
    #[test]
    fn regime_forms_reproduce_the_laws() {
        let v = Vehicle::bmp2();
        let m = Model::from_vehicle(&v);
        let st = statics::solve(&v, &m).unwrap();
        let fm = ForceModel::new(&m, &st);
        let mut checked = 0;
        for bits in 0..8u8 {
            let opts = NonlinearOptions {
                asymmetric_damping: bits & 1 != 0,
                lift_off: bits & 2 != 0,
                bump_stops: bits & 4 != 0,
            };
            for (i, law) in fm.laws.iter().enumerate() {
                let n0 = fm.n0[i];
                let nsw = law.n_switches();
                let mut aff = vec![AffineSwitch::default(); nsw];
                law.switching_affine(opts, n0, &mut aff);
                for k in 0..200 {
                    let d = 0.25 * ((k as f64) * 0.37).sin();
                    let dd = 0.8 * ((k as f64) * 0.91).cos();
                    let mut g = vec![0.0; nsw];
                    law.switching(opts, d, dd, n0, &mut g);
                    let positive: Vec<bool> = g.iter().map(|&x| x > 0.0).collect();
                    for (a, &want) in aff.iter().zip(&g) {
                        assert!((a.at(d, dd) - want).abs() <= 1e-9 * (1.0 + want.abs()));
                    }
                    let f = law.regime(opts, n0, &positive).expect("affine");
                    let want = law.tension(opts, d, dd, n0);
                    let got = f.k * d + f.c * dd + f.n;
                    assert!(
                        (got - want).abs() <= 1e-9 * (1.0 + want.abs()),
                        "element {i} {opts:?}: {got} vs {want}"
                    );
                    checked += 1;
                }
            }
        }
        assert!(checked > 1000);
    }
}
