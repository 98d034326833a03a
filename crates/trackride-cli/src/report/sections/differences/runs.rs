//! Differences seen in the runs and the paper's tables: the unit of the
//! acceleration tables, the APG stand-in, the tables against each other,
//! linear against nonlinear.

use trackride::paper::{self, Track};
use trackride::study::differences::{
    AccelerationUnits, ApgStandIn, LinearVsNonlinear, PaperInternal,
};
use trackride::study::{Study, TrackKey};
use trackride::units::STANDARD_GRAVITY_M_PER_S2;

use super::{Diff, Rendered, Values, pct};
use crate::render::grouped;

/// The unit of the acceleration tables.
pub(super) fn acceleration_units<'a>(s: &Study, u: &'a AccelerationUnits) -> Rendered<'a> {
    let g = STANDARD_GRAVITY_M_PER_S2;
    let mut evidence = Vec::new();
    if let Some(road) = &u.road {
        let a = road.road_accel_amplitude_m_s2;
        if let Some(cg) = &road.hull_cg {
            let [lo, hi] = cg.table_range;
            evidence.push(format!(
                "On the {} m / {} m sine at {} km/h the road's own vertical acceleration has amplitude ω²Y = {:.3} m/s² (peak-to-peak {:.3} m/s² = {:.3} g). \
                 The paper's hull CG peak-to-peak (Table 7: {:.2} measured, {:.2} simulated) would be {:.1}–{:.1} times the road's own acceleration if it were g, \
                 on a suspension whose bounce mode lies above the excitation and which the paper finds to transmit about {} of the wheel's motion; \
                 as m/s² it is {:.2}–{:.2} times it. All of Table 7 spans {lo:.2}–{hi:.2}: {:.1}–{:.1} times the road's acceleration as g, {:.2}–{:.2} as m/s².",
                road.wavelength_m,
                road.amplitude_m,
                grouped(s.speed_kmh, 1),
                a,
                2.0 * a,
                2.0 * a / g,
                cg.experimental_pp,
                cg.simulated_pp,
                cg.hull_cg_over_road_as_g[0],
                cg.hull_cg_over_road_as_g[1],
                paper::WHEEL_TO_HULL_TRANSMISSIBILITY_QUOTED,
                cg.hull_cg_over_road_as_m_s2[0],
                cg.hull_cg_over_road_as_m_s2[1],
                cg.table_over_road_as_g[0],
                cg.table_over_road_as_g[1],
                cg.table_over_road_as_m_s2[0],
                cg.table_over_road_as_m_s2[1]
            ));
        }
    }
    for t in &u.tables {
        let num = t.table;
        let (pp, paper_pp) = (t.trackride_hull_cg_pp, t.paper_hull_cg_pp);
        let (cm, cgf) = (t.hull_cg_read_as_m_s2, t.hull_cg_read_as_g);
        let (fm, fg) = (t.all_rows_read_as_m_s2, t.all_rows_read_as_g);
        evidence.push(format!(
            "Table {num}{}, hull CG (bounce only, untouched by the pitch discrepancy of item 9.9): trackride linear {pp:.3} m/s² against the paper's simulated {paper_pp:.2}, \
             a factor {cm:.2} read as m/s² and {cgf:.1} read as g. Over all the table's rows the typical factor is {fm:.2} as m/s² and {fg:.2} as g; the rows on the hull \
             over the stations and at the seat also carry the model's pitch response, which differs from the paper's for reasons of its own.",
            if t.track == TrackKey::Apg { " (stand-in course)" } else { "" }
        ));
    }
    let verdict = u.read_as_m_s2;
    let diff = Diff {
        id: "acceleration_units",
        title: if verdict {
            "Acceleration tables: labelled g, but the magnitudes are m/s²".into()
        } else {
            "Acceleration tables: labelled g; the evidence on their unit is mixed".into()
        },
        evidence,
        explanation: if verdict {
            "Tables 7, 9, 11 and 12 label their columns g, but a hull on this suspension cannot accelerate at several times the road's own acceleration at 0.6 Hz, \
             and trackride's hull CG agrees with the paper only when the paper's numbers are read as m/s². trackride shows both units; the bar charts and the \
             ratios on this page read the paper's numbers as m/s²."
                .into()
        } else {
            "The physical bound and the hull CG comparison do not agree on one unit for this vehicle file; trackride shows both units side by side.".into()
        },
        values: Values::AccelerationUnits(u),
    };
    Rendered::new(diff, Vec::new())
}

/// The APG course is a stand-in.
pub(super) fn apg_standin(a: &ApgStandIn) -> Rendered<'_> {
    let mut evidence = vec![format!(
        "The course {} has {} bumps over {} m ({}).",
        a.course,
        a.bumps,
        grouped(a.length_m, 0),
        a.description.as_deref().unwrap_or("")
    )];
    if let Some(f) = a.table9_factor {
        evidence.push(format!(
            "trackride linear peak-to-peak accelerations differ from Table 9's measured ones by a typical factor of {f:.2} (paper read as m/s²)."
        ));
    }
    if let Some(r) = &a.station_ratio {
        let ([p1, p2], [o1, o2]) = (r.paper_pp, r.trackride_pp);
        evidence.push(format!(
            "The paper measured {:.2} times as much at station 1 as at station 2 ({p1:.2} vs {p2:.2}); the stand-in course gives {:.2} ({o1:.2} vs {o2:.2} m/s²): \
             the real track's first bumps, or the real vehicle's front station, differ from the stand-in.",
            p1 / p2,
            o1 / o2
        ));
    }
    let diff = Diff {
        id: "apg_standin",
        title: "The APG track is a stand-in".into(),
        evidence,
        explanation: "The paper's APG geometry (its appendix figure) was lost with the figures; only \"bumps of different heights arranged in a random manner\" survives. \
                      The seeded course has a plausible range of bump heights and spacings, so its numbers are of the right order but cannot match Tables 9–12 row by row."
            .into(),
        values: Values::ApgStandIn(a),
    };
    Rendered::new(diff, Vec::new())
}

/// The paper's tables against each other.
pub(super) fn paper_internal(p: &PaperInternal) -> Rendered<'_> {
    let mut evidence = Vec::new();
    for r in &p.rows {
        let name = if r.track == Track::Sinusoidal {
            "sinusoidal"
        } else {
            "APG"
        };
        let src_name = if r.experimental {
            "experimental"
        } else {
            "simulated"
        };
        let num = r.table;
        evidence.push(format!(
            "{name} track, {src_name}: hull CG p-p is {:.2} in Table {num}, {:.2} in Table 11 and {:.2} in Table 12; wheel station 1 is {:.2} in Table {num} and {:.2} in Table 11; \
             the driver seat is {:.2} in Table {num} and {:.2} in Table 12.",
            r.hull_cg[0], r.hull_cg[1], r.hull_cg[2], r.station1[0], r.station1[1], r.seat[0], r.seat[1]
        ));
    }
    evidence.push("Table 9 labels two rows \"wheel station 3\" (the fourth is station 4).".into());
    let diff = Diff {
        id: "paper_internal",
        title: "The paper's tables disagree with each other".into(),
        evidence,
        explanation: "Tables 11 and 12 cannot be ratios of the records summarised in Tables 7 and 9: the same quantity on the same track takes three different values \
                      (Table 12's sinusoidal hull CG, 3.13, is Table 7's seat value, and its seat value, 2.58, is Table 11's hull CG). \
                      The comparisons on this page take each table as printed."
            .into(),
        values: Values::PaperInternal(p),
    };
    Rendered::new(diff, Vec::new())
}

/// Linear against nonlinear.
pub(super) fn linear_vs_nonlinear(l: &LinearVsNonlinear) -> Rendered<'_> {
    let mut evidence = Vec::new();
    for t in &l.tracks {
        let (a, b) = (t.hull_cg_pp_linear, t.hull_cg_pp_nonlinear);
        evidence.push(format!(
            "{}: a wheel is off the ground {:.1} % of the window in the nonlinear run (the linear model would pull it down {:.1} % of the time); \
             hull CG p-p {:.3} m/s² nonlinear vs {:.3} m/s² linear ({}).",
            t.course,
            100.0 * t.lift_off_share_nonlinear,
            100.0 * t.lift_off_share_linear,
            b,
            a,
            pct(b, a)
        ));
    }
    let diff = Diff {
        id: "linear_vs_nonlinear",
        title: "The paper's model is linear; the tracks drive the vehicle beyond it".into(),
        evidence,
        explanation: format!(
            "The paper analyses a linear model with compression damper rates. Its own Table 1 gives rebound rates {} times lower, and on these tracks \
             wheels lose contact: the nonlinear run (asymmetric dampers, lift-off, bump stops) shows how much this changes the answer.",
            l.table1_compression_over_rebound
                .iter()
                .map(|r| format!("{r:.1}"))
                .collect::<Vec<_>>()
                .join(" and ")
        ),
        values: Values::LinearVsNonlinear(l),
    };
    Rendered::new(diff, Vec::new())
}
