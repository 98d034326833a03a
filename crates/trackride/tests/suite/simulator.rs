//! The prepared [`Simulator`]: channel selection, reuse across speeds, and
//! agreement with [`simulate`] bit for bit.

use trackride::sim::{
    NonlinearOptions, RoadInput, RunSettings, SimError, Simulator, Solver, Tolerances,
    available_channels, simulate,
};
use trackride::terrain::Course;
use trackride::{Model, Vehicle};

fn nonlinear() -> Solver {
    Solver::Nonlinear {
        method: trackride::sim::NonlinearMethod::Dopri5,
        options: NonlinearOptions::ALL,
        tolerances: Tolerances::default(),
    }
}

#[test]
fn selected_channels_equal_the_same_channels_of_a_full_run() {
    let vehicle = Vehicle::bmp2();
    let model = Model::from_vehicle(&vehicle);
    let course = Course::builtin("apg-bumps").unwrap();
    let speed = 20.0 / 3.6;
    // Not a multiple of the recorder's block length, so the last block is partial.
    let duration = 12.3456;
    let names = [
        "accel_seat",
        "susp_force_L3",
        "lift_off_R6",
        "pitch_rate",
        "susp_defl_L1",
        "hull_force_dyn",
        "accel_hull_R2",
    ];
    for solver in [Solver::Linear, nonlinear()] {
        let settings = RunSettings {
            speed_mps: speed,
            duration_s: duration,
            dt_s: 2e-3,
            solver,
        };
        let full = simulate(&vehicle, &model, &course, &settings, &mut |_| {}).unwrap();
        let sim = Simulator::new(&vehicle, &model, 2e-3, solver, Some(&names)).unwrap();
        let road = RoadInput::new(&vehicle, &course, speed);
        let some = sim.run(&road, speed, duration, &mut |_| {}).unwrap();
        assert_eq!(some.time_s, full.time_s);
        // Output order is the full run's order, not the order asked for.
        let order: Vec<&str> = full
            .channels
            .iter()
            .map(|c| c.name.as_str())
            .filter(|n| names.contains(n))
            .collect();
        let got: Vec<&str> = some.channels.iter().map(|c| c.name.as_str()).collect();
        assert_eq!(got, order);
        for ch in &some.channels {
            let reference = full.channel(&ch.name).unwrap();
            assert_eq!(ch.data.len(), full.time_s.len(), "{}", ch.name);
            assert_eq!(
                ch.data,
                reference.data,
                "{} ({})",
                ch.name,
                solver_name(solver)
            );
        }
    }
}

fn solver_name(s: Solver) -> &'static str {
    match s {
        Solver::Linear => "linear",
        Solver::Nonlinear { .. } => "nonlinear",
    }
}

#[test]
fn one_simulator_serves_many_speeds_exactly_as_separate_runs() {
    let vehicle = Vehicle::bmp2();
    let model = Model::from_vehicle(&vehicle);
    let course = Course::builtin("iso-d").unwrap();
    let sim = Simulator::new(
        &vehicle,
        &model,
        1e-3,
        Solver::Linear,
        Some(&["accel_seat"]),
    )
    .unwrap();
    for kmh in [5.0, 17.0, 40.0] {
        let speed = kmh / 3.6;
        let settings = RunSettings {
            speed_mps: speed,
            duration_s: 8.0,
            dt_s: 1e-3,
            solver: Solver::Linear,
        };
        let full = simulate(&vehicle, &model, &course, &settings, &mut |_| {}).unwrap();
        let road = RoadInput::new(&vehicle, &course, speed);
        let seat = sim.run(&road, speed, 8.0, &mut |_| {}).unwrap();
        assert_eq!(seat.channels.len(), 1);
        assert_eq!(
            seat.channels[0].data,
            full.channel("accel_seat").unwrap().data
        );
        assert_eq!(seat.course_entry_time_s, full.course_entry_time_s);
    }
}

#[test]
fn every_available_channel_is_recorded_by_a_full_run_in_that_order() {
    let vehicle = Vehicle::bmp2();
    let model = Model::from_vehicle(&vehicle);
    let course = Course::builtin("sine-7m").unwrap();
    let settings = RunSettings {
        speed_mps: 4.0,
        duration_s: 1.0,
        dt_s: 1e-3,
        solver: Solver::Linear,
    };
    let full = simulate(&vehicle, &model, &course, &settings, &mut |_| {}).unwrap();
    let names: Vec<String> = available_channels(&vehicle)
        .into_iter()
        .map(|c| c.0)
        .collect();
    let recorded: Vec<String> = full.channels.iter().map(|c| c.name.clone()).collect();
    assert_eq!(names, recorded);
}

#[test]
fn bad_simulator_settings_are_errors() {
    let vehicle = Vehicle::bmp2();
    let model = Model::from_vehicle(&vehicle);
    let err =
        Simulator::new(&vehicle, &model, 1e-3, Solver::Linear, Some(&["accel_sea"])).unwrap_err();
    match err {
        SimError::BadSetting { name, reason, .. } => {
            assert_eq!(name, "channels");
            assert!(reason.contains("accel_sea"), "{reason}");
        }
        other => panic!("expected BadSetting, got {other:?}"),
    }
    assert!(matches!(
        Simulator::new(&vehicle, &model, 0.0, Solver::Linear, None),
        Err(SimError::BadSetting { name: "dt_s", .. })
    ));
    assert!(matches!(
        Simulator::new(&vehicle, &model, 0.05, Solver::Linear, None),
        Err(SimError::StepTooCoarse { .. })
    ));
    let sim = Simulator::new(&vehicle, &model, 1e-3, Solver::Linear, None).unwrap();
    let course = Course::builtin("sine-7m").unwrap();
    let road = RoadInput::new(&vehicle, &course, 4.0);
    for (speed, duration, name) in [
        (4.0, -1.0, "duration_s"),
        (5.0, 1.0, "speed_mps"),
        (4.0, 1e-4, "dt_s"),
    ] {
        match sim.run(&road, speed, duration, &mut |_| {}) {
            Err(SimError::BadSetting { name: n, .. }) => assert_eq!(n, name),
            other => panic!("expected BadSetting {name}, got {other:?}"),
        }
    }
}

#[test]
fn run_into_reuses_buffers_and_equals_a_fresh_run() {
    use trackride::sim::Response;
    let vehicle = Vehicle::bmp2();
    let model = Model::from_vehicle(&vehicle);
    let course = Course::builtin("apg-bumps").unwrap();
    let sim = Simulator::new(&vehicle, &model, 1e-3, Solver::Linear, None).unwrap();
    let mut out = Response::empty();
    // A longer run first, then shorter ones at other speeds into the same buffers.
    for (kmh, duration) in [(15.0, 9.0), (25.0, 4.0), (8.0, 6.5)] {
        let speed = kmh / 3.6;
        let road = RoadInput::new(&vehicle, &course, speed);
        sim.run_into(&road, speed, duration, &mut out, &mut |_| {})
            .unwrap();
        let fresh = sim.run(&road, speed, duration, &mut |_| {}).unwrap();
        assert_eq!(out.time_s, fresh.time_s);
        assert_eq!(out.channels, fresh.channels, "{kmh} km/h");
        assert_eq!(out.course_entry_time_s, fresh.course_entry_time_s);
        assert_eq!(out.warnings, fresh.warnings);
    }
    // A refused run leaves the buffer empty rather than stale.
    let road = RoadInput::new(&vehicle, &course, 3.0);
    assert!(
        sim.run_into(&road, 3.0, -1.0, &mut out, &mut |_| {})
            .is_err()
    );
    assert!(out.time_s.is_empty() && out.channels.is_empty());
}
