//! The ride-limit curve as an SVG plot (the `ride-limit --plot` file and
//! the report's ride-limit figure).

use anyhow::Result;
use trackride::Vehicle;
use trackride::mobility::LimitSpeed;
use trackride::mobility::obstacle::ObstacleResult;
use trackride::mobility::ride_limit::{LevelResult, RideLimitSettings};
use trackride::sim::Solver;
use trackride::units::{STANDARD_GRAVITY_M_PER_S2, mps_to_kmh};

use super::Source;
use super::plots::{HLine, PointSet, Scale, Series, Shape, TextLabel, XyPlot, palette};

/// The curve: limit speed against RMS roughness (log), found points joined;
/// every point labelled with its class; a level whose limit lies outside the
/// search range as an open arrow at that edge, pointing out of it.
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
    p.y_range = Some((0.0, 1.12 * max_kmh));
    let source = match s.solver {
        Solver::Linear => Source::Linear,
        Solver::Nonlinear { .. } => Source::Nonlinear,
    };
    let mut found = Vec::new();
    let (mut below, mut beyond) = (Vec::new(), Vec::new());
    for l in levels {
        let x = 1e3 * l.level.rms_m;
        let name = l
            .level
            .class
            .map_or_else(|| l.level.label(), |c| c.to_string());
        let (at, color) = match &l.outcome {
            LimitSpeed::Found { speed_mps, .. } => {
                let at = (x, mps_to_kmh(*speed_mps));
                found.push(at);
                (at, source.color())
            }
            LimitSpeed::BelowRange { .. } => {
                below.push((x, min_kmh));
                ((x, min_kmh), palette::INK)
            }
            LimitSpeed::BeyondRange { .. } => {
                beyond.push((x, max_kmh));
                ((x, max_kmh), palette::INK)
            }
        };
        p.labels.push(TextLabel {
            at,
            text: name,
            color,
        });
    }
    for (pts, shape, label) in [
        (
            beyond,
            Shape::ArrowUp,
            format!("limit above {max_kmh:.1} km/h: not reached in the search range"),
        ),
        (
            below,
            Shape::ArrowDown,
            format!("limit below {min_kmh:.1} km/h: already exceeded at the slowest speed"),
        ),
    ] {
        if !pts.is_empty() {
            p.points
                .push(PointSet::new(label, palette::INK, shape, pts).radius(6));
        }
    }
    p.points
        .push(PointSet::new("", source.color(), Shape::Dot, found.clone()).radius(5));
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
