//! The ride-limiting speed on the BMP-II: the physics the curve must obey
//! (rougher is slower, the linear model's exact scaling with roughness),
//! reproducibility by seed, the choice of road length and output step,
//! honest out-of-range reporting and the obstacle search.

use std::sync::OnceLock;

use trackride::mobility::obstacle::ObstacleSettings;
use trackride::mobility::ride_limit::{self, DEFAULT_LENGTH_M, RideLimitSettings, Study};
use trackride::mobility::{
    LimitSpeed, RideLimitError, RoughnessLevel, SearchSettings, absorbed_power_w,
    obstacle_limit_speed, peak_seat_accel_mps2, ride_limit_speed, study,
};
use trackride::terrain::{Iso8608, Surface};
use trackride::units::STANDARD_GRAVITY_M_PER_S2;
use trackride::{Model, Vehicle};

fn bmp2() -> &'static (Vehicle, Model) {
    static V: OnceLock<(Vehicle, Model)> = OnceLock::new();
    V.get_or_init(|| {
        let v = Vehicle::bmp2();
        let m = Model::from_vehicle(&v);
        (v, m)
    })
}

fn classes(letters: &str, road: &Iso8608) -> Vec<RoughnessLevel> {
    letters
        .chars()
        .map(|c| RoughnessLevel::class(c, road).unwrap())
        .collect()
}

/// The A–H curve on the defaults, computed once for the tests that read it.
fn default_curve() -> &'static Study {
    static S: OnceLock<Study> = OnceLock::new();
    S.get_or_init(|| {
        let (v, m) = bmp2();
        let s = RideLimitSettings::default();
        study(v, m, &classes("ABCDEFGH", &s.road), &s, None, &|_| {}).unwrap()
    })
}

/// Settings for the cheaper single-level tests: searches from 10 km/h.
fn from_10_kmh(length_m: f64, seed: u64) -> RideLimitSettings {
    RideLimitSettings {
        length_m,
        road: Iso8608 {
            seed,
            ..ride_limit::default_road()
        },
        search: SearchSettings {
            min_speed_mps: 10.0 / 3.6,
            ..SearchSettings::default()
        },
        ..RideLimitSettings::default()
    }
}

fn limit_kmh(s: &RideLimitSettings, class: char) -> f64 {
    let (v, m) = bmp2();
    let level = RoughnessLevel::class(class, &s.road).unwrap();
    let r = ride_limit_speed(v, m, &level, s, &|| {}).unwrap();
    3.6 * r.outcome.speed_mps().expect("found")
}

#[test]
fn rougher_roads_give_lower_limit_speeds() {
    let curve = default_curve();
    let mut last = f64::INFINITY;
    let mut found = 0;
    for l in &curve.levels {
        match &l.outcome {
            LimitSpeed::Found {
                speed_mps, value, ..
            } => {
                assert!(*speed_mps < last, "{}: {speed_mps} m/s", l.level.label());
                assert!(
                    (value - 6.0).abs() < 0.06,
                    "{}: P = {value}",
                    l.level.label()
                );
                last = *speed_mps;
                found += 1;
            }
            // Smooth classes first (beyond the range), never after a found one.
            LimitSpeed::BeyondRange { value, .. } => {
                assert_eq!(found, 0, "{}", l.level.label());
                assert!(*value < 6.0);
            }
            LimitSpeed::BelowRange { .. } => {
                assert!(found > 0, "{}", l.level.label());
                last = 0.0;
            }
        }
    }
    assert!(found >= 3, "{curve:?}");
    assert!(matches!(
        curve.levels[0].outcome,
        LimitSpeed::BeyondRange { .. }
    ));
}

#[test]
fn linear_power_scales_exactly_with_the_class() {
    // Same seed: the class E road is exactly twice the class D road, so the
    // linear model's seat acceleration doubles and the absorbed power at the
    // same speed is exactly four times (to rounding).
    let (v, m) = bmp2();
    let s = RideLimitSettings {
        length_m: 300.0,
        ..RideLimitSettings::default()
    };
    let [d, e] = [
        s.course(&classes("D", &s.road)[0]),
        s.course(&classes("E", &s.road)[0]),
    ];
    let (Surface::Tabulated(td), Surface::Tabulated(te)) = (&d.surface, &e.surface) else {
        panic!("tabulated roads")
    };
    for i in 0..td.left_m.len() {
        assert_eq!(2.0 * td.left_m[i], te.left_m[i]);
        assert_eq!(2.0 * td.right_m[i], te.right_m[i]);
    }
    for kmh in [7.0, 25.0] {
        let pd = absorbed_power_w(v, m, &d, kmh / 3.6, &s).unwrap();
        let pe = absorbed_power_w(v, m, &e, kmh / 3.6, &s).unwrap();
        assert!(pd > 0.0);
        assert!((pe / pd - 4.0).abs() < 1e-12, "{kmh} km/h: {pe} / {pd}");
    }
}

#[test]
fn same_seed_same_result_other_seed_slightly_different() {
    let a = limit_kmh(&from_10_kmh(DEFAULT_LENGTH_M, 8608), 'F');
    let b = limit_kmh(&from_10_kmh(DEFAULT_LENGTH_M, 8608), 'F');
    assert_eq!(a, b);
    let c = limit_kmh(&from_10_kmh(DEFAULT_LENGTH_M, 1), 'F');
    assert_ne!(a, c);
    assert!((c / a - 1.0).abs() < 0.05, "{a} vs {c} km/h");
}

#[test]
fn length_converges() {
    // Over the default length three seeds agree within 5 %, and their mean
    // is within 5 % of the limit over a road three times as long.
    let seeds = [8608, 1, 2];
    let speeds: Vec<f64> = seeds
        .iter()
        .map(|&seed| limit_kmh(&from_10_kmh(DEFAULT_LENGTH_M, seed), 'F'))
        .collect();
    let mean = speeds.iter().sum::<f64>() / speeds.len() as f64;
    for v in &speeds {
        assert!((v / mean - 1.0).abs() < 0.05, "{speeds:?}");
    }
    let long = limit_kmh(&from_10_kmh(3.0 * DEFAULT_LENGTH_M, 8608), 'F');
    assert!((mean / long - 1.0).abs() < 0.05, "{mean} vs {long}");
}

#[test]
fn halving_the_step_changes_power_below_one_percent() {
    let (v, m) = bmp2();
    let s = RideLimitSettings::default();
    let half = RideLimitSettings {
        dt_s: 0.5 * s.dt_s,
        ..s.clone()
    };
    let course = s.course(&classes("E", &s.road)[0]);
    for kmh in [5.0, 20.0, 60.0] {
        let p = absorbed_power_w(v, m, &course, kmh / 3.6, &s).unwrap();
        let p_half = absorbed_power_w(v, m, &course, kmh / 3.6, &half).unwrap();
        assert!(
            (p_half / p - 1.0).abs() < 0.01,
            "{kmh} km/h: {p} vs {p_half} W"
        );
    }
}

#[test]
fn out_of_range_is_reported_not_invented() {
    let (v, m) = bmp2();
    let s = RideLimitSettings {
        length_m: 300.0,
        ..RideLimitSettings::default()
    };
    let smooth = RoughnessLevel::rms(1e-4, &s.road).unwrap();
    let extreme = RoughnessLevel::rms(20.0, &s.road).unwrap();
    let r = study(v, m, &[smooth, extreme], &s, None, &|_| {}).unwrap();
    match r.levels[0].outcome {
        LimitSpeed::BeyondRange {
            speed_mps, value, ..
        } => {
            assert_eq!(speed_mps, s.search.max_speed_mps);
            assert!(value < 6.0);
        }
        ref o => panic!("smooth road: {o:?}"),
    }
    match r.levels[1].outcome {
        LimitSpeed::BelowRange {
            speed_mps, value, ..
        } => {
            assert_eq!(speed_mps, s.search.min_speed_mps);
            assert!(value >= 6.0);
        }
        ref o => panic!("extreme road: {o:?}"),
    }
    assert_eq!(r.levels[0].outcome.speed_mps(), None);
}

#[test]
fn bad_settings_are_errors_not_panics() {
    let (v, m) = bmp2();
    let road = ride_limit::default_road();
    let level = RoughnessLevel::class('D', &road).unwrap();
    for bad in [
        RideLimitSettings {
            limit_w: 0.0,
            ..RideLimitSettings::default()
        },
        RideLimitSettings {
            length_m: -1.0,
            ..RideLimitSettings::default()
        },
        // 50 Hz: below what the absorbed-power filter accepts.
        RideLimitSettings {
            dt_s: 0.02,
            ..RideLimitSettings::default()
        },
    ] {
        let e = ride_limit_speed(v, m, &level, &bad, &|| {}).unwrap_err();
        assert!(matches!(e, RideLimitError::BadSetting { .. }), "{e}");
    }
    let e = obstacle_limit_speed(v, m, &ObstacleSettings::new(-0.1), &|| {}).unwrap_err();
    assert!(matches!(e, RideLimitError::BadSetting { .. }), "{e}");
}

#[test]
fn obstacle_limit_is_where_the_peak_reaches_it() {
    let (v, m) = bmp2();
    let limit_mps2 = 0.8 * STANDARD_GRAVITY_M_PER_S2;
    let o = ObstacleSettings {
        limit_mps2,
        ..ObstacleSettings::new(0.2)
    };
    let r = obstacle_limit_speed(v, m, &o, &|| {}).unwrap();
    let LimitSpeed::Found {
        speed_mps,
        bracket_mps,
        value,
        ..
    } = r.outcome
    else {
        panic!("{r:?}")
    };
    assert!(bracket_mps[0] <= speed_mps && speed_mps <= bracket_mps[1]);
    assert!((value / limit_mps2 - 1.0).abs() < 0.02, "{value}");
    let again = peak_seat_accel_mps2(v, m, &o, speed_mps).unwrap();
    assert_eq!(again, value);
    // Below the bracket the peak is under the limit.
    let below = peak_seat_accel_mps2(v, m, &o, bracket_mps[0]).unwrap();
    assert!(below < limit_mps2, "{below}");
}

#[test]
fn obstacle_step_and_settling_time_suffice() {
    // Halving the 1 ms step changes the peak by well under 1 % (0.08 % here,
    // the largest of 3–60 km/h and 0.2–0.5 m), and simulating 5 s instead of
    // 2 s after the rear wheel leaves the obstacle finds no later peak.
    let (v, m) = bmp2();
    let o = ObstacleSettings::new(0.2);
    let speed_mps = 30.0 / 3.6;
    let a = peak_seat_accel_mps2(v, m, &o, speed_mps).unwrap();
    let half = ObstacleSettings {
        dt_s: 0.5 * o.dt_s,
        ..o.clone()
    };
    let b = peak_seat_accel_mps2(v, m, &half, speed_mps).unwrap();
    assert!((b / a - 1.0).abs() < 0.005, "{a} vs {b}");
    let longer = ObstacleSettings {
        settle_s: 5.0,
        ..o.clone()
    };
    assert_eq!(peak_seat_accel_mps2(v, m, &longer, speed_mps).unwrap(), a);
}

#[test]
fn bump_stops_and_lift_off_raise_the_obstacle_peak() {
    // A 0.5 m obstacle at 30 km/h passes the 150 mm bump travel: with the
    // stops and lift-off of the nonlinear model the seat peak is about twice
    // the linear model's.
    let (v, m) = bmp2();
    let linear = ObstacleSettings::new(0.5);
    let nonlinear = ObstacleSettings {
        solver: trackride::sim::Solver::Nonlinear {
            method: trackride::sim::NonlinearMethod::Dopri5,
            options: trackride::sim::NonlinearOptions::ALL,
            tolerances: trackride::sim::Tolerances::default(),
        },
        ..linear.clone()
    };
    let a_lin = peak_seat_accel_mps2(v, m, &linear, 30.0 / 3.6).unwrap();
    let a_nl = peak_seat_accel_mps2(v, m, &nonlinear, 30.0 / 3.6).unwrap();
    assert!(a_nl > 1.5 * a_lin, "nonlinear {a_nl}, linear {a_lin} m/s²");
    // The bare arc (no enveloping) stopped the nonlinear solver at 2 km/h on
    // a 0.2 m obstacle (unbounded road velocity at its edges); enveloped, it runs.
    let small = ObstacleSettings {
        height_m: 0.2,
        ..nonlinear
    };
    assert!(peak_seat_accel_mps2(v, m, &small, 2.0 / 3.6).unwrap() > 0.0);
}

#[test]
fn shared_unit_road_equals_simulating_the_level() {
    // The linear curve takes P = G_d(n₀) · P₁(v) from the unit road; at the
    // limit found for class F that equals simulating class F's own road.
    let (v, m) = bmp2();
    let s = RideLimitSettings::default();
    let f = &default_curve().levels[5];
    assert_eq!(f.level.class, Some('F'));
    let LimitSpeed::Found {
        speed_mps, value, ..
    } = f.outcome
    else {
        panic!("{f:?}")
    };
    let direct = absorbed_power_w(v, m, &s.course(&f.level), speed_mps, &s).unwrap();
    assert!(
        (direct / value - 1.0).abs() < 1e-12,
        "{direct} vs {value} W"
    );
}
