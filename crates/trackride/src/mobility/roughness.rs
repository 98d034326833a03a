//! Roughness levels of a ride-limit curve: an ISO 8608 class (A–H) or an RMS
//! road height, each turned into the displacement PSD level `G_d(n₀)` of
//! a seeded random road (docs/model.md §5).
//!
//! For the ISO 8608 PSD `G_d(n) = G_d(n₀) (n / n₀)^(−w)` band-limited to
//! `[n_min, n_max]` (the band of the generator,
//! [`Iso8608::band_variance_m2`]) the variance of the profile is
//!
//! `σ² = ∫ G_d(n) dn = G_d(n₀) n₀^w (n_max^(1−w) − n_min^(1−w)) / (1 − w)`
//! (`G_d(n₀) n₀ ln(n_max/n_min)` for w = 1),
//!
//! linear in `G_d(n₀)`; so an RMS height σ (m) is the level
//! `G_d(n₀) = σ² / σ²₁`, with `σ²₁` the band variance for `G_d(n₀) = 1 m³`.
//! With the default band 0.011–2.83 cycle/m and w = 2 the class means
//! A…H have σ = 3.8, 7.6, …, 486 mm (each class doubles σ).

use crate::terrain::iso8608::{CLASS_GD_N0_M3, class_gd_n0_m3};
use crate::terrain::{Course, CourseKind, Iso8608, LeftRight, Surface};
use serde::Serialize;

use super::RideLimitError;

/// One roughness level of a ride-limit curve.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RoughnessLevel {
    /// The ISO 8608 class, when the level is one.
    pub class: Option<char>,
    /// Displacement PSD level at n₀ = 0.1 cycle/m, m³.
    pub gd_n0_m3: f64,
    /// RMS height of the band-limited profile, m (the analytic band variance).
    pub rms_m: f64,
}

/// Largest RMS roughness accepted, m (200 times ISO 8608 class H's 0.49 m,
/// so a deliberately extreme road stays possible: a guard against unit
/// slips, such as kilometres or metres typed as millimetres).
pub const MAX_RMS_M: f64 = 100.0;

impl RoughnessLevel {
    /// ISO 8608 class `class` (A–H, either case, its geometric-mean
    /// `G_d(n₀)`) on the band and waviness of `road`; `rms_m` = `√σ²`.
    ///
    /// # Errors
    /// [`RideLimitError::BadSetting`] for a letter outside A–H.
    pub fn class(class: char, road: &Iso8608) -> Result<Self, RideLimitError> {
        let Some(gd_n0_m3) = class_gd_n0_m3(class) else {
            let known: String = CLASS_GD_N0_M3.iter().map(|(c, _)| *c).collect();
            return Err(RideLimitError::BadSetting {
                name: "class",
                value: f64::NAN,
                reason: format!("`{class}` is not an ISO 8608 class (one of {known})"),
            });
        };
        Ok(Self {
            class: Some(class.to_ascii_uppercase()),
            gd_n0_m3,
            rms_m: (gd_n0_m3 * unit_band_variance_m2(road)).sqrt(),
        })
    }

    /// The level whose band-limited profile has RMS height `rms_m` (m) on the
    /// band and waviness of `road`: `G_d(n₀) = rms² / σ²₁` (module docs).
    ///
    /// # Errors
    /// [`RideLimitError::BadSetting`] unless `rms_m` is positive, finite and
    /// at most [`MAX_RMS_M`], or when the band of `road` has no variance.
    pub fn rms(rms_m: f64, road: &Iso8608) -> Result<Self, RideLimitError> {
        if !(rms_m.is_finite() && rms_m > 0.0) {
            return Err(RideLimitError::BadSetting {
                name: "rms_m",
                value: rms_m,
                reason: "the RMS roughness must be a positive number of metres".into(),
            });
        }
        if rms_m > MAX_RMS_M {
            return Err(RideLimitError::BadSetting {
                name: "rms_m",
                value: rms_m,
                reason: format!(
                    "above the roughest road accepted, {MAX_RMS_M} m RMS (ISO 8608 class H is about 0.49 m)"
                ),
            });
        }
        let unit = unit_band_variance_m2(road);
        if !(unit.is_finite() && unit > 0.0) {
            return Err(RideLimitError::BadSetting {
                name: "band_cycles_per_m",
                value: road.band_cycles_per_m[0],
                reason: format!(
                    "the band {:?} cycle/m has no variance",
                    road.band_cycles_per_m
                ),
            });
        }
        Ok(Self {
            class: None,
            gd_n0_m3: rms_m * rms_m / unit,
            rms_m,
        })
    }

    /// Label for tables: the class letter, or the RMS in mm.
    pub fn label(&self) -> String {
        match self.class {
            Some(c) => format!("class {c}"),
            None => format!("RMS {} mm", 1e3 * self.rms_m),
        }
    }

    /// The random road of this level: `road` with `G_d(n₀)` set to the
    /// level's, generated over `length_m` after a flat run-in of `run_in_m`.
    /// The same `road` (seed, band, spacing) gives the same phases for every
    /// level, so two levels differ only by the factor √(G_d ratio).
    pub fn course(&self, road: &Iso8608, length_m: f64, run_in_m: f64) -> Course {
        let spec = Iso8608 {
            gd_n0_m3: self.gd_n0_m3,
            ..road.clone()
        };
        let profile = spec.generate(length_m);
        Course {
            name: format!("ride-limit {}", self.label()),
            description: None,
            kind: CourseKind::Iso8608(spec),
            length_m,
            run_in_m,
            envelope_length_m: None,
            surface: Surface::Tabulated(profile),
        }
    }
}

/// Band variance σ²₁ of `road`'s band and waviness for `G_d(n₀) = 1 m³`, m².
fn unit_band_variance_m2(road: &Iso8608) -> f64 {
    Iso8608 {
        gd_n0_m3: 1.0,
        ..road.clone()
    }
    .band_variance_m2()
}

/// Seed of the default road (the embedded `iso-d` course's).
pub const DEFAULT_SEED: u64 = 8608;

/// The default random road of the ride-limit curve; its `gd_n0_m3` is
/// replaced by each level's (see [`crate::mobility::ride_limit`]).
pub fn default_road() -> Iso8608 {
    Iso8608 {
        gd_n0_m3: 1024e-6,
        waviness: 2.0,
        band_cycles_per_m: [0.011, 2.83],
        seed: DEFAULT_SEED,
        left_right: LeftRight::Coherent {
            coherence_length_m: 2.0,
        },
        spacing_m: 0.05,
        taper_m: 5.0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rms_and_class_levels_agree() {
        let road = default_road();
        let d = RoughnessLevel::class('d', &road).unwrap();
        assert_eq!(d.class, Some('D'));
        // w = 2: σ² = G_d(n₀) n₀² (1/n_min − 1/n_max).
        let want = (1024e-6_f64 * 0.01 * (1.0 / 0.011 - 1.0 / 2.83)).sqrt();
        assert!((d.rms_m / want - 1.0).abs() < 1e-12, "{} {want}", d.rms_m);
        let r = RoughnessLevel::rms(d.rms_m, &road).unwrap();
        assert!((r.gd_n0_m3 / 1024e-6 - 1.0).abs() < 1e-12);
        // The generated profile has that RMS (over a long road).
        let c = r.course(&road, 5000.0, 0.0);
        let Surface::Tabulated(t) = &c.surface else {
            panic!("tabulated")
        };
        let ms = t.left_m.iter().map(|h| h * h).sum::<f64>() / t.left_m.len() as f64;
        assert!((ms.sqrt() / d.rms_m - 1.0).abs() < 0.05, "{}", ms.sqrt());
    }

    #[test]
    fn bad_levels_are_refused() {
        let road = default_road();
        assert!(RoughnessLevel::class('Z', &road).is_err());
        for bad in [0.0, -0.01, f64::NAN, f64::INFINITY] {
            assert!(RoughnessLevel::rms(bad, &road).is_err(), "{bad}");
        }
    }
}
