//! The real `trackride` binary: bad vehicle files exit with code 2 and a
//! one-line `error: FILE:LINE:COLUMN: PATH: REASON` on stderr, nothing on
//! stdout and no panic; good runs print valid JSON with the expected keys.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::atomic::{AtomicUsize, Ordering};

use serde_json::Value;
use trackride::Vehicle;
use trackride::vehicle::BMP2_TOML;

/// Exit code for an invalid input file.
const EXIT_BAD_INPUT: i32 = 2;

/// A file under the system temporary folder, removed on drop.
struct TempFile {
    path: PathBuf,
}

impl TempFile {
    fn new(tag: &str, contents: &str) -> Self {
        static COUNTER: AtomicUsize = AtomicUsize::new(0);
        let n = COUNTER.fetch_add(1, Ordering::Relaxed);
        let path = std::env::temp_dir().join(format!(
            "trackride-cli-test-{}-{n}-{tag}.toml",
            std::process::id()
        ));
        std::fs::write(&path, contents).expect("write temporary vehicle file");
        Self { path }
    }

    fn path(&self) -> &Path {
        &self.path
    }

    fn arg(&self) -> &str {
        self.path.to_str().expect("temporary path is UTF-8")
    }
}

impl Drop for TempFile {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.path);
    }
}

fn trackride(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_trackride"))
        .args(args)
        .output()
        .expect("run the trackride binary")
}

fn stdout(o: &Output) -> String {
    String::from_utf8(o.stdout.clone()).expect("stdout is UTF-8")
}

fn stderr(o: &Output) -> String {
    String::from_utf8(o.stderr.clone()).expect("stderr is UTF-8")
}

/// Run and require success with nothing on stderr.
fn ok(args: &[&str]) -> String {
    let o = trackride(args);
    assert_eq!(
        o.status.code(),
        Some(0),
        "trackride {args:?} failed; stderr:\n{}",
        stderr(&o)
    );
    assert!(o.stderr.is_empty(), "stderr: {}", stderr(&o));
    stdout(&o)
}

fn json(args: &[&str]) -> Value {
    let out = ok(args);
    serde_json::from_str(&out).unwrap_or_else(|e| panic!("trackride {args:?}: not JSON: {e}"))
}

/// The edited BMP-II text; `from` must occur exactly once.
fn edited(from: &str, to: &str) -> String {
    assert_eq!(BMP2_TOML.matches(from).count(), 1, "{from:?} not unique");
    BMP2_TOML.replacen(from, to, 1)
}

/// 1-based line of the only line of `text` containing `needle`.
fn line_containing(text: &str, needle: &str) -> usize {
    let found: Vec<usize> = text
        .lines()
        .enumerate()
        .filter(|(_, l)| l.contains(needle))
        .map(|(i, _)| i + 1)
        .collect();
    assert_eq!(found.len(), 1, "{needle:?} not on exactly one line");
    found[0]
}

/// A bad vehicle file and what its error must say.
struct Bad {
    tag: &'static str,
    text: String,
    path: &'static str,
    line: usize,
    word: &'static str,
}

fn bad_files() -> Vec<Bad> {
    let mut out = Vec::new();

    let text = edited(
        "\nmass_kg = { value = 10250, source",
        "\nmass_kg = { value = -10250, source",
    );
    let line = line_containing(&text, "value = -10250");
    out.push(Bad {
        tag: "hull-mass",
        text,
        path: "hull.mass_kg",
        line,
        word: "allowed",
    });

    let text = edited("\n[seat]\n", "\n[seat\n");
    let line = line_containing(&text, "[seat");
    out.push(Bad {
        tag: "syntax",
        text,
        path: "(document)",
        line,
        word: "expected",
    });

    let text = edited(
        "x_m = { value = -0.4, source = \"paper Table 3: a4 = 0.4 m",
        "x_m = { value = -40, source = \"paper Table 3: a4 = 0.4 m",
    );
    let line = line_containing(&text, "value = -40,");
    out.push(Bad {
        tag: "station-x",
        text,
        path: "stations[3].x_m",
        line,
        word: "allowed",
    });

    let text = edited(
        "x_m = { value = 0.9, source = \"paper Table 3: a2 = 0.9 m",
        "x_m = { value = 1.575, source = \"paper Table 3: a2 = 0.9 m",
    );
    let line = line_containing(&text, "value = 1.575, source = \"paper Table 3: a2");
    out.push(Bad {
        tag: "same-point",
        text,
        path: "stations[1].x_m",
        line,
        word: "same point",
    });

    let text = edited(
        "roll_inertia_kg_m2 = { value = 7659.46",
        "roll_inertia_kg_m2 = { valeu = 7659.46",
    );
    let line = line_containing(&text, "valeu");
    out.push(Bad {
        tag: "unknown-key",
        text,
        path: "hull.roll_inertia_kg_m2.valeu",
        line,
        word: "unknown field",
    });

    // An array where a table belongs must not be read by position.
    let travel = "travel = { bump_m = { value = 0.15, source = \"assumed\" }, rebound_m = { value = 0.10, source = \"assumed\" }, stop_stiffness_n_per_m = { value = 1.0e6, source = \"assumed\" } }\n\n[suspensions.rear_damped]";
    let text = edited(
        travel,
        "travel = [0.15, 0.10, 1.0e6]\n\n[suspensions.rear_damped]",
    );
    let line = line_containing(&text, "travel = [0.15");
    out.push(Bad {
        tag: "array-table",
        text,
        path: "suspensions.undamped.travel",
        line,
        word: "expected a table",
    });

    let text = edited(
        "stiffness_n_per_m = { value = 65672,",
        "stiffness_n_per_m = { value = nan,",
    );
    let line = line_containing(&text, "value = nan,");
    out.push(Bad {
        tag: "nan",
        text,
        path: "track_tension.stiffness_n_per_m",
        line,
        word: "finite",
    });

    out
}

/// Every command that reads a vehicle, with the bad file in place.
fn commands_for(file: &str) -> Vec<Vec<String>> {
    let mut out: Vec<Vec<String>> = Vec::new();
    for cmd in [
        &["params"][..],
        &["params", "--json"],
        &["static"],
        &["static", "--json"],
        &["modal"],
        &["modal", "--json"],
        &["matrices"],
        &["matrices", "--json"],
    ] {
        let mut v = vec!["--vehicle".to_string(), file.to_string()];
        v.extend(cmd.iter().map(|s| s.to_string()));
        out.push(v);
    }
    // `--vehicle` is global: after the subcommand works too.
    out.push(vec![
        "modal".into(),
        "--json".into(),
        "--vehicle".into(),
        file.into(),
    ]);
    out.push(vec!["vehicle".into(), "check".into(), file.into()]);
    out
}

fn assert_bad_input(args: &[String], file: &str, expect: &str) -> String {
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let o = trackride(&args);
    let err = stderr(&o);
    assert_eq!(
        o.status.code(),
        Some(EXIT_BAD_INPUT),
        "trackride {args:?}: stderr:\n{err}"
    );
    assert!(
        o.stdout.is_empty(),
        "trackride {args:?} printed on stdout:\n{}",
        stdout(&o)
    );
    assert!(
        !err.contains("panicked"),
        "trackride {args:?} panicked:\n{err}"
    );
    assert!(err.starts_with("error: "), "trackride {args:?}: {err}");
    assert!(
        err.contains(file),
        "trackride {args:?}: no file name: {err}"
    );
    assert!(
        err.contains(expect),
        "trackride {args:?}: want {expect:?} in {err}"
    );
    assert_eq!(err.lines().count(), 1, "one line of error: {err}");
    err
}

#[test]
fn bad_vehicle_files_exit_2_with_file_path_and_line() {
    for bad in bad_files() {
        // The edit really breaks the file.
        assert!(
            Vehicle::from_toml_str(&bad.text, "x.toml").is_err(),
            "{}",
            bad.tag
        );
        let f = TempFile::new(bad.tag, &bad.text);
        let prefix = format!("error: {}:{}:", f.arg(), bad.line);
        for args in commands_for(f.arg()) {
            let err = assert_bad_input(&args, f.arg(), &format!(": {}: ", bad.path));
            assert!(
                err.starts_with(&prefix),
                "{}: trackride {args:?}: want {prefix:?}…, got {err}",
                bad.tag
            );
            assert!(err.contains(&format!(":{}:", bad.line)));
            assert!(err.contains(bad.word), "{}: {err}", bad.tag);
        }
    }
}

#[test]
fn error_names_the_file_as_given() {
    let bad = &bad_files()[0];
    let f = TempFile::new("relative", &bad.text);
    let name = f.path().file_name().unwrap().to_str().unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_trackride"))
        .current_dir(std::env::temp_dir())
        .args(["--vehicle", name, "static"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(EXIT_BAD_INPUT));
    let err = stderr(&o);
    assert!(
        err.starts_with(&format!("error: {name}:{}:", bad.line)),
        "{err}"
    );
}

#[test]
fn missing_vehicle_file_exits_2() {
    let missing = std::env::temp_dir().join(format!(
        "trackride-cli-test-{}-does-not-exist.toml",
        std::process::id()
    ));
    assert!(!missing.exists());
    let file = missing.to_str().unwrap();
    for args in commands_for(file) {
        let err = assert_bad_input(&args, file, "cannot read");
        assert!(
            err.starts_with(&format!("error: {file}: cannot read")),
            "{err}"
        );
    }
}

#[test]
fn vehicle_show_prints_the_embedded_file_and_it_validates() {
    let shown = ok(&["vehicle", "show"]);
    assert_eq!(shown, BMP2_TOML);
    let v = Vehicle::from_toml_str(&shown, "shown.toml").expect("shown text validates");
    assert_eq!(v.stations.len(), 12);
    assert_eq!(v, Vehicle::bmp2());
}

#[test]
fn vehicle_check_of_the_shown_file_exits_0() {
    let f = TempFile::new("shown", &ok(&["vehicle", "show"]));
    let out = ok(&["vehicle", "check", f.arg()]);
    assert!(
        out.starts_with(&format!("{}: valid vehicle file", f.arg())),
        "{out}"
    );
    assert!(out.contains("ICV BMP-II"), "{out}");
    assert!(out.contains("12 (6 left, 6 right)"), "{out}");
    // And it can be used as --vehicle, giving the same results as the default.
    assert_eq!(
        ok(&["--vehicle", f.arg(), "params", "--json"]),
        ok(&["params", "--json"])
    );
}

/// `vehicle check` says which wheel rate each suspension uses and where it
/// comes from; a comparison-only geometry that disagrees with the stated rate
/// used is a warning saying that editing it changes nothing; with the
/// reference geometry, the rate follows an edited torsion bar as d⁴.
#[test]
fn vehicle_check_says_which_rate_is_used_and_warns_of_comparison_only_geometry() {
    let out = ok(&["vehicle", "check", "../../vehicles/bmp2.toml"]);
    let line = out.lines().find(|l| l.contains("springs")).expect(&out);
    assert!(
        line.contains("front_damped: 75,530 N/m = stated 75,530 × 1.0000"),
        "{line}"
    );
    assert!(line.contains("torsion_bar sets the rate"), "{line}");
    assert!(!out.contains("warning"), "{out}");

    let bar = "spring.torsion_bar = { bar_diameter_m = 0.038, bar_length_m = 2.075, shear_modulus_pa = 84e9, arm_length_m = 0.325, arm_angle_deg = 30 }\n";
    assert_eq!(BMP2_TOML.matches(bar).count(), 3);
    let thicker = BMP2_TOML.replacen(bar, &bar.replace("0.038", "0.040"), 1);
    let f = TempFile::new("thicker", &thicker);
    let out = ok(&["vehicle", "check", f.arg()]);
    let k = 75530.0 * (0.040f64 / 0.038).powi(4);
    let want = format!(
        "front_damped: {} N/m = stated 75,530 × {:.4}",
        grouped0(k),
        k / 75530.0
    );
    assert!(out.contains(&want), "{want}\n{out}");

    let old_style = BMP2_TOML
        .replace(bar, "")
        .replace("spring.reference_geometry", "spring.geometry_check");
    let f = TempFile::new("comparison", &old_style);
    let out = ok(&["vehicle", "check", f.arg()]);
    assert!(out.contains("front_damped: 75,530 N/m stated; geometry_check (comparison only, not used) gives 104,609 by Eq. 2"), "{out}");
    let warnings: Vec<&str> = out.lines().filter(|l| l.starts_with("warning:")).collect();
    assert_eq!(warnings.len(), 3, "{out}");
    assert!(
        warnings[0].contains("suspensions.front_damped.spring.geometry_check"),
        "{out}"
    );
    assert!(warnings[0].contains("editing it changes nothing"), "{out}");
}

/// `x` rounded to a whole number with thousands separators.
fn grouped0(x: f64) -> String {
    let s = format!("{:.0}", x);
    let mut out = String::new();
    for (i, c) in s.chars().enumerate() {
        if i > 0 && (s.len() - i) % 3 == 0 {
            out.push(',');
        }
        out.push(c);
    }
    out
}

fn keys(v: &Value) -> Vec<&str> {
    v.as_object()
        .expect("a JSON object")
        .keys()
        .map(String::as_str)
        .collect()
}

fn require_keys(v: &Value, want: &[&str], what: &str) {
    let have = keys(v);
    for k in want {
        assert!(have.contains(k), "{what}: no key {k:?} in {have:?}");
    }
}

#[test]
fn matrices_json_has_square_mck_and_road_matrices() {
    let v = json(&["matrices", "--json"]);
    require_keys(
        &v,
        &["dofs", "stations", "M", "C", "K", "K_r", "C_r"],
        "matrices",
    );
    let n = v["dofs"].as_array().unwrap().len();
    let stations = v["stations"].as_array().unwrap();
    // 2N + 4 DOF for N = 6 wheels per side.
    assert_eq!(n, 2 * 6 + 4);
    assert_eq!(stations.len(), 12);
    assert_eq!(stations[0], "L1");
    assert_eq!(stations[11], "R6");
    for name in ["M", "C", "K"] {
        let rows = v[name].as_array().unwrap();
        assert_eq!(rows.len(), n, "{name}");
        assert!(
            rows.iter().all(|r| r.as_array().unwrap().len() == n),
            "{name}"
        );
    }
    for name in ["K_r", "C_r"] {
        let rows = v[name].as_array().unwrap();
        assert_eq!(rows.len(), n, "{name}");
        assert!(
            rows.iter().all(|r| r.as_array().unwrap().len() == 12),
            "{name}"
        );
    }
}

#[test]
fn modal_json_has_undamped_and_damped_modes() {
    let v = json(&["modal", "--json"]);
    require_keys(&v, &["undamped", "damped"], "modal");
    let und = v["undamped"].as_array().unwrap();
    assert!(!und.is_empty());
    for m in und {
        let f = m["frequency_hz"]
            .as_f64()
            .expect("frequency_hz is a number");
        assert!(f.is_finite() && f > 0.0, "{f}");
    }
    let freqs: Vec<f64> = und
        .iter()
        .map(|m| m["frequency_hz"].as_f64().unwrap())
        .collect();
    assert!(
        freqs.windows(2).all(|w| w[0] <= w[1]),
        "ascending: {freqs:?}"
    );
    assert!(!v["damped"].as_array().unwrap().is_empty());
}

#[test]
fn static_json_has_stations_and_total_weight() {
    let v = json(&["static", "--json"]);
    require_keys(&v, &["stations", "total_weight_n"], "static");
    assert_eq!(v["stations"].as_array().unwrap().len(), 12);
    let w = v["total_weight_n"].as_f64().unwrap();
    let bmp2 = Vehicle::bmp2();
    let expected = bmp2.total_mass_kg() * bmp2.gravity_m_per_s2.value;
    assert!((w - expected).abs() < 1e-6 * expected, "{w} vs {expected}");
}

#[test]
fn params_json_is_valid() {
    let v = json(&["params", "--json"]);
    require_keys(&v, &["vehicle", "stations"], "params");
    assert_eq!(v["vehicle"], "ICV BMP-II");
    let st = v["stations"].as_array().unwrap();
    assert_eq!(st.len(), 12);
    assert_eq!(
        st[0]["spring"]["wheel_rate_used_n_per_m"].as_f64(),
        Some(75530.0)
    );
}

#[test]
fn params_text_shows_the_paper_values() {
    let out = ok(&["params"]);
    for want in ["75,530", "104,609", "4,732", "925.75"] {
        assert!(out.contains(want), "params output lacks {want}:\n{out}");
    }
}

#[test]
fn text_outputs_succeed() {
    for (cmd, first) in [
        ("static", "Static equilibrium of ICV BMP-II"),
        ("modal", "Modes of ICV BMP-II (16 DOF)"),
        ("matrices", "ICV BMP-II: 16 DOF, 12 road inputs"),
    ] {
        let out = ok(&[cmd]);
        assert!(out.starts_with(first), "{cmd}: {out}");
    }
}

#[test]
fn vehicle_option_only_on_the_commands_that_use_it() {
    // Listed where it is used.
    for cmd in [
        &["modal"][..],
        &["simulate"],
        &["export", "fmu"],
        &["report"],
    ] {
        let mut a = cmd.to_vec();
        a.push("--help");
        assert!(ok(&a).contains("--vehicle <FILE>"), "{cmd:?}");
    }
    // Not listed where it is not: refused with a pointer to where the
    // vehicle comes from, or unknown.
    for cmd in ["compare", "calibrate", "study"] {
        assert!(!ok(&[cmd, "--help"]).contains("--vehicle"), "{cmd}");
    }
    let o = trackride(&["compare", "--vehicle", "x.toml", "--measured", "m"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--vehicle x.toml: compare takes no --vehicle; its vehicle is the manifest's conditions.vehicle"), "{}", stderr(&o));
    let o = trackride(&["study", "s.toml", "--vehicle", "x.toml"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("study takes no --vehicle"),
        "{}",
        stderr(&o)
    );
    for cmd in [&["vehicle", "show"][..], &["course", "list"]] {
        let mut a = cmd.to_vec();
        a.extend(["--vehicle", "x.toml"]);
        let o = trackride(&a);
        assert_eq!(o.status.code(), Some(2), "{cmd:?}");
        assert!(stderr(&o).contains("--vehicle"), "{}", stderr(&o));
    }
}

#[test]
fn quantity_flags_name_their_unit_and_defaults_print_plainly() {
    let help = ok(&["simulate", "--help"]);
    for flag in [
        "--duration-s <S>",
        "--dt-s <S>",
        "--h-max-s <S>",
        "[default: 1e-6]",
        "[default: 1e-9]",
    ] {
        assert!(help.contains(flag), "`{flag}` missing from:\n{help}");
    }
    // The old names are hidden aliases.
    assert!(!help.contains("--duration <"), "{help}");
    let frf = ok(&["frf", "--help"]);
    assert!(
        frf.contains("--fmin-hz <HZ>") && frf.contains("--fmax-hz <HZ>"),
        "{frf}"
    );
    let old = ok(&[
        "frf",
        "--to",
        "accel_seat",
        "--fmin",
        "1",
        "--fmax",
        "2",
        "--points",
        "3",
        "--json",
    ]);
    let new = ok(&[
        "frf",
        "--to",
        "accel_seat",
        "--fmin-hz",
        "1",
        "--fmax-hz",
        "2",
        "--points",
        "3",
        "--json",
    ]);
    assert_eq!(old, new);
    // An error names the option by its new name.
    let o = trackride(&[
        "frf",
        "--to",
        "accel_seat",
        "--fmin-hz",
        "5",
        "--fmax-hz",
        "2",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("--fmin-hz 5 must be below --fmax-hz 2"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn simulate_writes_into_a_default_folder() {
    let dir =
        std::env::temp_dir().join(format!("trackride-cli-default-out-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_trackride"))
        .args(["simulate", "--duration-s", "2", "--channels", "accel_seat"])
        .current_dir(&dir)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(dir.join("trackride-simulation/channels.csv").is_file());
    assert!(dir.join("trackride-simulation/summary.json").is_file());
    std::fs::remove_dir_all(&dir).unwrap();
}
