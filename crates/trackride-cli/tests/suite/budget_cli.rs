//! Bounded work and exact messages from the command line (issue #10 §2,
//! §5): a study too big for the memory budget or the work budget, or a
//! step past the sample limit, is refused with exit code 2 before any
//! folder is made and any run starts, in one message naming `--dt-s`,
//! `--max-memory-gb` or the options to change; bad values name the option
//! as typed; calibrations and strain records are bounded.

use crate::common;

use common::{assert_user_error, bmp2_edited, report, run, stations_toml, temp, text};

/// The BMP-II with a 1e6 kg hull on 1e12 N/m wheel rates and pads: a mode
/// at 19.2 kHz, so the automatic step is 5 µs.
fn stiff_vehicle(tag: &str) -> std::path::PathBuf {
    let p = temp(tag);
    std::fs::write(
        &p,
        bmp2_edited(&[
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
        ]),
    )
    .unwrap();
    p
}

/// Each message of the run appears once (the chain of causes does not
/// repeat it).
#[track_caller]
fn said_once(o: &std::process::Output, phrase: &str) {
    let e = text(&o.stderr);
    assert_eq!(e.matches(phrase).count(), 1, "{e}");
    assert_eq!(e.matches("error:").count(), 1, "{e}");
}

#[test]
fn a_report_above_the_memory_budget_exits_2_before_its_folder() {
    let vehicle = stiff_vehicle("stiff.toml");
    let out = temp("stiff-report");
    let o = report(&vehicle, &out, &[]);
    assert_user_error(
        &o,
        &[
            "--max-memory-gb 4",
            "--dt-s",
            "GiB",
            "highest mode at 19191",
        ],
    );
    assert!(!out.exists(), "the refused report made {}", out.display());
    // A larger budget is accepted by the check (and then the sample limit
    // of the ride-limit curve at 5 µs refuses it, naming the step).
    let o = report(&vehicle, &out, &["--max-memory-gb", "1000"]);
    assert_user_error(&o, &["--dt-s", "ride-limit curve"]);
    assert!(!out.exists());
    let _ = std::fs::remove_file(&vehicle);
}

#[test]
fn steps_past_the_sample_limit_exit_2_with_one_message_naming_dt() {
    let out = temp("fine-report");
    let o = run(&["report", "--dt-s", "0.0001", "--out", out.to_str().unwrap()]);
    assert_user_error(&o, &["--dt-s 0.0001", "ride-limit curve", "samples"]);
    said_once(&o, "36,072,001 samples");
    assert!(!out.exists());
    let o = run(&["report", "--dt-s", "1e-6", "--out", out.to_str().unwrap()]);
    assert_user_error(&o, &["--dt-s 0.000001", "60,000,001 samples"]);
    assert!(!out.exists());
    let o = run(&["ride-limit", "--dt-s", "1e-5"]);
    assert_user_error(&o, &["--dt-s 0.00001", "--length-m", "--min-kmh"]);
    said_once(&o, "360,720,001 samples");
}

#[test]
fn a_ride_limit_above_the_work_budget_exits_2_before_any_run() {
    let vehicle = temp("light-hull.toml");
    std::fs::write(
        &vehicle,
        stations_toml(50, (10.0, 40.0, 10.0), (1.0, 175.0, 6.36)),
    )
    .unwrap();
    for classes in ["A-H", "D"] {
        let o = run(&[
            "ride-limit",
            "--vehicle",
            vehicle.to_str().unwrap(),
            "--classes",
            classes,
        ]);
        assert_user_error(
            &o,
            &[
                "state-steps",
                "--length-m",
                "--min-kmh",
                "176.39 Hz",
                "--dt-s",
            ],
        );
    }
    let _ = std::fs::remove_file(&vehicle);
}

#[test]
fn options_are_named_as_typed_in_their_units() {
    let o = run(&["ride-limit", "--obstacle-m", "1e-9"]);
    assert_user_error(&o, &["--obstacle-m 0.000000001", "0.001 m"]);
    assert!(!text(&o.stderr).contains("height_m"));
    let o = run(&["ride-limit", "--obstacle-m", "3"]);
    assert_user_error(&o, &["--obstacle-m 3"]);
    let o = run(&["ride-limit", "--rms-mm", "1e9"]);
    assert_user_error(&o, &["--rms-mm 1000000000", "100 m RMS"]);
    let o = run(&["ride-limit", "--length-m", "1e-9"]);
    assert_user_error(&o, &["--length-m 0.000000001", "10 m"]);
    let o = run(&["ride-limit", "--max-kmh", "1e9"]);
    assert_user_error(&o, &["--max-kmh", "500 km/h"]);
    let out = temp("long-sim");
    let o = run(&[
        "simulate",
        "--duration-s",
        "1e9",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_user_error(&o, &["--duration-s 1000000000 at --dt-s 0.001"]);
    assert!(!out.exists());
    let o = run(&["comfort", "--duration-s", "5"]);
    assert_user_error(&o, &["--duration-s 5", "0.20 s long", "--duration-s 5.8"]);
}

#[test]
fn calibrations_and_strain_records_are_bounded() {
    let o = run(&["loads", "--calibrate", "1e308@1e-308"]);
    assert_user_error(&o, &["--calibrate 1e308@1e-308", "load_n = 1e308 N"]);
    let o = run(&["loads", "--calibrate", "14028@1e-308"]);
    assert_user_error(&o, &["strain_ue = 1e-308"]);
    let strain = temp("strain.csv");
    std::fs::write(&strain, "t,e\n0,1\n0.001,2e300\n0.002,3\n").unwrap();
    let o = run(&["loads", "--strain", strain.to_str().unwrap()]);
    let file = strain.display().to_string();
    assert_user_error(&o, &[&format!("{file}:3:1"), "column `e`", "2e300"]);
    let _ = std::fs::remove_file(&strain);
    // The measurement set's calibration has the same bounds.
    let set = common::edited_copy(
        "tiny-calibration",
        &[(
            "manifest.toml",
            Box::new(|t: &str| t.replace("\"14028@48.32\"", "\"1e9@1e-308\"")),
        )],
    );
    let o = run(&["compare", "--measured", set.to_str().unwrap()]);
    assert_user_error(&o, &["manifest.toml", "strain_calibration"]);
    common::cleanup(&set);
}

/// A sine of zero amplitude (a flat road) is valid everywhere: `course
/// check`, `simulate` and `loads` (Eq. 10 gives 0 N) all accept it.
#[test]
fn a_flat_sine_is_valid_for_every_command() {
    let o = run(&["course", "show", "sine-7m"]);
    let course = temp("flat-sine.toml");
    let flat: String = text(&o.stdout)
        .lines()
        .map(|l| {
            if l.starts_with("amplitude_m") {
                "amplitude_m = 0.0".to_string()
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    std::fs::write(&course, flat).unwrap();
    let c = course.to_str().unwrap();
    let o = run(&["course", "check", c]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let o = run(&["loads", "--course", c, "--duration-s", "10"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let out = text(&o.stdout);
    assert!(out.contains("Y = 0 m"), "{out}");
    assert!(!out.contains("NaN") && !out.contains("inf"), "{out}");
    let _ = std::fs::remove_file(&course);
}
