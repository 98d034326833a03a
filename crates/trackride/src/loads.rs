//! Road loads into the hull (MODEL.md §4.7): the paper's closed-form Eq. 10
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
    /// A strain sample is not finite.
    #[error("strain sample {index} is not finite ({value})")]
    NonFinite {
        /// Sample index.
        index: usize,
        /// Its value.
        value: f64,
    },
}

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
    /// [`LoadsError::NotPositive`] for a non-positive amplitude, speed or wavelength.
    pub fn new(
        vehicle: &Vehicle,
        amplitude_m: f64,
        speed_mps: f64,
        wavelength_m: f64,
    ) -> Result<Self, LoadsError> {
        for (name, value) in [
            ("amplitude_m", amplitude_m),
            ("speed_mps", speed_mps),
            ("wavelength_m", wavelength_m),
        ] {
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
    /// A calibration through (0, 0) and (`strain_ue`, `load_n`).
    ///
    /// # Errors
    /// [`LoadsError::NotPositive`] for a non-positive or non-finite value.
    pub fn new(load_n: f64, strain_ue: f64) -> Result<Self, LoadsError> {
        for (name, value) in [("load_n", load_n), ("strain_ue", strain_ue)] {
            if !(value.is_finite() && value > 0.0) {
                return Err(LoadsError::NotPositive { name, value });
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

    /// Convert a strain record (µm/m) to load (N).
    ///
    /// # Errors
    /// [`LoadsError::NonFinite`] naming the first non-finite sample.
    pub fn convert(&self, strain_ue: &[f64]) -> Result<Vec<f64>, LoadsError> {
        let f = self.n_per_ue();
        let mut out = Vec::with_capacity(strain_ue.len());
        for (index, &value) in strain_ue.iter().enumerate() {
            if !value.is_finite() {
                return Err(LoadsError::NonFinite { index, value });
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
        // MODEL.md §6: about 26,400 N corrected.
        assert!(
            (e.corrected_n() - 26_400.0).abs() < 50.0,
            "{}",
            e.corrected_n()
        );
    }
}
