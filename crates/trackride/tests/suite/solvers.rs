//! The time-simulation solvers against each other, against a slow reference
//! and against closed forms (docs/model.md §2, §4.3).
//!
//! The linear solver is the exact first-order-hold (FOH) discretisation: for a
//! road that is not piecewise linear on the output grid its only error is the
//! input-sampling error. On one step the chord of a smooth r exceeds r by
//! `½ r̈ (t − t_k)(t_{k+1} − t)`, whose mean over the step is `(dt²/12) r̈`;
//! the zero-mean rest is symmetric about the step midpoint and contributes
//! O(dt⁴) to an output whose impulse response is smooth over the step. The
//! solver's state `x = [q, p]`, `p = q̇ − M⁻¹ C_r r`, obeys `ẋ = A x + B r`
//! (no ṙ), so q and p are such outputs; the model being linear, time
//! invariant and at rest on flat ground at the start, their response to `r̈`
//! is the second derivative of their response to r, and
//!
//! ```text
//! e_q ≈ (dt²/12) q̈,   e_p ≈ (dt²/12) p̈,   p̈ = q⃛ − M⁻¹ C_r r̈   (+ O(dt⁴)).
//! ```
//!
//! `q̇ = p + M⁻¹ C_r r` is recovered with the exact r (the direct feed-through
//! of the dampers on the road carries no error at the grid points), so a
//! channel computed from the state and the exact road,
//! `y = a·q + b·q̇ + (road terms)`, is off by `(dt²/12)(a·q̈ + b·p̈)`.
//! Accelerations have `a = −M⁻¹K`, `b = −M⁻¹C`: the stiff ground springs make
//! their relative error about `(dt²/12) ω_w²` (ω_w ≈ 2π·6.2 rad/s, wheel
//! hop), the largest of all channels. The tests below use this to choose step
//! sizes and to derive tolerances; every measured error quoted in a comment
//! comes from this file on the BMP-II.

// Numerical loops index several arrays in step; the indexed loop reads like the maths.
#![allow(clippy::needless_range_loop)]

use crate::common;
use common::models::Sdof;
use common::spec;

use std::f64::consts::{PI, TAU};

use common::{
    TIGHT, bmp2_edited, course, data, faded_sine, max_abs, relative_error, run,
    worst_relative_error,
};
use num_complex::Complex64;
use trackride::linalg::Matrix;
use trackride::model::{Dof, Element};
use trackride::sim::{
    self, ChannelKind, LinearDiscretization, NonlinearOptions, Response, RoadInput, RunSettings,
    SimError, Solver, SolverReport, StepStats, Tolerances,
};
use trackride::terrain::Course;
use trackride::{Model, Vehicle, modal, statics};

/// The nonlinear solver with `options` and the tight tolerances.
fn nonlinear(options: NonlinearOptions) -> Solver {
    Solver::Nonlinear {
        method: trackride::sim::NonlinearMethod::Dopri5,
        options,
        tolerances: TIGHT,
    }
}

/// Step statistics of a nonlinear run.
fn stats(r: &Response) -> StepStats {
    match r.solver {
        SolverReport::Nonlinear { stats, .. } => stats,
        SolverReport::Linear { .. } => panic!("not a nonlinear run"),
    }
}

/// Number of samples of every `lift_off_*` channel that are 1.
fn lift_off_samples(r: &Response) -> usize {
    r.channels
        .iter()
        .filter(|c| c.name.starts_with("lift_off_"))
        .map(|c| c.data.iter().filter(|&&x| x == 1.0).count())
        .sum()
}

/// Smallest sample of every `contact_force_*` channel, N.
fn min_contact_force(r: &Response) -> f64 {
    r.channels
        .iter()
        .filter(|c| c.name.starts_with("contact_force_"))
        .flat_map(|c| c.data.iter().copied())
        .fold(f64::INFINITY, f64::min)
}

// ------------------------------------------- 1. linear = nonlinear when linear --

/// Output step of the 1e-6 agreement runs. The linear solver's worst channel
/// is a wheel acceleration, off by about (dt²/12)·ω_w² ≈ 5e-7 of its range
/// at 1/16000 s (measured 2.7e-7; 5.3e-7 at 1e-4 s, 5.3e-5 at 1e-3 s, falling
/// as dt²): a 3.7× margin under 1e-6.
const DT_AGREE_S: f64 = 1.0 / 16000.0;

/// Every non-state channel within `rel` (max |a − b| ≤ rel · max |b|);
/// 0/1 state channels identical.
fn assert_channels_agree(a: &Response, b: &Response, rel: f64) {
    let mut worst = (0.0, "");
    for (ca, cb) in a.channels.iter().zip(&b.channels) {
        assert_eq!(ca.name, cb.name);
        if ca.kind == ChannelKind::State {
            assert_eq!(ca.data, cb.data, "{}", ca.name);
            continue;
        }
        let e = relative_error(ca, cb, 1);
        assert!(
            e <= rel,
            "{}: relative difference {e:.3e} > {rel:e}",
            ca.name
        );
        if e > worst.0 {
            worst = (e, &ca.name);
        }
    }
    eprintln!("worst relative difference {:.3e} ({})", worst.0, worst.1);
}

/// 1(a): with every nonlinearity off the adaptive solver integrates the same
/// linear ODE, so the two solvers agree to the linear solver's FOH error
/// (measured 2.7e-7 at this step) plus the adaptive solver's error (2e-9 at
/// rtol 1e-10).
#[test]
fn linear_and_nonlinear_agree_with_every_nonlinearity_off() {
    let v = Vehicle::bmp2();
    let m = Model::from_vehicle(&v);
    // 7 m waves faded in over one wavelength, at 5 m/s (0.71 Hz); the run
    // stays on the course. Full amplitude: the linear model would lift
    // wheels here, which NONE ignores.
    let c = faded_sine(28.0, 2.0, 7.0, 0.1, 7.0);
    let lin = run(&v, &m, &c, 5.0, 4.0, DT_AGREE_S, Solver::Linear);
    let nl = run(
        &v,
        &m,
        &c,
        5.0,
        4.0,
        DT_AGREE_S,
        nonlinear(NonlinearOptions::NONE),
    );
    assert_eq!(stats(&nl).events, 0, "no force law can switch");
    assert_channels_agree(&lin, &nl, 1e-6);
}

/// A vehicle with `per_side` stations a side, 0.8 m apart, and track
/// tension `track` ([`spec::row_vehicle`]).
fn other_vehicle(per_side: usize, track: spec::Track) -> Vehicle {
    spec::row_vehicle(per_side, (2.0, 0.8), 300.0, (6_000.0, 6_000.0), track)
}

/// 1(a) for other vehicles: five and seven stations a side (state sizes 28
/// and 36, which the step product handles in panels, blocks and single
/// rows), with belt track tension (span elements of five couplings, the
/// force model's general path) and with parallel track tension.
#[test]
fn linear_and_nonlinear_agree_for_other_sizes_and_track_models() {
    let c = faded_sine(28.0, 2.0, 7.0, 0.05, 7.0);
    for (per_side, track) in [
        (5, spec::Track::Belt(40_000.0, 2.6, 2.0 - 0.8 * 4.0 - 0.6)),
        (7, spec::Track::Parallel(60_000.0)),
        (7, spec::Track::Belt(40_000.0, 2.6, 2.0 - 0.8 * 6.0 - 0.6)),
    ] {
        let v = other_vehicle(per_side, track.clone());
        let m = Model::from_vehicle(&v);
        let lin = run(&v, &m, &c, 5.0, 3.0, DT_AGREE_S, Solver::Linear);
        let nl = run(
            &v,
            &m,
            &c,
            5.0,
            3.0,
            DT_AGREE_S,
            nonlinear(NonlinearOptions::NONE),
        );
        assert_eq!(stats(&nl).events, 0, "no force law can switch");
        assert!(
            max_abs(data(&lin, "accel_seat")) > 0.1,
            "the road moves the seat"
        );
        assert_channels_agree(&lin, &nl, 1e-6);
        // What is left is the linear solver's input sampling: it falls as
        // dt² (here ×4 for half the step), so it is not a modelling gap.
        let (worst, name) = worst_relative_error(&lin, &nl, 1);
        let fine = run(&v, &m, &c, 5.0, 3.0, DT_AGREE_S / 2.0, Solver::Linear);
        let (worst_fine, _) = worst_relative_error(&nl, &fine, 2);
        assert!(
            worst_fine < worst / 3.0,
            "{per_side} a side, {track:?}: {worst:.2e} ({name}) at dt, {worst_fine:.2e} at dt/2"
        );
    }
}

/// The BMP-II with rebound damping equal to compression damping at every
/// damped station and travel limits 1.5 m away.
fn bmp2_symmetric_dampers_far_stops() -> Vehicle {
    bmp2_edited(&[
        (
            "damper.rebound_n_s_per_m = { value = 690.93",
            "damper.rebound_n_s_per_m = { value = 4732",
            1,
        ),
        (
            "damper.rebound_n_s_per_m = { value = 231.44",
            "damper.rebound_n_s_per_m = { value = 925.75",
            1,
        ),
        ("bump_m = { value = 0.15", "bump_m = { value = 1.5", 3),
        ("rebound_m = { value = 0.10", "rebound_m = { value = 1.5", 3),
    ])
}

/// 1(b): every nonlinearity on, but none can act: dampers are symmetric,
/// stops out of reach and the 20 mm waves never unload a wheel. The
/// nonlinear model is then the linear one, to the same 1e-6.
#[test]
fn linear_and_nonlinear_agree_when_no_nonlinearity_can_act() {
    let v = bmp2_symmetric_dampers_far_stops();
    for s in &v.stations {
        if let Some(d) = &s.damper {
            assert_eq!(d.compression_n_s_per_m.value, d.rebound_n_s_per_m.value);
        }
        assert_eq!(s.travel.as_ref().unwrap().bump_m.value, 1.5);
    }
    let m = Model::from_vehicle(&v);
    let c = faded_sine(28.0, 2.0, 7.0, 0.02, 7.0);
    let lin = run(&v, &m, &c, 5.0, 4.0, DT_AGREE_S, Solver::Linear);
    let nl = run(
        &v,
        &m,
        &c,
        5.0,
        4.0,
        DT_AGREE_S,
        nonlinear(NonlinearOptions::ALL),
    );
    // No wheel unloads (the lightest static load is 9.1 kN; measured minimum
    // 6.8 kN), so lift-off never acts, and no switching function changes sign.
    let lowest = min_contact_force(&nl);
    eprintln!("lowest contact force {lowest:.1} N");
    assert!(lowest > 1000.0, "a wheel nearly lifts: {lowest} N");
    assert_eq!(lift_off_samples(&nl), 0);
    assert_eq!(lift_off_samples(&lin), 0);
    assert_eq!(stats(&nl).events, 0);
    let stops_reached = v.stations.iter().any(|s| {
        let d = data(&nl, &format!("susp_defl_{}", s.name));
        let t = s.travel.as_ref().unwrap();
        d.iter()
            .any(|&x| x > t.bump_m.value || -x > t.rebound_m.value)
    });
    assert!(!stops_reached);
    assert_channels_agree(&lin, &nl, 1e-6);
}

// ----------------------------------------------------- 2. RK4 reference --

/// A channel as a linear function of the state and the road:
/// `y = offset + a·q + b·q̇ + Σ_s (kr_s r_s + cr_s ṙ_s)`.
#[derive(Clone, Debug)]
struct Probe {
    name: String,
    offset: f64,
    a: Vec<f64>,
    b: Vec<f64>,
    /// `(station, kr, cr)`.
    road: Vec<(usize, f64, f64)>,
}

impl Probe {
    fn zero(name: String, n: usize) -> Self {
        Self {
            name,
            offset: 0.0,
            a: vec![0.0; n],
            b: vec![0.0; n],
            road: Vec::new(),
        }
    }

    fn eval(&self, q: &[f64], qd: &[f64], r: &[f64], rd: &[f64]) -> f64 {
        let mut y = self.offset;
        for j in 0..q.len() {
            y += self.a[j] * q[j] + self.b[j] * qd[j];
        }
        for &(s, kr, cr) in &self.road {
            y += kr * r[s] + cr * rd[s];
        }
        y
    }

    /// The FOH error of the linear solver, `(dt²/12)(a·q̈ + b·p̈)`.
    fn foh_error(&self, qdd: &[f64], pdd: &[f64], dt: f64) -> f64 {
        let mut y = 0.0;
        for j in 0..qdd.len() {
            y += self.a[j] * qdd[j] + self.b[j] * pdd[j];
        }
        dt * dt / 12.0 * y
    }

    /// `self += s · other` (names kept).
    fn add(&mut self, other: &Probe, s: f64) {
        self.offset += s * other.offset;
        for j in 0..self.a.len() {
            self.a[j] += s * other.a[j];
            self.b[j] += s * other.b[j];
        }
        for &(st, kr, cr) in &other.road {
            self.road.push((st, s * kr, s * cr));
        }
    }
}

/// Probes for every non-state channel the recorder writes, built from the
/// model matrices, the element list and the statics, not from the recorder.
fn probes(v: &Vehicle, m: &Model) -> Vec<Probe> {
    let n = m.n_dofs();
    let ns = m.n_stations();
    let st = statics::solve(v, m).unwrap();
    let unit = |j: usize| {
        let mut e = vec![0.0; n];
        e[j] = 1.0;
        e
    };
    let hull_point = |x: f64, y: f64| {
        let mut c = vec![0.0; n];
        c[Dof::HULL_BOUNCE.index()] = 1.0;
        c[Dof::HULL_PITCH.index()] = x;
        c[Dof::HULL_ROLL.index()] = y;
        c
    };
    // y = c·q̈ = c·M⁻¹(K_r r + C_r ṙ − K q − C q̇).
    let accel = |name: String, c: &[f64]| {
        let mut p = Probe::zero(name, n);
        for i in 0..n {
            let w = c[i] / m.mass_diag[i];
            if w == 0.0 {
                continue;
            }
            for j in 0..n {
                p.a[j] -= w * m.K[(i, j)];
                p.b[j] -= w * m.C[(i, j)];
            }
            for s in 0..ns {
                p.road.push((s, w * m.K_r[(i, s)], w * m.C_r[(i, s)]));
            }
        }
        p
    };
    let disp = |name: String, c: Vec<f64>| Probe {
        a: c,
        ..Probe::zero(name, n)
    };
    // Total element force −(N₀ + k δ + c δ̇), δ = coupling·q + b r.
    let compression = |p: &mut Probe, e: &trackride::model::Element| {
        for &(j, aj) in e.couplings().as_slice() {
            p.a[j.index()] -= e.stiffness_n_per_m() * aj;
            p.b[j.index()] -= e.damping_n_s_per_m() * aj;
        }
        if let Some((s, b)) = e.road() {
            p.road
                .push((s, -e.stiffness_n_per_m() * b, -e.damping_n_s_per_m() * b));
        }
    };

    let mut out = Vec::new();
    out.push(accel(
        "accel_hull_cg".into(),
        &unit(Dof::HULL_BOUNCE.index()),
    ));
    for s in &v.stations {
        out.push(accel(
            format!("accel_hull_{}", s.name),
            &hull_point(s.x_m.value, s.y_m.value),
        ));
    }
    for s in &v.sensors {
        out.push(accel(
            format!("accel_sensor_{}", s.name),
            &hull_point(s.x_m.value, s.y_m.value),
        ));
    }
    let seat_floor = hull_point(v.seat.x_m.value, v.seat.y_m.value);
    out.push(accel("accel_seat".into(), &unit(Dof::SEAT_BOUNCE.index())));
    out.push(accel("accel_seat_floor".into(), &seat_floor));
    for (i, s) in v.stations.iter().enumerate() {
        out.push(accel(
            format!("accel_wheel_{}", s.name),
            &unit(Dof::wheel(i).index()),
        ));
    }
    let mut pitch = Probe::zero("pitch_rate".into(), n);
    // Angular rates in rad/s, the engine's unit.
    pitch.b[Dof::HULL_PITCH.index()] = 1.0;
    let mut roll = Probe::zero("roll_rate".into(), n);
    roll.b[Dof::HULL_ROLL.index()] = 1.0;
    out.push(pitch);
    out.push(roll);
    out.push(disp("disp_hull_cg".into(), unit(Dof::HULL_BOUNCE.index())));
    out.push(disp("disp_seat".into(), unit(Dof::SEAT_BOUNCE.index())));
    out.push(disp("disp_seat_floor".into(), seat_floor));
    for (i, s) in v.stations.iter().enumerate() {
        let mut p = Probe::zero(format!("road_{}", s.name), n);
        p.road.push((i, 1.0, 0.0));
        out.push(p);
    }
    let mut susp = Vec::new();
    let mut contact = Vec::new();
    for (i, s) in v.stations.iter().enumerate() {
        let mut defl = Probe::zero(format!("susp_defl_{}", s.name), n);
        let mut force = Probe::zero(format!("susp_force_{}", s.name), n);
        force.offset = st.stations[i].suspension_force_n;
        let mut ground = Probe::zero(format!("contact_force_{}", s.name), n);
        ground.offset = st.stations[i].wheel_load_n;
        for e in &m.elements {
            match e {
                Element::Suspension(su) if su.station == i => {
                    for &(j, aj) in su.couplings.as_slice() {
                        defl.a[j.index()] -= aj;
                    }
                    compression(&mut force, e);
                }
                // The ground contact: pad and parallel track tension.
                Element::Ground(g) if g.station == i => compression(&mut ground, e),
                _ => {}
            }
        }
        out.push(defl);
        susp.push(force);
        contact.push(ground);
    }
    let mut total = Probe::zero("hull_force_total".into(), n);
    let mut dynamic = Probe::zero("hull_force_dyn".into(), n);
    for p in &susp {
        total.add(p, 1.0);
        dynamic.add(p, 1.0);
    }
    dynamic.offset = 0.0;
    out.extend(susp);
    out.extend(contact);
    out.push(total);
    out.push(dynamic);
    out
}

/// `q̈ = M⁻¹(K_r r + C_r ṙ − K q − C q̇)`, the model of docs/model.md §2.
fn acceleration(m: &Model, q: &[f64], qd: &[f64], r: &[f64], rd: &[f64], qdd: &mut [f64]) {
    for i in 0..m.n_dofs() {
        let mut f = 0.0;
        for j in 0..m.n_dofs() {
            f -= m.K[(i, j)] * q[j] + m.C[(i, j)] * qd[j];
        }
        for s in 0..m.n_stations() {
            f += m.K_r[(i, s)] * r[s] + m.C_r[(i, s)] * rd[s];
        }
        qdd[i] = f / m.mass_diag[i];
    }
}

/// Classical RK4 on `y = [q, q̇]` from rest with `substeps` steps per output
/// step; returns `(q, q̇)` at every output time `k dt`.
fn rk4(
    m: &Model,
    road: &RoadInput,
    n_out: usize,
    dt: f64,
    substeps: usize,
) -> Vec<(Vec<f64>, Vec<f64>)> {
    let n = m.n_dofs();
    let ns = m.n_stations();
    let h = dt / substeps as f64;
    let (mut r, mut rd) = (vec![0.0; ns], vec![0.0; ns]);
    let mut f = |t: f64, y: &[f64], dy: &mut [f64]| {
        road.eval(t, &mut r, &mut rd);
        let (q, qd) = y.split_at(n);
        dy[..n].copy_from_slice(qd);
        acceleration(m, q, qd, &r, &rd, &mut dy[n..]);
    };
    let mut y = vec![0.0; 2 * n];
    let mut k: [Vec<f64>; 4] = std::array::from_fn(|_| vec![0.0; 2 * n]);
    let mut tmp = vec![0.0; 2 * n];
    let mut out = Vec::with_capacity(n_out);
    out.push((y[..n].to_vec(), y[n..].to_vec()));
    for step in 0..(n_out - 1) * substeps {
        let t = step as f64 * h;
        f(t, &y, &mut k[0]);
        for i in 0..2 * n {
            tmp[i] = y[i] + 0.5 * h * k[0][i];
        }
        f(t + 0.5 * h, &tmp, &mut k[1]);
        for i in 0..2 * n {
            tmp[i] = y[i] + 0.5 * h * k[1][i];
        }
        f(t + 0.5 * h, &tmp, &mut k[2]);
        for i in 0..2 * n {
            tmp[i] = y[i] + h * k[2][i];
        }
        f(t + h, &tmp, &mut k[3]);
        for i in 0..2 * n {
            y[i] += h / 6.0 * (k[0][i] + 2.0 * k[1][i] + 2.0 * k[2][i] + k[3][i]);
        }
        if (step + 1) % substeps == 0 {
            out.push((y[..n].to_vec(), y[n..].to_vec()));
        }
    }
    out
}

/// 2: the exact discretisation against RK4 written here on
/// `M q̈ + C q̇ + K q = K_r r + C_r ṙ` with the exported matrices and the same
/// road, on 5 cm waves faded in over two wavelengths, dt = 1 ms. The
/// tolerance is derived, not tuned: by the module header every channel
/// `a·q + b·q̇ + (road)` is off by `(dt²/12)(a·q̈ + b·p̈)`,
/// `p̈ = q⃛ − M⁻¹ C_r r̈`, computed here from the RK4 solution (q⃛ from the
/// equation of motion differentiated once, r̈ by a central difference of ṙ).
/// The difference must be that prediction up to the O(dt⁴) remainder, at
/// most `(ω_w dt)² ≈ 1.5e-3` of it (measured ≤ 3e-5), plus four times the
/// RK4 error, estimated by halving its step (Richardson: RK4 is 4th order;
/// measured ≤ 4e-12 relative). The predicted errors themselves are 2e-6 of
/// the displacements and up to 5e-5 of the wheel accelerations.
#[test]
fn linear_solver_matches_rk4_up_to_its_first_order_hold_error() {
    let v = Vehicle::bmp2();
    let m = Model::from_vehicle(&v);
    let n = m.n_dofs();
    let c = faded_sine(49.0, 2.0, 7.0, 0.05, 14.0);
    let (speed, duration, dt) = (5.0, 8.0, 1e-3);
    let lin = run(&v, &m, &c, speed, duration, dt, Solver::Linear);
    let road = RoadInput::new(&v, &c, speed);
    let n_out = lin.time_s.len();
    let fine = rk4(&m, &road, n_out, dt, 8);
    let coarse = rk4(&m, &road, n_out, dt, 4);

    let probes = probes(&v, &m);
    let non_state = lin
        .channels
        .iter()
        .filter(|c| c.kind != ChannelKind::State)
        .count();
    assert_eq!(probes.len(), non_state, "one probe per non-state channel");

    // Road, its velocity and acceleration (central difference of ṙ) at each output time.
    let ns = m.n_stations();
    let (mut r, mut rd) = (vec![0.0; ns], vec![0.0; ns]);
    let (mut rp, mut rm, mut scratch) = (vec![0.0; ns], vec![0.0; ns], vec![0.0; ns]);
    let mut qdd = vec![0.0; n];
    let mut pdd = vec![0.0; n];
    let eps = 1e-5;
    let mut reference = vec![Vec::with_capacity(n_out); probes.len()];
    let mut rk4_err = vec![0.0_f64; probes.len()];
    let mut predicted = vec![Vec::with_capacity(n_out); probes.len()];
    for k in 0..n_out {
        let t = lin.time_s[k];
        road.eval(t, &mut r, &mut rd);
        road.eval(t + eps, &mut scratch, &mut rp);
        road.eval(t - eps, &mut scratch, &mut rm);
        let rdd: Vec<f64> = (0..ns).map(|s| (rp[s] - rm[s]) / (2.0 * eps)).collect();
        let (q, qd) = (&fine[k].0, &fine[k].1);
        acceleration(&m, q, qd, &r, &rd, &mut qdd);
        // q⃛ = M⁻¹(K_r ṙ + C_r r̈ − K q̇ − C q̈): the same law one derivative up;
        // then p̈ = q⃛ − M⁻¹ C_r r̈.
        acceleration(&m, qd, &qdd, &rd, &rdd, &mut pdd);
        for i in 0..n {
            for s in 0..ns {
                pdd[i] -= m.C_r[(i, s)] * rdd[s] / m.mass_diag[i];
            }
        }
        for (p, probe) in probes.iter().enumerate() {
            let y = probe.eval(q, qd, &r, &rd);
            let y_c = probe.eval(&coarse[k].0, &coarse[k].1, &r, &rd);
            reference[p].push(y);
            rk4_err[p] = rk4_err[p].max((y_c - y).abs() / 15.0);
            predicted[p].push(probe.foh_error(&qdd, &pdd, dt));
        }
    }

    for (p, probe) in probes.iter().enumerate() {
        let got = data(&lin, &probe.name);
        let scale = max_abs(&reference[p]);
        let pred_max = max_abs(&predicted[p]);
        let mut err = 0.0_f64;
        let mut residual = 0.0_f64;
        for k in 0..n_out {
            let d = got[k] - reference[p][k];
            err = err.max(d.abs());
            residual = residual.max((d - predicted[p][k]).abs());
        }
        // Round-off floor: 1e-12 of the channel (forces carry a static preload).
        let floor = 4.0 * rk4_err[p] + 1e-12 * scale;
        eprintln!(
            "{:<22} error {:.2e}  predicted {:.2e}  residual {:.1e}  rk4 {:.1e}  (of {:.2e})",
            probe.name, err, pred_max, residual, rk4_err[p], scale
        );
        assert!(
            residual <= 1.5e-3 * pred_max + floor,
            "{}: the linear solver is off by more than its FOH error: residual {residual:e}, predicted {pred_max:e}",
            probe.name
        );
        assert!(
            err <= (1.0 + 1.5e-3) * pred_max + floor,
            "{}: error {err:e} > predicted {pred_max:e}",
            probe.name
        );
    }
    // The state channels follow the contact force of the same run.
    for s in &v.stations {
        let f = data(&lin, &format!("contact_force_{}", s.name));
        let l = data(&lin, &format!("lift_off_{}", s.name));
        for k in 0..n_out {
            assert_eq!(l[k], f64::from(u8::from(f[k] <= 0.0)));
        }
    }
}

// ------------------------------------------------ 3. single DOF, closed form --

/// A 5-DOF model by hand: the four hull and seat DOFs are unit masses on
/// 50 Hz springs with no input (they must stay at rest), and one wheel of mass
/// `m` stands on a ground spring `k` and damper `c` with no suspension:
/// `m z̈ + c ż + k z = k r + c ṙ`.
fn single_dof_model(m: f64, k: f64, c: f64) -> Model {
    let n = 5;
    let stiff = (TAU * 50.0).powi(2);
    let mass_diag = vec![1.0, 1.0, 1.0, 1.0, m];
    let mut mm = Matrix::zeros(n, n);
    let mut kk = Matrix::zeros(n, n);
    let mut cc = Matrix::zeros(n, n);
    for d in 0..n {
        mm[(d, d)] = mass_diag[d];
        kk[(d, d)] = stiff;
    }
    let w = Dof::wheel(0).index();
    kk[(w, w)] = k;
    cc[(w, w)] = c;
    let mut k_r = Matrix::zeros(n, 1);
    let mut c_r = Matrix::zeros(n, 1);
    k_r[(w, 0)] = k;
    c_r[(w, 0)] = c;
    let station_names = vec!["W1".to_string()];
    Model {
        dof_ids: (0..n)
            .map(|d| Dof::from_index(d).id(&station_names))
            .collect(),
        station_names,
        mass_diag,
        M: mm,
        C: cc,
        K: kk,
        K_r: k_r,
        C_r: c_r,
        elements: Vec::new(),
        gravity_m_per_s2: 9.80665,
    }
}

/// Least-squares `x_k ≈ A sin ω t_k + B cos ω t_k`: the phasor `A + iB`
/// (`x = Im((A + iB) e^{iωt})`) and the RMS residual.
fn fit_phasor(t: &[f64], x: &[f64], omega: f64) -> (Complex64, f64) {
    let (a, b) = common::sine_fit(t, x, omega);
    let mut res = 0.0;
    for (ti, xi) in t.iter().zip(x) {
        let (s, c) = (omega * ti).sin_cos();
        res += (xi - a * s - b * c).powi(2);
    }
    (Complex64::new(a, b), (res / t.len() as f64).sqrt())
}

/// Phase difference wrapped to (−π, π].
fn wrap(phi: f64) -> f64 {
    let mut p = phi % TAU;
    if p > PI {
        p -= TAU;
    } else if p <= -PI {
        p += TAU;
    }
    p
}

/// 3: base excitation `r = Y sin ω t` of the single DOF, stepped through
/// `LinearDiscretization` directly, below, at and above resonance. After the
/// transient (ζ = 0.1 at 5.03 Hz decays as e^{−3.2 t}: e^{−25} ≈ 1e-11 by
/// t = 8 s) the wheel moves as `Y |H| sin(ω t + ∠H)` with
/// `H = (k + icω)/(k − mω² + icω)`, i.e. `|H| = √(k² + (cω)²)/√((k − mω²)² + (cω)²)`.
///
/// Tolerances, from the FOH error of the module header with `ε = (ω dt)²/12`
/// (1.3e-7 … 2.7e-6 at dt = 1e-4 s):
/// - displacement: `z_k` carries the hat-filtered input, gain
///   `sinc²(ω dt/2) = 1 − ε + O(ε²)` and zero phase (the hat is symmetric):
///   `|H|` within ε, phase within 1e-9 rad;
/// - velocity `q̇ = p + M⁻¹ C_r r` (with `ṙ = Y ω cos ω t`): the exact
///   feed-through `(c/m) r` carries no sampling error, only p does, so the
///   phasor is `iωH(1 − ε) + ε c/m`: within `ε (1 + c/(m ω |H|))` in gain and
///   phase;
/// - acceleration `(k (r − z) + c (ṙ − ż))/m`: the sum of those errors,
///   `(k ε + c ω ε_v)/(m ω²)` relative.
///
/// And sharper: the measured phasors equal these first-order FOH predictions
/// to 1e-10 (the rest is O(ε²) ≤ 7e-12, the transient 1e-11 and the fit;
/// measured ≤ 3e-12).
#[test]
fn single_dof_base_excitation_matches_the_closed_form() {
    let sdof = Sdof::with_damping_ratio(100.0, 1.0e5, 0.1);
    let (m, k, c) = (sdof.m, sdof.k, sdof.c);
    let omega_n = sdof.omega_n();
    let model = single_dof_model(m, k, c);
    let (y_amp, dt) = (0.05, 1e-4);
    let disc = LinearDiscretization::new(&model, dt).unwrap();
    let w = Dof::wheel(0).index();
    for omega in [TAU * 2.0, omega_n, TAU * 9.0] {
        let n_steps = (10.0 / dt) as usize;
        let mut x = vec![0.0; 10];
        let mut x_next = vec![0.0; 10];
        let mut work = vec![0.0; 12];
        let (mut q, mut qd) = (vec![0.0; 5], vec![0.0; 5]);
        let (mut ts, mut zs, mut zds, mut zdds) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        let mut others = 0.0_f64;
        for step in 1..=n_steps {
            let t0 = (step - 1) as f64 * dt;
            let t1 = step as f64 * dt;
            let r0 = [y_amp * (omega * t0).sin()];
            let r1 = [y_amp * (omega * t1).sin()];
            let rd1 = y_amp * omega * (omega * t1).cos();
            disc.step(&x, &r0, &r1, &mut work, &mut x_next);
            std::mem::swap(&mut x, &mut x_next);
            disc.q_and_qd(&x, &r1, &mut q, &mut qd);
            for d in 0..4 {
                others = others.max(q[d].abs()).max(qd[d].abs());
            }
            if t1 >= 8.0 {
                ts.push(t1);
                zs.push(q[w]);
                zds.push(qd[w]);
                zdds.push((k * (r1[0] - q[w]) + c * (rd1 - qd[w])) / m);
            }
        }
        assert_eq!(others, 0.0, "the decoupled DOFs must stay at rest");

        let h = sdof.base_transmissibility(omega);
        let closed_mag = sdof.base_magnitude(omega);
        assert!((h.norm() - closed_mag).abs() <= 1e-14 * closed_mag);
        assert!(wrap(h.arg() - sdof.base_phase(omega)).abs() <= 1e-14);
        let i_omega = Complex64::new(0.0, omega);
        let eps = (omega * dt).powi(2) / 12.0;
        let eps_v = eps * (1.0 + c / (m * omega * h.norm()));
        let eps_a = (k * eps + c * omega * eps_v) / (m * omega * omega);
        // First-order FOH predictions of the sampled phasors.
        let z_foh = h.scale(1.0 - eps);
        let v_foh = (i_omega * h).scale(1.0 - eps) + Complex64::new(eps * c / m, 0.0);
        let a_foh =
            (Complex64::new(k, 0.0) - z_foh.scale(k) + (i_omega - v_foh).scale(c)).scale(1.0 / m);
        for (label, series, closed, foh, gain_tol, phase_tol) in [
            ("displacement", &zs, h, z_foh, eps, 1e-9),
            ("velocity", &zds, i_omega * h, v_foh, eps_v, eps_v),
            (
                "acceleration",
                &zdds,
                h.scale(-omega * omega),
                a_foh,
                eps_a,
                eps_a,
            ),
        ] {
            let (z, res) = fit_phasor(&ts, series, omega);
            let z = z.scale(1.0 / y_amp);
            let gain = z.norm() / closed.norm() - 1.0;
            let phase = wrap(z.arg() - closed.arg());
            let off_foh = (z - foh).norm() / closed.norm();
            eprintln!(
                "ω = {omega:6.3} rad/s {label:<12}: gain error {gain:9.2e} (≤ {gain_tol:.2e}), phase error {phase:9.2e} rad (≤ {phase_tol:.2e}), off FOH prediction {off_foh:.1e}, fit residual {:.1e}",
                res / (y_amp * closed.norm())
            );
            assert!(
                gain.abs() <= gain_tol + 1e-9,
                "{label} at ω = {omega}: gain {gain:e}"
            );
            assert!(
                phase.abs() <= phase_tol + 1e-9,
                "{label} at ω = {omega}: phase {phase:e}"
            );
            assert!(
                off_foh <= 1e-10,
                "{label} at ω = {omega}: {off_foh:e} off the FOH prediction"
            );
            assert!(
                res <= 1e-8 * y_amp * closed.norm(),
                "{label}: not a steady sine"
            );
        }
    }
}

// --------------------------------------------------------- 4. convergence --

/// 4(a): the linear solver's error against a run with dt/8 falls as dt²
/// (the FOH error `(dt²/12)(1 − 1/64) ÿ`): measured orders 2.002 and 2.0006
/// on the worst channel. Each channel with a measurable error must show order
/// 2 ± 0.05 over both halvings.
#[test]
fn linear_solver_error_falls_as_dt_squared() {
    let v = Vehicle::bmp2();
    let m = Model::from_vehicle(&v);
    let c = faded_sine(49.0, 2.0, 7.0, 0.1, 7.0);
    let dts = [4e-3, 2e-3, 1e-3];
    let runs: Vec<(Response, Response)> = dts
        .iter()
        .map(|&dt| {
            (
                run(&v, &m, &c, 5.0, 8.0, dt, Solver::Linear),
                run(&v, &m, &c, 5.0, 8.0, dt / 8.0, Solver::Linear),
            )
        })
        .collect();
    let mut checked = 0;
    for ch in 0..runs[0].0.channels.len() {
        let name = &runs[0].0.channels[ch].name;
        if runs[0].0.channels[ch].kind == ChannelKind::State {
            continue;
        }
        let errs: Vec<f64> = runs
            .iter()
            .map(|(a, b)| relative_error(&a.channels[ch], &b.channels[ch], 8))
            .collect();
        if name.starts_with("road_") {
            // Both runs read the same road at the same times.
            assert!(errs.iter().all(|&e| e == 0.0), "{name}");
            continue;
        }
        for w in errs.windows(2) {
            let order = (w[0] / w[1]).log2();
            assert!(
                (order - 2.0).abs() <= 0.05,
                "{name}: order {order} from errors {errs:?}"
            );
        }
        checked += 1;
    }
    assert!(checked > 50);
    let worst: Vec<f64> = runs
        .iter()
        .map(|(a, b)| worst_relative_error(a, b, 8).0)
        .collect();
    eprintln!("worst relative errors {worst:?}");
}

/// 4(b): the nonlinear solver's error against an rtol = 1e-11 run falls
/// monotonically as rtol falls over three decades, both on a smooth linear
/// problem (large h_max, so the error control alone sets the step) and with
/// every nonlinearity switching on the bump course. Error per decade of rtol:
/// at least a factor 2, and at least 100 over the three decades (measured
/// 1.0e-4, 7.4e-6, 6.7e-7, 6.6e-8 on the sine; 3.8e-3, 1.2e-3, 1.2e-4,
/// 8.7e-6 on the bumps, where locating the switches adds to the error).
#[test]
fn nonlinear_solver_error_falls_with_rtol() {
    let v = Vehicle::bmp2();
    let m = Model::from_vehicle(&v);
    let cases = [
        (
            "faded sine, no nonlinearity",
            faded_sine(49.0, 2.0, 7.0, 0.1, 7.0),
            NonlinearOptions::NONE,
            5.0,
            1.0,
        ),
        (
            "apg-bumps, every nonlinearity",
            Course::builtin("apg-bumps").unwrap(),
            NonlinearOptions::ALL,
            8.0,
            5e-3,
        ),
    ];
    for (label, c, options, speed, h_max_s) in cases {
        let solver = |rtol: f64| Solver::Nonlinear {
            method: trackride::sim::NonlinearMethod::Dopri5,
            options,
            tolerances: Tolerances {
                rtol,
                atol: rtol * 1e-3,
                h_max_s,
            },
        };
        let reference = run(&v, &m, &c, speed, 8.0, 1e-3, solver(1e-11));
        let errs: Vec<f64> = [1e-5, 1e-6, 1e-7, 1e-8]
            .iter()
            .map(|&rtol| {
                let r = run(&v, &m, &c, speed, 8.0, 1e-3, solver(rtol));
                worst_relative_error(&r, &reference, 1).0
            })
            .collect();
        eprintln!("{label}: errors at rtol 1e-5 … 1e-8: {errs:?}");
        for w in errs.windows(2) {
            assert!(w[1] < 0.5 * w[0], "{label}: not converging: {errs:?}");
        }
        assert!(errs[3] < 1e-2 * errs[0], "{label}: {errs:?}");
    }
}

/// 4(c): a run's first seconds do not depend on how long it lasts. The
/// adaptive solver's steps depend on the end time only through the clamp of
/// its last step, so samples before the short run's last 10 ms must agree
/// bit for bit, and the long run must be complete even at the tightest
/// tolerances, where the steps across the bump edges (slope jumps of the road)
/// shrink to ~1e-13 s. (This found the minimum-step test scaled by the run's
/// duration instead of the current time, which stopped a 16 s run at 3 s.)
#[test]
fn nonlinear_run_does_not_depend_on_its_duration() {
    let v = Vehicle::bmp2();
    let m = Model::from_vehicle(&v);
    let c = Course::builtin("apg-bumps").unwrap();
    let solver = Solver::Nonlinear {
        method: trackride::sim::NonlinearMethod::Dopri5,
        options: NonlinearOptions::ALL,
        tolerances: Tolerances {
            rtol: 1e-12,
            atol: 1e-15,
            h_max_s: 5e-3,
        },
    };
    let short = run(&v, &m, &c, 8.0, 8.0, 1e-3, solver);
    let long = run(&v, &m, &c, 8.0, 16.0, 1e-3, solver);
    let common = short.index_at(8.0 - 0.01);
    for (a, b) in short.channels.iter().zip(&long.channels) {
        assert_eq!(a.data[..common], b.data[..common], "{}", a.name);
    }
    eprintln!("short {:?}\nlong {:?}", stats(&short), stats(&long));
}

// ------------------------------------------------- 5. physical sanity --

/// One tall, short half-sine bump under both tracks: 0.3 m over 1.5 m, twice
/// the 0.15 m bump travel. At 5 m/s the linear suspension would compress
/// 0.21–0.26 m at every undamped station.
const TALL_BUMP: &str = "name = \"tall bump\"\nrun_in_m = 5\n\
    [[bumps]]\nshape = \"half-sine\"\nheight_m = 0.3\nlength_m = 1.5\nposition_m = 2.0\n";

/// Only the named nonlinearities.
fn only(asymmetric_damping: bool, lift_off: bool, bump_stops: bool) -> NonlinearOptions {
    NonlinearOptions {
        asymmetric_damping,
        lift_off,
        bump_stops,
    }
}

/// Moderate tolerances for the bump runs (the road has slope jumps at every
/// bump edge; rtol 1e-8 keeps the runs short and accurate to ~1e-5).
const BUMPY: Tolerances = Tolerances {
    rtol: 1e-8,
    atol: 1e-11,
    h_max_s: 5e-3,
};

/// 5: a wheel that would be pulled down by the ground lifts off instead: the
/// contact force never goes below zero, the lift-off flag is 1 exactly where
/// it is zero, the solver located the switches, and the linear model on the
/// same course does pull (so the check is not vacuous).
#[test]
fn lift_off_never_pulls_and_is_flagged_exactly() {
    let v = Vehicle::bmp2();
    let m = Model::from_vehicle(&v);
    let c = Course::builtin("apg-bumps").unwrap();
    let solver = Solver::Nonlinear {
        method: trackride::sim::NonlinearMethod::Dopri5,
        options: only(false, true, false),
        tolerances: BUMPY,
    };
    let nl = run(&v, &m, &c, 8.0, 10.0, 1e-3, solver);
    let lin = run(&v, &m, &c, 8.0, 10.0, 1e-3, Solver::Linear);
    assert!(
        min_contact_force(&lin) < -1000.0,
        "the linear model should pull"
    );
    let mut lifted = 0;
    for s in &v.stations {
        let f = data(&nl, &format!("contact_force_{}", s.name));
        let l = data(&nl, &format!("lift_off_{}", s.name));
        for k in 0..f.len() {
            assert!(f[k] >= -1e-6, "{} pulls at sample {k}: {} N", s.name, f[k]);
            assert_eq!(l[k] == 1.0, f[k] == 0.0, "{} sample {k}", s.name);
            assert!(l[k] == 0.0 || l[k] == 1.0);
        }
        lifted += l.iter().filter(|&&x| x == 1.0).count();
    }
    eprintln!("lift-off samples {lifted}, stats {:?}", stats(&nl));
    assert!(lifted > 100, "the course should make wheels lift");
    let st = stats(&nl);
    assert!(st.events > 0, "lift-off happened but no switch was located");
    assert!(st.accepted > 0 && st.rhs_evals > 0);
    // Every attempted step costs six new evaluations (FSAL).
    assert!(st.rhs_evals >= 6 * (st.accepted + st.rejected));
    assert!(st.h_min_s > 0.0 && st.h_min_s <= st.h_max_s && st.h_max_s <= BUMPY.h_max_s);
    // Without any nonlinearity no switching function can change sign.
    let none = run(
        &v,
        &m,
        &c,
        8.0,
        10.0,
        1e-3,
        Solver::Nonlinear {
            method: trackride::sim::NonlinearMethod::Dopri5,
            options: NonlinearOptions::NONE,
            tolerances: BUMPY,
        },
    );
    assert_eq!(stats(&none).events, 0);
    assert!(stats(&none).accepted > 0);
}

/// 5: beyond the bump travel the stop adds `k_stop (compression − bump_m)`:
/// at the undamped stations (3–5, where the linear law is exactly
/// `F_static + k · compression`) the recorded force follows the piecewise law
/// to round-off, exceeds the linear force wherever the stop is engaged, and
/// at each of them the peak force is higher and the peak travel lower than
/// in the same run without stops (measured 0.18–0.20 m against 0.21–0.26 m).
#[test]
fn bump_stops_stiffen_the_suspension_beyond_the_travel() {
    let v = Vehicle::bmp2();
    let m = Model::from_vehicle(&v);
    let st = statics::solve(&v, &m).unwrap();
    let c = course(TALL_BUMP);
    let with = Solver::Nonlinear {
        method: trackride::sim::NonlinearMethod::Dopri5,
        options: only(false, false, true),
        tolerances: BUMPY,
    };
    let without = Solver::Nonlinear {
        method: trackride::sim::NonlinearMethod::Dopri5,
        options: NonlinearOptions::NONE,
        tolerances: BUMPY,
    };
    let r = run(&v, &m, &c, 5.0, 4.0, 1e-3, with);
    let free = run(&v, &m, &c, 5.0, 4.0, 1e-3, without);
    let mut engaged = 0;
    let mut compared = 0;
    for (i, s) in v.stations.iter().enumerate() {
        if s.damper.is_some() {
            continue;
        }
        let k = s.spring.wheel_rate_n_per_m.value;
        let t = s.travel.as_ref().unwrap();
        let (bump, rebound, k_stop) = (
            t.bump_m.value,
            t.rebound_m.value,
            t.stop_stiffness_n_per_m.value,
        );
        let f0 = st.stations[i].suspension_force_n;
        let defl = data(&r, &format!("susp_defl_{}", s.name));
        let force = data(&r, &format!("susp_force_{}", s.name));
        for j in 0..defl.len() {
            let linear = f0 + k * defl[j];
            let stop = if defl[j] > bump {
                k_stop * (defl[j] - bump)
            } else if -defl[j] > rebound {
                -k_stop * (-defl[j] - rebound)
            } else {
                0.0
            };
            assert!(
                (force[j] - linear - stop).abs() <= 1e-9 * (f0.abs() + force[j].abs()),
                "{} sample {j}",
                s.name
            );
            if defl[j] > bump {
                engaged += 1;
                assert!(force[j] > linear, "{} sample {j}", s.name);
            }
        }
        let peak = |r: &Response, name: &str| {
            data(r, &format!("{name}_{}", s.name))
                .iter()
                .copied()
                .fold(f64::NEG_INFINITY, f64::max)
        };
        let (d_with, d_free) = (peak(&r, "susp_defl"), peak(&free, "susp_defl"));
        let (f_with, f_free) = (peak(&r, "susp_force"), peak(&free, "susp_force"));
        eprintln!(
            "{}: peak compression {d_with:.3} m (no stops {d_free:.3}), peak force {f_with:.0} N (no stops {f_free:.0})",
            s.name
        );
        assert!(
            d_free > bump + 0.05,
            "{}: the course must pass the travel",
            s.name
        );
        assert!(d_with < d_free, "{}", s.name);
        assert!(f_with > f_free, "{}", s.name);
        compared += 1;
    }
    assert_eq!(compared, 6);
    assert!(
        engaged > 100,
        "the course must drive the suspension onto the stops"
    );
}

/// 5: the BMP-II's dampers are much softer in rebound (690.93 vs 4732 N·s/m):
/// switching the asymmetry on changes the response by far more than the
/// solver error (measured: 27–60 % of the channel ranges, asserted > 1 %),
/// and each damper follows its law, compression or rebound rate by direction.
#[test]
fn asymmetric_damping_changes_the_response() {
    let v = Vehicle::bmp2();
    let m = Model::from_vehicle(&v);
    let c = Course::builtin("apg-bumps").unwrap();
    let sym = run(
        &v,
        &m,
        &c,
        8.0,
        8.0,
        1e-3,
        Solver::Nonlinear {
            method: trackride::sim::NonlinearMethod::Dopri5,
            options: NonlinearOptions::NONE,
            tolerances: BUMPY,
        },
    );
    let asym = run(
        &v,
        &m,
        &c,
        8.0,
        8.0,
        1e-3,
        Solver::Nonlinear {
            method: trackride::sim::NonlinearMethod::Dopri5,
            options: only(true, false, false),
            tolerances: BUMPY,
        },
    );
    assert!(stats(&asym).events > 0, "damper reversals are switches");
    // The damper law: at a damped station the force beyond the spring,
    // `F − F_static − k · compression`, is `c_comp · rate` while compressing
    // and `c_reb · rate` while extending (rate = d(compression)/dt). The rate
    // is a central difference on the 1 ms grid, off by (ω dt)²/6 ≈ 3e-4 at
    // the 6 Hz wheel hop but by up to 10 % next to the bump edges, so the
    // rates are fitted by least squares per direction (away from reversals,
    // |rate| > 5 cm/s) and must match within 0.2 % (measured ≤ 0.03 %); the
    // two rates differ by a factor 4 to 7.
    let st = statics::solve(&v, &m).unwrap();
    let dt = asym.time_s[1] - asym.time_s[0];
    for (i, s) in v.stations.iter().enumerate() {
        let Some(d) = &s.damper else { continue };
        let k = s.spring.wheel_rate_n_per_m.value;
        let f0 = st.stations[i].suspension_force_n;
        let defl = data(&asym, &format!("susp_defl_{}", s.name));
        let force = data(&asym, &format!("susp_force_{}", s.name));
        // (Σ F_d · rate, Σ rate², count) for compression and rebound.
        let mut sums = [(0.0, 0.0, 0); 2];
        for j in 1..defl.len() - 1 {
            let rate = (defl[j + 1] - defl[j - 1]) / (2.0 * dt);
            if rate.abs() < 0.05 {
                continue;
            }
            let damper = force[j] - f0 - k * defl[j];
            let sum = &mut sums[usize::from(rate < 0.0)];
            sum.0 += damper * rate;
            sum.1 += rate * rate;
            sum.2 += 1;
        }
        for ((fd_rate, rate2, count), (label, expected)) in sums.into_iter().zip([
            ("compression", d.compression_n_s_per_m.value),
            ("rebound", d.rebound_n_s_per_m.value),
        ]) {
            let fitted = fd_rate / rate2;
            eprintln!(
                "{} {label}: fitted {fitted:.2} N·s/m, file {expected} N·s/m over {count} samples",
                s.name
            );
            assert!(count > 100, "{} {label}: too few samples", s.name);
            assert!(
                (fitted / expected - 1.0).abs() <= 2e-3,
                "{} {label}: fitted {fitted}, expected {expected}",
                s.name
            );
        }
    }
    for name in [
        "accel_hull_cg",
        "susp_defl_L1",
        "susp_force_L1",
        "pitch_rate",
    ] {
        let e = relative_error(sym.channel(name).unwrap(), asym.channel(name).unwrap(), 1);
        eprintln!("{name}: asymmetric vs symmetric {e:.3}");
        assert!(e > 1e-2, "{name}: asymmetric damping changed only {e:e}");
    }
}

/// A 10 cm half-sine bump right at the course start, after a 20 m run-in.
const BUMP_AT_START: &str = "name = \"bump at start\"\nrun_in_m = 20\n\
    [[bumps]]\nshape = \"half-sine\"\nheight_m = 0.1\nlength_m = 1.0\nposition_m = 0.0\n";

/// 5: from rest on the flat run-in nothing moves until the front wheel
/// reaches the course (t = run-in / speed = 2.5 s): dynamic channels are
/// exactly zero (the solvers map a zero state and zero input to exactly
/// zero; 1e-12 allowed), channels with a static preload keep their t = 0
/// value. The course starts with a bump, so the timing is sharp: station i
/// meets it at `2.5 s + (x_front − x_i)/v` (the right-side stagger included),
/// its road channel is zero up to then and positive the sample after, and
/// the vehicle responds at the first sample after the front wheel's.
#[test]
fn at_rest_on_the_run_in_every_channel_stays_static() {
    let v = Vehicle::bmp2();
    let m = Model::from_vehicle(&v);
    let c = course(BUMP_AT_START);
    let speed = 8.0;
    let x_front = v
        .stations
        .iter()
        .map(|s| s.x_m.value)
        .fold(f64::NEG_INFINITY, f64::max);
    for solver in [
        Solver::Linear,
        Solver::Nonlinear {
            method: trackride::sim::NonlinearMethod::Dopri5,
            options: NonlinearOptions::ALL,
            tolerances: BUMPY,
        },
    ] {
        let r = run(&v, &m, &c, speed, 3.5, 1e-3, solver);
        assert!((r.course_entry_time_s - 20.0 / speed).abs() < 1e-12);
        // Samples strictly before the entry time (2.5 s is sample 2500; at
        // that instant the wheel sits on the bump's slope kink, where rounding
        // of s₀ + v t + x_i decides which side it reads).
        let entry = r.index_at(r.course_entry_time_s);
        assert_eq!(entry, 2500);
        for ch in &r.channels {
            let preloaded = ch.name.starts_with("susp_force_")
                || ch.name.starts_with("contact_force_")
                || ch.name == "hull_force_total";
            for k in 0..entry {
                if preloaded {
                    assert!(
                        (ch.data[k] - ch.data[0]).abs() <= 1e-12 * ch.data[0].abs(),
                        "{}: {} at {k}",
                        ch.name,
                        ch.data[k]
                    );
                } else {
                    assert!(
                        ch.data[k].abs() <= 1e-12,
                        "{}: {} at {k}",
                        ch.name,
                        ch.data[k]
                    );
                }
            }
        }
        for s in &v.stations {
            let t_meet = r.course_entry_time_s + (x_front - s.x_m.value) / speed;
            let road = data(&r, &format!("road_{}", s.name));
            let before = r.time_s.partition_point(|&t| t < t_meet - 1e-9);
            let after = r.time_s.partition_point(|&t| t <= t_meet + 1e-9);
            assert!(road[..before].iter().all(|&h| h == 0.0), "{}", s.name);
            assert!(road[after] > 0.0, "{} at {t_meet} s", s.name);
        }
        let wheel = data(&r, "accel_wheel_R1");
        assert!(
            wheel[entry + 1] > 0.0,
            "the front wheel must respond at once"
        );
    }
}

// ------------------------------------------------- 6. static consistency --

/// 6: at t = 0 the recorded forces are the static ones: suspension forces and
/// wheel loads from `statics::solve`, the suspensions carrying the hull and
/// seat weight and the wheels the whole weight; `hull_force_total` is the sum
/// of the suspension forces at every sample.
#[test]
fn recorded_forces_start_from_the_static_equilibrium() {
    let v = Vehicle::bmp2();
    let m = Model::from_vehicle(&v);
    let st = statics::solve(&v, &m).unwrap();
    let c = Course::builtin("apg-bumps").unwrap();
    let g = v.gravity_m_per_s2.value;
    let sprung = (v.hull.mass_kg.value + v.seat.mass_kg.value) * g;
    for solver in [
        Solver::Linear,
        Solver::Nonlinear {
            method: trackride::sim::NonlinearMethod::Dopri5,
            options: NonlinearOptions::ALL,
            tolerances: BUMPY,
        },
    ] {
        let r = run(&v, &m, &c, 8.0, 6.0, 1e-3, solver);
        let mut susp0 = 0.0;
        let mut contact0 = 0.0;
        for (i, s) in v.stations.iter().enumerate() {
            let fs = data(&r, &format!("susp_force_{}", s.name))[0];
            let fc = data(&r, &format!("contact_force_{}", s.name))[0];
            let (es, ec) = (
                st.stations[i].suspension_force_n,
                st.stations[i].wheel_load_n,
            );
            assert!(
                (fs - es).abs() <= 1e-9 * es.abs(),
                "{}: {fs} vs {es}",
                s.name
            );
            assert!(
                (fc - ec).abs() <= 1e-9 * ec.abs(),
                "{}: {fc} vs {ec}",
                s.name
            );
            susp0 += fs;
            contact0 += fc;
        }
        assert!(
            (susp0 - sprung).abs() <= 1e-9 * sprung,
            "{susp0} vs {sprung}"
        );
        assert!((contact0 - st.total_weight_n).abs() <= 1e-9 * st.total_weight_n);
        let total = data(&r, "hull_force_total");
        let dynamic = data(&r, "hull_force_dyn");
        assert!((total[0] - susp0).abs() <= 1e-9 * susp0);
        for k in 0..total.len() {
            let sum: f64 = v
                .stations
                .iter()
                .map(|s| data(&r, &format!("susp_force_{}", s.name))[k])
                .sum();
            assert!((total[k] - sum).abs() <= 1e-9 * sprung, "sample {k}");
            assert!((dynamic[k] - (total[k] - total[0])).abs() <= 1e-9 * sprung);
        }
    }
}

// ------------------------------------------------------ 7. bad settings --

/// The error of `simulate` for these settings (it must not panic).
fn sim_error(v: &Vehicle, m: &Model, c: &Course, s: RunSettings) -> SimError {
    match sim::simulate(v, m, c, &s, &mut |_| {}) {
        Ok(_) => panic!("{s:?} accepted"),
        Err(e) => {
            // Debug text, since a NaN value is never equal to itself.
            let checked = sim::check_settings(m, &s).expect_err("check_settings must agree");
            assert_eq!(format!("{checked:?}"), format!("{e:?}"));
            assert!(!e.to_string().is_empty());
            e
        }
    }
}

/// 7: every bad setting gives the `SimError` naming it, never a panic.
#[test]
fn bad_settings_give_the_right_error() {
    let v = Vehicle::bmp2();
    let m = Model::from_vehicle(&v);
    let c = Course::builtin("sine-7m").unwrap();
    let good = RunSettings {
        speed_mps: 4.0,
        duration_s: 1.0,
        dt_s: 1e-3,
        solver: Solver::Nonlinear {
            method: trackride::sim::NonlinearMethod::Dopri5,
            options: NonlinearOptions::ALL,
            tolerances: Tolerances::default(),
        },
    };
    assert_eq!(sim::check_settings(&m, &good), Ok(()));
    let bad_numbers = [0.0, -1.0, f64::NAN, f64::INFINITY, f64::NEG_INFINITY];
    let expect_bad = |s: RunSettings, name: &str| match sim_error(&v, &m, &c, s) {
        SimError::BadSetting { name: n, .. } => assert_eq!(n, name, "{s:?}"),
        e => panic!("{s:?}: expected BadSetting({name}), got {e:?}"),
    };
    for x in bad_numbers {
        expect_bad(
            RunSettings {
                speed_mps: x,
                ..good
            },
            "speed_mps",
        );
        expect_bad(
            RunSettings {
                duration_s: x,
                ..good
            },
            "duration_s",
        );
        expect_bad(RunSettings { dt_s: x, ..good }, "dt_s");
        for (name, tol) in [
            (
                "rtol",
                Tolerances {
                    rtol: x,
                    ..Tolerances::default()
                },
            ),
            (
                "atol",
                Tolerances {
                    atol: x,
                    ..Tolerances::default()
                },
            ),
            (
                "h_max_s",
                Tolerances {
                    h_max_s: x,
                    ..Tolerances::default()
                },
            ),
        ] {
            expect_bad(
                RunSettings {
                    solver: Solver::Nonlinear {
                        method: trackride::sim::NonlinearMethod::Dopri5,
                        options: NonlinearOptions::NONE,
                        tolerances: tol,
                    },
                    ..good
                },
                name,
            );
        }
    }
    // A step longer than the run, and more samples than the memory guard.
    expect_bad(
        RunSettings {
            duration_s: 0.01,
            dt_s: 0.0125,
            ..good
        },
        "dt_s",
    );
    expect_bad(
        RunSettings {
            duration_s: 1e4,
            dt_s: 1e-4,
            ..good
        },
        "dt_s",
    );

    // Too coarse for the highest mode: dt_max = 1 / (10 f_max).
    let f_max = modal::undamped(&m).unwrap().last().unwrap().frequency_hz;
    let dt_max = 1.0 / (10.0 * f_max);
    for solver in [Solver::Linear, good.solver] {
        let at_limit = RunSettings {
            dt_s: dt_max,
            solver,
            ..good
        };
        assert_eq!(sim::check_settings(&m, &at_limit), Ok(()));
        let coarse = RunSettings {
            dt_s: 1.01 * dt_max,
            solver,
            ..good
        };
        match sim_error(&v, &m, &c, coarse) {
            SimError::StepTooCoarse {
                dt_s,
                f_max_hz,
                dt_max_s,
            } => {
                assert_eq!(dt_s, coarse.dt_s);
                assert!((f_max_hz - f_max).abs() <= 1e-12 * f_max);
                assert!((dt_max_s - dt_max).abs() <= 1e-12 * dt_max);
            }
            e => panic!("expected StepTooCoarse, got {e:?}"),
        }
    }
}

#[test]
fn unreachable_tolerances_are_refused_or_reported_as_incomplete() {
    use trackride::sim::{NonlinearOptions, RunSettings, SimError, Solver, Tolerances, simulate};
    let v = trackride::Vehicle::bmp2();
    let m = trackride::Model::from_vehicle(&v);
    let c = trackride::terrain::Course::builtin("sine-7m").unwrap();
    let run = |tol: Tolerances| {
        let s = RunSettings {
            speed_mps: 15.0 / 3.6,
            duration_s: 6.0,
            dt_s: 1e-3,
            solver: Solver::Nonlinear {
                method: trackride::sim::NonlinearMethod::Dopri5,
                options: NonlinearOptions::ALL,
                tolerances: tol,
            },
        };
        simulate(&v, &m, &c, &s, &mut |_| {})
    };
    let base = Tolerances::default();
    assert!(matches!(
        run(Tolerances {
            rtol: 1e-16,
            ..base
        }),
        Err(SimError::BadSetting { name: "rtol", .. })
    ));
    assert!(matches!(
        run(Tolerances {
            h_max_s: 1e-9,
            ..base
        }),
        Err(SimError::BadSetting {
            name: "h_max_s",
            ..
        })
    ));
    // rtol at the floor with an absurd atol: either it completes or it says it could not.
    match run(Tolerances {
        rtol: 1e-13,
        atol: 1e-30,
        ..base
    }) {
        Ok(r) => assert_eq!(r.time_s.len(), 6001),
        Err(SimError::Incomplete {
            samples, wanted, ..
        }) => assert!(samples < wanted),
        Err(e) => panic!("unexpected error {e}"),
    }
}
