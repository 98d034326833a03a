//! The vehicle file as written: serde structs that mirror the TOML one to one.
//!
//! Every struct rejects unknown fields. Numbers are
//! [`Quantity`](crate::input::Quantity)s, which accept a bare number or
//! `{ value = NUMBER, source = "…" }`, and are wrapped in [`Spanned`] so
//! validation errors can name the line.

use std::collections::BTreeMap;

use serde::Deserialize;
use toml::Spanned;

pub use crate::input::Num;
use crate::input::{choice, table_only};

table_only!(
    RawHull,
    RawSeat,
    RawGround,
    RawTrackTension,
    RawTorsionBar,
    RawHydropneumatic,
    RawSpring,
    RawDamperGeometry,
    RawDamper,
    RawTravel,
    RawSuspension,
    RawStation,
    RawSensor,
);

/// Top level of a vehicle file.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawVehicle {
    pub name: Spanned<String>,
    #[serde(default)]
    pub description: Option<String>,
    #[serde(default)]
    pub gravity_m_per_s2: Option<Num>,
    #[serde(default)]
    pub linear_damping: Option<RawLinearDamping>,
    pub hull: Spanned<RawHull>,
    pub seat: Spanned<RawSeat>,
    pub ground: Spanned<RawGround>,
    #[serde(default)]
    pub track_tension: Option<Spanned<RawTrackTension>>,
    pub suspensions: Spanned<BTreeMap<String, Spanned<RawSuspension>>>,
    pub stations: Spanned<Vec<Spanned<RawStation>>>,
    #[serde(default)]
    pub sensors: Vec<Spanned<RawSensor>>,
}

#[derive(Debug, Deserialize)]
#[serde(remote = "Self", deny_unknown_fields)]
pub struct RawHull {
    pub mass_kg: Num,
    pub pitch_inertia_kg_m2: Num,
    pub roll_inertia_kg_m2: Num,
}

#[derive(Debug, Deserialize)]
#[serde(remote = "Self", deny_unknown_fields)]
pub struct RawSeat {
    pub mass_kg: Num,
    pub stiffness_n_per_m: Num,
    pub damping_n_s_per_m: Num,
    pub x_m: Num,
    pub y_m: Num,
}

#[derive(Debug, Deserialize)]
#[serde(remote = "Self", deny_unknown_fields)]
pub struct RawGround {
    pub stiffness_n_per_m: Num,
    #[serde(default)]
    pub damping_n_s_per_m: Option<Num>,
}

choice! {
    /// `linear_damping`: which damper rate the linear model uses.
    pub enum RawLinearDamping("value") {
        Compression = "compression",
        Rebound = "rebound",
        Mean = "mean",
    }
}

choice! {
    /// `track_tension.model`.
    pub enum RawTrackTensionModel("model") {
        None = "none",
        Parallel = "parallel",
        Belt = "belt",
    }
}

#[derive(Debug, Deserialize)]
#[serde(remote = "Self", deny_unknown_fields)]
pub struct RawTrackTension {
    pub model: RawTrackTensionModel,
    #[serde(default)]
    pub stiffness_n_per_m: Option<Num>,
    #[serde(default)]
    pub tension_n: Option<Num>,
    #[serde(default)]
    pub sprocket_x_m: Option<Num>,
    #[serde(default)]
    pub idler_x_m: Option<Num>,
}

#[derive(Debug, Deserialize)]
#[serde(remote = "Self", deny_unknown_fields)]
pub struct RawTorsionBar {
    pub bar_diameter_m: Num,
    pub bar_length_m: Num,
    pub shear_modulus_pa: Num,
    pub arm_length_m: Num,
    pub arm_angle_deg: Num,
}

#[derive(Debug, Deserialize)]
#[serde(remote = "Self", deny_unknown_fields)]
pub struct RawSpring {
    #[serde(default)]
    pub wheel_rate_n_per_m: Option<Num>,
    #[serde(default)]
    pub torsion_bar: Option<Spanned<RawTorsionBar>>,
    #[serde(default)]
    pub geometry_check: Option<Spanned<RawTorsionBar>>,
    #[serde(default)]
    pub reference_geometry: Option<Spanned<RawTorsionBar>>,
    #[serde(default)]
    pub hydropneumatic: Option<Spanned<RawHydropneumatic>>,
}

/// `spring.hydropneumatic`: a gas-spring unit instead of a linear rate.
#[derive(Debug, Deserialize)]
#[serde(remote = "Self", deny_unknown_fields)]
pub struct RawHydropneumatic {
    pub piston_area_m2: Num,
    pub static_gas_volume_m3: Num,
    pub static_pressure_pa: Num,
    pub polytropic_index: Num,
    #[serde(default)]
    pub motion_ratio: Option<Num>,
}

#[derive(Debug, Deserialize)]
#[serde(remote = "Self", deny_unknown_fields)]
pub struct RawDamperGeometry {
    pub coefficient_compression_n_s_per_m: Num,
    #[serde(default)]
    pub coefficient_rebound_n_s_per_m: Option<Num>,
    pub lever_length_m: Num,
    pub damper_arm_angle_deg: Num,
    pub arm_length_m: Num,
    pub arm_angle_deg: Num,
    #[serde(default)]
    pub stated_suspension_ratio: Option<Num>,
}

#[derive(Debug, Deserialize)]
#[serde(remote = "Self", deny_unknown_fields)]
pub struct RawDamper {
    #[serde(default)]
    pub compression_n_s_per_m: Option<Num>,
    #[serde(default)]
    pub rebound_n_s_per_m: Option<Num>,
    #[serde(default)]
    pub geometry: Option<Spanned<RawDamperGeometry>>,
    #[serde(default)]
    pub geometry_check: Option<Spanned<RawDamperGeometry>>,
}

#[derive(Debug, Deserialize)]
#[serde(remote = "Self", deny_unknown_fields)]
pub struct RawTravel {
    pub bump_m: Num,
    pub rebound_m: Num,
    pub stop_stiffness_n_per_m: Num,
}

#[derive(Debug, Deserialize)]
#[serde(remote = "Self", deny_unknown_fields)]
pub struct RawSuspension {
    pub spring: Spanned<RawSpring>,
    #[serde(default)]
    pub damper: Option<Spanned<RawDamper>>,
    #[serde(default)]
    pub travel: Option<Spanned<RawTravel>>,
}

choice! {
    /// `stations[].side`.
    pub enum RawSide("side") {
        Left = "left",
        Right = "right",
    }
}

#[derive(Debug, Deserialize)]
#[serde(remote = "Self", deny_unknown_fields)]
pub struct RawStation {
    pub side: Spanned<RawSide>,
    pub x_m: Num,
    pub y_m: Num,
    pub wheel_mass_kg: Num,
    pub suspension: Spanned<String>,
    #[serde(default)]
    pub ground: Option<Spanned<RawGround>>,
}

#[derive(Debug, Deserialize)]
#[serde(remote = "Self", deny_unknown_fields)]
pub struct RawSensor {
    pub name: Spanned<String>,
    pub x_m: Num,
    pub y_m: Num,
}
