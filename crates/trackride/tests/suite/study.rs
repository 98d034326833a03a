//! The paper study from the library alone (`trackride::study`), on the
//! default vehicle: the headline numbers against the golden fixture
//! (`tests/data/bmp2_reference.json`) and the paper's tables, as the CLI's
//! report tests check them through the binary.

use std::path::PathBuf;

use serde_json::Value;
use trackride::model::Dof;
use trackride::paper::{self, Location};
use trackride::study::differences::Differences;
use trackride::study::{
    self, DT_S, FrfPath, RunKind, Steps, Study, TrackKey, location_channel, match_table4,
};
use trackride::vehicle::{BMP2_FILE_NAME, BMP2_TOML};
use trackride::{Model, Vehicle};

fn bmp2() -> Vehicle {
    Vehicle::from_toml_str(BMP2_TOML, BMP2_FILE_NAME).expect("embedded vehicle")
}

fn fixture() -> Value {
    let path =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/bmp2_reference.json");
    let text = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
    serde_json::from_str(&text).expect("fixture is valid JSON")
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn steps_and_table_mapping_without_runs() {
    let v = bmp2();
    let model = Model::from_vehicle(&v);
    let steps = Steps::choose(&model, None).unwrap();
    assert_eq!(steps.tracks_s, DT_S);
    assert_eq!(
        steps.ride_limit_s,
        trackride::mobility::ride_limit::DEFAULT_DT_S
    );
    // A step above the absorbed-power filter's 10 ms is refused, typed.
    assert!(matches!(
        Steps::choose(&model, Some(0.02)),
        Err(study::StepError::FilterRate { .. })
    ));
    assert_eq!(
        location_channel(&v, Location::HullCg).as_deref(),
        Some("accel_hull_cg")
    );
    assert_eq!(
        location_channel(&v, Location::WheelStation(1)).as_deref(),
        Some("accel_hull_L1")
    );
    // Table 6: the k-th station of either side is the paper's station k.
    for (i, st) in v.stations.iter().enumerate() {
        let k = v
            .side_stations(st.side)
            .position(|s| s.name == st.name)
            .unwrap();
        assert_eq!(
            study::table6(&v, i),
            Some(paper::TABLE6_STATIC_WHEEL_LOADS_N[k])
        );
    }
    // Course loading by name, with the embedded names on a miss.
    assert_eq!(
        study::course::load_course("sine-7m").unwrap().course.name,
        "sine-7m"
    );
    match study::course::load_course("no-such-course") {
        Err(study::course::CourseError::NotFound { embedded, .. }) => {
            assert!(embedded.contains("apg-bumps"), "{embedded}")
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn table4_matching_agrees_with_the_fixture() {
    let fx = fixture();
    let v = bmp2();
    let model = Model::from_vehicle(&v);
    let und = trackride::modal::undamped(&model).unwrap();
    let dam = trackride::modal::damped(&model).unwrap();
    let f_fixture: Vec<f64> = fx["frequencies_hz"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    let matches = match_table4(&model, &und, &dam);
    assert_eq!(matches.len(), paper::TABLE4_NATURAL_FREQUENCIES.len());
    let hz = |d: Dof| {
        let m = matches.iter().find(|m| m.dof == d).expect("row of the DOF");
        und[m.undamped.expect("matched")].frequency_hz
    };
    // The fixture's lowest four modes, in frequency order: pitch, bounce, roll, seat.
    assert!(rel(hz(Dof::HULL_PITCH), f_fixture[0]) < 1e-9);
    assert!(rel(hz(Dof::HULL_BOUNCE), f_fixture[1]) < 1e-9);
    assert!(rel(hz(Dof::HULL_ROLL), f_fixture[2]) < 1e-9);
    assert!(rel(hz(Dof::SEAT_BOUNCE), f_fixture[3]) < 1e-9);
    // The seat row is the one Table 4 gets right (2.25 Hz).
    assert!((hz(Dof::SEAT_BOUNCE) - 2.25).abs() < 0.01);
    // Each mode is used once.
    let mut used: Vec<usize> = matches.iter().filter_map(|m| m.undamped).collect();
    used.sort_unstable();
    used.dedup();
    assert_eq!(used.len(), matches.len());
}

#[test]
fn paper_study_headline_numbers() {
    let v = bmp2();
    let model = Model::from_vehicle(&v);
    let steps = Steps::choose(&model, None).unwrap();
    let s = Study::compute(&v, paper::TEST_SPEED_KMH, steps, &|_| {}).unwrap();
    assert_eq!(s.tracks.len(), 2);
    for t in &s.tracks {
        assert_eq!(t.runs.len(), RunKind::ALL.len());
        for r in &t.runs {
            assert!(r.response.warnings.is_empty(), "{:?}", r.response.warnings);
        }
    }
    // The sine's excitation is v/λ = (15 / 3.6) / 7 Hz.
    let sine = s.track(TrackKey::Sine);
    let f = sine.excitation.unwrap().frequency_hz;
    assert!(rel(f, 15.0 / 3.6 / 7.0) < 1e-12);
    // Wheels lift off in the nonlinear run; the linear model pulls them down.
    let nl = sine.run(RunKind::Nonlinear);
    assert!(nl.lift_off_share() > 0.0 && nl.lift_off_share() < 0.2);
    // The static solution carries the weight.
    assert!(rel(s.statics.sum_wheel_loads_n, s.statics.total_weight_n) < 1e-9);
    // Frequency responses: with every station on one input the vehicle
    // follows the road as a rigid body well below its first mode (0.83 Hz).
    for path in [FrfPath::RoadToHullCg, FrfPath::HullCgToSeat] {
        let c = s.frf.iter().find(|c| c.path == path).unwrap();
        assert!(rel(c.undelayed[0].0, study::frf::F_MIN_HZ) < 1e-12);
        assert!(
            (c.undelayed[0].1 - 1.0).abs() < 0.05,
            "{path:?}: {:?}",
            c.undelayed[0]
        );
    }

    let d = Differences::of(&s).unwrap();
    // Eq. 10 corrected (Y²) gives 26,407 N, the printed form more.
    assert!((d.eq10.corrected_n - 26_407.0).abs() < 5.0);
    assert!(d.eq10.as_printed_n > d.eq10.corrected_n);
    assert_eq!(d.eq10.paper_n, paper::EQ10_PRINTED_N);
    assert!(d.eq10.corrected_is_closer);
    // Eq. 2 with the paper's geometry does not give the stated 75,530 N/m.
    let w = d.wheel_rate.as_ref().expect("torsion-bar geometry");
    assert_eq!(
        w.k_used_n_per_m,
        paper::STATED_TORSION_BAR_WHEEL_RATE_N_PER_M
    );
    assert!(w.k_eq2_n_per_m > 1.3 * w.k_used_n_per_m);
    // Table 6 sums to 60,773 N for one side, below half the weight.
    assert_eq!(d.static_loads.paper_one_side_n, 60_773.0);
    assert!(d.static_loads.half_weight_n > d.static_loads.paper_one_side_n);
    // The stations without a damper, and their hop mode undamped without the pads.
    let u = d.undamped_stations.as_ref().expect("undamped stations");
    assert_eq!(u.stations, ["L3", "L4", "L5", "R3", "R4", "R5"]);
    assert!(u.min_zeta_without_pad < 1e-6 && u.min_zeta_with_pad > 0.01);
    // The hull modes against Table 4: roll above pitch, against the paper.
    let hull = |m: &str| {
        d.modal_frequencies
            .hull
            .iter()
            .find(|h| h.motion == m)
            .unwrap()
            .trackride_hz
    };
    assert!(hull("roll") > hull("pitch"));
    // Read as rad/s, the paper's sine pitch rates fit the delayed model best.
    let (best, _) = d.pitch_rates.best_pitch.unwrap();
    assert_eq!(
        d.pitch_rates.readings[best].paper_read_as,
        study::differences::RateUnit::RadPerS
    );
    // A library user gets the numbers as JSON.
    let json = serde_json::to_value(&d).unwrap();
    assert!((json["eq10"]["corrected_n"].as_f64().unwrap() - d.eq10.corrected_n).abs() == 0.0);
    assert!(serde_json::to_value(&s.frf).unwrap().is_array());

    // Comfort at the seat and the ride-limit curve.
    let comfort = study::comfort::seat_comfort(&s).unwrap();
    assert_eq!(comfort.len(), 2 * 2 * 2);
    assert!(
        comfort
            .iter()
            .all(|e| e.metrics.a_w > 0.0 && e.absorbed_power_w > 0.0)
    );
}
