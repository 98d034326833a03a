//! Helpers shared by the command-line tests: running the binary, its
//! output as text, the exit-code assertion of a user error, and copies of
//! the committed example measurement set with edits applied.

// Each test crate that includes this module uses only part of it.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// Exit code of a user error.
pub const USER_ERROR: i32 = 2;

/// Run the `trackride` binary with `args`.
pub fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_trackride"))
        .args(args)
        .output()
        .expect("binary runs")
}

/// `trackride report --vehicle VEHICLE --out OUT` and `extra` options.
pub fn report(vehicle: &Path, out: &Path, extra: &[&str]) -> Output {
    let mut args = vec![
        "report",
        "--vehicle",
        vehicle.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    run(&args)
}

/// Bytes of stdout or stderr as text.
pub fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

/// The run exited with code 2, without a panic, and its stderr names every
/// one of `needles`.
#[track_caller]
pub fn assert_user_error(o: &Output, needles: &[&str]) {
    let e = text(&o.stderr);
    assert_eq!(o.status.code(), Some(USER_ERROR), "stderr: {e}");
    assert!(!e.contains("panicked"), "{e}");
    for n in needles {
        assert!(e.contains(n), "expected `{n}` in: {e}");
    }
}

/// The committed synthetic measurement set.
pub fn example() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../examples/measured-bmp2-synthetic")
}

/// A fresh path under the system temporary folder for `tag` (nothing there).
pub fn temp(tag: &str) -> PathBuf {
    let p = std::env::temp_dir().join(format!("trackride-cli-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&p);
    let _ = std::fs::remove_file(&p);
    p
}

/// An edit of one file of the example set: the file name and the edit.
pub type Edit = (&'static str, Box<dyn Fn(&str) -> String>);

/// A copy of the example set in [`temp`]`(tag)` with `edits` applied.
pub fn edited_copy(tag: &str, edits: &[Edit]) -> PathBuf {
    let dir = temp(tag);
    std::fs::create_dir_all(&dir).unwrap();
    for entry in std::fs::read_dir(example()).unwrap() {
        let p = entry.unwrap().path();
        let name = p.file_name().unwrap().to_string_lossy().into_owned();
        let mut t = std::fs::read_to_string(&p).unwrap();
        for (file, edit) in edits {
            if *file == name {
                t = edit(&t);
            }
        }
        std::fs::write(dir.join(&name), t).unwrap();
    }
    dir
}

/// Remove a folder a test made (nothing when it is already gone).
pub fn cleanup(dir: &Path) {
    let _ = std::fs::remove_dir_all(dir);
}

/// A vehicle file of `per_side` identical stations a side, 0.1 m apart,
/// under a hull of `hull` (mass kg, pitch and roll inertia kg·m²) with a
/// seat of `seat` (mass kg, stiffness N/m, damping N·s/m).
pub fn stations_toml(per_side: usize, hull: (f64, f64, f64), seat: (f64, f64, f64)) -> String {
    let (m, ip, ir) = hull;
    let (ms, ks, cs) = seat;
    let mut s = format!(
        "name = \"many stations\"\n\
         [hull]\nmass_kg = {m:?}\npitch_inertia_kg_m2 = {ip:?}\nroll_inertia_kg_m2 = {ir:?}\n\
         [seat]\nmass_kg = {ms:?}\nstiffness_n_per_m = {ks:?}\ndamping_n_s_per_m = {cs:?}\nx_m = 1.9\ny_m = 0.45\n\
         [ground]\nstiffness_n_per_m = 75530.0\ndamping_n_s_per_m = 1000.0\n\
         [track_tension]\nmodel = \"parallel\"\nstiffness_n_per_m = 65672.0\n\
         [suspensions.s]\nspring.wheel_rate_n_per_m = 75530.0\n\
         damper.compression_n_s_per_m = 4732.0\ndamper.rebound_n_s_per_m = 690.93\n",
    );
    for (side, y) in [("left", 1.275), ("right", -1.275)] {
        for i in 0..per_side {
            let x = 2.45 - 0.1 * i as f64;
            s.push_str(&format!(
                "[[stations]]\nside = \"{side}\"\nx_m = {x:.3}\ny_m = {y}\nwheel_mass_kg = 145.0\nsuspension = \"s\"\n"
            ));
        }
    }
    s
}

/// The embedded BMP-II file with every `(from, to, count)` applied; each
/// `from` must occur exactly `count` times.
pub fn bmp2_edited(edits: &[(&str, &str, usize)]) -> String {
    let mut text = trackride::vehicle::BMP2_TOML.to_string();
    for &(from, to, count) in edits {
        assert_eq!(text.matches(from).count(), count, "{from:?}");
        text = text.replace(from, to);
    }
    text
}
