//! Mutation property tests of every parser: random byte flips, deletions,
//! duplications, token swaps and hostile tokens (NaN, inf, 1e999, dates,
//! huge integers, brackets) applied to the shipped files. A mutated file
//! must either be refused with an `InputError` or give a vehicle, course or
//! measurement set whose numbers are all finite; it must never panic.

use std::path::{Path, PathBuf};

use proptest::prelude::*;
use trackride::measured::manifest;
use trackride::terrain::Course;
use trackride::{Model, Vehicle, modal, statics};

const HOSTILE: &[&str] = &[
    "nan",
    "inf",
    "-inf",
    "1e999",
    "-1e308",
    "1e-300",
    "0",
    "-0",
    "-1",
    "99999999999999999999999",
    "1979-05-27",
    "07:32:00",
    "\"\"",
    "\"x\"",
    "[",
    "]",
    "{",
    "}",
    "=",
    ",",
    "\n",
    "[[stations]]",
    "true",
    "#",
    "\u{feff}",
    "\u{0}",
];

/// One edit of a file.
#[derive(Clone, Debug)]
enum Edit {
    /// Replace the byte at (fraction of the length) with this byte.
    Flip(f64, u8),
    /// Delete `len` bytes from the position.
    Delete(f64, usize),
    /// Repeat `len` bytes at the position.
    Duplicate(f64, usize),
    /// Swap two whitespace-separated tokens.
    SwapTokens(f64, f64),
    /// Insert a hostile token at the position.
    Insert(f64, usize),
    /// Replace the token at the position by a hostile token.
    ReplaceToken(f64, usize),
}

fn edit() -> impl Strategy<Value = Edit> {
    let at = 0.0..1.0f64;
    prop_oneof![
        (at.clone(), any::<u8>()).prop_map(|(p, b)| Edit::Flip(p, b)),
        (at.clone(), 1..40usize).prop_map(|(p, n)| Edit::Delete(p, n)),
        (at.clone(), 1..200usize).prop_map(|(p, n)| Edit::Duplicate(p, n)),
        (at.clone(), at.clone()).prop_map(|(a, b)| Edit::SwapTokens(a, b)),
        (at.clone(), 0..HOSTILE.len()).prop_map(|(p, k)| Edit::Insert(p, k)),
        (at, 0..HOSTILE.len()).prop_map(|(p, k)| Edit::ReplaceToken(p, k)),
    ]
}

/// Token spans: maximal runs of bytes that are not whitespace or `=,[]{}`.
fn tokens(b: &[u8]) -> Vec<(usize, usize)> {
    let sep = |c: u8| c.is_ascii_whitespace() || b"=,[]{}".contains(&c);
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        if sep(b[i]) {
            i += 1;
            continue;
        }
        let s = i;
        while i < b.len() && !sep(b[i]) {
            i += 1;
        }
        out.push((s, i));
    }
    out
}

fn apply(mut b: Vec<u8>, edits: &[Edit]) -> Vec<u8> {
    for e in edits {
        if b.is_empty() {
            break;
        }
        let pos = |p: f64, len: usize| ((p * len as f64) as usize).min(len.saturating_sub(1));
        match *e {
            Edit::Flip(p, byte) => {
                let i = pos(p, b.len());
                b[i] = byte;
            }
            Edit::Delete(p, n) => {
                let i = pos(p, b.len());
                let j = (i + n).min(b.len());
                b.drain(i..j);
            }
            Edit::Duplicate(p, n) => {
                let i = pos(p, b.len());
                let j = (i + n).min(b.len());
                let piece = b[i..j].to_vec();
                b.splice(i..i, piece);
            }
            Edit::SwapTokens(p, q) => {
                let t = tokens(&b);
                if t.len() >= 2 {
                    let (mut x, mut y) = (t[pos(p, t.len())], t[pos(q, t.len())]);
                    if x.0 > y.0 {
                        std::mem::swap(&mut x, &mut y);
                    }
                    if x.1 <= y.0 {
                        let (a, m, c) = (
                            b[x.0..x.1].to_vec(),
                            b[x.1..y.0].to_vec(),
                            b[y.0..y.1].to_vec(),
                        );
                        let mut swapped = c;
                        swapped.extend_from_slice(&m);
                        swapped.extend_from_slice(&a);
                        b.splice(x.0..y.1, swapped);
                    }
                }
            }
            Edit::Insert(p, k) => {
                let i = pos(p, b.len());
                b.splice(i..i, HOSTILE[k].bytes());
            }
            Edit::ReplaceToken(p, k) => {
                let t = tokens(&b);
                if !t.is_empty() {
                    let (s, e) = t[pos(p, t.len())];
                    b.splice(s..e, HOSTILE[k].bytes());
                }
            }
        }
    }
    b
}

fn repo(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(rel)
}

fn all_finite(xs: impl IntoIterator<Item = f64>) -> bool {
    xs.into_iter().all(f64::is_finite)
}

/// A parsed vehicle: its model, modes and statics carry finite numbers
/// (or the analysis refuses the model with an error).
fn check_vehicle(v: &Vehicle) {
    let m = Model::from_vehicle(v);
    for mat in [&m.M, &m.C, &m.K, &m.K_r, &m.C_r] {
        assert!(mat.max_abs().is_finite(), "non-finite matrix for {v:?}");
    }
    assert!(all_finite(m.mass_diag.iter().copied()));
    if let Ok(modes) = modal::undamped(&m) {
        for md in &modes {
            assert!(
                md.frequency_hz.is_finite() && md.frequency_hz >= 0.0,
                "mode {} at {} Hz",
                md.name,
                md.frequency_hz
            );
        }
    }
    if let Ok(s) = statics::solve(v, &m) {
        assert!(all_finite(s.q.iter().copied()), "static q {:?}", s.q);
        assert!(all_finite(s.stations.iter().map(|st| st.wheel_load_n)));
    }
}

fn check_course(c: &Course) {
    assert!(c.length_m.is_finite() && c.run_in_m.is_finite());
    let n = 64;
    for k in 0..=n {
        let s = -c.run_in_m + (c.run_in_m + c.length_m) * k as f64 / n as f64;
        for right in [false, true] {
            let h = c.height(right, s);
            assert!(h.is_finite(), "{}: height {h} at {s} m", c.name);
        }
    }
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 1500, ..ProptestConfig::default() })]

    #[test]
    fn mutated_vehicle_files_never_panic(edits in prop::collection::vec(edit(), 1..6)) {
        let b = apply(trackride::vehicle::BMP2_TOML.as_bytes().to_vec(), &edits);
        if let Ok(v) = Vehicle::from_toml_str(&text(&b), "mutated.toml") {
            check_vehicle(&v);
        }
    }

    #[test]
    fn mutated_course_files_never_panic(
        which in 0..3usize,
        edits in prop::collection::vec(edit(), 1..6),
    ) {
        let name = ["sine-7m", "apg-bumps", "iso-d"][which];
        let orig = std::fs::read(repo(&format!("courses/{name}.toml"))).unwrap();
        let b = apply(orig, &edits);
        if let Ok(c) = Course::from_toml_str(&text(&b), "mutated.toml", None) {
            check_course(&c);
        }
    }
}

/// A profile course beside its CSV in a scratch folder.
fn profile_dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("trackride-mutation-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

const PROFILE_CSV: &str =
    "distance_m,left_m,right_m\n0,0,0\n1,0.01,0.02\n2.5,-0.03,0.01\n4,0.02,-0.01\n6,0,0\n";
const PROFILE_TOML: &str = "name = \"p\"\nlength_m = 6\n[profile]\nfile = \"p.csv\"\n";

proptest! {
    #![proptest_config(ProptestConfig { cases: 600, ..ProptestConfig::default() })]

    #[test]
    fn mutated_profile_csv_never_panics(edits in prop::collection::vec(edit(), 1..5)) {
        let d = profile_dir("profile");
        let b = apply(PROFILE_CSV.as_bytes().to_vec(), &edits);
        std::fs::write(d.join("p.csv"), &b).unwrap();
        if let Ok(c) = Course::from_toml_str(PROFILE_TOML, "p.toml", Some(&d)) {
            check_course(&c);
        }
    }
}

/// The synthetic measurement set copied into a scratch folder, one file
/// replaced by `mutated`.
fn measured_copy(tag: &str, replace: &str, mutated: &[u8]) -> PathBuf {
    let src = repo("examples/measured-bmp2-synthetic");
    let d = std::env::temp_dir().join(format!("trackride-mutation-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    for f in ["manifest.toml", "accelerations.csv", "gyro_strain.csv"] {
        if f == replace {
            std::fs::write(d.join(f), mutated).unwrap();
        } else {
            std::fs::copy(src.join(f), d.join(f)).unwrap();
        }
    }
    d
}

fn check_set(set: &manifest::MeasurementSet) {
    assert!(set.speed_kmh.is_finite() && set.dt_s.is_finite());
    for r in &set.records {
        assert!(all_finite(r.time_s.iter().copied()), "{}", r.name);
        assert!(all_finite(r.values.iter().copied()), "{}", r.name);
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 150, ..ProptestConfig::default() })]

    #[test]
    fn mutated_manifests_never_panic(edits in prop::collection::vec(edit(), 1..5)) {
        let orig = std::fs::read(repo("examples/measured-bmp2-synthetic/manifest.toml")).unwrap();
        let d = measured_copy("manifest", "manifest.toml", &apply(orig, &edits));
        if let Ok(set) = manifest::load(&d) {
            check_set(&set);
        }
    }

    #[test]
    fn mutated_record_csv_never_panics(
        which in 0..2usize,
        edits in prop::collection::vec(edit(), 1..5),
    ) {
        let f = ["accelerations.csv", "gyro_strain.csv"][which];
        // The head of the file, where the header and first rows are.
        let mut orig = std::fs::read(repo(&format!("examples/measured-bmp2-synthetic/{f}"))).unwrap();
        let head: Vec<u8> = orig.drain(..4000.min(orig.len())).collect();
        let mut b = apply(head, &edits);
        b.extend_from_slice(&orig);
        let d = measured_copy("record", f, &b);
        if let Ok(set) = manifest::load(&d) {
            check_set(&set);
        }
    }
}
