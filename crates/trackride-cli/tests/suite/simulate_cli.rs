//! The simulate, frf and loads commands as a user runs them: outputs on the
//! defaults, and a clear error with no partial output for each bad input.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_trackride"))
}

fn tmp(tag: &str) -> PathBuf {
    let p = std::env::temp_dir().join(format!("trackride-simcli-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&p);
    let _ = std::fs::remove_file(&p);
    p
}

fn run(args: &[&str]) -> Output {
    bin().args(args).output().expect("binary runs")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn assert_clean_failure(o: &Output, code: i32, needles: &[&str]) {
    let e = stderr(o);
    assert_eq!(o.status.code(), Some(code), "stderr: {e}");
    assert!(!e.contains("panicked"), "{e}");
    for n in needles {
        assert!(e.contains(n), "expected `{n}` in: {e}");
    }
}

#[test]
fn simulate_writes_channels_summary_and_spectra() {
    let out = tmp("ok");
    let o = run(&[
        "simulate",
        "--course",
        "apg-bumps",
        "--duration-s",
        "8",
        "--out",
        out.to_str().unwrap(),
        "--cross",
        "accel_hull_L1,accel_hull_cg",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let csv = std::fs::read_to_string(out.join("channels.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(header[0], "time [s]");
    assert!(header.contains(&"accel_hull_cg [m/s^2]"));
    assert!(header.contains(&"pitch_rate [deg/s]"));
    assert!(header.contains(&"susp_force_L4 [N]"));
    let rows: Vec<&str> = lines.collect();
    assert_eq!(rows.len(), 8001);
    for r in rows.iter().step_by(997) {
        let cells: Vec<f64> = r.split(',').map(|c| c.parse().unwrap()).collect();
        assert_eq!(cells.len(), header.len());
        assert!(cells.iter().all(|c| c.is_finite()));
    }
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(s["solver"]["name"], "linear");
    assert_eq!(s["course"]["name"], "apg-bumps");
    assert_eq!(s["vehicle"]["fnv1a64"].as_str().unwrap().len(), 16);
    assert!(
        s["metrics"]
            .as_array()
            .unwrap()
            .iter()
            .any(|m| m["name"] == "accel_seat" && m["rms"].as_f64().unwrap() > 0.0)
    );
    for f in [
        "psd.csv",
        "spectrum.csv",
        "cross_accel_hull_L1_accel_hull_cg.csv",
    ] {
        assert!(out.join(f).exists(), "{f}");
    }
    // A second run into the same (marked) folder is allowed.
    let o = run(&[
        "simulate",
        "--course",
        "sine-7m",
        "--duration-s",
        "2",
        "--out",
        out.to_str().unwrap(),
        "--json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let j: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(j["course"]["name"], "sine-7m");
    std::fs::remove_dir_all(&out).unwrap();
}

#[test]
fn nonlinear_solver_reports_its_statistics() {
    let out = tmp("nl");
    let o = run(&[
        "simulate",
        "--course",
        "apg-bumps",
        "--duration-s",
        "6",
        "--solver",
        "nonlinear",
        "--out",
        out.to_str().unwrap(),
        "--json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let j: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(j["solver"]["name"], "nonlinear");
    assert!(j["solver"]["accepted_steps"].as_u64().unwrap() > 100);
    assert_eq!(j["solver"]["rtol"], 1e-6);
    std::fs::remove_dir_all(&out).unwrap();
}

fn assert_no_output(dir: &Path) {
    if dir.exists() {
        for f in ["channels.csv", "summary.json"] {
            assert!(!dir.join(f).exists(), "{f} was written");
        }
    }
}

#[test]
fn bad_settings_fail_cleanly_without_output() {
    let out = tmp("bad");
    let o_s = out.to_str().unwrap();
    for (args, needle) in [
        (vec!["--speed-kmh", "0"], "--speed-kmh"),
        (vec!["--speed-kmh=-5"], "--speed-kmh"),
        (vec!["--duration-s", "0"], "--duration-s"),
        (vec!["--dt-s=-0.001"], "--dt-s"),
        (vec!["--dt-s", "0.05"], "too coarse"),
        (vec!["--dt-s", "100", "--duration-s", "10"], "--dt-s 100"),
        (vec!["--solver", "nonlinear", "--rtol", "0"], "--rtol"),
        (
            vec!["--course", "no-such-course.toml"],
            "no-such-course.toml",
        ),
    ] {
        let mut a = vec!["simulate", "--out", o_s];
        a.extend(args.iter());
        let o = run(&a);
        // Every one is the user's error: exit 2.
        assert_clean_failure(&o, 2, &[needle]);
        assert_no_output(&out);
    }
}

#[test]
fn bad_course_file_names_file_field_and_line() {
    let f = tmp("course.toml");
    std::fs::write(&f, "name = \"x\"\nlength_m = 100\n[sine]\nwavelength_m = 7\namplitude_m = 0.1\nwavelenght = 3\n").unwrap();
    let out = tmp("course-out");
    let o = run(&[
        "simulate",
        "--course",
        f.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_clean_failure(&o, 2, &[f.to_str().unwrap(), ":6:", "sine.wavelenght"]);
    assert_no_output(&out);
    let _ = std::fs::remove_file(&f);
}

#[test]
fn refuses_foreign_folder_and_unwritable_target() {
    let out = tmp("foreign");
    std::fs::create_dir_all(&out).unwrap();
    std::fs::write(out.join("notes.txt"), "mine").unwrap();
    let o = run(&[
        "simulate",
        "--duration-s",
        "1",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_clean_failure(&o, 2, &["--force"]);
    assert_no_output(&out);
    assert_eq!(
        std::fs::read_to_string(out.join("notes.txt")).unwrap(),
        "mine"
    );
    let o = run(&[
        "simulate",
        "--duration-s",
        "1",
        "--out",
        out.to_str().unwrap(),
        "--force",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(
        std::fs::read_to_string(out.join("notes.txt")).unwrap(),
        "mine"
    );
    std::fs::remove_dir_all(&out).unwrap();
    // A file where the folder should be.
    let file = tmp("afile");
    std::fs::write(&file, "x").unwrap();
    let o = run(&[
        "simulate",
        "--duration-s",
        "1",
        "--out",
        file.to_str().unwrap(),
    ]);
    assert_clean_failure(&o, 2, &["not a folder"]);
    std::fs::remove_file(&file).unwrap();
}

#[test]
fn frf_outputs_and_errors() {
    let o = run(&["frf", "--to", "accel_hull_cg", "--json", "--points", "50"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let j: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let pts = j["points"].as_array().unwrap();
    assert!(pts.len() >= 50);
    assert!(
        pts.iter()
            .all(|p| p["magnitude"].as_f64().unwrap().is_finite())
    );
    assert!((j["excitation_frequency_hz"].as_f64().unwrap() - 15.0 / 3.6 / 7.0).abs() < 1e-12);
    let o = run(&[
        "frf",
        "--to",
        "accel_seat",
        "--from",
        "accel_hull_cg",
        "--input",
        "L1",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_clean_failure(
        &run(&["frf", "--to", "nonsense"]),
        2,
        &["nonsense", "accel_hull_cg"],
    );
    assert_clean_failure(
        &run(&["frf", "--to", "accel_seat", "--input", "Q9"]),
        2,
        &["Q9"],
    );
    assert_clean_failure(
        &run(&[
            "frf",
            "--to",
            "accel_seat",
            "--fmin-hz",
            "5",
            "--fmax-hz",
            "1",
        ]),
        2,
        &["fmin"],
    );
}

#[test]
fn loads_reproduce_the_paper_examples() {
    let strain = tmp("strain.csv");
    std::fs::write(&strain, "time [s],strain [ue]\n0,40\n0.1,92\n0.2,60\n").unwrap();
    let o = run(&[
        "loads",
        "--duration-s",
        "10",
        "--strain",
        strain.to_str().unwrap(),
        "--json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let j: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(
        (j["strain_calibration"]["paper_example_92ue_n"]
            .as_f64()
            .unwrap()
            - 26_708.94)
            .abs()
            < 0.01
    );
    assert!((j["strain_record"]["peak_load_n"].as_f64().unwrap() - 26_708.94).abs() < 0.01);
    assert!((j["eq10"]["corrected_n"].as_f64().unwrap() - 26_407.0).abs() < 5.0);
    assert!(
        j["eq10"]["as_printed_n"].as_f64().unwrap() > j["eq10"]["corrected_n"].as_f64().unwrap()
    );
    std::fs::write(&strain, "time [s],strain [ue]\n0,40\n0.1,oops\n").unwrap();
    assert_clean_failure(
        &run(&[
            "loads",
            "--duration-s",
            "2",
            "--strain",
            strain.to_str().unwrap(),
        ]),
        2,
        &[":3:", "oops"],
    );
    assert_clean_failure(
        &run(&["loads", "--duration-s", "2", "--calibrate", "14028"]),
        2,
        &["LOAD_N@STRAIN_UE"],
    );
    assert_clean_failure(
        &run(&["loads", "--duration-s", "2", "--calibrate=-1@2"]),
        2,
        &["positive"],
    );
    let _ = std::fs::remove_file(&strain);
}

#[test]
fn a_closed_pipe_ends_quietly() {
    use std::io::Read;
    use std::process::Stdio;
    // Output well beyond a pipe buffer (64 KiB), so the writer must hit the closed pipe.
    let big: [&[&str]; 1] = [&["frf", "--to", "accel_seat", "--json", "--points", "5000"]];
    for cmd in big {
        let mut child = bin()
            .args(cmd)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        // Read one byte, then close our end of the pipe.
        let mut stdout = child.stdout.take().unwrap();
        let mut one = [0u8; 1];
        stdout.read_exact(&mut one).unwrap();
        drop(stdout);
        let out = child.wait_with_output().unwrap();
        let e = String::from_utf8_lossy(&out.stderr);
        assert!(!e.contains("panicked"), "{cmd:?}: {e}");
        assert!(out.status.success(), "{cmd:?}: {:?} {e}", out.status);
    }
}

#[test]
fn course_list_show_and_check() {
    let o = run(&["course", "list"]);
    assert!(o.status.success());
    let text = String::from_utf8(o.stdout).unwrap();
    for n in ["sine-7m", "apg-bumps", "iso-d"] {
        assert!(text.contains(n), "{text}");
        let shown = run(&["course", "show", n]);
        assert!(shown.status.success());
        let f = tmp(&format!("{n}.toml"));
        std::fs::write(&f, &shown.stdout).unwrap();
        let c = run(&["course", "check", f.to_str().unwrap()]);
        assert!(c.status.success(), "{}", stderr(&c));
        assert!(String::from_utf8_lossy(&c.stdout).contains("valid course file"));
        let _ = std::fs::remove_file(&f);
    }
    assert_clean_failure(&run(&["course", "show", "nope"]), 2, &["nope", "sine-7m"]);
    let f = tmp("badcourse.toml");
    std::fs::write(
        &f,
        "name = \"x\"\nlength_m = 100\n[iso8608]\nclass = \"D\"\nseed = -1\n",
    )
    .unwrap();
    assert_clean_failure(
        &run(&["course", "check", f.to_str().unwrap()]),
        2,
        &[":5:", "iso8608.seed"],
    );
    let _ = std::fs::remove_file(&f);
}

#[test]
fn simulate_records_only_the_channels_asked_for() {
    let out = tmp("select");
    let o = run(&[
        "simulate",
        "--course",
        "apg-bumps",
        "--duration-s",
        "5",
        "--channels",
        "pitch_rate,accel_seat",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let csv = std::fs::read_to_string(out.join("channels.csv")).unwrap();
    // Output order is the simulation's, not the order asked for.
    assert_eq!(
        csv.lines().next().unwrap(),
        "time [s],accel_seat [m/s^2],pitch_rate [deg/s]"
    );
    assert_eq!(csv.lines().count(), 5002);
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(
        summary["channels"].as_array().unwrap().len(),
        2,
        "{summary}"
    );
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn simulate_refuses_an_unknown_channel_before_writing_anything() {
    let out = tmp("badchan");
    let o = run(&[
        "simulate",
        "--duration-s",
        "2",
        "--channels",
        "accel_seat,accel_sea",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_clean_failure(&o, 2, &["--channels", "accel_sea", "trackride channels"]);
    assert!(!out.exists(), "no output folder for a refused run");
}

#[test]
fn channels_lists_every_recorded_channel() {
    let o = run(&["channels", "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let list: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let names: Vec<&str> = list
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["name"].as_str().unwrap())
        .collect();
    assert_eq!(names.len(), 95);
    assert_eq!(names[0], "accel_hull_cg");
    assert!(names.contains(&"lift_off_R6"));
    let seat = &list.as_array().unwrap()[names.iter().position(|n| *n == "accel_seat").unwrap()];
    assert_eq!(seat["unit"], "m/s^2");
    let text = run(&["channels"]);
    assert!(String::from_utf8_lossy(&text.stdout).contains("95 channels of ICV BMP-II"));
}

/// channels.csv writes angular rates in deg/s (the engine holds rad/s):
/// the header says `pitch_rate [deg/s]` and every value is the library's
/// rad/s sample times 180/π.
#[test]
fn channels_csv_writes_the_pitch_rate_in_deg_per_s() {
    use trackride::sim::{RunSettings, Solver, simulate};
    use trackride::terrain::Course;
    use trackride::{Model, Vehicle};
    let out = tmp("deg-s");
    let o = run(&[
        "simulate",
        "--course",
        "sine-7m",
        "--duration-s",
        "12",
        "--channels",
        "pitch_rate",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let csv = std::fs::read_to_string(out.join("channels.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(lines.next().unwrap(), "time [s],pitch_rate [deg/s]");
    let written: Vec<f64> = lines
        .map(|l| l.split(',').nth(1).unwrap().parse().unwrap())
        .collect();
    let v = Vehicle::bmp2();
    let m = Model::from_vehicle(&v);
    let settings = RunSettings {
        speed_mps: 15.0 / 3.6,
        duration_s: 12.0,
        dt_s: 1e-3,
        solver: Solver::Linear,
    };
    let course = Course::builtin("sine-7m").unwrap();
    let r = simulate(&v, &m, &course, &settings, &mut |_| {}).unwrap();
    let rad_s = &r.channel("pitch_rate").unwrap().data;
    assert_eq!(written.len(), rad_s.len());
    let top = rad_s.iter().fold(0.0f64, |a, x| a.max(x.abs()));
    assert!(top > 0.05, "the sine pitches the hull: {top} rad/s");
    for (w, x) in written.iter().zip(rad_s) {
        assert!(
            (w - x.to_degrees()).abs() <= 1e-12 * top.to_degrees(),
            "{w} deg/s written for {x} rad/s"
        );
    }
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let pitch = &summary["metrics"][0];
    assert_eq!(
        (pitch["name"].as_str(), pitch["unit"].as_str()),
        (Some("pitch_rate"), Some("deg/s"))
    );
    let _ = std::fs::remove_dir_all(&out);
}
