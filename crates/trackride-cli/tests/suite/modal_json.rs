//! The real `trackride` binary: `modal --json` frequencies equal the
//! generalized eigenvalues of the M and K that `matrices --json` exports,
//! computed here by an independent cyclic Jacobi eigenvalue routine on
//! `M^{-1/2} K M^{-1/2}` (no faer, no engine code).

// Numerical loops index several arrays in step; the indexed loop reads like the maths.
#![allow(clippy::needless_range_loop)]

use std::path::PathBuf;
use std::process::Command;

use serde_json::Value;

fn run_json(args: &[&str]) -> Value {
    let out = Command::new(env!("CARGO_BIN_EXE_trackride"))
        .args(args)
        .output()
        .expect("run trackride");
    assert!(
        out.status.success(),
        "trackride {args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("stdout is JSON")
}

fn matrix(v: &Value) -> Vec<Vec<f64>> {
    v.as_array()
        .expect("rows")
        .iter()
        .map(|r| {
            r.as_array()
                .expect("row")
                .iter()
                .map(|x| x.as_f64().expect("number"))
                .collect()
        })
        .collect()
}

/// Eigenvalues of a symmetric matrix by the cyclic Jacobi method, ascending.
fn jacobi_eigenvalues(mut a: Vec<Vec<f64>>) -> Vec<f64> {
    let n = a.len();
    let frob = a.iter().flatten().map(|x| x * x).sum::<f64>().sqrt();
    for _sweep in 0..100 {
        let off: f64 = (0..n)
            .flat_map(|i| (0..n).filter(move |&j| j != i).map(move |j| (i, j)))
            .map(|(i, j)| a[i][j] * a[i][j])
            .sum::<f64>()
            .sqrt();
        if off <= 1e-17 * frob {
            break;
        }
        for p in 0..n {
            for q in p + 1..n {
                let apq = a[p][q];
                if apq == 0.0 {
                    continue;
                }
                // Rotation that zeroes a[p][q].
                let theta = (a[q][q] - a[p][p]) / (2.0 * apq);
                let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
                let t = if theta == 0.0 { 1.0 } else { t };
                let c = 1.0 / (t * t + 1.0).sqrt();
                let s = t * c;
                for k in 0..n {
                    let (akp, akq) = (a[k][p], a[k][q]);
                    a[k][p] = c * akp - s * akq;
                    a[k][q] = s * akp + c * akq;
                }
                for k in 0..n {
                    let (apk, aqk) = (a[p][k], a[q][k]);
                    a[p][k] = c * apk - s * aqk;
                    a[q][k] = s * apk + c * aqk;
                }
            }
        }
    }
    let mut ev: Vec<f64> = (0..n).map(|i| a[i][i]).collect();
    ev.sort_by(f64::total_cmp);
    ev
}

/// Frequencies (Hz) of `K φ = ω² M φ` from exported M and K.
fn reference_frequencies(mats: &Value) -> Vec<f64> {
    let m = matrix(&mats["M"]);
    let k = matrix(&mats["K"]);
    let n = m.len();
    assert_eq!(k.len(), n);
    for i in 0..n {
        assert!(m[i][i] > 0.0);
        for j in 0..n {
            if i != j {
                assert_eq!(m[i][j], 0.0, "M is diagonal");
            }
        }
    }
    // Symmetric to round-off; the symmetric part is the stiffness.
    let k_max = k.iter().flatten().fold(0.0_f64, |a, b| a.max(b.abs()));
    for i in 0..n {
        for j in 0..n {
            assert!(
                (k[i][j] - k[j][i]).abs() <= 8.0 * f64::EPSILON * k_max,
                "exported K is symmetric"
            );
        }
    }
    let s: Vec<f64> = (0..n).map(|i| 1.0 / m[i][i].sqrt()).collect();
    let a: Vec<Vec<f64>> = (0..n)
        .map(|i| {
            (0..n)
                .map(|j| s[i] * 0.5 * (k[i][j] + k[j][i]) * s[j])
                .collect()
        })
        .collect();
    let lam = jacobi_eigenvalues(a);
    let lam_max = lam[n - 1];
    lam.iter()
        .map(|&l| {
            assert!(l > -1e-12 * lam_max, "K is positive semi-definite");
            l.max(0.0).sqrt() / std::f64::consts::TAU
        })
        .collect()
}

fn check(args_prefix: &[&str]) {
    let with = |cmd: &'static str| {
        let mut v: Vec<&str> = args_prefix.to_vec();
        v.extend([cmd, "--json"]);
        v
    };
    let mats = run_json(&with("matrices"));
    let modal = run_json(&with("modal"));
    assert_eq!(mats["dofs"], modal["dofs"]);
    let want = reference_frequencies(&mats);
    let got: Vec<f64> = modal["undamped"]
        .as_array()
        .expect("undamped")
        .iter()
        .map(|m| m["frequency_hz"].as_f64().expect("frequency_hz"))
        .collect();
    assert_eq!(got.len(), want.len(), "one mode per DOF");
    for (k, (&g, &w)) in got.iter().zip(&want).enumerate() {
        assert!(w > 0.0);
        assert!(
            (g - w).abs() <= 1e-9 * w,
            "mode {k}: modal --json {g} Hz, Jacobi on exported M, K {w} Hz"
        );
    }
}

#[test]
fn bmp2_modal_json_matches_jacobi_on_exported_matrices() {
    check(&[]);
}

#[test]
fn belt_vehicle_file_modal_json_matches_jacobi_on_exported_matrices() {
    // A second vehicle through --vehicle: 3 staggered stations per side, belt
    // track tension, off-centre seat.
    let mut toml = String::from(
        r#"name = "three-axle belt test"
[hull]
mass_kg = 6000
pitch_inertia_kg_m2 = 9000
roll_inertia_kg_m2 = 3500
[seat]
mass_kg = 85
stiffness_n_per_m = 21000
damping_n_s_per_m = 500
x_m = 1.1
y_m = 0.4
[ground]
stiffness_n_per_m = 400000
damping_n_s_per_m = 800
[track_tension]
model = "belt"
tension_n = 25000
sprocket_x_m = 2.2
idler_x_m = -2.0
[suspensions.a]
spring.wheel_rate_n_per_m = 80000
damper.compression_n_s_per_m = 4000
[suspensions.b]
spring.wheel_rate_n_per_m = 65000
"#,
    );
    for (side, y, xs) in [
        ("left", 1.1, [1.5, 0.1, -1.4]),
        ("right", -1.1, [1.6, 0.2, -1.3]),
    ] {
        for (i, x) in xs.iter().enumerate() {
            toml += &format!(
                "[[stations]]\nside = \"{side}\"\nx_m = {x}\ny_m = {y}\nwheel_mass_kg = {}\nsuspension = \"{}\"\n",
                150.0 + 40.0 * i as f64,
                if i == 1 { "b" } else { "a" }
            );
        }
    }
    let path: PathBuf =
        std::env::temp_dir().join(format!("trackride-modal-json-{}.toml", std::process::id()));
    std::fs::write(&path, toml).expect("write temp vehicle");
    let p = path.to_str().expect("utf-8 temp path").to_string();
    check(&["--vehicle", &p]);
    let _ = std::fs::remove_file(&path);
}

#[test]
fn jacobi_routine_itself_is_exact_on_a_known_matrix() {
    // [[2, 1, 0], [1, 2, 1], [0, 1, 2]]: eigenvalues 2 - √2, 2, 2 + √2.
    let a = vec![
        vec![2.0, 1.0, 0.0],
        vec![1.0, 2.0, 1.0],
        vec![0.0, 1.0, 2.0],
    ];
    let ev = jacobi_eigenvalues(a);
    let r2 = std::f64::consts::SQRT_2;
    for (g, w) in ev.iter().zip([2.0 - r2, 2.0, 2.0 + r2]) {
        assert!((g - w).abs() < 1e-14, "{g} vs {w}");
    }
}
