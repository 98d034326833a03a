//! Section 4: undamped and damped modes beside the paper's Table 4, and
//! drawings of the first mode shapes.

use anyhow::Result;
use trackride::model::{Dof, Model};

use super::title;
use crate::render::Source;
use crate::render::plots::{BarChart, BarGroup};
use crate::report::drawings;
use crate::report::html::{Cell, Figure, Page, Table};
use trackride::modal::{DampedMode, UndampedMode};
use trackride::study::{Study, Table4Match, match_table4};

fn second(model: &Model, shares: &[f64], dominant: Dof) -> String {
    let mut best: Option<Dof> = None;
    for j in model.dofs() {
        if j != dominant && best.is_none_or(|b| shares[j.index()] > shares[b.index()]) {
            best = Some(j);
        }
    }
    match best {
        Some(j) if shares[j.index()] >= 0.005 => format!(
            "{} {:.1} %",
            j.motion_name(&model.station_names),
            100.0 * shares[j.index()]
        ),
        _ => String::new(),
    }
}

fn short(label: &str, d: Dof, model: &Model) -> String {
    match d {
        Dof::HULL_BOUNCE => "bounce".into(),
        Dof::HULL_PITCH => "pitch".into(),
        Dof::HULL_ROLL => "roll".into(),
        Dof::SEAT_BOUNCE => "seat".into(),
        w => w
            .station()
            .and_then(|i| model.station_names.get(i))
            .cloned()
            .unwrap_or_else(|| label.to_string()),
    }
}

pub fn write(page: &mut Page, s: &Study) -> Result<()> {
    let model = &s.model;
    let und = &s.undamped;
    let dam = &s.damped;
    page.section("modes", title("modes"));
    page.p(&format!(
        "Undamped modes solve K φ = ω² M φ (mass-normalised φ); damped modes are the eigenvalues of the first-order system with the linear model's damping \
         ({} rates). Each mode is named by the DOF with the largest kinetic-energy share m_j φ_j².",
        s.vehicle.linear_damping.as_str()
    ));
    page.tables_row(vec![undamped_table(model, und), damped_table(dam)]);
    let matches = match_table4(model, und, dam);
    page.table(table4_table(&matches, und, dam));
    page.figures(vec![table4_chart(&matches, model, und)?], 1);
    page.table(participation_table(model, und));
    mode_shape_figures(page, s)
}

/// The undamped modes with their dominant and next-largest energy shares.
fn undamped_table(model: &Model, und: &[UndampedMode]) -> Table {
    let mut t = Table::new(
        "modes_undamped",
        "Undamped modes",
        &[
            "#",
            "frequency [Hz]",
            "mode",
            "energy share [%]",
            "next largest share",
        ],
    )
    .with_sources(&[None, Some(Source::Linear), None, None, None]);
    for (k, m) in und.iter().enumerate() {
        t.row(vec![
            Cell::Num((k + 1) as f64, 0),
            Cell::Num(m.frequency_hz, 3),
            Cell::text(&m.name),
            Cell::Num(100.0 * m.energy_share, 1),
            Cell::text(second(model, &m.energy_shares, m.dominant_dof)),
        ]);
    }
    t
}

/// The damped modes: damped and natural frequency, damping ratio.
fn damped_table(dam: &[DampedMode]) -> Table {
    let mut t = Table::new(
        "modes_damped",
        "Damped modes (complex eigenvalues of the first-order system)",
        &[
            "#",
            "damped frequency [Hz]",
            "undamped natural frequency [Hz]",
            "damping ratio ζ",
            "mode",
            "energy share [%]",
        ],
    )
    .with_sources(&[
        None,
        Some(Source::Linear),
        Some(Source::Linear),
        Some(Source::Linear),
        None,
        None,
    ]);
    for (k, m) in dam.iter().enumerate() {
        t.row(vec![
            Cell::Num((k + 1) as f64, 0),
            if m.oscillatory {
                Cell::Num(m.frequency_hz, 3)
            } else {
                Cell::Blank
            },
            Cell::Num(m.natural_frequency_hz, 3),
            Cell::Num(m.damping_ratio, 4),
            Cell::text(if m.oscillatory {
                m.name.clone()
            } else {
                format!("{} (non-oscillatory)", m.name)
            }),
            Cell::Num(100.0 * m.energy_share, 1),
        ]);
    }
    t
}

/// The paper's Table 4 beside the matching modes.
fn table4_table(matches: &[Table4Match], und: &[UndampedMode], dam: &[DampedMode]) -> Table {
    let mut t = Table::new(
        "modes_table4",
        "Paper Table 4 beside the matching trackride modes (clusters of equal-frequency modes matched by the share of the named DOF)",
        &[
            "paper mode",
            "paper Table 4 [Hz]",
            "trackride undamped mode",
            "undamped [Hz]",
            "undamped vs paper",
            "damped [Hz]",
            "damping ratio ζ",
            "damped vs paper",
        ],
    )
    .with_sources(&[
        None,
        Some(Source::PaperSimulated),
        None,
        Some(Source::Linear),
        None,
        Some(Source::Linear),
        Some(Source::Linear),
        None,
    ]);
    for r in matches {
        let u = r.undamped.map(|i| &und[i]);
        let d = r.damped.map(|i| &dam[i]);
        t.row(vec![
            Cell::text(r.label),
            Cell::Num(r.paper_hz, 2),
            Cell::text(r.undamped_name.clone().unwrap_or_default()),
            Cell::opt(u.map(|m| m.frequency_hz), 3),
            Cell::diff(u.map(|m| m.frequency_hz), Some(r.paper_hz)),
            Cell::opt(d.map(|m| m.frequency_hz), 3),
            Cell::opt(d.map(|m| m.damping_ratio), 4),
            Cell::diff(d.map(|m| m.frequency_hz), Some(r.paper_hz)),
        ]);
    }
    t.note(format!(
        "Road wheels of equal mass and rate hop at one frequency, so the solver's modes there are an arbitrary mixture of them: \
         modes within {} % in frequency are matched as one cluster (a row's share of it is the sum over its modes, the same for any mixture), \
         each cluster answers at most as many rows as it has modes, a row only a cluster in which its wheel is a member \
         (at least a third of the largest share), and each mode one row. A matched mode is named by its member wheels; \
         a degenerate cluster by its wheels, frequency and number of modes. The wheel participation table below shows the mixture.",
        100.0 * trackride::study::DEGENERATE_REL_GAP
    ));
    t
}

/// Bar chart of the undamped natural frequencies beside Table 4.
fn table4_chart(matches: &[Table4Match], model: &Model, und: &[UndampedMode]) -> Result<Figure> {
    let chart = BarChart {
        id: "plot-modes-table4".into(),
        title: "Natural frequencies: trackride vs the paper's Table 4".into(),
        y_label: "frequency [Hz]".into(),
        x_label: "mode (hull bounce, pitch, roll, seat, then wheel stations)".into(),
        categories: matches
            .iter()
            .map(|r| short(r.label, r.dof, model))
            .collect(),
        groups: vec![
            BarGroup::of(
                Source::Linear,
                matches
                    .iter()
                    .map(|r| r.undamped.map(|i| und[i].frequency_hz))
                    .collect(),
            )
            .label_as("trackride linear, undamped"),
            BarGroup::of(
                Source::PaperSimulated,
                matches.iter().map(|r| Some(r.paper_hz)).collect(),
            )
            .label_as("paper simulated (Table 4)"),
        ],
        size: (1270, 400),
    };
    Ok(Figure {
        svg: chart.render()?,
        caption: "Undamped natural frequencies beside Table 4. The hull modes are in the right range but in another order \
                  (the paper's roll is its lowest mode); the paper's wheel-hop frequencies are 2–4 times the model's."
            .into(),
    })
}

/// Drawings of every undamped mode shape, as small multiples.
fn mode_shape_figures(page: &mut Page, s: &Study) -> Result<()> {
    let und = &s.undamped;
    page.p(&format!(
        "All {} mode shapes, displacements exaggerated (the largest drawn displacement is 0.35 m). \
         Roll modes are drawn from the rear, the others from the left side; dashed grey is the static position of the hull, the wheels and the seat.",
        und.len()
    ));
    let mut figs = Vec::new();
    for (k, m) in und.iter().enumerate() {
        figs.push(Figure {
            svg: drawings::mode_shape(s.vehicle, k, m)?,
            caption: format!(
                "Mode {}: {} at {:.3} Hz ({:.0} % of the kinetic energy; {}).",
                k + 1,
                m.name,
                m.frequency_hz,
                100.0 * m.energy_share,
                if drawings::is_roll_mode(m) {
                    "rear view"
                } else {
                    "side view"
                }
            ),
        });
    }
    page.figures(figs, 4);
    Ok(())
}

/// Kinetic-energy share of every wheel in the modes the wheels dominate:
/// how the solver mixed the repeated wheel modes.
fn participation_table(model: &Model, und: &[UndampedMode]) -> Table {
    let names = &model.station_names;
    let mut header: Vec<String> = vec!["#".into(), "frequency [Hz]".into()];
    header.extend(names.iter().map(|n| format!("{n} [%]")));
    header.push("hull and seat [%]".into());
    let hdr: Vec<&str> = header.iter().map(String::as_str).collect();
    let mut t = Table::new(
        "modes_wheel_participation",
        "Wheel participation: kinetic-energy share of each DOF in the modes whose energy is mostly in the wheels",
        &hdr,
    );
    for (k, m) in und.iter().enumerate() {
        let wheels: f64 = (0..names.len())
            .map(|i| m.energy_shares[Dof::wheel(i).index()])
            .sum();
        if wheels < 0.5 {
            continue;
        }
        let mut row = vec![Cell::Num((k + 1) as f64, 0), Cell::Num(m.frequency_hz, 3)];
        for i in 0..names.len() {
            row.push(Cell::Num(100.0 * m.energy_shares[Dof::wheel(i).index()], 0));
        }
        row.push(Cell::Num(100.0 * (1.0 - wheels), 0));
        t.row(row);
    }
    t.note(
        "Modes of one frequency (equal wheels) are an arbitrary mixture of one another: only their sum over the cluster is defined, \
         which is what the Table 4 matching above uses.",
    );
    t
}
