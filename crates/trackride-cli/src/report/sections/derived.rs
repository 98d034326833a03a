//! Section 2: suspension rates from geometry (Eqs. 1–3) beside the values
//! used and the paper's stated values.

use trackride::paper;
use trackride::vehicle::{Station, Vehicle};

use super::title;
use crate::render::Source;
use crate::report::html::{Cell, Page, Table};
use trackride::study::{Study, suspension_types, table1_row};

fn names(list: &[&Station]) -> String {
    list.iter()
        .map(|s| s.name.as_str())
        .collect::<Vec<_>>()
        .join(" ")
}

pub fn write(page: &mut Page, s: &Study) {
    let v = s.vehicle;
    page.section("derived", title("derived"));
    page.p(
        "Springs: torsion-bar rate k_θ = G π d⁴ / (32 l) (Eq. 1) and wheel rate k = k_θ / (R cos ϕ)² (Eq. 2). \
         Dampers: suspension ratio N = a sin α / (R cos θ) and wheel rate c = c_c N² (Eq. 3). \
         The geometry comes from the vehicle file (as the rate's source or as a comparison-only geometry_check).",
    );
    page.table(spring_table(v));
    page.table(damper_table(v));
}

/// Torsion-bar wheel rates from geometry (Eqs. 1–2) beside the value used and the paper's.
fn spring_table(v: &Vehicle) -> Table {
    let mut t = Table::new(
        "derived_springs",
        "Torsion-bar wheel rates: Eq. 1–2 from geometry vs the value used vs the paper",
        &[
            "suspension type",
            "stations",
            "d [m]",
            "l [m]",
            "G [GPa]",
            "R [m]",
            "ϕ [deg]",
            "k_θ Eq. 1 [N·m/rad]",
            "k Eq. 2 [N/m]",
            "k used [N/m]",
            "used vs Eq. 2",
            "paper stated k [N/m]",
            "used from",
        ],
    )
    .with_sources(&[
        None,
        None,
        None,
        None,
        None,
        None,
        None,
        Some(Source::Linear),
        Some(Source::Linear),
        Some(Source::Linear),
        None,
        Some(Source::PaperSimulated),
        None,
    ]);
    for (name, list) in suspension_types(v) {
        let sp = &list[0].spring;
        let g = sp.geometry.as_ref();
        let kg = g.map(|g| g.wheel_rate_n_per_m());
        let used = sp.wheel_rate_n_per_m.value;
        t.row(vec![
            Cell::text(&name),
            Cell::text(names(&list)),
            Cell::opt(g.map(|g| g.bar_diameter_m.value), 3),
            Cell::opt(g.map(|g| g.bar_length_m.value), 3),
            Cell::opt(g.map(|g| g.shear_modulus_pa.value / 1e9), 1),
            Cell::opt(g.map(|g| g.arm_length_m.value), 3),
            Cell::opt(g.map(|g| g.arm_angle_rad.value.to_degrees()), 1),
            Cell::opt(g.map(|g| g.torsional_rate_n_m_per_rad()), 0),
            Cell::opt(kg, 0),
            Cell::Num(used, 0),
            Cell::diff(Some(used), kg),
            Cell::Num(paper::STATED_TORSION_BAR_WHEEL_RATE_N_PER_M, 0),
            Cell::text(format!(
                "{} ({})",
                sp.origin.as_str(),
                sp.wheel_rate_n_per_m.source_or_unstated()
            )),
        ]);
    }
    t
}

/// Damper wheel rates from geometry and the stated ratio (Eq. 3) beside the
/// values used and the paper's Table 1.
fn damper_table(v: &Vehicle) -> Table {
    let mut t = Table::new(
        "derived_dampers",
        "Damper wheel rates: Eq. 3 from geometry and from the stated ratio vs the values used vs the paper's Table 1",
        &[
            "suspension type",
            "stations",
            "c_c [N·s/m]",
            "a [m]",
            "α [deg]",
            "N geometry",
            "N stated",
            "c Eq. 3, N geometry [N·s/m]",
            "c Eq. 3, N stated [N·s/m]",
            "c compression used [N·s/m]",
            "c rebound used [N·s/m]",
            "linear model [N·s/m]",
            "paper Table 1 compression [N·s/m]",
            "paper Table 1 tension [N·s/m]",
        ],
    )
    .with_sources(&[
        None,
        None,
        None,
        None,
        None,
        Some(Source::Linear),
        None,
        Some(Source::Linear),
        Some(Source::Linear),
        Some(Source::Nonlinear),
        Some(Source::Nonlinear),
        Some(Source::Linear),
        Some(Source::PaperSimulated),
        Some(Source::PaperSimulated),
    ]);
    for (name, list) in suspension_types(v) {
        t.row(damper_row(v, &name, &list));
    }
    t.note(format!(
        "The linear model uses the {} rate at each station; the nonlinear model uses compression when the suspension compresses and rebound when it extends.",
        v.linear_damping.as_str()
    ));
    t
}

/// One suspension type's row of the damper table (blank but for the zero
/// rates used when the type has no damper).
fn damper_row(v: &Vehicle, name: &str, list: &[&Station]) -> Vec<Cell> {
    let p1 = table1_row(v, list);
    let Some(d) = &list[0].damper else {
        // No damper: the rates used are zero (a number, so the CSV column stays numeric).
        return vec![
            Cell::text(format!("{name} (no damper)")),
            Cell::text(names(list)),
            Cell::Blank,
            Cell::Blank,
            Cell::Blank,
            Cell::Blank,
            Cell::Blank,
            Cell::Blank,
            Cell::Blank,
            Cell::Num(0.0, 0),
            Cell::Num(0.0, 0),
            Cell::Num(0.0, 2),
            Cell::Blank,
            Cell::Blank,
        ];
    };
    let g = d.geometry.as_ref();
    let stated_n = g
        .and_then(|g| g.stated_suspension_ratio.as_ref())
        .map(|n| n.value);
    vec![
        Cell::text(name),
        Cell::text(names(list)),
        Cell::opt(g.map(|g| g.coefficient_compression_n_s_per_m.value), 0),
        Cell::opt(g.map(|g| g.lever_length_m.value), 3),
        Cell::opt(g.map(|g| g.damper_arm_angle_rad.value.to_degrees()), 1),
        Cell::opt(g.map(|g| g.suspension_ratio()), 4),
        Cell::opt(stated_n, 3),
        Cell::opt(g.map(|g| g.compression_wheel_rate_n_s_per_m()), 2),
        Cell::opt(
            g.zip(stated_n).map(|(g, n)| {
                trackride::vehicle::derived::damper_wheel_rate_n_s_per_m(
                    g.coefficient_compression_n_s_per_m.value,
                    n,
                )
            }),
            2,
        ),
        Cell::Num(d.compression_n_s_per_m.value, 2),
        Cell::Num(d.rebound_n_s_per_m.value, 2),
        Cell::Num(v.linear_damping.pick(d), 2),
        Cell::opt(p1.map(|p| p.0), 2),
        Cell::opt(p1.map(|p| p.1), 2),
    ]
}
