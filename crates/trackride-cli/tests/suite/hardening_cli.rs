//! The rules of issue #10 at the command line: nothing trackride did not
//! write is replaced or deleted; a refused run makes no folder; special and
//! oversized files are refused before they are read; every user error exits
//! with code 2 and names the option or file as the user wrote it.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::atomic::{AtomicUsize, Ordering};

const USER_ERROR: i32 = 2;

/// A fresh scratch folder under the system temporary folder, removed on drop.
struct Scratch(PathBuf);

impl Scratch {
    fn new(tag: &str) -> Self {
        static N: AtomicUsize = AtomicUsize::new(0);
        let p = std::env::temp_dir().join(format!(
            "trackride-hardening-{}-{}-{tag}",
            std::process::id(),
            N.fetch_add(1, Ordering::Relaxed)
        ));
        let _ = fs::remove_dir_all(&p);
        fs::create_dir_all(&p).unwrap();
        Self(p)
    }

    fn join(&self, rel: &str) -> PathBuf {
        self.0.join(rel)
    }

    fn arg(&self, rel: &str) -> String {
        self.join(rel).to_str().unwrap().to_string()
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = fs::remove_dir_all(&self.0);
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

#[track_caller]
fn assert_user_error(o: &Output, needle: &str) {
    let e = stderr(o);
    assert_eq!(o.status.code(), Some(USER_ERROR), "stderr: {e}");
    assert!(e.contains(needle), "stderr does not name `{needle}`: {e}");
    assert!(!e.contains("panicked"), "{e}");
}

fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// A short simulate run (seat and hull CG only) into `out`.
fn short_simulate(out: &str, extra: &[&str]) -> Output {
    let mut args = vec![
        "simulate",
        "--duration-s",
        "8",
        "--channels",
        "accel_seat,accel_hull_cg",
        "--out",
        out,
    ];
    args.extend_from_slice(extra);
    trackride(&args)
}

#[test]
fn report_force_keeps_the_users_files() {
    let s = Scratch::new("report-force");
    let out = s.join("o");
    fs::create_dir_all(out.join("tables")).unwrap();
    fs::write(out.join("tables/mydata.csv"), "x\n").unwrap();
    fs::write(out.join("notes.txt"), "mine").unwrap();
    let o = trackride(&["report", "--out", &s.arg("o"), "--force"]);
    assert!(o.status.success(), "{}", stderr(&o));
    // A second run into its own (now marked) folder, then a third.
    for _ in 0..2 {
        let o = trackride(&["report", "--out", &s.arg("o")]);
        assert!(o.status.success(), "{}", stderr(&o));
    }
    assert_eq!(
        fs::read_to_string(out.join("tables/mydata.csv")).unwrap(),
        "x\n"
    );
    assert_eq!(fs::read_to_string(out.join("notes.txt")).unwrap(), "mine");
    assert!(out.join("report.html").is_file());
}

#[test]
fn report_refuses_to_replace_a_users_file_of_the_same_name() {
    let s = Scratch::new("report-collide");
    let out = s.join("o");
    fs::create_dir_all(&out).unwrap();
    fs::write(out.join("report.html"), "my own page").unwrap();
    let o = trackride(&["report", "--out", &s.arg("o"), "--force"]);
    assert_user_error(&o, "report.html");
    assert!(stderr(&o).contains("not written by trackride"));
    assert_eq!(
        fs::read_to_string(out.join("report.html")).unwrap(),
        "my own page"
    );
}

#[cfg(unix)]
#[test]
fn report_never_writes_or_deletes_through_a_linked_tables_folder() {
    let s = Scratch::new("report-link");
    let elsewhere = s.join("elsewhere");
    fs::create_dir_all(&elsewhere).unwrap();
    fs::write(elsewhere.join("modes.csv"), "theirs").unwrap();
    fs::write(elsewhere.join("other.csv"), "theirs too").unwrap();
    let o = trackride(&["report", "--out", &s.arg("o")]);
    assert!(o.status.success(), "{}", stderr(&o));
    fs::remove_dir_all(s.join("o/tables")).unwrap();
    std::os::unix::fs::symlink(&elsewhere, s.join("o/tables")).unwrap();
    let o = trackride(&["report", "--out", &s.arg("o")]);
    assert_user_error(&o, "symbolic link");
    assert_eq!(names(&elsewhere), ["modes.csv", "other.csv"]);
    assert_eq!(
        fs::read_to_string(elsewhere.join("modes.csv")).unwrap(),
        "theirs"
    );
}

#[test]
fn report_keeps_and_reports_a_table_changed_since_it_wrote_it() {
    let s = Scratch::new("report-changed");
    let o = trackride(&["report", "--out", &s.arg("o")]);
    assert!(o.status.success(), "{}", stderr(&o));
    let table = s.join("o/tables/modes_undamped.csv");
    assert!(table.is_file());
    fs::write(&table, "edited").unwrap();
    let o = trackride(&["report", "--out", &s.arg("o")]);
    assert_user_error(&o, "changed since trackride wrote it");
    assert_eq!(fs::read_to_string(&table).unwrap(), "edited");
}

#[test]
fn simulate_rerun_removes_its_own_stale_cross_file_only() {
    let s = Scratch::new("sim-cross");
    let out = s.arg("o");
    let o = short_simulate(&out, &["--cross", "accel_hull_cg,accel_seat"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(s.join("o/cross_accel_hull_cg_accel_seat.csv").is_file());
    fs::write(s.join("o/cross_user.csv"), "mine").unwrap();
    let o = short_simulate(&out, &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    let left = names(&s.join("o"));
    assert!(
        !left.contains(&"cross_accel_hull_cg_accel_seat.csv".to_string()),
        "{left:?}"
    );
    assert!(left.contains(&"cross_user.csv".to_string()), "{left:?}");
}

#[test]
fn a_killed_runs_temporaries_are_removed_by_the_next_run() {
    let s = Scratch::new("sim-killed");
    let out = s.arg("o");
    let o = short_simulate(&out, &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    // What a run killed while writing channels.csv leaves: its temporary,
    // recorded as pending in the marker (pid 999999999 is never running).
    let tmp = ".channels.csv.trackride-tmp-999999999";
    fs::write(s.join("o").join(tmp), vec![b'1'; 1 << 16]).unwrap();
    let marker = s.join("o/.trackride-output");
    let mut record: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(&marker).unwrap()).unwrap();
    record["pending"] = serde_json::json!([{
        "file": "channels.csv", "temporary": tmp, "size": 1, "xxh3_64": "0000000000000000"
    }]);
    fs::write(&marker, record.to_string()).unwrap();
    // A user's file that merely looks like a temporary is not touched.
    fs::write(s.join("o/.notes.tmp-123"), "mine").unwrap();
    let o = short_simulate(&out, &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    let left = names(&s.join("o"));
    assert!(!left.contains(&tmp.to_string()), "{left:?}");
    assert!(left.contains(&".notes.tmp-123".to_string()), "{left:?}");
    assert!(
        left.iter().all(|n| !n.contains(".trackride-tmp-")),
        "{left:?}"
    );
}

#[test]
fn refused_runs_make_no_folder() {
    let s = Scratch::new("no-folder");
    let cases: &[(&[&str], &str)] = &[
        (&["report", "--speed-kmh", "0"], "--speed-kmh"),
        (&["simulate", "--speed-kmh", "nan"], "--speed-kmh"),
        (&["simulate", "--cross", "accel_seat"], "--cross"),
        (&["simulate", "--cross", "accel_seat,nope"], "nope"),
        (
            &[
                "simulate",
                "--channels",
                "accel_seat",
                "--cross",
                "accel_seat,pitch_rate",
            ],
            "exists but is not recorded",
        ),
        (&["simulate", "--channels", "accel_seet"], "--channels"),
        (
            &[
                "simulate",
                "--duration-s",
                "19999",
                "--max-memory-gb",
                "0.01",
            ],
            "--max-memory-gb 0.01",
        ),
        (&["simulate", "--course", "nope"], "sine-7m"),
    ];
    for (i, (args, needle)) in cases.iter().enumerate() {
        let out = s.arg(&format!("o{i}"));
        let mut a = args.to_vec();
        a.extend_from_slice(&["--out", &out]);
        let o = trackride(&a);
        assert_user_error(&o, needle);
        assert!(!Path::new(&out).exists(), "{args:?} made {out}");
    }
}

#[test]
fn memory_budget_is_checked_and_can_be_raised() {
    let s = Scratch::new("budget");
    // A streamed run holds a fixed part (64 MiB) and one channel's
    // window spectrum, whatever its duration and channel count.
    let o = trackride(&[
        "simulate",
        "--duration-s",
        "60",
        "--max-memory-gb",
        "0.01",
        "--out",
        &s.arg("b"),
    ]);
    assert_user_error(&o, "--max-memory-gb 0.01");
    let o = short_simulate(&s.arg("c"), &["--max-memory-gb", "0.1"]);
    assert!(o.status.success(), "{}", stderr(&o));
}

#[cfg(unix)]
#[test]
fn special_and_oversized_input_files_are_refused_unread() {
    let s = Scratch::new("special");
    let fifo = s.join("fifo.toml");
    let ok = Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .unwrap()
        .success();
    assert!(ok, "mkfifo");
    let big = s.join("big.toml");
    // 17 MiB, sparse: above the 16 MiB TOML limit without writing it.
    fs::File::create(&big).unwrap().set_len(17 << 20).unwrap();
    let big_csv = s.join("big.csv");
    fs::File::create(&big_csv)
        .unwrap()
        .set_len((2 << 30) + 1)
        .unwrap();
    let fifo_arg = fifo.to_str().unwrap().to_string();
    let big_arg = big.to_str().unwrap().to_string();
    let big_csv_arg = big_csv.to_str().unwrap().to_string();
    let dir_arg = s.0.to_str().unwrap().to_string();
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["vehicle", "check", "/dev/zero"], "not a regular file"),
        (vec!["vehicle", "check", &fifo_arg], "not a regular file"),
        (vec!["vehicle", "check", &dir_arg], "is a folder"),
        (vec!["vehicle", "check", &big_arg], "16.0 MiB limit"),
        (vec!["--vehicle", "/dev/zero", "modal"], "/dev/zero"),
        (vec!["course", "check", &fifo_arg], "not a regular file"),
        (
            vec!["comfort", "--signal", "/dev/zero"],
            "not a regular file",
        ),
        (vec!["comfort", "--signal", &big_csv_arg], "2.0 GiB limit"),
        (vec!["loads", "--strain", &fifo_arg], "not a regular file"),
    ];
    for (args, needle) in cases {
        let t = std::time::Instant::now();
        let o = trackride(&args);
        assert_user_error(&o, needle);
        // Refused before reading: a FIFO with no writer would block forever.
        assert!(t.elapsed().as_secs() < 30, "{args:?}");
    }
}

#[test]
fn invalid_utf8_names_the_line_and_column() {
    let s = Scratch::new("utf8");
    let mut bytes = trackride::vehicle::BMP2_TOML.as_bytes().to_vec();
    let line3 = bytes
        .iter()
        .enumerate()
        .filter(|(_, b)| **b == b'\n')
        .nth(1)
        .unwrap()
        .0;
    bytes.splice(line3 + 1..line3 + 1, [b'#', b' ', 0xff, b'\n']);
    fs::write(s.join("v.toml"), &bytes).unwrap();
    let o = trackride(&["vehicle", "check", &s.arg("v.toml")]);
    assert_user_error(&o, "v.toml:3:3");
    assert!(stderr(&o).contains("UTF-8"));
}

/// One case per class of user error: exit 2 and a message naming the
/// option (or file, or name) as the user wrote it.
#[test]
fn every_user_error_class_exits_2_naming_the_option() {
    let cases: &[(&[&str], &str)] = &[
        // Numeric option values: zero, negative, NaN, infinite, not a number.
        (
            &["simulate", "--speed-kmh", "0", "--out", "x"],
            "--speed-kmh",
        ),
        (
            &["simulate", "--speed-kmh", "-15", "--out", "x"],
            "must be positive",
        ),
        (
            &["simulate", "--duration-s", "inf", "--out", "x"],
            "--duration-s",
        ),
        (&["simulate", "--dt-s", "NaN", "--out", "x"], "--dt-s"),
        (&["simulate", "--dt-s", "0.5", "--out", "x"], "too coarse"),
        (&["simulate", "--rtol", "0", "--out", "x"], "--rtol"),
        (&["simulate", "--atol", "-1", "--out", "x"], "--atol"),
        (&["simulate", "--h-max-s", "abc", "--out", "x"], "--h-max-s"),
        (&["report", "--speed-kmh", "-1"], "--speed-kmh"),
        (
            &["frf", "--to", "accel_seat", "--points", "100000000"],
            "--points",
        ),
        (
            &["frf", "--to", "accel_seat", "--fmin-hz", "0"],
            "--fmin-hz",
        ),
        (
            &[
                "frf",
                "--to",
                "accel_seat",
                "--fmin-hz",
                "20",
                "--fmax-hz",
                "10",
            ],
            "--fmin-hz",
        ),
        (&["frf", "--to", "accel_seet"], "accel_seet"),
        (
            &["frf", "--to", "accel_seat", "--input", "L9"],
            "--input L9",
        ),
        (
            &[
                "frf",
                "--to",
                "accel_seat",
                "--from",
                "road_L3",
                "--input",
                "L1",
            ],
            "--from road_L3",
        ),
        (&["comfort", "--limit-w", "0"], "--limit-w"),
        (&["comfort", "--speed-kmh", "-3"], "--speed-kmh"),
        (&["loads", "--calibrate", "abc"], "--calibrate"),
        (&["loads", "--calibrate", "1@x"], "--calibrate"),
        (&["loads", "--calibrate", "-5@48"], "--calibrate"),
        (&["ride-limit", "--length-m", "1e12"], "--length-m"),
        (
            &["ride-limit", "--min-kmh", "50", "--max-kmh", "10"],
            "--min-kmh",
        ),
        (
            &["simulate", "--speed-kmh", "-inf", "--out", "x"],
            "--speed-kmh",
        ),
        (
            &["simulate", "--speed-kmh", "1e-320", "--out", "x"],
            "--speed-kmh",
        ),
        (&["report", "--speed-kmh", "0.0001"], "--speed-kmh"),
        (
            &["frf", "--to", "accel_seat", "--fmin-hz", "1e-300"],
            "--fmin-hz",
        ),
        (
            &["frf", "--to", "accel_seat", "--speed-kmh", "1e-320"],
            "--speed-kmh",
        ),
        (
            &["ride-limit", "--classes", "F", "--length-m", "1e5"],
            "--length-m",
        ),
        (&["ride-limit", "--plot", "/nonexistent/x.svg"], "--plot"),
        (
            &[
                "simulate",
                "--duration-s",
                "5",
                "--cross",
                "lift_off_L1,accel_seat",
                "--out",
                "x",
            ],
            "constant",
        ),
        (
            &["simulate", "--duration-s", "0.001", "--out", "x"],
            "--duration-s",
        ),
        // Unknown names.
        (&["course", "show", "nope"], "nope"),
        (&["simulate", "--course", "", "--out", "x"], "empty"),
        (
            &["simulate", "--channels", "nope", "--out", "x"],
            "--channels",
        ),
        // Files.
        (
            &["vehicle", "check", "/nonexistent/v.toml"],
            "/nonexistent/v.toml",
        ),
        (
            &["--vehicle", "/nonexistent/v.toml", "static"],
            "/nonexistent/v.toml",
        ),
        (&["compare", "--measured", "/nonexistent"], "/nonexistent"),
        (
            &["--vehicle", "v.toml", "compare", "--measured", "x"],
            "--vehicle",
        ),
    ];
    for (args, needle) in cases {
        let o = trackride(args);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(USER_ERROR), "{args:?}: {e}");
        assert!(e.contains(needle), "{args:?} does not name `{needle}`: {e}");
        assert!(!e.contains("panicked"), "{args:?}: {e}");
        assert!(o.stdout.is_empty(), "{args:?} printed to stdout");
        assert!(!Path::new("x").exists(), "{args:?} made ./x");
    }
}

/// SplitMix64, for reproducible mutations without a dependency.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
}

/// Whether printed output carries a non-finite number.
fn has_non_finite(text: &str) -> bool {
    text.split(|c: char| c.is_whitespace() || ",:[](){}\"".contains(c))
        .any(|w| {
            let w = w.trim_start_matches(['+', '-']);
            w.eq_ignore_ascii_case("nan") || w.eq_ignore_ascii_case("inf") || w == "∞"
        })
}

/// The binary on mutated vehicle files: exit 0 with finite output, or exit
/// 2 with a message naming the file; never a panic or another code.
#[test]
fn mutated_vehicle_files_exit_0_with_finite_output_or_2() {
    let s = Scratch::new("mutants");
    let base = trackride::vehicle::BMP2_TOML;
    // The numeric tokens of the file (bare numbers and `value = N`).
    let numbers: Vec<(usize, usize)> = {
        let b = base.as_bytes();
        let mut v = Vec::new();
        let mut i = 0;
        while i < b.len() {
            if b[i] == b'=' {
                let mut j = i + 1;
                while j < b.len() && b[j] == b' ' {
                    j += 1;
                }
                let k0 = j;
                while j < b.len() && (b[j].is_ascii_digit() || b".-+e".contains(&b[j])) {
                    j += 1;
                }
                if j > k0 && b[k0..j].iter().any(u8::is_ascii_digit) {
                    v.push((k0, j));
                }
                i = j;
            } else {
                i += 1;
            }
        }
        v
    };
    assert!(numbers.len() > 50, "{}", numbers.len());
    const SUBSTITUTES: &[&str] = &[
        "0",
        "-1",
        "1e-300",
        "1e300",
        "nan",
        "inf",
        "1e9",
        "1e-9",
        "-0",
        "0.001",
        "1000000",
        "99999999999999999999999",
    ];
    let mut rng = Rng(20261215);
    for case in 0..150 {
        let mut text = base.to_string();
        // Replace one to three numbers, from the back so spans stay valid.
        let mut picks: Vec<(usize, usize)> = (0..1 + rng.below(3))
            .map(|_| numbers[rng.below(numbers.len())])
            .collect();
        picks.sort();
        picks.dedup();
        for (a, b) in picks.into_iter().rev() {
            text.replace_range(a..b, SUBSTITUTES[rng.below(SUBSTITUTES.len())]);
        }
        let f = s.join(&format!("m{case}.toml"));
        fs::write(&f, &text).unwrap();
        let fa = f.to_str().unwrap();
        for cmd in ["static", "modal", "params"] {
            let o = trackride(&["--vehicle", fa, cmd]);
            let (out, err) = (String::from_utf8_lossy(&o.stdout), stderr(&o));
            match o.status.code() {
                Some(0) => assert!(
                    !has_non_finite(&out),
                    "case {case} {cmd}: non-finite output\n{out}\nfile:\n{text}"
                ),
                Some(2) => assert!(err.contains(fa), "case {case} {cmd}: {err}"),
                c => panic!("case {case} {cmd}: exit {c:?}: {err}\nfile:\n{text}"),
            }
            assert!(!err.contains("panicked"), "case {case} {cmd}: {err}");
        }
    }
}

#[test]
fn a_marker_that_is_not_trackrides_is_the_users_file() {
    let s = Scratch::new("fake-marker");
    let out = s.join("o");
    fs::create_dir_all(&out).unwrap();
    fs::write(out.join("notes.txt"), "mine").unwrap();
    fs::write(out.join(".trackride-output"), "my own text").unwrap();
    for extra in [&[][..], &["--force"][..]] {
        let o = short_simulate(&s.arg("o"), extra);
        assert_user_error(&o, ".trackride-output");
    }
    assert_eq!(
        fs::read_to_string(out.join(".trackride-output")).unwrap(),
        "my own text"
    );
    assert_eq!(names(&out), [".trackride-output", "notes.txt"]);
}

#[cfg(unix)]
#[test]
fn an_out_folder_that_is_a_link_is_refused() {
    let s = Scratch::new("out-link");
    fs::create_dir_all(s.join("real")).unwrap();
    std::os::unix::fs::symlink(s.join("real"), s.join("link")).unwrap();
    for extra in [&[][..], &["--force"][..]] {
        let o = short_simulate(&s.arg("link"), extra);
        assert_user_error(&o, "symbolic link");
    }
    assert!(names(&s.join("real")).is_empty());
}

#[test]
fn a_run_that_fails_after_making_its_folder_removes_it() {
    let s = Scratch::new("late-failure");
    // The window error comes from the run itself, after the folder is made.
    let o = trackride(&["simulate", "--duration-s", "0.001", "--out", &s.arg("o")]);
    assert_eq!(o.status.code(), Some(USER_ERROR), "{}", stderr(&o));
    assert!(!s.join("o").exists(), "left {:?}", s.join("o"));
}
