//! Section 1: the vehicle — summary, every parameter with unit and
//! provenance, and the station layout drawings.

use anyhow::Result;
use trackride::vehicle::{ParameterRow, Side, TrackTension, Vehicle};

use super::title;
use crate::render::grouped;
use crate::report::drawings;
use crate::report::html::{Cell, Figure, Page, Table, significant};
use trackride::study::Study;

pub fn write(page: &mut Page, s: &Study) -> Result<()> {
    let v = s.vehicle;
    page.section("vehicle", title("vehicle"));
    if let Some(d) = &v.description {
        page.p(d);
    }
    page.table(summary_table(s));

    let params = v.parameters();
    let n_assumed = params.iter().filter(|p| p.is_assumed()).count();
    page.p(&format!(
        "Every parameter that enters the model ({} in all, {} marked assumed in the vehicle file), with its unit and provenance as the file states it: \
         the vehicle-wide ones, then the stations as a matrix with the provenance of each column; the full one-per-line list (also parameters.csv) folds out below. \
         Angles are in degrees, everything else in SI units.",
        params.len(),
        n_assumed
    ));
    let cited = Cited::paper();
    let changed: Vec<&ParameterRow> = params
        .iter()
        .filter(|p| cited.differs(p).is_some())
        .collect();
    if !changed.is_empty() {
        let list: Vec<String> = changed
            .iter()
            .map(|p| {
                format!(
                    "{} = {} {} (the paper's vehicle: {})",
                    p.path,
                    significant(p.value),
                    p.unit,
                    significant(cited.differs(p).unwrap_or(f64::NAN))
                )
            })
            .collect();
        page.raw(&format!(
            "<p class=\"warn\"><b>{} from the paper {}</b> (the values of the built-in BMP-II, which are the paper's): {}. \
             The provenance below says so.</p>",
            if changed.len() == 1 {
                "1 parameter differs".to_string()
            } else {
                format!("{} parameters differ", changed.len())
            },
            if changed.len() == 1 { "it cites" } else { "they cite" },
            crate::render::escape(&list.join("; "))
        ));
    }
    page.table(vehicle_parameter_table(&params, &cited));
    page.table(station_parameter_table(v, &params, &cited));
    page.table(station_provenance_table(&params, &cited));
    page.table_collapsed(
        &format!(
            "All {} parameters, one per line ({} assumed)",
            params.len(),
            n_assumed
        ),
        parameter_list_table(&params, &cited),
    );
    layout_figures(page, v)
}

/// Name, stations, DOFs, masses, seat frequency, track tension, damper value.
fn summary_table(s: &Study) -> Table {
    let v = s.vehicle;
    let n_left = v.side_stations(Side::Left).count();
    let n_right = v.side_stations(Side::Right).count();
    let mut t = Table::new(
        "vehicle_summary",
        "Vehicle summary",
        &["quantity", "value", "unit", "description"],
    );
    let g = v.gravity_m_per_s2.value;
    // A number in the value column, words in the description column, so
    // the value column of the CSV stays numeric.
    let mut row = |q: &str, c: Cell, u: &str| {
        let (value, words) = match c {
            Cell::Text(w) => (Cell::Blank, Cell::Text(w)),
            n => (n, Cell::Blank),
        };
        t.row(vec![Cell::text(q), value, Cell::text(u), words]);
    };
    row("name", Cell::text(&v.name), "");
    row(
        "road-wheel stations",
        Cell::text(format!(
            "{} ({n_left} left, {n_right} right)",
            v.stations.len()
        )),
        "",
    );
    row(
        "degrees of freedom (2N + 4)",
        Cell::Num(s.model.n_dofs() as f64, 0),
        "",
    );
    row(
        "hull (sprung) mass",
        Cell::Num(v.hull.mass_kg.value, 1),
        "kg",
    );
    row(
        "hull pitch inertia",
        Cell::Num(v.hull.pitch_inertia_kg_m2.value, 2),
        "kg·m²",
    );
    row(
        "hull roll inertia",
        Cell::Num(v.hull.roll_inertia_kg_m2.value, 2),
        "kg·m²",
    );
    row(
        "total mass (hull, seat, wheels)",
        Cell::Num(v.total_mass_kg(), 1),
        "kg",
    );
    row("total weight", Cell::Num(v.total_mass_kg() * g, 0), "N");
    row(
        "seat, uncoupled frequency",
        Cell::Num(v.seat.uncoupled_frequency_hz(), 3),
        "Hz",
    );
    let tt = match &v.track_tension {
        TrackTension::None => "none".to_string(),
        TrackTension::Parallel { stiffness_n_per_m } => format!(
            "parallel with each pad, {} N/m",
            grouped(stiffness_n_per_m.value, 0)
        ),
        TrackTension::Belt { tension_n, .. } => {
            format!("belt, tension {} N", grouped(tension_n.value, 0))
        }
    };
    row("track tension model", Cell::text(tt), "");
    row(
        "damper value in the linear model",
        Cell::text(v.linear_damping.as_str()),
        "",
    );
    t
}

/// The vehicle-wide parameters (everything outside `stations.`).
fn vehicle_parameter_table(params: &[ParameterRow], cited: &Cited) -> Table {
    let mut t = Table::new(
        "parameters_vehicle",
        "Vehicle-wide parameters with value, unit and provenance",
        &[
            "parameter",
            "value",
            "unit",
            "provenance",
            "the paper's value, where it differs",
        ],
    );
    for p in params.iter().filter(|p| !p.path.starts_with("stations.")) {
        t.row(vec![
            Cell::text(&p.path),
            Cell::Sig(p.value),
            Cell::text(p.unit),
            Cell::text(cited.provenance(p)),
            cited.differs(p).map_or(Cell::Blank, Cell::Sig),
        ]);
    }
    t
}

/// The values of the source a parameter cites: the built-in BMP-II, whose
/// values are the paper's, by parameter path.
pub struct Cited {
    paper: std::collections::HashMap<String, f64>,
}

impl Cited {
    /// The paper's values (the built-in vehicle's parameters).
    pub fn paper() -> Self {
        Self {
            paper: Vehicle::bmp2()
                .parameters()
                .into_iter()
                .map(|p| (p.path, p.value))
                .collect(),
        }
    }

    /// The paper's value of `p` when `p` cites the paper and its value
    /// differs from the paper's (relative difference above 1e-9).
    pub fn differs(&self, p: &ParameterRow) -> Option<f64> {
        let cites = p
            .source
            .as_deref()
            .is_some_and(|s| s.to_ascii_lowercase().contains("paper"));
        let v = *self.paper.get(&p.path)?;
        (cites && (p.value - v).abs() > 1e-9 * v.abs().max(f64::MIN_POSITIVE)).then_some(v)
    }

    /// The provenance as the file states it, marked when the value differs
    /// from the source it cites.
    pub fn provenance(&self, p: &ParameterRow) -> String {
        let src = p.source.as_deref().unwrap_or("(not stated)");
        match self.differs(p) {
            Some(v) => format!("{src}, CHANGED: the paper gives {}", significant(v)),
            None => src.to_string(),
        }
    }
}

/// Station matrix: one row per station, one column per field.
fn station_parameter_table(v: &Vehicle, params: &[ParameterRow], cited: &Cited) -> Table {
    let fields: Vec<(String, &'static str)> = {
        let mut f: Vec<(String, &'static str)> = Vec::new();
        for p in params.iter().filter(|p| p.path.starts_with("stations.")) {
            let field = p.path.splitn(3, '.').nth(2).unwrap_or("").to_string();
            if !f.iter().any(|(n, _)| *n == field) {
                f.push((field, p.unit));
            }
        }
        f
    };
    let mut header: Vec<String> = vec!["station".into(), "suspension type".into()];
    header.extend(fields.iter().map(|(f, u)| format!("{f} [{u}]")));
    header.push("differs from the paper (its value)".into());
    let hdr: Vec<&str> = header.iter().map(String::as_str).collect();
    let mut t = Table::new(
        "parameters_stations",
        "Station parameters (blank: the station has no such element, e.g. no damper)",
        &hdr,
    );
    for st in &v.stations {
        let prefix = format!("stations.{}.", st.name);
        let mut row = vec![Cell::text(&st.name), Cell::text(&st.suspension_type)];
        let mut changed = Vec::new();
        for (f, _) in &fields {
            let path = format!("{prefix}{f}");
            let p = params.iter().find(|p| p.path == path);
            if let Some(v) = p.and_then(|p| cited.differs(p)) {
                changed.push(format!("{f} ({})", significant(v)));
            }
            row.push(p.map_or(Cell::Blank, |p| Cell::Sig(p.value)));
        }
        row.push(if changed.is_empty() {
            Cell::Blank
        } else {
            Cell::text(changed.join("; "))
        });
        t.row(row);
    }
    t
}

/// Which stations share which provenance, field by field.
fn station_provenance_table(params: &[ParameterRow], cited: &Cited) -> Table {
    let mut groups: Vec<(String, String, Vec<String>)> = Vec::new();
    for p in params.iter().filter(|p| p.path.starts_with("stations.")) {
        let mut parts = p.path.splitn(3, '.');
        let (_, station, field) = (
            parts.next(),
            parts.next().unwrap_or(""),
            parts.next().unwrap_or(""),
        );
        let src = cited.provenance(p);
        match groups.iter_mut().find(|(f, s, _)| f == field && *s == src) {
            Some((_, _, list)) => list.push(station.to_string()),
            None => groups.push((field.to_string(), src, vec![station.to_string()])),
        }
    }
    let mut t = Table::new(
        "parameters_station_provenance",
        "Provenance of the station parameters",
        &["field", "provenance", "stations"],
    );
    for (f, src, list) in &groups {
        t.row(vec![
            Cell::text(f),
            Cell::text(src),
            Cell::text(list.join(" ")),
        ]);
    }
    t
}

/// Every parameter, one per line (also parameters.csv).
fn parameter_list_table(params: &[ParameterRow], cited: &Cited) -> Table {
    let mut t = Table::new(
        "parameters",
        "Every parameter, one per line, with value, unit and provenance",
        &[
            "parameter",
            "value",
            "unit",
            "provenance",
            "assumed",
            "the paper's value, where it differs",
        ],
    );
    for p in params {
        t.row(vec![
            Cell::text(&p.path),
            Cell::Sig(p.value),
            Cell::text(p.unit),
            Cell::text(cited.provenance(p)),
            Cell::text(if p.is_assumed() { "yes" } else { "no" }),
            cited.differs(p).map_or(Cell::Blank, Cell::Sig),
        ]);
    }
    t
}

/// The station layout: side and top views.
fn layout_figures(page: &mut Page, v: &Vehicle) -> Result<()> {
    page.p(
        "Station layout. x and y positions are the vehicle file's (x forward of the hull CG, y to the left); \
         the hull outline, heights and wheel size are schematic, since the model has no heights. \
         Stations are numbered front to rear, left L1…LN then right R1…RN (the paper's 1…2N); \
         the right track is staggered from the left, as on a torsion-bar vehicle.",
    );
    page.figures(
        vec![
            Figure {
                svg: drawings::side_view(v)?,
                caption: "Side view from the left: left road wheels solid, right ones dashed behind them; \
                          the line from each wheel to the hull is its arm, ending at the pivot where the paper's accelerometer sat."
                    .into(),
            },
            Figure {
                svg: drawings::top_view(v)?,
                caption: "Top view: road wheels on their tracks, the hull CG, the driver seat and extra sensor points."
                    .into(),
            },
        ],
        2,
    );
    Ok(())
}
