//! Differences in the vehicle's parameters: natural frequencies, static
//! loads, the stations without a damper and the assumed seat.

use trackride::study::DURATION_S;
use trackride::study::differences::{ModalFrequencies, SeatAssumed, StaticLoads, UndampedStations};

use super::{Diff, Rendered, Row, Values, pct};
use crate::render::grouped;

/// Natural frequencies against Table 4.
pub(super) fn modal_frequencies(m: &ModalFrequencies) -> Rendered<'_> {
    let mut evidence = Vec::new();
    let mut rows = Vec::new();
    for h in &m.hull {
        let (name, f, p) = (h.motion, h.trackride_hz, h.paper_hz);
        evidence.push(format!(
            "Hull {name}: trackride {f:.3} Hz, Table 4 {p:.2} Hz ({}).",
            pct(f, p)
        ));
        rows.push(Row::new(
            "natural frequencies",
            format!("hull {name}"),
            f,
            p,
            3,
            "Hz",
        ));
    }
    let r = &m.roll_vs_pitch;
    evidence.push(format!(
        "Roll below pitch: with equal wheel rates the roll stiffness Σk y² is {:.2} times the pitch stiffness Σk x² (Σy² = {:.2} m², Σx² = {:.2} m²), \
         while I_r = {} kg·m² is {:.2} of I_p = {} kg·m²; so roll ({:.2} Hz uncoupled) must lie above pitch ({:.2} Hz). \
         Table 4's roll at 0.82 Hz below pitch at 1.42 Hz needs Σk y² / Σk x² = {:.3}.",
        r.stiffness_ratio,
        r.sum_y2_m2,
        r.sum_x2_m2,
        grouped(r.roll_inertia_kg_m2, 2),
        r.roll_inertia_kg_m2 / r.pitch_inertia_kg_m2,
        grouped(r.pitch_inertia_kg_m2, 2),
        r.roll_uncoupled_hz,
        r.pitch_uncoupled_hz,
        r.stiffness_ratio_for_table4
    ));
    if let Some(w) = &m.wheel_hop {
        let ([w0, w1], [p0, p1]) = (w.trackride_hz, w.paper_hz);
        let light = w.lightest_wheel_kg;
        evidence.push(format!(
            "Wheel hop: trackride {w0:.2}–{w1:.2} Hz, Table 4 {p0:.2}–{p1:.2} Hz. A {light:.2} kg wheel on its suspension, pad and track-tension springs \
             ({} N/m together) hops near {:.2} Hz; {p1:.2} Hz would need {} N/m, {:.1} times as stiff, or a {:.1} kg wheel.",
            grouped(w.wheel_rate_n_per_m, 0),
            w.hop_hz,
            grouped(w.rate_for_table4_n_per_m, 0),
            w.rate_for_table4_n_per_m / w.wheel_rate_n_per_m,
            w.mass_for_table4_kg
        ));
        rows.push(Row::new(
            "natural frequencies",
            "highest wheel hop",
            w1,
            p1,
            2,
            "Hz",
        ));
    }
    let diff = Diff {
        id: "modal_frequencies",
        title: "Natural frequencies: Table 4 does not follow from Tables 2–3".into(),
        evidence,
        explanation: "The paper's Table 4 cannot come from the masses, inertias, positions and rates of its Tables 2–3: the hull modes are in another order \
                      (roll cannot lie below pitch with these inertias and a track width larger than the pitch radius of the stations), and its wheel hop needs \
                      several times the stated stiffness or a fraction of the stated wheel mass. trackride reports what the tables give."
            .into(),
        values: Values::ModalFrequencies(m),
    };
    Rendered::new(diff, rows)
}

/// Static loads against Table 6.
pub(super) fn static_loads(l: &StaticLoads) -> Rendered<'_> {
    let mut evidence = vec![format!(
        "The weighbridge loads sum to {} N for one side; half the weight of the parameters given is {} N ({}), and the model's left side carries {} N.",
        grouped(l.paper_one_side_n, 0),
        grouped(l.half_weight_n, 0),
        pct(l.paper_one_side_n, l.half_weight_n),
        grouped(l.model_left_n, 0)
    )];
    if let Some(y) = &l.layout {
        let x_c = y.paper_load_centre_x_m;
        evidence.push(format!(
            "Per station the model gives {}–{} N, Table 6 {}–{} N. Table 6's loads, placed at the left stations' x, have their centre at x = {:+.3} m: \
             the weighed vehicle's CG sits {:.0} mm {} the CG the paper's Table 3 distances are measured from.",
            grouped(y.model_n[0], 0),
            grouped(y.model_n[1], 0),
            grouped(y.paper_n[0], 0),
            grouped(y.paper_n[1], 0),
            x_c,
            1e3 * x_c.abs(),
            if x_c < 0.0 { "behind" } else { "ahead of" }
        ));
    }
    let diff = Diff {
        id: "static_loads",
        title: "Static loads: the weighbridge Table 6 does not match the parameters' weight or layout".into(),
        evidence,
        explanation: "With equal wheel rates and no preload data the linear model spreads the weight by station position only. The weighbridge loads reflect the real \
                      vehicle's torsion-bar preloads and CG, which Tables 2–3 do not give, and their sum is below half the weight those tables imply \
                      (the sequential weighing, one wheel set at a time on the bridge, also tilts the vehicle)."
            .into(),
        values: Values::StaticLoads(l),
    };
    let rows = vec![Row::new(
        "static loads",
        "one side: model left side vs Table 6 sum",
        l.model_left_n,
        l.paper_one_side_n,
        0,
        "N",
    )];
    Rendered::new(diff, rows)
}

/// The stations without a damper.
pub(super) fn undamped_stations(u: &UndampedStations) -> Rendered<'_> {
    let names = u.stations.join(", ");
    let (z_with, f_with) = (u.min_zeta_with_pad, u.frequency_with_pad_hz);
    let (z_without, f_without) = (u.min_zeta_without_pad, u.frequency_without_pad_hz);
    let mut evidence = vec![format!(
        "Stations without a damper: {}. The least-damped wheel mode they dominate ({:.2} Hz) has ζ = {:.4} with the assumed track-pad damping of {} N·s/m: \
         its transient decays by a factor e in {:.1} s.",
        names,
        f_with,
        z_with,
        grouped(u.pad_damping_n_s_per_m, 0),
        u.decay_with_pad_s
    )];
    evidence.push(if z_without < 1e-6 {
        format!(
            "Without the pad damping that mode ({f_without:.2} Hz) has ζ = {z_without:.1e}, zero to round-off: nothing in the model damps it, and its run-in transient never decays."
        )
    } else {
        format!(
            "Without the pad damping that mode ({f_without:.2} Hz) has ζ = {z_without:.2e}: its transient would take {:.0} s to decay by a factor e, longer than the {} s run.",
            u.decay_without_pad_s, DURATION_S
        )
    });
    let diff = Diff {
        id: "undamped_stations",
        title: format!("Stations {names} carry no damper"),
        evidence,
        explanation: "The paper fits dampers at wheel stations 1, 2 and 6 only and gives no ground damping, so the wheels in between are held by springs alone; \
                      in a linear model their hop modes are undamped and a run-in transient never dies out. The default vehicle adds a small, labelled, \
                      assumed track-pad damping."
            .into(),
        values: Values::UndampedStations(u),
    };
    Rendered::new(diff, Vec::new())
}

/// The assumed seat and Table 12.
pub(super) fn seat(a: &SeatAssumed) -> Rendered<'_> {
    let (m, zeta, fs) = (a.mass_kg, a.zeta, a.uncoupled_hz);
    let n_assumed = a.assumed_values;
    let mut evidence = vec![format!(
        "The seat is {m} kg on {} N/m and {} N·s/m (ζ = {zeta:.2}, uncoupled {fs:.3} Hz) at x = {} m, y = {} m; {} of these five values marked assumed in the vehicle file \
         (the paper gives only its 2.25 Hz seat frequency).",
        grouped(a.stiffness_n_per_m, 0),
        grouped(a.damping_n_s_per_m, 0),
        a.x_m,
        a.y_m,
        if n_assumed == 5 {
            "all".to_string()
        } else {
            format!("{n_assumed}")
        }
    )];
    let mut rows = Vec::new();
    if let Some(x) = &a.at_excitation {
        let (f, t) = (x.frequency_hz, x.transmissibility);
        let (cg, floor, st, paper12) = (x.hull_cg_pp, x.floor_pp, x.seat_pp, x.paper_ratio);
        evidence.push(format!(
            "At the sine's {f:.3} Hz the seat spring transmits {t:.3} of its floor's motion. The floor under the seat, {} m ahead of the CG, moves with the hull's pitch: \
             its peak-to-peak acceleration is {floor:.2} m/s² against {cg:.2} m/s² at the CG, so the seat sees {st:.2} m/s² and seat ÷ CG is {:.2}, where Table 12 has {paper12:.2}. \
             For {paper12:.2} the seat floor would have to move {:.2} of the CG's acceleration: a seat near the pitch axis, or a hull that hardly pitches.",
            a.x_m, x.seat_over_cg, x.floor_over_cg_needed
        ));
        rows.push(Row::new(
            "seat",
            "seat ÷ hull CG p-p, sine, linear (Table 12)",
            x.seat_over_cg,
            paper12,
            2,
            "dimensionless",
        ));
    }
    let diff = Diff {
        id: "seat_assumed",
        title: "The driver seat is assumed, and its position decides Table 12".into(),
        evidence,
        explanation: "The paper gives no seat mass, stiffness, damping or position. The default seat is tuned to the paper's 2.25 Hz and placed where a BMP-II driver sits, \
                      front left; there the hull's pitch dominates the seat's input, so the seat-to-CG ratio says more about pitch and seat position than about the cushion."
            .into(),
        values: Values::Seat(a),
    };
    Rendered::new(diff, rows)
}
