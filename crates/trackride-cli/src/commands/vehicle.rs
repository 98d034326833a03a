//! `trackride vehicle check`: validation summary.

use trackride::vehicle::{CheckedVehicle, RateOrigin, Side, TrackTension};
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
    let (springs, spring_warnings) = spring_lines(v);
    for (k, line) in springs.iter().enumerate() {
        let head = if k == 0 { "springs" } else { "" };
        s += &format!("  {head:<15} {line}\n");
    }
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
    for w in spring_warnings {
        s += &format!("warning: {w}\n");
    }
    s
}

/// Relative difference between a geometry's Eq. 2 rate and the stated rate
/// used beside it above which `vehicle check` warns.
const GEOMETRY_DISAGREEMENT: f64 = 0.05;

/// One line per suspension type saying which wheel rate the model uses and
/// where it comes from, and the warnings for comparison-only geometry that
/// disagrees with the rate used (editing it changes nothing).
fn spring_lines(v: &trackride::Vehicle) -> (Vec<String>, Vec<String>) {
    let mut lines = Vec::new();
    let mut warnings = Vec::new();
    let mut seen: Vec<&str> = Vec::new();
    for st in &v.stations {
        if seen.contains(&st.suspension_type.as_str()) {
            continue;
        }
        seen.push(&st.suspension_type);
        let sp = &st.spring;
        let used = super::grouped(sp.wheel_rate_n_per_m.value, 0);
        let eq2 = |g: &trackride::vehicle::TorsionBar| super::grouped(g.wheel_rate_n_per_m(), 0);
        let how = match (sp.origin, &sp.geometry, &sp.reference) {
            (RateOrigin::Scaled, Some(bar), Some((reference, stated))) => format!(
                "= stated {} × {:.4} (Eq. 2: torsion_bar {} / reference_geometry {} N/m); torsion_bar sets the rate",
                super::grouped(stated.value, 0),
                bar.wheel_rate_n_per_m() / reference.wheel_rate_n_per_m(),
                eq2(bar),
                eq2(reference),
            ),
            (RateOrigin::Geometry, Some(_), _) => "(Eq. 2 from torsion_bar)".to_string(),
            (RateOrigin::Geometry, None, _) => {
                "(the hydropneumatic unit's tangent rate)".to_string()
            }
            (_, Some(check), _) => {
                let kg = check.wheel_rate_n_per_m();
                let k = sp.wheel_rate_n_per_m.value;
                if (k - kg).abs() > GEOMETRY_DISAGREEMENT * kg {
                    warnings.push(format!(
                        "suspensions.{}.spring.geometry_check: Eq. 2 gives {} N/m, but the stated {used} N/m is used ({:+.1} %); geometry_check is for comparison only, editing it changes nothing (give torsion_bar with reference_geometry to make the rate follow the bar)",
                        st.suspension_type,
                        eq2(check),
                        100.0 * (k - kg) / kg
                    ));
                }
                format!(
                    "stated; geometry_check (comparison only, not used) gives {} by Eq. 2",
                    eq2(check)
                )
            }
            _ => "(stated)".to_string(),
        };
        lines.push(format!("{}: {used} N/m {how}", st.suspension_type));
    }
    (lines, warnings)
}
