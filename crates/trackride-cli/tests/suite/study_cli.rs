//! `trackride study`: the files it writes, the Pareto set against a
//! brute-force filter of variants.csv, the same results with 1 and 2 jobs,
//! resume after a kill, and bad study files (exit 2 with file, line, field).

use crate::common;

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use common::{assert_user_error, run, temp, text};

const EXAMPLE: &str = include_str!("../../../../examples/studies/front-dampers.toml");

/// The example study, smaller: `samples` variants, 8 s on the class D road.
fn small(samples: usize) -> String {
    EXAMPLE
        .replace("samples = 200", &format!("samples = {samples}"))
        .replace("duration_s = 60", "duration_s = 8")
}

/// `text` written as `study.toml` in a fresh folder for `tag`.
fn study_file(tag: &str, text: &str) -> (PathBuf, PathBuf) {
    let dir = temp(tag);
    std::fs::create_dir_all(&dir).unwrap();
    let f = dir.join("study.toml");
    std::fs::write(&f, text).unwrap();
    (dir, f)
}

fn study(file: &Path, out: &Path, extra: &[&str]) -> std::process::Output {
    let mut args = vec![
        "study",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    run(&args)
}

/// Rows of a CSV file as fields (header first).
fn rows(path: &Path) -> Vec<Vec<String>> {
    let mut r = csv::ReaderBuilder::new()
        .has_headers(false)
        .from_path(path)
        .unwrap();
    r.records()
        .map(|rec| rec.unwrap().iter().map(String::from).collect())
        .collect()
}

#[test]
fn a_study_writes_its_files_and_its_pareto_set_is_the_non_dominated_feasible_set() {
    let (dir, f) = study_file("study-files", &small(8));
    let out = dir.join("out");
    let o = study(&f, &out, &["--json"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let j: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    for key in [
        "name",
        "variants",
        "evaluated",
        "failed",
        "feasible",
        "pareto",
        "best",
        "sensitivity",
        "elapsed_s",
    ] {
        assert!(j.get(key).is_some(), "--json lacks {key}: {j}");
    }
    assert_eq!(j["variants"], 8);
    assert_eq!(j["evaluated"], 8);
    for name in [
        "variants.csv",
        "pareto.csv",
        "sensitivity.csv",
        "summary.json",
        "study.html",
    ] {
        assert!(out.join(name).is_file(), "{name} missing");
    }
    let table = rows(&out.join("variants.csv"));
    let header = &table[0];
    assert_eq!(header[0], "id");
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let (a, b, feas) = (col("seat_aw"), col("front_load"), col("feasible"));
    let body = &table[1..];
    assert_eq!(body.len(), 8);
    // Brute force: a feasible row that no other feasible row dominates.
    let pt = |r: &Vec<String>| (r[a].parse::<f64>().unwrap(), r[b].parse::<f64>().unwrap());
    let feasible: Vec<&Vec<String>> = body.iter().filter(|r| r[feas] == "true").collect();
    let mut brute: Vec<usize> = feasible
        .iter()
        .filter(|r| {
            let (x, y) = pt(r);
            !feasible.iter().any(|s| {
                let (u, v) = pt(s);
                u <= x && v <= y && (u < x || v < y)
            })
        })
        .map(|r| r[0].parse().unwrap())
        .collect();
    brute.sort_unstable();
    let pareto: Vec<usize> = rows(&out.join("pareto.csv"))[1..]
        .iter()
        .map(|r| r[0].parse().unwrap())
        .collect();
    assert_eq!(pareto, brute);
    let listed: Vec<usize> = j["pareto"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_u64().unwrap() as usize)
        .collect();
    assert_eq!(listed, brute);
    // The recommended vehicle is a valid vehicle file with the study's provenance.
    let best = std::fs::read_to_string(out.join("best.toml")).unwrap();
    assert!(
        best.contains("study front dampers vs wheel rate, variant"),
        "{best}"
    );
    let check = run(&["vehicle", "check", out.join("best.toml").to_str().unwrap()]);
    assert!(check.status.success(), "{}", text(&check.stderr));
    // The recommended row equals standalone `simulate` and `modal` runs of
    // best.toml.
    let rec = j["recommended"].as_u64().unwrap() as usize;
    let row = body.iter().find(|r| r[0] == rec.to_string()).unwrap();
    let best_path = out.join("best.toml");
    let sim = run(&[
        "--vehicle",
        best_path.to_str().unwrap(),
        "simulate",
        "--course",
        "apg-bumps",
        "--speed-kmh",
        "15",
        "--channels",
        "susp_force_L1",
        "--out",
        dir.join("sim").to_str().unwrap(),
        "--json",
    ]);
    assert!(sim.status.success(), "{}", text(&sim.stderr));
    let sj: serde_json::Value = serde_json::from_slice(&sim.stdout).unwrap();
    let max_abs = sj["metrics"][0]["max_abs"].as_f64().unwrap();
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs();
    let front: f64 = row[b].parse().unwrap();
    assert!(close(front, max_abs), "{front} vs simulate {max_abs}");
    let modal = run(&["--vehicle", best_path.to_str().unwrap(), "modal", "--json"]);
    assert!(modal.status.success(), "{}", text(&modal.stderr));
    let mj: serde_json::Value = serde_json::from_slice(&modal.stdout).unwrap();
    let pitch = mj["undamped"]
        .as_array()
        .unwrap()
        .iter()
        .find(|m| m["name"] == "hull pitch")
        .unwrap()["frequency_hz"]
        .as_f64()
        .unwrap();
    let freq: f64 = row[col("pitch_freq")].parse().unwrap();
    assert!(close(freq, pitch), "{freq} vs modal {pitch}");
    // A rerun into the same folder replaces trackride's own files.
    let again = study(&f, &out, &[]);
    assert!(again.status.success(), "{}", text(&again.stderr));
    assert_eq!(rows(&out.join("variants.csv")), table);
}

#[test]
fn one_and_two_jobs_give_the_same_table() {
    let (dir, f) = study_file("study-jobs", &small(6));
    let o1 = study(&f, &dir.join("one"), &["--jobs", "1"]);
    let o2 = study(&f, &dir.join("two"), &["--jobs", "2"]);
    assert!(
        o1.status.success() && o2.status.success(),
        "{}",
        text(&o1.stderr)
    );
    let read = |d: &str| std::fs::read(dir.join(d).join("variants.csv")).unwrap();
    assert_eq!(read("one"), read("two"));
}

/// Rows of the journal (without the header) as it stands.
fn journal_rows(out: &Path) -> usize {
    std::fs::read_to_string(out.join("variants.csv"))
        .map(|t| t.lines().count().saturating_sub(1))
        .unwrap_or(0)
}

#[test]
fn a_killed_study_resumes_to_the_same_table() {
    let n = 24;
    let (dir, f) = study_file("study-resume", &small(n));
    let whole = dir.join("whole");
    let o = study(&f, &whole, &["--jobs", "2"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let cut = dir.join("cut");
    let mut child = Command::new(env!("CARGO_BIN_EXE_trackride"))
        .args([
            "study",
            f.to_str().unwrap(),
            "--out",
            cut.to_str().unwrap(),
            "--jobs",
            "1",
        ])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let t0 = Instant::now();
    while journal_rows(&cut) < 3 && t0.elapsed() < Duration::from_secs(120) {
        std::thread::sleep(Duration::from_millis(5));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    let kept = journal_rows(&cut);
    assert!(kept >= 3 && kept < n, "killed after {kept} of {n} variants");
    // Without --resume the unfinished study is refused, not lost.
    let refused = study(&f, &cut, &[]);
    assert_user_error(&refused, &["unfinished study", "--resume"]);
    let resumed = study(&f, &cut, &["--resume", "--json"]);
    assert!(resumed.status.success(), "{}", text(&resumed.stderr));
    let j: serde_json::Value = serde_json::from_slice(&resumed.stdout).unwrap();
    assert!(
        j["evaluated_now"].as_u64().unwrap() <= (n - kept) as u64 + 1,
        "{j}"
    );
    assert_eq!(
        std::fs::read(cut.join("variants.csv")).unwrap(),
        std::fs::read(whole.join("variants.csv")).unwrap()
    );
    // Another study file cannot resume this folder.
    let (_, other) = study_file(
        "study-resume-other",
        &small(n).replace("seed = 1", "seed = 2"),
    );
    assert_user_error(
        &study(&other, &cut, &["--resume"]),
        &["--resume", "another study file"],
    );
}

#[test]
fn bad_study_files_exit_2_naming_file_line_and_field() {
    let cases: &[(&str, &str, &[&str])] = &[
        (
            "name = \"x\"\nnope = 1\n",
            "",
            &["study.toml:2:1", "unknown field `nope`"],
        ),
        (
            "metric = \"iso2631_aw\"",
            "metric = \"iso2631_awe\"",
            &[
                "study.toml:25",
                "objectives[0].metric",
                "unknown metric `iso2631_awe`",
            ],
        ),
        (
            "channel = \"susp_force_L1\"",
            "channel = \"susp_force_L7\"",
            &[
                "study.toml:34",
                "objectives[1].channel",
                "no channel called `susp_force_L7`",
                "did you mean",
            ],
        ),
        (
            "mode = \"hull pitch\"",
            "mode = \"hull pich\"",
            &[
                "study.toml:42",
                "constraints[0].mode",
                "no mode `hull pich`",
                "hull pitch",
            ],
        ),
        (
            "range = [2000, 9000]",
            "range = [9000, 2000]",
            &["study.toml:12", "parameters[0].range", "must not exceed"],
        ),
        (
            "path = \"suspensions.front_damped.damper.compression_n_s_per_m\"",
            "path = \"suspensions.front_dampd.damper.compression_n_s_per_m\"",
            &[
                "study.toml:11",
                "parameters[0].path",
                "front_dampd",
                "front_damped",
            ],
        ),
        (
            "course = \"iso-d\"",
            "course = \"iso-q\"",
            &["study.toml:26", "objectives[0].course", "iso-q"],
        ),
        (
            "min = 0.7",
            "goal = \"minimize\"",
            &["study.toml:43", "constraints[0].goal", "bounds"],
        ),
        (
            "method = \"lhs\"",
            "method = \"lhss\"",
            &[
                "study.toml:19",
                "sampling.method",
                "unknown sampling method `lhss`",
            ],
        ),
        (
            "samples = 200",
            "samples = -3",
            &["study.toml:20", "sampling.samples", "whole number"],
        ),
        (
            "speed_kmh = 30",
            "speed_kmh = -30",
            &["study.toml:27", "objectives[0].speed_kmh", "positive"],
        ),
        (
            "vehicle = \"bmp2\"",
            "vehicle = \"no-such.toml\"",
            &["study.toml:8", "vehicle", "no-such.toml"],
        ),
    ];
    for (k, (from, to, needles)) in cases.iter().enumerate() {
        let body = if from.starts_with("name = ") {
            from.to_string()
        } else {
            assert!(EXAMPLE.contains(from), "{from}");
            EXAMPLE.replacen(from, to, 1)
        };
        let (dir, f) = study_file(&format!("study-bad-{k}"), &body);
        let o = study(&f, &dir.join("out"), &[]);
        assert_user_error(&o, needles);
        assert!(
            !dir.join("out").exists(),
            "case {k}: a refused study wrote its folder"
        );
    }
    let o = run(&["study", "/nonexistent/study.toml"]);
    assert_user_error(&o, &["/nonexistent/study.toml"]);
    let (dir, f) = study_file("study-vehicle-flag", EXAMPLE);
    let o = run(&[
        "--vehicle",
        "x.toml",
        "study",
        f.to_str().unwrap(),
        "--out",
        dir.join("o").to_str().unwrap(),
    ]);
    assert_user_error(&o, &["--vehicle", "study file"]);
}

#[test]
fn a_study_whose_every_variant_fails_writes_its_files_and_exits_2() {
    let text = small(3).replace("range = [2000, 9000]", "range = [1e300, 1e308]");
    let (dir, f) = study_file("study-all-fail", &text);
    let out = dir.join("out");
    let o = study(&f, &out, &[]);
    assert_user_error(
        &o,
        &[
            "every one of the 3 variants failed",
            "compression_n_s_per_m",
        ],
    );
    assert_eq!(rows(&out.join("variants.csv")).len(), 4);
    assert!(!out.join("best.toml").exists());
}

#[test]
fn a_folder_of_the_users_is_not_written_into() {
    let (dir, f) = study_file("study-foreign", &small(2));
    let out = dir.join("mine");
    std::fs::create_dir_all(&out).unwrap();
    std::fs::write(out.join("variants.csv"), "my own data\n").unwrap();
    let o = study(&f, &out, &[]);
    assert_user_error(&o, &["not created by trackride"]);
    let o = study(&f, &out, &["--force"]);
    assert_user_error(&o, &["variants.csv", "not written by trackride"]);
    assert_eq!(
        std::fs::read_to_string(out.join("variants.csv")).unwrap(),
        "my own data\n"
    );
}
