//! `trackride modal`: undamped and damped modes beside the paper's Table 4.

use anyhow::Result;
use serde::Serialize;
use trackride::modal::{DampedMode, UndampedMode};
use trackride::model::Dof;
use trackride::{Model, Vehicle, modal};

use super::{pct, print_json};
use crate::table::{Align, Table};

pub fn run(v: &Vehicle, json: bool, plot: &super::plot::PlotArg) -> Result<()> {
    plot.check()?;
    let model = Model::from_vehicle(v);
    let und = modal::undamped(&model)?;
    let dam = modal::damped(&model)?;
    let plotted = match &plot.plot {
        Some(_) => plot.write(&modes_svg(v, &dam)?)?,
        None => None,
    };
    let matches: Vec<(&str, f64, Option<usize>, Option<String>)> =
        trackride::study::match_table4(&model, &und, &dam)
            .into_iter()
            .map(|m| (m.label, m.paper_hz, m.undamped, m.undamped_name))
            .collect();
    if json {
        return modes_json(v, &model, &und, &dam, &matches);
    }
    outln!("Modes of {} ({} DOF)\n", v.name, model.n_dofs());
    outln!("Undamped: K φ = ω² M φ; named by the DOF with the largest kinetic-energy share");
    out!("{}", undamped_table(&model, &und).render());
    outln!(
        "\nDamped: eigenvalues of the first-order system (linear damping: {} rates)",
        v.linear_damping.as_str()
    );
    out!("{}", damped_table(&dam).render());
    outln!(
        "\nPaper Table 4 beside the matching computed undamped mode (largest share of the named DOF)"
    );
    out!("{}", table4_table(&matches, &und).render());
    outln!(
        "\nnote: Table 4's wheel-hop frequencies (13.9–16.9 Hz) cannot come from Tables 2–3: with those masses and \
         rates the wheels hop at 3–7 Hz. See README \"Differences from the paper\"."
    );
    if let Some(p) = plotted {
        outln!("\nwrote {}", p.display());
    }
    Ok(())
}

/// `--plot`: the damped modes as damping ratio against natural frequency,
/// grouped by the DOF that dominates each (hull, seat, road wheels).
fn modes_svg(v: &Vehicle, dam: &[modal::DampedMode]) -> Result<String> {
    use crate::render::plots::{HLine, PointSet, Scale, Shape, XyPlot, palette};
    use trackride::dof::Dof;
    let mut p = XyPlot::new(
        "plot-modes",
        &format!("Damped modes of {}", v.name),
        "natural frequency [Hz]",
        "damping ratio [%]",
    );
    p.x_scale = Scale::Log;
    p.size = (760, 380);
    type Group = (&'static str, fn(Dof) -> bool, Shape);
    let groups: [Group; 3] = [
        (
            "hull bounce, pitch, roll",
            |d| d == Dof::HULL_BOUNCE || d == Dof::HULL_PITCH || d == Dof::HULL_ROLL,
            Shape::Dot,
        ),
        ("driver seat", |d| d == Dof::SEAT_BOUNCE, Shape::Dot),
        ("road wheels", |d| d.station().is_some(), Shape::Ring),
    ];
    for (i, (label, member, shape)) in groups.iter().enumerate() {
        let pts: Vec<(f64, f64)> = dam
            .iter()
            .filter(|m| m.oscillatory && member(m.dominant_dof))
            .map(|m| (m.natural_frequency_hz, 100.0 * m.damping_ratio))
            .collect();
        if !pts.is_empty() {
            p.points
                .push(PointSet::new(*label, super::plot::COLORS[i], *shape, pts).radius(4));
        }
    }
    p.hlines.push(HLine {
        label: "critical damping (100 %)".into(),
        color: palette::GHOST,
        y: 100.0,
        dashed: true,
    });
    p.render()
}

/// Table 4 rows: paper label, paper frequency (Hz), matching undamped mode
/// and its name by its cluster's members (a repeated wheel mode is named
/// by its whole group, never by one arbitrary wheel).
type Table4Rows<'a> = [(&'a str, f64, Option<usize>, Option<String>)];

/// An undamped mode of `--json` (the engine's [`UndampedMode`] without ω and the DOF index).
#[derive(Serialize)]
struct UndampedJson<'a> {
    frequency_hz: f64,
    name: &'a str,
    energy_share: f64,
    shape: &'a [f64],
    energy_shares: &'a [f64],
}

/// A damped mode of `--json` (the engine's [`DampedMode`] without the DOF index and shares).
#[derive(Serialize)]
struct DampedJson<'a> {
    frequency_hz: f64,
    natural_frequency_hz: f64,
    damping_ratio: f64,
    oscillatory: bool,
    /// `[re, im]`, 1/s.
    eigenvalue: [f64; 2],
    name: &'a str,
    energy_share: f64,
}

/// A row of the paper's Table 4 beside the matching undamped mode.
#[derive(Serialize)]
struct Table4Json<'a> {
    paper_mode: &'a str,
    paper_frequency_hz: f64,
    computed_mode: Option<&'a str>,
    computed_frequency_hz: Option<f64>,
}

/// `trackride modal --json` (keys print in alphabetical order, see [`print_json`]).
#[derive(Serialize)]
struct ModesJson<'a> {
    vehicle: &'a str,
    dofs: &'a [String],
    undamped: Vec<UndampedJson<'a>>,
    damped: Vec<DampedJson<'a>>,
    paper_table4: Vec<Table4Json<'a>>,
    warnings: Vec<String>,
}

/// `--json`: the modes and the Table 4 match as one JSON document.
fn modes_json(
    v: &Vehicle,
    model: &Model,
    und: &[UndampedMode],
    dam: &[DampedMode],
    matches: &Table4Rows,
) -> Result<()> {
    let undamped = und
        .iter()
        .map(|m| UndampedJson {
            frequency_hz: m.frequency_hz,
            name: &m.name,
            energy_share: m.energy_share,
            shape: &m.shape,
            energy_shares: &m.energy_shares,
        })
        .collect();
    let damped = dam
        .iter()
        .map(|m| DampedJson {
            frequency_hz: m.frequency_hz,
            natural_frequency_hz: m.natural_frequency_hz,
            damping_ratio: m.damping_ratio,
            oscillatory: m.oscillatory,
            eigenvalue: [m.eigenvalue.re, m.eigenvalue.im],
            name: &m.name,
            energy_share: m.energy_share,
        })
        .collect();
    let paper_table4 = matches
        .iter()
        .map(|(paper_mode, paper_frequency_hz, idx, name)| Table4Json {
            paper_mode,
            paper_frequency_hz: *paper_frequency_hz,
            computed_mode: name
                .as_deref()
                .or_else(|| idx.map(|i| und[i].name.as_str())),
            computed_frequency_hz: idx.map(|i| und[i].frequency_hz),
        })
        .collect();
    print_json(&ModesJson {
        vehicle: &v.name,
        dofs: &model.dof_ids,
        undamped,
        damped,
        paper_table4,
        warnings: trackride::study::vehicle_warnings(v)?,
    })
}

/// The undamped modes with their energy shares.
fn undamped_table(model: &Model, und: &[UndampedMode]) -> Table {
    let mut t = Table::new(
        &["#", "frequency Hz", "mode", "energy share", "next largest"],
        &[
            Align::Right,
            Align::Right,
            Align::Left,
            Align::Right,
            Align::Left,
        ],
    );
    for (k, m) in und.iter().enumerate() {
        t.row(vec![
            (k + 1).to_string(),
            format!("{:.3}", m.frequency_hz),
            m.name.clone(),
            format!("{:.1} %", 100.0 * m.energy_share),
            second(model, &m.energy_shares, m.dominant_dof),
        ]);
    }
    t
}

/// The damped modes: damped and undamped frequency, damping ratio.
fn damped_table(dam: &[DampedMode]) -> Table {
    let mut t = Table::new(
        &[
            "#",
            "damped Hz",
            "undamped Hz",
            "damping ratio",
            "mode",
            "energy share",
        ],
        &[
            Align::Right,
            Align::Right,
            Align::Right,
            Align::Right,
            Align::Left,
            Align::Right,
        ],
    );
    for (k, m) in dam.iter().enumerate() {
        t.row(vec![
            (k + 1).to_string(),
            if m.oscillatory {
                format!("{:.3}", m.frequency_hz)
            } else {
                "—".into()
            },
            format!("{:.3}", m.natural_frequency_hz),
            format!("{:.4}", m.damping_ratio),
            if m.oscillatory {
                m.name.clone()
            } else {
                format!("{} (non-oscillatory)", m.name)
            },
            format!("{:.1} %", 100.0 * m.energy_share),
        ]);
    }
    t
}

/// Paper Table 4 beside the matching undamped modes.
fn table4_table(matches: &Table4Rows, und: &[UndampedMode]) -> Table {
    let mut t = Table::new(
        &[
            "paper mode",
            "paper Hz",
            "computed mode",
            "computed Hz",
            "difference",
        ],
        &[
            Align::Left,
            Align::Right,
            Align::Left,
            Align::Right,
            Align::Right,
        ],
    );
    for (label, paper_hz, idx, name) in matches {
        let idx = *idx;
        t.row(vec![
            label.to_string(),
            format!("{paper_hz:.2}"),
            name.clone()
                .or_else(|| idx.map(|i| und[i].name.clone()))
                .unwrap_or_else(|| "—".into()),
            idx.map_or("—".into(), |i| format!("{:.3}", und[i].frequency_hz)),
            idx.map_or("—".into(), |i| pct(und[i].frequency_hz, *paper_hz)),
        ]);
    }
    t
}

/// The second-largest energy share, as "name share".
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
