//! `trackride vehicle check`: validation summary.

use trackride::vehicle::{CheckedVehicle, Side, TrackTension};
use trackride::{Model, units};

/// A short summary of a valid vehicle, ending with its physical warnings.
pub fn check_summary(file: &str, checked: &CheckedVehicle) -> String {
    let v = &checked.vehicle;
    let n_left = v.side_stations(Side::Left).count();
    let n_right = v.side_stations(Side::Right).count();
    let model = Model::from_vehicle(v);
    let tension = match &v.track_tension {
        TrackTension::None => "none".to_string(),
        TrackTension::Parallel { stiffness_n_per_m } => {
            format!(
                "parallel, {} N/m per wheel",
                super::grouped(stiffness_n_per_m.value, 0)
            )
        }
        TrackTension::Belt { tension_n, .. } => {
            format!("belt, T = {} N", super::grouped(tension_n.value, 0))
        }
    };
    let mut s = format!("{file}: valid vehicle file\n");
    s += &format!("  name            {}\n", v.name);
    s += &format!(
        "  stations        {} ({n_left} left, {n_right} right) → {} DOF\n",
        v.stations.len(),
        model.n_dofs()
    );
    s += &format!(
        "  total mass      {} kg (weight {} N at g = {} m/s²)\n",
        super::grouped(v.total_mass_kg(), 1),
        super::grouped(v.total_mass_kg() * v.gravity_m_per_s2.value, 0),
        v.gravity_m_per_s2.value
    );
    s += &format!("  track tension   {tension}\n");
    s += &format!(
        "  linear damping  {} wheel rates\n",
        v.linear_damping.as_str()
    );
    s += &format!(
        "  seat            {} kg, uncoupled {:.3} Hz, at x = {} m, y = {} m\n",
        v.seat.mass_kg.value,
        v.seat.uncoupled_frequency_hz(),
        v.seat.x_m.value,
        v.seat.y_m.value
    );
    let params = v.parameters();
    let n_assumed = params.iter().filter(|p| p.is_assumed()).count();
    s += &format!(
        "  parameters      {} ({n_assumed} marked assumed)\n",
        params.len()
    );
    // Group per-station paths: stations.L1.x_m → stations.*.x_m.
    let mut groups: Vec<String> = Vec::new();
    for p in params.iter().filter(|p| p.is_assumed()) {
        let g = match p.path.strip_prefix("stations.") {
            Some(rest) => format!(
                "stations.*.{}",
                rest.split_once('.').map_or(rest, |(_, f)| f)
            ),
            None => p.path.clone(),
        };
        if !groups.contains(&g) {
            groups.push(g);
        }
    }
    for g in groups {
        s += &format!("    assumed: {g}\n");
    }
    if (v.gravity_m_per_s2.value - units::STANDARD_GRAVITY_M_PER_S2).abs() > 1e-9 {
        s += "  note            gravity differs from standard gravity\n";
    }
    for w in &checked.warnings {
        s += &format!("warning: {w}\n");
    }
    s
}
