//! Adaptive Dormand–Prince 5(4) integration of the nonlinear model
//! (docs/model.md §4.3) with error control, dense output onto the output grid and
//! location of force-law switches (contact, damper direction, stops).
//!
//! Coefficients: Dormand & Prince (1980); dense output of order 4 after
//! Hairer, Nørsett & Wanner, *Solving ODEs I*, §II.6.

use super::forces::{ForceModel, Kinematics, NonlinearOptions};
use super::linear::flush_tiny;
use super::road::{RoadCursor, RoadInput};
use serde::Serialize;

/// Most steps (accepted plus rejected) of any run, whatever its length.
pub const MAX_STEPS: usize = 50_000_000;

/// Steps a run may take per step of the largest size `h_max` it could
/// take: normal runs take 1–3 (the step shortened on bumps, switches and
/// rejections), so 20 is spent only by a model too stiff for the solver.
pub const STEPS_PER_H_MAX: f64 = 20.0;

/// Steps every run may take besides [`STEPS_PER_H_MAX`] per `h_max`.
pub const BASE_STEPS: f64 = 1e6;

/// Steps after which the progress of a run is measured: when, at the pace of
/// the last two windows of this many steps, the run would exceed its
/// budget, it stops (about a second of computing for the BMP-II).
pub const PROGRESS_WINDOW: usize = 100_000;

/// Real-axis stability limit of Dormand–Prince 5(4): `|R(z)| ≤ 1` on
/// `[−3.31, 0]`; a step longer than `3.3 / rate` is unstable for a motion of
/// that rate.
pub const STABILITY_LIMIT: f64 = 3.3;

/// Step budget of a run of `t_end_s` with largest step `h_max_s`:
/// `min(MAX_STEPS, STEPS_PER_H_MAX · ⌈t_end / h_max⌉ + BASE_STEPS)`.
pub fn step_budget(t_end_s: f64, h_max_s: f64) -> usize {
    let b = STEPS_PER_H_MAX * (t_end_s / h_max_s).ceil() + BASE_STEPS;
    if b.is_finite() {
        (b as usize).min(MAX_STEPS)
    } else {
        MAX_STEPS
    }
}

/// Error-control settings.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Tolerances {
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance (m, rad, m/s, rad/s alike).
    pub atol: f64,
    /// Largest step, s.
    pub h_max_s: f64,
}

impl Default for Tolerances {
    fn default() -> Self {
        Self {
            rtol: 1e-6,
            atol: 1e-9,
            h_max_s: 5e-3,
        }
    }
}

/// Step statistics of a nonlinear run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct StepStats {
    /// Accepted steps.
    pub accepted: usize,
    /// Rejected steps (error too large).
    pub rejected: usize,
    /// Steps shortened to land on a force-law switch.
    pub events: usize,
    /// Steps ended on a road slope break (bump edge).
    pub breaks: usize,
    /// Right-hand-side evaluations.
    pub rhs_evals: usize,
    /// Smallest accepted step, s.
    pub h_min_s: f64,
    /// Largest accepted step, s.
    pub h_max_s: f64,
}

const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

/// Where [`System`] reads the road: the course through a cursor, or a
/// linear hold `r(t) = r₀ + ṙ₀ (t − t₀)` over one communication step
/// ([`super::stepper`]).
pub(crate) enum RoadSource<'a> {
    /// The course, station by station ([`RoadCursor::eval`]).
    Course(RoadCursor<'a, 'a>),
    /// Heights `r0` (m) at `t0_s` with constant velocities `rd0` (m/s).
    Held {
        t0_s: f64,
        r0: Vec<f64>,
        rd0: Vec<f64>,
    },
}

impl RoadSource<'_> {
    /// Road heights and velocities at `t`.
    fn eval(&mut self, t: f64, r: &mut [f64], rd: &mut [f64]) {
        match self {
            RoadSource::Course(c) => c.eval(t, r, rd),
            RoadSource::Held { t0_s, r0, rd0 } => {
                let tau = t - *t0_s;
                for i in 0..r0.len() {
                    r[i] = r0[i] + rd0[i] * tau;
                    rd[i] = rd0[i];
                }
            }
        }
    }
}

/// The ODE `ẏ = f(t, y)`, `y = [q, q̇]`, with scratch buffers.
pub(crate) struct System<'a> {
    pub fm: &'a ForceModel,
    pub road: RoadSource<'a>,
    pub opts: NonlinearOptions,
    /// Forces in the suspension units, N, compression positive, one per
    /// station ([`ForceModel::add_unit_forces`]); empty for none.
    pub unit_forces_n: Vec<f64>,
    pub r: Vec<f64>,
    pub rd: Vec<f64>,
    pub tension: Vec<f64>,
    pub evals: usize,
}

impl<'a> System<'a> {
    pub fn new(fm: &'a ForceModel, road: &'a RoadInput<'a>, opts: NonlinearOptions) -> Self {
        Self::with_source(
            fm,
            RoadSource::Course(road.cursor()),
            road.n_stations(),
            opts,
        )
    }

    /// A system reading the road from `road` under `m` stations.
    pub fn with_source(
        fm: &'a ForceModel,
        road: RoadSource<'a>,
        m: usize,
        opts: NonlinearOptions,
    ) -> Self {
        Self {
            fm,
            road,
            opts,
            unit_forces_n: Vec::new(),
            r: vec![0.0; m],
            rd: vec![0.0; m],
            tension: vec![0.0; fm.n_elements()],
            evals: 0,
        }
    }

    fn n(&self) -> usize {
        self.fm.n_dofs()
    }

    /// `dy = f(t, y)`; leaves r, ṙ and tensions at t in the scratch buffers.
    pub fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]) {
        let n = self.n();
        self.road.eval(t, &mut self.r, &mut self.rd);
        let (q, qd) = y.split_at(n);
        dy[..n].copy_from_slice(qd);
        let (_, qdd) = dy.split_at_mut(n);
        let s = Kinematics {
            q,
            qd,
            r: &self.r,
            rd: &self.rd,
        };
        self.fm.eval(self.opts, s, &mut self.tension, qdd);
        if !self.unit_forces_n.is_empty() {
            self.fm
                .add_unit_forces(&self.unit_forces_n, &mut self.tension, qdd);
        }
        self.evals += 1;
    }

    fn switching(&mut self, t: f64, y: &[f64], out: &mut [f64]) {
        let n = self.n();
        self.road.eval(t, &mut self.r, &mut self.rd);
        self.fm
            .switching(self.opts, &y[..n], &y[n..], &self.r, &self.rd, out);
    }
}

/// Why [`integrate`] stopped before the end.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum StallKind {
    /// The step fell to the time resolution at `t` (tolerances unreachable).
    StepCollapse,
    /// At its pace over the last windows the run needs `projected_steps`,
    /// more than `budget`.
    Budget {
        /// Steps the whole run would take at that pace.
        projected_steps: f64,
        /// The budget ([`step_budget`]).
        budget: usize,
    },
}

/// Where and why [`integrate`] stopped early.
#[derive(Clone, Debug)]
pub(crate) struct Stall {
    /// Simulated time reached, s.
    pub t_s: f64,
    /// The reason.
    pub kind: StallKind,
    /// Mean step over the last window, s.
    pub mean_step_s: f64,
    /// The switching function that changed sign most often in the last
    /// window, with its count and the simulated time the window spans, when
    /// switches made at least a tenth of the window's steps.
    pub chattering: Option<(usize, usize, f64)>,
    /// The state `[q, q̇]` reached.
    pub y: Vec<f64>,
    /// Road heights and velocities under the stations then, m and m/s.
    pub r: Vec<f64>,
    /// See `r`.
    pub rd: Vec<f64>,
}

/// Dense-output coefficients of the last accepted step.
struct Dense {
    t0: f64,
    h: f64,
    r1: Vec<f64>,
    r2: Vec<f64>,
    r3: Vec<f64>,
    r4: Vec<f64>,
    r5: Vec<f64>,
}

impl Dense {
    fn new(ns: usize) -> Self {
        Self {
            t0: 0.0,
            h: 0.0,
            r1: vec![0.0; ns],
            r2: vec![0.0; ns],
            r3: vec![0.0; ns],
            r4: vec![0.0; ns],
            r5: vec![0.0; ns],
        }
    }

    /// `y(t0 + θ h)`.
    fn eval(&self, theta: f64, out: &mut [f64]) {
        let t1 = 1.0 - theta;
        for i in 0..out.len() {
            out[i] = self.r1[i]
                + theta * (self.r2[i] + t1 * (self.r3[i] + theta * (self.r4[i] + t1 * self.r5[i])));
        }
    }
}

/// The progress monitor of [`integrate`]: steps and time at the start of
/// the window, sign changes of each switching function in it, windows in a
/// row over budget.
struct Monitor {
    budget: usize,
    win_steps: usize,
    win_t: f64,
    win_switches: Vec<usize>,
    over_budget: u32,
}

impl Monitor {
    fn new(budget: usize, n_switch: usize, t0: f64) -> Self {
        Self {
            budget,
            win_steps: 0,
            win_t: t0,
            win_switches: vec![0; n_switch],
            over_budget: 0,
        }
    }

    /// Before a step at `t` after `steps` steps: why the run must stop, if
    /// it must (the budget is spent, or at the pace of the last two windows
    /// it would be); starts a new window every [`PROGRESS_WINDOW`] steps.
    fn check(&mut self, steps: usize, t: f64, t_end: f64) -> Option<StallKind> {
        if steps >= self.budget {
            return Some(StallKind::Budget {
                projected_steps: steps as f64,
                budget: self.budget,
            });
        }
        if steps - self.win_steps >= PROGRESS_WINDOW {
            let pace = (steps - self.win_steps) as f64 / (t - self.win_t);
            let projected_steps = steps as f64 + (t_end - t) * pace;
            // Not finite (infinite) when the window made no progress at all.
            let within = projected_steps.is_finite() && projected_steps <= self.budget as f64;
            self.over_budget = if within { 0 } else { self.over_budget + 1 };
            if self.over_budget >= 2 {
                return Some(StallKind::Budget {
                    projected_steps,
                    budget: self.budget,
                });
            }
            (self.win_steps, self.win_t) = (steps, t);
            self.win_switches.fill(0);
        }
        None
    }

    /// Count the switching functions whose sign differs between `g_old` and `g_new`.
    fn count_switches(&mut self, g_old: &[f64], g_new: &[f64]) {
        for ((c, a), b) in self.win_switches.iter_mut().zip(g_old).zip(g_new) {
            *c += usize::from((*a > 0.0) != (*b > 0.0));
        }
    }

    /// The [`Stall`] of a run stopped at `(t, y)` after `steps` steps.
    fn stall(
        &self,
        sys: &mut System,
        kind: StallKind,
        t: f64,
        y: &[f64],
        steps: usize,
    ) -> Box<Stall> {
        sys.road.eval(t, &mut sys.r, &mut sys.rd);
        let steps = steps - self.win_steps;
        let span = t - self.win_t;
        let chattering = self
            .win_switches
            .iter()
            .enumerate()
            .max_by_key(|&(_, &c)| c)
            .filter(|&(_, &c)| c > 0 && 10 * c >= steps)
            .map(|(i, &c)| (i, c, span));
        Box::new(Stall {
            t_s: t,
            kind,
            mean_step_s: if steps > 0 { span / steps as f64 } else { 0.0 },
            chattering,
            y: y.to_vec(),
            r: sys.r.clone(),
            rd: sys.rd.clone(),
        })
    }
}

/// The stages of a Dormand–Prince step and its scratch.
struct Stages {
    k: [Vec<f64>; 7],
    y_stage: Vec<f64>,
}

impl Stages {
    /// One step of size `h` from `(t, y)` (`k[0]` = f(t, y)): `y_new` and
    /// the error norm `‖e / (atol + rtol max(|y|, |y_new|))‖_rms`.
    fn step(
        &mut self,
        sys: &mut System,
        tol: Tolerances,
        t: f64,
        h: f64,
        y: &[f64],
        y_new: &mut [f64],
    ) -> f64 {
        let ns = y.len();
        let Self { k, y_stage } = self;
        macro_rules! stage {
            ($dst:expr, $c:expr, $($a:expr, $ki:expr),+) => {{
                for i in 0..ns {
                    let mut s = 0.0;
                    $( s += $a * k[$ki][i]; )+
                    y_stage[i] = y[i] + h * s;
                }
                let mut tmp = std::mem::take(&mut k[$dst]);
                sys.rhs(t + $c * h, y_stage, &mut tmp);
                k[$dst] = tmp;
            }};
        }
        stage!(1, C2, A21, 0);
        stage!(2, C3, A31, 0, A32, 1);
        stage!(3, C4, A41, 0, A42, 1, A43, 2);
        stage!(4, C5, A51, 0, A52, 1, A53, 2, A54, 3);
        stage!(5, 1.0, A61, 0, A62, 1, A63, 2, A64, 3, A65, 4);
        for i in 0..ns {
            y_new[i] = y[i]
                + h * (A71 * k[0][i]
                    + A73 * k[2][i]
                    + A74 * k[3][i]
                    + A75 * k[4][i]
                    + A76 * k[5][i]);
        }
        {
            let mut tmp = std::mem::take(&mut k[6]);
            sys.rhs(t + h, y_new, &mut tmp);
            k[6] = tmp;
        }
        let mut err2 = 0.0;
        for i in 0..ns {
            let e = h
                * (E1 * k[0][i]
                    + E3 * k[2][i]
                    + E4 * k[3][i]
                    + E5 * k[4][i]
                    + E6 * k[5][i]
                    + E7 * k[6][i]);
            let sc = tol.atol + tol.rtol * y[i].abs().max(y_new[i].abs());
            err2 += (e / sc) * (e / sc);
        }
        (err2 / ns as f64).sqrt()
    }

    /// The dense output of the accepted step `(t, y) → (t + h, y_new)`.
    fn dense(&self, dense: &mut Dense, t: f64, h: f64, y: &[f64], y_new: &[f64]) {
        let k = &self.k;
        dense.t0 = t;
        dense.h = h;
        for i in 0..y.len() {
            let dy = y_new[i] - y[i];
            let bspl = h * k[0][i] - dy;
            dense.r1[i] = y[i];
            dense.r2[i] = dy;
            dense.r3[i] = bspl;
            dense.r4[i] = dy - h * k[6][i] - bspl;
            dense.r5[i] = h
                * (D1 * k[0][i]
                    + D3 * k[2][i]
                    + D4 * k[3][i]
                    + D5 * k[4][i]
                    + D6 * k[5][i]
                    + D7 * k[6][i]);
        }
    }
}

/// Scratch of the event search: switching functions at the bracket ends
/// and the trial point, and the state there.
struct EventSearch {
    g_mid: Vec<f64>,
    g_lo: Vec<f64>,
    g_hi: Vec<f64>,
    y_out: Vec<f64>,
}

impl EventSearch {
    /// The step fraction `hi` at which the first switching function to
    /// change sign between `g_old` (at t) and `g_new` (at t + h) has
    /// changed, the bracket narrowed to `(hi − lo) h < 1 ns` by regula falsi
    /// on the function that crosses first, and by bisection once the upper
    /// end was kept twice in a row (the one-sided stall of regula falsi).
    fn first_switch(
        &mut self,
        sys: &mut System,
        dense: &Dense,
        t: f64,
        h: f64,
        g_old: &[f64],
        g_new: &[f64],
    ) -> f64 {
        let (mut lo, mut hi) = (0.0_f64, 1.0_f64);
        self.g_lo.copy_from_slice(g_old);
        self.g_hi.copy_from_slice(g_new);
        let mut kept_hi = 0u32;
        for _ in 0..60 {
            if (hi - lo) * h < 1e-9 {
                break;
            }
            let mid = first_crossing(&self.g_lo, &self.g_hi, lo, hi, kept_hi >= 2);
            dense.eval(mid, &mut self.y_out);
            sys.switching(t + mid * h, &self.y_out, &mut self.g_mid);
            if changed(g_old, &self.g_mid) {
                hi = mid;
                self.g_hi.copy_from_slice(&self.g_mid);
                kept_hi = 0;
            } else {
                lo = mid;
                self.g_lo.copy_from_slice(&self.g_mid);
                kept_hi += 1;
            }
        }
        hi
    }
}

/// Integrate from rest (y = 0) over `[0, t_end]` and call `sample(t, y)` at
/// every output time `k · dt_out`, in order.
///
/// # Errors
/// A [`Stall`] when the step collapses to the time resolution, when the run
/// reaches its [`step_budget`], or when at its pace over the last two
/// [`PROGRESS_WINDOW`]s it would exceed it.
pub(crate) fn integrate(
    sys: &mut System,
    tol: Tolerances,
    t_end: f64,
    dt_out: f64,
    n_samples: usize,
    breakpoints: &[f64],
    sample: impl FnMut(&mut System, f64, &[f64]),
) -> Result<StepStats, Box<Stall>> {
    let y0 = vec![0.0; 2 * sys.n()];
    integrate_from(
        sys,
        tol,
        (0.0, &y0),
        t_end,
        dt_out,
        n_samples,
        breakpoints,
        sample,
    )
}

/// As [`integrate`], from the state `start = (t₀, y₀)` over `[t₀, t_end]`,
/// with output times `t₀ + k · dt_out`.
///
/// # Errors
/// As [`integrate`].
#[allow(clippy::too_many_arguments)]
pub(crate) fn integrate_from(
    sys: &mut System,
    tol: Tolerances,
    start: (f64, &[f64]),
    t_end: f64,
    dt_out: f64,
    n_samples: usize,
    breakpoints: &[f64],
    mut sample: impl FnMut(&mut System, f64, &[f64]),
) -> Result<StepStats, Box<Stall>> {
    let ns = 2 * sys.n();
    let nsw = sys.fm.n_switch;
    let (t0, y0) = start;
    let mut y = y0.to_vec();
    let mut y_new = vec![0.0; ns];
    let mut st = Stages {
        k: std::array::from_fn(|_| vec![0.0; ns]),
        y_stage: vec![0.0; ns],
    };
    let mut g_old = vec![0.0; nsw];
    let mut g_new = vec![0.0; nsw];
    let mut search = EventSearch {
        g_mid: vec![0.0; nsw],
        g_lo: vec![0.0; nsw],
        g_hi: vec![0.0; nsw],
        y_out: vec![0.0; ns],
    };
    let mut dense = Dense::new(ns);
    let mut y_out = vec![0.0; ns];
    let mut stats = StepStats {
        h_min_s: f64::INFINITY,
        ..StepStats::default()
    };

    let mut t = t0;
    sys.rhs(t, &y, &mut st.k[0]);
    sys.switching(t, &y, &mut g_old);
    sample(sys, t0, &y);
    let mut next_out = 1;
    let mut h = dt_out.min(tol.h_max_s).min(1e-3);
    let mut landing = false;
    let mut last_rejected = false;
    let mut next_bp = 0;
    let mut monitor = Monitor::new(step_budget(t_end - t0, tol.h_max_s), nsw, t0);

    while t < t_end && next_out < n_samples {
        let steps = stats.accepted + stats.rejected;
        if let Some(kind) = monitor.check(steps, t, t_end) {
            return Err(monitor.stall(sys, kind, t, &y, steps));
        }
        h = h.min(tol.h_max_s).min(t_end - t);
        // End the step on the next road slope break rather than across it
        // (breaks closer than the time resolution count as passed).
        let t_resolution = 10.0 * f64::EPSILON * t.abs();
        while next_bp < breakpoints.len() && breakpoints[next_bp] <= t + t_resolution {
            next_bp += 1;
        }
        let mut to_break = false;
        if next_bp < breakpoints.len() && t + h >= breakpoints[next_bp] {
            h = breakpoints[next_bp] - t;
            to_break = true;
        }
        // Step too small to advance t in floating point (Hairer's DOPRI5
        // test): relative to the current time, not the run's end, so that a
        // longer run does not give up where a shorter one succeeds.
        if h <= t_resolution {
            return Err(monitor.stall(sys, StallKind::StepCollapse, t, &y, steps));
        }
        let err = st.step(sys, tol, t, h, &y, &mut y_new);
        if !err.is_finite() || err > 1.0 {
            stats.rejected += 1;
            let fac = if err.is_finite() {
                (0.9 * err.powf(-0.2)).max(0.2)
            } else {
                0.2
            };
            h *= fac;
            last_rejected = true;
            landing = false;
            continue;
        }
        st.dense(&mut dense, t, h, &y, &y_new);
        // Force-law switches inside the step: land on the first one.
        if nsw > 0 && !landing {
            sys.switching(t + h, &y_new, &mut g_new);
            if changed(&g_old, &g_new) {
                let hi = search.first_switch(sys, &dense, t, h, &g_old, &g_new);
                if hi < 1.0 - 1e-6 {
                    stats.events += 1;
                    h *= hi;
                    landing = true;
                    continue;
                }
            }
        }
        // Accept.
        stats.accepted += 1;
        stats.h_min_s = stats.h_min_s.min(h);
        stats.h_max_s = stats.h_max_s.max(h);
        let t_new = t + h;
        while next_out < n_samples {
            let t_out = t0 + next_out as f64 * dt_out;
            if t_out > t_new * (1.0 + 1e-12) {
                break;
            }
            let theta = ((t_out - t) / h).clamp(0.0, 1.0);
            dense.eval(theta, &mut y_out);
            sample(sys, t_out, &y_out);
            next_out += 1;
        }
        t = t_new;
        std::mem::swap(&mut y, &mut y_new);
        // Decayed motion set to exactly zero before it turns subnormal.
        flush_tiny(&mut y);
        if to_break && !landing {
            // The road slope jumps here: the last stage saw the left limit, so
            // restart from the right limit instead of reusing it (no FSAL).
            next_bp += 1;
            sys.rhs(t + 1e-9, &y, &mut st.k[0]);
            stats.breaks += 1;
        } else {
            st.k.swap(0, 6);
        }
        if nsw > 0 {
            if landing {
                sys.switching(t, &y, &mut g_new);
            }
            // Otherwise computed at this very point (t + h, y_new) before
            // accepting.
            monitor.count_switches(&g_old, &g_new);
            std::mem::swap(&mut g_old, &mut g_new);
        }
        let mut fac = if err > 0.0 { 0.9 * err.powf(-0.2) } else { 5.0 };
        fac = fac.clamp(0.2, if last_rejected { 1.0 } else { 5.0 });
        if landing {
            // After landing on a switch, restart cautiously.
            fac = fac.min(1.0);
        }
        h *= fac;
        landing = false;
        last_rejected = false;
    }
    stats.rhs_evals = sys.evals;
    if stats.accepted == 0 {
        stats.h_min_s = 0.0;
    }
    Ok(stats)
}

/// Next point of the event search in `(lo, hi)` (step fractions): the
/// earliest linear-interpolation root among the switching functions whose
/// sign differs between `g_lo` and `g_hi`, kept at least 1 % of the bracket
/// from either end; the midpoint when none qualifies or `bisect` is set
/// after a stall.
fn first_crossing(g_lo: &[f64], g_hi: &[f64], lo: f64, hi: f64, bisect: bool) -> f64 {
    let mid = 0.5 * (lo + hi);
    if bisect {
        return mid;
    }
    let mut best = f64::INFINITY;
    for (&a, &b) in g_lo.iter().zip(g_hi) {
        if (a > 0.0) != (b > 0.0) && a != b {
            let frac = a / (a - b);
            if frac.is_finite() {
                best = best.min(frac);
            }
        }
    }
    if !best.is_finite() {
        return mid;
    }
    let w = hi - lo;
    lo + w * best.clamp(0.01, 0.99)
}

/// Whether any switching function changed sign (zero counts as its own sign).
fn changed(a: &[f64], b: &[f64]) -> bool {
    a.iter().zip(b).any(|(x, y)| (*x > 0.0) != (*y > 0.0))
}
