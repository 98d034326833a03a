//! The BMP-II against a golden fixture from an independent implementation.
//!
//! `tests/data/bmp2_reference.json` is written by `tools/gen_reference.py`,
//! which reads `vehicles/bmp2.toml` itself, writes M, K, C, K_r, C_r out from
//! the equations of motion as explicit sums over stations (not a port of the
//! Rust element loop) and solves them with numpy/LAPACK. See `tools/README.md`.
//!
//! Tolerances: matrices entry-wise to 1e-12 of the matrix max norm (both sides
//! only add a handful of products, so they agree to a few ulps of the largest
//! entry); eigenfrequencies and static wheel loads to 1e-9 relative (two
//! different backward-stable solvers on a well-conditioned 16-DOF problem).

// Numerical loops index several arrays in step; the indexed loop reads like the maths.
#![allow(clippy::needless_range_loop)]

use std::path::PathBuf;

use serde_json::Value;
use trackride::linalg::Matrix;
use trackride::{Model, Vehicle, modal, statics};

fn repo_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn fixture() -> Value {
    let path = repo_root().join("tests/data/bmp2_reference.json");
    let text = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
    serde_json::from_str(&text).expect("fixture is valid JSON")
}

/// The vehicle file the fixture was generated from (the header names it).
fn vehicle(fx: &Value) -> Vehicle {
    let inputs = fx["header"]["inputs"].as_array().expect("header.inputs");
    assert_eq!(inputs.len(), 1, "fixture has one input file");
    let rel = inputs[0].as_str().expect("input path");
    assert_eq!(rel, "vehicles/bmp2.toml");
    let path = repo_root().join(rel);
    let text = std::fs::read_to_string(&path).expect("vehicle file");
    Vehicle::from_toml_str(&text, rel).expect("valid vehicle")
}

fn f64s(v: &Value) -> Vec<f64> {
    v.as_array()
        .expect("array")
        .iter()
        .map(|x| x.as_f64().expect("number"))
        .collect()
}

fn strings(v: &Value) -> Vec<String> {
    v.as_array()
        .expect("array")
        .iter()
        .map(|x| x.as_str().expect("string").to_string())
        .collect()
}

fn matrix(v: &Value) -> Matrix {
    let rows: Vec<Vec<f64>> = v.as_array().expect("rows").iter().map(f64s).collect();
    Matrix::from_rows(&rows)
}

fn assert_matrix_close(name: &str, got: &Matrix, want: &Matrix) {
    assert_eq!(
        (got.rows(), got.cols()),
        (want.rows(), want.cols()),
        "{name}: shape"
    );
    let scale = want.max_abs();
    assert!(scale > 0.0, "{name}: reference is all zero");
    let tol = 1e-12 * scale;
    for i in 0..want.rows() {
        for j in 0..want.cols() {
            let (g, w) = (got[(i, j)], want[(i, j)]);
            assert!(
                (g - w).abs() <= tol,
                "{name}[{i},{j}]: engine {g:e}, reference {w:e}, |Δ| = {:e} > {tol:e}",
                (g - w).abs()
            );
        }
    }
}

#[test]
fn fixture_names_its_generator_and_inputs() {
    let fx = fixture();
    assert_eq!(fx["header"]["generator"], "tools/gen_reference.py");
    assert!(
        repo_root().join("tools/gen_reference.py").is_file(),
        "the generator script is committed"
    );
    let v = vehicle(&fx);
    assert_eq!(fx["header"]["vehicle"].as_str(), Some(v.name.as_str()));
    assert_eq!(
        fx["header"]["gravity_m_per_s2"].as_f64(),
        Some(v.gravity_m_per_s2.value)
    );
}

#[test]
fn matrices_equal_the_independent_equations_of_motion() {
    let fx = fixture();
    let m = Model::from_vehicle(&vehicle(&fx));
    assert_eq!(m.dof_ids, strings(&fx["dofs"]));
    let ids: Vec<String> = m.dofs().map(|d| d.id(&m.station_names)).collect();
    assert_eq!(ids, strings(&fx["dofs"]));
    // Pitch and roll are angles (rad); every other DOF is a length (m).
    let units: Vec<&str> = m.dofs().map(|d| d.unit()).collect();
    let rotations: Vec<&str> = strings(&fx["dofs"])
        .iter()
        .map(|id| {
            if id == "hull_pitch" || id == "hull_roll" {
                "rad"
            } else {
                "m"
            }
        })
        .collect();
    assert_eq!(units, rotations);
    assert_eq!(m.station_names, strings(&fx["stations"]));
    assert_matrix_close("M", &m.M, &matrix(&fx["M"]));
    assert_matrix_close("K", &m.K, &matrix(&fx["K"]));
    assert_matrix_close("C", &m.C, &matrix(&fx["C"]));
    assert_matrix_close("K_r", &m.K_r, &matrix(&fx["K_r"]));
    assert_matrix_close("C_r", &m.C_r, &matrix(&fx["C_r"]));
    // The mass diagonal the solvers use is the diagonal of M.
    let md = matrix(&fx["M"]);
    for (d, &mi) in m.mass_diag.iter().enumerate() {
        assert_eq!(mi, md[(d, d)], "mass_diag[{d}]");
    }
}

#[test]
fn eigenfrequencies_equal_numpy() {
    let fx = fixture();
    let m = Model::from_vehicle(&vehicle(&fx));
    let modes = modal::undamped(&m).expect("modal");
    let want = f64s(&fx["frequencies_hz"]);
    assert_eq!(modes.len(), want.len());
    for (k, (mode, &w)) in modes.iter().zip(&want).enumerate() {
        assert!(w > 0.0, "reference mode {k} is not a mechanism");
        let rel = (mode.frequency_hz - w).abs() / w;
        assert!(
            rel <= 1e-9,
            "mode {k}: engine {} Hz, numpy {w} Hz, relative {rel:e}",
            mode.frequency_hz
        );
    }
}

#[test]
fn static_wheel_loads_equal_numpy() {
    let fx = fixture();
    let v = vehicle(&fx);
    let m = Model::from_vehicle(&v);
    let s = statics::solve(&v, &m).expect("statics");
    assert!(!s.used_pseudo_inverse, "the BMP-II K is regular");
    let st = &fx["static"];
    let loads = f64s(&st["wheel_loads_n"]);
    let pads = f64s(&st["pad_loads_n"]);
    let susp = f64s(&st["suspension_forces_n"]);
    assert_eq!(s.stations.len(), loads.len());
    let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
    for (i, stn) in s.stations.iter().enumerate() {
        assert!(
            rel(stn.wheel_load_n, loads[i]) <= 1e-9,
            "{}: wheel load {} N, numpy {} N",
            stn.name,
            stn.wheel_load_n,
            loads[i]
        );
        assert!(
            rel(stn.pad_load_n, pads[i]) <= 1e-9,
            "{}: pad load {} N, numpy {} N",
            stn.name,
            stn.pad_load_n,
            pads[i]
        );
        assert!(
            rel(stn.suspension_force_n, susp[i]) <= 1e-9,
            "{}: suspension force {} N, numpy {} N",
            stn.name,
            stn.suspension_force_n,
            susp[i]
        );
    }
    let q = f64s(&st["q"]);
    let qmax = q.iter().fold(0.0_f64, |a, b| a.max(b.abs()));
    for (d, (&got, &want)) in s.q.iter().zip(&q).enumerate() {
        assert!(
            (got - want).abs() <= 1e-9 * qmax,
            "q[{d}]: engine {got:e}, numpy {want:e}"
        );
    }
    let w = st["total_weight_n"].as_f64().unwrap();
    assert!(rel(s.total_weight_n, w) <= 1e-12);
    assert!(rel(s.sum_wheel_loads_n, w) <= 1e-9);
}
