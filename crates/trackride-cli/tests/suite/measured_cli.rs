//! `trackride compare` / `report --measured` / `comfort --signal`, hardened
//! (issue 10 §4): every user error in a measurement set exits with code 2
//! and one message naming the file, the field or column and the line; a
//! doubtful lag is said in the text, the JSON and the report; no `inf` or
//! `NaN` reaches any output; a time gap is named at its own line.

use crate::common;

use std::path::{Path, PathBuf};

use common::{Edit, edited_copy, run, temp, text};
use serde_json::Value;

fn manifest(edit: impl Fn(&str) -> String + 'static) -> Edit {
    ("manifest.toml", Box::new(edit))
}

/// Each data row of a CSV (after the comment and the header) through `f(row index, cells)`.
fn rows(file: &'static str, f: impl Fn(usize, &mut Vec<String>) + 'static) -> Edit {
    (
        file,
        Box::new(move |t: &str| {
            let mut out = String::new();
            for (i, line) in t.lines().enumerate() {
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
        }),
    )
}

/// Whether `s` holds `inf`, `infinity` or `nan` as a word (any case).
fn has_non_finite(s: &str) -> Option<String> {
    s.split(|c: char| !c.is_ascii_alphanumeric())
        .find(|w| {
            let w = w.to_ascii_lowercase();
            w == "inf" || w == "infinity" || w == "nan"
        })
        .map(|w| {
            let at = s.find(w).unwrap_or(0);
            s[at.saturating_sub(80)..(at + 40).min(s.len())].to_string()
        })
}

#[test]
fn user_errors_in_a_set_exit_2_with_one_message_naming_file_field_and_line() {
    let cases: Vec<(&str, Vec<Edit>, &str, &str)> = vec![
        (
            "ms",
            vec![rows("accelerations.csv", |_, c| {
                let v: f64 = c[0].parse().unwrap();
                c[0] = format!("{:.1}", v * 1000.0);
            })],
            "accelerations.csv:4003:1: column `time_s`:",
            "is the time column in seconds?",
        ),
        (
            "start",
            vec![manifest(|t| {
                t.replacen(
                    "sample_rate_hz = 200.0",
                    "sample_rate_hz = 200.0\nstart_time_s = 80000.0",
                    1,
                )
            })],
            "manifest.toml:55:16: channels[3].start_time_s:",
            "longer than the 3600 s allowed",
        ),
        (
            "offset",
            vec![manifest(|t| {
                t.replace(
                    "method = \"xcorr\"\nchannel = \"hull_cg\"\nmax_lag_s = 10.0\nsubsample = true",
                    "method = \"offset\"\noffset_s = -5000.0",
                )
            })],
            "manifest.toml:17:12: alignment.offset_s:",
            "longer than the 3600 s allowed",
        ),
        (
            "tiny-dt",
            vec![manifest(|t| t.replace("dt_s = 0.001", "dt_s = 1e-7"))],
            "manifest.toml:13:8: simulation.dt_s:",
            "more than the limit",
        ),
        (
            "tiny-lag",
            vec![manifest(|t| {
                t.replace("max_lag_s = 10.0", "max_lag_s = 1e-9")
            })],
            "manifest.toml:18:13: alignment.max_lag_s:",
            "shorter than one step",
        ),
        (
            // Found by the comparison: this record meets the run at no lag searched.
            "negative",
            vec![rows("accelerations.csv", |_, c| {
                let v: f64 = c[0].parse().unwrap();
                c[0] = format!("{:.3}", v - 50.0);
            })],
            "manifest.toml:18:13: alignment.max_lag_s:",
            "never meets the simulated",
        ),
        (
            // Found by the comparison: no overlap with the course after alignment.
            "overlap",
            vec![manifest(|t| {
                t.replace(
                    "method = \"xcorr\"\nchannel = \"hull_cg\"\nmax_lag_s = 10.0\nsubsample = true",
                    "method = \"offset\"\noffset_s = 500.0",
                )
                .replace("dt_s = 0.001", "dt_s = 0.001\nduration_s = 30.0")
            })],
            "alignment.offset_s:",
            "overlap the simulation's metrics window",
        ),
        (
            "slow",
            vec![manifest(|t| {
                t.replace("speed_kmh = 15.0", "speed_kmh = 1e-9")
            })],
            "manifest.toml:9:13: conditions.speed_kmh:",
            "reaches the course",
        ),
        (
            "constant",
            vec![rows("accelerations.csv", |_, c| c[3] = "0".into())],
            "accelerations.csv:3:1: column `seat`:",
            "constant record",
        ),
        (
            "huge",
            vec![rows("accelerations.csv", |i, c| {
                if i == 47 {
                    c[2] = "1e300".into();
                }
            })],
            "accelerations.csv:50:1: column `hull_station1`:",
            "beyond the plausible ±10000 m/s^2",
        ),
        (
            "rate",
            vec![manifest(|t| {
                t.replacen("sample_rate_hz = 200.0", "sample_rate_hz = 0.5", 1)
            })],
            "manifest.toml:54:18: channels[3].sample_rate_hz:",
            "span 8000 s",
        ),
    ];
    for (tag, edits, place, reason) in cases {
        let dir = edited_copy(tag, &edits);
        let o = run(&["compare", "--measured", dir.to_str().unwrap()]);
        let e = text(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{tag}: {e}");
        assert!(!e.contains("panicked"), "{tag}: {e}");
        assert!(e.contains(place), "{tag}: `{place}` missing in: {e}");
        assert_eq!(e.matches("error:").count(), 1, "{tag}: {e}");
        assert_eq!(
            e.matches(reason).count(),
            1,
            "{tag}: `{reason}` once in: {e}"
        );
        assert!(o.stdout.is_empty(), "{tag}: {}", text(&o.stdout));
        let _ = std::fs::remove_dir_all(&dir);
    }
}

/// The example with the lag search too narrow (±3 s for a −6.43 s lag: a
/// weak side lobe) and a gyro record that varies only over its first second,
/// before the comparison window (flat there).
fn doubtful_and_flat(tag: &str) -> PathBuf {
    edited_copy(
        tag,
        &[
            manifest(|t| t.replace("max_lag_s = 10.0", "max_lag_s = 3.0")),
            rows("gyro_strain.csv", |i, c| {
                if i >= 200 {
                    c[0] = "0.0".into();
                }
            }),
        ],
    )
}

#[test]
fn a_doubtful_lag_and_a_flat_channel_are_said_everywhere_and_nothing_is_inf_or_nan() {
    let dir = doubtful_and_flat("doubtful");
    let d = dir.to_str().unwrap();

    let o = run(&["compare", "--measured", d]);
    let (out, err) = (text(&o.stdout), text(&o.stderr));
    assert!(o.status.success(), "{err}");
    assert!(
        out.contains("peak ρ = 0.142") && out.contains("DOUBTFUL"),
        "{out}"
    );
    assert!(
        err.contains("warning: alignment: the cross-correlation peak of `hull_cg` is weak"),
        "{err}"
    );
    assert!(
        err.contains("warning: channel `pitch_gyro`: the measured record"),
        "{err}"
    );
    let row = out.lines().find(|l| l.starts_with("pitch_gyro")).unwrap();
    assert!(row.contains('—'), "{row}");
    for s in [&out, &err] {
        assert_eq!(has_non_finite(s), None);
    }

    let o = run(&["compare", "--measured", d, "--json"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let json = text(&o.stdout);
    assert_eq!(has_non_finite(&json), None);
    let v: Value = serde_json::from_str(&json).unwrap();
    let w = v["alignment"]["warning"].as_str().expect("a warning");
    assert!(w.contains("weak"), "{w}");
    assert!(v["warnings"].as_array().unwrap().iter().any(|x| x == w));
    let g = &v["channels"][3];
    assert_eq!(g["name"], "pitch_gyro");
    assert_eq!(g["measured_flat"], true);
    for k in [
        "pp_ratio_sim_over_meas",
        "pp_error_pct",
        "rms_error_pct",
        "correlation",
    ] {
        assert!(g[k].is_null(), "{k}: {}", g[k]);
    }

    let out = temp("doubtful-report");
    let _ = std::fs::remove_dir_all(&out);
    let o = run(&["report", "--measured", d, "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    let section = &html[html.find("<section id=\"experiment\">").unwrap()..];
    assert!(section.contains("DOUBTFUL"), "alignment line");
    assert!(
        section
            .contains("<b>Warning:</b> alignment: the cross-correlation peak of `hull_cg` is weak"),
        "warning paragraph"
    );
    assert_eq!(has_non_finite(&html), None);
    for entry in std::fs::read_dir(out.join("tables")).unwrap() {
        let p = entry.unwrap().path();
        let t = std::fs::read_to_string(&p).unwrap();
        assert_eq!(has_non_finite(&t), None, "{}", p.display());
    }
    let channels = std::fs::read_to_string(out.join("tables/experiment_channels.csv")).unwrap();
    let row = channels
        .lines()
        .find(|l| l.starts_with("pitch_gyro"))
        .unwrap();
    assert!(row.contains(",,"), "undefined cells are empty: {row}");
    let summary = std::fs::read_to_string(out.join("summary.json")).unwrap();
    assert_eq!(has_non_finite(&summary), None);
    let _ = std::fs::remove_dir_all(&out);
    let _ = std::fs::remove_dir_all(&dir);
}

fn write(tag: &str, name: &str, body: &str) -> PathBuf {
    let dir = temp(tag);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, body).unwrap();
    p
}

#[test]
fn comfort_signal_names_a_long_gap_at_its_line() {
    // 3 s at 1 kHz, 100 samples missing after the sample at 1.5 s (line
    // 1502): the mean step is 3.4 % long, so every step is off it; the gap
    // is the step to line 1503.
    let mut body = String::from("time [s],a_z [m/s^2]\n");
    for i in (0..=3000).filter(|i| !(1501..1601).contains(i)) {
        let t = i as f64 / 1000.0;
        body.push_str(&format!(
            "{t:.3},{:.6}\n",
            (std::f64::consts::TAU * 4.0 * t).sin()
        ));
    }
    let p = write("gap", "gap.csv", &body);
    let o = run(&["comfort", "--signal", p.to_str().unwrap()]);
    let e = text(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(e.contains("gap.csv:1503:1: column `time [s]`"), "{e}");
    assert!(e.contains("1.5 s → 1.601 s"), "{e}");
    let _ = std::fs::remove_dir_all(p.parent().unwrap_or(Path::new(".")));
}
