//! Every output of a vehicle, in the order channels are listed: the
//! vehicle-level ones defined here, then each element's own (its file in
//! [`crate::elements`]). The type is [`crate::output::Output`].

use super::Model;
use crate::dof::Dof;
use crate::elements::Element;
pub use crate::output::{ChannelKind, Output, Term};
use crate::vehicle::Vehicle;

/// `w` times the vertical motion of hull point (x, y): `Z_h + x θ + y φ`.
fn hull_point(make: fn(Dof, f64) -> Term, x_m: f64, y_m: f64) -> Vec<Term> {
    vec![
        make(Dof::HULL_BOUNCE, 1.0),
        make(Dof::HULL_PITCH, x_m),
        make(Dof::HULL_ROLL, y_m),
    ]
}

/// Every output of `vehicle` assembled as `model`, in channel order:
/// accelerations (hull CG, hull at each station, sensors, seat and seat
/// floor from the seat mount, wheels), pitch and roll rates, displacements, road heights, then the
/// elements' outputs (suspension deflections and forces, contact forces),
/// the hull force sums, the lift-off states and, with the `belt`
/// track-tension model, the belt spans' forces.
pub fn all(vehicle: &Vehicle, model: &Model) -> Vec<Output> {
    use ChannelKind::{Acceleration, AngularRate, Displacement, Force};
    let mut list = Vec::new();
    list.push(Output::new(
        "accel_hull_cg".into(),
        "vertical acceleration of the hull CG".into(),
        Acceleration,
        vec![Term::Qdd(Dof::HULL_BOUNCE, 1.0)],
    ));
    for s in &vehicle.stations {
        list.push(Output::new(
            format!("accel_hull_{}", s.name),
            format!(
                "vertical acceleration of the hull at station {} (arm pivot)",
                s.name
            ),
            Acceleration,
            hull_point(Term::Qdd, s.x_m.value, s.y_m.value),
        ));
    }
    for s in &vehicle.sensors {
        list.push(Output::new(
            format!("accel_sensor_{}", s.name),
            format!("vertical acceleration of the hull at sensor {}", s.name),
            Acceleration,
            hull_point(Term::Qdd, s.x_m.value, s.y_m.value),
        ));
    }
    let seat = model.elements.iter().find_map(|e| match e {
        Element::Seat(s) => Some(s),
        _ => None,
    });
    if let Some(seat) = seat {
        list.extend(seat.acceleration_outputs());
    }
    for (i, s) in vehicle.stations.iter().enumerate() {
        list.push(Output::new(
            format!("accel_wheel_{}", s.name),
            format!("vertical acceleration of road wheel {}", s.name),
            Acceleration,
            vec![Term::Qdd(Dof::wheel(i), 1.0)],
        ));
    }
    list.push(Output::new(
        "pitch_rate".into(),
        "hull pitch rate (nose up positive)".into(),
        AngularRate,
        vec![Term::Qd(Dof::HULL_PITCH, 1.0)],
    ));
    list.push(Output::new(
        "roll_rate".into(),
        "hull roll rate (left up positive)".into(),
        AngularRate,
        vec![Term::Qd(Dof::HULL_ROLL, 1.0)],
    ));
    list.push(Output::new(
        "disp_hull_cg".into(),
        "hull CG vertical displacement from static".into(),
        Displacement,
        vec![Term::Q(Dof::HULL_BOUNCE, 1.0)],
    ));
    if let Some(seat) = seat {
        list.extend(seat.displacement_outputs());
    }
    for (i, s) in vehicle.stations.iter().enumerate() {
        list.push(Output::new(
            format!("road_{}", s.name),
            format!("road height under station {}", s.name),
            Displacement,
            vec![Term::Road(i, 1.0)],
        ));
    }
    element_outputs(model, &mut list);
    let suspensions: Vec<usize> = (0..model.elements.len())
        .filter(|&i| matches!(model.elements[i], Element::Suspension(_)))
        .collect();
    for (name, description, with_static) in [
        (
            "hull_force_total",
            "sum of suspension forces into the hull, including static",
            true,
        ),
        (
            "hull_force_dyn",
            "sum of suspension forces into the hull, dynamic part",
            false,
        ),
    ] {
        let terms = suspensions
            .iter()
            .map(|&element| Term::Force {
                element,
                weight: -1.0,
                with_static,
            })
            .collect();
        // Summed from −0.0, the additive identity, as `Iterator::sum` does.
        list.push(Output::new(name.into(), description.into(), Force, terms).starting_at(-0.0));
    }
    for (i, e) in model.elements.iter().enumerate() {
        if let Element::Ground(g) = e {
            list.push(g.lift_off_output(i));
        }
    }
    for (i, e) in model.elements.iter().enumerate() {
        if let Element::Belt(b) = e {
            list.push(b.force_output(i));
        }
    }
    list
}

/// The elements' own outputs, kind after kind: every suspension deflection,
/// every suspension force, every contact force.
fn element_outputs(model: &Model, list: &mut Vec<Output>) {
    let els = &model.elements;
    for e in els {
        if let Element::Suspension(s) = e {
            list.push(s.deflection_output());
        }
    }
    for (i, e) in els.iter().enumerate() {
        if let Element::Suspension(s) = e {
            list.push(s.force_output(i));
        }
    }
    for (i, e) in els.iter().enumerate() {
        if let Element::Ground(g) = e {
            list.push(g.force_output(i));
        }
    }
}
