//! Beyond the paper: the ride-limiting speed over the ISO 8608 road classes
//! A–H with the ride-limit defaults (linear solver).

use serde::Serialize;

use crate::mobility::ride_limit::RideLimitSettings;
use crate::mobility::{self, LevelResult, RoughnessLevel};
use crate::{Model, Vehicle};

use super::StudyError;

/// The ISO 8608 classes of the curve.
pub const CLASSES: std::ops::RangeInclusive<char> = 'A'..='H';

/// A ride-limit curve and the settings it was found with.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RideLimitCurve {
    /// The settings: [`RideLimitSettings::default`] with the given step.
    pub settings: RideLimitSettings,
    /// One result per class of [`CLASSES`], in order.
    pub levels: Vec<LevelResult>,
}

/// The settings of the curve: [`RideLimitSettings::default`] with the
/// output step `dt_s`, s.
pub fn curve_settings(dt_s: f64) -> RideLimitSettings {
    RideLimitSettings {
        dt_s,
        ..RideLimitSettings::default()
    }
}

/// The ride-limiting speed at the default absorbed-power limit on every
/// class of [`CLASSES`] ([`mobility::study`], default road, length, limit,
/// search range and linear solver, output step `dt_s`).
///
/// # Errors
/// [`StudyError::RideLimit`] when the settings are refused or a search fails.
pub fn ride_limit_curve(vehicle: &Vehicle, dt_s: f64) -> Result<RideLimitCurve, StudyError> {
    let settings = curve_settings(dt_s);
    let levels: Vec<RoughnessLevel> = CLASSES
        .map(|c| RoughnessLevel::class(c, &settings.road))
        .collect::<Result<_, _>>()?;
    let model = Model::from_vehicle(vehicle);
    let study = mobility::study(vehicle, &model, &levels, &settings, None, &|_| {})?;
    Ok(RideLimitCurve {
        settings,
        levels: study.levels,
    })
}
