//! The ride-limit curve as an SVG plot (the `ride-limit --plot` file and
//! the report's ride-limit figure).

use anyhow::Result;
use plotters::style::RGBColor;
use trackride::Vehicle;
use trackride::mobility::LimitSpeed;
use trackride::mobility::obstacle::ObstacleResult;
use trackride::mobility::ride_limit::{LevelResult, RideLimitSettings};
use trackride::sim::Solver;
use trackride::units::{STANDARD_GRAVITY_M_PER_S2, mps_to_kmh};

use super::Source;
use super::plots::{HLine, Marker, Scale, Series, XyPlot, palette};

/// A marker at the edge of the search range; only the first of its kind
/// (`*seen` false) carries the legend label.
fn edge_marker(label: String, seen: &mut bool, color: RGBColor, at: (f64, f64)) -> Marker {
    let label = if *seen { String::new() } else { label };
    *seen = true;
    Marker { label, color, at }
}

/// The curve: limit speed against RMS roughness (log), found points joined;
/// levels outside the range as grey markers at the range edge, labelled so.
pub fn plot_svg(
    v: &Vehicle,
    s: &RideLimitSettings,
    levels: &[LevelResult],
    obstacle: Option<&ObstacleResult>,
) -> Result<String> {
    let mut p = XyPlot::new(
        "plot-ride-limit",
        &format!(
            "Ride-limiting speed of {}, {} W absorbed power",
            v.name, s.limit_w
        ),
        "RMS road roughness [mm]",
        "speed [km/h]",
    );
    p.x_scale = Scale::Log;
    // Room beside the first and last level for their markers.
    let (mut x_lo, mut x_hi) = (f64::INFINITY, 0.0f64);
    for l in levels {
        x_lo = x_lo.min(1e3 * l.level.rms_m);
        x_hi = x_hi.max(1e3 * l.level.rms_m);
    }
    if x_lo.is_finite() && x_hi > 0.0 {
        p.x_range = Some((x_lo / 1.25, x_hi * 1.25));
    }
    let min_kmh = mps_to_kmh(s.search.min_speed_mps);
    let max_kmh = mps_to_kmh(s.search.max_speed_mps);
    p.y_range = Some((0.0, 1.05 * max_kmh));
    let source = match s.solver {
        Solver::Linear => Source::Linear,
        Solver::Nonlinear { .. } => Source::Nonlinear,
    };
    let mut found = Vec::new();
    let (mut below, mut beyond) = (false, false);
    for l in levels {
        let x = 1e3 * l.level.rms_m;
        match &l.outcome {
            LimitSpeed::Found { speed_mps, .. } => {
                let y = mps_to_kmh(*speed_mps);
                found.push((x, y));
                p.markers.push(Marker {
                    label: String::new(),
                    color: source.color(),
                    at: (x, y),
                });
            }
            LimitSpeed::BelowRange { .. } => {
                let label = format!("limit below {min_kmh:.1} km/h (not found)");
                p.markers
                    .push(edge_marker(label, &mut below, palette::GHOST, (x, min_kmh)));
            }
            LimitSpeed::BeyondRange { .. } => {
                let label = format!("limit above {max_kmh:.1} km/h (not found)");
                p.markers
                    .push(edge_marker(label, &mut beyond, palette::INK, (x, max_kmh)));
            }
        }
    }
    p.series.push(Series::new(
        format!(
            "speed at {} W ({} solver)",
            s.limit_w,
            match s.solver {
                Solver::Linear => "linear",
                Solver::Nonlinear { .. } => "nonlinear",
            }
        ),
        source.color(),
        found,
    ));
    if let Some(o) = obstacle
        && let LimitSpeed::Found { speed_mps, .. } = o.outcome
    {
        p.hlines.push(HLine {
            label: format!(
                "half-round {} m obstacle: {:.1} g at {:.1} km/h",
                o.height_m,
                o.limit_mps2 / STANDARD_GRAVITY_M_PER_S2,
                mps_to_kmh(speed_mps)
            ),
            color: palette::MARK,
            y: mps_to_kmh(speed_mps),
            dashed: true,
        });
    }
    p.render()
}
