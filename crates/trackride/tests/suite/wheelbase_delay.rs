//! The road input with and without the wheelbase delay (`sim::WheelbaseDelay`):
//! `simulate` is `simulate_on` the delayed input; on an in-phase sine a
//! fore-aft symmetric vehicle does not pitch at all without the delay (only
//! the delay between the axles excites pitch), while with it it does; a road
//! input built for another speed is refused.

use trackride::sim::{self, RoadInput, RunSettings, SimError, Solver, WheelbaseDelay};
use trackride::terrain::Course;
use trackride::{Model, Vehicle};

/// Two stations per side at x = ±1.2 m, equal wheels and suspensions, seat on
/// the CG: bounce and pitch are uncoupled (Σ k x = 0).
const SYMMETRIC: &str = r#"
name = "fore-aft symmetric test vehicle"
[hull]
mass_kg = 8000.0
pitch_inertia_kg_m2 = 9000.0
roll_inertia_kg_m2 = 4000.0
[seat]
mass_kg = 90.0
stiffness_n_per_m = 17500.0
damping_n_s_per_m = 600.0
x_m = 0.0
y_m = 0.0
[ground]
stiffness_n_per_m = 300000.0
damping_n_s_per_m = 1000.0
[track_tension]
model = "none"
[suspensions.s]
spring.wheel_rate_n_per_m = 80000.0
damper.compression_n_s_per_m = 4000.0
damper.rebound_n_s_per_m = 4000.0
[[stations]]
side = "left"
x_m = 1.2
y_m = 1.2
wheel_mass_kg = 150.0
suspension = "s"
[[stations]]
side = "left"
x_m = -1.2
y_m = 1.2
wheel_mass_kg = 150.0
suspension = "s"
[[stations]]
side = "right"
x_m = 1.2
y_m = -1.2
wheel_mass_kg = 150.0
suspension = "s"
[[stations]]
side = "right"
x_m = -1.2
y_m = -1.2
wheel_mass_kg = 150.0
suspension = "s"
"#;

fn settings(duration_s: f64) -> RunSettings {
    RunSettings {
        speed_mps: 15.0 / 3.6,
        duration_s,
        dt_s: 1e-3,
        solver: Solver::Linear,
    }
}

fn peak_abs(r: &sim::Response, name: &str) -> f64 {
    r.channel(name)
        .unwrap()
        .data
        .iter()
        .fold(0.0, |m, v| m.max(v.abs()))
}

#[test]
fn simulate_is_simulate_on_the_delayed_road() {
    let v = Vehicle::bmp2();
    let m = Model::from_vehicle(&v);
    let c = Course::builtin("apg-bumps").unwrap();
    let s = settings(12.0);
    let a = sim::simulate(&v, &m, &c, &s, &mut |_| {}).unwrap();
    let road = RoadInput::with_delay(&v, &c, s.speed_mps, WheelbaseDelay::Delayed);
    let b = sim::simulate_on(&v, &m, &road, &s, &mut |_| {}).unwrap();
    assert_eq!(a.time_s, b.time_s);
    assert_eq!(a.channels, b.channels);
}

#[test]
fn without_the_delay_a_symmetric_vehicle_does_not_pitch_on_an_in_phase_sine() {
    let v = Vehicle::from_toml_str(SYMMETRIC, "symmetric.toml").unwrap();
    let m = Model::from_vehicle(&v);
    let c = Course::builtin("sine-7m").unwrap();
    let s = settings(15.0);
    let delayed = sim::simulate(&v, &m, &c, &s, &mut |_| {}).unwrap();
    let road = RoadInput::with_delay(&v, &c, s.speed_mps, WheelbaseDelay::Undelayed);
    let undelayed = sim::simulate_on(&v, &m, &road, &s, &mut |_| {}).unwrap();
    let pitch_delayed = peak_abs(&delayed, "pitch_rate");
    let pitch_undelayed = peak_abs(&undelayed, "pitch_rate");
    // 2.4 m wheelbase on a 7 m sine: the axles are 123° apart, a strong pitch input.
    // Pitch rates are in rad/s: 5 deg/s.
    assert!(
        pitch_delayed > 5f64.to_radians(),
        "delayed pitch rate {pitch_delayed} rad/s"
    );
    // Round-off only: nothing excites pitch or roll without the delay.
    assert!(
        pitch_undelayed < 1e-9 * pitch_delayed,
        "undelayed pitch rate {pitch_undelayed} rad/s"
    );
    assert!(peak_abs(&undelayed, "roll_rate") < 1e-9 * pitch_delayed);
    // Both wheels of a side carry the same road.
    assert_eq!(
        undelayed.channel("road_L1").unwrap().data,
        undelayed.channel("road_L2").unwrap().data
    );
    // And the hull still bounces.
    assert!(peak_abs(&undelayed, "accel_hull_cg") > 0.5);
}

#[test]
fn a_road_input_for_another_speed_is_refused() {
    let v = Vehicle::bmp2();
    let m = Model::from_vehicle(&v);
    let c = Course::builtin("sine-7m").unwrap();
    let s = settings(1.0);
    let road = RoadInput::with_delay(&v, &c, 2.0 * s.speed_mps, WheelbaseDelay::Undelayed);
    match sim::simulate_on(&v, &m, &road, &s, &mut |_| {}) {
        Err(SimError::BadSetting { name, .. }) => assert_eq!(name, "speed_mps"),
        other => panic!("expected BadSetting, got {other:?}"),
    }
}
