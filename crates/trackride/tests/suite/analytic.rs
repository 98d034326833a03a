//! The engine against closed-form results: single DOF, the quarter car (roll
//! quadratic, bounce cubic, pitch mechanism), the rigid-ground bounce–pitch
//! pair and the BMP-II seat mode.
//!
//! Every expected value here is computed from the test's own parameters by a
//! formula written in this file, never read from the code under test.

// Numerical loops index several arrays in step; the indexed loop reads like the maths.
#![allow(clippy::needless_range_loop)]

use std::f64::consts::{PI, TAU};

use trackride::linalg::{self, Matrix};
use trackride::model::Dof;
use trackride::{Model, Vehicle, modal, statics};

use crate::common;
use common::models::{
    BP, FIXED_BASE_SEAT, QC, bounce_pitch, fixed_base_seat, quarter_bounce_roots, quarter_car,
    quarter_roll_roots,
};

// ---------------------------------------------------------------- vehicles --

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

// ------------------------------------------------------------- (a) 1 DOF --

#[test]
fn single_dof_through_the_generalized_eigensolver() {
    let (k, m) = (31_415.9_f64, 2.5);
    let e = linalg::gen_sym_eig_diag_mass(&Matrix::from_rows(&[vec![k]]), &[m]).unwrap();
    assert!(rel(e.eigenvalues[0], k / m) < 1e-15);
    assert!(rel(e.vectors[(0, 0)], 1.0 / m.sqrt()) < 1e-15);

    // Three uncoupled oscillators, given out of order: sorted ascending, each
    // vector the unit vector of its DOF scaled by 1/sqrt(m).
    let ks = [900.0, 4.0, 250.0];
    let ms = [1.0, 4.0, 10.0];
    let mut kmat = Matrix::zeros(3, 3);
    for i in 0..3 {
        kmat[(i, i)] = ks[i];
    }
    let e = linalg::gen_sym_eig_diag_mass(&kmat, &ms).unwrap();
    let want = [(1, 1.0), (2, 25.0), (0, 900.0)];
    for (col, &(dofi, lam)) in want.iter().enumerate() {
        assert!(rel(e.eigenvalues[col], lam) < 1e-14, "λ[{col}]");
        for i in 0..3 {
            let v = e.vectors[(i, col)];
            if i == dofi {
                assert!(rel(v, 1.0 / ms[i].sqrt()) < 1e-14);
            } else {
                assert!(v.abs() < 1e-14);
            }
        }
    }
}

/// Seat on an enormous, stiffly supported hull: the seat base is almost fixed.
///
/// Without the seat the hull-and-wheel structure has modes ψ_j; the seat mode
/// solves `λ = (k_s/m_s) / (1 + k_s H(λ))` with the driving-point receptance
/// `H(λ) = Σ ψ_j(s)² / (λ_j - λ)` at the seat point. `Σ ψ_j(s)² = aᵀ M⁻¹ a =
/// 1/M_eff` with `1/M_eff = 1/M_h + x_s²/I_p + y_s²/I_r`, so for `λ < λ_min`
/// `0 < k_s H ≤ (m_s/M_eff) r/(1 - r)`, `r = λ_s/λ_min`. The frequency is thus
/// lowered, by at most half that relative amount. Here `m_s/M_eff ≈ 1.6e-6`
/// and `r < 1e-3`, so tolerance `m_s/M_eff` is generous and still 5 orders of
/// magnitude below any coupling error (a doubled k_s gives +41 %).
#[test]
fn seat_mode_on_a_fixed_base_is_sqrt_ks_over_ms() {
    let p = &FIXED_BASE_SEAT;
    let (m_s, f_s) = (p.m_s, p.f_s);
    let model = Model::from_vehicle(&fixed_base_seat(0.0).vehicle());
    let modes = modal::undamped(&model).unwrap();
    let seat: Vec<_> = modes.iter().filter(|m| m.name == "seat bounce").collect();
    assert_eq!(seat.len(), 1, "exactly one seat mode");
    let f = seat[0].frequency_hz;
    let tol = m_s / p.m_eff();
    assert!(
        rel(f, f_s) <= tol,
        "seat {f} Hz vs sqrt(k_s/m_s)/2π = {f_s} Hz (tol {tol:e})"
    );
    assert!(
        f <= f_s * (1.0 + 1e-14),
        "a compliant base can only lower it"
    );
    // It is the lowest mode by far and almost pure seat motion.
    assert!(std::ptr::eq(seat[0], &modes[0]));
    assert!(seat[0].energy_share > 1.0 - 1e-6);
}

// -------------------------------------------------------- (b) quarter car --

#[test]
fn quarter_car_roll_and_bounce_blocks_are_exact() {
    let model = Model::from_vehicle(&quarter_car().vehicle());
    assert_eq!(model.n_dofs(), 6);
    let modes = modal::undamped(&model).unwrap();
    let mut want: Vec<(f64, &str)> = quarter_roll_roots()
        .iter()
        .map(|&l| (l, "roll"))
        .chain(quarter_bounce_roots().iter().map(|&l| (l, "bounce")))
        .collect();
    want.sort_by(|a, b| a.0.total_cmp(&b.0));
    // The blocks do not share a frequency, so sorting pairs them unambiguously
    // (the closest pair, symmetric and antisymmetric wheel hop, is 7.6e-4 apart,
    // far above the 1e-9 tolerance).
    for w in want.windows(2) {
        assert!(rel(w[1].0, w[0].0) > 1e-5);
    }
    // Mode 0 is the pitch mechanism; modes 1..=5 are the two blocks.
    let got: Vec<_> = modes.iter().skip(1).collect();
    assert_eq!(got.len(), 5);
    for (m, &(lam, block)) in got.iter().zip(&want) {
        let lam_got = m.omega_rad_per_s * m.omega_rad_per_s;
        assert!(
            rel(lam_got, lam) <= 1e-9,
            "{block} root {lam} vs engine {lam_got} ({})",
            m.name
        );
        assert!(
            rel(m.frequency_hz, lam.sqrt() / TAU) <= 1e-9,
            "{block}: frequency"
        );
        // The shape lives in its block only.
        let sh = &m.shape;
        let (zl, zr) = (sh[Dof::wheel(0).index()], sh[Dof::wheel(1).index()]);
        let big = sh.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
        let off = match block {
            "roll" => [
                sh[Dof::HULL_BOUNCE.index()],
                sh[Dof::SEAT_BOUNCE.index()],
                zl + zr,
            ]
            .iter()
            .fold(0.0_f64, |a, v| a.max(v.abs())),
            _ => [sh[Dof::HULL_ROLL.index()], zl - zr]
                .iter()
                .fold(0.0_f64, |a, v| a.max(v.abs())),
        };
        assert!(off <= 1e-10 * big, "{block} mode leaks out of its block");
        assert!(sh[Dof::HULL_PITCH.index()].abs() <= 1e-10 * big);
    }
}

#[test]
fn quarter_car_pitch_is_a_mechanism_and_statics_still_solve() {
    let v = quarter_car().vehicle();
    let model = Model::from_vehicle(&v);
    let modes = modal::undamped(&model).unwrap();
    assert_eq!(
        modes[0].frequency_hz, 0.0,
        "pitch has no stiffness at x = 0"
    );
    assert_eq!(modes[0].name, "hull pitch");
    assert!(modes[0].energy_share > 1.0 - 1e-12);
    assert!(modes[1].frequency_hz > 0.1);

    let s = statics::solve(&v, &model).expect("gravity does not load the pitch mechanism");
    assert!(
        s.used_pseudo_inverse,
        "K is singular: the fallback path is used"
    );
    // Closed form: each side carries half the weight through the pad and the
    // track-tension spring; each suspension carries half of hull plus seat.
    let w = QC.g * (QC.m_h + QC.m_s + 2.0 * QC.m_w);
    let kw = QC.k_g + QC.k_tt;
    let z_w = -0.5 * w / kw;
    let z_h = z_w - 0.5 * QC.g * (QC.m_h + QC.m_s) / QC.k;
    let z_s = z_h - QC.g * QC.m_s / QC.k_s;
    assert!(rel(s.total_weight_n, w) <= 1e-12);
    assert!(rel(s.sum_wheel_loads_n, w) <= 1e-9);
    for st in &s.stations {
        assert!(
            rel(st.wheel_load_n, 0.5 * w) <= 1e-9,
            "{} load {}",
            st.name,
            st.wheel_load_n
        );
        assert!(rel(st.pad_load_n, 0.5 * w * QC.k_g / kw) <= 1e-9);
        assert!(rel(st.suspension_force_n, 0.5 * QC.g * (QC.m_h + QC.m_s)) <= 1e-9);
    }
    let want = [z_h, 0.0, 0.0, z_s, z_w, z_w];
    let scale = z_s.abs();
    for (d, (&got, &w)) in s.q.iter().zip(&want).enumerate() {
        assert!(
            (got - w).abs() <= 1e-9 * scale,
            "q[{d}] = {got:e}, closed form {w:e}"
        );
    }
}

/// The same quarter car with its seat moved aft: gravity now loads the pitch
/// mechanism, and statics must refuse rather than return a wrong answer.
#[test]
fn quarter_car_with_offset_seat_has_no_equilibrium() {
    let mut spec = quarter_car();
    spec.seat.3 = -0.5;
    let v = spec.vehicle();
    let model = Model::from_vehicle(&v);
    assert!(matches!(
        statics::solve(&v, &model),
        Err(statics::StaticError::Mechanism { .. })
    ));
}

// ------------------------------------------------------- (c) bounce–pitch --

/// Two stations per side on nearly rigid ground (k_g = 1e10 N/m) with a
/// 0.5 kg seat tuned to 30 Hz, far above the ~1–2 Hz hull modes: the
/// classical 2-DOF bounce–pitch model `BP`, to `BouncePitch::tolerance`
/// (its bounds are stated there).
#[test]
fn bounce_pitch_on_rigid_ground_matches_the_two_dof_model() {
    let model = Model::from_vehicle(&bounce_pitch(&BP).vehicle());
    let modes = modal::undamped(&model).unwrap();

    let kf = 2.0 * BP.k_f;
    let (_, k12, _) = BP.stiffness();
    let want_hz = BP.roots().map(|l| l.sqrt() / TAU);

    let hull_modes: Vec<_> = modes
        .iter()
        .filter(|m| {
            m.energy_shares[Dof::HULL_BOUNCE.index()] + m.energy_shares[Dof::HULL_PITCH.index()]
                > 0.5
        })
        .collect();
    assert_eq!(
        hull_modes.len(),
        2,
        "one bounce-like and one pitch-like mode"
    );
    let tol = BP.tolerance();
    for (m, &f) in hull_modes.iter().zip(&want_hz) {
        assert!(
            rel(m.frequency_hz, f) <= tol,
            "{}: {} Hz vs closed form {f} Hz (tol {tol:e})",
            m.name,
            m.frequency_hz
        );
    }
    // The two are genuinely coupled (k_f a ≠ k_r b) and both names occur.
    assert!(k12.abs() > 0.1 * kf * BP.a);
    let mut names: Vec<_> = hull_modes.iter().map(|m| m.name.as_str()).collect();
    names.sort_unstable();
    assert_eq!(names, ["hull bounce", "hull pitch"]);
}

// --------------------------------------------------------- (d) BMP-II seat --

#[test]
fn bmp2_coupled_seat_bounce_is_2_25_hz() {
    let model = Model::from_vehicle(&Vehicle::bmp2());
    let modes = modal::undamped(&model).unwrap();
    let seat: Vec<_> = modes.iter().filter(|m| m.name == "seat bounce").collect();
    assert_eq!(seat.len(), 1, "exactly one mode is seat-dominated");
    let f = seat[0].frequency_hz;
    assert!(
        rel(f, 2.25) <= 0.01,
        "seat bounce {f} Hz, paper Table 4 2.25 Hz"
    );
    // It is a coupled mode: not the uncoupled sqrt(k_s/m_s)/2π of the file.
    let uncoupled = (17_500.0_f64 / 90.0).sqrt() / (2.0 * PI);
    assert!(rel(f, uncoupled) > 1e-3);
}
