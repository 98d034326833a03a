//! The ride-limit command as a user runs it: the curve as text and JSON,
//! out-of-range rows, the obstacle, the SVG plot (atomic, no overwrite
//! without --force), and a clear error with exit code 2 for bad arguments.

use std::path::PathBuf;
use std::process::{Command, Output};

use serde_json::Value;

fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_trackride"))
        .args(args)
        .output()
        .expect("binary runs")
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn tmp(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("trackride-ridelimit-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn assert_clean_failure(o: &Output, code: i32, needles: &[&str]) {
    let e = stderr(o);
    assert_eq!(o.status.code(), Some(code), "stderr: {e}");
    assert!(!e.contains("panicked"), "{e}");
    assert!(stdout(o).is_empty(), "no partial output: {}", stdout(o));
    for n in needles {
        assert!(e.contains(n), "expected `{n}` in: {e}");
    }
}

/// Short roads and a search from 10 km/h keep these runs quick.
const QUICK: [&str; 4] = ["--length-m", "300", "--min-kmh", "10"];

#[test]
fn curve_as_json_with_found_and_out_of_range_levels() {
    let mut args = vec!["ride-limit", "--classes", "C,F", "--json"];
    args.extend(QUICK);
    let o = run(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(v["limit_w"], 6.0);
    assert_eq!(v["solver"], "linear");
    let levels = v["levels"].as_array().unwrap();
    assert_eq!(levels.len(), 2);
    assert_eq!(levels[0]["class"], "C");
    assert_eq!(levels[0]["status"], "beyond_range");
    assert!(levels[0]["speed_kmh"].is_null());
    assert_eq!(levels[1]["status"], "found");
    let speed = levels[1]["speed_kmh"].as_f64().unwrap();
    let b = levels[1]["bracket_kmh"].as_array().unwrap();
    assert!(b[0].as_f64().unwrap() <= speed && speed <= b[1].as_f64().unwrap());
    assert!((levels[1]["value"].as_f64().unwrap() - 6.0).abs() < 0.1);
    assert!((levels[1]["gd_n0_m3"].as_f64().unwrap() - 16384e-6).abs() < 1e-12);
    // One schema for every row: the same keys whether or not a limit was found.
    let keys = |l: &Value| {
        let mut k: Vec<String> = l.as_object().unwrap().keys().cloned().collect();
        k.sort();
        k
    };
    assert_eq!(keys(&levels[0]), keys(&levels[1]));
    assert!(levels[0]["bracket_kmh"].is_null());
    assert!(levels[0]["value_at_kmh"].as_f64().unwrap() > 0.0);
}

#[test]
fn text_rows_say_when_the_limit_is_outside_the_range() {
    let mut args = vec!["ride-limit", "--rms-mm", "0.1,5000"];
    args.extend(QUICK);
    let o = run(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(out.contains("Ride-limiting speed of ICV BMP-II"), "{out}");
    assert!(out.contains("beyond the range"), "{out}");
    assert!(out.contains("below the range"), "{out}");
    assert!(out.contains("> 100.0") && out.contains("< 10.0"), "{out}");
}

#[test]
fn obstacle_limit_and_plot() {
    let d = tmp("plot");
    let plot = d.join("curve.svg");
    let p = plot.to_str().unwrap();
    let mut args = vec![
        "ride-limit",
        "--classes",
        "F-G",
        "--obstacle-m",
        "0.2",
        "--obstacle-limit-g",
        "0.8",
        "--plot",
        p,
    ];
    args.extend(QUICK);
    let o = run(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(out.contains("half-round obstacle 0.2 m"), "{out}");
    let svg = std::fs::read_to_string(&plot).unwrap();
    assert!(
        svg.contains("<svg") && svg.contains("Ride-limiting speed"),
        "{svg}"
    );
    // No temporary files left beside it.
    assert_eq!(std::fs::read_dir(&d).unwrap().count(), 1);
    // A rerun replaces the plot trackride wrote.
    let o = run(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(std::fs::read_dir(&d).unwrap().count(), 1);
    // A file trackride did not write is refused before anything runs,
    // unless --force.
    std::fs::write(&plot, "<svg/>").unwrap();
    let o = run(&args);
    assert_clean_failure(&o, 2, &["exists", "trackride did not write it"]);
    assert_eq!(std::fs::read_to_string(&plot).unwrap(), "<svg/>");
    args.push("--force");
    let o = run(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        std::fs::read_to_string(&plot)
            .unwrap()
            .contains("Ride-limiting speed")
    );
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn bad_arguments_exit_2_with_clear_errors() {
    for (args, needle) in [
        (vec!["--classes", "Z"], "not an ISO 8608 class"),
        (vec!["--classes", "H-A"], "backwards"),
        (vec!["--rms-mm", "-5"], "positive number of millimetres"),
        (vec!["--rms-mm", "5,x"], "not a number"),
        (vec!["--limit-w", "0"], "must be positive"),
        (vec!["--limit-w", "-6"], "must be positive"),
        (vec!["--obstacle-m", "0"], "must be positive"),
        (
            vec!["--classes", "D", "--rms-mm", "5"],
            "cannot be used with",
        ),
        (vec!["--min-kmh", "50", "--max-kmh", "20"], "must be below"),
    ] {
        let mut a = vec!["ride-limit"];
        a.extend(args.iter());
        let o = run(&a);
        assert_clean_failure(&o, 2, &[needle]);
    }
}
