//! `study.html`: the page of a small study has a chart per section, each an
//! `<svg>` with an id and drawn elements, the vehicle file marked, the
//! Pareto set highlighted (one orange mark per Pareto variant), the
//! recommended variant and the `best.toml` link, and never "NaN" or a
//! script; degenerate studies (one objective, no feasible variant, every
//! variant failed, a constant criterion) still give a valid page.
//!
//! The studies are modal-only, so that each variant takes milliseconds.

use crate::common;

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use common::{run, temp, text};

/// Colour of the Pareto set's marks (`Source::Nonlinear`).
const PARETO_FILL: &str = "fill=\"#E6550D\"";
/// Colour of the constraint bounds.
const BOUND_STROKE: &str = "stroke=\"#1B9E77\"";
/// Colour of the vehicle file's diamond (`palette::INK`).
const BASELINE_FILL: &str = "fill=\"#1D2330\"";

const PARAMETERS: &str = r#"
[[parameters]]
path = "suspensions.*.spring.wheel_rate_n_per_m"
scale = [0.7, 1.3]

[[parameters]]
path = "suspensions.front_damped.damper.compression_n_s_per_m"
range = [2000, 9000]
"#;

const SAMPLING: &str = r#"
[sampling]
method = "lhs"
samples = 24
seed = 3
"#;

const PITCH_DAMPING: &str = r#"
[[objectives]]
name = "pitch_damping"
metric = "mode_damping_ratio"
mode = "hull pitch"
goal = "maximize"
"#;

const BOUNCE_FREQ: &str = r#"
[[objectives]]
name = "bounce_freq"
metric = "mode_frequency_hz"
mode = "hull bounce"
goal = "minimize"
"#;

/// The pitch-frequency constraint with a lower bound of `min` Hz.
fn pitch_floor(min: f64) -> String {
    format!(
        "\n[[constraints]]\nname = \"pitch_freq\"\nmetric = \"mode_frequency_hz\"\nmode = \"hull pitch\"\nmin = {min}\n"
    )
}

/// Run the study `body` (after its name and vehicle) in a fresh folder for
/// `tag`; the output folder and the page.
fn study(tag: &str, body: &str) -> (PathBuf, String) {
    study_exiting(tag, body, 0)
}

/// [`study`] for a study that exits with `code` (2 when every variant fails).
fn study_exiting(tag: &str, body: &str, code: i32) -> (PathBuf, String) {
    let dir = temp(tag);
    std::fs::create_dir_all(&dir).unwrap();
    let f = dir.join("study.toml");
    std::fs::write(
        &f,
        format!("name = \"page {tag}\"\nvehicle = \"bmp2\"\n{body}"),
    )
    .unwrap();
    let out = dir.join("out");
    let o = run(&["study", f.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(code), "{}", text(&o.stderr));
    let page = std::fs::read_to_string(out.join("study.html")).unwrap();
    (out, page)
}

fn summary(out: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap()
}

/// Every `<svg …>…</svg>` of the page, by id.
fn svgs(page: &str) -> Vec<(String, &str)> {
    let mut out = Vec::new();
    let mut rest = page;
    while let Some(a) = rest.find("<svg ") {
        let tail = &rest[a..];
        let b = tail.find("</svg>").expect("every <svg> is closed") + "</svg>".len();
        let svg = &tail[..b];
        let head = &svg[..svg.find('>').unwrap()];
        let id = head
            .split("id=\"")
            .nth(1)
            .and_then(|s| s.split('"').next())
            .unwrap_or_else(|| panic!("an <svg> without an id: {head}"));
        out.push((id.to_string(), svg));
        rest = &tail[b..];
    }
    out
}

fn svg<'a>(page: &'a str, id: &str) -> &'a str {
    svgs(page)
        .into_iter()
        .find(|(i, _)| i == id)
        .unwrap_or_else(|| panic!("no <svg id=\"{id}\">"))
        .1
}

/// A valid page: a whole HTML document without scripts or outside
/// resources, no "NaN", every section, and every `<svg>` with a unique id
/// and drawn elements.
#[track_caller]
fn assert_valid(page: &str) {
    assert!(page.starts_with("<!DOCTYPE html>"), "{}", &page[..80]);
    assert!(page.trim_end().ends_with("</html>"));
    for bad in [
        "NaN", "<script", "<link", "<img", " src=", "url(", "https://",
    ] {
        assert!(!page.contains(bad), "the page contains {bad}");
    }
    for id in [
        "setup",
        "best",
        "pareto",
        "scatter",
        "parallel",
        "sensitivity",
        "failed",
    ] {
        assert!(
            page.contains(&format!("<h2 id=\"{id}\"")),
            "no section {id}"
        );
    }
    let mut ids = BTreeSet::new();
    for (id, s) in svgs(page) {
        assert!(ids.insert(id.clone()), "duplicate svg id {id}");
        let drawn: usize = [
            "<polyline",
            "<path",
            "<line",
            "<circle",
            "<polygon",
            "<rect",
        ]
        .iter()
        .map(|t| s.matches(t).count())
        .sum();
        assert!(drawn >= 3, "svg {id} draws {drawn} elements");
    }
}

#[test]
fn the_page_of_a_study_has_its_charts_the_baseline_and_the_pareto_set() {
    let (out, page) = study(
        "page-full",
        &format!(
            "{PARAMETERS}{SAMPLING}{PITCH_DAMPING}{BOUNCE_FREQ}{}",
            pitch_floor(0.7)
        ),
    );
    assert_valid(&page);
    let s = summary(&out);
    let pareto = s["pareto"].as_array().unwrap().len();
    assert!(pareto >= 1, "{s}");
    // A chart per section: the front, a panel per criterion and parameter,
    // parallel coordinates, the sensitivity of every criterion.
    let mut want = vec!["plot-pareto-1-2".to_string(), "plot-parallel".to_string()];
    for j in 1..=3 {
        for i in 1..=2 {
            want.push(format!("plot-scatter-c{j}-p{i}"));
        }
        want.push(format!("plot-sensitivity-{j}"));
    }
    let ids: Vec<String> = svgs(&page).into_iter().map(|(id, _)| id).collect();
    for w in &want {
        assert!(ids.contains(w), "no chart {w} in {ids:?}");
    }
    assert!(!ids.contains(&"plot-histogram".to_string()));
    // The front: one orange mark per Pareto variant (and one in the
    // legend), the vehicle file as a diamond, the recommended variant named.
    let front = svg(&page, "plot-pareto-1-2");
    let orange = front
        .split("<circle")
        .skip(1)
        .filter(|c| c[..c.find('>').unwrap()].contains(PARETO_FILL))
        .count();
    assert_eq!(orange, pareto + 1, "Pareto marks on the front");
    assert!(front.contains("Pareto set ("));
    assert!(front.contains("baseline: the vehicle file"));
    assert!(
        front
            .split("<polygon")
            .skip(1)
            .filter(|p| p.contains(BASELINE_FILL))
            .count()
            >= 2,
        "the baseline diamond and its legend sample"
    );
    let rec = s["recommended"].as_u64().expect("a recommended variant");
    assert!(front.contains(&format!("recommended: variant {rec}")));
    // Axis labels with the unit and the better direction.
    assert!(front.contains("bounce_freq [Hz] (← better)"), "x label");
    assert!(front.contains("pitch_damping [-] (better →)"), "y label");
    // The constraint bound in the pitch-frequency panels (green), not in
    // the objectives' panels.
    assert!(svg(&page, "plot-scatter-c3-p1").contains(BOUND_STROKE));
    assert!(!svg(&page, "plot-scatter-c1-p1").contains(BOUND_STROKE));
    // The winning vehicle, with its line.
    assert!(page.contains("href=\"best.toml\""));
    assert!(out.join("best.toml").exists());
    assert!(page.contains(&format!("Recommended: <b>variant {rec}</b>")));
    // The best table lists the recommended variant with rank 1.
    assert!(page.contains(&format!("<tr><td>{rec}</td><td class=\"role\">recommended")));
    assert!(page.contains("None: every variant has values."));
}

#[test]
fn one_objective_gives_a_histogram_instead_of_a_front() {
    let (_, page) = study(
        "page-one",
        &format!("{PARAMETERS}{SAMPLING}{PITCH_DAMPING}"),
    );
    assert_valid(&page);
    let h = svg(&page, "plot-histogram");
    assert!(h.contains("the vehicle file"));
    assert!(h.contains("recommended: variant"));
    assert!(!page.contains("plot-pareto-"));
    assert!(page.contains("plot-scatter-c1-p2"));
}

#[test]
fn a_study_without_a_feasible_variant_gives_a_page_without_a_recommendation() {
    let (out, page) = study(
        "page-infeasible",
        &format!(
            "{PARAMETERS}{SAMPLING}{PITCH_DAMPING}{BOUNCE_FREQ}{}",
            pitch_floor(100.0)
        ),
    );
    assert_valid(&page);
    assert_eq!(summary(&out)["feasible"], 0);
    assert!(page.contains("No variant meets every constraint"));
    assert!(!out.join("best.toml").exists());
    assert!(!page.contains("href=\"best.toml\""));
    let front = svg(&page, "plot-pareto-1-2");
    assert!(front.contains("infeasible (24)"));
    assert!(!front.contains("Pareto set ("));
    assert!(page.contains("least infeasible"));
}

#[test]
fn a_study_whose_variants_all_fail_gives_a_page_without_charts() {
    let body = format!(
        "\n[[parameters]]\npath = \"hull.mass_kg\"\nrange = [-2000, -1000]\n{SAMPLING}{PITCH_DAMPING}{BOUNCE_FREQ}"
    );
    let (out, page) = study_exiting("page-failed", &body, 2);
    assert_valid(&page);
    assert_eq!(summary(&out)["failed"], 24);
    assert!(svgs(&page).is_empty(), "no chart without values");
    assert!(page.contains("No variant has values"));
    assert!(page.contains("24 of 24 variants failed"));
    assert_eq!(
        page.matches("<td class=\"err\">").count(),
        5,
        "the first five errors"
    );
}

#[test]
fn a_constant_criterion_is_drawn_flat_and_has_no_sensitivity_chart() {
    // The undamped pitch frequency does not depend on the damper rate.
    let body = format!(
        "\n[[parameters]]\npath = \"suspensions.front_damped.damper.compression_n_s_per_m\"\nrange = [2000, 9000]\n{SAMPLING}{PITCH_DAMPING}{}",
        "\n[[objectives]]\nname = \"pitch_freq\"\nmetric = \"mode_frequency_hz\"\nmode = \"hull pitch\"\ngoal = \"minimize\"\n"
    );
    let (_, page) = study("page-constant", &body);
    assert_valid(&page);
    assert!(page.contains("plot-pareto-1-2"));
    assert!(page.contains("plot-sensitivity-1"));
    assert!(!page.contains("plot-sensitivity-2"));
    assert!(page.contains("No sensitivity to draw for pitch_freq"));
    assert!(svg(&page, "plot-parallel").contains("(constant)"));
}
