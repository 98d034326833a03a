//! `trackride static`: equilibrium under gravity beside the paper's Table 6.

use anyhow::Result;
use serde::Serialize;
use trackride::model::Dof;
use trackride::statics::StationStatic;
use trackride::study::{table6, vehicle_warnings};
use trackride::vehicle::Side;
use trackride::{Model, Vehicle, paper, statics};

use super::{grouped, pct, print_json};
use crate::table::{Align, Table};

/// A station of `--json`: the engine's static state and the paper's Table 6 load.
#[derive(Serialize)]
struct StationJson<'a> {
    #[serde(flatten)]
    station: &'a StationStatic,
    paper_table6_load_n: Option<f64>,
}

/// `trackride static --json` (keys print in alphabetical order, see [`print_json`]).
#[derive(Serialize)]
struct StaticJson<'a> {
    vehicle: &'a str,
    gravity_m_per_s2: f64,
    total_weight_n: f64,
    sum_wheel_loads_n: f64,
    hull_bounce_m: f64,
    hull_pitch_rad: f64,
    hull_roll_rad: f64,
    seat_bounce_m: f64,
    used_pseudo_inverse: bool,
    warnings: Vec<String>,
    stations: Vec<StationJson<'a>>,
    paper_table6_sum_one_side_n: f64,
}

pub fn run(v: &Vehicle, json: bool) -> Result<()> {
    let model = Model::from_vehicle(v);
    let sol = statics::solve(v, &model)?;
    if json {
        return print_json(&StaticJson {
            vehicle: &v.name,
            gravity_m_per_s2: model.gravity_m_per_s2,
            total_weight_n: sol.total_weight_n,
            sum_wheel_loads_n: sol.sum_wheel_loads_n,
            hull_bounce_m: sol.q[Dof::HULL_BOUNCE.index()],
            hull_pitch_rad: sol.q[Dof::HULL_PITCH.index()],
            hull_roll_rad: sol.q[Dof::HULL_ROLL.index()],
            seat_bounce_m: sol.q[Dof::SEAT_BOUNCE.index()],
            used_pseudo_inverse: sol.used_pseudo_inverse,
            warnings: vehicle_warnings(v)?,
            stations: sol
                .stations
                .iter()
                .enumerate()
                .map(|(i, station)| StationJson {
                    station,
                    paper_table6_load_n: table6(v, i),
                })
                .collect(),
            paper_table6_sum_one_side_n: paper::TABLE6_STATIC_WHEEL_LOADS_N.iter().sum(),
        });
    }
    outln!(
        "Static equilibrium of {} under gravity g = {} m/s² (K q = −m g)\n",
        v.name,
        model.gravity_m_per_s2
    );
    let mut t = Table::new(
        &[
            "station",
            "no.",
            "wheel load N",
            "paper Table 6 N",
            "difference",
            "susp. force N",
            "susp. deflection mm",
            "pad deflection mm",
        ],
        &[
            Align::Left,
            Align::Right,
            Align::Right,
            Align::Right,
            Align::Right,
            Align::Right,
            Align::Right,
            Align::Right,
        ],
    );
    for (i, s) in sol.stations.iter().enumerate() {
        let p = table6(v, i);
        t.row(vec![
            s.name.clone(),
            s.number.to_string(),
            grouped(s.wheel_load_n, 0),
            p.map_or("—".into(), |x| grouped(x, 0)),
            p.map_or("—".into(), |x| pct(s.wheel_load_n, x)),
            grouped(s.suspension_force_n, 0),
            format!("{:.1}", 1e3 * s.suspension_deflection_m),
            format!("{:.1}", 1e3 * s.ground_deflection_m),
        ]);
    }
    out!("{}", t.render());
    let side_sum = |side: Side| -> f64 {
        sol.stations
            .iter()
            .filter(|s| s.side == side)
            .map(|s| s.wheel_load_n)
            .sum()
    };
    outln!();
    outln!(
        "total weight        {} N ({} kg)",
        grouped(sol.total_weight_n, 0),
        grouped(sol.total_weight_n / model.gravity_m_per_s2, 1)
    );
    outln!(
        "sum of wheel loads  {} N (left {} N, right {} N)",
        grouped(sol.sum_wheel_loads_n, 0),
        grouped(side_sum(Side::Left), 0),
        grouped(side_sum(Side::Right), 0)
    );
    let paper_side: f64 = paper::TABLE6_STATIC_WHEEL_LOADS_N.iter().sum();
    outln!(
        "paper Table 6 sum   {} N for one side ({} N if both sides carry the same)",
        grouped(paper_side, 0),
        grouped(2.0 * paper_side, 0)
    );
    outln!(
        "hull                Z_h = {:.2} mm, pitch θ = {:.4}°, roll φ = {:.4}°; seat Z_s = {:.2} mm",
        1e3 * sol.q[Dof::HULL_BOUNCE.index()],
        sol.q[Dof::HULL_PITCH.index()].to_degrees(),
        sol.q[Dof::HULL_ROLL.index()].to_degrees(),
        1e3 * sol.q[Dof::SEAT_BOUNCE.index()]
    );
    outln!(
        "note: with equal wheel rates the linear model spreads the weight by station position only; \
         the weighbridge loads reflect the real vehicle's preload and CG, which Tables 2–3 do not give."
    );
    Ok(())
}
