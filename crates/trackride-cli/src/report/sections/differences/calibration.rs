//! The paper reconciled: the BMP-II calibrated to Table 4
//! ([`trackride::study::differences::Table4Calibration`]).

use trackride::study::differences::{Table4Calibration, Table4Fit};

use super::{Diff, Rendered, Row, Values};
use crate::render::grouped;
use crate::report::html::{Cell, Table};

/// `12,345` or `×0.82` for a fitted parameter.
fn value(kind: &str, x: f64) -> String {
    if kind == "scale" {
        format!("×{x:.3}")
    } else {
        grouped(x, 0)
    }
}

/// The fitted parameters of one fit in words.
fn parameters_in_words(f: &Table4Fit) -> String {
    f.calibration
        .parameters
        .iter()
        .map(|p| {
            format!(
                "{} {}{}",
                p.path,
                value(p.kind, p.fitted),
                p.at_bound
                    .map_or(String::new(), |b| format!(" (on its {b} bound)"))
            )
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// The Table 4 calibration.
pub(super) fn table4_calibration(c: &Table4Calibration) -> Rendered<'_> {
    let (p, w) = (&c.plausible, &c.wide);
    let mut evidence = vec![
        format!(
            "Within plausible bounds the best fit to all {} Table 4 rows is {}; it leaves an RMS error of {:.1} %, worst {} at {:+.1} %.",
            p.calibration.targets.len(),
            parameters_in_words(p),
            100.0 * p.rms_error,
            p.worst.0,
            100.0 * p.worst.1
        ),
        format!(
            "With wide bounds the best fit is {}, leaving an RMS error of {:.1} %, worst {} at {:+.1} %.",
            parameters_in_words(w),
            100.0 * w.rms_error,
            w.worst.0,
            100.0 * w.worst.1
        ),
    ];
    if let Some(r) = w
        .calibration
        .parameters
        .iter()
        .find(|x| x.path == "hull.roll_inertia_kg_m2")
    {
        evidence.push(format!(
            "The wide fit's roll inertia is {:.1} times Table 2's.",
            r.fitted
        ));
    }
    evidence.extend(
        p.calibration
            .warnings
            .iter()
            .filter(|x| x.contains("cannot identify"))
            .map(|x| format!("Plausible fit: {x}.")),
    );
    let diff = Diff {
        id: "table4_calibration",
        title: "The paper reconciled: the BMP-II calibrated to Table 4".into(),
        evidence,
        explanation: format!(
            "The five parameters that set the natural frequencies (torsion-bar wheel rate, track-pad stiffness, the hull's pitch and roll inertias and the \
             road-wheel masses) were fitted to Table 4's sixteen frequencies by bounded least squares, each row following its mode by shape. {} \
             The hull rows need roll below pitch, which the track width allows only with a roll inertia far beyond the hull's; and Table 4's wheel rows \
             rise with the wheel mass (stations 2–4, the heavy wheels, are its highest) where any spring–mass system falls, so no choice of one rate \
             and one mass scale gives their pattern.",
            if p.rms_error > 0.05 {
                "No plausible set reproduces Table 4."
            } else {
                "A plausible set comes within 5 % RMS of Table 4."
            }
        ),
        values: Values::Table4Calibration(c),
    };
    let mut rows = Vec::new();
    for (label, f) in [("plausible fit", p), ("wide fit", w)] {
        if let Some(t) = f.calibration.targets.iter().find(|t| t.name == f.worst.0) {
            rows.push(Row::new(
                "Table 4 calibration",
                format!("{label}: worst row, {}", t.name),
                t.fitted,
                t.target,
                2,
                "Hz",
            ));
        }
    }
    let mut targets = Table::new(
        "table4_calibration",
        "Table 4 against the BMP-II calibrated to it (undamped frequencies, Hz)",
        &["row", "Table 4", "Tables 2–3", "plausible fit", "wide fit"],
    );
    for ((t, a), b) in p
        .calibration
        .targets
        .iter()
        .zip(&p.calibration.targets)
        .zip(&w.calibration.targets)
    {
        targets.row(vec![
            Cell::text(t.name.as_str()),
            Cell::Num(t.target, 2),
            Cell::Num(t.initial, 3),
            Cell::Num(a.fitted, 3),
            Cell::Num(b.fitted, 3),
        ]);
    }
    let mut params = Table::new(
        "table4_calibration_parameters",
        "Parameters of the Table 4 calibration (a factor × on the file's values where marked)",
        &[
            "parameter",
            "file",
            "plausible bounds",
            "plausible fit",
            "wide fit",
        ],
    );
    for (k, (a, b)) in p
        .calibration
        .parameters
        .iter()
        .zip(&w.calibration.parameters)
        .enumerate()
    {
        params.row(vec![
            Cell::text(a.path.as_str()),
            Cell::text(value(a.kind, a.initial)),
            Cell::text(format!(
                "{} – {} ({})",
                value(a.kind, a.bounds[0]),
                value(a.kind, a.bounds[1]),
                p.bounds_reason[k]
            )),
            Cell::text(value(a.kind, a.fitted)),
            Cell::text(value(b.kind, b.fitted)),
        ]);
    }
    let mut r = Rendered::new(diff, rows);
    r.tables = vec![targets, params];
    r
}
