//! `trackride compare --measured DIR` and `trackride report --measured DIR`
//! on the committed SYNTHETIC example set, whose lag, gains and noise are
//! known; and clean failures (exit code 2, file, field or column, line)
//! for a bad set.

use crate::common;

use std::path::{Path, PathBuf};
use std::process::Output;

use common::{assert_user_error, cleanup, example, run, text};
use serde_json::Value;

/// A copy of the example set in a fresh temp folder, `edit` applied to `file`.
fn broken_copy(tag: &str, file: &'static str, edit: impl Fn(&str) -> String + 'static) -> PathBuf {
    common::edited_copy(tag, &[(file, Box::new(edit))])
}

#[test]
fn compare_prints_the_tables_and_recovers_the_lag() {
    let dir = example();
    let o = run(&["compare", "--measured", dir.to_str().unwrap()]);
    let out = text(&o.stdout);
    assert!(o.status.success(), "{}", text(&o.stderr));
    for needle in [
        "SYNTHETIC",
        "alignment: lag -6.43",
        "Measured vs simulated per channel",
        "accel_hull_cg",
        "pitch_rate",
        "wheel station 1 → hull CG (Table 11)",
        "hull CG → seat (Table 12)",
        "Road loads",
        "strain × calibration",
    ] {
        assert!(out.contains(needle), "`{needle}` missing in:\n{out}");
    }
}

#[test]
fn compare_json_carries_lag_gains_and_tables() {
    let dir = example();
    let o = run(&["compare", "--measured", dir.to_str().unwrap(), "--json"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let v: Value = serde_json::from_str(&text(&o.stdout)).expect("valid JSON");
    assert_eq!(v["synthetic"], true);
    let lag = v["alignment"]["lag_s"].as_f64().unwrap();
    assert!((lag - -6.4321).abs() <= 1e-3, "{lag}");
    let gains = [1.05, 0.97, 1.02, 1.04, 0.98];
    let ch = v["channels"].as_array().unwrap();
    assert_eq!(ch.len(), gains.len());
    for (c, g) in ch.iter().zip(gains) {
        let got = c["gain_meas_over_sim"].as_f64().unwrap();
        assert!((got / g - 1.0).abs() < 0.01, "{}: {got} vs {g}", c["name"]);
        assert!(c["correlation"].as_f64().unwrap() > 0.99);
    }
    assert_eq!(v["transmissibility"].as_array().unwrap().len(), 2);
    assert_eq!(v["road_loads"][0]["from_strain"], true);
}

/// `trackride report --measured DIR --out OUT`.
fn report_measured(dir: &Path, out: &Path) -> Output {
    run(&[
        "report",
        "--measured",
        dir.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ])
}

#[test]
fn report_with_measured_adds_the_experiment_section() {
    let out = std::env::temp_dir().join(format!("trackride-compare-report-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let dir = example();
    let o = report_measured(&dir, &out);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(html.contains("<section id=\"experiment\">"));
    assert!(html.contains("11. Experiment vs simulation"));
    assert!(html.contains("SYNTHETIC"));
    // Time-history and PSD overlays for each of the five channels, with both colours.
    assert_eq!(html.matches("id=\"plot-experiment-time-").count(), 5);
    assert_eq!(html.matches("id=\"plot-experiment-psd-").count(), 5);
    for t in [
        "experiment_channels",
        "experiment_transmissibility",
        "experiment_road_loads",
    ] {
        let csv = std::fs::read_to_string(out.join("tables").join(format!("{t}.csv"))).unwrap();
        assert!(csv.lines().count() >= 2, "{t}: {csv}");
    }
    let summary: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["measured"]["synthetic"], true);
    std::fs::remove_dir_all(&out).unwrap();
}

/// `compare` on the example set with `edit` applied to `file` exits 2 with every needle.
fn compare_refuses(
    tag: &str,
    file: &'static str,
    edit: impl Fn(&str) -> String + 'static,
    needles: &[&str],
) {
    let dir = broken_copy(tag, file, edit);
    let o = run(&["compare", "--measured", dir.to_str().unwrap()]);
    assert_user_error(&o, needles);
    cleanup(&dir);
}

#[test]
fn bad_sets_exit_2_naming_file_field_and_line() {
    compare_refuses(
        "unit",
        "manifest.toml",
        |t| t.replacen("unit = \"g\"", "unit = \"deg/s\"", 1),
        &["manifest.toml:", "channels[0].unit", "is an angular rate"],
    );
    compare_refuses(
        "field",
        "manifest.toml",
        |t| t.replace("[conditioning]", "[conditioning]\nsmoothing = 3"),
        &["manifest.toml:", "unknown field `smoothing`"],
    );
    compare_refuses(
        "nan",
        "gyro_strain.csv",
        |t| {
            let row = t.lines().nth(12).unwrap().to_string();
            let (_, rest) = row.split_once(',').unwrap();
            t.replacen(&row, &format!("inf,{rest}"), 1)
        },
        &["gyro_strain.csv:13:", "column `pitch_gyro`", "not finite"],
    );

    let dir = broken_copy("badspeed", "manifest.toml", |t| {
        t.replace("speed_kmh = 15.0", "speed_kmh = 0")
    });
    let out =
        std::env::temp_dir().join(format!("trackride-compare-noreport-{}", std::process::id()));
    let o = report_measured(&dir, &out);
    assert_user_error(&o, &["conditions.speed_kmh", "must be positive"]);
    assert!(!out.exists(), "no report folder for a bad set");
    cleanup(&dir);
}
