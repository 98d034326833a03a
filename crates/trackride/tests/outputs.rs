//! The one output list (`trackride::model::outputs::all`) feeds the time
//! recorder and the frequency response alike.

use trackride::dof::Dof;
use trackride::model::outputs::{ChannelKind, all};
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
