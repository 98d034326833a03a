//! Bounded work from the command line (issue #10 §2): a model too stiff for
//! the nonlinear solver is refused with exit code 2 naming the element.

use crate::common;

use std::path::PathBuf;
use std::process::Output;

use common::{bmp2_edited, run, stations_toml};

/// Exit code for a user error.
const EXIT_USER: i32 = 2;

/// A fresh path under the system temporary folder for `tag`.
fn tmp(tag: &str) -> PathBuf {
    common::temp(&format!("bounded-{tag}"))
}

fn stderr(o: &Output) -> String {
    common::text(&o.stderr)
}

#[test]
fn a_stiff_seat_damper_exits_2_naming_it_before_any_output() {
    let vehicle = tmp("stiff-seat.toml");
    std::fs::write(
        &vehicle,
        bmp2_edited(&[
            ("mass_kg = { value = 90,", "mass_kg = { value = 0.1,", 1),
            (
                "damping_n_s_per_m = { value = 636,",
                "damping_n_s_per_m = { value = 1e9,",
                1,
            ),
        ]),
    )
    .unwrap();
    let out = tmp("stiff-seat-out");
    let o = run(&[
        "simulate",
        "--vehicle",
        vehicle.to_str().unwrap(),
        "--solver",
        "nonlinear",
        "--channels",
        "accel_seat",
        "--out",
        out.to_str().unwrap(),
    ]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(EXIT_USER), "stderr: {e}");
    assert!(!e.contains("panicked"), "{e}");
    for needle in ["seat damper", "time scale of 1.00e-10 s", "--solver linear"] {
        assert!(e.contains(needle), "expected `{needle}` in: {e}");
    }
    assert!(!out.join("channels.csv").exists());
    // The linear solver runs the same vehicle.
    let o = run(&[
        "simulate",
        "--vehicle",
        vehicle.to_str().unwrap(),
        "--channels",
        "accel_seat",
        "--duration-s",
        "5",
        "--out",
        out.to_str().unwrap(),
        "--force",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let _ = std::fs::remove_dir_all(&out);
    let _ = std::fs::remove_file(&vehicle);
}

/// A vehicle file of `per_side` identical stations a side, 0.1 m apart,
/// under the BMP-like hull and seat.
fn many_stations_toml(per_side: usize) -> String {
    stations_toml(
        per_side,
        (30_000.0, 150_000.0, 30_000.0),
        (90.0, 17_500.0, 636.0),
    )
}

/// 50 stations a side: `modal` exits 0 with finite energy shares summing to
/// 1 and no `NaN` (the damped shapes of the wheel-hop cluster were not
/// finite), and no wheel mode is named after a hull DOF.
#[test]
fn modal_of_fifty_stations_a_side_has_finite_shares() {
    let vehicle = tmp("fifty-modal.toml");
    std::fs::write(&vehicle, many_stations_toml(50)).unwrap();
    let o = run(&["modal", "--vehicle", vehicle.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(!text.contains("NaN") && !text.contains("inf"), "{text}");
    let o = run(&["modal", "--json", "--vehicle", vehicle.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let und = v["undamped"].as_array().unwrap();
    let dam = v["damped"].as_array().unwrap();
    assert_eq!((und.len(), dam.len()), (104, 104));
    for m in und {
        let shares: Vec<f64> = m["energy_shares"]
            .as_array()
            .unwrap()
            .iter()
            .map(|s| s.as_f64().expect("a finite number"))
            .collect();
        let sum: f64 = shares.iter().sum();
        assert!((sum - 1.0).abs() < 1e-9, "{m}");
        let wheels: f64 = shares[4..].iter().sum();
        let name = m["name"].as_str().unwrap();
        assert!(
            wheels <= 0.5 || name.starts_with("wheel "),
            "{name}: wheels {wheels}"
        );
    }
    for m in dam {
        let share = m["energy_share"].as_f64().expect("a finite share");
        assert!(share > 0.0 && share <= 1.0 + 1e-12, "{m}");
    }
    let _ = std::fs::remove_file(&vehicle);
}

/// 50 stations a side (104 DOF): `report` completes (it took over a minute
/// and 2 GB, most of it one factorisation per station and frequency) with
/// no non-finite number in its tables.
#[test]
fn report_of_fifty_stations_a_side_completes_with_finite_tables() {
    let vehicle = tmp("fifty-report.toml");
    std::fs::write(&vehicle, many_stations_toml(50)).unwrap();
    let out = tmp("fifty-report-out");
    let o = common::report(&vehicle, &out, &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    let mut tables = 0;
    for entry in std::fs::read_dir(out.join("tables")).unwrap() {
        let path = entry.unwrap().path();
        let text = std::fs::read_to_string(&path).unwrap();
        for cell in text.lines().skip(1).flat_map(|l| l.split(',')) {
            let c = cell.trim().trim_end_matches(" %").to_ascii_lowercase();
            assert!(
                !matches!(c.as_str(), "nan" | "inf" | "-inf" | "+inf"),
                "{}: {cell}",
                path.display()
            );
        }
        tables += 1;
    }
    assert!(tables > 20, "{tables} tables");
    let damped = std::fs::read_to_string(out.join("tables/modes_damped.csv")).unwrap();
    assert!(!damped.contains("NaN"), "{damped}");
    let _ = std::fs::remove_dir_all(&out);
    let _ = std::fs::remove_file(&vehicle);
}
