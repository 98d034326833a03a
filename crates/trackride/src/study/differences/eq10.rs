//! Eq. 10, the paper's closed-form road load `F_T = √(Σk² Y² + ω² Σc² Y²)`,
//! as printed (damping term with Y) and corrected (Y²).

use serde::Serialize;

use crate::loads::Eq10;
use crate::paper;
use crate::terrain::Surface;

use super::super::StudyError;
use super::super::paper_study::Study;
use super::super::tracks::TrackKey;

/// Eq. 10 on the sine course.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SineEq10 {
    /// The estimate.
    pub eq10: Eq10,
    /// Amplitude Y, m.
    pub amplitude_m: f64,
    /// Wavelength λ, m.
    pub wavelength_m: f64,
}

impl SineEq10 {
    /// Eq. 10 with the sine course's amplitude and wavelength (the paper's
    /// 0.1 m / 7 m when the course is not a sine) at the study's speed.
    ///
    /// # Errors
    /// [`StudyError::Loads`] when an input is not positive.
    pub fn of(s: &Study) -> Result<Self, StudyError> {
        let sine = s.track(TrackKey::Sine);
        let (amp, lambda) = match &sine.course.surface {
            Surface::Sine(x) => (x.amplitude_m, x.wavelength_m),
            _ => (paper::SINE_AMPLITUDE_M, paper::SINE_WAVELENGTH_M),
        };
        Ok(Self {
            eq10: Eq10::new(s.vehicle, amp, s.speed_mps, lambda)?,
            amplitude_m: amp,
            wavelength_m: lambda,
        })
    }
}

/// Eq. 10 as printed and corrected against the paper's number.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Eq10Difference {
    /// The estimate on the sine.
    pub eq10: SineEq10,
    /// Corrected form (Y²), N.
    pub corrected_n: f64,
    /// Printed form (Y), N.
    pub as_printed_n: f64,
    /// The paper's number, N.
    pub paper_n: f64,
    /// The corrected form is the closer to the paper's number.
    pub corrected_is_closer: bool,
}

impl Eq10Difference {
    /// From [`SineEq10::of`].
    ///
    /// # Errors
    /// As [`SineEq10::of`].
    pub fn of(s: &Study) -> Result<Self, StudyError> {
        let e = SineEq10::of(s)?;
        let c = e.eq10.corrected_n();
        let p = e.eq10.as_printed_n();
        let printed = paper::EQ10_PRINTED_N;
        Ok(Self {
            eq10: e,
            corrected_n: c,
            as_printed_n: p,
            paper_n: printed,
            corrected_is_closer: (c - printed).abs() < (p - printed).abs(),
        })
    }
}
