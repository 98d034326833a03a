//! Output definitions: every signal the model can produce, defined once as
//! a linear combination of the state, the road and element forces, with a
//! unit. The time simulation's recorder, the frequency responses
//! ([`crate::transmissibility`]) and the report all read these.
//!
//! An [`Output`] is
//! `y = s · (c₀ + Σ a_q q + Σ a_v q̇ + Σ a_a q̈ + Σ b r + Σ w N_e)`, with `N_e`
//! an element's tension (its dynamic part, or static plus dynamic), summed
//! term after term in order starting from the constant `c₀` (or from the
//! first term when there is none), in SI units (angular rates in rad/s).
//! An indicator output is 1 where that sum is not positive and 0 elsewhere
//! (a lifted wheel). What a user sees is [`ChannelKind::display_unit`]: the
//! edges (files, tables, plots) multiply by [`ChannelKind::display_scale`].

use serde::Serialize;

use super::Model;
use crate::dof::Dof;
use crate::elements::Element;
use crate::vehicle::Vehicle;

/// Physical kind of an output (selects its unit and metrics at the edges).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum ChannelKind {
    /// Vertical acceleration, m/s².
    Acceleration,
    /// Angular rate: rad/s in the engine, written and shown in deg/s
    /// ([`ChannelKind::display_unit`]).
    AngularRate,
    /// Displacement, m.
    Displacement,
    /// Force, N.
    Force,
    /// A 0/1 state.
    State,
}

impl ChannelKind {
    /// SI unit of the engine's values (samples, metrics, spectra, frequency
    /// responses): m/s², rad/s, m, N.
    pub fn unit(self) -> &'static str {
        match self {
            ChannelKind::Acceleration => "m/s^2",
            ChannelKind::AngularRate => "rad/s",
            ChannelKind::Displacement => "m",
            ChannelKind::Force => "N",
            ChannelKind::State => "-",
        }
    }

    /// Unit in which a value is shown to or written for a user: deg/s for an
    /// angular rate, [`ChannelKind::unit`] otherwise.
    pub fn display_unit(self) -> &'static str {
        match self {
            ChannelKind::AngularRate => "deg/s",
            k => k.unit(),
        }
    }

    /// Factor `s` from the SI value to the shown one ([`ChannelKind::display_unit`]):
    /// `180/π` for an angular rate, 1 otherwise. A spectral density scales by `s²`;
    /// a ratio of two channels by `s_out / s_in`.
    pub fn display_scale(self) -> f64 {
        match self {
            ChannelKind::AngularRate => crate::units::rad_to_deg(1.0),
            _ => 1.0,
        }
    }

    /// `x` (SI) in [`ChannelKind::display_unit`]: `s x`.
    pub fn to_display(self, x: f64) -> f64 {
        x * self.display_scale()
    }
}

/// One term of an [`Output`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub enum Term {
    /// `a q_j`.
    Q(Dof, f64),
    /// `a q̇_j`.
    Qd(Dof, f64),
    /// `a q̈_j`.
    Qdd(Dof, f64),
    /// `b r_s`, road height under station `s`.
    Road(usize, f64),
    /// `w (N₀ + N)` of model element `element` (`with_static`), or `w N`.
    Force {
        /// Index into [`Model::elements`].
        element: usize,
        /// Weight w.
        weight: f64,
        /// Whether the static tension N₀ is included.
        with_static: bool,
    },
}

/// One output signal.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Output {
    /// Machine name, e.g. `accel_hull_cg`, `susp_force_L4`.
    pub name: String,
    /// What it measures.
    pub description: String,
    /// Kind (unit and display scale).
    pub kind: ChannelKind,
    /// Constant the sum starts from (static parts are in the force terms).
    pub constant: Option<f64>,
    /// Terms, summed in order.
    pub terms: Vec<Term>,
    /// 1 where the sum is not positive, 0 elsewhere.
    pub indicator: bool,
}

impl Output {
    /// An output of `terms`, summed from the first term.
    pub fn new(name: String, description: String, kind: ChannelKind, terms: Vec<Term>) -> Self {
        Self {
            name,
            description,
            kind,
            constant: None,
            terms,
            indicator: false,
        }
    }

    /// The same output summed from `constant`.
    pub fn starting_at(mut self, constant: f64) -> Self {
        self.constant = Some(constant);
        self
    }

    /// Whether the output is linear in the state and road (not an
    /// indicator), so it has a frequency response (of its dynamic part).
    pub fn is_linear(&self) -> bool {
        !self.indicator
    }
}

/// `w` times the vertical motion of hull point (x, y): `Z_h + x θ + y φ`.
fn hull_point(make: fn(Dof, f64) -> Term, x_m: f64, y_m: f64) -> Vec<Term> {
    vec![
        make(Dof::HULL_BOUNCE, 1.0),
        make(Dof::HULL_PITCH, x_m),
        make(Dof::HULL_ROLL, y_m),
    ]
}

/// Every output of `vehicle` assembled as `model`, in channel order:
/// accelerations (hull CG, hull at each station, sensors, seat, seat floor,
/// wheels), pitch and roll rates, displacements, road heights, then the
/// elements' outputs (suspension deflections and forces, contact forces),
/// the hull force sums and the lift-off states.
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
    let (seat_x, seat_y) = (vehicle.seat.x_m.value, vehicle.seat.y_m.value);
    list.push(Output::new(
        "accel_seat".into(),
        "vertical acceleration of the driver seat".into(),
        Acceleration,
        vec![Term::Qdd(Dof::SEAT_BOUNCE, 1.0)],
    ));
    list.push(Output::new(
        "accel_seat_floor".into(),
        "vertical acceleration of the hull floor under the seat".into(),
        Acceleration,
        hull_point(Term::Qdd, seat_x, seat_y),
    ));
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
    list.push(Output::new(
        "disp_seat".into(),
        "seat vertical displacement from static".into(),
        Displacement,
        vec![Term::Q(Dof::SEAT_BOUNCE, 1.0)],
    ));
    list.push(Output::new(
        "disp_seat_floor".into(),
        "hull floor under the seat, vertical displacement from static".into(),
        Displacement,
        hull_point(Term::Q, seat_x, seat_y),
    ));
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::transmissibility::LinearOutput;

    /// The recorder's channels, the frequency-response outputs and their
    /// units all come from this one list.
    #[test]
    fn one_list_feeds_the_recorder_and_the_frequency_response() {
        let v = Vehicle::bmp2();
        let m = Model::from_vehicle(&v);
        let all = all(&v, &m);
        let channels = crate::sim::available_channels(&v);
        assert_eq!(all.len(), channels.len());
        for (o, (name, _, kind)) in all.iter().zip(&channels) {
            assert_eq!((&o.name, o.kind), (name, *kind));
        }
        // Every channel the frequency response had before is still there.
        for name in [
            "accel_hull_cg",
            "accel_seat",
            "accel_seat_floor",
            "pitch_rate",
            "roll_rate",
            "disp_hull_cg",
            "disp_seat",
            "hull_force_dyn",
            "accel_hull_L1",
            "accel_wheel_R6",
            "susp_defl_L3",
            "susp_force_R2",
            "road_L6",
            "accel_sensor_turret_ring",
        ] {
            assert!(LinearOutput::by_name(&v, &m, name).is_ok(), "{name}");
        }
        assert!(LinearOutput::by_name(&v, &m, "lift_off_L1").is_err());
        // Angular rates: rad/s in the engine (θ̇ itself), deg/s shown.
        let pitch = LinearOutput::by_name(&v, &m, "pitch_rate").unwrap();
        assert_eq!(pitch.a_v[Dof::HULL_PITCH.index()], 1.0);
        assert_eq!(ChannelKind::AngularRate.unit(), "rad/s");
        assert_eq!(ChannelKind::AngularRate.display_unit(), "deg/s");
        assert_eq!(ChannelKind::AngularRate.to_display(1.0), 1f64.to_degrees());
        assert_eq!(ChannelKind::Acceleration.display_unit(), "m/s^2");
        assert_eq!(ChannelKind::Force.display_scale(), 1.0);
    }
}
