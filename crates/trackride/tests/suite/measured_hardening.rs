//! Measured data against the model, hardened (issue 10 §4): a doubtful lag
//! is warned about, the lag found stays inside the window searched, a
//! constant record is refused and a flat window gives undefined (NaN, never
//! ±∞) ratios with a warning, implausible values are refused, every record
//! error found after loading is an `InputError` naming the file, the field
//! and the line, a time gap is named at its own row, and the duration the
//! records imply is capped as an explicit `duration_s` is.

use std::path::PathBuf;

use trackride::InputError;
use trackride::Vehicle;
use trackride::measured::synthetic::{self, SyntheticSpec};
use trackride::measured::{self, Comparison, MeasuredError, MeasurementSet};

/// A fresh folder under the system temp dir.
fn temp_dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!(
        "trackride-measured-hard-{tag}-{}",
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// An edit of one file of the example set.
type Edit<'a> = (&'a str, Box<dyn Fn(&str) -> String>);

/// The example set with `edits` applied, loaded (or its error), the folder removed.
fn load_edited(tag: &str, edits: Vec<Edit<'_>>) -> Result<MeasurementSet, InputError> {
    let dir = temp_dir(tag);
    let files = synthetic::make(&Vehicle::bmp2(), "bmp2", &SyntheticSpec::example()).unwrap();
    for (name, text) in &files {
        let mut t = text.clone();
        for (file, edit) in &edits {
            if file == name {
                t = edit(&t);
            }
        }
        std::fs::write(dir.join(name), t).unwrap();
    }
    let r = measured::load(&dir);
    std::fs::remove_dir_all(&dir).unwrap();
    r
}

fn manifest(edit: impl Fn(&str) -> String + 'static) -> Edit<'static> {
    ("manifest.toml", Box::new(edit))
}

fn csv(file: &'static str, edit: impl Fn(&str) -> String + 'static) -> Edit<'static> {
    (file, Box::new(edit))
}

/// The example's manifest with `max_lag_s = 10.0` replaced.
fn max_lag(v: &str) -> Edit<'static> {
    let v = v.to_string();
    manifest(move |t| t.replace("max_lag_s = 10.0", &format!("max_lag_s = {v}")))
}

/// Offset alignment instead of cross-correlation.
fn offset(lag_s: f64) -> Edit<'static> {
    manifest(move |t| {
        t.replace(
            "method = \"xcorr\"\nchannel = \"hull_cg\"\nmax_lag_s = 10.0\nsubsample = true",
            &format!("method = \"offset\"\noffset_s = {lag_s}"),
        )
    })
}

/// Each data row of a CSV (after the comment and the header) through `f(row index, cells)`.
fn rows(text: &str, f: impl Fn(usize, &mut Vec<String>)) -> String {
    let mut out = String::new();
    for (i, line) in text.lines().enumerate() {
        if i >= 2 {
            let mut cells: Vec<String> = line.split(',').map(str::to_string).collect();
            f(i - 2, &mut cells);
            out.push_str(&cells.join(","));
        } else {
            out.push_str(line);
        }
        out.push('\n');
    }
    out
}

fn parts(e: &InputError) -> (String, String, usize) {
    match e {
        InputError::Invalid {
            file, path, line, ..
        } => (file.clone(), path.clone(), *line),
        InputError::Io { file, .. } => (file.clone(), String::new(), 0),
    }
}

/// The error names `file_end`, `path` and `line` (0: any line ≥ 1), and says `reason`.
fn assert_at(e: &InputError, file_end: &str, path: &str, line: usize, reason: &str) {
    let (file, p, l) = parts(e);
    let msg = e.to_string();
    assert!(file.ends_with(file_end), "file: {msg}");
    assert_eq!(p, path, "{msg}");
    if line > 0 {
        assert_eq!(l, line, "{msg}");
    } else {
        assert!(l >= 1, "{msg}");
    }
    assert!(msg.contains(reason), "`{reason}` missing: {msg}");
}

/// A broken set: tag, edits, and the file end, path, line (0: any) and
/// reason of its error.
type Case<'a> = (&'a str, Vec<Edit<'a>>, &'a str, &'a str, usize, &'a str);

fn compare_ok(set: &MeasurementSet) -> Comparison {
    measured::compare(set).expect("comparison runs")
}

#[test]
fn a_lag_outside_the_window_is_warned_about_and_a_good_one_is_not() {
    let good = compare_ok(&load_edited("lag-good", vec![]).unwrap());
    assert!(good.lag.suspect.is_none(), "{:?}", good.lag.suspect);
    assert!(good.warnings.is_empty(), "{:?}", good.warnings);

    // The true lag is −6.43 s: within ±3 s the best peak is a weak side lobe.
    let c = compare_ok(&load_edited("lag-weak", vec![max_lag("3.0")]).unwrap());
    assert!(c.lag.lag_s.abs() <= 3.0, "{}", c.lag.lag_s);
    let rho = c.lag.correlated.as_ref().unwrap().1;
    assert!(rho < measured::compare::MIN_PEAK_COEFFICIENT, "{rho}");
    let w = c.lag.suspect.clone().expect("a weak peak is doubtful");
    assert!(
        w.contains("weak") && w.contains("alignment.max_lag_s"),
        "{w}"
    );
    assert!(c.warnings.contains(&w), "{:?}", c.warnings);

    // Within ±1.5 ms the peak lies at the bound of the lags searched.
    let c = compare_ok(&load_edited("lag-bound", vec![max_lag("0.0015")]).unwrap());
    let w = c
        .lag
        .suspect
        .clone()
        .expect("a peak at the bound is doubtful");
    assert!(w.contains("at the bound"), "{w}");
    assert!(c.warnings.contains(&w), "{:?}", c.warnings);
}

#[test]
fn the_lag_found_lies_inside_the_window_searched() {
    // Record clock starting on the grid (t₀ = 0) and off it (t₀ = 0.3 ms),
    // refined and whole-sample peaks.
    for (tag, shift, subsample) in [
        ("on", 0.0, true),
        ("off", 0.0003, true),
        ("off-whole", 0.0003, false),
    ] {
        for m in [0.0015, 0.002, 0.0101] {
            let edits = vec![
                max_lag(&m.to_string()),
                manifest(move |t| {
                    t.replace("subsample = true", &format!("subsample = {subsample}"))
                }),
                csv("accelerations.csv", move |t| {
                    rows(t, |_, c| {
                        let v: f64 = c[0].parse().unwrap();
                        c[0] = format!("{:.4}", v + shift);
                    })
                }),
            ];
            let c = compare_ok(&load_edited(&format!("window-{tag}"), edits).unwrap());
            assert!(
                c.lag.lag_s.abs() <= m + 1e-12,
                "{tag}, ±{m} s: lag {} s",
                c.lag.lag_s
            );
        }
    }
    // A window shorter than one step of the common rate is refused, naming the field.
    let e = load_edited("window-tiny", vec![max_lag("1e-9")]).unwrap_err();
    assert_at(
        &e,
        "manifest.toml",
        "alignment.max_lag_s",
        0,
        "shorter than one step",
    );
}

#[test]
fn constant_records_are_refused_naming_the_channel() {
    for (tag, value) in [("zero", "0"), ("constant", "9.81"), ("rounding", "")] {
        let value = value.to_string();
        let e = load_edited(
            &format!("const-{tag}"),
            vec![csv("accelerations.csv", move |t| {
                rows(t, |i, c| {
                    c[3] = if value.is_empty() {
                        // 9.81 with a wobble in the 12th digit: rounding, not a signal.
                        format!("{}", 9.81 + if i % 2 == 0 { 1e-11 } else { 0.0 })
                    } else {
                        value.clone()
                    }
                })
            })],
        )
        .unwrap_err();
        assert_at(
            &e,
            "accelerations.csv",
            "column `seat`",
            3,
            "constant record",
        );
    }
}

#[test]
fn a_window_where_a_record_is_flat_gives_undefined_ratios_and_a_warning() {
    // Offset −3 s puts record time 0 at simulated 3 s, before the course
    // (4.8 s): the gyro varies only over its first second, before the window.
    let set = load_edited(
        "flat",
        vec![
            offset(-3.0),
            csv("gyro_strain.csv", |t| {
                rows(t, |i, c| {
                    if i >= 200 {
                        c[0] = "0.0".into();
                    }
                })
            }),
        ],
    )
    .unwrap();
    let c = compare_ok(&set);
    let g = c
        .channels
        .iter()
        .find(|ch| ch.name == "pitch_gyro")
        .unwrap();
    assert!(g.measured_flat && !g.simulated_flat);
    for (what, v) in [
        ("pp ratio", g.pp_ratio()),
        ("pp error", g.pp_error_pct()),
        ("rms ratio", g.rms_ratio()),
        ("rms error", g.rms_error_pct()),
        ("correlation", g.correlation),
        ("dominant", g.measured_dominant_hz),
    ] {
        assert!(v.is_nan(), "{what}: {v} (undefined must be NaN, never ±∞)");
    }
    assert!(g.gain.is_finite() && g.simulated_dominant_hz.is_finite());
    assert!(
        c.warnings
            .iter()
            .any(|w| w.contains("`pitch_gyro`") && w.contains("flat")),
        "{:?}",
        c.warnings
    );
    // The other channels are untouched, and no value anywhere is infinite.
    for ch in &c.channels {
        for v in [ch.pp_ratio(), ch.rms_ratio(), ch.gain, ch.correlation] {
            assert!(!v.is_infinite(), "{}: {v}", ch.name);
        }
        if ch.name != "pitch_gyro" {
            assert!(
                !ch.measured_flat && ch.pp_ratio().is_finite(),
                "{}",
                ch.name
            );
        }
    }
    for t in &c.transmissibility {
        for v in [t.measured_pp_ratio, t.simulated_pp_ratio, t.measured_h1] {
            assert!(!v.is_infinite(), "{}: {v}", t.label);
        }
    }
    // The ratio helper: a zero or flat denominator is NaN.
    assert!(measured::compare::ratio(1.0, 0.0, false).is_nan());
    assert!(measured::compare::ratio(1.0, 1e-310, false).is_nan());
    assert!(measured::compare::ratio(1.0, 2.0, true).is_nan());
    assert_eq!(measured::compare::ratio(1.0, 2.0, false), 0.5);
}

#[test]
fn implausible_values_are_refused_naming_file_line_and_column() {
    // Row k of the data is on line k + 3.
    let cell = |file: &'static str, col: usize, row: usize, v: &'static str| {
        csv(file, move |t| {
            rows(t, |i, c| {
                if i == row {
                    c[col] = v.into();
                }
            })
        })
    };
    let cases: Vec<(&str, Edit<'_>, &str, &str, usize, &str)> = vec![
        (
            "accel-1e300",
            cell("accelerations.csv", 2, 47, "1e300"),
            "accelerations.csv",
            "column `hull_station1`",
            50,
            "value 1e300 m/s^2 is beyond the plausible ±10000 m/s^2",
        ),
        (
            "accel-g",
            cell("accelerations.csv", 1, 10, "-2000"),
            "accelerations.csv",
            "column `hull_cg`",
            13,
            "±1019.716 g (1e4 m/s^2)",
        ),
        (
            "rate",
            cell("gyro_strain.csv", 0, 5, "1e3"),
            "gyro_strain.csv",
            "column `pitch_gyro`",
            8,
            "rad/s",
        ),
        (
            "strain",
            cell("gyro_strain.csv", 1, 7, "2e5"),
            "gyro_strain.csv",
            "column `strain_station4`",
            10,
            "±100000 ue",
        ),
        (
            "time",
            cell("accelerations.csv", 0, 3999, "1e300"),
            "accelerations.csv",
            "column `time_s`",
            4002,
            "beyond ±86400 s",
        ),
        (
            "calibration",
            manifest(|t| t.replace("14028@48.32", "1e300@1")),
            "manifest.toml",
            "conditions.strain_calibration",
            0,
            "≤ 1e9 N",
        ),
    ];
    for (tag, edit, file, path, line, reason) in cases {
        let e = load_edited(tag, vec![edit]).unwrap_err();
        assert_at(&e, file, path, line, reason);
    }
}

#[test]
fn record_errors_found_after_reading_name_file_field_and_line() {
    let cases: Vec<Case<'_>> = vec![
        (
            // Time in ms: 20,000 "s" of record.
            "ms",
            vec![csv("accelerations.csv", |t| {
                rows(t, |_, c| {
                    let v: f64 = c[0].parse().unwrap();
                    c[0] = format!("{:.1}", v * 1000.0);
                })
            })],
            "accelerations.csv",
            "column `time_s`",
            4003,
            "is the time column in seconds?",
        ),
        (
            // A start time that puts the record an hour late.
            "start",
            vec![manifest(|t| {
                t.replacen(
                    "sample_rate_hz = 200.0",
                    "sample_rate_hz = 200.0\nstart_time_s = 80000.0",
                    1,
                )
            })],
            "manifest.toml",
            "channels[3].start_time_s",
            0,
            "longer than the 3600 s allowed",
        ),
        (
            // A huge given offset: the record's events 5,000 s into the run.
            "offset",
            vec![offset(-5000.0)],
            "manifest.toml",
            "alignment.offset_s",
            0,
            "longer than the 3600 s allowed",
        ),
        (
            "tiny-dt",
            vec![manifest(|t| t.replace("dt_s = 0.001", "dt_s = 1e-7"))],
            "manifest.toml",
            "simulation.dt_s",
            0,
            "more than the limit",
        ),
        (
            "coarse-dt",
            vec![manifest(|t| t.replace("dt_s = 0.001", "dt_s = 0.05"))],
            "manifest.toml",
            "simulation.dt_s",
            0,
            "too coarse for the highest mode",
        ),
        (
            "short-duration",
            vec![manifest(|t| {
                t.replace("dt_s = 0.001", "dt_s = 0.001\nduration_s = 1e-6")
            })],
            "manifest.toml",
            "simulation.duration_s",
            0,
            "shorter than one step",
        ),
        (
            "samples",
            vec![manifest(|t| {
                t.replace("dt_s = 0.001", "dt_s = 1e-4\nduration_s = 3600")
            })],
            "manifest.toml",
            "simulation.dt_s",
            0,
            "exceed the limit",
        ),
        (
            // Every record before the run at any lag searched.
            "before",
            vec![
                csv("accelerations.csv", |t| {
                    rows(t, |_, c| {
                        let v: f64 = c[0].parse().unwrap();
                        c[0] = format!("{:.3}", v - 100.0);
                    })
                }),
                manifest(|t| {
                    t.replace(
                        "sample_rate_hz = 200.0",
                        "sample_rate_hz = 200.0\nstart_time_s = -100.0",
                    )
                }),
            ],
            "accelerations.csv",
            "column `time_s`",
            4003,
            "fall before the simulation starts",
        ),
    ];
    for (tag, edits, file, path, line, reason) in cases {
        let e = load_edited(tag, edits).unwrap_err();
        assert_at(&e, file, path, line, reason);
    }

    // Found by the comparison: one record that meets the run at no lag
    // searched (an alignment error, which the CLI reports at the lag field),
    // and a speed at which the run never reaches the course.
    let set = load_edited(
        "negative",
        vec![csv("accelerations.csv", |t| {
            rows(t, |_, c| {
                let v: f64 = c[0].parse().unwrap();
                c[0] = format!("{:.3}", v - 50.0);
            })
        })],
    )
    .unwrap();
    let e = measured::compare(&set).unwrap_err();
    assert!(
        matches!(&e, MeasuredError::Alignment(m) if m.contains("never meets")),
        "{e}"
    );
    assert_eq!(set.lag_field.path, "alignment.max_lag_s");
    assert!(set.lag_field.line > 1);
    let set = load_edited(
        "slow",
        vec![manifest(|t| {
            t.replace("speed_kmh = 15.0", "speed_kmh = 1e-9")
        })],
    )
    .unwrap();
    match measured::compare(&set).unwrap_err() {
        MeasuredError::Input(e) => assert_at(
            &e,
            "manifest.toml",
            "conditions.speed_kmh",
            0,
            "reaches the course",
        ),
        e => panic!("{e}"),
    }
    // A simulation error says its message once (no chained source repeating it).
    let e = MeasuredError::from(trackride::sim::SimError::BadSetting {
        name: "dt_s",
        value: 1.0,
        reason: "a reason".into(),
    });
    assert!(std::error::Error::source(&e).is_none());
    assert_eq!(e.to_string().matches("a reason").count(), 1);
}

#[test]
fn a_time_gap_is_named_at_its_row() {
    // 100 rows (0.5 s) missing after data row 100: the mean step grows by
    // 2.6 %, every step differs from it, but the gap is the step to the row
    // after row 100 (line 104).
    let e = load_edited(
        "gap",
        vec![csv("accelerations.csv", |t| {
            let mut lines: Vec<&str> = t.lines().collect();
            lines.drain(103..203);
            lines.join("\n") + "\n"
        })],
    )
    .unwrap_err();
    assert_at(
        &e,
        "accelerations.csv",
        "column `time_s`",
        104,
        "0.5 s → 1.005 s",
    );
}

#[test]
fn the_duration_the_records_imply_is_capped() {
    // A sample_rate_hz typo: 4001 samples at 0.5 Hz are 8,000 s.
    let e = load_edited(
        "rate",
        vec![manifest(|t| {
            t.replacen("sample_rate_hz = 200.0", "sample_rate_hz = 0.5", 1)
        })],
    )
    .unwrap_err();
    assert_at(
        &e,
        "manifest.toml",
        "channels[3].sample_rate_hz",
        0,
        "span 8000 s, longer than the 3600 s",
    );
    // Records ending at 3590 s + the 10 s lag bound + 1 s: 3601 s implied.
    let e = load_edited(
        "late",
        vec![manifest(|t| {
            t.replace(
                "sample_rate_hz = 200.0",
                "sample_rate_hz = 200.0\nstart_time_s = 3570.0",
            )
        })],
    )
    .unwrap_err();
    assert_at(
        &e,
        "manifest.toml",
        "channels[3].start_time_s",
        0,
        "would have to last 3601 s",
    );
    // Within the cap: the run is as long as implied, and records only the
    // channels compared.
    let set = load_edited("cap-ok", vec![]).unwrap();
    assert_eq!(set.simulated_duration_s(), 20.0 + 10.0 + 1.0);
    let c = compare_ok(&set);
    assert_eq!(c.response.channels.len(), set.records.len());
    assert!((c.response.time_s.last().unwrap() - 31.0).abs() < 1e-9);
}

#[test]
fn band_pass_corners_are_bounded_and_a_corner_above_a_records_nyquist_is_warned_about() {
    let band = |b: &'static str| {
        manifest(move |t| {
            t.replace(
                "remove_mean = true",
                &format!("remove_mean = true\nband_pass_hz = {b}"),
            )
        })
    };
    for b in [
        "[1e-300, 20.0]",
        "[0.001, 20.0]",
        "[0.3, 1e300]",
        "[0.3, nan]",
    ] {
        let e = load_edited("band-bad", vec![band(b)]).unwrap_err();
        assert_at(
            &e,
            "manifest.toml",
            "conditioning.band_pass_hz",
            0,
            "0 < low < high ≤ 450 Hz",
        );
    }
    let c = compare_ok(&load_edited("band-nyquist", vec![band("[0.3, 150.0]")]).unwrap());
    assert!(
        c.warnings
            .iter()
            .any(|w| w.contains("`hull_cg`") && w.contains("above its Nyquist frequency 100")),
        "{:?}",
        c.warnings
    );
}
