//! Road loads into the hull (docs/model.md §4.7): the paper's closed-form Eq. 10
//! (as printed and corrected) and the strain-gauge calibration.

use serde::Serialize;
use thiserror::Error;

use crate::vehicle::Vehicle;

/// Errors of the load analyses.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum LoadsError {
    /// A calibration or Eq. 10 input is not positive and finite.
    #[error("{name} must be a positive finite number, got {value}")]
    NotPositive {
        /// Input name.
        name: &'static str,
        /// Its value.
        value: f64,
    },
    /// An Eq. 10 input that may be zero is negative or not finite.
    #[error("{name} must be zero or a positive finite number, got {value}")]
    Negative {
        /// Input name.
        name: &'static str,
        /// Its value.
        value: f64,
    },
    /// A calibration value is outside its physical range.
    #[error("{name} = {} {unit}: outside the accepted {min:e} to {max:e} {unit}", short(*value))]
    OutOfRange {
        /// Input name.
        name: &'static str,
        /// Its value.
        value: f64,
        /// Smallest accepted.
        min: f64,
        /// Largest accepted.
        max: f64,
        /// Unit of the value.
        unit: &'static str,
    },
    /// A strain sample is not finite.
    #[error("strain sample {index} is not finite ({value})")]
    NonFinite {
        /// Sample index.
        index: usize,
        /// Its value.
        value: f64,
    },
    /// A strain sample is beyond the plausible strain of a gauge.
    #[error(
        "strain sample {index} is {} µm/m, beyond ±{MAX_ABS_STRAIN_UE:e} µm/m (10 %: steel yields near 0.2 %; check the unit)",
        short(*value)
    )]
    StrainOutOfRange {
        /// Sample index.
        index: usize,
        /// Its value, µm/m.
        value: f64,
    },
}

/// `x` as written for a message: plain, or in exponent form when very large
/// or small (`1e308`, not 309 digits).
fn short(x: f64) -> String {
    if x != 0.0 && !(1e-4..1e7).contains(&x.abs()) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

/// Largest plausible |strain| of a strain record, µm/m (10 %: steel yields
/// near 0.2 %), as a measurement set's records.
pub const MAX_ABS_STRAIN_UE: f64 = 1e5;

/// Range of a calibration load, N: 1 mN to 1e9 N (100,000 t).
pub const CALIBRATION_LOAD_RANGE_N: (f64, f64) = (1e-3, 1e9);

/// Range of a calibration strain, µm/m: 1e-3 (below any gauge's
/// resolution) to [`MAX_ABS_STRAIN_UE`].
pub const CALIBRATION_STRAIN_RANGE_UE: (f64, f64) = (1e-3, MAX_ABS_STRAIN_UE);

/// The paper's Eq. 10 for a sinusoidal road of amplitude Y and circular
/// frequency ω = 2π v / λ, summed over every station's spring k_i and
/// damper c_i (linear wheel rates).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Eq10 {
    /// Road amplitude Y, m.
    pub amplitude_m: f64,
    /// ω, rad/s.
    pub omega_rad_per_s: f64,
    /// Σ k_i², (N/m)².
    pub sum_k2: f64,
    /// Σ c_i², (N·s/m)².
    pub sum_c2: f64,
}

impl Eq10 {
    /// Inputs from a vehicle (its wheel rates and linear damper rates).
    ///
    /// # Errors
    /// [`LoadsError::Negative`] for a negative or non-finite amplitude (a
    /// zero amplitude, a flat road, gives zero force);
    /// [`LoadsError::NotPositive`] for a non-positive speed or wavelength.
    pub fn new(
        vehicle: &Vehicle,
        amplitude_m: f64,
        speed_mps: f64,
        wavelength_m: f64,
    ) -> Result<Self, LoadsError> {
        if !(amplitude_m.is_finite() && amplitude_m >= 0.0) {
            return Err(LoadsError::Negative {
                name: "amplitude_m",
                value: amplitude_m,
            });
        }
        for (name, value) in [("speed_mps", speed_mps), ("wavelength_m", wavelength_m)] {
            if !(value.is_finite() && value > 0.0) {
                return Err(LoadsError::NotPositive { name, value });
            }
        }
        let mut sum_k2 = 0.0;
        let mut sum_c2 = 0.0;
        for s in &vehicle.stations {
            sum_k2 += s.spring.wheel_rate_n_per_m.value.powi(2);
            if let Some(d) = &s.damper {
                sum_c2 += vehicle.linear_damping.pick(d).powi(2);
            }
        }
        Ok(Self {
            amplitude_m,
            omega_rad_per_s: std::f64::consts::TAU * speed_mps / wavelength_m,
            sum_k2,
            sum_c2,
        })
    }

    /// Corrected form `F_T = sqrt(Σ k_i² Y² + ω² Σ c_i² Y²)`, N: the amplitude
    /// of the sum of in-phase spring forces and in-phase damper forces added in
    /// quadrature.
    pub fn corrected_n(&self) -> f64 {
        let y2 = self.amplitude_m * self.amplitude_m;
        (self.sum_k2 * y2 + self.omega_rad_per_s.powi(2) * self.sum_c2 * y2).sqrt()
    }

    /// As printed in the paper: the damping term multiplied by Y, not Y², N.
    pub fn as_printed_n(&self) -> f64 {
        let y = self.amplitude_m;
        (self.sum_k2 * y * y + self.omega_rad_per_s.powi(2) * self.sum_c2 * y).sqrt()
    }
}

/// Strain-gauge calibration: load proportional to strain through one static
/// point (paper Tables 5–6: 14,028 N at 48.32 µm/m, unloaded at 0).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StrainCalibration {
    /// Calibration load, N.
    pub load_n: f64,
    /// Strain at that load, µm/m.
    pub strain_ue: f64,
}

impl StrainCalibration {
    /// A calibration through (0, 0) and (`strain_ue`, `load_n`): the
    /// load within [`CALIBRATION_LOAD_RANGE_N`] and the strain within
    /// [`CALIBRATION_STRAIN_RANGE_UE`], so the factor `load / strain` is
    /// finite (1e-8 to 1e12 N per µm/m) and so is every load
    /// [`StrainCalibration::convert`] gives.
    ///
    /// # Errors
    /// [`LoadsError::NotPositive`] for a non-positive or non-finite value;
    /// [`LoadsError::OutOfRange`] for one outside its range.
    pub fn new(load_n: f64, strain_ue: f64) -> Result<Self, LoadsError> {
        for (name, value, (min, max), unit) in [
            ("load_n", load_n, CALIBRATION_LOAD_RANGE_N, "N"),
            ("strain_ue", strain_ue, CALIBRATION_STRAIN_RANGE_UE, "µm/m"),
        ] {
            if !(value.is_finite() && value > 0.0) {
                return Err(LoadsError::NotPositive { name, value });
            }
            if !(min..=max).contains(&value) {
                return Err(LoadsError::OutOfRange {
                    name,
                    value,
                    min,
                    max,
                    unit,
                });
            }
        }
        Ok(Self { load_n, strain_ue })
    }

    /// Calibration factor, N per µm/m.
    pub fn n_per_ue(&self) -> f64 {
        self.load_n / self.strain_ue
    }

    /// Load for one strain value, N.
    pub fn load_for(&self, strain_ue: f64) -> f64 {
        strain_ue * self.n_per_ue()
    }

    /// Convert a strain record (µm/m) to load (N), `F = ε · load / strain`.
    ///
    /// # Errors
    /// [`LoadsError::NonFinite`] naming the first non-finite sample;
    /// [`LoadsError::StrainOutOfRange`] naming the first beyond
    /// ±[`MAX_ABS_STRAIN_UE`].
    pub fn convert(&self, strain_ue: &[f64]) -> Result<Vec<f64>, LoadsError> {
        let f = self.n_per_ue();
        let mut out = Vec::with_capacity(strain_ue.len());
        for (index, &value) in strain_ue.iter().enumerate() {
            if !value.is_finite() {
                return Err(LoadsError::NonFinite { index, value });
            }
            if value.abs() > MAX_ABS_STRAIN_UE {
                return Err(LoadsError::StrainOutOfRange { index, value });
            }
            out.push(value * f);
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_strain_example() {
        let c = StrainCalibration::new(14_028.0, 48.32).unwrap();
        assert!((c.load_for(92.0) - 26_708.94).abs() < 0.01);
        assert_eq!(c.convert(&[0.0, 48.32]).unwrap(), vec![0.0, 14_028.0]);
        assert!(matches!(
            c.convert(&[1.0, f64::NAN]),
            Err(LoadsError::NonFinite { index: 1, .. })
        ));
        assert!(StrainCalibration::new(0.0, 1.0).is_err());
    }

    #[test]
    fn calibration_and_strain_are_bounded() {
        for (load, strain) in [(1e308, 1e-308), (1e10, 1.0), (1.0, 1e-4), (1.0, 2e5)] {
            assert!(
                matches!(
                    StrainCalibration::new(load, strain),
                    Err(LoadsError::OutOfRange { .. })
                ),
                "{load}@{strain}"
            );
        }
        // The extremes accepted give a finite factor and finite loads.
        let c = StrainCalibration::new(1e9, 1e-3).unwrap();
        let load = c.convert(&[MAX_ABS_STRAIN_UE, -MAX_ABS_STRAIN_UE]).unwrap();
        assert!(load.iter().all(|f| f.is_finite()), "{load:?}");
        assert!(matches!(
            c.convert(&[0.0, 1e300]),
            Err(LoadsError::StrainOutOfRange { index: 1, .. })
        ));
    }

    #[test]
    fn eq10_of_a_flat_sine_is_zero() {
        let e = Eq10::new(&Vehicle::bmp2(), 0.0, 4.0, 7.0).unwrap();
        assert_eq!((e.corrected_n(), e.as_printed_n()), (0.0, 0.0));
        assert!(Eq10::new(&Vehicle::bmp2(), -0.1, 4.0, 7.0).is_err());
    }

    #[test]
    fn eq10_for_the_bmp2_by_hand() {
        let v = Vehicle::bmp2();
        let e = Eq10::new(&v, 0.1, 4.1667, 7.0).unwrap();
        assert!((e.omega_rad_per_s - 3.7400).abs() < 1e-3);
        // 12 springs of 75,530 N/m; dampers 4 × 4732 and 2 × 925.75 N·s/m.
        let k2 = 12.0 * 75_530f64.powi(2);
        let c2 = 4.0 * 4732f64.powi(2) + 2.0 * 925.75f64.powi(2);
        let w2 = e.omega_rad_per_s.powi(2);
        assert!((e.corrected_n() - (k2 * 0.01 + w2 * c2 * 0.01).sqrt()).abs() < 1e-6);
        assert!((e.as_printed_n() - (k2 * 0.01 + w2 * c2 * 0.1).sqrt()).abs() < 1e-6);
        // docs/model.md §6: about 26,400 N corrected.
        assert!(
            (e.corrected_n() - 26_400.0).abs() < 50.0,
            "{}",
            e.corrected_n()
        );
    }
}
