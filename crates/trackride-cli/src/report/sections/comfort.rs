//! Section 10: ride comfort beyond the paper — ISO 2631-1 evaluation of the
//! seat and of the floor under it on both tracks, absorbed power at the
//! seat against the 6 W limit, and the ride-limiting speed over the ISO 8608
//! road classes A–H.

use anyhow::Result;
use trackride::comfort::DEFAULT_LIMIT_W;
use trackride::mobility::LimitSpeed;
use trackride::study::comfort::{self, ComfortEvaluation};
use trackride::study::ride_limit::RideLimitCurve;
use trackride::units;

use super::title;
use crate::render::Source;
use crate::render::plots::{BarChart, BarGroup, HLine, palette};
use crate::report::html::{Cell, Figure, Page, Table};
use trackride::study::{Study, TrackKey};

/// The label of an evaluated channel.
fn location(channel: &str) -> &str {
    match channel {
        "accel_seat" => "driver seat",
        "accel_seat_floor" => "floor under the seat",
        other => other,
    }
}

pub fn write(
    page: &mut Page,
    s: &Study,
    evaluations: &[ComfortEvaluation],
    curve: &RideLimitCurve,
) -> Result<()> {
    page.section("comfort", title("comfort"));
    page.p(&format!(
        "Beyond the paper: how the vibration would be judged. The seat and the hull floor under it are evaluated by ISO 2631-1 \
         (vertical weighting Wk as a digital filter, frequency-weighted RMS a_w, the 1 s running RMS and its maximum MTVV, the \
         fourth-power dose VDV, the crest factor, the standard's rule for when MTVV and VDV must be reported besides a_w, and the \
         Annex C comfort reaction), and the seat by the absorbed-power method (TACOM), whose usual limit for sustained driving is \
         {DEFAULT_LIMIT_W} W. Each over the same window as the tables above (from the front wheel reaching the course)."
    ));
    let mut t = Table::new(
        "comfort_iso2631",
        "ISO 2631-1 evaluation (Wk) of the seat and of the floor under it, and absorbed power at the seat",
        &[
            "track",
            "run",
            "location",
            "a_w [m/s²]",
            "MTVV [m/s²]",
            "VDV [m/s^1.75]",
            "crest factor",
            "MTVV, VDV to be reported",
            "comfort reaction (Annex C)",
            "absorbed power [W]",
        ],
    );
    let mut bars_aw: Vec<Vec<Option<f64>>> = vec![Vec::new(); 2];
    let mut bars_power: Vec<Vec<Option<f64>>> = vec![Vec::new(); 2];
    let mut categories = Vec::new();
    for key in TrackKey::ALL {
        categories.push(s.track(key).course.name.clone());
        for (k, kind) in comfort::RUNS.into_iter().enumerate() {
            let mut seat_aw = None;
            let mut seat_power = None;
            for e in evaluations
                .iter()
                .filter(|e| e.track == key && e.run == kind)
            {
                let m = &e.metrics;
                let p = e.absorbed_power_w;
                let is_seat = e.channel == "accel_seat";
                if is_seat {
                    seat_aw = Some(m.a_w);
                    seat_power = Some(p);
                }
                t.row(vec![
                    Cell::text(e.course.as_str()),
                    Cell::text(Source::from(kind).label()),
                    Cell::text(location(e.channel)),
                    Cell::opt(Some(m.a_w), 3),
                    Cell::opt(Some(m.mtvv), 3),
                    Cell::opt(Some(m.vdv), 2),
                    Cell::opt(m.additional.crest_factor, 2),
                    Cell::text(if m.additional.required() {
                        m.additional.reasons().join("; ")
                    } else {
                        "no".into()
                    }),
                    Cell::text(m.comfort.label()),
                    if is_seat {
                        Cell::opt(Some(p), 3)
                    } else {
                        Cell::Blank
                    },
                ]);
            }
            bars_aw[k].push(seat_aw);
            bars_power[k].push(seat_power);
        }
    }
    t.note(format!(
        "Absorbed power is given for the seat only (the method's subject is the seated occupant); the limit is {DEFAULT_LIMIT_W} W. \
         The absorbed-power filter follows Project Chrono's published form of the TACOM (Pradko–Lee) coefficients; the original \
         reports were not available to check it against."
    ));
    page.table(t);
    let [aw_lin, aw_nl]: [Vec<Option<f64>>; 2] = bars_aw.try_into().expect("two runs");
    let [p_lin, p_nl]: [Vec<Option<f64>>; 2] = bars_power.try_into().expect("two runs");
    let aw_chart = BarChart {
        id: "plot-comfort-aw".into(),
        title: "Frequency-weighted RMS acceleration a_w (Wk) at the driver seat".into(),
        y_label: "a_w [m/s²]".into(),
        x_label: "track".into(),
        categories: categories.clone(),
        groups: vec![
            BarGroup::of(Source::Linear, aw_lin),
            BarGroup::of(Source::Nonlinear, aw_nl),
        ],
        size: (620, 360),
    };
    let power_chart = BarChart {
        id: "plot-comfort-power".into(),
        title: format!("Absorbed power at the driver seat (limit {DEFAULT_LIMIT_W} W)"),
        y_label: "absorbed power [W]".into(),
        x_label: "track".into(),
        categories,
        groups: vec![
            BarGroup::of(Source::Linear, p_lin),
            BarGroup::of(Source::Nonlinear, p_nl),
        ],
        size: (620, 360),
    };
    page.figures(
        vec![
            Figure {
                svg: aw_chart.render()?,
                caption: "ISO 2631-1 a_w at the seat on both tracks. Annex C: below 0.315 m/s² not uncomfortable, \
                          0.315–0.63 a little uncomfortable, 0.5–1 fairly uncomfortable, 0.8–1.6 uncomfortable, 1.25–2.5 very uncomfortable, above 2 extremely uncomfortable."
                    .into(),
            },
            Figure {
                svg: power_chart.render_with(&[HLine {
                    label: format!("limit for sustained driving, {DEFAULT_LIMIT_W} W"),
                    color: palette::MARK,
                    y: DEFAULT_LIMIT_W,
                    dashed: true,
                }])?,
                caption: format!(
                    "Absorbed power at the seat on both tracks, against the {DEFAULT_LIMIT_W} W limit used for ride-limiting speed."
                ),
            },
        ],
        2,
    );
    ride_limit(page, s, curve)
}

/// The ride-limiting speed curve over the ISO 8608 classes A–H
/// ([`trackride::study::ride_limit::ride_limit_curve`]).
fn ride_limit(page: &mut Page, s: &Study, curve: &RideLimitCurve) -> Result<()> {
    let settings = &curve.settings;
    page.subsection("ride-limit", "Ride-limiting speed on ISO 8608 roads");
    page.p(&format!(
        "How fast the vehicle can go before the absorbed power at the seat reaches {} W, on seeded ISO 8608 random roads of \
         classes A–H ({} m at every speed, the same profile for every speed; linear solver, output step {} s). The speed is \
         found by a log-spaced scan of {}–{} km/h and Illinois bracketing; a level whose power stays below (or starts above) \
         the limit over the whole range is reported as such, not extrapolated. The ride-limit command gives the same curve, \
         other levels, the nonlinear solver and the half-round obstacle limit.",
        settings.limit_w,
        settings.length_m,
        settings.dt_s,
        units::mps_to_kmh(settings.search.min_speed_mps),
        units::mps_to_kmh(settings.search.max_speed_mps),
    ));
    let mut t = Table::new(
        "ride_limit_curve",
        format!(
            "Ride-limiting speed at {} W absorbed power, ISO 8608 classes (linear solver)",
            settings.limit_w
        ),
        &[
            "class",
            "G_d(n₀) [m³]",
            "RMS roughness [mm]",
            "status",
            "limit speed [km/h]",
            "bracket low [km/h]",
            "bracket high [km/h]",
            "search edge [km/h]",
            "absorbed power [W]",
            "simulations",
        ],
    );
    for l in &curve.levels {
        let kmh = |v: f64| Cell::Num(units::mps_to_kmh(v), 3);
        let (status, speed, lo, hi, edge, power) = match &l.outcome {
            LimitSpeed::Found {
                speed_mps,
                bracket_mps,
                value,
                ..
            } => (
                "found",
                Cell::Num(units::mps_to_kmh(*speed_mps), 2),
                kmh(bracket_mps[0]),
                kmh(bracket_mps[1]),
                Cell::Blank,
                Cell::Num(*value, 3),
            ),
            LimitSpeed::BeyondRange {
                speed_mps, value, ..
            } => (
                "above the search range (power below the limit at the top speed)",
                Cell::Blank,
                Cell::Blank,
                Cell::Blank,
                Cell::Num(units::mps_to_kmh(*speed_mps), 1),
                Cell::Num(*value, 3),
            ),
            LimitSpeed::BelowRange {
                speed_mps, value, ..
            } => (
                "below the search range (power above the limit at the lowest speed)",
                Cell::Blank,
                Cell::Blank,
                Cell::Blank,
                Cell::Num(units::mps_to_kmh(*speed_mps), 1),
                Cell::Num(*value, 3),
            ),
        };
        t.row(vec![
            Cell::text(l.level.label()),
            Cell::Sci(l.level.gd_n0_m3),
            Cell::Num(1e3 * l.level.rms_m, 1),
            Cell::text(status),
            speed,
            lo,
            hi,
            edge,
            power,
            Cell::Num(l.outcome.evaluations() as f64, 0),
        ]);
    }
    t.note("Absorbed power: at the limit speed when found, else at the edge of the search range.");
    page.table(t);
    let svg = crate::render::ride_limit::plot_svg(s.vehicle, settings, &curve.levels, None)?;
    page.figures(
        vec![Figure {
            svg,
            caption: format!(
                "Ride-limiting speed against RMS road roughness (ISO 8608 classes A–H), {} W absorbed power at the seat, linear solver; \
                 each point labelled with its class; an open arrow at the top edge: the limit lies above the search range (not reached).",
                settings.limit_w
            ),
        }],
        1,
    );
    Ok(())
}
