//! Bounded work (issue #10 §2): a run's cost grows linearly with its
//! duration, and a model too stiff for the chosen solver is refused at once
//! instead of running for minutes.

use trackride::sim::{NonlinearOptions, RoadInput, Simulator, Solver, Tolerances};
use trackride::terrain::Course;
use trackride::{Model, Vehicle};

/// Channels of the decay tests: displacements, rates and accelerations of
/// the hull, the seat and a wheel (what the state and its derivative give).
const DECAY_CHANNELS: [&str; 7] = [
    "disp_hull_cg",
    "disp_seat",
    "accel_seat",
    "pitch_rate",
    "roll_rate",
    "accel_wheel_L1",
    "susp_defl_L1",
];

/// After the road ends the motion decays: the BMP-II's least damped mode
/// (hull bounce, ζ ω ≈ 0.4 /s) takes about 1,750 s from centimetres to the
/// subnormal numbers below 2.2e-308, on which the processor spends a
/// hundred times longer per multiply-add; a seat-only run of 8,000 s took
/// 40 times as long as one of 2,000 s. A run of 2,600 s over `sine-7m`
/// (the rear wheel leaves it at 69 s) passes that point: no sample of any
/// solver may be subnormal, and the decayed motion must end as exact zeros.
#[test]
fn decayed_motion_never_becomes_subnormal() {
    let vehicle = Vehicle::bmp2();
    let model = Model::from_vehicle(&vehicle);
    let course = Course::builtin("sine-7m").unwrap();
    let nonlinear = Solver::Nonlinear {
        options: NonlinearOptions::ALL,
        tolerances: Tolerances::default(),
    };
    for solver in [Solver::Linear, nonlinear] {
        let sim = Simulator::new(&vehicle, &model, 5e-3, solver, Some(&DECAY_CHANNELS)).unwrap();
        let road = RoadInput::new(&vehicle, &course, 15.0 / 3.6);
        let r = sim.run(&road, 15.0 / 3.6, 2600.0, &mut |_| {}).unwrap();
        assert_eq!(r.channels.len(), DECAY_CHANNELS.len());
        for ch in &r.channels {
            let bad = ch.data.iter().position(|v| *v != 0.0 && !v.is_normal());
            assert!(
                bad.is_none(),
                "{solver:?}: {} is subnormal ({:e}) at t = {} s",
                ch.name,
                ch.data[bad.unwrap()],
                r.time_s[bad.unwrap()]
            );
            assert_eq!(
                ch.data.last().copied(),
                Some(0.0),
                "{solver:?}: {} has not decayed to zero",
                ch.name
            );
        }
    }
}
