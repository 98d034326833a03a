//! Units of measured channels, the quantity each belongs to, and the
//! conversion into the unit of the model channel it is compared with.
//!
//! Accepted spellings (plain ASCII, case as written):
//!
//! | quantity | units | factor to the model's unit |
//! |---|---|---|
//! | acceleration (model: m/s²) | `m/s^2`, `m/s2`, `g` | 1, 1, g₀ = 9.80665 m/s² |
//! | angular rate (model: rad/s) | `deg/s`, `rad/s` | π/180, 1 |
//! | force (model: N) | `N`, `kN` | 1, 1000 |
//! | strain (compared as force) | `ue`, `um/m` (µm/m) | the strain calibration, N per µm/m |
//! | displacement (model: m) | `m`, `mm` | 1, 0.001 |
//!
//! The simulation's angular rates are in rad/s (its `pitch_rate`,
//! `roll_rate` channels, SI like every engine value), so a record in deg/s
//! is converted to rad/s; comparisons are shown in deg/s at the edges.
//!
//! Plausible values ([`max_abs_model`], [`MAX_ABS_STRAIN_UE`]): a value beyond
//! these is a unit or logging error, not a measurement of a vehicle's ride,
//! and is refused naming the file, the line and the column.
//!
//! | quantity | largest \|value\| accepted |
//! |---|---|
//! | acceleration | 10⁴ m/s² (≈ 1,020 g) |
//! | angular rate | 10⁴ deg/s (≈ 175 rad/s) |
//! | force | 10⁹ N |
//! | strain | 10⁵ µm/m (10 %), and the load it gives ≤ 10⁹ N |
//! | displacement | 10³ m |

use crate::sim::ChannelKind;
use crate::units::STANDARD_GRAVITY_M_PER_S2;

/// A unit of a measured channel.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Unit {
    /// m/s².
    MetrePerSecond2,
    /// Standard gravity, 9.80665 m/s².
    G,
    /// deg/s.
    DegreePerSecond,
    /// rad/s.
    RadianPerSecond,
    /// N.
    Newton,
    /// kN.
    Kilonewton,
    /// Strain, µm/m (needs a strain calibration to be compared as a force).
    Microstrain,
    /// m.
    Metre,
    /// mm.
    Millimetre,
}

/// Every accepted spelling, for error messages and the README.
pub const SPELLINGS: [(&str, Unit); 11] = [
    ("m/s^2", Unit::MetrePerSecond2),
    ("m/s2", Unit::MetrePerSecond2),
    ("g", Unit::G),
    ("deg/s", Unit::DegreePerSecond),
    ("rad/s", Unit::RadianPerSecond),
    ("N", Unit::Newton),
    ("kN", Unit::Kilonewton),
    ("ue", Unit::Microstrain),
    ("um/m", Unit::Microstrain),
    ("m", Unit::Metre),
    ("mm", Unit::Millimetre),
];

impl Unit {
    /// The unit written `s`, if it is one of [`SPELLINGS`].
    pub fn parse(s: &str) -> Option<Self> {
        SPELLINGS.iter().find(|(n, _)| *n == s).map(|&(_, u)| u)
    }

    /// Canonical spelling.
    pub fn name(self) -> &'static str {
        match self {
            Unit::MetrePerSecond2 => "m/s^2",
            Unit::G => "g",
            Unit::DegreePerSecond => "deg/s",
            Unit::RadianPerSecond => "rad/s",
            Unit::Newton => "N",
            Unit::Kilonewton => "kN",
            Unit::Microstrain => "ue",
            Unit::Metre => "m",
            Unit::Millimetre => "mm",
        }
    }

    /// The kind of model channel this unit can be compared with (strain: a force).
    pub fn kind(self) -> ChannelKind {
        match self {
            Unit::MetrePerSecond2 | Unit::G => ChannelKind::Acceleration,
            Unit::DegreePerSecond | Unit::RadianPerSecond => ChannelKind::AngularRate,
            Unit::Newton | Unit::Kilonewton | Unit::Microstrain => ChannelKind::Force,
            Unit::Metre | Unit::Millimetre => ChannelKind::Displacement,
        }
    }

    /// Factor from this unit to the model channel's unit (SI; `None` for
    /// strain, which goes through the calibration instead).
    pub fn factor_to_model(self) -> Option<f64> {
        match self {
            Unit::MetrePerSecond2 | Unit::RadianPerSecond | Unit::Newton | Unit::Metre => Some(1.0),
            Unit::G => Some(STANDARD_GRAVITY_M_PER_S2),
            Unit::DegreePerSecond => Some(crate::units::deg_to_rad(1.0)),
            Unit::Kilonewton => Some(1000.0),
            Unit::Millimetre => Some(1e-3),
            Unit::Microstrain => None,
        }
    }

    /// The spellings accepted for a model channel of kind `kind`.
    pub fn spellings_for(kind: ChannelKind) -> Vec<&'static str> {
        SPELLINGS
            .iter()
            .filter(|(_, u)| u.kind() == kind)
            .map(|(n, _)| *n)
            .collect()
    }
}

/// Largest plausible |strain| of a record, µm/m (10 %: steel yields near 0.2 %).
pub const MAX_ABS_STRAIN_UE: f64 = 1e5;

/// Largest plausible |value| of a measured channel of kind `kind`, in the
/// unit it is shown in ([`ChannelKind::display_unit`]: m/s², deg/s, N, m; see
/// the [module docs](self)).
pub fn max_abs_displayed(kind: ChannelKind) -> f64 {
    match kind {
        ChannelKind::Acceleration => 1e4,
        ChannelKind::AngularRate => 1e4,
        ChannelKind::Force => 1e9,
        ChannelKind::Displacement => 1e3,
        ChannelKind::State => 1.0,
    }
}

/// [`max_abs_displayed`] in the model channel's unit (SI: m/s², rad/s, N, m).
pub fn max_abs_model(kind: ChannelKind) -> f64 {
    max_abs_displayed(kind) / kind.display_scale()
}

/// Human name of a channel kind's quantity.
pub fn quantity_name(kind: ChannelKind) -> &'static str {
    match kind {
        ChannelKind::Acceleration => "an acceleration",
        ChannelKind::AngularRate => "an angular rate",
        ChannelKind::Displacement => "a displacement",
        ChannelKind::Force => "a force",
        ChannelKind::State => "a 0/1 state",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spellings_round_trip_and_factors() {
        for (s, u) in SPELLINGS {
            assert_eq!(Unit::parse(s), Some(u));
            assert_eq!(Unit::parse(u.name()), Some(u));
        }
        assert_eq!(Unit::parse("m/s²"), None);
        assert_eq!(Unit::G.factor_to_model(), Some(9.80665));
        assert_eq!(Unit::RadianPerSecond.factor_to_model(), Some(1.0));
        let d = Unit::DegreePerSecond.factor_to_model().unwrap();
        assert!((d - 0.017_453_292_519_943).abs() < 1e-15);
        let top = max_abs_model(ChannelKind::AngularRate);
        assert!((top - 174.532_925_199_43).abs() < 1e-10, "{top} rad/s");
        assert_eq!(
            Unit::spellings_for(ChannelKind::AngularRate),
            vec!["deg/s", "rad/s"]
        );
    }
}
