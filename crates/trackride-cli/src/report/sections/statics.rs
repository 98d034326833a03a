//! Section 3: static wheel loads beside the paper's weighbridge Table 6.

use anyhow::Result;
use trackride::paper;
use trackride::vehicle::Side;

use super::title;
use crate::render::Source;
use crate::render::grouped;
use crate::render::plots::{BarChart, BarGroup, palette};
use crate::report::html::{Cell, Figure, Page, Table};
use trackride::study::{Study, table6};

pub fn write(page: &mut Page, s: &Study) -> Result<()> {
    let v = s.vehicle;
    page.section("static", title("static"));
    page.p(&format!(
        "Equilibrium under gravity (K q = −m g, g = {} m/s²) and the load under each road wheel (track pad plus the parallel track-tension spring), \
         beside the paper's weighbridge loads (Table 6, one side, stations 1–6). Each side's k-th station is compared with the paper's station k.",
        v.gravity_m_per_s2.value
    ));
    page.tables_row(vec![loads_table(s), totals_table(s)]);
    page.figures(vec![loads_chart(s)?], 1);
    Ok(())
}

/// Static wheel load, suspension force and deflections per station beside Table 6.
fn loads_table(s: &Study) -> Table {
    let (v, sol) = (s.vehicle, &s.statics);
    let mut t = Table::new(
        "static_loads",
        "Static wheel loads vs the paper's Table 6",
        &[
            "station",
            "paper no.",
            "wheel load [N]",
            "paper Table 6 [N]",
            "difference",
            "suspension force [N]",
            "suspension deflection [mm]",
            "pad deflection [mm]",
        ],
    )
    .with_sources(&[
        None,
        None,
        Some(Source::Linear),
        Some(Source::PaperExperimental),
        None,
        Some(Source::Linear),
        Some(Source::Linear),
        Some(Source::Linear),
    ]);
    for (i, st) in sol.stations.iter().enumerate() {
        let p = table6(v, i);
        t.row(vec![
            Cell::text(&st.name),
            Cell::Num(st.number as f64, 0),
            Cell::Num(st.wheel_load_n, 0),
            Cell::opt(p, 0),
            Cell::diff(Some(st.wheel_load_n), p),
            Cell::Num(st.suspension_force_n, 0),
            Cell::Num(1e3 * st.suspension_deflection_m, 1),
            Cell::Num(1e3 * st.ground_deflection_m, 1),
        ]);
    }
    t
}

/// Weight, sum of wheel loads, per side and the paper's one-side total.
fn totals_table(s: &Study) -> Table {
    let sol = &s.statics;
    let side_sum = |side: Side| -> f64 {
        sol.stations
            .iter()
            .filter(|x| x.side == side)
            .map(|x| x.wheel_load_n)
            .sum()
    };
    let paper_side: f64 = paper::TABLE6_STATIC_WHEEL_LOADS_N.iter().sum();
    let mut t = Table::new(
        "static_totals",
        "Static totals",
        &["quantity", "value [N]", "note"],
    );
    t.row(vec![
        Cell::text("total weight g Σm"),
        Cell::Num(sol.total_weight_n, 0),
        Cell::text(format!(
            "{} kg",
            grouped(sol.total_weight_n / s.model.gravity_m_per_s2, 1)
        )),
    ]);
    t.row(vec![
        Cell::text("sum of all wheel loads"),
        Cell::Num(sol.sum_wheel_loads_n, 0),
        Cell::text("equals the weight at equilibrium"),
    ]);
    t.row(vec![
        Cell::text("left side"),
        Cell::Num(side_sum(Side::Left), 0),
        Cell::Blank,
    ]);
    t.row(vec![
        Cell::text("right side"),
        Cell::Num(side_sum(Side::Right), 0),
        Cell::Blank,
    ]);
    t.row(vec![
        Cell::text("paper Table 6, one side"),
        Cell::Num(paper_side, 0),
        Cell::text(format!(
            "{} N for both sides if they carry the same; half the weight is {} N",
            grouped(2.0 * paper_side, 0),
            grouped(0.5 * sol.total_weight_n, 0)
        )),
    ]);
    t
}

/// Bar chart of the static wheel loads per station, both sides and Table 6.
fn loads_chart(s: &Study) -> Result<Figure> {
    let (v, sol) = (s.vehicle, &s.statics);
    let n = v
        .side_stations(Side::Left)
        .count()
        .max(v.side_stations(Side::Right).count())
        .max(paper::TABLE6_STATIC_WHEEL_LOADS_N.len());
    let per_side = |side: Side| -> Vec<Option<f64>> {
        let loads: Vec<f64> = sol
            .stations
            .iter()
            .filter(|x| x.side == side)
            .map(|x| x.wheel_load_n)
            .collect();
        (0..n).map(|k| loads.get(k).copied()).collect()
    };
    let chart = BarChart {
        id: "plot-static-loads".into(),
        title: "Static wheel load per station: trackride vs weighbridge (Table 6)".into(),
        y_label: "wheel load [N]".into(),
        x_label: "station, front to rear (k-th of each side)".into(),
        categories: (1..=n).map(|k| k.to_string()).collect(),
        groups: vec![
            BarGroup {
                label: "trackride linear, left".into(),
                color: Source::Linear.color(),
                values: per_side(Side::Left),
                intervals: Vec::new(),
            },
            BarGroup {
                label: "trackride linear, right".into(),
                color: palette::LINEAR_LIGHT,
                values: per_side(Side::Right),
                intervals: Vec::new(),
            },
            BarGroup::of(
                Source::PaperExperimental,
                (0..n)
                    .map(|k| paper::TABLE6_STATIC_WHEEL_LOADS_N.get(k).copied())
                    .collect(),
            ),
        ],
        size: (1270, 400),
    };
    Ok(Figure {
        svg: chart.render()?,
        caption: "Static wheel loads. With equal wheel rates the linear model spreads the weight by station position; \
                  the weighbridge readings (paper experimental) rise to station 3 and fall to 1,815 N at station 6."
            .into(),
    })
}
