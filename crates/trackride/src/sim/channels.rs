//! Output channels (names and units) recorded from the simulated state.

use super::forces::ForceModel;
use super::sink::{ChannelInfo, Rows};
use crate::model::elements::ForceLaw;
use crate::model::outputs::{Output, Term};
use serde::Serialize;

pub use crate::model::outputs::ChannelKind;

/// One recorded signal.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Channel {
    /// Machine name, e.g. `accel_hull_cg`, `susp_force_L4`.
    pub name: String,
    /// What it measures, e.g. "vertical acceleration of the hull at station L1".
    pub description: String,
    /// Kind (and so unit).
    pub kind: ChannelKind,
    /// Samples on the output time grid, in [`Channel::unit`] (SI: rad/s for
    /// an angular rate).
    pub data: Vec<f64>,
}

impl Channel {
    /// SI unit of the samples ([`ChannelKind::unit`]; shown in
    /// [`ChannelKind::display_unit`]).
    pub fn unit(&self) -> &'static str {
        self.kind.unit()
    }
}

/// Samples kept per block: the loops over a block run along time, so they
/// vectorise, and a block's buffers (~110 variables × 128 × 8 bytes) stay in
/// the L2 cache.
pub(crate) const BLOCK: usize = 128;

/// Per-sample primitives of the last up to [`BLOCK`] samples, variable after
/// variable (`q[j * BLOCK + k]` is DOF j at the block's sample k): what every
/// channel is computed from.
pub(crate) struct Block {
    /// Samples held.
    pub len: usize,
    /// DOF displacements, n × BLOCK.
    pub q: Vec<f64>,
    /// DOF velocities, n × BLOCK.
    pub qd: Vec<f64>,
    /// DOF accelerations, n × BLOCK.
    pub qdd: Vec<f64>,
    /// Road heights, m × BLOCK.
    pub r: Vec<f64>,
    /// Road velocities, m × BLOCK.
    pub rd: Vec<f64>,
    /// Dynamic element tensions, elements × BLOCK.
    pub tension: Vec<f64>,
    /// Scratch of one variable's length.
    scratch: [Vec<f64>; 2],
    /// Per DOF, whether the elements evaluated by the last
    /// [`Block::complete_linear`] touch it (its `qdd` row was computed).
    touched: Vec<bool>,
}

impl Block {
    /// Empty buffers for `n_dofs` DOFs, `n_stations` stations and `n_elements` elements.
    pub fn new(n_dofs: usize, n_stations: usize, n_elements: usize) -> Self {
        Self {
            len: 0,
            q: vec![0.0; n_dofs * BLOCK],
            qd: vec![0.0; n_dofs * BLOCK],
            qdd: vec![0.0; n_dofs * BLOCK],
            r: vec![0.0; n_stations * BLOCK],
            rd: vec![0.0; n_stations * BLOCK],
            tension: vec![0.0; n_elements * BLOCK],
            scratch: [vec![0.0; BLOCK], vec![0.0; BLOCK]],
            touched: vec![false; n_dofs],
        }
    }

    /// Whether the block holds [`BLOCK`] samples.
    pub fn is_full(&self) -> bool {
        self.len == BLOCK
    }

    /// Variable `i` of a variable-major buffer, over the samples held.
    #[inline]
    fn var(buf: &[f64], i: usize, len: usize) -> &[f64] {
        &buf[i * BLOCK..i * BLOCK + len]
    }

    /// Store sample `self.len` of every variable given (`None` leaves a
    /// variable to [`Block::complete_linear`]) and count it.
    #[allow(clippy::too_many_arguments)]
    pub fn push(
        &mut self,
        q: &[f64],
        qd: &[f64],
        qdd: Option<&[f64]>,
        r: &[f64],
        rd: &[f64],
        tension: Option<&[f64]>,
    ) {
        let k = self.len;
        let put = |buf: &mut [f64], vals: &[f64]| {
            for (row, &v) in buf.chunks_exact_mut(BLOCK).zip(vals) {
                row[k] = v;
            }
        };
        put(&mut self.q, q);
        put(&mut self.qd, qd);
        if let Some(qdd) = qdd {
            put(&mut self.qdd, qdd);
        }
        put(&mut self.r, r);
        put(&mut self.rd, rd);
        if let Some(t) = tension {
            put(&mut self.tension, t);
        }
        self.len += 1;
    }

    /// For the linear model, turn the stored `p` into `q̇ = p + M⁻¹ C_r r`
    /// along time (what [`Block::complete_linear`] does first).
    fn complete_velocity(&mut self, minv_cr: &[(usize, usize, f64)]) {
        let len = self.len;
        for &(i, s, v) in minv_cr {
            let (src, dst) = (&self.r[s * BLOCK..s * BLOCK + len], i * BLOCK);
            for (d, &x) in self.qd[dst..dst + len].iter_mut().zip(src) {
                *d += v * x;
            }
        }
    }

    /// For the linear model, fill in what [`Block::push`] left out from `q`,
    /// `p` (stored as q̇) and the road, along time:
    /// `q̇ = p + M⁻¹ C_r r`, element tensions `N = k (a·q + b r) + c (a·q̇ + b ṙ)`
    /// and `q̈ = −M⁻¹ Σ a N`; the same sums as [`ForceModel::eval`] with every
    /// nonlinearity off.
    /// Only the elements listed in `elements` are evaluated (see
    /// [`Recorder::needed_elements`]); the tensions of the others and the
    /// accelerations of DOFs they touch are left unspecified.
    pub fn complete_linear(
        &mut self,
        fm: &ForceModel,
        minv_cr: &[(usize, usize, f64)],
        elements: &[usize],
    ) {
        complete_linear_dispatch(self, fm, minv_cr, elements);
    }

    /// [`Block::complete_linear`]'s body, compiled per instruction set.
    #[inline(always)]
    fn complete_linear_body(
        &mut self,
        fm: &ForceModel,
        minv_cr: &[(usize, usize, f64)],
        elements: &[usize],
    ) {
        let len = self.len;
        self.complete_velocity(minv_cr);
        // Only the rows of q̈ the evaluated elements touch are summed (and
        // zeroed first); the others are left as they are, unspecified.
        self.touched.fill(false);
        for &ei in elements {
            for &(j, _) in fm.elements[ei].couplings().as_slice() {
                let j = j.index();
                if !self.touched[j] {
                    self.touched[j] = true;
                    self.qdd[j * BLOCK..j * BLOCK + len].fill(0.0);
                }
            }
        }
        let [d, dd] = &mut self.scratch;
        let (d, dd) = (&mut d[..len], &mut dd[..len]);
        for &ei in elements {
            let e = &fm.elements[ei];
            let (k, c) = fm.laws[ei].linear();
            d.fill(0.0);
            dd.fill(0.0);
            let cpl = e.couplings().as_slice();
            for &(j, a) in cpl {
                axpy(a, Self::var(&self.q, j.index(), len), d);
                axpy(a, Self::var(&self.qd, j.index(), len), dd);
            }
            if let Some((s, b)) = e.road() {
                axpy(b, Self::var(&self.r, s, len), d);
                axpy(b, Self::var(&self.rd, s, len), dd);
            }
            let t = &mut self.tension[ei * BLOCK..ei * BLOCK + len];
            for ((t, &x), &xd) in t.iter_mut().zip(d.iter()).zip(dd.iter()) {
                *t = k * x + c * xd;
            }
            for &(j, a) in cpl {
                let j = j.index();
                let t = &self.tension[ei * BLOCK..ei * BLOCK + len];
                axpy(-a, t, &mut self.qdd[j * BLOCK..j * BLOCK + len]);
            }
        }
        for (j, &w) in fm.inv_mass.iter().enumerate() {
            if !self.touched[j] {
                continue;
            }
            for v in &mut self.qdd[j * BLOCK..j * BLOCK + len] {
                *v *= w;
            }
        }
    }
}

super::targets::multiversioned! {
/// [`Block::complete_linear`] compiled for several instruction sets and
/// dispatched at run time: its loops along time vectorise to the widest
/// registers the machine has.
fn complete_linear_dispatch(
    block: &mut Block,
    fm: &ForceModel,
    minv_cr: &[(usize, usize, f64)],
    elements: &[usize],
) {
    block.complete_linear_body(fm, minv_cr, elements);
}
}

super::targets::multiversioned! {
/// [`Recorder::flush`] compiled per instruction set (see
/// [`complete_linear_dispatch`]).
fn flush_dispatch(rec: &mut Recorder, fm: &ForceModel, block: &mut Block) {
    rec.flush_body(fm, block);
}
}

/// `y += a x`.
#[inline]
fn axpy(a: f64, x: &[f64], y: &mut [f64]) {
    for (yi, &xi) in y.iter_mut().zip(x) {
        *yi += a * xi;
    }
}

/// Computes the recorded channels block by block.
///
/// Each channel's values for a block come from one loop along time per term
/// of its [`Output`] over the block's primitives.
pub(crate) struct Recorder {
    /// Each recorded channel's definition, in channel order.
    outputs: Vec<Output>,
    /// What each recorded channel is, in channel order.
    pub info: Vec<ChannelInfo>,
    /// The last flushed block's values, channel after channel
    /// (`values[c * BLOCK + k]`).
    values: Vec<f64>,
}

impl Recorder {
    /// The channels of `outputs` named in `select` (all when `None`), in
    /// output order.
    ///
    /// # Errors
    /// The first name in `select` that is not one of `outputs`.
    pub fn new(outputs: &[Output], select: Option<&[&str]>) -> Result<Self, String> {
        if let Some(names) = select {
            if let Some(bad) = names
                .iter()
                .find(|n| !outputs.iter().any(|o| o.name == **n))
            {
                return Err((*bad).to_string());
            }
        }
        let kept: Vec<Output> = outputs
            .iter()
            .filter(|o| select.is_none_or(|names| names.contains(&o.name.as_str())))
            .cloned()
            .collect();
        let info = kept
            .iter()
            .map(|o| ChannelInfo {
                name: o.name.clone(),
                description: o.description.clone(),
                kind: o.kind,
            })
            .collect();
        Ok(Self {
            values: vec![0.0; kept.len() * BLOCK],
            outputs: kept,
            info,
        })
    }

    /// The values of the last [`Recorder::flush`], `len` rows of them.
    pub fn rows<'a>(&'a self, first: usize, time_s: &'a [f64]) -> Rows<'a> {
        Rows {
            first,
            time_s,
            values: &self.values,
            stride: BLOCK,
        }
    }

    /// The elements whose tensions the recorded channels need: every element
    /// coupled to a DOF whose acceleration is recorded (all of them act on
    /// it), and the suspensions and contacts whose forces are recorded.
    pub fn needed_elements(&self, fm: &ForceModel) -> Vec<usize> {
        let n = fm.n_dofs();
        let mut accel_dof = vec![false; n];
        let mut needed = vec![false; fm.n_elements()];
        for o in &self.outputs {
            for t in &o.terms {
                match *t {
                    Term::Qdd(d, _) => accel_dof[d.index()] = true,
                    Term::Force { element, .. } => needed[element] = true,
                    Term::Q(..) | Term::Qd(..) | Term::Road(..) => {}
                }
            }
        }
        for (i, e) in fm.elements.iter().enumerate() {
            if e.couplings()
                .as_slice()
                .iter()
                .any(|&(j, _)| accel_dof[j.index()])
            {
                needed[i] = true;
            }
        }
        (0..needed.len()).filter(|&i| needed[i]).collect()
    }

    /// Compute every channel over the block's samples (read them with
    /// [`Recorder::rows`]) and empty the block.
    pub fn flush(&mut self, fm: &ForceModel, block: &mut Block) {
        flush_dispatch(self, fm, block);
    }

    /// [`Recorder::flush`]'s body: every output's sum along time, then its
    /// indicator. An output of up to four DOF or road terms (and a starting
    /// constant), or of one force term, is summed in one pass
    /// ([`one_pass`]); any other term after term, the same sums in the same
    /// order.
    #[inline(always)]
    fn flush_body(&mut self, fm: &ForceModel, block: &mut Block) {
        let len = block.len;
        for (c, o) in self.outputs.iter().enumerate() {
            let out = &mut self.values[c * BLOCK..c * BLOCK + len];
            if !one_pass(o, fm, block, out) {
                out.fill(o.constant.unwrap_or(0.0));
                for (k, t) in o.terms.iter().enumerate() {
                    let first = k == 0 && o.constant.is_none();
                    match *t {
                        Term::Force {
                            element,
                            weight,
                            with_static,
                        } => {
                            let n0 = if with_static { fm.n0[element] } else { 0.0 };
                            let t = Block::var(&block.tension, element, len);
                            if first {
                                for (o, &t) in out.iter_mut().zip(t) {
                                    *o = weight * (n0 + t);
                                }
                            } else {
                                for (o, &t) in out.iter_mut().zip(t) {
                                    *o += weight * (n0 + t);
                                }
                            }
                        }
                        _ => {
                            let (a, x) = plain_term(t, block).expect("not a force term");
                            term(first, a, x, out);
                        }
                    }
                }
            }
            if o.indicator {
                for v in out.iter_mut() {
                    *v = f64::from(u8::from(*v <= 0.0));
                }
            }
        }
        block.len = 0;
    }
}

/// A DOF or road term as `(a, x)` over the block's samples (`None` for a
/// force term).
#[inline(always)]
fn plain_term<'b>(t: &Term, block: &'b Block) -> Option<(f64, &'b [f64])> {
    let len = block.len;
    Some(match *t {
        Term::Q(j, a) => (a, Block::var(&block.q, j.index(), len)),
        Term::Qd(j, a) => (a, Block::var(&block.qd, j.index(), len)),
        Term::Qdd(j, a) => (a, Block::var(&block.qdd, j.index(), len)),
        Term::Road(s, b) => (b, Block::var(&block.r, s, len)),
        Term::Force { .. } => return None,
    })
}

/// Write output `o` over the block into `out` in one pass along time when
/// it is up to four DOF or road terms (from its constant, if any) or one
/// force term; `false` (nothing written) otherwise. The sum runs term
/// after term in order, as the term-by-term loops do.
#[inline(always)]
fn one_pass(o: &Output, fm: &ForceModel, block: &Block, out: &mut [f64]) -> bool {
    let len = block.len;
    if let (
        None,
        [
            Term::Force {
                element,
                weight,
                with_static,
            },
        ],
    ) = (o.constant, o.terms.as_slice())
    {
        let n0 = if *with_static { fm.n0[*element] } else { 0.0 };
        let w = *weight;
        let t = Block::var(&block.tension, *element, len);
        for (o, &t) in out.iter_mut().zip(t) {
            *o = w * (n0 + t);
        }
        return true;
    }
    let mut terms: [(f64, &[f64]); 4] = [(0.0, &[]); 4];
    if o.terms.is_empty() || o.terms.len() > terms.len() {
        return false;
    }
    for (slot, t) in terms.iter_mut().zip(&o.terms) {
        match plain_term(t, block) {
            Some(p) => *slot = p,
            None => return false,
        }
    }
    match o.terms.len() {
        1 => sum_terms::<1>(o.constant, &terms, len, out),
        2 => sum_terms::<2>(o.constant, &terms, len, out),
        3 => sum_terms::<3>(o.constant, &terms, len, out),
        _ => sum_terms::<4>(o.constant, &terms, len, out),
    }
    true
}

/// Write `c + Σ_k a_k x_k` (or without `c`), summed left to right, for
/// the first `N` of `terms` over `len` samples (one zipped pass along time,
/// which the compiler vectorises).
#[inline(always)]
fn sum_terms<const N: usize>(
    constant: Option<f64>,
    terms: &[(f64, &[f64]); 4],
    len: usize,
    out: &mut [f64],
) {
    let [(a0, x0), (a1, x1), (a2, x2), (a3, x3)] = terms.map(|(a, x)| (a, &x[..x.len().min(len)]));
    // One zipped pass per shape; `$head` is the first term (plus the
    // constant), kept out of the loop's branches so the pass vectorises.
    macro_rules! pass {
        ($v0:ident => $head:expr) => {{
            let put = |(o, v): (&mut f64, f64)| *o = v;
            match N {
                1 => out
                    .iter_mut()
                    .zip(x0.iter().map(|&$v0| $head))
                    .for_each(put),
                2 => out
                    .iter_mut()
                    .zip(x0.iter().zip(x1).map(|(&$v0, &v1)| $head + a1 * v1))
                    .for_each(put),
                3 => out
                    .iter_mut()
                    .zip(
                        x0.iter()
                            .zip(x1)
                            .zip(x2)
                            .map(|((&$v0, &v1), &v2)| $head + a1 * v1 + a2 * v2),
                    )
                    .for_each(put),
                _ => out
                    .iter_mut()
                    .zip(
                        x0.iter()
                            .zip(x1)
                            .zip(x2)
                            .zip(x3)
                            .map(|(((&$v0, &v1), &v2), &v3)| $head + a1 * v1 + a2 * v2 + a3 * v3),
                    )
                    .for_each(put),
            }
        }};
    }
    match constant {
        Some(c) => pass!(v0 => c + a0 * v0),
        None => pass!(v0 => a0 * v0),
    }
}

/// `out = a x` (`first`) or `out += a x`, along time.
#[inline(always)]
fn term(first: bool, a: f64, x: &[f64], out: &mut [f64]) {
    if first {
        for (o, &v) in out.iter_mut().zip(x) {
            *o = a * v;
        }
    } else {
        axpy(a, x, out);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Model;
    use crate::sim::LinearDiscretization;
    use crate::statics;
    use crate::vehicle::Vehicle;

    /// `complete_linear` along time gives, sample by sample, what the plain
    /// formulas give: `q̇ = p + M⁻¹ C_r r`, `N = k δ + c δ̇` per element and
    /// `q̈ = −M⁻¹ Σ a N`.
    #[test]
    fn complete_linear_matches_the_plain_reference() {
        let v = Vehicle::bmp2();
        let m = Model::from_vehicle(&v);
        let st = statics::solve(&v, &m).unwrap();
        let fm = ForceModel::new(&m, &st);
        let disc = LinearDiscretization::new(&m, 1e-3).unwrap();
        let (n, ns) = (m.n_dofs(), m.n_stations());
        let mut block = Block::new(n, ns, fm.n_elements());
        let samples: Vec<[Vec<f64>; 4]> = (0..BLOCK - 3)
            .map(|k| {
                let t = k as f64 * 0.01;
                [
                    (0..n).map(|j| 0.03 * (t + j as f64).sin()).collect(),
                    (0..n).map(|j| 0.4 * (1.7 * t + j as f64).cos()).collect(),
                    (0..ns).map(|i| 0.05 * (2.0 * t + i as f64).sin()).collect(),
                    (0..ns).map(|i| 0.1 * (2.0 * t + i as f64).cos()).collect(),
                ]
            })
            .collect();
        for [q, p, r, rd] in &samples {
            block.push(q, p, None, r, rd, None);
        }
        let all: Vec<usize> = (0..fm.n_elements()).collect();
        block.complete_linear(&fm, disc.minv_cr(), &all);
        for (k, [q, p, r, rd]) in samples.iter().enumerate() {
            let mut qd = p.clone();
            for i in 0..n {
                for s in 0..ns {
                    qd[i] += m.C_r[(i, s)] / m.mass_diag[i] * r[s];
                }
            }
            let mut force = vec![0.0; n];
            for (e_i, e) in m.elements.iter().enumerate() {
                let (d, dd) = (e.stretch(q, r), e.stretch(&qd, rd));
                let want = e.stiffness_n_per_m() * d + e.damping_n_s_per_m() * dd;
                let got = block.tension[e_i * BLOCK + k];
                assert!(
                    (got - want).abs() <= 1e-9 * (1.0 + want.abs()),
                    "{}",
                    e.label()
                );
                for &(j, a) in e.couplings().as_slice() {
                    force[j.index()] -= a * want;
                }
            }
            for j in 0..n {
                assert!((block.qd[j * BLOCK + k] - qd[j]).abs() <= 1e-12 * (1.0 + qd[j].abs()));
                let want = force[j] / m.mass_diag[j];
                let got = block.qdd[j * BLOCK + k];
                assert!((got - want).abs() <= 1e-9 * (1.0 + want.abs()), "q̈[{j}]");
            }
        }
    }
}
