//! Output channels (names and units) recorded from the simulated state.

use super::forces::ForceModel;
use crate::model::dof::{self, HULL_BOUNCE, HULL_PITCH, HULL_ROLL, SEAT_BOUNCE};
use crate::vehicle::Vehicle;
use serde::Serialize;

/// Physical kind of a channel (selects units and metrics at the edges).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum ChannelKind {
    /// Vertical acceleration, m/s².
    Acceleration,
    /// Angular rate, deg/s.
    AngularRate,
    /// Displacement, m.
    Displacement,
    /// Force, N.
    Force,
    /// A 0/1 state.
    State,
}

impl ChannelKind {
    /// Unit string.
    pub fn unit(self) -> &'static str {
        match self {
            ChannelKind::Acceleration => "m/s^2",
            ChannelKind::AngularRate => "deg/s",
            ChannelKind::Displacement => "m",
            ChannelKind::Force => "N",
            ChannelKind::State => "-",
        }
    }
}

/// One recorded signal.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Channel {
    /// Machine name, e.g. `accel_hull_cg`, `susp_force_L4`.
    pub name: String,
    /// What it measures, e.g. "vertical acceleration of the hull at station L1".
    pub description: String,
    /// Kind (and so unit).
    pub kind: ChannelKind,
    /// Samples on the output time grid.
    pub data: Vec<f64>,
}

impl Channel {
    /// Unit string of the channel.
    pub fn unit(&self) -> &'static str {
        self.kind.unit()
    }
}

/// What one channel is computed from.
#[derive(Clone, Copy, Debug)]
enum Source {
    /// Vertical acceleration of the hull point `(x, y)`: `q̈_Z + x q̈_θ + y q̈_φ`.
    HullPointAccel { x: f64, y: f64 },
    /// Acceleration of a DOF.
    DofAccel(usize),
    /// Rate of a DOF, converted to deg/s.
    DofRateDeg(usize),
    /// Displacement of a DOF.
    DofDisp(usize),
    /// Vertical displacement of the hull point `(x, y)`: `Z + x θ + y φ`.
    HullPointDisp { x: f64, y: f64 },
    /// Dynamic suspension compression of a station: −δ.
    SuspDeflection(usize),
    /// Total suspension force (static + dynamic), compression positive.
    SuspForce(usize),
    /// Total ground contact force, pushing up positive.
    ContactForce(usize),
    /// 1 when the contact force is not positive (lifted, or would lift in the linear model).
    LiftOff(usize),
    /// Road height under a station.
    Road(usize),
    /// Sum of total suspension forces into the hull.
    HullForceTotal,
    /// Dynamic part of the sum.
    HullForceDynamic,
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
        self.qdd.fill(0.0);
        let [d, dd] = &mut self.scratch;
        let (d, dd) = (&mut d[..len], &mut dd[..len]);
        for &ei in elements {
            let e = &fm.elements[ei];
            let law = &fm.packed[ei].law;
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
                *t = law.k * x + law.c * xd;
            }
            for &(j, a) in cpl {
                let j = j.index();
                let t = &self.tension[ei * BLOCK..ei * BLOCK + len];
                axpy(-a, t, &mut self.qdd[j * BLOCK..j * BLOCK + len]);
            }
        }
        for (j, &w) in fm.inv_mass.iter().enumerate() {
            for v in &mut self.qdd[j * BLOCK..j * BLOCK + len] {
                *v *= w;
            }
        }
    }
}

/// [`Block::complete_linear`] compiled for several instruction sets and
/// dispatched at run time: its loops along time vectorise to the widest
/// registers the machine has.
#[multiversion::multiversion(targets(
    "x86_64+avx512f+avx2+fma",
    "x86_64+avx2+fma",
    "aarch64+neon"
))]
fn complete_linear_dispatch(
    block: &mut Block,
    fm: &ForceModel,
    minv_cr: &[(usize, usize, f64)],
    elements: &[usize],
) {
    block.complete_linear_body(fm, minv_cr, elements);
}

/// [`Recorder::flush`] compiled per instruction set (see
/// [`complete_linear_dispatch`]).
#[multiversion::multiversion(targets(
    "x86_64+avx512f+avx2+fma",
    "x86_64+avx2+fma",
    "aarch64+neon"
))]
fn flush_dispatch(rec: &mut Recorder, fm: &ForceModel, block: &mut Block) {
    rec.flush_body(fm, block);
}

/// `y += a x`.
#[inline]
fn axpy(a: f64, x: &[f64], y: &mut [f64]) {
    for (yi, &xi) in y.iter_mut().zip(x) {
        *yi += a * xi;
    }
}

/// Every channel the simulation can record for `vehicle`, in output order:
/// `(name, description, kind)`.
pub fn available(vehicle: &Vehicle) -> Vec<(String, String, ChannelKind)> {
    plan(vehicle)
        .into_iter()
        .map(|(n, d, k, _)| (n, d, k))
        .collect()
}

/// Builds the channel list and fills it block by block.
///
/// Each channel's values for a block come from one loop along time over the
/// block's primitives, appended with one `extend`.
pub(crate) struct Recorder {
    /// Each recorded channel's source, in channel order.
    sources: Vec<Source>,
    pub channels: Vec<Channel>,
}

type Planned = (String, String, ChannelKind, Source);

/// Every channel with its source, in output order.
fn plan(vehicle: &Vehicle) -> Vec<Planned> {
    {
        let mut list: Vec<Planned> = Vec::new();
        let acc = ChannelKind::Acceleration;
        list.push((
            "accel_hull_cg".into(),
            "vertical acceleration of the hull CG".into(),
            acc,
            Source::DofAccel(HULL_BOUNCE),
        ));
        for s in &vehicle.stations {
            list.push((
                format!("accel_hull_{}", s.name),
                format!(
                    "vertical acceleration of the hull at station {} (arm pivot)",
                    s.name
                ),
                acc,
                Source::HullPointAccel {
                    x: s.x_m.value,
                    y: s.y_m.value,
                },
            ));
        }
        for s in &vehicle.sensors {
            list.push((
                format!("accel_sensor_{}", s.name),
                format!("vertical acceleration of the hull at sensor {}", s.name),
                acc,
                Source::HullPointAccel {
                    x: s.x_m.value,
                    y: s.y_m.value,
                },
            ));
        }
        list.push((
            "accel_seat".into(),
            "vertical acceleration of the driver seat".into(),
            acc,
            Source::DofAccel(SEAT_BOUNCE),
        ));
        list.push((
            "accel_seat_floor".into(),
            "vertical acceleration of the hull floor under the seat".into(),
            acc,
            Source::HullPointAccel {
                x: vehicle.seat.x_m.value,
                y: vehicle.seat.y_m.value,
            },
        ));
        for (i, s) in vehicle.stations.iter().enumerate() {
            list.push((
                format!("accel_wheel_{}", s.name),
                format!("vertical acceleration of road wheel {}", s.name),
                acc,
                Source::DofAccel(dof::wheel(i)),
            ));
        }
        list.push((
            "pitch_rate".into(),
            "hull pitch rate (nose up positive)".into(),
            ChannelKind::AngularRate,
            Source::DofRateDeg(HULL_PITCH),
        ));
        list.push((
            "roll_rate".into(),
            "hull roll rate (left up positive)".into(),
            ChannelKind::AngularRate,
            Source::DofRateDeg(HULL_ROLL),
        ));
        list.push((
            "disp_hull_cg".into(),
            "hull CG vertical displacement from static".into(),
            ChannelKind::Displacement,
            Source::DofDisp(HULL_BOUNCE),
        ));
        list.push((
            "disp_seat".into(),
            "seat vertical displacement from static".into(),
            ChannelKind::Displacement,
            Source::DofDisp(SEAT_BOUNCE),
        ));
        list.push((
            "disp_seat_floor".into(),
            "hull floor under the seat, vertical displacement from static".into(),
            ChannelKind::Displacement,
            Source::HullPointDisp {
                x: vehicle.seat.x_m.value,
                y: vehicle.seat.y_m.value,
            },
        ));
        for (i, s) in vehicle.stations.iter().enumerate() {
            list.push((
                format!("road_{}", s.name),
                format!("road height under station {}", s.name),
                ChannelKind::Displacement,
                Source::Road(i),
            ));
        }
        for (i, s) in vehicle.stations.iter().enumerate() {
            list.push((
                format!("susp_defl_{}", s.name),
                format!(
                    "suspension deflection at {} from static, compression positive",
                    s.name
                ),
                ChannelKind::Displacement,
                Source::SuspDeflection(i),
            ));
        }
        for (i, s) in vehicle.stations.iter().enumerate() {
            list.push((
                format!("susp_force_{}", s.name),
                format!(
                    "suspension force at {} including static preload, compression positive",
                    s.name
                ),
                ChannelKind::Force,
                Source::SuspForce(i),
            ));
        }
        for (i, s) in vehicle.stations.iter().enumerate() {
            list.push((
                format!("contact_force_{}", s.name),
                format!(
                    "ground contact force under {} including static load",
                    s.name
                ),
                ChannelKind::Force,
                Source::ContactForce(i),
            ));
        }
        list.push((
            "hull_force_total".into(),
            "sum of suspension forces into the hull, including static".into(),
            ChannelKind::Force,
            Source::HullForceTotal,
        ));
        list.push((
            "hull_force_dyn".into(),
            "sum of suspension forces into the hull, dynamic part".into(),
            ChannelKind::Force,
            Source::HullForceDynamic,
        ));
        for (i, s) in vehicle.stations.iter().enumerate() {
            list.push((
                format!("lift_off_{}", s.name),
                format!(
                    "1 when wheel {} has no ground contact (linear model: would lift)",
                    s.name
                ),
                ChannelKind::State,
                Source::LiftOff(i),
            ));
        }
        list
    }
}

impl Recorder {
    /// The channels named in `select` (all when `None`), in output order,
    /// each with room for `n_samples`.
    ///
    /// # Errors
    /// The first name in `select` that is not a channel of `vehicle`.
    pub fn new(
        vehicle: &Vehicle,
        n_samples: usize,
        select: Option<&[&str]>,
    ) -> Result<Self, String> {
        Self::with_buffers(vehicle, n_samples, select, Vec::new())
    }

    /// As [`Recorder::new`], taking the channels' sample vectors from
    /// `buffers` (emptied, their capacity kept) before allocating new ones.
    ///
    /// # Errors
    /// As [`Recorder::new`].
    pub fn with_buffers(
        vehicle: &Vehicle,
        n_samples: usize,
        select: Option<&[&str]>,
        mut buffers: Vec<Vec<f64>>,
    ) -> Result<Self, String> {
        let list = plan(vehicle);
        if let Some(names) = select {
            if let Some(bad) = names.iter().find(|n| !list.iter().any(|c| c.0 == **n)) {
                return Err((*bad).to_string());
            }
        }
        let mut sources = Vec::new();
        let mut channels = Vec::new();
        for (name, description, kind, src) in list {
            if select.is_some_and(|names| !names.contains(&name.as_str())) {
                continue;
            }
            sources.push(src);
            let data = match buffers.pop() {
                Some(mut v) => {
                    v.clear();
                    v.reserve(n_samples);
                    v
                }
                None => Vec::with_capacity(n_samples),
            };
            channels.push(Channel {
                name,
                description,
                kind,
                data,
            });
        }
        Ok(Self { sources, channels })
    }

    /// The elements whose tensions the recorded channels need: every element
    /// coupled to a DOF whose acceleration is recorded (all of them act on
    /// it), and the suspensions and contacts whose forces are recorded.
    pub fn needed_elements(&self, fm: &ForceModel) -> Vec<usize> {
        let n = fm.n_dofs();
        let mut accel_dof = vec![false; n];
        let mut needed = vec![false; fm.n_elements()];
        for src in &self.sources {
            match *src {
                Source::HullPointAccel { .. } => {
                    for d in [HULL_BOUNCE, HULL_PITCH, HULL_ROLL] {
                        accel_dof[d] = true;
                    }
                }
                Source::DofAccel(d) => accel_dof[d] = true,
                Source::SuspForce(i) => needed[fm.suspension_of[i]] = true,
                Source::ContactForce(i) | Source::LiftOff(i) => needed[fm.contact_of[i]] = true,
                Source::HullForceTotal | Source::HullForceDynamic => {
                    for &e in &fm.suspension_of {
                        needed[e] = true;
                    }
                }
                Source::DofRateDeg(_)
                | Source::DofDisp(_)
                | Source::HullPointDisp { .. }
                | Source::SuspDeflection(_)
                | Source::Road(_) => {}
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

    /// Append the block's samples to every channel and empty the block.
    pub fn flush(&mut self, fm: &ForceModel, block: &mut Block) {
        flush_dispatch(self, fm, block);
    }

    /// [`Recorder::flush`]'s body.
    #[inline(always)]
    fn flush_body(&mut self, fm: &ForceModel, block: &mut Block) {
        let len = block.len;
        let (q, qd, qdd, r, tension) = (&block.q, &block.qd, &block.qdd, &block.r, &block.tension);
        // Total force of element e, compression (pushing up) positive.
        let total = |e: usize| {
            let n0 = fm.packed[e].n0;
            Block::var(tension, e, len).iter().map(move |t| -(n0 + t))
        };
        for (ch, src) in self.channels.iter_mut().zip(&self.sources) {
            let data = &mut ch.data;
            match *src {
                Source::HullPointAccel { x, y } => data.extend(
                    Block::var(qdd, HULL_BOUNCE, len)
                        .iter()
                        .zip(Block::var(qdd, HULL_PITCH, len))
                        .zip(Block::var(qdd, HULL_ROLL, len))
                        .map(|((z, th), ph)| z + x * th + y * ph),
                ),
                Source::DofAccel(d) => data.extend_from_slice(Block::var(qdd, d, len)),
                Source::DofRateDeg(d) => {
                    data.extend(Block::var(qd, d, len).iter().map(|v| v.to_degrees()))
                }
                Source::DofDisp(d) => data.extend_from_slice(Block::var(q, d, len)),
                Source::HullPointDisp { x, y } => data.extend(
                    Block::var(q, HULL_BOUNCE, len)
                        .iter()
                        .zip(Block::var(q, HULL_PITCH, len))
                        .zip(Block::var(q, HULL_ROLL, len))
                        .map(|((z, th), ph)| z + x * th + y * ph),
                ),
                Source::SuspDeflection(i) => {
                    let start = data.len();
                    data.resize(start + len, 0.0);
                    let out = &mut data[start..];
                    let e = &fm.elements[fm.suspension_of[i]];
                    for &(j, a) in e.couplings().as_slice() {
                        axpy(-a, Block::var(q, j.index(), len), out);
                    }
                }
                Source::SuspForce(i) => data.extend(total(fm.suspension_of[i])),
                Source::ContactForce(i) => data.extend(total(fm.contact_of[i])),
                Source::LiftOff(i) => {
                    data.extend(total(fm.contact_of[i]).map(|f| f64::from(u8::from(f <= 0.0))));
                }
                Source::Road(i) => data.extend_from_slice(Block::var(r, i, len)),
                Source::HullForceTotal | Source::HullForceDynamic => {
                    let start = data.len();
                    // Summed from −0.0, the additive identity, as `Iterator::sum` does.
                    data.resize(start + len, -0.0);
                    let out = &mut data[start..];
                    for &e in &fm.suspension_of {
                        let n0 = if matches!(src, Source::HullForceTotal) {
                            fm.packed[e].n0
                        } else {
                            0.0
                        };
                        for (o, t) in out.iter_mut().zip(Block::var(tension, e, len)) {
                            *o += -(n0 + t);
                        }
                    }
                }
            }
        }
        block.len = 0;
    }
}
