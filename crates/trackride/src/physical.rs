//! Physical checks of a validated vehicle (README "Vehicle file", "Physical
//! checks"): the checks that need the assembled model and its static
//! equilibrium, not one field at a time.
//!
//! The range checks of the validation (`vehicle/validate.rs`) catch typos
//! and unit slips in one value; a vehicle whose values are each plausible
//! can still be physically meaningless as a whole. [`assess`] refuses
//! (errors):
//!
//! - a motion nothing supports: an undamped mode below
//!   [`statics::MIN_SUPPORTED_FREQUENCY_HZ`] (e.g. one station a side, both at
//!   the same x: nothing holds pitch);
//! - a negative static wheel load (the vehicle would tip over that wheel,
//!   e.g. with the CG outside the wheelbase);
//! - a static hull pitch or roll beyond [`MAX_STATIC_ANGLE_DEG`] (the model
//!   is linear in the angles, and a hull leaning that far at rest is a
//!   layout or unit error);
//! - a static deflection of a suspension spring, track pad or seat spring
//!   beyond [`MAX_STATIC_DEFLECTION_M`] (a spring too soft for its load:
//!   the lower bound on every stiffness that the masses imply);
//!
//! and warns about what a user may mean:
//!
//! - a static hull pitch or roll beyond [`WARN_STATIC_ANGLE_DEG`];
//! - a static suspension deflection beyond the bump travel (`bump_m` is
//!   counted from the static position; if it was meant from the free
//!   position, the wheel rests on its bump stop).

use crate::modal::ModalError;
use crate::model::{Dof, Model};
use crate::statics::{self, StaticError, StaticSolution};

pub use crate::vehicle::{Finding, Severity, Subject};
use std::path::Path;

use crate::vehicle::{CheckedVehicle, Vehicle, VehicleError};

/// Largest static hull pitch or roll accepted, degrees.
pub const MAX_STATIC_ANGLE_DEG: f64 = 5.0;

/// Static hull pitch or roll above which a warning is given, degrees.
pub const WARN_STATIC_ANGLE_DEG: f64 = 2.0;

/// Largest static deflection of a suspension spring, track pad or seat
/// spring, m: a spring that sags more under its share of the weight is too
/// soft to carry it (the BMP-II's deflect 0.10–0.13 m, 0.06–0.09 m and 0.05 m).
pub const MAX_STATIC_DEFLECTION_M: f64 = 1.0;

/// Every physical finding of `vehicle`, errors first (module docs).
///
/// Builds the model, looks for unsupported modes (when there is one, that is
/// the only finding: no equilibrium is computed for a mechanism), then solves
/// the static equilibrium `K q = f_g` and checks, in this order, wheel
/// loads, static deflections, hull attitude and bump travel.
///
/// # Errors
/// [`ModalError`] when the eigen-decomposition or the static solve fails
/// (not expected for a validated vehicle).
pub fn assess(vehicle: &Vehicle) -> Result<Vec<Finding>, ModalError> {
    let model = Model::from_vehicle(vehicle);
    let unsupported = statics::unsupported_modes(&model)?;
    if !unsupported.is_empty() {
        return Ok(vec![mechanism(vehicle, &unsupported)]);
    }
    let sol = match statics::solve(vehicle, &model) {
        Ok(s) => s,
        Err(StaticError::Modal(e)) => return Err(e),
        Err(StaticError::Mechanism { mode, frequency_hz }) => {
            // Not reached: every mode is supported.
            return Ok(vec![Finding::error(
                Subject::Stations,
                format!("nothing supports {mode} (mode at {frequency_hz:.3e} Hz)"),
            )]);
        }
    };
    let mut out = Vec::new();
    out.extend(wheel_lift(vehicle, &sol));
    out.extend(sag(vehicle, &sol));
    attitude(&sol, &mut out);
    out.extend(bump_travel(vehicle, &sol));
    out.extend(spring_characteristics(vehicle, &sol));
    out.sort_by_key(|f| f.severity != Severity::Error);
    Ok(out)
}

/// What each station's spring characteristic says about the static load
/// it carries ([`SpringLaw::static_load_warning`](crate::elements::SpringLaw::static_load_warning), e.g. a hydropneumatic
/// unit charged for another load), once per suspension type.
fn spring_characteristics(vehicle: &Vehicle, sol: &StaticSolution) -> Vec<Finding> {
    let mut out = Vec::new();
    let mut seen: Vec<&str> = Vec::new();
    for (i, s) in vehicle.stations.iter().enumerate() {
        if seen.contains(&s.suspension_type.as_str()) {
            continue;
        }
        let load = sol.stations[i].suspension_force_n;
        if let Some(message) = s.spring.law.static_load_warning(load) {
            seen.push(&s.suspension_type);
            out.push(Finding::warning(
                Subject::Spring(i),
                format!("station {}: {message}", s.name),
            ));
        }
    }
    out
}

/// The unsupported motions, with a hint on the layout.
fn mechanism(vehicle: &Vehicle, modes: &[crate::modal::UndampedMode]) -> Finding {
    let motions: Vec<String> = modes
        .iter()
        .map(|m| {
            format!(
                "{} (mode at {} Hz, {:.0} % of its kinetic energy)",
                m.name,
                if m.frequency_hz == 0.0 {
                    "0".to_string()
                } else {
                    format!("{:.2e}", m.frequency_hz)
                },
                100.0 * m.energy_share
            )
        })
        .collect();
    let mut msg = format!(
        "nothing supports {}: a mode below {} Hz means K is singular or nearly so \
         (the vehicle is a mechanism, or its springs are far too soft for its masses)",
        motions.join(", "),
        statics::MIN_SUPPORTED_FREQUENCY_HZ
    );
    if modes.iter().any(|m| m.dominant_dof == Dof::HULL_PITCH) {
        let (lo, hi) = x_range(vehicle);
        if hi - lo < 0.05 {
            let at = if lo == hi {
                format!("x = {lo} m")
            } else {
                format!("x = {lo} m to {hi} m")
            };
            msg += &format!(
                "; every station stands at {at}, so nothing resists pitch: place stations at two different x"
            );
        }
    }
    Finding::error(Subject::Stations, msg)
}

/// Smallest and largest station x, m.
fn x_range(vehicle: &Vehicle) -> (f64, f64) {
    vehicle
        .stations
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), s| {
            (lo.min(s.x_m.value), hi.max(s.x_m.value))
        })
}

/// A negative static wheel load: the most negative one, naming the others.
fn wheel_lift(vehicle: &Vehicle, sol: &StaticSolution) -> Option<Finding> {
    let lifting: Vec<usize> = (0..sol.stations.len())
        .filter(|&i| sol.stations[i].wheel_load_n < 0.0)
        .collect();
    let &worst = lifting.iter().min_by(|&&a, &&b| {
        sol.stations[a]
            .wheel_load_n
            .total_cmp(&sol.stations[b].wheel_load_n)
    })?;
    let st = &sol.stations[worst];
    let mut msg = format!(
        "static wheel load {:.1} kN at station {} is negative: the ground would have to pull the wheel down, so the vehicle tips over it",
        st.wheel_load_n / 1e3,
        st.name
    );
    let others: Vec<&str> = lifting
        .iter()
        .filter(|&&i| i != worst)
        .map(|&i| sol.stations[i].name.as_str())
        .collect();
    if !others.is_empty() {
        msg += &format!(" (also negative at {})", others.join(", "));
    }
    let (lo, hi) = x_range(vehicle);
    if lo > 0.0 || hi < 0.0 {
        msg += &format!(
            "; the hull CG (x = 0, the origin of every x) lies outside the wheelbase x = {lo} m to {hi} m"
        );
    } else {
        msg += "; move the stations (or the seat) so that the hull CG at x = 0, y = 0 is well inside the wheelbase";
    }
    Some(Finding::error(Subject::Station(worst), msg))
}

/// Static pitch and roll against [`MAX_STATIC_ANGLE_DEG`] and [`WARN_STATIC_ANGLE_DEG`].
fn attitude(sol: &StaticSolution, out: &mut Vec<Finding>) {
    for (d, what, pos, neg) in [
        (Dof::HULL_PITCH, "pitch", "nose up", "nose down"),
        (Dof::HULL_ROLL, "roll", "left side up", "left side down"),
    ] {
        let deg = sol.q[d.index()].to_degrees();
        let sense = if deg >= 0.0 { pos } else { neg };
        if deg.abs() > MAX_STATIC_ANGLE_DEG {
            out.push(Finding::error(
                Subject::Stations,
                format!(
                    "static hull {what} {deg:.2}° ({sense}) is beyond ±{MAX_STATIC_ANGLE_DEG}°: \
                     the model is linear in small angles; the weight is far from the centre of the \
                     suspension stiffness (check the station x, y and the spring rates)"
                ),
            ));
        } else if deg.abs() > WARN_STATIC_ANGLE_DEG {
            out.push(Finding::warning(
                Subject::Stations,
                format!(
                    "static hull {what} {deg:.2}° ({sense}) is beyond ±{WARN_STATIC_ANGLE_DEG}°: \
                     the weight is far from the centre of the suspension stiffness"
                ),
            ));
        }
    }
}

/// Static deflections beyond [`MAX_STATIC_DEFLECTION_M`]: the worst
/// suspension, the worst pad, the seat.
fn sag(vehicle: &Vehicle, sol: &StaticSolution) -> Vec<Finding> {
    let mut out = Vec::new();
    let worst = |get: &dyn Fn(usize) -> f64| -> Option<(usize, f64)> {
        (0..sol.stations.len())
            .map(|i| (i, get(i)))
            .filter(|&(_, d)| d.abs() > MAX_STATIC_DEFLECTION_M)
            .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))
    };
    if let Some((i, d)) = worst(&|i| sol.stations[i].suspension_deflection_m) {
        let s = &vehicle.stations[i];
        out.push(Finding::error(
            Subject::Spring(i),
            format!(
                "the spring of station {} deflects {d:.3} m under its static load of {:.1} kN, beyond {MAX_STATIC_DEFLECTION_M} m: \
                 the wheel rate {} N/m is too soft for this vehicle",
                s.name,
                sol.stations[i].suspension_force_n / 1e3,
                s.spring.wheel_rate_n_per_m.value
            ),
        ));
    }
    if let Some((i, d)) = worst(&|i| sol.stations[i].ground_deflection_m) {
        let s = &vehicle.stations[i];
        out.push(Finding::error(
            Subject::Ground(i),
            format!(
                "the track pad under station {} deflects {d:.3} m under its static load of {:.1} kN, beyond {MAX_STATIC_DEFLECTION_M} m: \
                 the pad stiffness {} N/m is too soft for this vehicle",
                s.name,
                sol.stations[i].pad_load_n / 1e3,
                s.ground.stiffness_n_per_m.value
            ),
        ));
    }
    let seat = &vehicle.seat;
    let seat_sag_m =
        seat.mass_kg.value * vehicle.gravity_m_per_s2.value / seat.stiffness_n_per_m.value;
    if seat_sag_m > MAX_STATIC_DEFLECTION_M {
        out.push(Finding::error(
            Subject::Seat,
            format!(
                "the seat spring deflects {seat_sag_m:.3} m under the {} kg seat, beyond {MAX_STATIC_DEFLECTION_M} m: \
                 the seat stiffness {} N/m is too soft for its mass",
                seat.mass_kg.value, seat.stiffness_n_per_m.value
            ),
        ));
    }
    out
}

/// Static suspension deflections beyond the bump travel: one warning per
/// suspension type, naming its stations.
fn bump_travel(vehicle: &Vehicle, sol: &StaticSolution) -> Vec<Finding> {
    let mut out: Vec<Finding> = Vec::new();
    let mut done: Vec<&str> = Vec::new();
    for (i, s) in vehicle.stations.iter().enumerate() {
        let Some(travel) = &s.travel else { continue };
        if done.contains(&s.suspension_type.as_str()) {
            continue;
        }
        let bump = travel.bump_m.value;
        let over: Vec<(usize, f64)> = vehicle
            .stations
            .iter()
            .enumerate()
            .filter(|(_, t)| t.suspension_type == s.suspension_type)
            .map(|(j, _)| (j, sol.stations[j].suspension_deflection_m))
            .filter(|&(_, d)| d > bump)
            .collect();
        if over.is_empty() {
            continue;
        }
        done.push(&s.suspension_type);
        let max = over.iter().fold(0.0_f64, |m, &(_, d)| m.max(d));
        let names: Vec<&str> = over
            .iter()
            .map(|&(j, _)| vehicle.stations[j].name.as_str())
            .collect();
        let first = over.first().map_or(i, |&(j, _)| j);
        out.push(Finding::warning(
            Subject::BumpTravel(first),
            format!(
                "the static suspension deflection at {} (up to {max:.3} m) exceeds the bump travel {bump} m of suspension type `{}`: \
                 bump_m counts from the static position, so the wheel can rise {:.3} m from its free position; \
                 if {bump} m was meant from the free position, the wheel rests on its bump stop",
                names.join(", "),
                s.suspension_type,
                max + bump
            ),
        ));
    }
    out
}

impl Vehicle {
    /// [`Vehicle::from_toml_str`], then the physical checks: a vehicle
    /// with a physical error is refused, naming the field the error is about
    /// (the station, spring or pad) and its line; warnings come back with it.
    ///
    /// # Errors
    /// As [`Vehicle::from_toml_str`], and [`VehicleError::Invalid`] for the
    /// first physical error ([`assess`]).
    pub fn from_toml_str_checked(text: &str, file: &str) -> Result<CheckedVehicle, VehicleError> {
        crate::vehicle::parse_checked(text, file, |v| assess(v).map_err(|e| e.to_string()))
    }

    /// [`Vehicle::from_file`] with the physical checks of
    /// [`Vehicle::from_toml_str_checked`].
    ///
    /// # Errors
    /// [`VehicleError::Io`] when the file cannot be read, otherwise as
    /// [`Vehicle::from_toml_str_checked`].
    pub fn from_file_checked(path: &Path) -> Result<CheckedVehicle, VehicleError> {
        let text = crate::input::read_text(path, crate::input::FileKind::Toml)?;
        Self::from_toml_str_checked(&text, &path.display().to_string())
    }
}
