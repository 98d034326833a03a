//! Element-by-element assembly of the system matrices.

use super::Model;
use crate::dof::Dof;
use crate::elements::belt::SpanEnd;
use crate::elements::suspension::DamperRates;
use crate::elements::{
    BeltSpan, Element, GroundContact, LinearMatrices, SeatMount, Stops, Suspension,
};
use crate::linalg::Matrix;
use crate::vehicle::{Side, TrackTension, Vehicle};

/// The vehicle's elements in model order: the seat, then per station its
/// suspension and its ground contact, then the belt spans of each side.
pub(super) fn elements(v: &Vehicle) -> Vec<Element> {
    let mut elements = vec![Element::Seat(SeatMount::new(
        (v.seat.x_m.value, v.seat.y_m.value),
        v.seat.stiffness_n_per_m.value,
        v.seat.damping_n_s_per_m.value,
    ))];
    let k_tt = match &v.track_tension {
        TrackTension::Parallel { stiffness_n_per_m } => Some(stiffness_n_per_m.value),
        TrackTension::None | TrackTension::Belt { .. } => None,
    };
    for (i, s) in v.stations.iter().enumerate() {
        let damper = s.damper.as_ref().map(|d| DamperRates {
            linear_n_s_per_m: v.linear_damping.pick(d),
            compression_n_s_per_m: d.compression_n_s_per_m.value,
            rebound_n_s_per_m: d.rebound_n_s_per_m.value,
        });
        let stops = s.travel.as_ref().map(|t| Stops {
            bump_m: t.bump_m.value,
            rebound_m: t.rebound_m.value,
            stiffness_n_per_m: t.stop_stiffness_n_per_m.value,
        });
        elements.push(Element::Suspension(Suspension::new(
            i,
            &s.name,
            (s.x_m.value, s.y_m.value),
            s.spring.wheel_rate_n_per_m.value,
            &s.spring.law,
            damper,
            stops,
        )));
        elements.push(Element::Ground(GroundContact::new(
            i,
            &s.name,
            s.ground.stiffness_n_per_m.value,
            s.ground.damping_n_s_per_m.value,
            k_tt,
        )));
    }
    if let TrackTension::Belt {
        tension_n,
        sprocket_x_m,
        idler_x_m,
    } = &v.track_tension
    {
        for side in [Side::Left, Side::Right] {
            elements.extend(
                belt_spans(
                    v,
                    side,
                    tension_n.value,
                    sprocket_x_m.value,
                    idler_x_m.value,
                )
                .into_iter()
                .map(Element::Belt),
            );
        }
    }
    elements
}

/// The spans of one side's belt: front hub → first wheel, wheel → wheel,
/// last wheel → rear hub (the hubs at the sprocket and idler, whichever is
/// further forward being the front one).
fn belt_spans(
    v: &Vehicle,
    side: Side,
    tension_n: f64,
    sprocket_x_m: f64,
    idler_x_m: f64,
) -> Vec<BeltSpan> {
    let wheel = |i: usize| SpanEnd {
        station: Some(i),
        name: &v.stations[i].name,
        x_m: v.stations[i].x_m.value,
        y_m: v.stations[i].y_m.value,
    };
    let hub = |name, x_m| SpanEnd {
        station: None,
        name,
        x_m,
        y_m: 0.0,
    };
    let idx: Vec<usize> = (0..v.stations.len())
        .filter(|&i| v.stations[i].side == side)
        .collect();
    let (first, last) = (idx[0], idx[idx.len() - 1]);
    let front = hub("front hub", sprocket_x_m.max(idler_x_m));
    let rear = hub("rear hub", sprocket_x_m.min(idler_x_m));
    let mut spans = vec![BeltSpan::new(side, tension_n, front, wheel(first))];
    for w in idx.windows(2) {
        spans.push(BeltSpan::new(side, tension_n, wheel(w[0]), wheel(w[1])));
    }
    spans.push(BeltSpan::new(side, tension_n, wheel(last), rear));
    spans
}

pub(super) fn assemble(v: &Vehicle) -> Model {
    let n_st = v.stations.len();
    let n = Dof::count(n_st);
    let station_names: Vec<String> = v.stations.iter().map(|s| s.name.clone()).collect();

    let mut mass_diag = vec![0.0; n];
    mass_diag[Dof::HULL_BOUNCE.index()] = v.hull.mass_kg.value;
    mass_diag[Dof::HULL_PITCH.index()] = v.hull.pitch_inertia_kg_m2.value;
    mass_diag[Dof::HULL_ROLL.index()] = v.hull.roll_inertia_kg_m2.value;
    mass_diag[Dof::SEAT_BOUNCE.index()] = v.seat.mass_kg.value;
    for (i, s) in v.stations.iter().enumerate() {
        mass_diag[Dof::wheel(i).index()] = s.wheel_mass_kg.value;
    }
    let elements = elements(v);

    let mut M = Matrix::zeros(n, n);
    for (d, &m) in mass_diag.iter().enumerate() {
        M[(d, d)] = m;
    }
    let mut K = Matrix::zeros(n, n);
    let mut C = Matrix::zeros(n, n);
    let mut K_r = Matrix::zeros(n, n_st);
    let mut C_r = Matrix::zeros(n, n_st);
    let mut mats = LinearMatrices {
        K: &mut K,
        C: &mut C,
        K_r: &mut K_r,
        C_r: &mut C_r,
    };
    for e in &elements {
        e.assemble_into(&mut mats);
    }

    Model {
        dof_ids: (0..n)
            .map(|d| Dof::from_index(d).id(&station_names))
            .collect(),
        station_names,
        mass_diag,
        M,
        C,
        K,
        K_r,
        C_r,
        elements,
        gravity_m_per_s2: v.gravity_m_per_s2.value,
    }
}
