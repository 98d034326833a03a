//! The report's sections, one file each, in page order.

mod comfort;
mod derived;
mod differences;
mod experiment;
mod loads;
mod modes;
mod statics;
mod tracks;
mod transmissibility;
mod vehicle;

use std::fmt::Write as _;

use anyhow::Result;
use trackride::measured::{Comparison, MeasurementSet};
use trackride::study::comfort::ComfortEvaluation;
use trackride::study::differences::Differences;
use trackride::study::ride_limit::RideLimitCurve;

use super::Progress;
use super::headline::Headline;
use super::html::{Page, Table};
use crate::render::Source;
use crate::render::escape;
pub use differences::Diff;
use trackride::study::{self, Study};

/// Where the inputs came from, for the page header.
pub struct InputInfo {
    /// Vehicle file label.
    pub vehicle_label: String,
    /// FNV-1a hash of the vehicle file.
    pub vehicle_hash: String,
}

/// What the engine computed beyond [`Study`] for the page.
pub struct Computed {
    /// Every difference from the paper.
    pub differences: Differences,
    /// ISO 2631-1 and absorbed power at the seat and the floor.
    pub comfort: Vec<ComfortEvaluation>,
    /// The ride-limit curve.
    pub ride_limit: RideLimitCurve,
}

/// The finished page and what went into it.
pub struct Built<'a> {
    /// report.html.
    pub html: String,
    /// Every table, for tables/*.csv and the summary.
    pub tables: Vec<Table>,
    /// Number of figures.
    pub figure_count: usize,
    /// Number of top-level sections.
    pub section_count: usize,
    /// The differences from the paper, for summary.json.
    pub differences: Vec<Diff<'a>>,
}

/// Top-level sections: (anchor, title). The test checks every one is there.
pub const SECTIONS: [(&str, &str); 10] = [
    ("vehicle", "1. Vehicle"),
    ("derived", "2. Derived suspension rates (Eqs. 1–3)"),
    ("static", "3. Static wheel loads (Table 6)"),
    ("modes", "4. Modes (Table 4)"),
    ("track-sine", "5. Sinusoidal track (Tables 7, 8)"),
    ("track-apg", "6. APG bump track (Tables 9, 10)"),
    (
        "transmissibility",
        "7. Transmissibility (Tables 11, 12) and frequency responses",
    ),
    ("loads", "8. Road loads (Eq. 10, strain calibration)"),
    ("differences", "9. Differences from the paper"),
    (
        "comfort",
        "10. Ride comfort beyond the paper (ISO 2631-1, absorbed power)",
    ),
];

/// The section added by `--measured DIR`, after the others.
pub const EXPERIMENT_SECTION: (&str, &str) = ("experiment", "11. Experiment vs simulation");

fn title(id: &str) -> &'static str {
    SECTIONS
        .iter()
        .chain(std::iter::once(&EXPERIMENT_SECTION))
        .find(|(i, _)| *i == id)
        .map(|(_, t)| *t)
        .expect("known section")
}

/// When the study runs at another speed than the paper's trials: the
/// sentence that says so beside every table of the paper's numbers.
pub fn speed_mismatch(s: &Study) -> Option<String> {
    ((s.speed_kmh - trackride::paper::TEST_SPEED_KMH).abs() > 1e-9).then(|| {
        format!(
            "Speed mismatch: the paper's values are from its {} km/h trials, trackride's from {} km/h runs; they are not like for like.",
            crate::render::grouped(trackride::paper::TEST_SPEED_KMH, 1),
            crate::render::grouped(s.speed_kmh, 1)
        )
    })
}

/// The speed-mismatch warning as a paragraph, when there is one.
pub fn warn_speed(page: &mut Page, s: &Study) {
    if let Some(t) = speed_mismatch(s) {
        page.raw(&format!("<p class=\"warn speed\">{}</p>", escape(&t)));
    }
}

/// Add the speed-mismatch note to a table of the paper's numbers.
pub fn note_speed(t: &mut Table, s: &Study) {
    if let Some(n) = speed_mismatch(s) {
        t.note(n);
    }
}

/// Build the page.
///
/// # Errors
/// When a plot cannot be drawn.
pub fn build<'a>(
    s: &Study,
    c: &'a Computed,
    headline: &Headline,
    input: &InputInfo,
    measured: Option<&(MeasurementSet, Comparison)>,
    progress: &Progress,
) -> Result<Built<'a>> {
    let mut page = Page::new(
        &format!("trackride report — {}", s.vehicle.name),
        header(s, input, headline),
    );
    let step = |p: &Progress, msg: &str| {
        p.stage(msg);
        p.inc(10);
    };
    step(progress, "vehicle");
    vehicle::write(&mut page, s)?;
    derived::write(&mut page, s);
    step(progress, "static loads");
    statics::write(&mut page, s)?;
    step(progress, "modes");
    modes::write(&mut page, s)?;
    step(progress, "sinusoidal track");
    tracks::write(&mut page, s, s.track(study::TrackKey::Sine))?;
    step(progress, "APG track");
    tracks::write(&mut page, s, s.track(study::TrackKey::Apg))?;
    step(progress, "transmissibility");
    transmissibility::write(&mut page, s)?;
    step(progress, "road loads");
    loads::write(&mut page, s)?;
    step(progress, "differences from the paper");
    let differences = differences::write(&mut page, s, &c.differences)?;
    step(progress, "ride comfort");
    comfort::write(&mut page, s, &c.comfort, &c.ride_limit)?;
    if let Some((set, comparison)) = measured {
        step(progress, "experiment vs simulation");
        experiment::write(&mut page, set, comparison)?;
    }
    let figure_count = page.figure_count();
    page.raw(&footer(s, &page));
    let (html, tables) = page.finish();
    Ok(Built {
        html,
        tables,
        figure_count,
        section_count: SECTIONS.len() + usize::from(measured.is_some()),
        differences,
    })
}

fn header(s: &Study, input: &InputInfo, headline: &Headline) -> String {
    let mut h = String::new();
    let _ = writeln!(
        h,
        "<h1>trackride report: {}</h1>\n<p class=\"subtitle\">The study of Gagneza &amp; Chandramohan (2018) rerun with trackride {}: \
         vehicle <code>{}</code> (FNV-1a {}), {} km/h on both tracks, {} s per run at dt = {} s, linear and nonlinear solvers. \
         Every number on this page is computed by this run; the paper's published values stand beside them, labelled.</p>",
        escape(&s.vehicle.name),
        env!("CARGO_PKG_VERSION"),
        escape(&input.vehicle_label),
        escape(&input.vehicle_hash),
        crate::render::grouped(s.speed_kmh, 1),
        study::DURATION_S,
        s.steps.tracks_s,
    );
    h.push_str(&headline.to_html());
    h.push_str("<div class=\"key\"><b>Colours, the same in every plot and table header:</b>");
    for src in Source::ALL {
        let c = src.color();
        let _ = write!(
            h,
            "<span><i{} style=\"background: rgb({}, {}, {})\"></i>{}</span>",
            if src.dashed() { " class=\"dash\"" } else { "" },
            c.0,
            c.1,
            c.2,
            escape(src.label())
        );
    }
    h.push_str("</div>\n");
    h
}

fn footer(s: &Study, page: &Page) -> String {
    let mut f = String::from(
        "<footer>\n<p>Files: <code>report.html</code>, <code>summary.json</code> and one CSV per table in <code>tables/</code>: ",
    );
    let names: Vec<String> = page
        .tables()
        .iter()
        .map(|t| format!("<a href=\"tables/{0}.csv\">{0}.csv</a>", escape(&t.id)))
        .collect();
    f.push_str(&names.join(", "));
    f.push_str(".</p>\n<p>Computation time: ");
    let parts: Vec<String> = s
        .timings
        .iter()
        .map(|t| format!("{} {:.0} ms", escape(t.stage), 1e3 * t.seconds))
        .collect();
    f.push_str(&parts.join("; "));
    f.push_str(".</p>\n</footer>\n");
    f
}
