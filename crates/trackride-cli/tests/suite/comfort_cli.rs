//! The comfort command as a user runs it: metrics for the seat and the floor
//! under it on a course, metrics of a measured record with known answers,
//! and a clear error (exit code 2, file, column and line) for each bad record.

use std::f64::consts::{SQRT_2, TAU};
use std::path::PathBuf;
use std::process::{Command, Output};

use serde_json::Value;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_trackride"))
}

fn run(args: &[&str]) -> Output {
    bin().args(args).output().expect("binary runs")
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn json(o: &Output) -> Value {
    assert!(o.status.success(), "{}", stderr(o));
    serde_json::from_str(&stdout(o)).expect("valid JSON")
}

/// A file in a fresh temporary folder of this test.
fn tmp_file(tag: &str, name: &str, text: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("trackride-comfort-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

fn assert_clean_failure(o: &Output, code: i32, needles: &[&str]) {
    let e = stderr(o);
    assert_eq!(o.status.code(), Some(code), "stderr: {e}");
    assert!(!e.contains("panicked"), "{e}");
    assert!(stdout(o).is_empty(), "no partial report: {}", stdout(o));
    for n in needles {
        assert!(e.contains(n), "expected `{n}` in: {e}");
    }
}

/// `time [s],a_z [m/s^2]` rows of `A sin(2π f t)` at `fs` for `t_s` seconds.
fn sine_csv(a: f64, f: f64, fs: f64, t_s: f64) -> String {
    let mut s = String::from("time [s],a_z [m/s^2]\n");
    let n = (t_s * fs).round() as usize;
    for i in 0..n {
        let t = i as f64 / fs;
        s.push_str(&format!("{t},{}\n", a * (TAU * f * t).sin()));
    }
    s
}

fn num(v: &Value, key: &str) -> f64 {
    v[key]
        .as_f64()
        .unwrap_or_else(|| panic!("{key} missing in {v}"))
}

#[test]
fn course_run_reports_seat_and_floor() {
    let o = run(&[
        "comfort",
        "--course",
        "apg-bumps",
        "--duration-s",
        "12",
        "--json",
    ]);
    let v = json(&o);
    assert_eq!(v["source"]["kind"], "simulation");
    assert_eq!(v["sample_rate_hz"], 1000.0);
    assert_eq!(v["weighting"]["name"], "Wk");
    assert!(num(&v["weighting"]["filter"], "max_magnitude_error") < 0.006);
    assert_eq!(v["absorbed_power_limit_w"], 6.0);
    let ch = v["channels"].as_array().unwrap();
    let names: Vec<&str> = ch.iter().map(|c| c["name"].as_str().unwrap()).collect();
    assert_eq!(names, ["accel_seat", "accel_seat_floor"]);
    for c in ch {
        let a_w = num(c, "a_w_m_per_s2");
        let (t, vdv) = (num(c, "duration_s"), num(c, "vdv_m_per_s1_75"));
        assert!(a_w > 0.05 && a_w < 5.0, "{c}");
        assert!(num(c, "peak_m_per_s2") >= num(c, "mtvv_m_per_s2"));
        assert!(num(c, "mtvv_m_per_s2") >= a_w);
        // The ratios are those of the reported values.
        assert!((num(c, "vdv_ratio") - vdv / (a_w * t.powf(0.25))).abs() < 1e-9);
        assert!((num(c, "crest_factor") - num(c, "peak_m_per_s2") / a_w).abs() < 1e-9);
        let ap = &c["absorbed_power_w"];
        let (pf, pp) = (num(ap, "filter"), num(ap, "psd"));
        assert!(pf > 0.0 && (pf / pp - 1.0).abs() < 0.15, "{ap}");
        assert!(!c["comfort"]["label"].as_str().unwrap().is_empty());
        // The window starts when the front wheel reaches the course.
        assert!(num(c, "mtvv_at_s") >= num(&v["source"]["window"], "start_s"));
    }
    let text = run(&["comfort", "--course", "apg-bumps", "--duration-s", "12"]);
    assert!(text.status.success(), "{}", stderr(&text));
    let t = stdout(&text);
    for needle in [
        "Ride comfort (ISO 2631-1) of ICV BMP-II over apg-bumps",
        "accel_seat_floor",
        "a_w (Wk)",
        "VDV",
        "absorbed power (filter)",
        "vs the 6 W limit",
        "comfort (Annex C)",
    ] {
        assert!(t.contains(needle), "`{needle}` missing in:\n{t}");
    }
}

#[test]
fn sine_record_gives_the_textbook_values() {
    // 20 s of 1.5 sin(2π·5 t) at 1 kHz: after the filter's start-up,
    // a_w = 1.5·|Wk(5 Hz)|/√2 with |Wk(5 Hz)| = 1.039 (ISO 2631-1 table).
    let (a, f, fs, t) = (1.5, 5.0, 1000.0, 20.0);
    let p = tmp_file("sine", "sine.csv", &sine_csv(a, f, fs, t));
    let v = json(&run(&[
        "comfort",
        "--signal",
        p.to_str().unwrap(),
        "--json",
    ]));
    assert_eq!(v["source"]["kind"], "signal");
    assert_eq!(v["source"]["column"], "a_z [m/s^2]");
    assert_eq!(v["source"]["samples"], 20_000);
    assert!((num(&v, "sample_rate_hz") - fs).abs() < 1e-6);
    let c = &v["channels"][0];
    let aw = a * 1.039 / SQRT_2;
    assert!((num(c, "a_w_m_per_s2") / aw - 1.0).abs() < 0.01, "{c}");
    assert!((num(c, "unweighted_rms_m_per_s2") / (a / SQRT_2) - 1.0).abs() < 1e-3);
    assert!((num(c, "crest_factor") / SQRT_2 - 1.0).abs() < 0.05, "{c}");
    let vdv = a * 1.039 * (3.0 * t / 8.0).powf(0.25);
    assert!((num(c, "vdv_m_per_s1_75") / vdv - 1.0).abs() < 0.02, "{c}");
    assert!((num(c, "mtvv_ratio") - 1.0).abs() < 0.05, "{c}");
    assert_eq!(c["additional_evaluation"]["required"], false);
    // Absorbed power of a sine: K(5 Hz)·A²/2 = 2.109·1.125 W.
    let p_w = num(&c["absorbed_power_w"], "filter");
    assert!((p_w / (2.109 * a * a / 2.0) - 1.0).abs() < 0.01, "{p_w}");

    // The same samples without a time column, at --rate-hz 1000.
    let values: String = sine_csv(a, f, fs, t)
        .lines()
        .skip(1)
        .map(|l| format!("{}\n", l.split(',').nth(1).unwrap()))
        .collect();
    let q = tmp_file("rate", "values.csv", &format!("a_z\n{values}"));
    let w = json(&run(&[
        "comfort",
        "--signal",
        q.to_str().unwrap(),
        "--rate-hz",
        "1000",
        "--json",
    ]));
    assert_eq!(w["source"]["sample_rate_from"], "--rate-hz");
    assert_eq!(w["channels"][0]["a_w_m_per_s2"], c["a_w_m_per_s2"]);

    // Horizontal weighting: no (vertical) absorbed power.
    let h = json(&run(&[
        "comfort",
        "--signal",
        p.to_str().unwrap(),
        "--weighting",
        "wd",
        "--json",
    ]));
    assert_eq!(h["weighting"]["name"], "Wd");
    assert!(h["channels"][0]["absorbed_power_w"].is_null());
    let text = stdout(&run(&["comfort", "--signal", p.to_str().unwrap()]));
    assert!(
        text.contains("column `a_z [m/s^2]`: 20000 samples at 1000 Hz"),
        "{text}"
    );
}

#[test]
fn bad_records_fail_with_file_column_and_line() {
    let good = sine_csv(1.0, 4.0, 1000.0, 3.0);
    // No such column.
    let p = tmp_file("nocol", "r.csv", &good);
    let o = run(&[
        "comfort",
        "--signal",
        p.to_str().unwrap(),
        "--column",
        "a_x",
    ]);
    assert_clean_failure(
        &o,
        2,
        &["r.csv:1:1: column `a_x`", "no such column", "a_z [m/s^2]"],
    );

    // A non-finite value on line 5.
    let mut lines: Vec<String> = good.lines().map(str::to_string).collect();
    lines[4] = "0.0035,NaN".into();
    let p = tmp_file("nan", "r.csv", &(lines.join("\n") + "\n"));
    let o = run(&["comfort", "--signal", p.to_str().unwrap()]);
    assert_clean_failure(&o, 2, &["r.csv:5:1: column `a_z [m/s^2]`", "not finite"]);

    // Too short: half a second, less than the 1 s running RMS.
    let p = tmp_file("short", "r.csv", &sine_csv(1.0, 4.0, 1000.0, 0.5));
    let o = run(&["comfort", "--signal", p.to_str().unwrap()]);
    assert_clean_failure(
        &o,
        2,
        &[
            "r.csv:501:1: column `a_z [m/s^2]`",
            "500 samples (0.500 s at 1000 Hz) are too short",
            "1000",
        ],
    );

    // Non-uniform time: the row on line 1502 (sample 1500) is missing.
    let mut lines: Vec<&str> = good.lines().collect();
    lines.remove(1501);
    let p = tmp_file("gap", "r.csv", &(lines.join("\n") + "\n"));
    let o = run(&["comfort", "--signal", p.to_str().unwrap()]);
    assert_clean_failure(
        &o,
        2,
        &[
            "r.csv:1502:1: column `time [s]`",
            "not uniformly sampled",
            "1.499 s → 1.501 s",
        ],
    );

    // No time column and no --rate-hz.
    let p = tmp_file("notime", "r.csv", "a\n1\n2\n3\n");
    let o = run(&["comfort", "--signal", p.to_str().unwrap()]);
    assert_clean_failure(&o, 2, &["r.csv:1:1", "no time column", "--rate-hz HZ"]);

    // --rate-hz disagreeing with the time column.
    let p = tmp_file("disagree", "r.csv", &good);
    let o = run(&[
        "comfort",
        "--signal",
        p.to_str().unwrap(),
        "--rate-hz",
        "500",
    ]);
    assert_clean_failure(&o, 2, &["time column gives 1000", "--rate-hz says 500"]);

    // A rate too low for Wk.
    let p = tmp_file("slow", "r.csv", &sine_csv(1.0, 1.0, 100.0, 20.0));
    let o = run(&["comfort", "--signal", p.to_str().unwrap()]);
    assert_clean_failure(&o, 2, &["r.csv", "Wk needs at least 200 Hz"]);

    // A missing file.
    let o = run(&["comfort", "--signal", "/nonexistent/record.csv"]);
    assert_clean_failure(&o, 2, &["/nonexistent/record.csv: cannot read"]);
}

#[test]
fn bad_arguments_are_refused() {
    let p = tmp_file("args", "r.csv", &sine_csv(1.0, 4.0, 1000.0, 2.0));
    let s = p.to_str().unwrap();
    // A record and a course at once.
    let o = run(&["comfort", "--signal", s, "--course", "sine-7m"]);
    assert_clean_failure(&o, 2, &["cannot be used with"]);
    // --rate-hz without a record.
    let o = run(&["comfort", "--rate-hz", "1000"]);
    assert_clean_failure(&o, 2, &["--signal"]);
    let o = run(&["comfort", "--signal", s, "--limit-w", "0"]);
    assert_clean_failure(&o, 2, &["'0' for '--limit-w", "must be positive"]);
    let o = run(&["comfort", "--signal", s, "--rate-hz", "0"]);
    assert_clean_failure(&o, 2, &["'0' for '--rate-hz", "must be positive"]);
    // An output step too coarse for the weighting.
    let o = run(&[
        "comfort",
        "--course",
        "sine-7m",
        "--dt-s",
        "0.01",
        "--duration-s",
        "5",
    ]);
    assert_clean_failure(&o, 2, &["--dt-s 0.01", "Wk needs at least 200 Hz"]);
}

#[test]
fn window_picks_the_samples_evaluated() {
    // 10 s at rest, then 20 s of 1.5 sin(2π·5 t): over the whole record the
    // rest dilutes the RMS by √(20/30); over the window 12–30 s (after the
    // filter has settled on the sine) a_w is the sine's, 1.5·1.039/√2.
    let (a, f, fs) = (1.5, 5.0, 1000.0);
    let mut s = String::from("time [s],a_z [m/s^2]\n");
    for i in 0..30_000 {
        let t = i as f64 / fs;
        let x = if t < 10.0 {
            0.0
        } else {
            a * (TAU * f * t).sin()
        };
        s.push_str(&format!("{t},{x}\n"));
    }
    let p = tmp_file("window", "rest-then-sine.csv", &s);
    let whole = json(&run(&[
        "comfort",
        "--signal",
        p.to_str().unwrap(),
        "--json",
    ]));
    let part = json(&run(&[
        "comfort",
        "--signal",
        p.to_str().unwrap(),
        "--window-s",
        "12,29.999",
        "--json",
    ]));
    let aw = a * 1.039 / SQRT_2;
    let aw_whole = num(&whole["channels"][0], "a_w_m_per_s2");
    let aw_part = num(&part["channels"][0], "a_w_m_per_s2");
    assert!((aw_part / aw - 1.0).abs() < 0.01, "{aw_part} vs {aw}");
    assert!(
        (aw_whole / (aw * (20.0f64 / 30.0).sqrt()) - 1.0).abs() < 0.01,
        "{aw_whole}"
    );
    assert_eq!(part["channels"][0]["samples"], 18_000);
    assert_eq!(part["source"]["window"]["start_s"], 12.0);
    assert!(whole["source"]["window"].is_null());
    // A window outside the record, or not a window.
    assert_clean_failure(
        &run(&[
            "comfort",
            "--signal",
            p.to_str().unwrap(),
            "--window-s",
            "31,40",
        ]),
        2,
        &["--window-s 31,40", "the record spans 0.000–29.999 s"],
    );
    assert_clean_failure(
        &run(&[
            "comfort",
            "--signal",
            p.to_str().unwrap(),
            "--window-s",
            "5",
        ]),
        2,
        &["--window-s", "START,END"],
    );
    assert_clean_failure(
        &run(&[
            "comfort",
            "--signal",
            p.to_str().unwrap(),
            "--window-s",
            "9,3",
        ]),
        2,
        &["the end must come after the start"],
    );
}

#[test]
fn any_acceleration_channel_of_a_run() {
    let v = json(&run(&[
        "comfort",
        "--course",
        "sine-7m",
        "--duration-s",
        "20",
        "--channels",
        "accel_hull_cg,accel_hull_L1",
        "--window-s",
        "5,20",
        "--json",
    ]));
    let names: Vec<&str> = v["channels"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["name"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["accel_hull_cg", "accel_hull_L1"]);
    assert_eq!(v["source"]["window"]["start_s"], 5.0);
    assert_eq!(v["source"]["window"]["end_s"], 20.0);
    assert_eq!(v["channels"][0]["samples"], 15_001);
    assert_clean_failure(
        &run(&["comfort", "--duration-s", "20", "--channels", "pitch_rate"]),
        2,
        &["--channels pitch_rate: not an acceleration channel"],
    );
    assert_clean_failure(
        &run(&["comfort", "--duration-s", "20", "--channels", "accel_seet"]),
        2,
        &["--channels accel_seet: no such channel"],
    );
    assert_clean_failure(
        &run(&["comfort", "--duration-s", "20", "--window-s", "5,25"]),
        2,
        &["--window-s 5,25: ends after the run"],
    );
}
