//! Raw file structs → validated [`Vehicle`].
//!
//! Allowed ranges (documented in README, "Vehicle file"): they reject typos and
//! unit mistakes (mm for m, g for kg), not unusual vehicles.

use std::ops::Range;

use toml::Spanned;

use crate::elements::SpringCharacteristic;
use crate::elements::hydropneumatic::{Hydropneumatic, MIN_VOLUME_FRACTION};
use crate::input::FileCtx;

use super::finding::{Finding, Severity, Subject};
use super::raw::{
    Num, RawDamper, RawDamperGeometry, RawGround, RawHydropneumatic, RawLinearDamping, RawSide,
    RawSpring, RawStation, RawSuspension, RawTorsionBar, RawTrackTensionModel, RawTravel,
    RawVehicle,
};
use super::{
    CheckedVehicle, Damper, DamperGeometry, Ground, Hull, LinearDamping, Quantity, RateOrigin,
    Seat, Sensor, Side, Spring, SpringLaw, Station, TorsionBar, TrackTension, Travel, Vehicle,
    VehicleError, VehicleWarning,
};

/// Maximum |x| of any point, m.
const MAX_ABS_X_M: f64 = 20.0;
/// Maximum |y| of any point, m.
const MAX_ABS_Y_M: f64 = 5.0;
/// Minimum |y| of a station, m (a station must be on its side).
const MIN_ABS_STATION_Y_M: f64 = 0.05;
/// Two stations of a side closer than this in x are "at the same point", m.
const SAME_POINT_M: f64 = 1e-3;
/// Lower bound for any stiffness, N/m. The physical bound on the springs
/// that carry weight is tighter and depends on the masses: a static
/// deflection of at most 1 m ([`crate::physical::MAX_STATIC_DEFLECTION_M`]).
const MIN_STIFFNESS: f64 = 1.0;
/// Upper bound for any stiffness, N/m.
const MAX_STIFFNESS: f64 = 1e12;
/// Lower bound for gravity, m/s² (the Moon's is 1.62).
const MIN_GRAVITY: f64 = 1.0;
/// Lower bound for a belt's static tension, N.
const MIN_TENSION_N: f64 = 1.0;
/// Upper bound for any damping, N·s/m.
const MAX_DAMPING: f64 = 1e9;

pub(super) fn parse(text: &str, file: &str) -> Result<Vehicle, VehicleError> {
    let ctx = FileCtx::new(file, text);
    let raw: RawVehicle = ctx.parse_toml()?;
    Validator { ctx }.vehicle(&raw)
}

/// [`parse`], then the physical checks of [`crate::physical::assess`]: the first
/// error refuses the file, the warnings come back with the vehicle; both
/// point at the field the finding is about.
pub(crate) fn parse_checked(
    text: &str,
    file: &str,
    assess: impl FnOnce(&Vehicle) -> Result<Vec<Finding>, String>,
) -> Result<CheckedVehicle, VehicleError> {
    let ctx = FileCtx::new(file, text);
    let raw: RawVehicle = ctx.parse_toml()?;
    let vehicle = Validator { ctx }.vehicle(&raw)?;
    let ctx = FileCtx::new(file, text);
    let findings = assess(&vehicle).map_err(|e| {
        ctx.err(
            "(document)",
            0..0,
            format!("cannot check the vehicle's static equilibrium: {e}"),
        )
    })?;
    let mut warnings = Vec::new();
    for f in findings {
        let (path, span) = locate(&vehicle, &raw, &f.subject);
        match f.severity {
            Severity::Error => return Err(ctx.err(&path, span, f.message)),
            Severity::Warning => {
                let (line, column) = ctx.line_col(span.start);
                warnings.push(VehicleWarning {
                    file: file.to_string(),
                    path,
                    line,
                    column,
                    message: f.message,
                });
            }
        }
    }
    Ok(CheckedVehicle { vehicle, warnings })
}

/// The field path and span a physical finding points at.
fn locate(vehicle: &Vehicle, raw: &RawVehicle, subject: &Subject) -> (String, Range<usize>) {
    let station = |i: usize| {
        let s = &vehicle.stations[i];
        (s, raw.stations.get_ref()[s.file_index].get_ref())
    };
    let suspension = |name: &str| raw.suspensions.get_ref().get(name).map(|t| t.get_ref());
    match *subject {
        Subject::Stations => {
            let span = raw
                .stations
                .get_ref()
                .first()
                .map_or(raw.stations.span(), |s| s.get_ref().x_m.span());
            ("stations".into(), span)
        }
        Subject::Station(i) => {
            let (s, r) = station(i);
            (format!("stations[{}].x_m", s.file_index), r.x_m.span())
        }
        Subject::Spring(i) => {
            let (s, r) = station(i);
            let base = format!("suspensions.{}.spring", s.suspension_type);
            match suspension(&s.suspension_type).map(|t| t.spring.get_ref()) {
                Some(sp) => match (&sp.wheel_rate_n_per_m, &sp.torsion_bar) {
                    _ if sp.hydropneumatic.is_some() => {
                        let h = sp.hydropneumatic.as_ref().expect("checked").get_ref();
                        (
                            format!("{base}.hydropneumatic.static_pressure_pa"),
                            h.static_pressure_pa.span(),
                        )
                    }
                    (Some(k), _) => (format!("{base}.wheel_rate_n_per_m"), k.span()),
                    (None, Some(tb)) => (format!("{base}.torsion_bar"), tb.span()),
                    (None, None) => (base, r.suspension.span()),
                },
                None => (base, r.suspension.span()),
            }
        }
        Subject::Ground(i) => {
            let (s, r) = station(i);
            match &r.ground {
                Some(g) => (
                    format!("stations[{}].ground.stiffness_n_per_m", s.file_index),
                    g.get_ref().stiffness_n_per_m.span(),
                ),
                None => (
                    "ground.stiffness_n_per_m".into(),
                    raw.ground.get_ref().stiffness_n_per_m.span(),
                ),
            }
        }
        Subject::BumpTravel(i) => {
            let (s, r) = station(i);
            let path = format!("suspensions.{}.travel.bump_m", s.suspension_type);
            let span = suspension(&s.suspension_type)
                .and_then(|t| t.travel.as_ref())
                .map_or(r.suspension.span(), |t| t.get_ref().bump_m.span());
            (path, span)
        }
        Subject::Seat => (
            "seat.stiffness_n_per_m".into(),
            raw.seat.get_ref().stiffness_n_per_m.span(),
        ),
    }
}

/// Validated suspension types by name: spring, damper, travel.
type SuspensionTypes = std::collections::BTreeMap<String, (Spring, Option<Damper>, Option<Travel>)>;

/// Validation with a [`FileCtx`] for messages; derefs to it for the checks.
struct Validator<'a> {
    ctx: FileCtx<'a>,
}

impl<'a> std::ops::Deref for Validator<'a> {
    type Target = FileCtx<'a>;
    fn deref(&self) -> &FileCtx<'a> {
        &self.ctx
    }
}

impl Validator<'_> {
    /// A stiffness in [`MIN_STIFFNESS`, `MAX_STIFFNESS`] N/m.
    fn stiffness(&self, path: &str, n: &Num) -> Result<Quantity, VehicleError> {
        self.within(path, n, MIN_STIFFNESS, MAX_STIFFNESS, "N/m")
    }

    fn vehicle(&self, raw: &RawVehicle) -> Result<Vehicle, VehicleError> {
        let name = raw.name.get_ref().trim().to_string();
        if name.is_empty() {
            return Err(self.err("name", raw.name.span(), "must not be empty"));
        }
        let gravity_m_per_s2 = match &raw.gravity_m_per_s2 {
            Some(g) => self.within("gravity_m_per_s2", g, MIN_GRAVITY, 30.0, "m/s²")?,
            None => Quantity {
                value: crate::units::STANDARD_GRAVITY_M_PER_S2,
                source: Some("standard gravity (default)".into()),
            },
        };
        let linear_damping = match raw.linear_damping {
            None | Some(RawLinearDamping::Compression) => LinearDamping::Compression,
            Some(RawLinearDamping::Rebound) => LinearDamping::Rebound,
            Some(RawLinearDamping::Mean) => LinearDamping::Mean,
        };

        let hull = self.hull(raw)?;
        let seat = self.seat(raw, &hull)?;
        let default_ground = self.ground("ground", raw.ground.get_ref())?;
        let track_tension = self.track_tension(raw)?;

        let stations = self.stations(raw, &default_ground)?;
        self.belt_hubs(raw, &track_tension, &stations)?;
        let sensors = self.sensors(raw)?;

        Ok(Vehicle {
            name,
            description: raw.description.clone(),
            gravity_m_per_s2,
            linear_damping,
            hull,
            seat,
            stations,
            track_tension,
            sensors,
        })
    }

    /// The hull: mass and inertias, with plausible radii of gyration.
    fn hull(&self, raw: &RawVehicle) -> Result<Hull, VehicleError> {
        let h = raw.hull.get_ref();
        let hull = Hull {
            mass_kg: self.within("hull.mass_kg", &h.mass_kg, 10.0, 1e6, "kg")?,
            pitch_inertia_kg_m2: self.positive(
                "hull.pitch_inertia_kg_m2",
                &h.pitch_inertia_kg_m2,
                1e9,
                "kg·m²",
            )?,
            roll_inertia_kg_m2: self.positive(
                "hull.roll_inertia_kg_m2",
                &h.roll_inertia_kg_m2,
                1e9,
                "kg·m²",
            )?,
        };
        for (path, n, i) in [
            (
                "hull.pitch_inertia_kg_m2",
                &h.pitch_inertia_kg_m2,
                &hull.pitch_inertia_kg_m2,
            ),
            (
                "hull.roll_inertia_kg_m2",
                &h.roll_inertia_kg_m2,
                &hull.roll_inertia_kg_m2,
            ),
        ] {
            let radius = (i.value / hull.mass_kg.value).sqrt();
            if !(0.05..=20.0).contains(&radius) {
                return Err(self.err(
                    path,
                    n.span(),
                    format!(
                        "implies a radius of gyration of {radius:.3} m for the {:.0} kg hull; allowed 0.05 to 20 m (check the units)",
                        hull.mass_kg.value
                    ),
                ));
            }
        }
        Ok(hull)
    }

    /// The seat: lighter than the hull, its uncoupled frequency plausible.
    fn seat(&self, raw: &RawVehicle, hull: &Hull) -> Result<Seat, VehicleError> {
        let s = raw.seat.get_ref();
        let seat = Seat {
            mass_kg: self.within("seat.mass_kg", &s.mass_kg, 0.1, 2000.0, "kg")?,
            stiffness_n_per_m: self.stiffness("seat.stiffness_n_per_m", &s.stiffness_n_per_m)?,
            damping_n_s_per_m: self.non_negative(
                "seat.damping_n_s_per_m",
                &s.damping_n_s_per_m,
                MAX_DAMPING,
                "N·s/m",
            )?,
            x_m: self.within("seat.x_m", &s.x_m, -MAX_ABS_X_M, MAX_ABS_X_M, "m")?,
            y_m: self.within("seat.y_m", &s.y_m, -MAX_ABS_Y_M, MAX_ABS_Y_M, "m")?,
        };
        if seat.mass_kg.value >= hull.mass_kg.value {
            return Err(self.err(
                "seat.mass_kg",
                s.mass_kg.span(),
                format!(
                    "seat mass {} kg is not less than the hull mass {} kg",
                    seat.mass_kg.value, hull.mass_kg.value
                ),
            ));
        }
        let f_seat = seat.uncoupled_frequency_hz();
        if !(0.1..=100.0).contains(&f_seat) {
            return Err(self.err(
                "seat.stiffness_n_per_m",
                s.stiffness_n_per_m.span(),
                format!("seat frequency sqrt(k/m)/2π = {f_seat:.3} Hz is outside 0.1 to 100 Hz (check the units)"),
            ));
        }
        Ok(seat)
    }

    /// The suspension types and the stations, validated, ordered (left
    /// front→rear, then right) and named.
    fn stations(
        &self,
        raw: &RawVehicle,
        default_ground: &Ground,
    ) -> Result<Vec<Station>, VehicleError> {
        // Suspension types.
        let mut types = std::collections::BTreeMap::new();
        for (tname, t) in raw.suspensions.get_ref() {
            let path = format!("suspensions.{tname}");
            types.insert(tname.clone(), self.suspension(&path, t)?);
        }

        // Stations.
        let raw_stations = raw.stations.get_ref();
        if raw_stations.is_empty() {
            return Err(self.err(
                "stations",
                raw.stations.span(),
                "no station: need at least one per side",
            ));
        }
        let mut stations = Vec::with_capacity(raw_stations.len());
        for (i, st) in raw_stations.iter().enumerate() {
            stations.push(self.station(i, st, &types, default_ground)?);
        }
        for side in [Side::Left, Side::Right] {
            if !stations.iter().any(|(_, s)| s.side == side) {
                return Err(self.err(
                    "stations",
                    raw.stations.span(),
                    format!(
                        "no station on the {} side: need at least one per side",
                        side.as_str()
                    ),
                ));
            }
        }
        // Order: left front→rear, then right front→rear.
        stations.sort_by(|(_, a), (_, b)| {
            let side_key = |s: &Station| if s.side == Side::Left { 0 } else { 1 };
            side_key(a)
                .cmp(&side_key(b))
                .then(b.x_m.value.total_cmp(&a.x_m.value))
        });
        for w in stations.windows(2) {
            let (_, a) = &w[0];
            let (span_b, b) = &w[1];
            if a.side == b.side && (a.x_m.value - b.x_m.value).abs() < SAME_POINT_M {
                return Err(self.err(
                    &format!("stations[{}].x_m", b.file_index),
                    span_b.clone(),
                    format!(
                        "station is at the same point as stations[{}] ({} side, x = {} m)",
                        a.file_index,
                        a.side.as_str(),
                        a.x_m.value
                    ),
                ));
            }
        }
        let mut stations: Vec<Station> = stations.into_iter().map(|(_, s)| s).collect();
        let mut n_left = 0;
        let mut n_right = 0;
        for (k, s) in stations.iter_mut().enumerate() {
            s.number = k + 1;
            s.name = match s.side {
                Side::Left => {
                    n_left += 1;
                    format!("L{n_left}")
                }
                Side::Right => {
                    n_right += 1;
                    format!("R{n_right}")
                }
            };
        }
        Ok(stations)
    }

    /// Station `i` of the file, with the span of its `x_m`.
    fn station(
        &self,
        i: usize,
        st: &Spanned<RawStation>,
        types: &SuspensionTypes,
        default_ground: &Ground,
    ) -> Result<(Range<usize>, Station), VehicleError> {
        let path = format!("stations[{i}]");
        let r = st.get_ref();
        let side = match r.side.get_ref() {
            RawSide::Left => Side::Left,
            RawSide::Right => Side::Right,
        };
        let x_m = self.within(
            &format!("{path}.x_m"),
            &r.x_m,
            -MAX_ABS_X_M,
            MAX_ABS_X_M,
            "m",
        )?;
        let y_m = self.within(
            &format!("{path}.y_m"),
            &r.y_m,
            -MAX_ABS_Y_M,
            MAX_ABS_Y_M,
            "m",
        )?;
        let y_ok = match side {
            Side::Left => y_m.value >= MIN_ABS_STATION_Y_M,
            Side::Right => y_m.value <= -MIN_ABS_STATION_Y_M,
        };
        if !y_ok {
            let want = match side {
                Side::Left => format!("y ≥ {MIN_ABS_STATION_Y_M} m (left is +y)"),
                Side::Right => format!("y ≤ -{MIN_ABS_STATION_Y_M} m (right is -y)"),
            };
            return Err(self.err(
                &format!("{path}.y_m"),
                r.y_m.span(),
                format!(
                    "a {} station needs {want}, got {} m",
                    side.as_str(),
                    y_m.value
                ),
            ));
        }
        let wheel_mass_kg = self.within(
            &format!("{path}.wheel_mass_kg"),
            &r.wheel_mass_kg,
            1.0,
            20_000.0,
            "kg",
        )?;
        let tname = r.suspension.get_ref();
        let Some(susp) = types.get(tname) else {
            let known: Vec<&str> = types.keys().map(String::as_str).collect();
            return Err(self.err(
                &format!("{path}.suspension"),
                r.suspension.span(),
                format!(
                    "no suspension type `{tname}` in [suspensions]; defined: {}",
                    list_or_none(&known)
                ),
            ));
        };
        let ground = match &r.ground {
            Some(g) => self.ground(&format!("{path}.ground"), g.get_ref())?,
            None => default_ground.clone(),
        };
        Ok((
            r.x_m.span(),
            Station {
                name: String::new(),
                number: 0,
                side,
                file_index: i,
                x_m,
                y_m,
                wheel_mass_kg,
                suspension_type: tname.clone(),
                spring: susp.0.clone(),
                damper: susp.1.clone(),
                travel: susp.2.clone(),
                ground,
            },
        ))
    }

    /// Every station between the belt's sprocket and idler hubs.
    fn belt_hubs(
        &self,
        raw: &RawVehicle,
        track_tension: &TrackTension,
        stations: &[Station],
    ) -> Result<(), VehicleError> {
        if let TrackTension::Belt {
            sprocket_x_m,
            idler_x_m,
            ..
        } = track_tension
        {
            let (front, rear) = if sprocket_x_m.value >= idler_x_m.value {
                (sprocket_x_m.value, idler_x_m.value)
            } else {
                (idler_x_m.value, sprocket_x_m.value)
            };
            for s in stations {
                if s.x_m.value >= front - SAME_POINT_M || s.x_m.value <= rear + SAME_POINT_M {
                    let tt = raw.track_tension.as_ref().expect("belt came from the file");
                    return Err(self.err(
                        "track_tension",
                        tt.span(),
                        format!(
                            "station {} at x = {} m is not between the sprocket/idler hubs (x = {rear} m to {front} m)",
                            s.name, s.x_m.value
                        ),
                    ));
                }
            }
        }
        Ok(())
    }

    /// The extra hull points, named uniquely.
    fn sensors(&self, raw: &RawVehicle) -> Result<Vec<Sensor>, VehicleError> {
        let mut sensors = Vec::with_capacity(raw.sensors.len());
        for (i, sn) in raw.sensors.iter().enumerate() {
            let path = format!("sensors[{i}]");
            let r = sn.get_ref();
            let name = r.name.get_ref().trim().to_string();
            if name.is_empty()
                || !name
                    .chars()
                    .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
            {
                return Err(self.err(
                    &format!("{path}.name"),
                    r.name.span(),
                    "sensor name must be non-empty ASCII letters, digits, '_' or '-'",
                ));
            }
            if sensors.iter().any(|s: &Sensor| s.name == name) {
                return Err(self.err(
                    &format!("{path}.name"),
                    r.name.span(),
                    format!("duplicate sensor name `{name}`"),
                ));
            }
            sensors.push(Sensor {
                name,
                x_m: self.within(
                    &format!("{path}.x_m"),
                    &r.x_m,
                    -MAX_ABS_X_M,
                    MAX_ABS_X_M,
                    "m",
                )?,
                y_m: self.within(
                    &format!("{path}.y_m"),
                    &r.y_m,
                    -MAX_ABS_Y_M,
                    MAX_ABS_Y_M,
                    "m",
                )?,
            });
        }
        Ok(sensors)
    }

    fn ground(&self, path: &str, g: &RawGround) -> Result<Ground, VehicleError> {
        Ok(Ground {
            stiffness_n_per_m: self
                .stiffness(&format!("{path}.stiffness_n_per_m"), &g.stiffness_n_per_m)?,
            damping_n_s_per_m: match &g.damping_n_s_per_m {
                Some(c) => self.non_negative(
                    &format!("{path}.damping_n_s_per_m"),
                    c,
                    MAX_DAMPING,
                    "N·s/m",
                )?,
                None => Quantity {
                    value: 0.0,
                    source: Some("not given: no ground damping".into()),
                },
            },
        })
    }

    fn track_tension(&self, raw: &RawVehicle) -> Result<TrackTension, VehicleError> {
        let Some(tt) = &raw.track_tension else {
            return Ok(TrackTension::None);
        };
        let t = tt.get_ref();
        let model = t.model.as_str();
        let forbid = |name: &str, v: &Option<Num>| -> Result<(), VehicleError> {
            match v {
                Some(n) => Err(self.err(
                    &format!("track_tension.{name}"),
                    n.span(),
                    format!("not used by model = \"{model}\"; remove it"),
                )),
                None => Ok(()),
            }
        };
        let need = |name: &str, v: &Option<Num>| -> Result<Num, VehicleError> {
            v.clone().ok_or_else(|| {
                self.err(
                    "track_tension",
                    tt.span(),
                    format!("missing field `{name}` (required by model = \"{model}\")"),
                )
            })
        };
        match t.model {
            RawTrackTensionModel::None => {
                forbid("stiffness_n_per_m", &t.stiffness_n_per_m)?;
                forbid("tension_n", &t.tension_n)?;
                forbid("sprocket_x_m", &t.sprocket_x_m)?;
                forbid("idler_x_m", &t.idler_x_m)?;
                Ok(TrackTension::None)
            }
            RawTrackTensionModel::Parallel => {
                forbid("tension_n", &t.tension_n)?;
                forbid("sprocket_x_m", &t.sprocket_x_m)?;
                forbid("idler_x_m", &t.idler_x_m)?;
                let k = need("stiffness_n_per_m", &t.stiffness_n_per_m)?;
                Ok(TrackTension::Parallel {
                    stiffness_n_per_m: self.stiffness("track_tension.stiffness_n_per_m", &k)?,
                })
            }
            RawTrackTensionModel::Belt => {
                forbid("stiffness_n_per_m", &t.stiffness_n_per_m)?;
                let tension = need("tension_n", &t.tension_n)?;
                let sp = need("sprocket_x_m", &t.sprocket_x_m)?;
                let id = need("idler_x_m", &t.idler_x_m)?;
                Ok(TrackTension::Belt {
                    tension_n: self.within(
                        "track_tension.tension_n",
                        &tension,
                        MIN_TENSION_N,
                        1e8,
                        "N",
                    )?,
                    sprocket_x_m: self.within(
                        "track_tension.sprocket_x_m",
                        &sp,
                        -MAX_ABS_X_M,
                        MAX_ABS_X_M,
                        "m",
                    )?,
                    idler_x_m: self.within(
                        "track_tension.idler_x_m",
                        &id,
                        -MAX_ABS_X_M,
                        MAX_ABS_X_M,
                        "m",
                    )?,
                })
            }
        }
    }

    fn suspension(
        &self,
        path: &str,
        t: &Spanned<RawSuspension>,
    ) -> Result<(Spring, Option<Damper>, Option<Travel>), VehicleError> {
        let r = t.get_ref();
        let spring = self.spring(&format!("{path}.spring"), &r.spring)?;
        let damper = match &r.damper {
            Some(d) => Some(self.damper(&format!("{path}.damper"), d)?),
            None => None,
        };
        let travel = match &r.travel {
            Some(tr) => Some(self.travel(&format!("{path}.travel"), tr.get_ref())?),
            None => None,
        };
        self.hydropneumatic_travel(path, t, &spring, travel.as_ref())?;
        Ok((spring, damper, travel))
    }

    fn torsion_bar(&self, path: &str, g: &RawTorsionBar) -> Result<TorsionBar, VehicleError> {
        Ok(TorsionBar {
            bar_diameter_m: self.within(
                &format!("{path}.bar_diameter_m"),
                &g.bar_diameter_m,
                1e-3,
                0.5,
                "m",
            )?,
            bar_length_m: self.within(
                &format!("{path}.bar_length_m"),
                &g.bar_length_m,
                0.05,
                10.0,
                "m",
            )?,
            shear_modulus_pa: self.within(
                &format!("{path}.shear_modulus_pa"),
                &g.shear_modulus_pa,
                1e9,
                1e12,
                "Pa",
            )?,
            arm_length_m: self.within(
                &format!("{path}.arm_length_m"),
                &g.arm_length_m,
                0.01,
                5.0,
                "m",
            )?,
            arm_angle_rad: self.angle_deg(
                &format!("{path}.arm_angle_deg"),
                &g.arm_angle_deg,
                -80.0,
                80.0,
            )?,
        })
    }

    fn spring(&self, path: &str, s: &Spanned<RawSpring>) -> Result<Spring, VehicleError> {
        let r = s.get_ref();
        if let Some(h) = &r.hydropneumatic {
            return self.hydropneumatic_spring(path, r, h);
        }
        if let (Some(rg), false) = (
            &r.reference_geometry,
            r.wheel_rate_n_per_m.is_some() && r.torsion_bar.is_some(),
        ) {
            return Err(self.err(
                &format!("{path}.reference_geometry"),
                rg.span(),
                "reference_geometry says which torsion bar a stated wheel rate belongs to, so that the rate \
                 follows torsion_bar by Eq. 2; give it with both wheel_rate_n_per_m and torsion_bar",
            ));
        }
        match (&r.wheel_rate_n_per_m, &r.torsion_bar) {
            (Some(k), Some(tb)) => {
                let Some(rg) = &r.reference_geometry else {
                    return Err(self.err(
                        &format!("{path}.torsion_bar"),
                        tb.span(),
                        "the wheel rate is given both directly (wheel_rate_n_per_m) and by geometry (torsion_bar); \
                         keep one, rename torsion_bar to geometry_check to record the geometry for comparison only, \
                         or add reference_geometry (the bar the stated rate belongs to) to scale the rate to torsion_bar",
                    ));
                };
                if let Some(g) = &r.geometry_check {
                    return Err(self.err(
                        &format!("{path}.geometry_check"),
                        g.span(),
                        "geometry_check records geometry beside a stated wheel rate; with torsion_bar it is redundant",
                    ));
                }
                self.scaled_spring(path, k, tb, rg)
            }
            (None, None) => Err(self.err(
                path,
                s.span(),
                "missing spring: give wheel_rate_n_per_m or torsion_bar = { … }",
            )),
            (Some(k), None) => {
                let geometry = match &r.geometry_check {
                    Some(g) => {
                        Some(self.torsion_bar(&format!("{path}.geometry_check"), g.get_ref())?)
                    }
                    None => None,
                };
                Ok(Spring {
                    wheel_rate_n_per_m: self.stiffness(&format!("{path}.wheel_rate_n_per_m"), k)?,
                    origin: RateOrigin::Stated,
                    geometry,
                    reference: None,
                    law: SpringLaw::Linear,
                })
            }
            (None, Some(tb)) => {
                if let Some(g) = &r.geometry_check {
                    return Err(self.err(
                        &format!("{path}.geometry_check"),
                        g.span(),
                        "geometry_check records geometry beside a stated wheel rate; with torsion_bar it is redundant",
                    ));
                }
                let bar = self.torsion_bar(&format!("{path}.torsion_bar"), tb.get_ref())?;
                let k = bar.wheel_rate_n_per_m();
                self.geometry_rate_in_range(path, tb, k)?;
                Ok(Spring {
                    wheel_rate_n_per_m: Quantity {
                        value: k,
                        source: Some("Eq. 2 from torsion_bar geometry".into()),
                    },
                    origin: RateOrigin::Geometry,
                    geometry: Some(bar),
                    reference: None,
                    law: SpringLaw::Linear,
                })
            }
        }
    }

    /// A wheel rate `k` computed from `path.torsion_bar`, refused outside
    /// the allowed stiffness range.
    fn geometry_rate_in_range(
        &self,
        path: &str,
        tb: &Spanned<RawTorsionBar>,
        k: f64,
    ) -> Result<(), VehicleError> {
        if k.is_finite() && (MIN_STIFFNESS..=MAX_STIFFNESS).contains(&k) {
            return Ok(());
        }
        Err(self.err(
            &format!("{path}.torsion_bar"),
            tb.span(),
            format!("geometry gives a wheel rate of {k} N/m, allowed ≥ {MIN_STIFFNESS} and ≤ {MAX_STIFFNESS} N/m"),
        ))
    }

    /// `wheel_rate_n_per_m` stated for the bar `reference_geometry`, scaled by
    /// Eq. 2 to the bar `torsion_bar`: `k = k_stated · k_Eq2(torsion_bar) /
    /// k_Eq2(reference_geometry)` (so `k ∝ d⁴ / (l (R cos ϕ)²)` about the
    /// stated value).
    fn scaled_spring(
        &self,
        path: &str,
        k: &Num,
        tb: &Spanned<RawTorsionBar>,
        rg: &Spanned<RawTorsionBar>,
    ) -> Result<Spring, VehicleError> {
        let stated = self.stiffness(&format!("{path}.wheel_rate_n_per_m"), k)?;
        let bar = self.torsion_bar(&format!("{path}.torsion_bar"), tb.get_ref())?;
        let reference = self.torsion_bar(&format!("{path}.reference_geometry"), rg.get_ref())?;
        let factor = bar.wheel_rate_n_per_m() / reference.wheel_rate_n_per_m();
        let value = stated.value * factor;
        self.geometry_rate_in_range(path, tb, value)?;
        // At the reference geometry the rate is the stated one, with its source.
        let source = match (&stated.source, factor == 1.0) {
            (src, true) => src.clone(),
            (Some(src), false) => Some(format!(
                "{src}, scaled by Eq. 2 from reference_geometry to torsion_bar (× {factor:.4})"
            )),
            (None, false) => Some(format!(
                "stated, scaled by Eq. 2 from reference_geometry to torsion_bar (× {factor:.4})"
            )),
        };
        Ok(Spring {
            wheel_rate_n_per_m: Quantity { value, source },
            origin: RateOrigin::Scaled,
            geometry: Some(bar),
            reference: Some((reference, stated)),
            law: SpringLaw::Linear,
        })
    }

    /// `spring.hydropneumatic`: the unit's parameters, alone (no wheel rate,
    /// torsion bar or geometry check beside it); its tangent rate is the
    /// wheel rate of the linear model.
    fn hydropneumatic_spring(
        &self,
        path: &str,
        r: &RawSpring,
        h: &Spanned<RawHydropneumatic>,
    ) -> Result<Spring, VehicleError> {
        let hp = format!("{path}.hydropneumatic");
        let others = [
            (
                "wheel_rate_n_per_m",
                r.wheel_rate_n_per_m.as_ref().map(|n| n.span()),
            ),
            ("torsion_bar", r.torsion_bar.as_ref().map(|t| t.span())),
            (
                "geometry_check",
                r.geometry_check.as_ref().map(|t| t.span()),
            ),
            (
                "reference_geometry",
                r.reference_geometry.as_ref().map(|t| t.span()),
            ),
        ];
        for (name, span) in others {
            if let Some(span) = span {
                return Err(self.err(
                    &format!("{path}.{name}"),
                    span,
                    "a hydropneumatic unit sets the spring by itself (its tangent rate is the wheel rate); remove this",
                ));
            }
        }
        let g = h.get_ref();
        let unit = Hydropneumatic {
            piston_area_m2: self.positive(
                &format!("{hp}.piston_area_m2"),
                &g.piston_area_m2,
                1.0,
                "m²",
            )?,
            static_gas_volume_m3: self.positive(
                &format!("{hp}.static_gas_volume_m3"),
                &g.static_gas_volume_m3,
                1.0,
                "m³",
            )?,
            static_pressure_pa: self.positive(
                &format!("{hp}.static_pressure_pa"),
                &g.static_pressure_pa,
                1e9,
                "Pa",
            )?,
            polytropic_index: self.within(
                &format!("{hp}.polytropic_index"),
                &g.polytropic_index,
                1.0,
                2.0,
                "",
            )?,
            motion_ratio: match &g.motion_ratio {
                Some(mr) => self.within(&format!("{hp}.motion_ratio"), mr, 0.1, 10.0, "")?,
                None => Quantity {
                    value: 1.0,
                    source: Some("not given: parameters referred to the wheel".into()),
                },
            },
        };
        let k = unit.tangent_rate_n_per_m();
        if !(k.is_finite() && (MIN_STIFFNESS..=MAX_STIFFNESS).contains(&k)) {
            return Err(self.err(
                &hp,
                h.span(),
                format!("the unit's tangent rate n p₀ A² MR² / V₀ is {k} N/m, allowed ≥ {MIN_STIFFNESS} and ≤ {MAX_STIFFNESS} N/m"),
            ));
        }
        Ok(Spring {
            wheel_rate_n_per_m: Quantity {
                value: k,
                source: Some("tangent rate n p₀ A² MR² / V₀ of the hydropneumatic unit".into()),
            },
            origin: RateOrigin::Geometry,
            geometry: None,
            reference: None,
            law: SpringLaw::Hydropneumatic(unit),
        })
    }

    /// A hydropneumatic unit needs travel limits whose bump stop engages
    /// before the gas is compressed to [`MIN_VOLUME_FRACTION`] of its static
    /// volume (where its law continues along the tangent).
    fn hydropneumatic_travel(
        &self,
        path: &str,
        t: &Spanned<RawSuspension>,
        spring: &Spring,
        travel: Option<&Travel>,
    ) -> Result<(), VehicleError> {
        let SpringLaw::Hydropneumatic(unit) = &spring.law else {
            return Ok(());
        };
        let limit = unit.limit_compression_m();
        let r = t.get_ref();
        match (travel, &r.travel) {
            (Some(tr), Some(raw)) if tr.bump_m.value >= limit => Err(self.err(
                &format!("{path}.travel.bump_m"),
                raw.get_ref().bump_m.span(),
                format!(
                    "the bump stop at {} m of compression comes after the hydropneumatic unit's gas is at {:.0} % of its static volume ({limit:.4} m, V₀ / (MR A) = {:.4} m): the stop must engage first",
                    tr.bump_m.value,
                    100.0 * MIN_VOLUME_FRACTION,
                    unit.collapse_compression_m()
                ),
            )),
            (Some(_), _) => Ok(()),
            (None, _) => Err(self.err(
                path,
                t.span(),
                format!("a hydropneumatic spring needs travel = {{ bump_m, rebound_m, stop_stiffness_n_per_m }} with bump_m below {limit:.4} m, so that the bump stop engages before the gas volume collapses"),
            )),
        }
    }

    fn damper_geometry(
        &self,
        path: &str,
        g: &RawDamperGeometry,
    ) -> Result<DamperGeometry, VehicleError> {
        Ok(DamperGeometry {
            coefficient_compression_n_s_per_m: self.non_negative(
                &format!("{path}.coefficient_compression_n_s_per_m"),
                &g.coefficient_compression_n_s_per_m,
                MAX_DAMPING,
                "N·s/m",
            )?,
            coefficient_rebound_n_s_per_m: match &g.coefficient_rebound_n_s_per_m {
                Some(c) => Some(self.non_negative(
                    &format!("{path}.coefficient_rebound_n_s_per_m"),
                    c,
                    MAX_DAMPING,
                    "N·s/m",
                )?),
                None => None,
            },
            lever_length_m: self.within(
                &format!("{path}.lever_length_m"),
                &g.lever_length_m,
                1e-3,
                5.0,
                "m",
            )?,
            damper_arm_angle_rad: self.angle_deg(
                &format!("{path}.damper_arm_angle_deg"),
                &g.damper_arm_angle_deg,
                0.0,
                180.0,
            )?,
            arm_length_m: self.within(
                &format!("{path}.arm_length_m"),
                &g.arm_length_m,
                0.01,
                5.0,
                "m",
            )?,
            arm_angle_rad: self.angle_deg(
                &format!("{path}.arm_angle_deg"),
                &g.arm_angle_deg,
                -80.0,
                80.0,
            )?,
            stated_suspension_ratio: match &g.stated_suspension_ratio {
                Some(n) => Some(self.within(
                    &format!("{path}.stated_suspension_ratio"),
                    n,
                    0.0,
                    10.0,
                    "",
                )?),
                None => None,
            },
        })
    }

    fn damper(&self, path: &str, d: &Spanned<RawDamper>) -> Result<Damper, VehicleError> {
        let r: &RawDamper = d.get_ref();
        let direct = r.compression_n_s_per_m.is_some() || r.rebound_n_s_per_m.is_some();
        match (&r.geometry, direct) {
            (Some(g), true) => Err(self.err(
                &format!("{path}.geometry"),
                g.span(),
                "damper rates are given both directly (compression/rebound_n_s_per_m) and by geometry; \
                 keep one, or rename geometry to geometry_check to record it for comparison only",
            )),
            (None, false) => Err(self.err(
                path,
                d.span(),
                "missing damper rates: give compression_n_s_per_m (and optionally rebound_n_s_per_m) \
                 or geometry = { … }; omit the damper table for a station without a damper",
            )),
            (None, true) => {
                let Some(cn) = &r.compression_n_s_per_m else {
                    return Err(self.err(path, d.span(), "missing field `compression_n_s_per_m`"));
                };
                let compression = self.non_negative(&format!("{path}.compression_n_s_per_m"), cn, MAX_DAMPING, "N·s/m")?;
                let rebound = match &r.rebound_n_s_per_m {
                    Some(rn) => self.non_negative(&format!("{path}.rebound_n_s_per_m"), rn, MAX_DAMPING, "N·s/m")?,
                    None => Quantity { value: compression.value, source: Some("not given: equal to compression".into()) },
                };
                let geometry = match &r.geometry_check {
                    Some(g) => Some(self.damper_geometry(&format!("{path}.geometry_check"), g.get_ref())?),
                    None => None,
                };
                Ok(Damper { compression_n_s_per_m: compression, rebound_n_s_per_m: rebound, origin: RateOrigin::Stated, geometry })
            }
            (Some(g), false) => {
                if let Some(gc) = &r.geometry_check {
                    return Err(self.err(
                        &format!("{path}.geometry_check"),
                        gc.span(),
                        "geometry_check records geometry beside stated rates; with geometry it is redundant",
                    ));
                }
                let geom = self.damper_geometry(&format!("{path}.geometry"), g.get_ref())?;
                let c = geom.compression_wheel_rate_n_s_per_m();
                let compression = Quantity { value: c, source: Some("Eq. 3 from damper geometry".into()) };
                let rebound = match geom.rebound_wheel_rate_n_s_per_m() {
                    Some(rv) => Quantity { value: rv, source: Some("Eq. 3 from damper geometry".into()) },
                    None => Quantity { value: c, source: Some("no rebound coefficient: equal to compression".into()) },
                };
                Ok(Damper { compression_n_s_per_m: compression, rebound_n_s_per_m: rebound, origin: RateOrigin::Geometry, geometry: Some(geom) })
            }
        }
    }

    fn travel(&self, path: &str, t: &RawTravel) -> Result<Travel, VehicleError> {
        Ok(Travel {
            bump_m: self.within(&format!("{path}.bump_m"), &t.bump_m, 1e-3, 2.0, "m")?,
            rebound_m: self.within(&format!("{path}.rebound_m"), &t.rebound_m, 1e-3, 2.0, "m")?,
            stop_stiffness_n_per_m: self.stiffness(
                &format!("{path}.stop_stiffness_n_per_m"),
                &t.stop_stiffness_n_per_m,
            )?,
        })
    }
}

fn list_or_none(names: &[&str]) -> String {
    if names.is_empty() {
        "(none)".to_string()
    } else {
        names.join(", ")
    }
}
