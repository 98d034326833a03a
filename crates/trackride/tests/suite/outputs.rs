//! The one output list (`trackride::model::outputs::all`) feeds the time
//! recorder and the frequency response alike.

use crate::common;

use common::spec::{Spec, St, Track};
use trackride::dof::Dof;
use trackride::elements::Element;
use trackride::model::outputs::{ChannelKind, Term, all};
use trackride::sim::Solver;
use trackride::transmissibility::LinearOutput;
use trackride::{Model, Vehicle};

/// The recorder's channels, the frequency-response outputs and their
/// units all come from this one list.
#[test]
fn one_list_feeds_the_recorder_and_the_frequency_response() {
    let v = Vehicle::bmp2();
    let m = Model::from_vehicle(&v);
    let all = all(&v, &m);
    let channels = trackride::sim::available_channels(&v);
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

/// The seat mount's outputs are the seat's and the floor's motion; a belt
/// span's output is its force `(T / L) δ`, including the static stretch:
/// at rest on a flat road it is the span's static tension, and over a sine
/// it swings about it.
#[test]
fn seat_and_belt_spans_define_their_own_outputs() {
    let stations = [true, false]
        .into_iter()
        .flat_map(|left| {
            (0..4).map(move |i| St {
                left,
                x: 1.6 - 0.9 * i as f64,
                y: if left { 1.2 } else { -1.2 },
                wheel_mass: 140.0,
                k: 80_000.0,
                damper: Some((5_000.0, 900.0)),
                ground: None,
            })
        })
        .collect();
    let v = Spec {
        gravity: 9.80665,
        linear_damping: "compression",
        hull: (12_000.0, 30_000.0, 9_000.0),
        seat: (90.0, 60_000.0, 700.0, 0.8, 0.4),
        ground: (500_000.0, 1_000.0),
        track: Track::Belt(40_000.0, 2.4, -1.6),
        stations,
    }
    .vehicle();
    let m = Model::from_vehicle(&v);
    let outputs = all(&v, &m);
    let names: Vec<&str> = outputs.iter().map(|o| o.name.as_str()).collect();
    for seat in [
        "accel_seat",
        "accel_seat_floor",
        "disp_seat",
        "disp_seat_floor",
    ] {
        assert!(names.contains(&seat), "{seat}");
    }
    let floor = outputs
        .iter()
        .find(|o| o.name == "disp_seat_floor")
        .unwrap();
    assert_eq!(
        floor.terms,
        [
            Term::Q(Dof::HULL_BOUNCE, 1.0),
            Term::Q(Dof::HULL_PITCH, 0.8),
            Term::Q(Dof::HULL_ROLL, 0.4)
        ]
    );
    let statics = trackride::statics::solve(&v, &m).unwrap();
    let belts: Vec<(usize, f64)> = m
        .elements
        .iter()
        .enumerate()
        .filter(|(_, e)| matches!(e, Element::Belt(_)))
        .map(|(i, e)| (i, e.static_tension_n(&statics.q)))
        .collect();
    // Front hub, three wheel-to-wheel spans, rear hub: five a side.
    assert_eq!(belts.len(), 10);
    let belt_outputs: Vec<_> = outputs
        .iter()
        .filter(|o| o.name.starts_with("belt_force_"))
        .collect();
    assert_eq!(belt_outputs.len(), belts.len());
    assert!(names.contains(&"belt_force_left_front_hub_L1"), "{names:?}");
    assert!(names.contains(&"belt_force_right_R3_R4"), "{names:?}");
    let flat = common::faded_sine(20.0, 2.0, 7.0, 0.0, 7.0);
    let rest = common::run(&v, &m, &flat, 5.0, 1.0, 1e-3, Solver::Linear);
    let sine = common::faded_sine(20.0, 2.0, 7.0, 0.05, 7.0);
    let moving = common::run(&v, &m, &sine, 5.0, 4.0, 1e-3, Solver::Linear);
    let mut swings = 0;
    for (o, &(_, n0)) in belt_outputs.iter().zip(&belts) {
        let at_rest = common::data(&rest, &o.name);
        assert!(
            at_rest
                .iter()
                .all(|f| (f - n0).abs() <= 1e-9 * (1.0 + n0.abs())),
            "{}: {} vs {n0}",
            o.name,
            at_rest[0]
        );
        let f = common::data(&moving, &o.name);
        swings += usize::from(common::max_abs(&f.iter().map(|x| x - n0).collect::<Vec<_>>()) > 1.0);
    }
    assert!(
        swings > belts.len() / 2,
        "{swings} of {} spans move",
        belts.len()
    );
}
