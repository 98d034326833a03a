//! README's examples are run: every ```text block that starts with
//! `$ trackride …` is executed in a scratch folder (with the files it names
//! made by the fixtures below), and every line the README shows, except
//! `...`, must appear in the real output, in order. A README example that
//! drifts from the tool fails here; one that needs a file this test cannot
//! make fails too, so the fixtures are kept complete. Every `trackride …`
//! line of a ```sh block (the examples shown without output) must run and
//! exit 0 as well.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// One example: the command line and the lines shown under it.
struct Example {
    line: usize,
    args: Vec<String>,
    shown: Vec<String>,
}

fn examples(readme: &str) -> Vec<Example> {
    let mut out: Vec<Example> = Vec::new();
    let mut in_block = false;
    let mut in_text = false;
    // The example being read: only within the block of its `$` line.
    let mut current: Option<usize> = None;
    for (i, raw) in readme.lines().enumerate() {
        let line = raw.trim_end();
        if line.starts_with("```") {
            in_text = !in_block && line == "```text";
            in_block = !in_block;
            current = None;
            continue;
        }
        if !in_text {
            continue;
        }
        let cmd = line
            .strip_prefix("$ trackride ")
            .or_else(|| line.strip_prefix("$ cargo run --release -- "));
        if let Some(cmd) = cmd {
            out.push(Example {
                line: i + 1,
                args: cmd.split_whitespace().map(str::to_string).collect(),
                shown: Vec::new(),
            });
            current = Some(out.len() - 1);
        } else if let Some(k) = current {
            out[k].shown.push(line.to_string());
        }
    }
    out
}

/// `time [s],a_z [m/s^2]` rows of a 1 Hz sine at 1 kHz; `step(k)` is the
/// time of sample k.
fn record_csv(n: usize, step: impl Fn(usize) -> f64) -> String {
    let mut s = String::from("time [s],a_z [m/s^2]\n");
    for k in 0..n {
        let t = step(k);
        s.push_str(&format!("{t},{}\n", (std::f64::consts::TAU * t).sin()));
    }
    s
}

fn copy_set(dir: &Path, name: &str) -> PathBuf {
    let src = repo().join("examples/measured-bmp2-synthetic");
    let d = dir.join(name);
    fs::create_dir_all(&d).unwrap();
    for e in fs::read_dir(&src).unwrap() {
        let e = e.unwrap();
        fs::copy(e.path(), d.join(e.file_name())).unwrap();
    }
    d
}

/// Make the files an example names; false if it names one this test does
/// not know.
fn fixtures(dir: &Path, args: &[String]) -> bool {
    let bin = env!("CARGO_BIN_EXE_trackride");
    for a in args {
        match a.as_str() {
            "vehicles/bmp2.toml" | "vehicles/bmp2-hydropneumatic.toml" => {
                fs::create_dir_all(dir.join("vehicles")).unwrap();
                fs::copy(repo().join(a), dir.join(a)).unwrap();
            }
            "examples/calibrate-table4.toml" => {
                fs::create_dir_all(dir.join("examples")).unwrap();
                fs::copy(repo().join(a), dir.join(a)).unwrap();
            }
            "examples/studies/front-dampers.toml" => {
                fs::create_dir_all(dir.join("examples/studies")).unwrap();
                fs::copy(repo().join(a), dir.join(a)).unwrap();
            }
            "examples/measured-bmp2-synthetic" => {
                fs::create_dir_all(dir.join("examples")).unwrap();
                copy_set(&dir.join("examples"), "measured-bmp2-synthetic");
            }
            "bad.toml" => {
                let t = trackride::vehicle::BMP2_TOML
                    .replace("mass_kg = { value = 10250,", "mass_kg = { value = -10250,");
                fs::write(dir.join(a), t).unwrap();
            }
            "out/iso/channels.csv" => {
                // As README says it was made.
                let o = Command::new(bin)
                    .current_dir(dir)
                    .args([
                        "simulate",
                        "--course",
                        "iso-d",
                        "--speed-kmh",
                        "20",
                        "--duration-s",
                        "30",
                        "--out",
                        "out/iso",
                    ])
                    .output()
                    .unwrap();
                assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
            }
            "gap.csv" => {
                // 3001 samples at 1 kHz with one step of 2 ms after sample 1499.
                let t = record_csv(3001, |k| {
                    if k < 1500 {
                        k as f64 / 1000.0
                    } else {
                        (k + 1) as f64 / 1000.0
                    }
                });
                fs::write(dir.join(a), t).unwrap();
            }
            "short.csv" => {
                fs::write(dir.join(a), record_csv(500, |k| k as f64 / 1000.0)).unwrap();
            }
            "bad-unit" => {
                let d = copy_set(dir, a);
                let m = fs::read_to_string(d.join("manifest.toml")).unwrap();
                let m = m.replacen("unit = \"g\"", "unit = \"deg/s\"", 1);
                fs::write(d.join("manifest.toml"), m).unwrap();
            }
            "jittered" => {
                // The sample at 0.295 s moved to 0.2965 s.
                let d = copy_set(dir, a);
                let p = d.join("accelerations.csv");
                let t = fs::read_to_string(&p).unwrap();
                let t = t.replacen("\n0.295,", "\n0.2965,", 1);
                fs::write(&p, t).unwrap();
            }
            s if s.contains(".csv")
                || s.contains(".toml")
                || (s.contains('/') && !s.starts_with("out/")) =>
            {
                return false;
            }
            _ => {}
        }
    }
    true
}

/// A line with trailing blanks dropped and a wall time at its end
/// (`… (0.68 s)`) replaced by a placeholder: times vary between runs.
fn normalize(line: &str) -> String {
    let line = line.trim_end();
    if let Some(open) = line.rfind('(')
        && let Some(num) = line[open + 1..].strip_suffix(" s)")
        && num.parse::<f64>().is_ok()
    {
        return format!("{}(TIME s)", &line[..open]);
    }
    line.to_string()
}

#[test]
fn readme_examples_match_the_tool() {
    let readme = fs::read_to_string(repo().join("README.md")).unwrap();
    let list = examples(&readme);
    assert!(list.len() >= 8, "found only {} examples", list.len());
    let mut failures = Vec::new();
    for (n, ex) in list.iter().enumerate() {
        let dir = std::env::temp_dir().join(format!("trackride-readme-{}-{n}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).unwrap();
        if !fixtures(&dir, &ex.args) {
            failures.push(format!(
                "README.md:{}: `trackride {}` names a file this test cannot make: add a fixture",
                ex.line,
                ex.args.join(" ")
            ));
            continue;
        }
        let o = Command::new(env!("CARGO_BIN_EXE_trackride"))
            .current_dir(&dir)
            .args(&ex.args)
            .output()
            .unwrap();
        let mut actual = String::from_utf8_lossy(&o.stdout).into_owned();
        actual.push_str(&String::from_utf8_lossy(&o.stderr));
        let actual: Vec<String> = actual.lines().map(normalize).collect();
        let wants_error = ex.shown.first().is_some_and(|l| l.starts_with("error:"));
        let code = o.status.code();
        if code != Some(if wants_error { 2 } else { 0 }) {
            failures.push(format!(
                "README.md:{}: `trackride {}` exited {code:?}:\n{}",
                ex.line,
                ex.args.join(" "),
                actual.join("\n")
            ));
        }
        // Every shown line, in order.
        let mut at = 0;
        for want in ex.shown.iter().filter(|l| *l != "..." && !l.is_empty()) {
            let want = normalize(want);
            match actual[at..].iter().position(|l| *l == want) {
                Some(k) => at += k + 1,
                None => {
                    failures.push(format!(
                        "README.md:{}: `trackride {}`: the line\n  {want}\nis not in the output (in order):\n{}",
                        ex.line,
                        ex.args.join(" "),
                        actual.join("\n")
                    ));
                    break;
                }
            }
        }
        let _ = fs::remove_dir_all(&dir);
    }
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

/// The `trackride …` lines of README's ```sh blocks (a trailing `# comment`
/// dropped), except synopses with `[optional]` or `a|b` parts: the line
/// number and the arguments.
fn shell_lines(readme: &str) -> Vec<(usize, Vec<String>)> {
    let mut out = Vec::new();
    let mut in_sh = false;
    for (i, raw) in readme.lines().enumerate() {
        let line = raw.trim();
        if line.starts_with("```") {
            in_sh = !in_sh && line == "```sh";
            continue;
        }
        if !in_sh {
            continue;
        }
        let Some(cmd) = line.strip_prefix("trackride ") else {
            continue;
        };
        let cmd = cmd.split(" #").next().unwrap_or(cmd).trim();
        if cmd.contains('[') || cmd.contains('|') {
            continue;
        }
        out.push((i + 1, cmd.split_whitespace().map(str::to_string).collect()));
    }
    out
}

#[test]
fn readme_shell_lines_run() {
    let readme = fs::read_to_string(repo().join("README.md")).unwrap();
    let lines = shell_lines(&readme);
    assert!(lines.len() >= 10, "found only {} shell lines", lines.len());
    // Two at a time: the longest (a nonlinear ride-limit search) need not
    // hold up the rest.
    let failures = std::sync::Mutex::new(Vec::new());
    let next = std::sync::atomic::AtomicUsize::new(0);
    std::thread::scope(|s| {
        for _ in 0..2 {
            s.spawn(|| {
                loop {
                    let n = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                    let Some((line, args)) = lines.get(n) else {
                        break;
                    };
                    let dir = std::env::temp_dir()
                        .join(format!("trackride-readme-sh-{}-{n}", std::process::id()));
                    let _ = fs::remove_dir_all(&dir);
                    fs::create_dir_all(&dir).unwrap();
                    let problem = if !fixtures(&dir, args) {
                        Some("names a file this test cannot make: add a fixture".to_string())
                    } else {
                        let o = Command::new(env!("CARGO_BIN_EXE_trackride"))
                            .current_dir(&dir)
                            .args(args)
                            .output()
                            .unwrap();
                        (!o.status.success()).then(|| {
                            format!(
                                "exited {:?}: {}",
                                o.status.code(),
                                String::from_utf8_lossy(&o.stderr)
                            )
                        })
                    };
                    if let Some(p) = problem {
                        failures.lock().unwrap().push(format!(
                            "README.md:{line}: `trackride {}` {p}",
                            args.join(" ")
                        ));
                    }
                    let _ = fs::remove_dir_all(&dir);
                }
            });
        }
    });
    let failures = failures.into_inner().unwrap();
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}
