//! Invariants that hold for every valid vehicle: the BMP-II and proptest-
//! generated random vehicles (1–8 stations per side, staggered positions,
//! random masses, inertias, rates, optional dampers and pad overrides,
//! parallel, belt or no track tension, any linear-damping choice).
//!
//! Tolerances are round-off bounds: `ε` is `f64::EPSILON`, `n` the number of
//! DOFs, and the scale of the mass-normalised problem is
//! `λ_max = ‖M^{-1/2} K M^{-1/2}‖₂` (the largest ω²): a backward-stable
//! symmetric eigensolver returns `A v = λ v + e` with `‖e‖ ≲ c n ε ‖A‖`.

// Numerical loops index several arrays in step; the indexed loop reads like the maths.
#![allow(clippy::needless_range_loop)]

use std::f64::consts::SQRT_2;

use proptest::prelude::*;
use trackride::linalg::Matrix;
use trackride::model::Dof;
use trackride::vehicle::BMP2_TOML;

use crate::common;
use common::spec::{Spec, St, Track};
use trackride::{Model, Vehicle, modal, statics};

const EPS: f64 = f64::EPSILON;

// ---------------------------------------------------------------- vehicles --

fn log_uniform(lo_exp: f64, hi_exp: f64) -> impl Strategy<Value = f64> {
    (lo_exp..hi_exp).prop_map(|e| 10f64.powf(e))
}

/// `n` stations of one side, front to rear, gaps ≥ 0.15 m, front at `x0`.
fn side(left: bool, n: usize) -> impl Strategy<Value = Vec<St>> {
    let one = (
        0.15f64..1.0,
        0.3f64..2.0,
        20f64..500.0,
        log_uniform(4.0, 6.0),
        prop::option::of((0f64..20_000.0, 0f64..20_000.0)),
        prop::option::of((log_uniform(4.5, 6.7), 0f64..3000.0)),
    );
    (-1.0f64..3.0, prop::collection::vec(one, n)).prop_map(move |(x0, v)| {
        let mut x = x0;
        v.into_iter()
            .map(|(gap, y, m, k, damper, ground)| {
                x -= gap;
                St {
                    left,
                    x,
                    y: if left { y } else { -y },
                    wheel_mass: m,
                    k,
                    damper,
                    ground,
                }
            })
            .collect()
    })
}

/// A random valid vehicle with `n_min..=n_max` stations per side.
fn vehicle(n_min: usize, n_max: usize) -> impl Strategy<Value = Spec> {
    (n_min..=n_max).prop_flat_map(|n| {
        (
            side(true, n),
            side(false, n),
            (2000f64..40_000.0, 0.5f64..3.0, 0.3f64..2.0),
            (
                20f64..150.0,
                0.5f64..10.0,
                0f64..2000.0,
                -3f64..3.0,
                -1.5f64..1.5,
            ),
            (log_uniform(4.5, 6.7), 0f64..3000.0),
            (
                0..3usize,
                log_uniform(3.0, 5.3),
                0.1f64..1.0,
                0.1f64..1.0,
                any::<bool>(),
            ),
            prop::sample::select(vec!["compression", "rebound", "mean"]),
            9.0f64..10.0,
        )
            .prop_map(|(l, r, hull, seat, ground, tt, ld, g)| {
                let stations: Vec<St> = l.into_iter().chain(r).collect();
                let xmax = stations.iter().map(|s| s.x).fold(f64::MIN, f64::max);
                let xmin = stations.iter().map(|s| s.x).fold(f64::MAX, f64::min);
                let (kind, k, front, rear, sprocket_front) = tt;
                let track = match kind {
                    0 => Track::None,
                    1 => Track::Parallel(k),
                    _ => {
                        let (f, r) = (xmax + front, xmin - rear);
                        if sprocket_front {
                            Track::Belt(k, f, r)
                        } else {
                            Track::Belt(k, r, f)
                        }
                    }
                };
                let (m_h, rp, rr) = hull;
                let (m_s, f_s, c_s, x_s, y_s) = seat;
                Spec {
                    gravity: g,
                    linear_damping: ld,
                    hull: (m_h, m_h * rp * rp, m_h * rr * rr),
                    seat: (
                        m_s,
                        m_s * (std::f64::consts::TAU * f_s).powi(2),
                        c_s,
                        x_s,
                        y_s,
                    ),
                    ground,
                    track,
                    stations,
                }
            })
    })
}

// ------------------------------------------------------------------ checks --

fn max_abs(v: impl IntoIterator<Item = f64>) -> f64 {
    v.into_iter().fold(0.0_f64, |a, b| a.max(b.abs()))
}

/// K and C are symmetric to round-off (each entry is a short sum of products
/// `k a_i a_j`, whose evaluation order may differ between (i, j) and (j, i)).
fn check_symmetric(m: &Model) {
    for (name, a) in [("K", &m.K), ("C", &m.C)] {
        let tol = 8.0 * EPS * a.max_abs();
        assert!(
            a.asymmetry() <= tol,
            "{name} asymmetry {:e} > {tol:e}",
            a.asymmetry()
        );
    }
}

/// Mass-normalised modes: Φᵀ M Φ = I, Φᵀ K Φ = diag(ω²), small residuals.
fn check_undamped(m: &Model) -> Vec<modal::UndampedMode> {
    let modes = modal::undamped(m).expect("modal analysis");
    let n = m.n_dofs();
    assert_eq!(modes.len(), n);
    let lam: Vec<f64> = modes
        .iter()
        .map(|md| md.omega_rad_per_s * md.omega_rad_per_s)
        .collect();
    let lam_max = lam[n - 1];
    assert!(lam_max > 0.0);
    for w in modes.windows(2) {
        assert!(w[0].frequency_hz <= w[1].frequency_hz, "ascending");
    }
    let c = 64.0 * n as f64 * EPS;
    let mut phi = Matrix::zeros(n, n);
    for (k, md) in modes.iter().enumerate() {
        assert!(md.frequency_hz >= 0.0 && md.frequency_hz.is_finite());
        for i in 0..n {
            phi[(i, k)] = md.shape[i];
        }
    }
    let ptm = phi.transpose().matmul(&m.M).matmul(&phi);
    let ptk = phi.transpose().matmul(&m.K).matmul(&phi);
    for i in 0..n {
        for j in 0..n {
            let id = if i == j { 1.0 } else { 0.0 };
            assert!(
                (ptm[(i, j)] - id).abs() <= c,
                "ΦᵀMΦ[{i},{j}] = {:e}",
                ptm[(i, j)]
            );
            let d = if i == j { lam[i] } else { 0.0 };
            assert!(
                (ptk[(i, j)] - d).abs() <= c * lam_max,
                "ΦᵀKΦ[{i},{j}] = {:e}, want {d:e} (tol {:e})",
                ptk[(i, j)],
                c * lam_max
            );
        }
    }
    // Residual in the mass-normalised metric: M^{-1/2}(Kφ - ω² M φ) = A v - λ v.
    for (k, md) in modes.iter().enumerate() {
        let kphi = m.K.mul_vec(&md.shape);
        let r =
            max_abs((0..n).map(|i| {
                (kphi[i] - lam[k] * m.mass_diag[i] * md.shape[i]) / m.mass_diag[i].sqrt()
            }));
        assert!(r <= c * lam_max, "mode {k}: residual {r:e}");
        let shares: f64 = md.energy_shares.iter().sum();
        assert!((shares - 1.0).abs() < 1e-12);
    }
    modes
}

/// Damped eigenvalues: a stable passive system, none in the right half plane.
///
/// Tolerances. A regular eigenvalue of the non-symmetric state matrix is
/// found to about `ε ‖A‖`: `Re λ ≤ 1e-9 |λ|_max` (observed ≲ 1e-14). A
/// zero-stiffness mechanism (one station per side: rotation about the line
/// through the two contact points) is a 2×2 Jordan block at λ = 0, and a
/// perturbation δ ~ ε max|M⁻¹K| of it splits into `±sqrt(δ)`: eigenvalues
/// within `r0 = 10 sqrt(ε max|M⁻¹K|)` of the origin are that block, allowed
/// only when the undamped analysis also finds a zero-frequency mode.
fn check_damped_stable(m: &Model) {
    let modes = modal::damped(m).expect("damped modes");
    let lam_max = max_abs(modes.iter().map(|d| d.eigenvalue.norm()));
    let count: usize = modes
        .iter()
        .map(|d| if d.oscillatory { 2 } else { 1 })
        .sum();
    assert_eq!(
        count,
        2 * m.n_dofs(),
        "every state eigenvalue accounted for"
    );
    let n = m.n_dofs();
    let mk_max = max_abs(
        (0..n)
            .flat_map(|i| (0..n).map(move |j| (i, j)))
            .map(|(i, j)| m.K[(i, j)] / m.mass_diag[i]),
    );
    let r0 = 10.0 * (EPS * mk_max).sqrt();
    let mechanism = modal::undamped(m).unwrap()[0].frequency_hz == 0.0;
    for d in &modes {
        if d.eigenvalue.norm() <= r0 {
            assert!(
                mechanism,
                "{}: eigenvalue {:?} at the origin but K is regular",
                d.name, d.eigenvalue
            );
            continue;
        }
        assert!(
            d.eigenvalue.re <= 1e-9 * lam_max,
            "{}: eigenvalue {:?} in the right half plane",
            d.name,
            d.eigenvalue
        );
        assert!(
            d.damping_ratio >= -1e-9,
            "{}: damping ratio {}",
            d.name,
            d.damping_ratio
        );
    }
}

/// With C = 0 the first-order eigenvalues are exactly ±iω of the undamped modes.
fn check_undamped_equals_damped(m: &Model) {
    assert_eq!(m.C.max_abs(), 0.0, "test vehicle has no damping");
    let und = modal::undamped(m).unwrap();
    assert!(und[0].frequency_hz > 0.0, "no mechanism in this check");
    let dam = modal::damped(m).unwrap();
    assert_eq!(dam.len(), und.len(), "one conjugate pair per mode");
    let f_max = und.last().unwrap().frequency_hz;
    let tol = 1e-9 * f_max;
    for (u, d) in und.iter().zip(&dam) {
        assert!(d.oscillatory);
        assert!(
            d.eigenvalue.re.abs() <= std::f64::consts::TAU * tol,
            "Re λ = {:e}",
            d.eigenvalue.re
        );
        assert!(
            (d.frequency_hz - u.frequency_hz).abs() <= tol,
            "damped {} Hz vs undamped {} Hz",
            d.frequency_hz,
            u.frequency_hz
        );
        assert!(d.damping_ratio.abs() <= 1e-9);
    }
}

/// Internal elements (suspensions, seat, belt spans) are self-equilibrated:
/// a rigid motion of the whole vehicle (hull moving by `(Z_h, θ, φ)`, seat and
/// wheels following their hull points `u(x, y)`) stretches none of them, so
/// `K q_rigid` is the ground springs' force alone: zero on the hull and seat,
/// `(k_g,i + k_tt) u_i` on wheel i. Expected values from the parameters.
fn check_rigid_motions(spec: &Spec, v: &Vehicle, m: &Model) {
    let n = m.n_dofs();
    let k_tt = match spec.track {
        Track::Parallel(k) => k,
        _ => 0.0,
    };
    for (vs, st) in v.stations.iter().zip(&spec.stations) {
        assert_eq!((vs.x_m.value, vs.y_m.value), (st.x, st.y), "station order");
    }
    for rigid in [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]] {
        let u = |x: f64, y: f64| rigid[0] + x * rigid[1] + y * rigid[2];
        let mut q = vec![0.0; n];
        q[..3].copy_from_slice(&rigid);
        q[Dof::SEAT_BOUNCE.index()] = u(spec.seat.3, spec.seat.4);
        for (i, st) in spec.stations.iter().enumerate() {
            q[Dof::wheel(i).index()] = u(st.x, st.y);
        }
        let f = m.K.mul_vec(&q);
        let mut want = vec![0.0; n];
        for (i, st) in spec.stations.iter().enumerate() {
            let k_g = st.ground.map_or(spec.ground.0, |g| g.0);
            want[Dof::wheel(i).index()] = (k_g + k_tt) * q[Dof::wheel(i).index()];
        }
        let tol = 64.0 * n as f64 * EPS * m.K.max_abs() * max_abs(q.iter().copied());
        for d in 0..n {
            assert!(
                (f[d] - want[d]).abs() <= tol,
                "rigid motion {rigid:?}: (K q)[{}] = {:e}, ground springs alone give {:e}",
                m.dof_ids[d],
                f[d],
                want[d]
            );
        }
    }
}

/// Wheel loads carry the whole weight, and the moments balance: the ground
/// reactions are the only external vertical forces besides gravity.
fn check_statics(
    v: &Vehicle,
    m: &Model,
    spec_weight: f64,
    wheel_x_moment: f64,
    wheel_y_moment: f64,
) {
    let s = match statics::solve(v, m) {
        // A random vehicle so soft that a mode lies below 0.01 Hz (a static
        // sag of kilometres) is refused by the physical checks: outside this
        // invariant. An exact mechanism (0 Hz) still fails here.
        Err(statics::StaticError::Mechanism { frequency_hz, .. }) if frequency_hz > 0.0 => return,
        r => r.expect("statics"),
    };
    assert!(
        !s.used_pseudo_inverse,
        "K is regular with ≥ 2 stations per side"
    );
    assert!((s.total_weight_n - spec_weight).abs() <= 1e-12 * spec_weight);
    let sum: f64 = s.stations.iter().map(|st| st.wheel_load_n).sum();
    assert!(
        (sum - spec_weight).abs() <= 1e-9 * spec_weight,
        "Σ wheel loads {sum} N vs weight {spec_weight} N"
    );
    assert!((s.sum_wheel_loads_n - sum).abs() <= 1e-9 * spec_weight);
    let mx: f64 = s
        .stations
        .iter()
        .zip(&v.stations)
        .map(|(st, vs)| st.wheel_load_n * vs.x_m.value)
        .sum();
    let my: f64 = s
        .stations
        .iter()
        .zip(&v.stations)
        .map(|(st, vs)| st.wheel_load_n * vs.y_m.value)
        .sum();
    let arm = max_abs(v.stations.iter().map(|s| s.x_m.value))
        .max(max_abs(v.stations.iter().map(|s| s.y_m.value)));
    let tol = 1e-9 * spec_weight * arm;
    assert!(
        (mx - wheel_x_moment).abs() <= tol,
        "pitch moment {mx} vs {wheel_x_moment}"
    );
    assert!(
        (my - wheel_y_moment).abs() <= tol,
        "roll moment {my} vs {wheel_y_moment}"
    );
}

fn check_statics_spec(spec: &Spec) {
    let v = spec.vehicle();
    let m = Model::from_vehicle(&v);
    let g = spec.gravity;
    let (m_s, x_s, y_s) = (spec.seat.0, spec.seat.3, spec.seat.4);
    let mx = g
        * (m_s * x_s
            + spec
                .stations
                .iter()
                .map(|s| s.wheel_mass * s.x)
                .sum::<f64>());
    let my = g
        * (m_s * y_s
            + spec
                .stations
                .iter()
                .map(|s| s.wheel_mass * s.y)
                .sum::<f64>());
    check_statics(&v, &m, g * spec.total_mass(), mx, my);
}

/// For a mirror-symmetric vehicle: K and C decouple into the symmetric
/// (bounce, pitch, seat, z_L + z_R) and antisymmetric (roll, z_L - z_R)
/// coordinates, and roll-named modes carry no symmetric motion and vice versa.
fn check_mirror(m: &Model, modes: &[modal::UndampedMode]) -> (usize, usize) {
    let n = m.n_dofs();
    let n_side = m.n_stations() / 2;
    // Orthogonal change of basis: columns are the new coordinates.
    let mut t = Matrix::zeros(n, n);
    let mut sym = vec![
        Dof::HULL_BOUNCE.index(),
        Dof::HULL_PITCH.index(),
        Dof::SEAT_BOUNCE.index(),
    ];
    let mut anti = vec![Dof::HULL_ROLL.index()];
    for d in [
        Dof::HULL_BOUNCE.index(),
        Dof::HULL_PITCH.index(),
        Dof::HULL_ROLL.index(),
        Dof::SEAT_BOUNCE.index(),
    ] {
        t[(d, d)] = 1.0;
    }
    for i in 0..n_side {
        let (l, r) = (Dof::wheel(i).index(), Dof::wheel(n_side + i).index());
        assert_eq!(m.mass_diag[l], m.mass_diag[r]);
        t[(l, l)] = 1.0 / SQRT_2;
        t[(r, l)] = 1.0 / SQRT_2;
        t[(l, r)] = 1.0 / SQRT_2;
        t[(r, r)] = -1.0 / SQRT_2;
        sym.push(l);
        anti.push(r);
    }
    for (name, a) in [("K", &m.K), ("C", &m.C)] {
        let b = t.transpose().matmul(a).matmul(&t);
        let tol = 16.0 * EPS * a.max_abs();
        for &i in &sym {
            for &j in &anti {
                assert!(
                    b[(i, j)].abs() <= tol && b[(j, i)].abs() <= tol,
                    "{name}: symmetric coordinate {i} couples to antisymmetric {j}: {:e}",
                    b[(i, j)]
                );
            }
        }
    }
    // Modes. A mode's shape is only defined up to mixing within a (nearly)
    // degenerate eigenspace: by Davis–Kahan the mixing is ≤ ‖E‖ / gap with
    // ‖E‖ ≲ c n ε λ_max. Modes with a gap too small to bound are skipped.
    let lam: Vec<f64> = modes
        .iter()
        .map(|md| md.omega_rad_per_s * md.omega_rad_per_s)
        .collect();
    let lam_max = lam[n - 1];
    let (mut n_roll, mut n_bp) = (0, 0);
    for (k, md) in modes.iter().enumerate() {
        let gap = (0..n)
            .filter(|&j| j != k)
            .map(|j| (lam[j] - lam[k]).abs())
            .fold(f64::INFINITY, f64::min);
        let tol = (1e-9_f64).max(64.0 * n as f64 * EPS * lam_max / gap);
        if tol > 1e-3 {
            continue;
        }
        // Mass-weighted shape (unit vector), in the new coordinates.
        let w: Vec<f64> = (0..n)
            .map(|i| m.mass_diag[i].sqrt() * md.shape[i])
            .collect();
        let wt = t.transpose().mul_vec(&w);
        let (forbidden, is_roll) = match md.name.as_str() {
            "hull roll" => (&sym, true),
            "hull bounce" | "hull pitch" => (&anti, false),
            _ => continue,
        };
        let leak = max_abs(forbidden.iter().map(|&i| wt[i]));
        assert!(
            leak <= tol,
            "mode {k} `{}` has {leak:e} of the other symmetry class (tol {tol:e})",
            md.name
        );
        if is_roll {
            n_roll += 1;
        } else {
            n_bp += 1;
        }
    }
    (n_roll, n_bp)
}

// ------------------------------------------------------------------ BMP-II --

#[test]
fn bmp2_invariants() {
    let v = Vehicle::bmp2();
    let m = Model::from_vehicle(&v);
    check_symmetric(&m);
    check_undamped(&m);
    check_damped_stable(&m);
    // Weight and moments from the vehicle's own masses and positions.
    let g = v.gravity_m_per_s2.value;
    let mass = v.hull.mass_kg.value
        + v.seat.mass_kg.value
        + v.stations
            .iter()
            .map(|s| s.wheel_mass_kg.value)
            .sum::<f64>();
    let mx = g
        * (v.seat.mass_kg.value * v.seat.x_m.value
            + v.stations
                .iter()
                .map(|s| s.wheel_mass_kg.value * s.x_m.value)
                .sum::<f64>());
    let my = g
        * (v.seat.mass_kg.value * v.seat.y_m.value
            + v.stations
                .iter()
                .map(|s| s.wheel_mass_kg.value * s.y_m.value)
                .sum::<f64>());
    // The paper's vehicle: 10,250 + 90 + 6·145.07 + 6·398.7 kg.
    assert!((mass - (10_250.0 + 90.0 + 6.0 * 145.07 + 6.0 * 398.7)).abs() < 1e-9);
    check_statics(&v, &m, g * mass, mx, my);
}

#[test]
fn bmp2_without_damping_has_damped_equal_undamped() {
    // Strip every damper from the file text: the damper.* lines, the seat
    // damper (636) and the assumed pad damping (1000).
    let text: String = BMP2_TOML
        .lines()
        .filter(|l| !l.trim_start().starts_with("damper."))
        .map(|l| {
            if l.starts_with("damping_n_s_per_m = { value = ") {
                "damping_n_s_per_m = 0".to_string()
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    let v = Vehicle::from_toml_str(&text, "bmp2-undamped").unwrap();
    let m = Model::from_vehicle(&v);
    check_undamped_equals_damped(&m);
    // Still the same stiffness and mass as the real file.
    let full = Model::from_vehicle(&Vehicle::bmp2());
    assert_eq!(m.K, full.K);
    assert_eq!(m.M, full.M);
    assert!(full.C.max_abs() > 0.0);
}

#[test]
fn mirrored_bmp2_decouples_and_names_modes_by_symmetry() {
    // The BMP-II left side mirrored to the right, seat on the centre line.
    let v = Vehicle::bmp2();
    let left: Vec<_> = v.side_stations(trackride::vehicle::Side::Left).collect();
    let st = |s: &trackride::vehicle::Station, is_left: bool| St {
        left: is_left,
        x: s.x_m.value,
        y: if is_left { s.y_m.value } else { -s.y_m.value },
        wheel_mass: s.wheel_mass_kg.value,
        k: s.spring.wheel_rate_n_per_m.value,
        damper: s
            .damper
            .as_ref()
            .map(|d| (d.compression_n_s_per_m.value, d.rebound_n_s_per_m.value)),
        ground: Some((
            s.ground.stiffness_n_per_m.value,
            s.ground.damping_n_s_per_m.value,
        )),
    };
    let spec = Spec {
        gravity: v.gravity_m_per_s2.value,
        linear_damping: "compression",
        hull: (
            v.hull.mass_kg.value,
            v.hull.pitch_inertia_kg_m2.value,
            v.hull.roll_inertia_kg_m2.value,
        ),
        seat: (
            v.seat.mass_kg.value,
            v.seat.stiffness_n_per_m.value,
            v.seat.damping_n_s_per_m.value,
            v.seat.x_m.value,
            0.0,
        ),
        ground: (75_530.0, 1000.0),
        track: Track::Parallel(65_672.0),
        stations: left
            .iter()
            .map(|s| st(s, true))
            .chain(left.iter().map(|s| st(s, false)))
            .collect(),
    };
    let m = Model::from_vehicle(&spec.vehicle());
    let modes = check_undamped(&m);
    let (n_roll, n_bp) = check_mirror(&m, &modes);
    assert!(n_roll >= 1, "a hull roll mode was checked");
    assert!(n_bp >= 2, "hull bounce and pitch modes were checked");
    check_statics_spec(&spec);
}

/// The belt is internal. With every wheel behind the CG nothing external can
/// carry the nose-down moment of the weight except ground reactions of the
/// opposite sign: the linear model must show a negative (pulling) rear load
/// rather than let the belt spans hold the vehicle up.
#[test]
fn belt_spans_exert_no_net_moment_on_the_vehicle() {
    let st = |left: bool, x: f64| St {
        left,
        x,
        y: if left { 0.3 } else { -0.3 },
        wheel_mass: 20.0,
        k: 10_000.0,
        damper: None,
        ground: None,
    };
    let belt = Spec {
        gravity: 9.80665,
        linear_damping: "compression",
        hull: (2000.0, 500.0, 180.0),
        seat: (20.0, 197.4, 0.0, 0.0, 0.0),
        ground: (31_622.8, 0.0),
        track: Track::Belt(1000.0, -0.4, -0.05),
        stations: vec![
            st(true, -0.15),
            st(true, -0.3),
            st(false, -0.15),
            st(false, -0.3),
        ],
    };
    let v = belt.vehicle();
    let m = Model::from_vehicle(&v);
    check_rigid_motions(&belt, &v, &m);
    check_statics_spec(&belt);
    let s = statics::solve(&v, &m).unwrap();
    assert!(s.stations[1].wheel_load_n < 0.0, "rear wheels pull");
    // The spans are there: T/L couples adjacent wheels (L = 0.15 m).
    let (l1, l2) = (Dof::wheel(0).index(), Dof::wheel(1).index());
    assert!((m.K[(l1, l2)] + 1000.0 / 0.15).abs() < 1e-9);
    let none = Spec {
        track: Track::None,
        ..belt.clone()
    };
    let m0 = Model::from_vehicle(&none.vehicle());
    // Front hub span 0.1 m and L1–L2 span 0.15 m on wheel L1.
    let want = 1000.0 / 0.1 + 1000.0 / 0.15;
    assert!((m.K[(l1, l1)] - m0.K[(l1, l1)] - want).abs() < 1e-9 * want);
}

// --------------------------------------------------------------- proptest --

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    #[test]
    fn random_vehicles_symmetric_orthonormal_stable(spec in vehicle(1, 8)) {
        let v = spec.vehicle();
        let m = Model::from_vehicle(&v);
        prop_assert_eq!(m.n_dofs(), 4 + spec.stations.len());
        check_symmetric(&m);
        check_rigid_motions(&spec, &v, &m);
        check_undamped(&m);
        check_damped_stable(&m);
    }

    #[test]
    fn random_vehicles_without_damping_oscillate_at_the_undamped_frequencies(
        spec in vehicle(2, 8)
    ) {
        let m = Model::from_vehicle(&spec.undamped().vehicle());
        check_undamped_equals_damped(&m);
    }

    #[test]
    fn random_vehicles_wheel_loads_carry_the_weight(spec in vehicle(2, 8)) {
        check_statics_spec(&spec);
    }

    #[test]
    fn mirror_symmetric_vehicles_decouple(spec in vehicle(1, 8)) {
        let spec = spec.mirrored();
        let m = Model::from_vehicle(&spec.vehicle());
        check_symmetric(&m);
        let modes = check_undamped(&m);
        check_mirror(&m, &modes);
    }
}
