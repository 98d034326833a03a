//! The frequency response against the time simulation's steady state, and
//! superposition of per-station responses.

use crate::common;

use std::f64::consts::TAU;

use trackride::sim::{RunSettings, Solver, simulate};
use trackride::terrain::Course;
use trackride::transmissibility::{FrfInput, LinearOutput, frequency_response, input_vector};
use trackride::{Model, Vehicle};

/// Amplitude and phase (rad, of `a sin(ωt + φ)`) of the ω component of `x(t)`
/// by least squares over whole periods.
fn fit(t: &[f64], x: &[f64], omega: f64) -> (f64, f64) {
    let (a, b) = common::sine_fit(t, x, omega);
    (a.hypot(b), b.atan2(a))
}

#[test]
fn steady_state_of_the_time_simulation_matches_the_frequency_response() {
    let v = Vehicle::bmp2();
    let m = Model::from_vehicle(&v);
    let text = "name = \"fft\"\nlength_m = 266\nrun_in_m = 20\n[sine]\nwavelength_m = 7\namplitude_m = 0.01\nfade_m = 14\n";
    let course = Course::from_toml_str(text, "t.toml", None).unwrap();
    let speed = 15.0 / 3.6;
    let settings = RunSettings {
        speed_mps: speed,
        duration_s: 62.0,
        dt_s: 1e-3,
        solver: Solver::Linear,
    };
    let r = simulate(&v, &m, &course, &settings, &mut |_| {}).unwrap();
    let omega = TAU * speed / 7.0;
    // Steady window: well after the fade-in and transients (the pitch mode,
    // ζ = 0.067 at 5.2 rad/s, decays as e^{−0.35 t}: 37 s after the fade-in
    // leaves 2e-6), ending before the fade-out at t ≈ 65 s; 10 whole periods.
    let period = TAU / omega;
    let t0 = 45.0;
    let i0 = r.index_at(t0);
    let i1 = r.index_at(t0 + 10.0 * period);
    let t = &r.time_s[i0..i1];
    let input = FrfInput::Road {
        speed_mps: speed,
        right_phase_rad: 0.0,
    };
    for name in [
        "accel_hull_cg",
        "accel_seat",
        "accel_hull_L1",
        "pitch_rate",
        "susp_force_L4",
        "hull_force_dyn",
        "accel_wheel_R3",
    ] {
        let out = LinearOutput::by_name(&v, &m, name).unwrap();
        let h = frequency_response(&v, &m, &out, None, input, &[omega / TAU]).unwrap()[0].h;
        let data = &r.channel(name).unwrap().data[i0..i1];
        // Force channels include the static preload; fit removes nothing else.
        let mean = data.iter().sum::<f64>() / data.len() as f64;
        let centred: Vec<f64> = data.iter().map(|x| x - mean).collect();
        let (amp, phase) = fit(t, &centred, omega);
        // The road under the CG is Y sin(ω t + ω s0 / v); the FRF phase is
        // relative to the road at the CG (x = 0).
        let s0 = -(course.run_in_m
            + v.stations
                .iter()
                .map(|s| s.x_m.value)
                .fold(f64::MIN, f64::max));
        let road_phase = omega * s0 / speed;
        let want_amp = h.norm() * 0.01;
        let want_phase = h.arg() + road_phase;
        let dphi =
            (phase - want_phase + std::f64::consts::PI).rem_euclid(TAU) - std::f64::consts::PI;
        // Tolerances: the first-order-hold error at dt = 1 ms is ~(ωdt)²/12 ≈ 1e-6
        // relative for the hull, a few 1e-5 for a wheel fed directly by the
        // sampled road; the residual transient after 45 s is ~2e-6.
        assert!(
            (amp / want_amp - 1.0).abs() < 5e-5,
            "{name}: amplitude {amp} vs FRF {want_amp}"
        );
        assert!(dphi.abs() < 5e-5, "{name}: phase error {dphi} rad");
    }
}

#[test]
fn road_response_is_the_delayed_sum_of_station_responses() {
    let v = Vehicle::bmp2();
    let m = Model::from_vehicle(&v);
    let out = LinearOutput::by_name(&v, &m, "accel_seat").unwrap();
    let speed = 20.0 / 3.6;
    for &f in &[0.3, 1.1, 2.25, 4.0, 9.0] {
        for phase in [0.0, std::f64::consts::PI] {
            let road = FrfInput::Road {
                speed_mps: speed,
                right_phase_rad: phase,
            };
            let total = frequency_response(&v, &m, &out, None, road, &[f]).unwrap()[0].h;
            let weights = input_vector(&v, road, TAU * f);
            let (mut re, mut im) = (0.0, 0.0);
            for (i, w) in weights.iter().enumerate() {
                let hi = frequency_response(&v, &m, &out, None, FrfInput::Station(i), &[f])
                    .unwrap()[0]
                    .h;
                re += hi.re * w.re - hi.im * w.im;
                im += hi.re * w.im + hi.im * w.re;
            }
            let scale = total.norm().max(1e-12);
            assert!(
                (total.re - re).abs() < 1e-10 * scale && (total.im - im).abs() < 1e-10 * scale,
                "f = {f}"
            );
        }
    }
}

#[test]
fn anti_phase_tracks_excite_roll_far_more_than_in_phase_tracks() {
    // With tracks in anti-phase and stations at ±y, roll responds and the
    // hull CG bounce is much smaller than with tracks in phase. (In phase,
    // the BMP-II's left/right stagger still excites some roll.)
    let v = Vehicle::bmp2();
    let m = Model::from_vehicle(&v);
    let roll = LinearOutput::by_name(&v, &m, "roll_rate").unwrap();
    let bounce = LinearOutput::by_name(&v, &m, "accel_hull_cg").unwrap();
    let f = [1.7];
    let speed = 15.0 / 3.6;
    let anti = FrfInput::Road {
        speed_mps: speed,
        right_phase_rad: std::f64::consts::PI,
    };
    let inph = FrfInput::Road {
        speed_mps: speed,
        right_phase_rad: 0.0,
    };
    let r_anti = frequency_response(&v, &m, &roll, None, anti, &f).unwrap()[0]
        .h
        .norm();
    let r_in = frequency_response(&v, &m, &roll, None, inph, &f).unwrap()[0]
        .h
        .norm();
    assert!(r_anti > 4.0 * r_in, "roll anti {r_anti} vs in-phase {r_in}");
    let b_anti = frequency_response(&v, &m, &bounce, None, anti, &f).unwrap()[0]
        .h
        .norm();
    let b_in = frequency_response(&v, &m, &bounce, None, inph, &f).unwrap()[0]
        .h
        .norm();
    assert!(
        b_in > 5.0 * b_anti,
        "bounce in-phase {b_in} vs anti {b_anti}"
    );
}

/// A response's `pitch_rate` is θ̇ in rad/s, the engine's unit: its steady
/// state on a sine has the amplitude and phase of `iω Θ(ω)`, with `Θ` the
/// closed-form frequency response of the hull pitch angle `q_θ` (rad per m
/// of road), and its frequency response is exactly `iω Θ`.
#[test]
fn a_responses_pitch_rate_is_the_pitch_angle_rate_in_rad_per_s() {
    use trackride::model::Dof;
    use trackride::sim::ChannelKind;
    let v = Vehicle::bmp2();
    let m = Model::from_vehicle(&v);
    let n = m.n_dofs();
    let ns = m.n_stations();
    let mut a_q = vec![0.0; n];
    a_q[Dof::HULL_PITCH.index()] = 1.0;
    let theta = LinearOutput {
        name: "pitch_angle".into(),
        kind: ChannelKind::Displacement,
        a_q,
        a_v: vec![0.0; n],
        a_a: vec![0.0; n],
        b_r: vec![0.0; ns],
        b_rd: vec![0.0; ns],
    };
    let rate = LinearOutput::by_name(&v, &m, "pitch_rate").unwrap();
    assert_eq!(rate.kind.unit(), "rad/s");
    let speed = 15.0 / 3.6;
    let omega = TAU * speed / 7.0;
    let input = FrfInput::Road {
        speed_mps: speed,
        right_phase_rad: 0.0,
    };
    let f = [omega / TAU];
    let h_theta = frequency_response(&v, &m, &theta, None, input, &f).unwrap()[0].h;
    let h_rate = frequency_response(&v, &m, &rate, None, input, &f).unwrap()[0].h;
    let want = h_theta * num_complex::Complex64::new(0.0, omega);
    assert!(
        (h_rate - want).norm() <= 1e-12 * want.norm(),
        "{h_rate} vs iω Θ = {want}"
    );
    // The recorded channel: a 10 mm sine, steady window as in the test above.
    let text = "name = \"fft\"\nlength_m = 266\nrun_in_m = 20\n[sine]\nwavelength_m = 7\namplitude_m = 0.01\nfade_m = 14\n";
    let course = Course::from_toml_str(text, "t.toml", None).unwrap();
    let settings = RunSettings {
        speed_mps: speed,
        duration_s: 62.0,
        dt_s: 1e-3,
        solver: Solver::Linear,
    };
    let r = simulate(&v, &m, &course, &settings, &mut |_| {}).unwrap();
    let period = TAU / omega;
    let (i0, i1) = (r.index_at(45.0), r.index_at(45.0 + 10.0 * period));
    let c = r.channel("pitch_rate").unwrap();
    assert_eq!(c.unit(), "rad/s");
    let (amp, _) = fit(&r.time_s[i0..i1], &c.data[i0..i1], omega);
    let want_amp = omega * h_theta.norm() * 0.01;
    // A deg/s channel would be 57.3 times this.
    assert!(
        (amp / want_amp - 1.0).abs() < 5e-5,
        "pitch_rate amplitude {amp} rad/s vs ω |Θ| Y = {want_amp} rad/s"
    );
}
