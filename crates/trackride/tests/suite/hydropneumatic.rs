//! The hydropneumatic suspension unit (`spring.hydropneumatic`): its linear
//! model is the tangent rate, its nonlinear law reaches the time simulation,
//! and bad parameters are refused naming file, line and field.

use trackride::modal;
use trackride::model::elements::SpringLaw;
use trackride::sim::{NonlinearOptions, RunSettings, Solver, Tolerances, simulate};
use trackride::terrain::Course;
use trackride::{Model, Vehicle};

const FILE: &str = include_str!("../../../../vehicles/bmp2-hydropneumatic.toml");

fn example() -> Vehicle {
    Vehicle::from_toml_str(FILE, "hydro.toml").unwrap()
}

/// The example with every unit replaced by a linear spring of its tangent
/// rate (written with the shortest exact decimal, so the same f64).
fn linear_twin(v: &Vehicle) -> Vehicle {
    let mut text = String::new();
    let mut current = String::new();
    for line in FILE.lines() {
        if let Some(name) = line.strip_prefix("[suspensions.") {
            current = name.trim_end_matches(']').to_string();
        }
        if line.starts_with("spring.hydropneumatic") {
            let s = v
                .stations
                .iter()
                .find(|s| s.suspension_type == current)
                .unwrap();
            text += &format!(
                "spring.wheel_rate_n_per_m = {:?}\n",
                s.spring.wheel_rate_n_per_m.value
            );
        } else {
            text += line;
            text += "\n";
        }
    }
    Vehicle::from_toml_str(&text, "twin.toml").unwrap()
}

#[test]
fn the_modes_are_those_of_linear_springs_of_the_tangent_rate() {
    let v = example();
    assert!(
        v.stations
            .iter()
            .all(|s| matches!(s.spring.law, SpringLaw::Hydropneumatic(_)))
    );
    let twin = linear_twin(&v);
    let (m, mt) = (Model::from_vehicle(&v), Model::from_vehicle(&twin));
    let (u, ut) = (modal::undamped(&m).unwrap(), modal::undamped(&mt).unwrap());
    assert_eq!(u.len(), ut.len());
    for (a, b) in u.iter().zip(&ut) {
        let rel = (a.frequency_hz - b.frequency_hz).abs() / b.frequency_hz;
        assert!(rel <= 1e-12, "{} vs {} Hz", a.frequency_hz, b.frequency_hz);
    }
    let (d, dt) = (modal::damped(&m).unwrap(), modal::damped(&mt).unwrap());
    for (a, b) in d.iter().zip(&dt) {
        let rel = (a.natural_frequency_hz - b.natural_frequency_hz).abs() / b.natural_frequency_hz;
        assert!(rel <= 1e-12 && (a.damping_ratio - b.damping_ratio).abs() <= 1e-12);
    }
}

/// The nonlinear run follows the gas law (it differs from the linear twin's
/// and stays finite over the APG bumps); with every nonlinearity off the
/// unit is its tangent spring, and the two runs agree bit for bit.
#[test]
fn the_nonlinear_solver_runs_the_gas_law() {
    let v = example();
    let twin = linear_twin(&v);
    let course = Course::builtin("apg-bumps").unwrap();
    let run = |veh: &Vehicle, options| {
        let settings = RunSettings {
            speed_mps: 20.0 / 3.6,
            duration_s: 12.0,
            dt_s: 2e-3,
            solver: Solver::Nonlinear {
                method: trackride::sim::NonlinearMethod::Dopri5,
                options,
                tolerances: Tolerances::default(),
            },
        };
        let m = Model::from_vehicle(veh);
        simulate(veh, &m, &course, &settings, &mut |_| {}).unwrap()
    };
    let peak = |r: &trackride::sim::Response, name: &str| {
        let c = r.channel(name).unwrap();
        assert!(c.data.iter().all(|x| x.is_finite()));
        c.data.iter().fold(0.0_f64, |a, &x| a.max(x.abs()))
    };
    let (h, t) = (
        run(&v, NonlinearOptions::ALL),
        run(&twin, NonlinearOptions::ALL),
    );
    let (fh, ft) = (peak(&h, "susp_force_L1"), peak(&t, "susp_force_L1"));
    assert!((fh - ft).abs() > 1e-3 * ft, "{fh} vs {ft}");
    let (h, t) = (
        run(&v, NonlinearOptions::NONE),
        run(&twin, NonlinearOptions::NONE),
    );
    for name in ["accel_hull_cg", "susp_force_L1"] {
        assert_eq!(h.channel(name).unwrap().data, t.channel(name).unwrap().data);
    }
}

/// The example passes `vehicle check` without warnings; a unit charged for
/// another load (pressure and volume scaled alike: the same tangent rate, so
/// the same static loads) is warned about at its pressure's line.
#[test]
fn vehicle_check_compares_p0_a_with_the_static_load() {
    let c = Vehicle::from_toml_str_checked(FILE, "hydro.toml").unwrap();
    assert!(c.warnings.is_empty(), "{:?}", c.warnings);
    let bad = FILE
        .replace("value = 1.62e6", "value = 2.106e6")
        .replace("value = 7.5e-4", "value = 9.75e-4");
    let c = Vehicle::from_toml_str_checked(&bad, "hydro.toml").unwrap();
    assert_eq!(c.warnings.len(), 1, "{:?}", c.warnings);
    let w = c.warnings[0].to_string();
    let line = 1 + FILE.lines().position(|l| l.contains("1.62e6")).unwrap();
    assert!(
        w.starts_with(&format!("hydro.toml:{line}:"))
            && w.contains("suspensions.undamped.spring.hydropneumatic.static_pressure_pa")
            && w.contains("p₀"),
        "{w}"
    );
}

/// Each bad value is refused with the file, its line and the field path.
#[test]
fn bad_units_are_refused_naming_file_line_and_field() {
    let first = "piston_area_m2 = { value = 0.005, source = \"assumed: 80 mm piston\" }";
    let unit_line = 1 + FILE.lines().position(|l| l.contains(first)).unwrap();
    let field = "suspensions.front_damped.spring.hydropneumatic";
    let cases = [
        (
            "piston_area_m2 = { value = -0.005",
            format!("{field}.piston_area_m2"),
        ),
        (
            "static_gas_volume_m3 = { value = 0.0",
            format!("{field}.static_gas_volume_m3"),
        ),
        (
            "static_pressure_pa = { value = -1.88e6",
            format!("{field}.static_pressure_pa"),
        ),
        (
            "polytropic_index = { value = 0.9",
            format!("{field}.polytropic_index"),
        ),
        (
            "polytropic_index = { value = 2.5",
            format!("{field}.polytropic_index"),
        ),
        (
            "polytropic_index = { value = 1.4, source = \"assumed: adiabatic nitrogen\" }, motion_ratio = 0.0",
            format!("{field}.motion_ratio"),
        ),
    ];
    for (replacement, path) in cases {
        let key = replacement.split(" = ").next().unwrap();
        // Replace the first unit's value of `key` only.
        let lines: Vec<String> = FILE
            .lines()
            .enumerate()
            .map(|(i, l)| {
                if i + 1 == unit_line {
                    let start = l.find(&format!("{key} = ")).unwrap();
                    let end = start + l[start..].find(", source").unwrap();
                    let end = if key == "polytropic_index" && replacement.contains("motion_ratio") {
                        start + l[start..].find(" }").unwrap() + 2
                    } else {
                        end
                    };
                    format!("{}{replacement}{}", &l[..start], &l[end..])
                } else {
                    l.to_string()
                }
            })
            .collect();
        let text = lines.join("\n");
        let e = Vehicle::from_toml_str(&text, "hydro.toml")
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with(&format!("hydro.toml:{unit_line}:")) && e.contains(&path),
            "{replacement}: {e}"
        );
    }
    // A unit beside a wheel rate, without travel, or with a bump stop past
    // the gas law's limit.
    let both = FILE.replacen(
        "spring.hydropneumatic",
        "spring.wheel_rate_n_per_m = 75530\nspring.hydropneumatic",
        1,
    );
    let e = Vehicle::from_toml_str(&both, "hydro.toml")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("suspensions.front_damped.spring.wheel_rate_n_per_m"),
        "{e}"
    );
    let no_travel: String = FILE
        .lines()
        .filter(|l| !l.starts_with("travel = "))
        .collect::<Vec<_>>()
        .join("\n");
    let e = Vehicle::from_toml_str(&no_travel, "hydro.toml")
        .unwrap_err()
        .to_string();
    assert!(e.contains("needs travel"), "{e}");
    let deep = FILE.replacen("bump_m = { value = 0.12", "bump_m = { value = 0.14", 1);
    let e = Vehicle::from_toml_str(&deep, "hydro.toml")
        .unwrap_err()
        .to_string();
    let line = 1 + FILE
        .lines()
        .position(|l| l.contains("bump_m = { value = 0.12"))
        .unwrap();
    assert!(
        e.starts_with(&format!("hydro.toml:{line}:"))
            && e.contains("suspensions.undamped.travel.bump_m")
            && e.contains("stop must engage first"),
        "{e}"
    );
}
