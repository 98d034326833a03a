//! Bounded work from the command line (issue #10 §2): a model too stiff for
//! the nonlinear solver is refused with exit code 2 naming the element.

use std::path::PathBuf;
use std::process::{Command, Output};

use trackride::vehicle::BMP2_TOML;

/// Exit code for a user error.
const EXIT_USER: i32 = 2;

/// A fresh path under the system temporary folder for `tag`.
fn tmp(tag: &str) -> PathBuf {
    let p = std::env::temp_dir().join(format!("trackride-bounded-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&p);
    let _ = std::fs::remove_file(&p);
    p
}

fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_trackride"))
        .args(args)
        .output()
        .expect("binary runs")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// The BMP-II file with every `(from, to)` applied; each `from` must occur
/// exactly `count` times.
fn bmp2_edited(edits: &[(&str, &str, usize)]) -> String {
    let mut text = BMP2_TOML.to_string();
    for &(from, to, count) in edits {
        assert_eq!(text.matches(from).count(), count, "{from:?}");
        text = text.replace(from, to);
    }
    text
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
        "--duration",
        "5",
        "--out",
        out.to_str().unwrap(),
        "--force",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let _ = std::fs::remove_dir_all(&out);
    let _ = std::fs::remove_file(&vehicle);
}
