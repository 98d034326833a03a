//! Physically meaningless models are refused by every command with exit
//! code 2 and a message naming the file, the field and the motion or
//! station; warnings reach stderr and the JSON; and `report` and
//! `ride-limit` choose their step from the vehicle's highest mode (and take
//! `--dt-s`), so a vehicle with wheel hop at 15 Hz runs.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use serde_json::Value;
use trackride::vehicle::BMP2_TOML;

/// A temporary folder, removed on drop.
struct TempDir(PathBuf);

impl TempDir {
    fn new(tag: &str) -> Self {
        let p =
            std::env::temp_dir().join(format!("trackride-physical-{tag}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&p);
        std::fs::create_dir_all(&p).unwrap();
        Self(p)
    }

    fn file(&self, name: &str, text: &str) -> String {
        let p = self.0.join(name);
        std::fs::write(&p, text).unwrap();
        p.to_str().unwrap().to_string()
    }

    fn path(&self, name: &str) -> PathBuf {
        self.0.join(name)
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

fn trackride(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_trackride"))
        .args(args)
        .output()
        .expect("run the trackride binary")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// Exit 2, one `error:` line containing every needle, nothing on stdout.
fn assert_refused(args: &[&str], needles: &[&str]) -> String {
    let o = trackride(args);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "trackride {args:?}: {e}");
    assert!(!e.contains("panicked"), "{e}");
    assert!(o.stdout.is_empty(), "trackride {args:?}: {}", stdout(&o));
    assert!(e.starts_with("error: "), "{e}");
    assert_eq!(e.lines().count(), 1, "one line: {e}");
    for n in needles {
        assert!(e.contains(n), "trackride {args:?}: want {n:?} in {e}");
    }
    e
}

fn ok_json(args: &[&str]) -> (Value, String) {
    let o = trackride(args);
    assert_eq!(
        o.status.code(),
        Some(0),
        "trackride {args:?}: {}",
        stderr(&o)
    );
    let v = serde_json::from_str(&stdout(&o)).unwrap_or_else(|e| panic!("{args:?}: {e}"));
    (v, stderr(&o))
}

/// BMP-II with one station a side, both at x = 1 m: nothing holds pitch.
fn mechanism() -> String {
    let mut parts = BMP2_TOML.split("[[stations]]");
    let head = parts.next().unwrap();
    let blocks: Vec<&str> = parts.collect();
    let set_x = |b: &str| {
        let key = "x_m = { value = ";
        let at = b.find(key).unwrap() + key.len();
        let end = at + b[at..].find(',').unwrap();
        format!("[[stations]]{}1.0{}", &b[..at], &b[end..])
    };
    format!("{head}{}{}", set_x(blocks[0]), set_x(blocks[6]))
}

/// BMP-II with every station 2.5 m forward: the CG is behind the wheelbase.
fn cg_behind_the_wheelbase() -> String {
    let mut out = String::new();
    let mut in_stations = false;
    for line in BMP2_TOML.lines() {
        in_stations |= line.starts_with("[[stations]]");
        let key = "x_m = { value = ";
        match line.strip_prefix(key) {
            Some(rest) if in_stations => {
                let (x, tail) = rest.split_once(',').unwrap();
                let x: f64 = x.parse().unwrap();
                out += &format!("{key}{:?},{tail}\n", x + 2.5);
            }
            _ => out += &format!("{line}\n"),
        }
    }
    out
}

fn edited(from: &str, to: &str) -> String {
    assert_eq!(BMP2_TOML.matches(from).count(), 1, "{from:?}");
    BMP2_TOML.replacen(from, to, 1)
}

/// BMP-II on stiff pads: wheel hop at 15.3 Hz, above the 10 Hz that the
/// 10 ms ride-limit step resolves.
fn stiff_wheels() -> String {
    edited(
        "stiffness_n_per_m = { value = 75530, source = \"paper Table 2: stiffness of road wheel K_wi\" }",
        "stiffness_n_per_m = 1.2e6",
    )
}

#[test]
fn a_mechanism_is_refused_by_every_command_naming_the_motion() {
    let d = TempDir::new("mechanism");
    let f = d.file("mech.toml", &mechanism());
    let sim_out = d.path("sim");
    let rep_out = d.path("rep");
    let commands: Vec<Vec<&str>> = vec![
        vec!["static"],
        vec!["static", "--json"],
        vec!["modal", "--json"],
        vec!["matrices"],
        vec!["params"],
        vec!["channels"],
        vec!["simulate", "--out", sim_out.to_str().unwrap()],
        vec!["report", "--out", rep_out.to_str().unwrap()],
        vec!["frf", "--to", "accel_seat"],
        vec!["loads"],
        vec!["comfort"],
        vec!["ride-limit"],
    ];
    for cmd in commands {
        let mut args = vec!["--vehicle", f.as_str()];
        args.extend(cmd);
        let e = assert_refused(
            &args,
            &[f.as_str(), ": stations: ", "nothing supports hull pitch"],
        );
        assert!(e.contains("two different x"), "{e}");
    }
    assert_refused(&["vehicle", "check", &f], &["hull pitch"]);
    assert!(
        !sim_out.exists() && !rep_out.exists(),
        "no output folder for a refused vehicle"
    );
}

#[test]
fn a_vehicle_tipping_over_its_wheels_is_refused_naming_the_station() {
    let d = TempDir::new("tip");
    let text = cg_behind_the_wheelbase();
    let f = d.file("tip.toml", &text);
    let line = text
        .lines()
        .position(|l| l.starts_with("x_m = { value = 4.165,"))
        .unwrap()
        + 1;
    let want = format!("{f}:{line}:");
    for cmd in [
        &["static"][..],
        &["modal"],
        &["simulate", "--out", "/nonexistent/x"],
    ] {
        let mut args = vec!["--vehicle", f.as_str()];
        args.extend(cmd);
        assert_refused(
            &args,
            &[
                &want,
                "stations[6].x_m",
                "station R1 is negative",
                "outside the wheelbase",
            ],
        );
    }
}

#[test]
fn physical_warnings_reach_stderr_json_and_vehicle_check() {
    let d = TempDir::new("warn");
    let text = edited(
        "travel = { bump_m = { value = 0.15, source = \"assumed: typical",
        "travel = { bump_m = { value = 0.12, source = \"assumed: typical",
    );
    let f = d.file("bump.toml", &text);
    let line = text
        .lines()
        .position(|l| l.contains("value = 0.12"))
        .unwrap()
        + 1;
    let prefix = format!("warning: {f}:{line}:");
    for cmd in [&["static", "--json"][..], &["modal", "--json"]] {
        let mut args = vec!["--vehicle", f.as_str()];
        args.extend(cmd);
        let (v, err) = ok_json(&args);
        assert!(err.starts_with(&prefix), "{cmd:?}: {err}");
        assert!(
            err.contains("suspensions.front_damped.travel.bump_m"),
            "{err}"
        );
        let w = v["warnings"].as_array().expect("warnings in the JSON");
        assert_eq!(w.len(), 1, "{w:?}");
        assert!(
            w[0].as_str()
                .unwrap()
                .contains("exceeds the bump travel 0.12 m")
        );
    }
    let o = trackride(&["vehicle", "check", &f]);
    assert_eq!(o.status.code(), Some(0));
    assert!(stdout(&o).contains(&prefix), "{}", stdout(&o));

    // The default has none: nothing on stderr, an empty list.
    let (v, err) = ok_json(&["static", "--json"]);
    assert!(err.is_empty(), "{err}");
    assert_eq!(v["warnings"], serde_json::json!([]));
}

#[test]
fn lower_bounds_are_refused_on_the_command_line() {
    let d = TempDir::new("bounds");
    let f = d.file(
        "k.toml",
        &BMP2_TOML.replace(
            "spring.wheel_rate_n_per_m = { value = 75530",
            "spring.wheel_rate_n_per_m = { value = 1e-300",
        ),
    );
    assert_refused(
        &["--vehicle", &f, "static"],
        &["spring.wheel_rate_n_per_m", "got 1e-300 N/m", "allowed ≥ 1"],
    );
}

#[test]
fn a_huge_profile_is_refused_naming_csv_line_and_column() {
    let d = TempDir::new("profile");
    d.file(
        "p.csv",
        "distance_m,left_m,right_m\n0,0,0\n1,0,0\n2,500000,-500000\n3,0,0\n",
    );
    let c = d.file("c.toml", "name = \"p\"\n[profile]\nfile = \"p.csv\"\n");
    let csv = d.path("p.csv");
    let e = assert_refused(
        &["course", "check", &c],
        &[&format!("{}:4:1: column `left_m`", csv.display()), "±10 m"],
    );
    // Searched without the file's path: its temporary folder holds the
    // pid, which may contain the digits.
    let without_path = e.replace(&csv.display().to_string(), "");
    assert!(!without_path.contains("530"), "{e}");
    let out = d.path("sim");
    assert_refused(
        &["simulate", "--course", &c, "--out", out.to_str().unwrap()],
        &["column `left_m`"],
    );
    assert!(!out.exists());
}

#[test]
fn ride_limit_chooses_its_step_for_a_15_hz_wheel_hop_and_takes_dt() {
    let d = TempDir::new("rl");
    let f = d.file("stiff.toml", &stiff_wheels());
    let quick = ["--classes", "D", "--length-m", "200", "--min-kmh", "10"];
    let mut args = vec!["--vehicle", f.as_str(), "ride-limit", "--json"];
    args.extend(quick);
    let (v, _) = ok_json(&args);
    // 1 / (10 · 15.3 Hz) = 6.5 ms: the 1–2–5 step below it.
    assert_eq!(v["dt_s"], 0.005);
    assert_eq!(v["levels"][0]["status"], "found", "{v}");

    let mut with_dt = args.clone();
    with_dt.extend(["--dt-s", "0.002"]);
    let (v, _) = ok_json(&with_dt);
    assert_eq!(v["dt_s"], 0.002);

    // The default vehicle keeps its 10 ms.
    let mut default = vec!["ride-limit", "--json"];
    default.extend(quick);
    assert_eq!(ok_json(&default).0["dt_s"], 0.01);

    for (dt, want) in [
        (
            "0.008",
            "too coarse for the vehicle's highest mode at 15.31 Hz",
        ),
        ("0.02", "at least 100 Hz"),
        ("-1", "must be positive"),
        ("0", "must be positive"),
        ("inf", "must be a finite number"),
    ] {
        let mut a = vec!["--vehicle", f.as_str(), "ride-limit", "--dt-s", dt];
        a.extend(quick);
        let o = trackride(&a);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "--dt-s {dt}: {e}");
        assert!(e.contains("--dt-s") && e.contains(want), "--dt-s {dt}: {e}");
        assert!(o.stdout.is_empty());
    }
}

#[test]
fn report_chooses_its_steps_for_a_15_hz_wheel_hop_and_refuses_a_coarse_dt() {
    let d = TempDir::new("report");
    let f = d.file("stiff.toml", &stiff_wheels());
    let bad = d.path("bad");
    assert_refused(
        &[
            "--vehicle",
            &f,
            "report",
            "--out",
            bad.to_str().unwrap(),
            "--dt-s",
            "0.008",
        ],
        &["--dt-s 0.008", "15.31 Hz"],
    );
    assert!(!bad.exists(), "no folder for a refused --dt-s");

    let out = d.path("out");
    let o = trackride(&["--vehicle", &f, "report", "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let summary: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["settings"]["dt_s"], 0.001);
    assert_eq!(summary["settings"]["ride_limit_dt_s"], 0.005);
    assert_eq!(summary["vehicle"]["warnings"], serde_json::json!([]));
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(
        html.contains("output step 0.005 s"),
        "the ride-limit section names its step"
    );
    assert!(Path::new(&out.join("tables")).is_dir());
}
