//! Bounded work (issue #10 §2): a run's cost grows linearly with its
//! duration, and a model too stiff for the chosen solver is refused at once
//! instead of running for minutes.

use crate::common;

use trackride::mobility::{self, RideLimitError, RideLimitSettings, RoughnessLevel, ride_limit};
use trackride::modal::StepLimit;
use trackride::sim::{
    NonlinearOptions, RoadInput, RunSettings, SimError, Simulator, Solver, StiffCause, Tolerances,
    simulate,
};
use trackride::study::{self, StudyError};
use trackride::terrain::Course;
use trackride::{Model, Vehicle};

/// Channels of the decay tests: displacements, rates and accelerations of
/// the hull, the seat and a wheel (what the state and its derivative give).
const DECAY_CHANNELS: [&str; 7] = [
    "disp_hull_cg",
    "disp_seat",
    "accel_seat",
    "pitch_rate",
    "roll_rate",
    "accel_wheel_L1",
    "susp_defl_L1",
];

/// After the road ends the motion decays: the BMP-II's least damped mode
/// (hull bounce, ζ ω ≈ 0.4 /s) takes about 1,750 s from centimetres to the
/// subnormal numbers below 2.2e-308, on which the processor spends a
/// hundred times longer per multiply-add; a seat-only run of 8,000 s took
/// 40 times as long as one of 2,000 s. A run of 2,600 s over `sine-7m`
/// (the rear wheel leaves it at 69 s) passes that point: no sample of any
/// solver may be subnormal, and the decayed motion must end as exact zeros.
#[test]
fn decayed_motion_never_becomes_subnormal() {
    let vehicle = Vehicle::bmp2();
    let model = Model::from_vehicle(&vehicle);
    let course = Course::builtin("sine-7m").unwrap();
    let nonlinear = Solver::Nonlinear {
        method: trackride::sim::NonlinearMethod::Dopri5,
        options: NonlinearOptions::ALL,
        tolerances: Tolerances::default(),
    };
    for solver in [Solver::Linear, nonlinear] {
        let sim = Simulator::new(&vehicle, &model, 5e-3, solver, Some(&DECAY_CHANNELS)).unwrap();
        let road = RoadInput::new(&vehicle, &course, 15.0 / 3.6);
        let r = sim.run(&road, 15.0 / 3.6, 2600.0, &mut |_| {}).unwrap();
        assert_eq!(r.channels.len(), DECAY_CHANNELS.len());
        for ch in &r.channels {
            let bad = ch.data.iter().position(|v| *v != 0.0 && !v.is_normal());
            assert!(
                bad.is_none(),
                "{solver:?}: {} is subnormal ({:e}) at t = {} s",
                ch.name,
                ch.data[bad.unwrap()],
                r.time_s[bad.unwrap()]
            );
            assert_eq!(
                ch.data.last().copied(),
                Some(0.0),
                "{solver:?}: {} has not decayed to zero",
                ch.name
            );
        }
    }
}

/// `f()` on another thread, failing the test if it has not returned within
/// `minutes` (a watchdog for the "never hangs" tests: without the checks
/// they test, these runs take hours; with them, well under a second).
fn within_minutes<T: Send + 'static>(minutes: u64, f: impl FnOnce() -> T + Send + 'static) -> T {
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let _ = tx.send(f());
    });
    rx.recv_timeout(std::time::Duration::from_secs(60 * minutes))
        .expect("the run neither finished nor stopped: it hangs")
}

/// The BMP-II with `edits` applied (each `(from, to, count)`).
fn edited(edits: &[(&str, &str, usize)]) -> Vehicle {
    common::bmp2_edited(edits)
}

/// A 0.1 kg seat on a 1e9 N·s/m damper (both inside the allowed ranges).
const STIFF_SEAT: &[(&str, &str, usize)] = &[
    ("mass_kg = { value = 90,", "mass_kg = { value = 0.1,", 1),
    (
        "damping_n_s_per_m = { value = 636,",
        "damping_n_s_per_m = { value = 1e9,",
        1,
    ),
];

/// Road wheels of 1 kg (every station) and bump stops of 1e12 N/m.
const LIGHT_WHEELS_STIFF_STOPS: &[(&str, &str, usize)] = &[
    (
        "wheel_mass_kg = { value = 145.07,",
        "wheel_mass_kg = { value = 1,",
        6,
    ),
    (
        "wheel_mass_kg = { value = 398.7,",
        "wheel_mass_kg = { value = 1,",
        6,
    ),
    (
        "stop_stiffness_n_per_m = { value = 1.0e6,",
        "stop_stiffness_n_per_m = { value = 1e12,",
        3,
    ),
];

/// With [`LIGHT_WHEELS_STIFF_STOPS`]: equal compression and rebound
/// rates (no damper-direction switch to chatter on) and 1 mm of travel each
/// way, so the stiff stops are engaged much of the time.
const ENGAGED_STOPS: &[(&str, &str, usize)] = &[
    (
        "damper.rebound_n_s_per_m = { value = 690.93,",
        "damper.rebound_n_s_per_m = { value = 4732,",
        1,
    ),
    (
        "damper.rebound_n_s_per_m = { value = 231.44,",
        "damper.rebound_n_s_per_m = { value = 925.75,",
        1,
    ),
    ("bump_m = { value = 0.15,", "bump_m = { value = 0.001,", 3),
    (
        "rebound_m = { value = 0.10,",
        "rebound_m = { value = 0.001,",
        3,
    ),
];

/// A 60 s nonlinear run of the edited BMP-II over `sine-7m` at 15 km/h,
/// under the watchdog.
fn nonlinear_60s(edits: &[(&'static str, &'static str, usize)]) -> Result<(), SimError> {
    let edits = edits.to_vec();
    within_minutes(5, move || {
        let vehicle = edited(&edits);
        let model = Model::from_vehicle(&vehicle);
        let course = Course::builtin("sine-7m").unwrap();
        let settings = RunSettings {
            speed_mps: 15.0 / 3.6,
            duration_s: 60.0,
            dt_s: 1e-3,
            solver: Solver::Nonlinear {
                method: trackride::sim::NonlinearMethod::Dopri5,
                options: NonlinearOptions::ALL,
                tolerances: Tolerances::default(),
            },
        };
        simulate(&vehicle, &model, &course, &settings, &mut |_| {}).map(|_| ())
    })
}

/// The seat damper's rate c/m = 1e10 /s needs steps of 3.3e-10 s: 1.8e11
/// for 60 s, refused before the run, naming the damper and its time scale.
#[test]
fn a_stiff_seat_damper_is_refused_before_the_run() {
    match nonlinear_60s(STIFF_SEAT) {
        Err(e @ SimError::TooStiff { .. }) => {
            let SimError::TooStiff {
                ref element,
                ref cause,
                t_s,
                steps_needed,
                budget,
                ..
            } = e
            else {
                unreachable!()
            };
            assert_eq!(element, "seat damper");
            assert_eq!(t_s, None, "refused before the run");
            let StiffCause::TimeScale { time_scale_s } = *cause else {
                panic!("expected a time scale, got {cause:?}");
            };
            // m / c with m = 1 / (1/0.1 + 1/M_h + x²/I_p + y²/I_r) ≈ 0.1 kg.
            assert!((time_scale_s / 1e-10 - 1.0).abs() < 1e-3, "{time_scale_s}");
            assert!(steps_needed > 1e11 && (budget as f64) < 2e6, "{e}");
            assert!(e.is_user_error());
            let msg = e.to_string();
            for needle in ["seat damper", "1.00e-10 s", "--solver linear", "60 s"] {
                assert!(msg.contains(needle), "`{needle}` missing in: {msg}");
            }
        }
        other => panic!("expected TooStiff, got {other:?}"),
    }
}

/// 1 kg wheels chatter on their dampers' direction switch (and 1e12 N/m
/// stops): the run stops after two progress windows naming the damper.
#[test]
fn a_chattering_damper_stops_the_run_early_and_is_named() {
    match nonlinear_60s(LIGHT_WHEELS_STIFF_STOPS) {
        Err(
            e @ SimError::TooStiff {
                cause: StiffCause::Switching { .. },
                ..
            },
        ) => {
            let SimError::TooStiff {
                ref element,
                t_s,
                steps_needed,
                budget,
                ..
            } = e
            else {
                unreachable!()
            };
            assert!(
                element.starts_with("damper of station ")
                    || element.starts_with("ground contact of station ")
                    || element.contains("stop of station "),
                "{e}"
            );
            let t = t_s.expect("stopped during the run");
            assert!(t > 0.0 && t < 60.0, "{e}");
            assert!(steps_needed > budget as f64, "{e}");
            assert!(e.to_string().contains("chattering"), "{e}");
        }
        other => panic!("expected TooStiff by switching, got {other:?}"),
    }
}

/// With the stops engaged much of the time, their 1e-6 s time scale keeps
/// the step near 3.3e-6 s: the run stops early naming a stop.
#[test]
fn an_engaged_stiff_stop_stops_the_run_early_and_is_named() {
    match nonlinear_60s(&[LIGHT_WHEELS_STIFF_STOPS, ENGAGED_STOPS].concat()) {
        Err(
            e @ SimError::TooStiff {
                cause: StiffCause::TimeScale { .. },
                ..
            },
        ) => {
            let SimError::TooStiff {
                ref element,
                ref cause,
                t_s,
                ..
            } = e
            else {
                unreachable!()
            };
            assert!(
                element.starts_with("bump stop of station ")
                    || element.starts_with("rebound stop of station "),
                "{e}"
            );
            let StiffCause::TimeScale { time_scale_s } = *cause else {
                unreachable!()
            };
            // √(m/k) for 1 kg (and the hull's share) on 1e12 N/m.
            assert!((time_scale_s / 1e-6 - 1.0).abs() < 0.01, "{e}");
            assert!(t_s.is_some_and(|t| t > 0.0 && t < 60.0), "{e}");
        }
        other => panic!("expected TooStiff by a stop's time scale, got {other:?}"),
    }
}

/// The linear solver is exact at any stiffness: the locked seat of
/// [`STIFF_SEAT`] moves with the floor under it.
#[test]
fn the_linear_solver_runs_the_stiff_seat_and_locks_it_to_the_floor() {
    let vehicle = edited(STIFF_SEAT);
    let model = Model::from_vehicle(&vehicle);
    let course = Course::builtin("sine-7m").unwrap();
    let r = common::run(
        &vehicle,
        &model,
        &course,
        15.0 / 3.6,
        20.0,
        1e-3,
        Solver::Linear,
    );
    let seat = common::data(&r, "accel_seat");
    let floor = common::data(&r, "accel_seat_floor");
    let scale = common::max_abs(floor);
    assert!(scale > 1.0, "the floor moves: {scale}");
    let diff = seat
        .iter()
        .zip(floor)
        .fold(0.0_f64, |m, (a, b)| m.max((a - b).abs()));
    assert!(diff < 1e-3 * scale, "seat {diff} off the floor of {scale}");
}

/// A 1e12 N/m pad under 1 kg wheels puts the highest mode at 159 kHz: both
/// solvers refuse the default 1 ms step at once, saying the step needed.
#[test]
fn a_stiff_pad_on_light_wheels_is_refused_for_its_step() {
    const STIFF_PAD: &[(&str, &str, usize)] = &[
        (
            "wheel_mass_kg = { value = 145.07,",
            "wheel_mass_kg = { value = 1,",
            6,
        ),
        (
            "wheel_mass_kg = { value = 398.7,",
            "wheel_mass_kg = { value = 1,",
            6,
        ),
        (
            "stiffness_n_per_m = { value = 75530, source = \"paper Table 2: stiffness of road wheel K_wi\" }",
            "stiffness_n_per_m = { value = 1e12, source = \"test\" }",
            1,
        ),
    ];
    let vehicle = edited(STIFF_PAD);
    let model = Model::from_vehicle(&vehicle);
    let course = Course::builtin("sine-7m").unwrap();
    for solver in [
        Solver::Linear,
        Solver::Nonlinear {
            method: trackride::sim::NonlinearMethod::Dopri5,
            options: NonlinearOptions::ALL,
            tolerances: Tolerances::default(),
        },
    ] {
        let settings = RunSettings {
            speed_mps: 15.0 / 3.6,
            duration_s: 60.0,
            dt_s: 1e-3,
            solver,
        };
        match simulate(&vehicle, &model, &course, &settings, &mut |_| {}) {
            Err(
                e @ SimError::StepTooCoarse {
                    f_max_hz, dt_max_s, ..
                },
            ) => {
                assert!(f_max_hz > 1.5e5 && f_max_hz < 1.7e5, "{e}");
                assert!(dt_max_s < 7e-7, "{e}");
                assert!(e.is_user_error());
                assert!(e.to_string().contains("dt ≤ 6.2"), "{e}");
            }
            other => panic!("expected StepTooCoarse, got {other:?}"),
        }
    }
}

/// The default curve's settings and levels (classes A–H).
fn curve(dt_s: f64) -> (RideLimitSettings, Vec<RoughnessLevel>) {
    let settings = RideLimitSettings {
        dt_s,
        ..RideLimitSettings::default()
    };
    let levels = ('A'..='H')
        .map(|c| RoughnessLevel::class(c, &settings.road).unwrap())
        .collect();
    (settings, levels)
}

/// 50 stations a side under a 10 kg hull: the hull modes reach 176 Hz, the
/// step falls to 0.5 ms and the curve ran for minutes. The study refuses it
/// from its estimate before any run (under the watchdog: the refusal takes
/// milliseconds), while the BMP-II's default curve and 50 stations under
/// the BMP-like hull stay below the budget, the BMP-II far below.
#[test]
fn a_ride_limit_study_beyond_the_work_budget_is_refused_before_any_run() {
    let light = common::spec::stations_a_side(50, (10.0, 40.0, 10.0), (1.0, 175.0, 6.36));
    let model = Model::from_vehicle(&light);
    let dt = StepLimit::of(&model)
        .unwrap()
        .step(ride_limit::DEFAULT_DT_S);
    assert_eq!(dt, 5e-4);
    let (settings, levels) = curve(dt);
    let e = within_minutes(1, move || {
        let model = Model::from_vehicle(&light);
        mobility::study(&light, &model, &levels, &settings, None, &|_| {}).map(|_| ())
    })
    .unwrap_err();
    let RideLimitError::TooMuchWork { work } = e else {
        panic!("{e}");
    };
    assert_eq!(work.states, 208);
    assert!(
        work.state_steps > 5.0 * ride_limit::MAX_STATE_STEPS,
        "{work:?}"
    );

    let (settings, levels) = curve(ride_limit::DEFAULT_DT_S);
    let fifty =
        common::spec::stations_a_side(50, (30_000.0, 150_000.0, 30_000.0), (90.0, 17_500.0, 636.0));
    for (vehicle, margin) in [(Vehicle::bmp2(), 10.0), (fifty, 1.0)] {
        let model = Model::from_vehicle(&vehicle);
        let w = ride_limit::check_work(&vehicle, &model, levels.len(), &settings, None).unwrap();
        assert!(
            w.state_steps * margin < ride_limit::MAX_STATE_STEPS,
            "{w:?}"
        );
    }
}

/// A step that gives the slowest run more samples than a run may is
/// refused before any run, naming the run and its samples.
#[test]
fn a_ride_limit_step_beyond_the_sample_limit_is_refused() {
    let v = Vehicle::bmp2();
    let (settings, levels) = curve(1e-5);
    let e = mobility::study(
        &v,
        &Model::from_vehicle(&v),
        &levels,
        &settings,
        None,
        &|_| {},
    )
    .unwrap_err();
    assert!(
        matches!(e, RideLimitError::TooManySamples { what: "absorbed-power", samples, .. } if samples > 3.6e8),
        "{e}"
    );
}

/// The report's study of a vehicle with a 19.2 kHz mode (a 1e6 kg hull on
/// 1e12 N/m wheel rates and pads): the automatic step is 5 µs and the six
/// runs would hold about 21 GiB; [`study::budget::check`] refuses it
/// before any run. The BMP-II's study is far below the 4 GiB default.
#[test]
fn a_study_beyond_the_memory_budget_is_refused_before_any_run() {
    let stiff = common::bmp2_edited(&[
        (
            "mass_kg = { value = 10250, source = \"paper Table 2: hull",
            "mass_kg = { value = 1e6, source = \"paper Table 2: hull",
            1,
        ),
        (
            "wheel_rate_n_per_m = { value = 75530,",
            "wheel_rate_n_per_m = { value = 1e12,",
            3,
        ),
        (
            "stiffness_n_per_m = { value = 75530,",
            "stiffness_n_per_m = { value = 1e12,",
            1,
        ),
    ]);
    let model = Model::from_vehicle(&stiff);
    let steps = study::Steps::choose(&model, None).unwrap();
    assert!(steps.tracks_s <= 5e-6, "{steps:?}");
    let four_gib = 4.0 * (1u64 << 30) as f64;
    let e = study::budget::check(&stiff, &model, steps, four_gib).unwrap_err();
    let StudyError::Memory {
        bytes, channels, ..
    } = e
    else {
        panic!("{e}");
    };
    assert!(bytes > 20.0 * (1u64 << 30) as f64, "{bytes}");
    assert_eq!(channels, study::recorded_channels(&stiff).len());

    let bmp2 = Vehicle::bmp2();
    let model = Model::from_vehicle(&bmp2);
    let steps = study::Steps::choose(&model, None).unwrap();
    let e = study::budget::check(&bmp2, &model, steps, four_gib).unwrap();
    assert!(e.memory_bytes * 10.0 < four_gib, "{e:?}");
    // A step that gives each 60 s run more samples than a run may.
    let fine = study::Steps {
        tracks_s: 1e-6,
        ride_limit_s: 1e-2,
    };
    assert!(matches!(
        study::budget::check(&bmp2, &model, fine, f64::INFINITY),
        Err(StudyError::TooManySamples { .. })
    ));
    // The ride-limit curve's slowest run at 0.1 ms is refused likewise.
    let fine = study::Steps {
        tracks_s: 1e-3,
        ride_limit_s: 1e-4,
    };
    assert!(matches!(
        study::budget::check(&bmp2, &model, fine, four_gib),
        Err(StudyError::RideLimit(RideLimitError::TooManySamples { .. }))
    ));
}

/// The study records 2 channels a station (suspension force and lift-off)
/// and a fixed set of at most 14, not the 7 a station of a full run: 50
/// stations a side record at most 214 channels of 710.
#[test]
fn the_study_records_two_channels_a_station() {
    let fifty =
        common::spec::stations_a_side(50, (30_000.0, 150_000.0, 30_000.0), (90.0, 17_500.0, 636.0));
    let names = study::recorded_channels(&fifty);
    assert!(trackride::sim::available_channels(&fifty).len() >= 7 * 100);
    let per_station = names
        .iter()
        .filter(|n| n.starts_with("susp_force_") || n.starts_with("lift_off_"))
        .count();
    assert_eq!(per_station, 2 * 100, "{names:?}");
    assert!(names.len() <= 2 * 100 + 14, "{names:?}");
    // Every name is a channel the simulator knows.
    let model = Model::from_vehicle(&fifty);
    let refs: Vec<&str> = names.iter().map(String::as_str).collect();
    Simulator::new(&fifty, &model, 1e-3, Solver::Linear, Some(&refs)).unwrap();
}

/// A road of a nanometre or an RMS roughness of 1000 km gave a "limit" with
/// exit 0; both are refused as settings.
#[test]
fn ride_limit_roads_are_bounded() {
    let (mut settings, _) = curve(ride_limit::DEFAULT_DT_S);
    settings.length_m = 1e-9;
    assert!(matches!(
        settings.check(),
        Err(RideLimitError::BadSetting {
            name: "length_m",
            ..
        })
    ));
    settings.length_m = ride_limit::MIN_LENGTH_M;
    settings.check().unwrap();
    assert!(matches!(
        RoughnessLevel::rms(1e6, &settings.road),
        Err(RideLimitError::BadSetting { name: "rms_m", .. })
    ));
    RoughnessLevel::rms(mobility::roughness::MAX_RMS_M, &settings.road).unwrap();
}
