//! trackride against the canonical models of `common::models`, each built as
//! a vehicle and compared with its exact answers: modal analysis, frequency
//! response and the linear and nonlinear time solvers.
//!
//! Every expected value comes from a closed form in `common::models`, never
//! from the code under test; each tolerance says where its size comes from.

use std::f64::consts::TAU;

use num_complex::Complex64;
use trackride::sim::{NonlinearOptions, Solver};
use trackride::transmissibility::{self, FrfInput, LinearOutput};
use trackride::{Model, Vehicle, modal};

use crate::common;
use common::models::{
    BP, BP_UNCOUPLED, FIXED_BASE_SEAT, QC, Sdof, bounce_pitch, fixed_base_seat,
    quarter_bounce_transmissibility, quarter_car, quarter_roll_transmissibility, quarter_seat,
};
use common::{TIGHT, data, faded_sine, run, sine_fit};

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

fn crel(a: Complex64, b: Complex64) -> f64 {
    (a - b).norm() / b.norm()
}

/// `n` log-spaced frequencies from `lo` to `hi` Hz plus `extra`.
fn grid(lo: f64, hi: f64, n: usize, extra: &[f64]) -> Vec<f64> {
    let mut f: Vec<f64> = (0..n)
        .map(|i| lo * (hi / lo).powf(i as f64 / (n - 1) as f64))
        .collect();
    f.extend_from_slice(extra);
    f
}

/// `h[input][output][frequency]` of the named outputs.
fn responses(
    v: &Vehicle,
    m: &Model,
    names: &[&str],
    inputs: &[FrfInput],
    f: &[f64],
) -> Vec<Vec<Vec<Complex64>>> {
    let outs: Vec<LinearOutput> = names
        .iter()
        .map(|n| LinearOutput::by_name(v, m, n).unwrap())
        .collect();
    let refs: Vec<&LinearOutput> = outs.iter().collect();
    transmissibility::frequency_responses(v, m, &refs, inputs, f)
        .unwrap()
        .into_iter()
        .map(|per_in| {
            per_in
                .into_iter()
                .map(|pts| pts.into_iter().map(|p| p.h).collect())
                .collect()
        })
        .collect()
}

// ------------------------------------------------------------ single DOF --

/// The seat's equation of motion is exactly the single DOF on the floor
/// under it, whatever the rest of the vehicle does: seat over floor is
/// `(k + icω)/(k − mω² + icω)` on the quarter car and on the BMP-II alike.
/// Tolerance 1e-12: both are one LU solve of a ≤ 16-DOF complex system, whose
/// rounding error is ε·κ (measured: ≤ 5e-15 over 0.2–40 Hz, so 1e-12 leaves
/// room for κ up to ~5e3); a 1 % error in the seat stiffness moves the ratio
/// by more than 1e-3 near resonance.
#[test]
fn seat_over_floor_is_the_single_dof_base_transmissibility() {
    for (label, v) in [
        ("quarter car", quarter_car().vehicle()),
        ("BMP-II", Vehicle::bmp2()),
    ] {
        let m = Model::from_vehicle(&v);
        let sdof = Sdof {
            m: v.seat.mass_kg.value,
            k: v.seat.stiffness_n_per_m.value,
            c: v.seat.damping_n_s_per_m.value,
        };
        let f = grid(0.2, 40.0, 41, &[sdof.frequency_hz()]);
        let h = responses(
            &v,
            &m,
            &["accel_seat", "accel_seat_floor"],
            &[FrfInput::Station(0)],
            &f,
        );
        let mut worst = 0.0_f64;
        for (k, &fk) in f.iter().enumerate() {
            let w = TAU * fk;
            let ratio = h[0][0][k] / h[0][1][k];
            let exact = sdof.base_transmissibility(w);
            assert!(rel(exact.norm(), sdof.base_magnitude(w)) <= 1e-14);
            assert!((exact.arg() - sdof.base_phase(w)).abs() <= 1e-14);
            worst = worst.max(crel(ratio, exact));
        }
        assert!(worst <= 1e-12, "{label}: seat/floor off by {worst:e}");
    }
    // The quarter car's seat is the oscillator the model module names.
    let q = quarter_seat();
    assert_eq!((q.m, q.k), (QC.m_s, QC.k_s));
}

/// The damped seat mode on a nearly fixed base ([`FIXED_BASE_SEAT`]) is the
/// oscillator's eigenvalue `−ζω_n + iω_d`. The base lowers the frequency by
/// at most `m_s/M_eff` relative (bound derived in analytic.rs for the
/// undamped case; seat damping only scales the same receptance term), and
/// the state-space eigensolver adds ε‖A‖/|λ| ≈ 1e-7 (‖A‖ ≈ 2e9 from the
/// 1e11 N/m wheel springs), so `2 m_s/M_eff` ≈ 3.3e-6 bounds both
/// (measured 7.9e-9).
#[test]
fn fixed_base_seat_damped_mode_is_the_oscillator() {
    let p = &FIXED_BASE_SEAT;
    let seat = p.seat(0.0);
    let sdof = Sdof::with_damping_ratio(seat.m, seat.k, 0.2);
    let model = Model::from_vehicle(&fixed_base_seat(sdof.c).vehicle());
    let modes = modal::damped(&model).unwrap();
    let seat_modes: Vec<_> = modes.iter().filter(|m| m.name == "seat bounce").collect();
    assert_eq!(seat_modes.len(), 1, "exactly one seat mode");
    let m = seat_modes[0];
    let tol = 2.0 * p.m_s / p.m_eff();
    let lam = m.eigenvalue;
    let lam = if lam.im < 0.0 { lam.conj() } else { lam };
    assert!(
        crel(lam, sdof.eigenvalue()) <= tol,
        "eigenvalue {lam} vs {} (tol {tol:e})",
        sdof.eigenvalue()
    );
    assert!(rel(m.natural_frequency_hz, sdof.frequency_hz()) <= tol);
    assert!(rel(m.damping_ratio, sdof.zeta()) <= tol);
    assert!(rel(m.frequency_hz, sdof.omega_d() / TAU) <= tol);
    assert!(m.oscillatory);
    // The closed forms agree with each other: the free decay from (1, 0) is
    // one minus the step, and its first peak is at π/ω_d with overshoot
    // e^{−ζπ/√(1−ζ²)}.
    let t_peak = std::f64::consts::PI / sdof.omega_d();
    let z = sdof.zeta();
    let overshoot = (-z * std::f64::consts::PI / (1.0 - z * z).sqrt()).exp();
    assert!(rel(sdof.step(t_peak) - 1.0, overshoot) <= 1e-12);
    assert!((sdof.free_decay(1.0, 0.0, t_peak) + overshoot).abs() <= 1e-12);
}

// ------------------------------------------------------------ quarter car --

/// Road → body of the quarter car at any frequency, both blocks: in phase
/// (station inputs summed) the hull bounce is the seat–hull–wheel chain,
/// anti-phase (differenced) the hull point over the left station is the
/// two-DOF quarter car with sprung mass `I_r/(2b²)`. Tolerance 1e-12: one LU
/// solve of the 6-DOF dynamic stiffness and the sum or difference of two
/// responses, rounding error ε·κ (measured ≤ 1.5e-15 over 0.1–50 Hz); a 1 %
/// change of any rate moves the closed form by more than 1e-4.
#[test]
fn quarter_car_road_to_body_matches_the_closed_forms() {
    let v = quarter_car().vehicle();
    let m = Model::from_vehicle(&v);
    let left = format!("accel_hull_{}", v.stations[0].name);
    let f = grid(0.1, 50.0, 61, &[]);
    let h = responses(
        &v,
        &m,
        &["disp_hull_cg", &left],
        &[FrfInput::Station(0), FrfInput::Station(1)],
        &f,
    );
    let (mut worst_b, mut worst_r) = (0.0_f64, 0.0_f64);
    for (k, &fk) in f.iter().enumerate() {
        let w = TAU * fk;
        let bounce = h[0][0][k] + h[1][0][k];
        worst_b = worst_b.max(crel(bounce, quarter_bounce_transmissibility(w)));
        let roll = (h[0][1][k] - h[1][1][k]) / (-w * w);
        worst_r = worst_r.max(crel(roll, quarter_roll_transmissibility(w)));
    }
    assert!(worst_b <= 1e-12, "bounce off by {worst_b:e}");
    assert!(worst_r <= 1e-12, "roll off by {worst_r:e}");
}

/// The time solvers on the quarter car over a sine road (in phase on both
/// tracks, both stations at x = 0): in the steady state the hull CG
/// acceleration over the road height is `−ω² Z_h/R` of the bounce chain and
/// the seat over its floor the single DOF, for the linear solver and for the
/// nonlinear one with every nonlinearity off.
///
/// Tolerances: the slowest mode (hull bounce, ζω ≈ 0.6 /s) has decayed by
/// e^{−18} ≈ 1.5e-8 of its start-up amplitude when the fit window opens at
/// 30 s; at 0.5 Hz that start-up is ~30 times the steady response, so the
/// remnant is ~5e-7 (measured 5.0e-7 for both solvers). The linear solver's
/// first-order hold at dt = 2e-4 s adds about `(ω dt)²/12` (2.1e-6 at 4 Hz,
/// measured 2.0e-6; solvers.rs §3 derives it for one DOF): tolerance 1e-5.
/// The nonlinear solver at TIGHT adds ~2e-9 of each channel's range
/// (common::TIGHT; measured 4e-11 at 4 Hz): tolerance 2e-6, four times the
/// transient remnant.
#[test]
fn time_solvers_reproduce_the_quarter_car_harmonic_response() {
    let v = quarter_car().vehicle();
    let m = Model::from_vehicle(&v);
    let (speed, dt, duration, t_fit) = (5.0, 2e-4, 40.0, 30.0);
    let road = format!("road_{}", v.stations[0].name);
    let seat = quarter_seat();
    for f_hz in [0.5, 1.3, 4.0] {
        let w = TAU * f_hz;
        let course = faded_sine(speed * (duration + 10.0), 2.0, speed / f_hz, 0.01, 5.0);
        for (solver, tol) in [
            (Solver::Linear, 1e-5),
            (
                Solver::Nonlinear {
                    method: trackride::sim::NonlinearMethod::Dopri5,
                    options: NonlinearOptions::NONE,
                    tolerances: TIGHT,
                },
                2e-6,
            ),
        ] {
            let r = run(&v, &m, &course, speed, duration, dt, solver);
            let i0 = r.index_at(t_fit);
            let t = &r.time_s[i0..];
            let phasor = |name: &str| {
                let (a, b) = sine_fit(t, &data(&r, name)[i0..], w);
                Complex64::new(a, b)
            };
            let z_r = phasor(&road);
            let hull = phasor("accel_hull_cg") / z_r;
            let want = quarter_bounce_transmissibility(w) * (-w * w);
            let e_hull = crel(hull, want);
            let ratio = phasor("accel_seat") / phasor("accel_seat_floor");
            let e_seat = crel(ratio, seat.base_transmissibility(w));
            let label = match solver {
                Solver::Linear => "linear",
                Solver::Nonlinear { .. } => "nonlinear",
            };
            eprintln!("{f_hz} Hz {label}: hull {e_hull:.2e}, seat {e_seat:.2e}");
            assert!(
                e_hull <= tol,
                "{label} at {f_hz} Hz: hull off by {e_hull:e}"
            );
            assert!(
                e_seat <= tol,
                "{label} at {f_hz} Hz: seat off by {e_seat:e}"
            );
        }
    }
}

// ----------------------------------------------------------- bounce–pitch --

/// With `k_f a = k_r b` bounce and pitch decouple: the two hull modes are at
/// `√(K/m)/2π` and `√(K_θ/I_p)/2π` (to [`BouncePitch::tolerance`], whose
/// bounds are stated in `common::models`; measured 3.5e-5 and 3.9e-6 against
/// 7.2e-5), and each is nearly pure: the pad in series makes the effective
/// `k12` about `k_max/k_g` of `k11` (9e-6), so the other coordinate's energy
/// share is of order its square (measured 7.6e-11): below 1e-8.
#[test]
fn bounce_pitch_decouples_when_k_f_a_equals_k_r_b() {
    let p = BP_UNCOUPLED;
    let (k11, k12, _) = p.stiffness();
    assert!(k12.abs() <= 1e-12 * k11 * p.a, "k_f a = k_r b");
    let (f_b, f_p) = p.uncoupled_hz();
    // The 2×2 closed form reduces to the two uncoupled frequencies.
    let roots = p.roots().map(|l| l.sqrt() / TAU);
    let mut want = [f_b, f_p];
    want.sort_by(f64::total_cmp);
    for (r, w) in roots.iter().zip(&want) {
        assert!(rel(*r, *w) <= 1e-12);
    }
    let model = Model::from_vehicle(&bounce_pitch(&p).vehicle());
    let modes = modal::undamped(&model).unwrap();
    let tol = p.tolerance();
    for (name, f, own, other) in [("hull bounce", f_b, 0, 1), ("hull pitch", f_p, 1, 0)] {
        let found: Vec<_> = modes.iter().filter(|m| m.name == name).collect();
        assert_eq!(found.len(), 1, "{name}");
        let mode = found[0];
        assert!(
            rel(mode.frequency_hz, f) <= tol,
            "{name}: {} Hz vs {f} Hz (tol {tol:e})",
            mode.frequency_hz
        );
        assert!(mode.energy_shares[other] <= 1e-8, "{name} leaks");
        assert!(mode.energy_shares[own] > 0.99);
    }
    // The coupled model is genuinely different: its roots are not these.
    let coupled = BP.roots().map(|l| l.sqrt() / TAU);
    assert!(rel(coupled[0], BP.uncoupled_hz().0.min(BP.uncoupled_hz().1)) > 1e-3);
}
