//! Physically meaningless vehicles are refused, or warned about, never
//! computed silently (issue 10 §3): a mechanism, a wheel that would lift, a
//! hull that leans at rest, a spring too soft for its load, a static
//! deflection beyond the bump travel; and the physical lower bounds of the
//! vehicle file's ranges.
//!
//! Every vehicle is the embedded BMP-II text with a precise edit; expected
//! lines are found in the edited text, never hard-coded.

use trackride::physical::{self, MAX_STATIC_DEFLECTION_M, Severity};
use trackride::terrain::{Course, Tabulated};
use trackride::vehicle::{BMP2_TOML, CheckedVehicle};
use trackride::{InputError, Model, Vehicle, modal, statics};

const FILE: &str = "phys.toml";

// ------------------------------------------------------------ text edits --

/// The file before the first `[[stations]]`, and each station block.
fn split_stations(text: &str) -> (String, Vec<String>) {
    let mut parts = text.split("[[stations]]");
    let head = parts.next().expect("head").to_string();
    let blocks = parts.map(|b| format!("[[stations]]{b}")).collect();
    (head, blocks)
}

/// The first `x_m = { value = X` of a station block, X replaced by `f(X)`.
fn map_x(block: &str, f: impl Fn(f64) -> f64) -> String {
    let key = "x_m = { value = ";
    let at = block.find(key).expect("station x_m") + key.len();
    let end = at + block[at..].find(',').expect("comma after the value");
    let x: f64 = block[at..end].parse().expect("x is a number");
    format!("{}{:?}{}", &block[..at], f(x), &block[end..])
}

/// BMP-II with every station moved by `dx_m` (the CG moves aft of the
/// wheelbase centre by as much).
fn shifted(dx_m: f64) -> String {
    let (head, blocks) = split_stations(BMP2_TOML);
    let moved: Vec<String> = blocks.iter().map(|b| map_x(b, |x| x + dx_m)).collect();
    head + &moved.concat()
}

/// BMP-II with one station a side (L1 and R1), at `x_left` and `x_right`.
fn one_station_a_side(x_left: f64, x_right: f64) -> String {
    let (head, blocks) = split_stations(BMP2_TOML);
    assert!(blocks[0].contains("side = \"left\"") && blocks[6].contains("side = \"right\""));
    head + &map_x(&blocks[0], |_| x_left) + &map_x(&blocks[6], |_| x_right)
}

/// BMP-II with two stations a side (L1, L2 and R1, R2), at `x_front` and
/// `x_rear` on both sides.
fn two_stations_a_side(x_front: f64, x_rear: f64) -> String {
    let (head, blocks) = split_stations(BMP2_TOML);
    head + &map_x(&blocks[0], |_| x_front)
        + &map_x(&blocks[1], |_| x_rear)
        + &map_x(&blocks[6], |_| x_front)
        + &map_x(&blocks[7], |_| x_rear)
}

/// `text` with `from` replaced by `to` `count` times (each must exist).
fn edit(text: &str, from: &str, to: &str, count: usize) -> String {
    assert_eq!(text.matches(from).count(), count, "{from:?}");
    text.replace(from, to)
}

/// 1-based line of the `nth` (0-based) line containing `needle`.
fn nth_line_with(text: &str, needle: &str, nth: usize) -> usize {
    text.lines()
        .enumerate()
        .filter(|(_, l)| l.contains(needle))
        .nth(nth)
        .unwrap_or_else(|| panic!("{needle:?} #{nth} not found"))
        .0
        + 1
}

fn checked(text: &str) -> Result<CheckedVehicle, InputError> {
    Vehicle::from_toml_str_checked(text, FILE)
}

/// The field error of `text` (a value out of its own range): (path, reason).
#[track_caller]
fn field_error(text: &str) -> (String, String) {
    match Vehicle::from_toml_str(text, FILE) {
        Err(InputError::Invalid { path, reason, .. }) => (path, reason),
        other => panic!("expected an error, got {other:?}"),
    }
}

/// The physical error of `text`: (path, line, reason). The file itself is
/// valid field by field.
fn refused(text: &str) -> (String, usize, String) {
    Vehicle::from_toml_str(text, FILE).expect("every field is in range");
    match checked(text) {
        Err(InputError::Invalid {
            file,
            path,
            line,
            reason,
            ..
        }) => {
            assert_eq!(file, FILE);
            (path, line, reason)
        }
        other => panic!("expected a physical error, got {other:?}"),
    }
}

// ---------------------------------------------------------------- BMP-II --

#[test]
fn bmp2_passes_every_physical_check_with_no_warning() {
    let c = checked(BMP2_TOML).expect("BMP-II is physical");
    assert!(c.warnings.is_empty(), "{:?}", c.warnings);
    assert_eq!(c.vehicle, Vehicle::bmp2());
    assert!(physical::assess(&c.vehicle).unwrap().is_empty());
    // The margins the thresholds leave on the default: deflections below
    // the 0.15 m bump travel, pitch below 1°, every wheel loaded.
    let m = Model::from_vehicle(&c.vehicle);
    let s = statics::solve(&c.vehicle, &m).unwrap();
    for (st, v) in s.stations.iter().zip(&c.vehicle.stations) {
        let bump = v.travel.as_ref().unwrap().bump_m.value;
        assert!(
            st.suspension_deflection_m < bump,
            "{}: {} m",
            st.name,
            st.suspension_deflection_m
        );
        assert!(st.suspension_deflection_m < 0.14 && st.wheel_load_n > 5e3);
    }
    assert!(
        s.q[trackride::model::Dof::HULL_PITCH.index()]
            .to_degrees()
            .abs()
            < 1.0
    );
    assert!(
        statics::unsupported_modes(&m).unwrap().is_empty(),
        "lowest mode {} Hz",
        modal::undamped(&m).unwrap()[0].frequency_hz
    );
}

// ------------------------------------------------------------ mechanisms --

#[test]
fn one_station_a_side_at_the_same_x_is_a_pitch_mechanism() {
    let text = one_station_a_side(1.0, 1.0);
    let (path, line, reason) = refused(&text);
    assert_eq!(path, "stations");
    assert_eq!(line, nth_line_with(&text, "x_m = { value = 1.0,", 0));
    assert!(reason.contains("nothing supports hull pitch"), "{reason}");
    assert!(reason.contains("two different x"), "{reason}");
}

#[test]
fn statics_of_a_mechanism_is_an_error_not_round_off() {
    // Gravity loads the rotation about x = 1 m (exact mechanism) or about
    // x ≈ 1.0015 m (3 mm between the stations of a side: a pitch mode far
    // below 0.01 Hz): no equilibrium. LU alone returned round-off (Z_h of
    // the order of 1e15 m).
    for text in [
        one_station_a_side(1.0, 1.0),
        two_stations_a_side(1.003, 1.0),
    ] {
        let v = Vehicle::from_toml_str(&text, FILE).unwrap();
        let m = Model::from_vehicle(&v);
        let unsupported = statics::unsupported_modes(&m).unwrap();
        assert_eq!(unsupported.len(), 1);
        assert_eq!(unsupported[0].name, "hull pitch");
        match statics::solve(&v, &m) {
            Err(statics::StaticError::Mechanism { mode, frequency_hz }) => {
                assert_eq!(mode, "hull pitch");
                assert!(frequency_hz < statics::MIN_SUPPORTED_FREQUENCY_HZ);
            }
            other => panic!("expected a mechanism, got {other:?}"),
        }
    }
}

#[test]
fn a_near_mechanism_is_refused_too() {
    let text = two_stations_a_side(1.003, 1.0);
    let v = Vehicle::from_toml_str(&text, FILE).unwrap();
    let f = modal::undamped(&Model::from_vehicle(&v)).unwrap()[0].frequency_hz;
    assert!(
        f > 0.0 && f < 1e-3,
        "a near, not an exact, mechanism: {f} Hz"
    );
    let (path, _, reason) = refused(&text);
    assert_eq!(path, "stations");
    assert!(
        reason.contains("nothing supports hull pitch (mode at "),
        "{reason}"
    );
    assert!(reason.contains("x = 1 m to 1.003 m"), "{reason}");
}

#[test]
fn springs_far_too_soft_leave_the_hull_unsupported() {
    let text = edit(
        BMP2_TOML,
        "spring.wheel_rate_n_per_m = { value = 75530",
        "spring.wheel_rate_n_per_m = { value = 2",
        3,
    );
    let (path, _, reason) = refused(&text);
    assert_eq!(path, "stations");
    assert!(
        reason.contains("hull bounce")
            && reason.contains("hull pitch")
            && reason.contains("too soft"),
        "{reason}"
    );
}

// ---------------------------------------------------- wheel loads, tipping --

#[test]
fn cg_outside_the_wheelbase_names_the_lifting_station() {
    let text = shifted(2.5);
    let (path, line, reason) = refused(&text);
    // R1 is the 7th station of the file (index 6) and lifts most.
    assert_eq!(path, "stations[6].x_m");
    assert_eq!(line, nth_line_with(&text, "x_m = { value = 4.165,", 0));
    assert!(reason.contains("station R1 is negative"), "{reason}");
    assert!(reason.contains("also negative at L1"), "{reason}");
    assert!(reason.contains("outside the wheelbase"), "{reason}");
}

#[test]
fn a_wheel_that_lifts_inside_the_wheelbase_is_refused() {
    let (path, _, reason) = refused(&shifted(1.2));
    assert!(
        path.starts_with("stations[") && path.ends_with("].x_m"),
        "{path}"
    );
    assert!(
        reason.contains("is negative") && reason.contains("tips"),
        "{reason}"
    );
    assert!(!reason.contains("outside the wheelbase"), "{reason}");
}

#[test]
fn static_pitch_beyond_five_degrees_is_an_error_and_beyond_two_a_warning() {
    let (path, _, reason) = refused(&shifted(0.9));
    assert_eq!(path, "stations");
    assert!(
        reason.contains("static hull pitch 5.") && reason.contains("±5°"),
        "{reason}"
    );

    let c = checked(&shifted(0.5)).expect("2.8° is computed");
    let w: Vec<&str> = c.warnings.iter().map(|w| w.message.as_str()).collect();
    assert!(
        w.iter()
            .any(|m| m.contains("static hull pitch 2.") && m.contains("±2°")),
        "{w:?}"
    );
    let pitch = c
        .warnings
        .iter()
        .find(|w| w.message.contains("pitch"))
        .unwrap();
    assert_eq!(pitch.path, "stations");
    assert_eq!(pitch.file, FILE);
    // Below 2° nothing is said.
    assert!(checked(&shifted(0.3)).unwrap().warnings.is_empty());
}

// ------------------------------------------------------------------- sag --

#[test]
fn a_spring_too_soft_for_its_load_is_refused_at_the_spring() {
    let from = "spring.wheel_rate_n_per_m = { value = 75530";
    let text = edit(
        BMP2_TOML,
        from,
        "spring.wheel_rate_n_per_m = { value = 500",
        3,
    );
    let (path, line, reason) = refused(&text);
    assert!(path.ends_with(".spring.wheel_rate_n_per_m"), "{path}");
    assert!(path.starts_with("suspensions."), "{path}");
    let ty = path.split('.').nth(1).unwrap();
    assert_eq!(
        line,
        nth_line_with(&text, &format!("[suspensions.{ty}]"), 0) + 1,
        "the wheel rate follows its header"
    );
    assert!(
        reason.contains("deflects") && reason.contains("too soft"),
        "{reason}"
    );
    assert!(
        reason.contains(&format!("beyond {MAX_STATIC_DEFLECTION_M} m")),
        "{reason}"
    );
}

#[test]
fn a_seat_spring_too_soft_for_the_seat_is_refused() {
    // 0.37 Hz: inside the 0.1–100 Hz frequency range, but a 1.8 m sag.
    let text = edit(
        BMP2_TOML,
        "stiffness_n_per_m = { value = 17500",
        "stiffness_n_per_m = { value = 500",
        1,
    );
    let (path, line, reason) = refused(&text);
    assert_eq!(path, "seat.stiffness_n_per_m");
    assert_eq!(
        line,
        nth_line_with(&text, "stiffness_n_per_m = { value = 500", 0)
    );
    assert!(reason.contains("1.765 m"), "{reason}");
}

#[test]
fn a_track_pad_too_soft_for_the_wheel_load_is_refused() {
    let text = edit(
        BMP2_TOML,
        "model = \"parallel\"\nstiffness_n_per_m = { value = 65672, source = \"paper Table 2: stiffness due to track tension K_tt, in parallel with the pad\" }",
        "model = \"none\"",
        1,
    );
    let text = edit(
        &text,
        "stiffness_n_per_m = { value = 75530, source = \"paper Table 2: stiffness of road wheel K_wi\" }",
        "stiffness_n_per_m = 8000",
        1,
    );
    let (path, line, reason) = refused(&text);
    assert_eq!(path, "ground.stiffness_n_per_m");
    assert_eq!(line, nth_line_with(&text, "stiffness_n_per_m = 8000", 0));
    assert!(
        reason.contains("track pad under station") && reason.contains("too soft"),
        "{reason}"
    );
}

// ----------------------------------------------------------- bump travel --

#[test]
fn static_deflection_beyond_the_bump_travel_is_a_warning_naming_stations() {
    let text = edit(
        BMP2_TOML,
        "travel = { bump_m = { value = 0.15, source = \"assumed: typical",
        "travel = { bump_m = { value = 0.12, source = \"assumed: typical",
        1,
    );
    let c = checked(&text).expect("a warning, not an error");
    assert_eq!(c.warnings.len(), 1, "{:?}", c.warnings);
    let w = &c.warnings[0];
    assert_eq!(w.path, "suspensions.front_damped.travel.bump_m");
    assert_eq!(w.line, nth_line_with(&text, "bump_m = { value = 0.12", 0));
    assert!(
        w.message.contains("at L1, R1 (up to 0.133 m)"),
        "{}",
        w.message
    );
    assert!(w.message.contains("bump stop"), "{}", w.message);
    let shown = w.to_string();
    assert!(shown.starts_with(&format!("{FILE}:{}:", w.line)), "{shown}");
    // The finding is a warning in the engine's own terms too.
    let f = physical::assess(&c.vehicle).unwrap();
    assert!(f.iter().all(|f| f.severity == Severity::Warning));
}

// ------------------------------------------------------------ lower bounds --

#[test]
fn lower_bounds_are_physical() {
    let cases = [
        (
            "spring.wheel_rate_n_per_m = { value = 75530",
            "spring.wheel_rate_n_per_m = { value = 1e-300",
            3,
            "wheel_rate_n_per_m",
            "1e-300",
        ),
        (
            "stop_stiffness_n_per_m = { value = 1.0e6, source = \"assumed: rubber",
            "stop_stiffness_n_per_m = { value = 0.5, source = \"assumed: rubber",
            1,
            "stop_stiffness_n_per_m",
            "allowed ≥ 1",
        ),
        (
            "stiffness_n_per_m = { value = 65672",
            "stiffness_n_per_m = { value = 1e-9",
            1,
            "track_tension.stiffness_n_per_m",
            "1e-9",
        ),
        (
            "stiffness_n_per_m = { value = 75530, source = \"paper Table 2: stiffness of road",
            "stiffness_n_per_m = { value = 0.01, source = \"paper Table 2: stiffness of road",
            1,
            "ground.stiffness_n_per_m",
            "allowed ≥ 1",
        ),
        (
            "gravity_m_per_s2 = { value = 9.80665",
            "gravity_m_per_s2 = { value = 1e-300",
            1,
            "gravity_m_per_s2",
            "allowed ≥ 1",
        ),
    ];
    for (from, to, n, field, word) in cases {
        let (path, reason) = field_error(&edit(BMP2_TOML, from, to, n));
        assert!(path.ends_with(field), "{to}: {path}");
        assert!(reason.contains(word), "{to}: {reason}");
    }
}

#[test]
fn torsion_bar_geometry_must_give_a_wheel_rate_of_at_least_1_n_per_m() {
    // Every value inside its own range, the product of the extremes gives
    // about 1.3e-5 N/m.
    let text = edit(
        BMP2_TOML,
        "spring.wheel_rate_n_per_m = { value = 75530, source = \"paper Table 2 and text after Eq. 2\" }\nspring.torsion_bar = { bar_diameter_m = 0.038, bar_length_m = 2.075, shear_modulus_pa = 84e9, arm_length_m = 0.325, arm_angle_deg = 30 }\nspring.reference_geometry = { bar_diameter_m = 0.038, bar_length_m = 2.075, shear_modulus_pa = 84e9, arm_length_m = 0.325, arm_angle_deg = 30 }",
        "spring.torsion_bar = { bar_diameter_m = 0.001, bar_length_m = 10, shear_modulus_pa = 1e9, arm_length_m = 5, arm_angle_deg = 80 }",
        1,
    );
    let (path, reason) = field_error(&text);
    assert_eq!(path, "suspensions.front_damped.spring.torsion_bar");
    assert!(reason.contains("allowed ≥ 1"), "{reason}");
}

#[test]
fn belt_tension_has_a_physical_lower_bound() {
    let text = edit(
        BMP2_TOML,
        "model = \"parallel\"\nstiffness_n_per_m = { value = 65672, source = \"paper Table 2: stiffness due to track tension K_tt, in parallel with the pad\" }",
        "model = \"belt\"\ntension_n = 1e-300\nsprocket_x_m = 2.4\nidler_x_m = -2.4",
        1,
    );
    let (path, reason) = field_error(&text);
    assert_eq!(path, "track_tension.tension_n");
    assert!(reason.contains("allowed ≥ 1"), "{reason}");
    // A real tension passes.
    let ok = text.replace("tension_n = 1e-300", "tension_n = 30000");
    checked(&ok).expect("a belt under 30 kN is physical");
}

// --------------------------------------------------------------- courses --

/// The error of a course text: (path, line, reason).
fn course_refused(text: &str) -> (String, usize, String) {
    match Course::from_toml_str(text, "c.toml", None) {
        Err(InputError::Invalid {
            path, line, reason, ..
        }) => (path, line, reason),
        other => panic!("expected an error, got {other:?}"),
    }
}

/// The error of a profile CSV: (path, line, reason), naming the file.
fn profile_refused(csv: &str) -> (String, usize, String) {
    match Tabulated::from_csv_str(csv, "p.csv") {
        Err(InputError::Invalid {
            file,
            path,
            line,
            reason,
            ..
        }) => {
            assert_eq!(file, "p.csv");
            (path, line, reason)
        }
        other => panic!("expected an error, got {other:?}"),
    }
}

#[test]
fn profile_heights_are_bounded_relative_to_the_first_row() {
    // The issue's ±500 km profile.
    let (path, line, reason) =
        profile_refused("distance_m,left_m,right_m\n0,0,0\n1,0.01,0\n2,5e5,-5e5\n3,0,0\n");
    assert_eq!((path.as_str(), line), ("column `left_m`", 4));
    assert!(
        reason.contains("500000 m") && reason.contains("±10 m"),
        "{reason}"
    );
    // Right track, after a comment line: the line counts the comment.
    let (path, line, _) =
        profile_refused("distance_m,left_m,right_m\n# note\n0,0,0\n10,0,0\n20,0,-10.5\n30,0,0\n");
    assert_eq!((path.as_str(), line), ("column `right_m`", 5));
    // An elevation offset is removed first: 352 m above sea level is fine.
    let p = Tabulated::from_csv_str(
        "distance_m,left_m\n0,352.1\n10,352.2\n20,352.0\n30,352.1\n",
        "p.csv",
    )
    .unwrap();
    assert!(p.left_m.iter().all(|h| h.abs() < 0.2));
}

#[test]
fn profile_slopes_are_bounded() {
    let (path, line, reason) = profile_refused("distance_m,left_m\n0,0\n1,0.5\n1.1,1.2\n2,0\n");
    assert_eq!((path.as_str(), line), ("column `left_m`", 4));
    assert!(
        reason.contains("slope 7.000") && reason.contains("steeper than ±5"),
        "{reason}"
    );
    // A steep but physical flank (slope 2, a bump sampled every 5 cm) passes.
    Tabulated::from_csv_str(
        "distance_m,left_m\n0,0\n0.05,0.1\n0.1,0.12\n0.15,0\n",
        "p.csv",
    )
    .unwrap();
}

#[test]
fn a_sine_steeper_than_five_is_refused() {
    let (path, line, reason) =
        course_refused("name = \"x\"\nlength_m = 10\n[sine]\nwavelength_m = 1\namplitude_m = 1\n");
    assert_eq!((path.as_str(), line), ("sine.amplitude_m", 5));
    assert!(reason.contains("6.283"), "{reason}");
    // The paper's sine (0.1 m over 7 m, slope 0.09) is fine.
    assert!(Course::builtin("sine-7m").is_some());
}

#[test]
fn an_iso_road_rougher_than_two_metres_rms_is_refused() {
    let (path, _, reason) = course_refused(
        "name = \"x\"\nlength_m = 100\n[iso8608]\ngd_n0_m3 = 1\nwaviness = 4\nband_cycles_per_m = [1e-4, 2.83]\nseed = 1\n",
    );
    assert_eq!(path, "iso8608");
    assert!(
        reason.contains("RMS height") && reason.contains("beyond 2 m"),
        "{reason}"
    );
    // Class H, the roughest class, passes.
    Course::from_toml_str(
        "name = \"h\"\nlength_m = 100\n[iso8608]\nclass = \"H\"\nseed = 1\n",
        "c.toml",
        None,
    )
    .unwrap();
}

#[test]
fn course_lower_bounds_are_physical() {
    for (text, field) in [
        (
            "name = \"x\"\n[[bumps]]\nshape = \"half-sine\"\nheight_m = 1e-300\nlength_m = 1\nposition_m = 2\n",
            "bumps[0].height_m",
        ),
        (
            "name = \"x\"\nlength_m = 1e-300\n[iso8608]\nclass = \"D\"\nseed = 1\n",
            "length_m",
        ),
        (
            "name = \"x\"\nlength_m = 100\n[iso8608]\ngd_n0_m3 = 1e-300\nseed = 1\n",
            "iso8608.gd_n0_m3",
        ),
        (
            "name = \"x\"\nlength_m = 100\n[iso8608]\nclass = \"D\"\nseed = 1\nleft_right = \"coherent\"\ncoherence_length_m = 1e-300\n",
            "iso8608.coherence_length_m",
        ),
        (
            "name = \"x\"\nlength_m = 100\nenvelope_length_m = 1e-300\n[iso8608]\nclass = \"D\"\nseed = 1\n",
            "envelope_length_m",
        ),
        (
            "name = \"x\"\nlength_m = 100\n[random_bumps]\nseed = 1\ncount = 2\nheights_m = [0.1, 1e-9]\nlength_range_m = [1, 2]\nspacing_range_m = [5, 6]\nshapes = [\"half-sine\"]\n",
            "random_bumps.heights_m",
        ),
    ] {
        let (path, _, reason) = course_refused(text);
        assert_eq!(path, field, "{reason}");
    }
}

#[test]
fn enveloping_a_course_too_long_for_its_grid_is_refused() {
    // 1000 km on a 5 mm grid would be 2e8 points.
    let (path, _, reason) = course_refused(
        "name = \"x\"\nlength_m = 1e6\nenvelope_length_m = 0.1\n[iso8608]\nclass = \"D\"\nseed = 1\nspacing_m = 1\nband_cycles_per_m = [0.011, 0.5]\n",
    );
    assert_eq!(path, "envelope_length_m");
    assert!(reason.contains("grid points"), "{reason}");
}

#[test]
fn obstacle_height_and_contact_length_have_lower_bounds() {
    use trackride::mobility::obstacle::ObstacleSettings;
    assert!(ObstacleSettings::new(1e-300).check().is_err());
    assert!(ObstacleSettings::new(0.2).check().is_ok());
    let tiny = ObstacleSettings {
        envelope_m: 1e-300,
        ..ObstacleSettings::new(0.2)
    };
    assert!(tiny.check().is_err());
    let bare = ObstacleSettings {
        envelope_m: 0.0,
        ..ObstacleSettings::new(0.2)
    };
    assert!(bare.check().is_ok());
}

// ------------------------------------------------------------ time step --

#[test]
fn the_step_is_kept_when_it_resolves_the_highest_mode_and_refined_in_1_2_5_otherwise() {
    use trackride::modal::StepLimit;
    let m = Model::from_vehicle(&Vehicle::bmp2());
    let l = StepLimit::of(&m).unwrap();
    assert!(l.f_max_hz > 5.0 && l.f_max_hz < 10.0, "{}", l.f_max_hz);
    // The defaults' steps stay exactly as they are.
    assert_eq!(l.step(0.01), 0.01);
    assert_eq!(l.step(1e-3), 1e-3);
    let at = |dt_max_s: f64| StepLimit {
        f_max_hz: 1.0 / (10.0 * dt_max_s),
        dt_max_s,
    };
    for (dt_max, want) in [
        (6.533e-3, 5e-3),
        (2.5e-3, 2e-3),
        (1.9e-3, 1e-3),
        (9e-4, 5e-4),
        (1e-3, 1e-3),
        (0.01, 0.01),
    ] {
        let got = at(dt_max).step(0.01);
        assert!((got - want).abs() <= 1e-15, "dt_max {dt_max}: {got}");
        assert!(at(dt_max).admits(got));
    }
    assert!(!at(6.533e-3).admits(0.008));
}
