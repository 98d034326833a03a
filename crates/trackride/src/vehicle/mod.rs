//! The vehicle: file schema, validation and derived suspension parameters.
//!
//! Data flow: TOML text → `raw` serde structs (unknown fields rejected) →
//! [`Vehicle`] (SI units, every value checked once, rates resolved from
//! geometry). A `Vehicle` can only be built by [`Vehicle::from_toml_str`] or
//! [`Vehicle::from_file`], so it cannot be invalid. The `_checked` variants
//! also run the [`crate::physical`] checks (a mechanism, a wheel that lifts, a hull
//! that leans, a spring too soft for its load), which need the assembled
//! model: every command of the tool loads its vehicle through them.

pub mod derived;
mod finding;
mod listing;
pub mod paths;
pub(crate) mod raw;
mod validate;

pub use finding::{Finding, Severity, Subject};
pub(crate) use validate::parse_checked;

pub use listing::ParameterRow;
pub use paths::{PathError, VehicleDocument};

use std::path::Path;

pub use crate::elements::SpringLaw;
pub use crate::input::{InputError, Quantity};

/// The embedded default vehicle: the paper's ICV BMP-II (Tables 1–3).
pub const BMP2_TOML: &str = include_str!("../../../../vehicles/bmp2.toml");

/// Name used in messages for the embedded default file.
pub const BMP2_FILE_NAME: &str = "vehicles/bmp2.toml (embedded)";

pub use crate::dof::Side;

/// The sprung mass (hull plus turret).
#[derive(Clone, Debug, PartialEq)]
pub struct Hull {
    /// Sprung mass M_h, kg.
    pub mass_kg: Quantity,
    /// Pitch moment of inertia I_p about the CG, kg·m².
    pub pitch_inertia_kg_m2: Quantity,
    /// Roll moment of inertia I_r about the CG, kg·m².
    pub roll_inertia_kg_m2: Quantity,
}

/// The driver seat: a mass on a spring and damper attached to the hull.
#[derive(Clone, Debug, PartialEq)]
pub struct Seat {
    /// Seat plus occupant mass m_s, kg.
    pub mass_kg: Quantity,
    /// Seat spring k_s, N/m.
    pub stiffness_n_per_m: Quantity,
    /// Seat damper c_s, N·s/m.
    pub damping_n_s_per_m: Quantity,
    /// Attachment point x (forward of CG), m.
    pub x_m: Quantity,
    /// Attachment point y (left of CG), m.
    pub y_m: Quantity,
}

impl Seat {
    /// Uncoupled seat frequency `sqrt(k_s / m_s) / 2π`, Hz.
    pub fn uncoupled_frequency_hz(&self) -> f64 {
        (self.stiffness_n_per_m.value / self.mass_kg.value).sqrt() / std::f64::consts::TAU
    }
}

/// Torsion-bar geometry (paper Eqs. 1–2).
#[derive(Clone, Debug, PartialEq)]
pub struct TorsionBar {
    /// Bar diameter d, m.
    pub bar_diameter_m: Quantity,
    /// Active bar length l, m.
    pub bar_length_m: Quantity,
    /// Shear modulus G, Pa.
    pub shear_modulus_pa: Quantity,
    /// Road-wheel arm length R, m.
    pub arm_length_m: Quantity,
    /// Arm angle ϕ from the horizontal at the free (untwisted) position, rad.
    pub arm_angle_rad: Quantity,
}

impl TorsionBar {
    /// Torsional rate `k_θ = G π d⁴ / (32 l)` (Eq. 1), N·m/rad.
    pub fn torsional_rate_n_m_per_rad(&self) -> f64 {
        derived::torsional_rate_n_m_per_rad(
            self.shear_modulus_pa.value,
            self.bar_diameter_m.value,
            self.bar_length_m.value,
        )
    }

    /// Wheel rate `k = k_θ / (R cos ϕ)²` (Eq. 2), N/m.
    pub fn wheel_rate_n_per_m(&self) -> f64 {
        derived::torsion_bar_wheel_rate_n_per_m(
            self.torsional_rate_n_m_per_rad(),
            self.arm_length_m.value,
            self.arm_angle_rad.value,
        )
    }
}

/// How a value used by the model was obtained.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RateOrigin {
    /// Given directly as a wheel rate.
    Stated,
    /// Computed from the geometry in the file.
    Geometry,
    /// A stated rate that belongs to a reference geometry, scaled by Eq. 2
    /// to the file's geometry: `k = k_stated · k_Eq2(torsion_bar) /
    /// k_Eq2(reference_geometry)`, so the rate follows the bar diameter as
    /// d⁴ and equals the stated one at the reference.
    Scaled,
}

impl RateOrigin {
    /// `"stated"` or `"geometry"`.
    pub fn as_str(self) -> &'static str {
        match self {
            RateOrigin::Stated => "stated",
            RateOrigin::Geometry => "geometry",
            RateOrigin::Scaled => "scaled",
        }
    }
}

/// The suspension spring of a station, referred to the wheel.
#[derive(Clone, Debug, PartialEq)]
pub struct Spring {
    /// Wheel rate used by the model, N/m.
    pub wheel_rate_n_per_m: Quantity,
    /// Whether the rate was stated or computed from [`Spring::geometry`].
    pub origin: RateOrigin,
    /// Torsion-bar geometry: the source of the rate when `origin` is
    /// `Geometry` or `Scaled` (`torsion_bar`), a comparison-only record
    /// (`geometry_check`) when it is `Stated`.
    pub geometry: Option<TorsionBar>,
    /// With `origin` `Scaled`: the geometry the stated rate belongs to
    /// (`reference_geometry`) and the stated rate, N/m.
    pub reference: Option<(TorsionBar, Quantity)>,
    /// The spring characteristic: linear, or a nonlinear unit whose tangent
    /// rate at the static position is `wheel_rate_n_per_m`.
    pub law: SpringLaw,
}

/// Damper geometry (paper Table 1, Eq. 3).
#[derive(Clone, Debug, PartialEq)]
pub struct DamperGeometry {
    /// Damper coefficient along its axis in compression, N·s/m.
    pub coefficient_compression_n_s_per_m: Quantity,
    /// Damper coefficient along its axis in rebound, N·s/m (if given).
    pub coefficient_rebound_n_s_per_m: Option<Quantity>,
    /// Damper lever a, m.
    pub lever_length_m: Quantity,
    /// Angle α between damper axis and road-wheel arm, rad.
    pub damper_arm_angle_rad: Quantity,
    /// Road-wheel arm length R, m.
    pub arm_length_m: Quantity,
    /// Arm angle θ from the horizontal, rad.
    pub arm_angle_rad: Quantity,
    /// The suspension ratio as a source states it (comparison only).
    pub stated_suspension_ratio: Option<Quantity>,
}

impl DamperGeometry {
    /// Suspension ratio `N = a sin α / (R cos θ)` (Table 1), dimensionless.
    pub fn suspension_ratio(&self) -> f64 {
        derived::suspension_ratio(
            self.lever_length_m.value,
            self.damper_arm_angle_rad.value,
            self.arm_length_m.value,
            self.arm_angle_rad.value,
        )
    }

    /// Compression wheel rate `c = c_c N²` (Eq. 3), N·s/m.
    pub fn compression_wheel_rate_n_s_per_m(&self) -> f64 {
        derived::damper_wheel_rate_n_s_per_m(
            self.coefficient_compression_n_s_per_m.value,
            self.suspension_ratio(),
        )
    }

    /// Rebound wheel rate `c = c_r N²` (Eq. 3), N·s/m, if a rebound coefficient is given.
    pub fn rebound_wheel_rate_n_s_per_m(&self) -> Option<f64> {
        self.coefficient_rebound_n_s_per_m
            .as_ref()
            .map(|c| derived::damper_wheel_rate_n_s_per_m(c.value, self.suspension_ratio()))
    }
}

/// The suspension damper of a station, referred to the wheel.
#[derive(Clone, Debug, PartialEq)]
pub struct Damper {
    /// Wheel rate in compression (wheel moving up relative to hull), N·s/m.
    pub compression_n_s_per_m: Quantity,
    /// Wheel rate in rebound (extension), N·s/m.
    pub rebound_n_s_per_m: Quantity,
    /// Whether the rates were stated or computed from [`Damper::geometry`].
    pub origin: RateOrigin,
    /// Geometry: the source when `origin` is `Geometry`, comparison-only otherwise.
    pub geometry: Option<DamperGeometry>,
}

/// Suspension travel limits (used by the nonlinear model).
#[derive(Clone, Debug, PartialEq)]
pub struct Travel {
    /// Compression travel from static position to the bump stop, m.
    pub bump_m: Quantity,
    /// Extension travel from static position to the rebound stop, m.
    pub rebound_m: Quantity,
    /// Stop stiffness beyond either limit, N/m.
    pub stop_stiffness_n_per_m: Quantity,
}

/// Ground (track pad) element under a road wheel.
#[derive(Clone, Debug, PartialEq)]
pub struct Ground {
    /// Track-pad stiffness k_g, N/m.
    pub stiffness_n_per_m: Quantity,
    /// Track-pad damping c_g, N·s/m.
    pub damping_n_s_per_m: Quantity,
}

/// One road-wheel station.
#[derive(Clone, Debug, PartialEq)]
pub struct Station {
    /// Name: `L1`…`LN` on the left, `R1`…`RN` on the right, front to rear.
    pub name: String,
    /// Paper numbering: left 1..N, right N+1..2N, front to rear.
    pub number: usize,
    /// Side.
    pub side: Side,
    /// Index of this station in the file's `[[stations]]` list (for messages).
    pub file_index: usize,
    /// Longitudinal position, forward of CG positive, m.
    pub x_m: Quantity,
    /// Lateral position, left positive, m.
    pub y_m: Quantity,
    /// Road-wheel (unsprung) mass, kg.
    pub wheel_mass_kg: Quantity,
    /// Name of the `[suspensions.*]` type this station uses.
    pub suspension_type: String,
    /// Spring.
    pub spring: Spring,
    /// Damper, `None` where the station carries none.
    pub damper: Option<Damper>,
    /// Travel limits, if given.
    pub travel: Option<Travel>,
    /// Ground element.
    pub ground: Ground,
}

/// Track-tension model.
#[derive(Clone, Debug, PartialEq)]
pub enum TrackTension {
    /// No track-tension element.
    None,
    /// An equivalent stiffness in parallel with the ground spring of every wheel.
    Parallel {
        /// k_tt, N/m.
        stiffness_n_per_m: Quantity,
    },
    /// A belt under tension `T`: span stiffness `T/L` between adjacent wheels
    /// of a side and from each end wheel to the hull-mounted sprocket / idler.
    Belt {
        /// Static belt tension T, N.
        tension_n: Quantity,
        /// Sprocket hub x, m.
        sprocket_x_m: Quantity,
        /// Idler hub x, m.
        idler_x_m: Quantity,
    },
}

/// Which damper value the linear model uses per station.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LinearDamping {
    /// Compression wheel rate (the paper's choice).
    Compression,
    /// Rebound wheel rate.
    Rebound,
    /// Mean of compression and rebound.
    Mean,
}

impl LinearDamping {
    /// `"compression"`, `"rebound"` or `"mean"`.
    pub fn as_str(self) -> &'static str {
        match self {
            LinearDamping::Compression => "compression",
            LinearDamping::Rebound => "rebound",
            LinearDamping::Mean => "mean",
        }
    }

    /// The linear wheel rate of `damper` under this choice, N·s/m.
    pub fn pick(self, damper: &Damper) -> f64 {
        let c = damper.compression_n_s_per_m.value;
        let r = damper.rebound_n_s_per_m.value;
        match self {
            LinearDamping::Compression => c,
            LinearDamping::Rebound => r,
            LinearDamping::Mean => 0.5 * (c + r),
        }
    }
}

/// A named hull point whose motion can be output.
#[derive(Clone, Debug, PartialEq)]
pub struct Sensor {
    /// Name.
    pub name: String,
    /// x, m.
    pub x_m: Quantity,
    /// y, m.
    pub y_m: Quantity,
}

/// A validated vehicle. Stations are ordered left front→rear, then right
/// front→rear (the paper's numbering).
#[derive(Clone, Debug, PartialEq)]
pub struct Vehicle {
    /// Display name.
    pub name: String,
    /// Free text.
    pub description: Option<String>,
    /// Gravitational acceleration, m/s².
    pub gravity_m_per_s2: Quantity,
    /// Damper value used by the linear model.
    pub linear_damping: LinearDamping,
    /// Sprung mass.
    pub hull: Hull,
    /// Driver seat.
    pub seat: Seat,
    /// Road-wheel stations.
    pub stations: Vec<Station>,
    /// Track-tension model.
    pub track_tension: TrackTension,
    /// Extra output points on the hull.
    pub sensors: Vec<Sensor>,
}

impl Vehicle {
    /// Parse and validate vehicle TOML. `file` names the source in errors.
    ///
    /// # Errors
    /// [`VehicleError::Invalid`] naming the file, the field path, the line and
    /// the reason for any syntax error, missing or unknown field, wrong type,
    /// or value outside its allowed range.
    pub fn from_toml_str(text: &str, file: &str) -> Result<Self, VehicleError> {
        validate::parse(text, file)
    }

    /// Read, parse and validate a vehicle file.
    ///
    /// # Errors
    /// [`VehicleError::Io`] when the file cannot be read, otherwise as
    /// [`Vehicle::from_toml_str`].
    pub fn from_file(path: &Path) -> Result<Self, VehicleError> {
        let text = crate::input::read_text(path, crate::input::FileKind::Toml)?;
        Self::from_toml_str(&text, &path.display().to_string())
    }

    /// The embedded default: the paper's BMP-II.
    ///
    /// # Panics
    /// Never in a released build: the embedded file is validated by tests.
    pub fn bmp2() -> Self {
        Self::from_toml_str(BMP2_TOML, BMP2_FILE_NAME).expect("embedded BMP-II file is valid")
    }

    /// Stations on one side, front to rear.
    pub fn side_stations(&self, side: Side) -> impl Iterator<Item = &Station> {
        self.stations.iter().filter(move |s| s.side == side)
    }

    /// The same vehicle with no track-pad damping at any station (the
    /// ground contacts keep their stiffness): a variant to assemble anew,
    /// e.g. to see what the assumed pad damping does to the wheel modes.
    pub fn without_ground_damping(&self) -> Self {
        let mut v = self.clone();
        for s in &mut v.stations {
            s.ground.damping_n_s_per_m = Quantity {
                value: 0.0,
                source: Some("variant: no ground damping".into()),
            };
        }
        v
    }

    /// Total mass: hull, seat and every road wheel, kg.
    pub fn total_mass_kg(&self) -> f64 {
        self.hull.mass_kg.value
            + self.seat.mass_kg.value
            + self
                .stations
                .iter()
                .map(|s| s.wheel_mass_kg.value)
                .sum::<f64>()
    }
}

/// A vehicle that passed the [`crate::physical`] checks, with their warnings.
#[derive(Clone, Debug, PartialEq)]
pub struct CheckedVehicle {
    /// The vehicle.
    pub vehicle: Vehicle,
    /// Physical warnings, each pointing at a field of the file.
    pub warnings: Vec<VehicleWarning>,
}

/// A physical warning about a vehicle file (shown, not refused).
#[derive(Clone, Debug, PartialEq)]
pub struct VehicleWarning {
    /// File name as given.
    pub file: String,
    /// Field path the warning is about, e.g. `suspensions.undamped.travel.bump_m`.
    pub path: String,
    /// 1-based line.
    pub line: usize,
    /// 1-based column.
    pub column: usize,
    /// What the user should look at.
    pub message: String,
}

impl std::fmt::Display for VehicleWarning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{}:{}:{}: {}: {}",
            self.file, self.line, self.column, self.path, self.message
        )
    }
}

/// Errors from reading a vehicle file (see [`InputError`]).
pub type VehicleError = InputError;
