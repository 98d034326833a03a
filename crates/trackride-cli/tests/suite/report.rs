//! `trackride report` end to end: the real binary on the defaults into a
//! temporary folder. Every section and table is there, every number is
//! finite, every CSV parses with one header and a constant column count, every
//! plot is an SVG with an id and something drawn in it, nothing is fetched
//! from outside, a second run into the same folder works, and a foreign
//! non-empty folder is refused unless `--force`.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use serde_json::Value;

/// Section anchors and the start of their headings, in page order.
const SECTIONS: [(&str, &str); 10] = [
    ("vehicle", "1. Vehicle"),
    ("derived", "2. Derived suspension rates"),
    ("static", "3. Static wheel loads"),
    ("modes", "4. Modes"),
    ("track-sine", "5. Sinusoidal track"),
    ("track-apg", "6. APG bump track"),
    ("transmissibility", "7. Transmissibility"),
    ("loads", "8. Road loads"),
    ("differences", "9. Differences from the paper"),
    ("comfort", "10. Ride comfort beyond the paper"),
];

/// Tables the issue asks for by name (the paper's layouts and the key ones).
const REQUIRED_TABLES: [&str; 24] = [
    "vehicle_summary",
    "parameters",
    "parameters_vehicle",
    "parameters_stations",
    "derived_springs",
    "derived_dampers",
    "static_loads",
    "modes_undamped",
    "modes_damped",
    "modes_table4",
    "table7_sine_accelerations",
    "table7_sine_accelerations_g",
    "table8_sine_rates",
    "table9_apg_accelerations",
    "table9_apg_accelerations_g",
    "table10_apg_rates",
    "table11_wheel_to_hull",
    "table12_hull_to_seat",
    "eq10",
    "station_peak_forces",
    "strain_calibration",
    "differences",
    "comfort_iso2631",
    "ride_limit_curve",
];

/// A folder under the system temporary folder, removed on drop.
struct TempDir(PathBuf);

impl TempDir {
    fn new(tag: &str) -> Self {
        let p = std::env::temp_dir().join(format!(
            "trackride-report-test-{}-{tag}",
            std::process::id()
        ));
        let _ = std::fs::remove_dir_all(&p);
        std::fs::create_dir_all(&p).expect("create temporary folder");
        Self(p)
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

fn trackride(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_trackride"))
        .args(args)
        .output()
        .expect("run the trackride binary")
}

fn run_ok(args: &[&str]) -> String {
    let o = trackride(args);
    assert!(
        o.status.success(),
        "trackride {args:?} failed: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8(o.stdout).expect("stdout is UTF-8")
}

/// Words that only a non-finite number prints as.
fn non_finite_tokens(text: &str) -> Vec<String> {
    text.split(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
        .filter(|w| matches!(*w, "NaN" | "nan" | "inf" | "Infinity" | "infinity"))
        .map(str::to_string)
        .collect()
}

/// Every `<svg …>…</svg>` element of the page.
fn svgs(html: &str) -> Vec<&str> {
    let mut out = Vec::new();
    let mut rest = html;
    while let Some(a) = rest.find("<svg ") {
        let tail = &rest[a..];
        let b = tail.find("</svg>").expect("every svg is closed") + "</svg>".len();
        out.push(&tail[..b]);
        rest = &tail[b..];
    }
    out
}

fn check_report(dir: &Path) {
    let html = std::fs::read_to_string(dir.join("report.html")).expect("report.html");
    assert!(html.starts_with("<!DOCTYPE html>"));
    assert!(html.trim_end().ends_with("</html>"));

    // Sections in order.
    let mut last = 0;
    for (id, heading) in SECTIONS {
        let tag = format!("<section id=\"{id}\">");
        let at = html
            .find(&tag)
            .unwrap_or_else(|| panic!("section {id} missing"));
        assert!(at > last, "section {id} out of order");
        last = at;
        assert!(
            html[at..].starts_with(&format!("{tag}\n<h2>{heading}")),
            "section {id}: heading {heading:?} missing"
        );
        assert!(
            html.contains(&format!("href=\"#{id}\"")),
            "{id} not in contents"
        );
    }

    // Self-contained: no scripts, no external resources, links only inside.
    for bad in [
        "<script",
        "<link",
        "<img",
        "<iframe",
        "<object",
        " src=",
        "url(",
        "@import",
        "@font-face",
    ] {
        assert!(!html.contains(bad), "report contains {bad}");
    }
    for part in html.split("href=\"").skip(1) {
        let target = &part[..part.find('"').expect("closed href")];
        if let Some(anchor) = target.strip_prefix('#') {
            assert!(
                html.contains(&format!("id=\"{anchor}\"")),
                "link to missing anchor {target}"
            );
        } else {
            assert!(
                target.starts_with("tables/") && dir.join(target).is_file(),
                "link to {target} is not a table of the report"
            );
        }
    }

    // Finite numbers everywhere.
    assert_eq!(
        non_finite_tokens(&html),
        Vec::<String>::new(),
        "report.html"
    );

    // Plots: an id each, unique, and something drawn beyond the background.
    let plots = svgs(&html);
    assert!(plots.len() >= 30, "only {} plots", plots.len());
    let mut ids = BTreeSet::new();
    for svg in &plots {
        let head = &svg[..svg.find('>').unwrap()];
        let id = head
            .split("id=\"")
            .nth(1)
            .and_then(|s| s.split('"').next())
            .unwrap_or_else(|| panic!("svg without id: {head}"));
        assert!(ids.insert(id.to_string()), "duplicate svg id {id}");
        let drawn = ["<polyline", "<path", "<line", "<circle", "<polygon"]
            .iter()
            .map(|t| svg.matches(t).count())
            .sum::<usize>();
        assert!(drawn >= 3, "plot {id} draws only {drawn} elements");
        assert!(svg.contains("<text"), "plot {id} has no text");
    }

    // summary.json and the tables.
    let summary: Value = serde_json::from_str(
        &std::fs::read_to_string(dir.join("summary.json")).expect("summary.json"),
    )
    .expect("summary.json is JSON");
    assert_eq!(summary["report"], "report.html");
    assert_eq!(summary["settings"]["speed_kmh"], 15.0);
    assert_eq!(summary["settings"]["runs"].as_array().unwrap().len(), 6);
    assert!(summary["differences"].as_array().unwrap().len() >= 10);
    let tables: Vec<&str> = summary["tables"]
        .as_array()
        .expect("tables")
        .iter()
        .map(|t| t["id"].as_str().expect("table id"))
        .collect();
    for want in REQUIRED_TABLES {
        assert!(tables.contains(&want), "table {want} missing");
    }
    let on_disk: BTreeSet<String> = std::fs::read_dir(dir.join("tables"))
        .expect("tables folder")
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".csv"))
        .collect();
    let listed: BTreeSet<String> = tables.iter().map(|t| format!("{t}.csv")).collect();
    assert_eq!(
        on_disk, listed,
        "tables/*.csv are exactly the report's tables"
    );
    for t in &tables {
        assert!(
            html.contains(&format!("data-table=\"{t}\"")),
            "table {t} not in the page"
        );
        let path = dir.join("tables").join(format!("{t}.csv"));
        let text = std::fs::read_to_string(&path).unwrap();
        assert_eq!(non_finite_tokens(&text), Vec::<String>::new(), "{t}.csv");
        let mut rdr = csv::ReaderBuilder::new()
            .has_headers(true)
            .flexible(false)
            .from_reader(text.as_bytes());
        let header = rdr.headers().expect("a header").clone();
        assert!(header.len() >= 2, "{t}.csv has {} columns", header.len());
        assert!(
            header.iter().all(|h| !h.trim().is_empty()),
            "{t}.csv: empty header"
        );
        let mut rows = 0;
        for rec in rdr.records() {
            let rec = rec.unwrap_or_else(|e| panic!("{t}.csv: {e}"));
            assert_eq!(rec.len(), header.len(), "{t}.csv row {rows}");
            rows += 1;
        }
        assert!(rows > 0, "{t}.csv has no rows");
        csv_columns_are_clean(t, &text);
    }
    headline_matches_the_tables(&summary, &html);
}

/// A CSV other tools read: ASCII headers, no dimensionless unit written as
/// a quotient of equal units, no dash for "nothing", and every column that
/// holds a number holds only numbers (or blanks).
fn csv_columns_are_clean(t: &str, text: &str) {
    let mut rdr = csv::ReaderBuilder::new().from_reader(text.as_bytes());
    let header: Vec<String> = rdr.headers().unwrap().iter().map(String::from).collect();
    for h in &header {
        assert!(h.is_ascii(), "{t}.csv: header {h:?} is not ASCII");
        assert!(!h.contains("m/s^2/m/s^2"), "{t}.csv: header {h:?}");
    }
    let rows: Vec<csv::StringRecord> = rdr.records().map(Result::unwrap).collect();
    for (j, h) in header.iter().enumerate() {
        let cells: Vec<&str> = rows.iter().map(|r| r.get(j).unwrap().trim()).collect();
        for c in &cells {
            assert!(
                !matches!(*c, "—" | "-" | "–"),
                "{t}.csv column {h:?}: a dash instead of a blank"
            );
        }
        let numeric = cells.iter().filter(|c| c.parse::<f64>().is_ok()).count();
        if numeric > 0 {
            for c in cells.iter().filter(|c| !c.is_empty()) {
                assert!(
                    c.parse::<f64>().is_ok(),
                    "{t}.csv column {h:?} holds numbers and {c:?}"
                );
            }
        }
    }
}

/// summary.json's `headline` is what the page's summary box shows, and
/// agrees with the tables it summarises.
fn headline_matches_the_tables(summary: &Value, html: &str) {
    let h = &summary["headline"];
    assert!(html.contains("<section id=\"summary\""), "no summary box");
    for anchor in [
        "#modes",
        "#loads",
        "#comfort",
        "#ride-limit",
        "#sine-accelerations",
    ] {
        assert!(
            html.contains(&format!("href=\"{anchor}\"")),
            "the summary does not link {anchor}"
        );
    }
    let modes = h["modes"].as_array().expect("headline.modes");
    assert_eq!(modes.len(), 4);
    assert_eq!(modes[0]["mode"], "hull bounce");
    let table4 = summary["tables"]
        .as_array()
        .unwrap()
        .iter()
        .find(|t| t["id"] == "modes_table4")
        .unwrap();
    let bounce = &table4["rows"][0];
    assert_eq!(bounce[0], "sprung mass bounce");
    assert_eq!(modes[0]["trackride_hz"], bounce[3]);
    assert_eq!(modes[0]["paper_hz"], 2.38);
    let rms = h["rms"].as_array().expect("headline.rms");
    assert_eq!(rms.len(), 4, "hull CG and seat on both tracks");
    for r in rms {
        assert!(r["linear_m_per_s2"].as_f64().unwrap() > 0.0);
    }
    assert_eq!(h["road_load"]["paper_eq10_n"], 26647.52);
    assert!(h["road_load"]["simulated_linear_peak_n"].as_f64().unwrap() > 0.0);
    let comfort = h["comfort"].as_array().unwrap();
    assert_eq!(comfort.len(), 2);
    assert!(!comfort[0]["comfort_class"].as_str().unwrap().is_empty());
    let limits = h["ride_limit"].as_array().unwrap();
    let classes: Vec<&str> = limits
        .iter()
        .map(|l| l["class"].as_str().unwrap())
        .collect();
    assert_eq!(classes, ["D", "F"]);
    for l in limits {
        let found = l["status"] == "found";
        assert_eq!(l["speed_kmh"].is_number(), found, "{l}");
        assert_eq!(l["bound_kmh"].is_number(), !found, "{l}");
    }
    assert_eq!(h["speed_kmh"], summary["settings"]["speed_kmh"]);
}

/// summary.json's `values` of a difference is the engine's struct for it,
/// serialised: those that need only the default vehicle or the paper,
/// recomputed here, and the field names of the others.
fn differences_values_are_the_engine_structs(dir: &Path) {
    use trackride::study::differences::{DamperRate, PaperInternal, WheelRate};
    let summary: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    let values = |id: &str| {
        summary["differences"]
            .as_array()
            .unwrap()
            .iter()
            .find(|d| d["id"] == id)
            .unwrap_or_else(|| panic!("difference {id} missing"))["values"]
            .clone()
    };
    // Through JSON text and the same parser as summary.json's numbers.
    fn engine<T: serde::Serialize>(x: &T) -> Value {
        serde_json::from_str(&serde_json::to_string(x).unwrap()).unwrap()
    }
    let v = trackride::Vehicle::bmp2();
    assert_eq!(values("wheel_rate"), engine(&WheelRate::of(&v)));
    assert_eq!(values("damper_rates"), engine(&DamperRate::all(&v)));
    assert_eq!(values("paper_internal"), engine(&PaperInternal::of()));
    assert_eq!(values("paper_internal")["rows"][0]["track"], "sinusoidal");
    let pitch = values("pitch_rates_sine");
    assert_eq!(pitch["readings"].as_array().unwrap().len(), 4);
    assert_eq!(pitch["readings"][0]["run"], "linear");
    assert_eq!(pitch["readings"][2]["paper_read_as"], "rad_per_s");
    let modal = values("modal_frequencies");
    assert_eq!(modal["hull"][0]["motion"], "bounce");
    assert!(modal["roll_vs_pitch"]["stiffness_ratio"].as_f64().unwrap() > 1.0);
    let eq10 = values("eq10");
    assert!(eq10["corrected_is_closer"].as_bool().unwrap());
    assert!(eq10["eq10"]["eq10"]["sum_k2"].as_f64().unwrap() > 0.0);
}

#[test]
fn report_on_the_defaults_writes_every_section_table_and_plot() {
    let tmp = TempDir::new("defaults");
    let out = tmp.0.join("report");
    let out_s = out.to_str().unwrap();
    let stdout = run_ok(&["report", "--out", out_s]);
    assert!(stdout.contains("wrote report.html"), "{stdout}");
    check_report(&out);
    differences_values_are_the_engine_structs(&out);

    // The paper's numbers are on the page beside trackride's.
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    for paper_value in [
        "26,647.52",
        "26,708.94",
        "75,530",
        "16,628",
        "14.43",
        "3.18",
        "10.82",
    ] {
        assert!(
            html.contains(paper_value),
            "paper value {paper_value} missing"
        );
    }

    // A second run into the folder it made works and leaves a valid report.
    run_ok(&["report", "--out", out_s]);
    check_report(&out);
}

#[test]
fn an_edited_vehicle_at_another_speed_is_marked_against_the_paper() {
    let tmp = TempDir::new("edited");
    let shipped = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../vehicles/bmp2.toml"),
    )
    .unwrap();
    let from = "mass_kg = { value = 10250, source = \"paper Table 2: hull sprung mass M_h\" }";
    assert!(shipped.contains(from), "the shipped file changed");
    let edited = shipped.replace(from, &from.replace("10250", "11000"));
    let file = tmp.0.join("edited.toml");
    std::fs::write(&file, edited).unwrap();
    let out = tmp.0.join("r");
    run_ok(&[
        "report",
        "--vehicle",
        file.to_str().unwrap(),
        "--speed-kmh",
        "25",
        "--out",
        out.to_str().unwrap(),
    ]);
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    // The changed value says so where its provenance is given.
    assert!(
        html.contains("paper Table 2: hull sprung mass M_h, CHANGED: the paper gives 10,250"),
        "the edited hull mass is not marked"
    );
    assert!(html.contains("1 parameter differs from the paper it cites"));
    // Every table of the paper's 15 km/h numbers says the runs are at 25.
    let summary: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    for id in [
        "table7_sine_accelerations",
        "table8_sine_rates",
        "table9_apg_accelerations",
        "table10_apg_rates",
        "table11_wheel_to_hull",
        "table12_hull_to_seat",
        "eq10",
    ] {
        let t = summary["tables"]
            .as_array()
            .unwrap()
            .iter()
            .find(|t| t["id"] == id)
            .unwrap_or_else(|| panic!("table {id}"));
        let notes = t["notes"].to_string();
        assert!(
            notes.contains("15.0 km/h trials, trackride's from 25.0 km/h runs"),
            "{id}: {notes}"
        );
    }
    assert!(html.contains("Speed differs from the paper"));
    assert_eq!(summary["headline"]["speed_kmh"], 25.0);
}

#[test]
fn a_foreign_folder_is_refused_without_force() {
    let tmp = TempDir::new("foreign");
    let dir = tmp.0.join("precious");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("notes.txt"), "keep me").unwrap();
    let o = trackride(&["report", "--out", dir.to_str().unwrap()]);
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("--force"), "{err}");
    assert!(!dir.join("report.html").exists());
    // With --force it writes beside the foreign file and keeps it.
    run_ok(&["report", "--out", dir.to_str().unwrap(), "--force"]);
    assert_eq!(
        std::fs::read_to_string(dir.join("notes.txt")).unwrap(),
        "keep me"
    );
    check_report(&dir);
}

#[test]
fn a_bad_speed_is_an_error_not_a_report() {
    let tmp = TempDir::new("speed");
    let out = tmp.0.join("r");
    let o = trackride(&["report", "--out", out.to_str().unwrap(), "--speed-kmh=-3"]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("speed"));
}
