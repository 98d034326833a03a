//! `trackride params`: suspension rates from geometry (Eqs. 1–3) beside the values used.

use anyhow::Result;
use std::collections::BTreeMap;

use serde::Serialize;
use trackride::paper;
use trackride::vehicle::{
    Damper, DamperGeometry, RateOrigin, Spring, Station, TorsionBar, Vehicle,
};

use super::{grouped, pct, print_json};
use crate::table::{Align, Table};

pub fn run(v: &Vehicle, json: bool) -> Result<()> {
    if json {
        return print_json(&to_json(v));
    }
    outln!(
        "Suspension parameters of {} (wheel rates; paper Eqs. 1–3)\n",
        v.name
    );
    outln!(
        "Springs: torsion bar k_θ = G π d⁴ / (32 l) (Eq. 1), wheel rate k = k_θ / (R cos ϕ)² (Eq. 2)"
    );
    out!("{}", spring_table(v).render());
    characteristics(v);
    outln!(
        "\nDampers: suspension ratio N = a sin α / (R cos θ), wheel rate c = c_c N² (Eq. 3); the linear model uses the {} rate",
        v.linear_damping.as_str()
    );
    out!("{}", damper_table(v).render());
    let notes = notes(v);
    if !notes.is_empty() {
        outln!("\nNotes:");
        for n in notes {
            outln!("- {n}");
        }
    }
    Ok(())
}

/// Per station: the wheel rate from the torsion-bar geometry beside the one used.
fn spring_table(v: &Vehicle) -> Table {
    let mut t = Table::new(
        &[
            "station",
            "type",
            "k_θ geometry N·m/rad",
            "k geometry N/m",
            "k used N/m",
            "used vs geometry",
            "used from",
            "source",
        ],
        &[
            Align::Left,
            Align::Left,
            Align::Right,
            Align::Right,
            Align::Right,
            Align::Right,
            Align::Left,
            Align::Left,
        ],
    );
    for s in &v.stations {
        let (kt, kg) = spring_geometry(&s.spring);
        let used = s.spring.wheel_rate_n_per_m.value;
        t.row(vec![
            s.name.clone(),
            s.suspension_type.clone(),
            kt.map_or("—".into(), |x| grouped(x, 0)),
            kg.map_or("—".into(), |x| grouped(x, 0)),
            grouped(used, 0),
            kg.map_or("—".into(), |g| pct(used, g)),
            s.spring.origin.as_str().into(),
            s.spring.wheel_rate_n_per_m.source_or_unstated().into(),
        ]);
    }
    t
}

/// Per station: the damper wheel rates from geometry (Eq. 3) beside the ones used.
fn damper_table(v: &Vehicle) -> Table {
    let mut t = Table::new(
        &[
            "station",
            "type",
            "N geometry",
            "N stated",
            "c geometry N·s/m",
            "c from stated N",
            "c comp used",
            "c reb used",
            "linear",
            "source",
        ],
        &[
            Align::Left,
            Align::Left,
            Align::Right,
            Align::Right,
            Align::Right,
            Align::Right,
            Align::Right,
            Align::Right,
            Align::Right,
            Align::Left,
        ],
    );
    for s in &v.stations {
        t.row(damper_row(v, s));
    }
    t
}

/// One station's row of the damper table.
fn damper_row(v: &Vehicle, s: &Station) -> Vec<String> {
    let Some(d) = &s.damper else {
        return vec![
            s.name.clone(),
            s.suspension_type.clone(),
            "—".into(),
            "—".into(),
            "—".into(),
            "—".into(),
            "none".into(),
            "none".into(),
            "0".into(),
            "no damper at this station".into(),
        ];
    };
    let g = d.geometry.as_ref();
    vec![
        s.name.clone(),
        s.suspension_type.clone(),
        g.map_or("—".into(), |g| format!("{:.4}", g.suspension_ratio())),
        g.and_then(|g| g.stated_suspension_ratio.as_ref())
            .map_or("—".into(), |n| format!("{}", n.value)),
        g.map_or("—".into(), |g| {
            grouped(g.compression_wheel_rate_n_s_per_m(), 2)
        }),
        g.and_then(stated_ratio_rate)
            .map_or("—".into(), |c| grouped(c, 2)),
        grouped(d.compression_n_s_per_m.value, 2),
        grouped(d.rebound_n_s_per_m.value, 2),
        grouped(v.linear_damping.pick(d), 2),
        d.compression_n_s_per_m.source_or_unstated().into(),
    ]
}

/// The parameters of nonlinear spring characteristics, as their element
/// files list them (nothing for linear springs).
fn characteristics(v: &Vehicle) {
    let mut t = Table::new(
        &["station", "type", "parameter", "value", "unit", "source"],
        &[
            Align::Left,
            Align::Left,
            Align::Left,
            Align::Right,
            Align::Left,
            Align::Left,
        ],
    );
    let mut any = false;
    for s in &v.stations {
        for p in s.spring.law.parameters() {
            any = true;
            t.row(vec![
                s.name.clone(),
                s.suspension_type.clone(),
                p.name,
                if p.value.abs() >= 100.0 {
                    grouped(p.value, 0)
                } else {
                    format!("{}", (p.value * 1e9).round() / 1e9)
                },
                p.unit.into(),
                p.source.unwrap_or_else(|| "—".into()),
            ]);
        }
    }
    if any {
        outln!("\nNonlinear spring characteristics (the linear model uses the tangent rate as k):");
        out!("{}", t.render());
    }
}

/// (k_θ, k) from the torsion-bar geometry, if the file has it.
fn spring_geometry(s: &Spring) -> (Option<f64>, Option<f64>) {
    match &s.geometry {
        Some(g) => (
            Some(g.torsional_rate_n_m_per_rad()),
            Some(g.wheel_rate_n_per_m()),
        ),
        None => (None, None),
    }
}

/// Eq. 3 with the stated (rounded) suspension ratio.
fn stated_ratio_rate(g: &DamperGeometry) -> Option<f64> {
    g.stated_suspension_ratio.as_ref().map(|n| {
        trackride::vehicle::derived::damper_wheel_rate_n_s_per_m(
            g.coefficient_compression_n_s_per_m.value,
            n.value,
        )
    })
}

/// Discrepancies between geometry and values used, worth a sentence each.
fn notes(v: &Vehicle) -> Vec<String> {
    let mut out = Vec::new();
    let mut seen = Vec::new();
    for s in &v.stations {
        if seen.contains(&s.suspension_type) {
            continue;
        }
        seen.push(s.suspension_type.clone());
        if let (RateOrigin::Scaled, Some((reference, stated))) =
            (s.spring.origin, &s.spring.reference)
        {
            let kg = s
                .spring
                .geometry
                .as_ref()
                .map_or(0.0, |g| g.wheel_rate_n_per_m());
            let k_ref = reference.wheel_rate_n_per_m();
            out.push(format!(
                "`{}`: the stated {} N/m ({}) belongs to reference_geometry (Eq. 2: {} N/m) and is scaled by Eq. 2 to torsion_bar (Eq. 2: {} N/m): × {:.4}, {} N/m used; editing torsion_bar moves the rate (as d⁴ / l).",
                s.suspension_type,
                grouped(stated.value, 0),
                stated.source_or_unstated(),
                grouped(k_ref, 0),
                grouped(kg, 0),
                kg / k_ref,
                grouped(s.spring.wheel_rate_n_per_m.value, 0),
            ));
        } else if let (_, Some(kg)) = spring_geometry(&s.spring) {
            let used = s.spring.wheel_rate_n_per_m.value;
            if (used - kg).abs() > 0.01 * kg {
                out.push(format!(
                    "`{}`: Eq. 2 with the stated geometry gives {} N/m, but {} N/m is used ({}); the stated value is {} the geometry. The geometry is for comparison only (geometry_check): editing it changes nothing.",
                    s.suspension_type,
                    grouped(kg, 0),
                    grouped(used, 0),
                    s.spring.wheel_rate_n_per_m.source_or_unstated(),
                    pct(used, kg)
                ));
            }
        }
        if let Some(Damper {
            geometry: Some(g),
            compression_n_s_per_m,
            ..
        }) = &s.damper
        {
            let cg = g.compression_wheel_rate_n_s_per_m();
            if let Some(cs) = stated_ratio_rate(g) {
                out.push(format!(
                    "`{}`: Eq. 3 gives {} N·s/m with N = {:.4} from the geometry and {} N·s/m with the stated N = {}; {} N·s/m is used.",
                    s.suspension_type,
                    grouped(cg, 2),
                    g.suspension_ratio(),
                    grouped(cs, 2),
                    g.stated_suspension_ratio.as_ref().map_or(0.0, |n| n.value),
                    grouped(compression_n_s_per_m.value, 2)
                ));
            }
        }
    }
    if v.stations
        .iter()
        .any(|s| s.spring.wheel_rate_n_per_m.value == paper::STATED_TORSION_BAR_WHEEL_RATE_N_PER_M)
    {
        out.push(format!(
            "The paper states K_tb = {} N/m after Eq. 2; see README \"Differences from the paper\".",
            grouped(paper::STATED_TORSION_BAR_WHEEL_RATE_N_PER_M, 0)
        ));
    }
    out
}

/// `--json`'s torsion-bar geometry (Eqs. 1–2).
#[derive(Serialize)]
struct TorsionJson {
    bar_diameter_m: f64,
    bar_length_m: f64,
    shear_modulus_pa: f64,
    arm_length_m: f64,
    arm_angle_deg: f64,
    torsional_rate_n_m_per_rad: f64,
    wheel_rate_n_per_m: f64,
}

impl TorsionJson {
    fn of(g: &TorsionBar) -> Self {
        Self {
            bar_diameter_m: g.bar_diameter_m.value,
            bar_length_m: g.bar_length_m.value,
            shear_modulus_pa: g.shear_modulus_pa.value,
            arm_length_m: g.arm_length_m.value,
            arm_angle_deg: g.arm_angle_rad.value.to_degrees(),
            torsional_rate_n_m_per_rad: g.torsional_rate_n_m_per_rad(),
            wheel_rate_n_per_m: g.wheel_rate_n_per_m(),
        }
    }
}

/// `--json`'s damper geometry (Eq. 3).
#[derive(Serialize)]
struct DamperGeometryJson {
    coefficient_compression_n_s_per_m: f64,
    coefficient_rebound_n_s_per_m: Option<f64>,
    lever_length_m: f64,
    damper_arm_angle_deg: f64,
    arm_length_m: f64,
    arm_angle_deg: f64,
    suspension_ratio: f64,
    stated_suspension_ratio: Option<f64>,
    compression_wheel_rate_n_s_per_m: f64,
    compression_wheel_rate_from_stated_ratio_n_s_per_m: Option<f64>,
    rebound_wheel_rate_n_s_per_m: Option<f64>,
}

impl DamperGeometryJson {
    fn of(g: &DamperGeometry) -> Self {
        Self {
            coefficient_compression_n_s_per_m: g.coefficient_compression_n_s_per_m.value,
            coefficient_rebound_n_s_per_m: g
                .coefficient_rebound_n_s_per_m
                .as_ref()
                .map(|c| c.value),
            lever_length_m: g.lever_length_m.value,
            damper_arm_angle_deg: g.damper_arm_angle_rad.value.to_degrees(),
            arm_length_m: g.arm_length_m.value,
            arm_angle_deg: g.arm_angle_rad.value.to_degrees(),
            suspension_ratio: g.suspension_ratio(),
            stated_suspension_ratio: g.stated_suspension_ratio.as_ref().map(|n| n.value),
            compression_wheel_rate_n_s_per_m: g.compression_wheel_rate_n_s_per_m(),
            compression_wheel_rate_from_stated_ratio_n_s_per_m: stated_ratio_rate(g),
            rebound_wheel_rate_n_s_per_m: g.rebound_wheel_rate_n_s_per_m(),
        }
    }
}

/// One parameter of a nonlinear spring characteristic.
#[derive(Serialize)]
struct CharacteristicParameter {
    value: f64,
    unit: &'static str,
    source: Option<String>,
}

/// A nonlinear spring characteristic's parameters by name (`None`, printed
/// as null, for a linear spring).
fn characteristic(s: &Spring) -> Option<BTreeMap<String, CharacteristicParameter>> {
    let params = s.law.parameters();
    if params.is_empty() {
        return None;
    }
    Some(
        params
            .into_iter()
            .map(|p| {
                let row = CharacteristicParameter {
                    value: p.value,
                    unit: p.unit,
                    source: p.source,
                };
                (p.name, row)
            })
            .collect(),
    )
}

#[derive(Serialize)]
struct SpringJson<'a> {
    wheel_rate_used_n_per_m: f64,
    origin: &'static str,
    source: &'a Option<String>,
    geometry: Option<TorsionJson>,
    /// With origin `scaled`: the bar the stated rate belongs to.
    #[serde(skip_serializing_if = "Option::is_none")]
    reference_geometry: Option<TorsionJson>,
    /// With origin `scaled`: the stated rate at `reference_geometry`, N/m.
    #[serde(skip_serializing_if = "Option::is_none")]
    stated_n_per_m: Option<f64>,
    characteristic: Option<BTreeMap<String, CharacteristicParameter>>,
}

#[derive(Serialize)]
struct DamperJson<'a> {
    compression_used_n_s_per_m: f64,
    rebound_used_n_s_per_m: f64,
    linear_used_n_s_per_m: f64,
    origin: &'static str,
    source: &'a Option<String>,
    geometry: Option<DamperGeometryJson>,
}

#[derive(Serialize)]
struct StationJson<'a> {
    name: &'a str,
    number: usize,
    side: &'static str,
    suspension_type: &'a str,
    spring: SpringJson<'a>,
    damper: Option<DamperJson<'a>>,
}

impl<'a> StationJson<'a> {
    fn of(v: &Vehicle, s: &'a Station) -> Self {
        Self {
            name: &s.name,
            number: s.number,
            side: s.side.as_str(),
            suspension_type: &s.suspension_type,
            spring: SpringJson {
                wheel_rate_used_n_per_m: s.spring.wheel_rate_n_per_m.value,
                origin: s.spring.origin.as_str(),
                source: &s.spring.wheel_rate_n_per_m.source,
                geometry: s.spring.geometry.as_ref().map(TorsionJson::of),
                reference_geometry: s.spring.reference.as_ref().map(|(g, _)| TorsionJson::of(g)),
                stated_n_per_m: s.spring.reference.as_ref().map(|(_, k)| k.value),
                characteristic: characteristic(&s.spring),
            },
            damper: s.damper.as_ref().map(|d| DamperJson {
                compression_used_n_s_per_m: d.compression_n_s_per_m.value,
                rebound_used_n_s_per_m: d.rebound_n_s_per_m.value,
                linear_used_n_s_per_m: v.linear_damping.pick(d),
                origin: d.origin.as_str(),
                source: &d.compression_n_s_per_m.source,
                geometry: d.geometry.as_ref().map(DamperGeometryJson::of),
            }),
        }
    }
}

/// A row of the paper's Table 1 damper rates.
#[derive(Serialize)]
struct Table1Row {
    stations: &'static str,
    compression: f64,
    tension: f64,
}

#[derive(Serialize)]
struct PaperJson {
    stated_torsion_bar_wheel_rate_n_per_m: f64,
    table1_damper_rates_n_s_per_m: Vec<Table1Row>,
}

/// `trackride params --json` (keys print in alphabetical order, see [`print_json`]).
#[derive(Serialize)]
struct ParamsJson<'a> {
    vehicle: &'a str,
    linear_damping: &'static str,
    stations: Vec<StationJson<'a>>,
    notes: Vec<String>,
    paper: PaperJson,
}

fn to_json(v: &Vehicle) -> ParamsJson<'_> {
    ParamsJson {
        vehicle: &v.name,
        linear_damping: v.linear_damping.as_str(),
        stations: v.stations.iter().map(|s| StationJson::of(v, s)).collect(),
        notes: notes(v),
        paper: PaperJson {
            stated_torsion_bar_wheel_rate_n_per_m: paper::STATED_TORSION_BAR_WHEEL_RATE_N_PER_M,
            table1_damper_rates_n_s_per_m: paper::TABLE1_DAMPER_RATES_N_S_PER_M
                .iter()
                .map(|&(stations, compression, tension)| Table1Row {
                    stations,
                    compression,
                    tension,
                })
                .collect(),
        },
    }
}
