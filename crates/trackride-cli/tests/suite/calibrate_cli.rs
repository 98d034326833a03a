//! `trackride calibrate`: the example file, the --json schema, the files
//! written, and bad calibration files refused with exit 2 naming the file,
//! line and field.

use crate::common;

use std::path::{Path, PathBuf};

use common::{assert_user_error, cleanup, run, temp, text};

fn example() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../examples/calibrate-table4.toml")
}

fn write(dir: &Path, name: &str, body: &str) -> PathBuf {
    std::fs::create_dir_all(dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, body).unwrap();
    p
}

/// `--json` prints exactly the documented keys (and the documented extras),
/// the same document as calibration.json; calibrated.toml is a valid
/// vehicle with the fitted values and their provenance.
#[test]
fn json_schema_files_and_the_example() {
    let out = temp("calibrate-json");
    let o = run(&[
        "calibrate",
        example().to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--json",
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let j: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let keys: Vec<&str> = j.as_object().unwrap().keys().map(String::as_str).collect();
    for k in [
        "parameters",
        "targets",
        "cost_initial",
        "cost_final",
        "converged",
        "iterations",
    ] {
        assert!(keys.contains(&k), "{k} in {keys:?}");
    }
    let extra = [
        "correlation",
        "evaluations",
        "file",
        "residual_count",
        "singular_values",
        "termination",
        "vehicle",
        "warnings",
    ];
    for k in &keys {
        assert!(
            [
                "parameters",
                "targets",
                "cost_initial",
                "cost_final",
                "converged",
                "iterations"
            ]
            .contains(k)
                || extra.contains(k),
            "undocumented key {k}"
        );
    }
    let params = j["parameters"].as_array().unwrap();
    assert_eq!(params.len(), 4);
    for p in params {
        for k in ["path", "initial", "fitted", "std_error"] {
            assert!(p.get(k).is_some(), "{k} in {p}");
        }
        assert!(p["fitted"].as_f64().unwrap().is_finite());
    }
    let targets = j["targets"].as_array().unwrap();
    assert_eq!(targets.len(), 5);
    for t in targets {
        for k in ["name", "target", "initial", "fitted"] {
            assert!(t.get(k).is_some(), "{k} in {t}");
        }
    }
    assert_eq!(targets[0]["name"], "hull bounce frequency");
    assert_eq!(targets[0]["target"], 2.38);
    assert!(j["cost_final"].as_f64().unwrap() < j["cost_initial"].as_f64().unwrap());
    // calibration.json is the same document.
    let file: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("calibration.json")).unwrap())
            .unwrap();
    assert_eq!(file, j);
    // calibrated.toml: a vehicle with the fitted values and their provenance.
    let toml = std::fs::read_to_string(out.join("calibrated.toml")).unwrap();
    let v = trackride::Vehicle::from_toml_str(&toml, "calibrated.toml").unwrap();
    let fitted_ip = params[2]["fitted"].as_f64().unwrap() * 29_261.40;
    assert!((v.hull.pitch_inertia_kg_m2.value - fitted_ip).abs() < 1e-6 * fitted_ip);
    let src = v.hull.pitch_inertia_kg_m2.source.as_deref().unwrap();
    assert!(
        src.starts_with("calibrated to calibrate-table4.toml: hull bounce 2.38 Hz"),
        "{src}"
    );
    // A rerun into its own folder is allowed; tables without --json.
    let o = run(&[
        "calibrate",
        example().to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let s = text(&o.stdout);
    assert!(
        s.contains("hull roll frequency") && s.contains("std error"),
        "{s}"
    );
    assert!(
        s.contains("wrote calibrated.toml and calibration.json"),
        "{s}"
    );
    cleanup(&out);
}

const HEAD: &str =
    "vehicle = \"bmp2\"\n[[parameters]]\npath = \"hull.mass_kg\"\nbounds = [8000, 14000]\n";
const MODE: &str = "[[targets]]\nkind = \"mode\"\nmode = \"hull bounce\"\nfrequency_hz = 2.38\n";

/// Each bad file exits 2 with `FILE:LINE:` and the field, writes nothing.
#[test]
fn bad_calibration_files_exit_2_with_file_line_and_field() {
    let dir = temp("calibrate-bad");
    let cases: Vec<(String, Vec<&str>)> = vec![
        (format!("{HEAD}{MODE}colour = 1\n"), vec![":9:", "colour"]),
        (
            format!("{HEAD}{}", MODE.replace("hull bounce", "hull bonce")),
            vec![
                ":7:",
                "targets[0].mode",
                "`hull pitch`",
                "`wheel R6 bounce`",
            ],
        ),
        (
            format!("{}{MODE}", HEAD.replace("[8000, 14000]", "[14000, 8000]")),
            vec![":4:", "parameters[0].bounds", "reversed"],
        ),
        (
            format!("{}{MODE}", HEAD.replace("[8000, 14000]", "[11000, 14000]")),
            vec![":4:", "parameters[0].bounds", "excludes"],
        ),
        (
            format!("{}{MODE}", HEAD.replace("hull.mass_kg", "hull.mas_kg")),
            vec![":3:", "parameters[0].path", "mass_kg"],
        ),
        (
            format!(
                "{HEAD}[[targets]]\nkind = \"measured\"\nmanifest = \"nowhere/manifest.toml\"\nchannels = [\"seat\"]\nquantity = \"rms\"\n"
            ),
            vec![":7:", "targets[0].manifest"],
        ),
        (
            format!(
                "{HEAD}[[targets]]\nkind = \"measured\"\nmanifest = \"{}\"\nchannels = [\"hull_cg\", \"sete\"]\nquantity = \"rms\"\n",
                common::example().join("manifest.toml").display()
            ),
            vec![":8:", "targets[0].channels", "sete", "hull_station1"],
        ),
    ];
    for (k, (body, needles)) in cases.iter().enumerate() {
        let file = write(&dir, &format!("bad{k}.toml"), body);
        let out = dir.join(format!("out{k}"));
        let o = run(&[
            "calibrate",
            file.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]);
        let mut all = vec![file.to_str().unwrap()];
        all.extend(needles.iter().copied());
        assert_user_error(&o, &all);
        assert!(!out.exists(), "case {k}: nothing written");
    }
    let o = run(&["calibrate", dir.join("missing.toml").to_str().unwrap()]);
    assert_user_error(&o, &["missing.toml"]);
    let o = run(&[
        "--vehicle",
        "x.toml",
        "calibrate",
        example().to_str().unwrap(),
    ]);
    assert_user_error(&o, &["--vehicle"]);
    cleanup(&dir);
}
