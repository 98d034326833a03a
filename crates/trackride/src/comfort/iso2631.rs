//! ISO 2631-1:1997 frequency weightings Wk (vertical), Wd (horizontal) and
//! Wf (motion sickness): the exact analogue response `W(f)` and a digital
//! realisation in second-order sections.
//!
//! # Definition (ISO 2631-1:1997, Annex A)
//!
//! Each weighting is the product of four factors in `s = i2πf`, with
//! `ωₖ = 2π fₖ`:
//!
//! - band-limiting high-pass (2nd-order Butterworth, `Q₁ = 1/√2`):
//!   `H_h = s² / (s² + ω₁s/Q₁ + ω₁²)`;
//! - band-limiting low-pass (2nd-order Butterworth, `Q₂ = 1/√2`):
//!   `H_l = ω₂² / (s² + ω₂s/Q₂ + ω₂²)`;
//! - acceleration–velocity transition (proportional to acceleration below
//!   `f₃`, to velocity above `f₄`):
//!   `H_t = (1 + s/ω₃) / (1 + s/(Q₄ω₄) + s²/ω₄²)` (numerator 1 when `f₃ = ∞`);
//! - upward step (about +6 dB per octave between `f₅` and `f₆`, proportional
//!   to jerk):
//!   `H_s = (s² + ω₅s/Q₅ + ω₅²) / (s² + ω₆s/Q₆ + ω₆²)`, which tends to 1 at
//!   high frequency and to `(f₅/f₆)²` at low frequency (`H_s = 1` when
//!   `f₅ = f₆ = ∞`).
//!
//! `W(s) = H_h H_l H_t H_s`. The parameters (Annex A, Table A.1):
//!
//! | | f₁ Hz | f₂ Hz | f₃ Hz | f₄ Hz | Q₄ | f₅ Hz | Q₅ | f₆ Hz | Q₆ |
//! |---|---|---|---|---|---|---|---|---|---|
//! | Wk | 0.4 | 100 | 12.5 | 12.5 | 0.63 | 2.37 | 0.91 | 3.35 | 0.91 |
//! | Wd | 0.4 | 100 | 2.0 | 2.0 | 0.63 | ∞ | — | ∞ | — |
//! | Wf | 0.08 | 0.63 | ∞ | 0.25 | 0.86 | 0.0625 | 0.80 | 0.1 | 0.80 |
//!
//! The one-third-octave weighting factors the standard tabulates for Wk, Wd
//! and Wf are `|W(f)|` at the nominal band centres; the tests check this
//! module against them.
//!
//! # Digital realisation
//!
//! [`WeightingFilter`] transforms each factor to a biquad by the bilinear
//! transform with pre-warping ([`crate::dsp::biquad`]) and runs the four in
//! cascade, state in a fixed array, no allocation per sample. With each
//! factor pre-warped at its own corner ([`Prewarp::Corners`], the usual
//! choice) the frequency compression of the bilinear transform leaves the
//! velocity-proportional slope of Wk and Wd about 1.4 % low at 80 Hz when
//! sampled at 1 kHz. The default, [`Prewarp::Minimax`], keeps the high-pass
//! and the step at their corners and chooses the pre-warp frequencies of the
//! low-pass and of the transition factor jointly (a grid search with
//! refinement) to minimise, over the accuracy band
//! `[f_lo, min(f_hi, f_s/12.5)]` of the weighting's frequency range
//! `[f_lo, f_hi]`, the larger of the relative magnitude error
//! `| |H_d(f)| / |W(f)| − 1 |` and the phase error `|arg(H_d/W)|` divided by
//! 5 rad (so 1 % of magnitude weighs as much as 2.9° of phase; minimising
//! the magnitude alone buys 0.1 % with phase errors of up to 20°). At 1 kHz
//! this leaves about 0.5 % and 1.5° for Wk and Wd over 0.5–80 Hz;
//! [`WeightingFilter::max_magnitude_error`] and
//! [`WeightingFilter::max_phase_error_deg`] report the figures for the
//! filter at hand.

use num_complex::Complex64;
use serde::Serialize;

use std::f64::consts::{FRAC_1_SQRT_2, TAU};

use super::error::{ComfortError, check_finite, check_psd, check_sample_rate};
use crate::dsp::biquad::{AnalogSection, Biquad, bilinear_constant, prewarp_for_constant};

/// One of the ISO 2631-1 principal frequency weightings.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
pub enum Weighting {
    /// Vertical (z) acceleration, seated, standing, recumbent: health, comfort, perception.
    Wk,
    /// Horizontal (x, y) acceleration: health, comfort, perception.
    Wd,
    /// Vertical acceleration: motion sickness.
    Wf,
}

/// The upward-step factor `H_s` of a weighting.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UpwardStep {
    /// Lower corner f₅, Hz.
    pub f5_hz: f64,
    /// Q₅.
    pub q5: f64,
    /// Upper corner f₆, Hz.
    pub f6_hz: f64,
    /// Q₆.
    pub q6: f64,
}

/// The Annex A parameters of one weighting.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WeightingParams {
    /// High-pass corner f₁, Hz.
    pub f1_hz: f64,
    /// High-pass Q₁ (1/√2).
    pub q1: f64,
    /// Low-pass corner f₂, Hz.
    pub f2_hz: f64,
    /// Low-pass Q₂ (1/√2).
    pub q2: f64,
    /// Transition numerator corner f₃, Hz; `None` for ∞.
    pub f3_hz: Option<f64>,
    /// Transition denominator corner f₄, Hz.
    pub f4_hz: f64,
    /// Transition Q₄.
    pub q4: f64,
    /// Upward step; `None` for f₅ = f₆ = ∞.
    pub step: Option<UpwardStep>,
}

/// Index of the band-limiting high-pass in [`WeightingParams::sections`].
pub const HIGH_PASS: usize = 0;
/// Index of the band-limiting low-pass.
pub const LOW_PASS: usize = 1;
/// Index of the acceleration–velocity transition.
pub const TRANSITION: usize = 2;
/// Index of the upward step (the identity for Wd).
pub const UPWARD_STEP: usize = 3;

impl WeightingParams {
    /// The four factors `[H_h, H_l, H_t, H_s]` as analogue sections (see the
    /// [module docs](self); an absent upward step is the identity).
    pub fn sections(&self) -> [AnalogSection; 4] {
        let w1 = TAU * self.f1_hz;
        let w2 = TAU * self.f2_hz;
        let w4 = TAU * self.f4_hz;
        let high_pass = AnalogSection {
            num: [1.0, 0.0, 0.0],
            den: [1.0, w1 / self.q1, w1 * w1],
        };
        let low_pass = AnalogSection {
            num: [0.0, 0.0, w2 * w2],
            den: [1.0, w2 / self.q2, w2 * w2],
        };
        let transition = AnalogSection {
            num: match self.f3_hz {
                Some(f3) => [0.0, 1.0 / (TAU * f3), 1.0],
                None => [0.0, 0.0, 1.0],
            },
            den: [1.0 / (w4 * w4), 1.0 / (self.q4 * w4), 1.0],
        };
        let step = match self.step {
            Some(s) => {
                let w5 = TAU * s.f5_hz;
                let w6 = TAU * s.f6_hz;
                AnalogSection {
                    num: [1.0, w5 / s.q5, w5 * w5],
                    den: [1.0, w6 / s.q6, w6 * w6],
                }
            }
            None => AnalogSection::IDENTITY,
        };
        [high_pass, low_pass, transition, step]
    }

    /// `W(i2πf)`, the product of the four factors.
    pub fn response(&self, f_hz: f64) -> Complex64 {
        let mut w = Complex64::new(1.0, 0.0);
        for s in &self.sections() {
            w *= s.response(f_hz);
        }
        w
    }

    /// The corner at which [`Prewarp::Corners`] pre-warps each factor:
    /// f₁, f₂, f₄, f₆ (none for an absent step).
    pub fn corners_hz(&self) -> [Option<f64>; 4] {
        [
            Some(self.f1_hz),
            Some(self.f2_hz),
            Some(self.f4_hz),
            self.step.map(|s| s.f6_hz),
        ]
    }
}

impl Weighting {
    /// The three weightings.
    pub const ALL: [Weighting; 3] = [Weighting::Wk, Weighting::Wd, Weighting::Wf];

    /// `Wk`, `Wd` or `Wf`.
    pub fn name(self) -> &'static str {
        match self {
            Weighting::Wk => "Wk",
            Weighting::Wd => "Wd",
            Weighting::Wf => "Wf",
        }
    }

    /// What the weighting is for.
    pub fn description(self) -> &'static str {
        match self {
            Weighting::Wk => "vertical (z) acceleration: health, comfort, perception",
            Weighting::Wd => "horizontal (x, y) acceleration: health, comfort, perception",
            Weighting::Wf => "vertical acceleration: motion sickness",
        }
    }

    /// The Annex A parameters (see the table in the [module docs](self)).
    pub fn params(self) -> WeightingParams {
        match self {
            Weighting::Wk => WeightingParams {
                f1_hz: 0.4,
                q1: FRAC_1_SQRT_2,
                f2_hz: 100.0,
                q2: FRAC_1_SQRT_2,
                f3_hz: Some(12.5),
                f4_hz: 12.5,
                q4: 0.63,
                step: Some(UpwardStep {
                    f5_hz: 2.37,
                    q5: 0.91,
                    f6_hz: 3.35,
                    q6: 0.91,
                }),
            },
            Weighting::Wd => WeightingParams {
                f1_hz: 0.4,
                q1: FRAC_1_SQRT_2,
                f2_hz: 100.0,
                q2: FRAC_1_SQRT_2,
                f3_hz: Some(2.0),
                f4_hz: 2.0,
                q4: 0.63,
                step: None,
            },
            Weighting::Wf => WeightingParams {
                f1_hz: 0.08,
                q1: FRAC_1_SQRT_2,
                f2_hz: 0.63,
                q2: FRAC_1_SQRT_2,
                f3_hz: None,
                f4_hz: 0.25,
                q4: 0.86,
                step: Some(UpwardStep {
                    f5_hz: 0.0625,
                    q5: 0.80,
                    f6_hz: 0.1,
                    q6: 0.80,
                }),
            },
        }
    }

    /// The frequency range the standard applies the weighting over, Hz:
    /// 0.5–80 Hz for Wk and Wd (health, comfort, perception; clause 1),
    /// 0.1–0.5 Hz for Wf (motion sickness).
    pub fn band_hz(self) -> (f64, f64) {
        match self {
            Weighting::Wk | Weighting::Wd => (0.5, 80.0),
            Weighting::Wf => (0.1, 0.5),
        }
    }

    /// Smallest sample rate a [`WeightingFilter`] accepts, Hz:
    /// `max(2.5 f_hi, 25 f_lo)` for the band `[f_lo, f_hi]`, so that the band
    /// lies below 0.4 f_s and the accuracy band `[f_lo, f_s/12.5]` spans at
    /// least an octave (200 Hz for Wk and Wd, 2.5 Hz for Wf).
    pub fn min_sample_rate_hz(self) -> f64 {
        let (lo, hi) = self.band_hz();
        (2.5 * hi).max(25.0 * lo)
    }

    /// The exact analogue response `W(i2πf)` (dimensionless).
    pub fn response(self, f_hz: f64) -> Complex64 {
        self.params().response(f_hz)
    }

    /// `|W(f)|`, the weighting factor.
    pub fn magnitude(self, f_hz: f64) -> f64 {
        self.response(f_hz).norm()
    }
}

/// How the pre-warp frequency of each factor is chosen.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum Prewarp {
    /// Each factor at its own corner: f₁, f₂, f₄, f₆ (each clamped to 0.45 f_s).
    Corners,
    /// High-pass and step at their corners; low-pass and transition jointly
    /// to minimise the largest magnitude or (weighted) phase error over the
    /// accuracy band (see the [module docs](self)).
    #[default]
    Minimax,
}

/// Largest pre-warp frequency used, as a fraction of the sample rate.
const MAX_PREWARP_FRACTION: f64 = 0.45;

/// The accuracy band is `[f_lo, min(f_hi, f_s / ACCURACY_FS_RATIO)]`.
pub const ACCURACY_FS_RATIO: f64 = 12.5;

/// Frequencies on which the minimax objective is evaluated.
const OBJECTIVE_POINTS: usize = 120;

/// Phase error (rad) that counts as much as a relative magnitude error of 1.
const PHASE_WEIGHT_RAD: f64 = 5.0;

/// A digital ISO 2631-1 weighting filter for one sample rate, with its state.
///
/// Designing one ([`WeightingFilter::new`]) runs the minimax search of the
/// [module docs](self), some 2,000 evaluations of the cascade (tens of
/// milliseconds): a caller that weights many records designs once and
/// clones the design (or [`WeightingFilter::reset`]s it) per record, or
/// holds a [`Designs`] when the sample rates vary.
///
/// ```
/// use trackride::comfort::{Weighting, WeightingFilter};
/// let mut wk = WeightingFilter::new(Weighting::Wk, 1000.0).unwrap();
/// let y = wk.process(1.0); // one sample in, one weighted sample out
/// assert!(y.is_finite());
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct WeightingFilter {
    weighting: Weighting,
    prewarp: Prewarp,
    fs_hz: f64,
    sections: [Biquad; 4],
    prewarp_hz: [Option<f64>; 4],
    accuracy_band_hz: (f64, f64),
    accuracy: Accuracy,
}

impl WeightingFilter {
    /// The filter for `weighting` at `fs_hz`, pre-warped by [`Prewarp::Minimax`].
    ///
    /// # Errors
    /// [`ComfortError::BadSampleRate`] unless `fs_hz` is finite and at least
    /// [`Weighting::min_sample_rate_hz`].
    pub fn new(weighting: Weighting, fs_hz: f64) -> Result<Self, ComfortError> {
        Self::with_prewarp(weighting, fs_hz, Prewarp::Minimax)
    }

    /// The filter for `weighting` at `fs_hz` with the given pre-warping.
    ///
    /// # Errors
    /// As [`WeightingFilter::new`].
    pub fn with_prewarp(
        weighting: Weighting,
        fs_hz: f64,
        prewarp: Prewarp,
    ) -> Result<Self, ComfortError> {
        check_sample_rate(fs_hz)?;
        let min = weighting.min_sample_rate_hz();
        if fs_hz < min {
            return Err(ComfortError::BadSampleRate {
                fs_hz,
                reason: format!(
                    "{} needs at least {min} Hz (2.5 × the top of its {}–{} Hz band)",
                    weighting.name(),
                    weighting.band_hz().0,
                    weighting.band_hz().1
                ),
            });
        }
        Ok(Self::design(weighting, fs_hz, prewarp))
    }

    /// The design of [`WeightingFilter::with_prewarp`], arguments checked.
    fn design(weighting: Weighting, fs_hz: f64, prewarp: Prewarp) -> Self {
        let params = weighting.params();
        let analog = params.sections();
        let (lo, hi) = weighting.band_hz();
        let band = (lo, hi.min(fs_hz / ACCURACY_FS_RATIO));
        let objective = Objective::new(&analog, fs_hz, band);
        let max_prewarp = MAX_PREWARP_FRACTION * fs_hz;
        let mut prewarp_hz = params.corners_hz();
        for p in prewarp_hz.iter_mut().flatten() {
            *p = p.min(max_prewarp);
        }
        let mut accuracy = objective.accuracy(&analog, &prewarp_hz);
        if prewarp == Prewarp::Minimax {
            let (best, acc) = objective.minimize(&analog, prewarp_hz, max_prewarp);
            if acc.cost() < accuracy.cost() {
                prewarp_hz = best;
                accuracy = acc;
            }
        }
        let mut sections = [Biquad::new([1.0, 0.0, 0.0], [0.0, 0.0]); 4];
        for k in 0..4 {
            sections[k] = analog[k].bilinear(fs_hz, prewarp_hz[k]);
        }
        Self {
            weighting,
            prewarp,
            fs_hz,
            sections,
            prewarp_hz,
            accuracy_band_hz: band,
            accuracy,
        }
    }

    /// The weighting realised.
    pub fn weighting(&self) -> Weighting {
        self.weighting
    }

    /// How the pre-warp frequencies were chosen.
    pub fn prewarp(&self) -> Prewarp {
        self.prewarp
    }

    /// Sample rate, Hz.
    pub fn fs_hz(&self) -> f64 {
        self.fs_hz
    }

    /// Pre-warp frequency of each factor `[H_h, H_l, H_t, H_s]`, Hz
    /// (`None`: the plain transform, or no factor).
    pub fn prewarp_hz(&self) -> [Option<f64>; 4] {
        self.prewarp_hz
    }

    /// `[f_lo, min(f_hi, f_s/12.5)]`, Hz: where the accuracy figures apply.
    pub fn accuracy_band_hz(&self) -> (f64, f64) {
        self.accuracy_band_hz
    }

    /// Largest `| |H_d(f)| / |W(f)| − 1 |` over the accuracy band, sampled at
    /// 120 log-spaced frequencies.
    pub fn max_magnitude_error(&self) -> f64 {
        self.accuracy.magnitude
    }

    /// Largest `|arg(H_d(f)/W(f))|` over the accuracy band, degrees.
    pub fn max_phase_error_deg(&self) -> f64 {
        self.accuracy.phase_rad.to_degrees()
    }

    /// One weighted sample for input sample `x` (m/s² in, m/s² out).
    #[inline]
    pub fn process(&mut self, x: f64) -> f64 {
        let mut y = x;
        for s in &mut self.sections {
            y = s.process(y);
        }
        y
    }

    /// Weights `input` into `output` (equal lengths), continuing from the
    /// current state.
    ///
    /// # Errors
    /// [`ComfortError::LengthMismatch`] if the lengths differ.
    pub fn process_slice(&mut self, input: &[f64], output: &mut [f64]) -> Result<(), ComfortError> {
        if input.len() != output.len() {
            return Err(ComfortError::LengthMismatch {
                what: "filter input and output",
                a: input.len(),
                b: output.len(),
            });
        }
        for (y, &x) in output.iter_mut().zip(input) {
            *y = self.process(x);
        }
        Ok(())
    }

    /// Puts the filter at rest (zero state).
    pub fn reset(&mut self) {
        for s in &mut self.sections {
            s.reset();
        }
    }

    /// The digital frequency response `H_d(e^{i2πf/f_s})`.
    pub fn response(&self, f_hz: f64) -> Complex64 {
        let mut h = Complex64::new(1.0, 0.0);
        for s in &self.sections {
            h *= s.response(f_hz, self.fs_hz);
        }
        h
    }
}

/// Weighting filters designed once and lent out at rest, held by a caller
/// that weights many records whose sample rates may differ (a report, a
/// sweep): each design is made on the first request for its weighting,
/// pre-warping and sample rate, and later requests return the same design.
///
/// ```
/// use trackride::comfort::{Designs, Weighting};
/// let mut designs = Designs::new();
/// let wk = designs.filter(Weighting::Wk, 1000.0).unwrap().clone();
/// assert_eq!(designs.filter(Weighting::Wk, 1000.0).unwrap(), &wk);
/// assert_eq!(designs.len(), 1);
/// ```
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Designs {
    filters: Vec<WeightingFilter>,
}

impl Designs {
    /// No designs yet.
    pub fn new() -> Self {
        Self::default()
    }

    /// The [`Prewarp::Minimax`] filter for `weighting` at `fs_hz`, at rest:
    /// designed on the first request, the same design after.
    ///
    /// # Errors
    /// As [`WeightingFilter::new`].
    pub fn filter(
        &mut self,
        weighting: Weighting,
        fs_hz: f64,
    ) -> Result<&WeightingFilter, ComfortError> {
        self.with_prewarp(weighting, fs_hz, Prewarp::Minimax)
    }

    /// The filter for `weighting` at `fs_hz` with the given pre-warping, at
    /// rest: designed on the first request, the same design after.
    ///
    /// # Errors
    /// As [`WeightingFilter::with_prewarp`].
    pub fn with_prewarp(
        &mut self,
        weighting: Weighting,
        fs_hz: f64,
        prewarp: Prewarp,
    ) -> Result<&WeightingFilter, ComfortError> {
        let found = self.filters.iter().position(|f| {
            f.weighting == weighting && f.prewarp == prewarp && f.fs_hz.to_bits() == fs_hz.to_bits()
        });
        let i = match found {
            Some(i) => i,
            None => {
                let filter = WeightingFilter::with_prewarp(weighting, fs_hz, prewarp)?;
                self.filters.push(filter);
                self.filters.len() - 1
            }
        };
        Ok(&self.filters[i])
    }

    /// Designs made so far.
    pub fn len(&self) -> usize {
        self.filters.len()
    }

    /// No design made yet.
    pub fn is_empty(&self) -> bool {
        self.filters.is_empty()
    }
}

/// `signal` weighted by `weighting`, the filter starting at rest (designed
/// for this call; see [`WeightingFilter`] on reusing a design).
///
/// # Errors
/// As [`WeightingFilter::new`]; [`ComfortError::NonFinite`] at the first
/// non-finite sample.
pub fn weight(signal: &[f64], fs_hz: f64, weighting: Weighting) -> Result<Vec<f64>, ComfortError> {
    let mut filter = WeightingFilter::new(weighting, fs_hz)?;
    check_finite(signal)?;
    let mut out = vec![0.0; signal.len()];
    filter.process_slice(signal, &mut out)?;
    Ok(out)
}

/// The frequency-weighted RMS from a one-sided PSD `G(f_k)` on bins spaced
/// `df_hz` apart: `a_w = √(Σ_k |W(f_k)|² G(f_k) Δf)` (ISO 2631-1 Eq. 1 in the
/// frequency domain), in the PSD's amplitude unit.
///
/// # Errors
/// [`ComfortError::LengthMismatch`] if `freq_hz` and `density` differ in
/// length; [`ComfortError::NonFinite`] for a non-finite density;
/// [`ComfortError::BadParameter`] unless `df_hz` is finite and positive.
pub fn weighted_rms_from_psd(
    freq_hz: &[f64],
    density: &[f64],
    df_hz: f64,
    weighting: Weighting,
) -> Result<f64, ComfortError> {
    check_psd(freq_hz, density, df_hz)?;
    let params = weighting.params();
    let mut sum = 0.0;
    for k in 0..density.len() {
        sum += params.response(freq_hz[k]).norm_sqr() * density[k];
    }
    Ok((sum * df_hz).sqrt())
}

/// Largest magnitude and phase errors of a digital cascade against `W`.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Accuracy {
    /// `max | |H_d/W| − 1 |`.
    magnitude: f64,
    /// `max |arg(H_d/W)|`, rad.
    phase_rad: f64,
}

impl Accuracy {
    /// What the minimax search minimises.
    fn cost(&self) -> f64 {
        self.magnitude.max(self.phase_rad / PHASE_WEIGHT_RAD)
    }
}

/// The minimax objective: the accuracy of the digital cascade over a fixed
/// set of frequencies.
struct Objective {
    fs_hz: f64,
    freq_hz: Vec<f64>,
    analog: Vec<Complex64>,
}

impl Objective {
    fn new(analog: &[AnalogSection; 4], fs_hz: f64, band: (f64, f64)) -> Self {
        let (lo, hi) = band;
        let mut freq_hz = Vec::with_capacity(OBJECTIVE_POINTS);
        for i in 0..OBJECTIVE_POINTS {
            freq_hz.push(lo * (hi / lo).powf(i as f64 / (OBJECTIVE_POINTS - 1) as f64));
        }
        let mut w_f = Vec::with_capacity(OBJECTIVE_POINTS);
        for &f in &freq_hz {
            let mut w = Complex64::new(1.0, 0.0);
            for s in analog {
                w *= s.response(f);
            }
            w_f.push(w);
        }
        Self {
            fs_hz,
            freq_hz,
            analog: w_f,
        }
    }

    /// The accuracy of the cascade with the given pre-warp frequencies.
    fn accuracy(&self, analog: &[AnalogSection; 4], prewarp_hz: &[Option<f64>; 4]) -> Accuracy {
        let mut constants = [0.0; 4];
        for k in 0..4 {
            constants[k] = bilinear_constant(self.fs_hz, prewarp_hz[k]);
        }
        self.accuracy_for_constants(analog, &constants)
    }

    /// The accuracy of the cascade with the given bilinear constants.
    fn accuracy_for_constants(
        &self,
        analog: &[AnalogSection; 4],
        constants: &[f64; 4],
    ) -> Accuracy {
        let mut digital = [Biquad::new([1.0, 0.0, 0.0], [0.0, 0.0]); 4];
        for k in 0..4 {
            digital[k] = analog[k].bilinear_with_constant(constants[k]);
        }
        let mut acc = Accuracy {
            magnitude: 0.0,
            phase_rad: 0.0,
        };
        for (i, &f) in self.freq_hz.iter().enumerate() {
            let mut h = Complex64::new(1.0, 0.0);
            for d in &digital {
                h *= d.response(f, self.fs_hz);
            }
            let ratio = h / self.analog[i];
            acc.magnitude = acc.magnitude.max((ratio.norm() - 1.0).abs());
            acc.phase_rad = acc.phase_rad.max(ratio.arg().abs());
        }
        acc
    }

    /// Joint search over the low-pass and transition pre-warp frequencies,
    /// each from `max_prewarp_hz` down to none. It searches the bilinear
    /// constants `c` rather than the frequencies, uniformly on
    /// `[c(max_prewarp_hz), 2 f_s]` (every pre-warp frequency well below f_s
    /// gives nearly `c = 2 f_s`, so a frequency grid would spend most of its
    /// points on one plateau): a grid of 24 × 24, then, from each of the four
    /// best grid points more than two steps apart, five refinements of
    /// 9 × 9 with the step divided by three each time. The other factors
    /// keep `start`.
    fn minimize(
        &self,
        analog: &[AnalogSection; 4],
        start: [Option<f64>; 4],
        max_prewarp_hz: f64,
    ) -> ([Option<f64>; 4], Accuracy) {
        const N: usize = 24;
        const STARTS: usize = 4;
        let (lo, hi) = (
            bilinear_constant(self.fs_hz, Some(max_prewarp_hz)),
            2.0 * self.fs_hz,
        );
        let eval = |cl: f64, ct: f64| {
            let mut constants = [0.0; 4];
            for k in 0..4 {
                constants[k] = bilinear_constant(self.fs_hz, start[k]);
            }
            constants[LOW_PASS] = cl;
            constants[TRANSITION] = ct;
            self.accuracy_for_constants(analog, &constants)
        };
        let grid_step = (hi - lo) / (N - 1) as f64;
        let mut coarse = Vec::with_capacity(N * N);
        for i in 0..N {
            for j in 0..N {
                let (cl, ct) = (lo + grid_step * i as f64, lo + grid_step * j as f64);
                coarse.push((eval(cl, ct).cost(), cl, ct));
            }
        }
        coarse.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut starts: Vec<(f64, f64)> = Vec::with_capacity(STARTS);
        for &(_, cl, ct) in &coarse {
            let far = |&(l, t): &(f64, f64)| {
                (cl - l).abs() > 2.5 * grid_step || (ct - t).abs() > 2.5 * grid_step
            };
            if starts.iter().all(far) {
                starts.push((cl, ct));
                if starts.len() == STARTS {
                    break;
                }
            }
        }
        let mut best: Option<(Accuracy, f64, f64)> = None;
        for &(cl0, ct0) in &starts {
            let (mut acc, mut cl, mut ct) = (eval(cl0, ct0), cl0, ct0);
            let mut step = grid_step;
            for _ in 0..5 {
                step /= 3.0;
                let (bl, bt) = (cl, ct);
                for i in -4i32..=4 {
                    for j in -4i32..=4 {
                        let l = (bl + step * i as f64).clamp(lo, hi);
                        let t = (bt + step * j as f64).clamp(lo, hi);
                        let e = eval(l, t);
                        if e.cost() < acc.cost() {
                            (acc, cl, ct) = (e, l, t);
                        }
                    }
                }
            }
            if best.is_none_or(|(b, _, _)| acc.cost() < b.cost()) {
                best = Some((acc, cl, ct));
            }
        }
        let (acc, cl, ct) = best.expect("the grid is not empty");
        let mut p = start;
        p[LOW_PASS] = prewarp_for_constant(self.fs_hz, cl);
        p[TRANSITION] = prewarp_for_constant(self.fs_hz, ct);
        (p, acc)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_reused_design_starts_at_rest_and_equals_a_fresh_one() {
        let fs = 1234.5;
        let fresh = WeightingFilter::design(Weighting::Wk, fs, Prewarp::Minimax);
        let mut designs = Designs::new();
        let mut first = designs.filter(Weighting::Wk, fs).unwrap().clone();
        assert_eq!(first, fresh);
        for k in 0..500 {
            first.process((0.01 * k as f64).sin());
        }
        assert_ne!(first, fresh, "the filter has state");
        // A second request reuses the design: at rest, the same design.
        let second = designs.filter(Weighting::Wk, fs).unwrap().clone();
        assert_eq!(second, fresh);
        assert_eq!(designs.len(), 1, "designed once");
        // A used filter, reset, is the design again.
        first.reset();
        assert_eq!(first, fresh);
        let other = designs
            .with_prewarp(Weighting::Wk, fs, Prewarp::Corners)
            .unwrap();
        assert_ne!(
            other.prewarp_hz(),
            second.prewarp_hz(),
            "keyed by pre-warping too"
        );
        assert_eq!(
            designs.filter(Weighting::Wk, 1000.0).unwrap().fs_hz(),
            1000.0
        );
        assert_eq!(designs.len(), 3, "and by sample rate");
    }

    fn close(a: f64, b: f64, rel: f64) -> bool {
        (a - b).abs() <= rel * b.abs()
    }

    #[test]
    fn factors_have_the_analogue_limits() {
        let wk = Weighting::Wk.params().sections();
        // High-pass: 0 at DC, 1 far above f1; low-pass the other way round.
        assert!(wk[HIGH_PASS].response(1e-4).norm() < 1e-6);
        assert!(close(wk[HIGH_PASS].response(1e3).norm(), 1.0, 1e-6));
        assert!(close(wk[LOW_PASS].response(1e-3).norm(), 1.0, 1e-9));
        // Butterworth: 3 dB down at the corners.
        assert!(close(
            wk[HIGH_PASS].response(0.4).norm(),
            FRAC_1_SQRT_2,
            1e-12
        ));
        assert!(close(
            wk[LOW_PASS].response(100.0).norm(),
            FRAC_1_SQRT_2,
            1e-12
        ));
        // Upward step: (f5/f6)² at DC, 1 at high frequency.
        let step_dc = (2.37f64 / 3.35).powi(2);
        assert!(close(wk[UPWARD_STEP].response(1e-4).norm(), step_dc, 1e-6));
        assert!(close(wk[UPWARD_STEP].response(1e4).norm(), 1.0, 1e-6));
        // Wd has no step.
        assert_eq!(
            Weighting::Wd.params().sections()[UPWARD_STEP],
            AnalogSection::IDENTITY
        );
        // Wf: f3 = ∞, the transition is a pure second-order low-pass.
        let wf = Weighting::Wf.params().sections();
        assert_eq!(wf[TRANSITION].num, [0.0, 0.0, 1.0]);
    }

    #[test]
    fn velocity_range_of_wd_falls_as_f4_squared_over_f3_f() {
        // Between the transition (2 Hz) and the low-pass (100 Hz) Wd ≈ f4²/(f3 f) = 2/f.
        for f in [15.0, 20.0, 30.0] {
            let w = Weighting::Wd.magnitude(f);
            assert!(close(w, 2.0 / f, 0.02), "f = {f}: {w}");
        }
        // And Wk ≈ f4²/(f3 f) = 12.5/f above its transition, times the band limits.
        let w = Weighting::Wk.magnitude(40.0);
        assert!(close(w, 12.5 / 40.0, 0.02), "{w}");
    }

    #[test]
    fn digital_filter_matches_w_over_the_accuracy_band() {
        for weighting in Weighting::ALL {
            for fs in [
                weighting.min_sample_rate_hz(),
                500.0,
                1000.0,
                2048.0,
                5000.0,
            ] {
                let f = WeightingFilter::new(weighting, fs).unwrap();
                let (lo, hi) = f.accuracy_band_hz();
                let n = 400;
                let mut worst_mag: f64 = 0.0;
                let mut worst_phase: f64 = 0.0;
                for i in 0..n {
                    let fr = lo * (hi / lo).powf(i as f64 / (n - 1) as f64);
                    let ratio = f.response(fr) / weighting.response(fr);
                    worst_mag = worst_mag.max((ratio.norm() - 1.0).abs());
                    worst_phase = worst_phase.max(ratio.arg().abs().to_degrees());
                }
                let tol = if fs >= 1000.0 { 0.006 } else { 0.011 };
                assert!(
                    worst_mag <= tol,
                    "{} at {fs} Hz: magnitude error {worst_mag} over {lo}–{hi} Hz",
                    weighting.name()
                );
                // The optimiser's own estimates on its 120-point grid agree.
                assert!(f.max_magnitude_error() <= worst_mag + 1e-3);
                assert!(f.max_phase_error_deg() <= worst_phase + 0.1);
                assert!(
                    worst_phase < 3.0,
                    "{} at {fs} Hz: phase {worst_phase}°",
                    weighting.name()
                );
                for s in &f.sections {
                    assert!(s.is_stable(), "{} at {fs} Hz: {s:?}", weighting.name());
                }
            }
        }
    }

    #[test]
    fn corner_prewarping_is_worse_at_the_top_of_the_band() {
        // The conventional choice leaves about −1.4 % at 80 Hz at 1 kHz;
        // the minimax choice stays within 0.6 %.
        for weighting in [Weighting::Wk, Weighting::Wd] {
            let corners =
                WeightingFilter::with_prewarp(weighting, 1000.0, Prewarp::Corners).unwrap();
            let minimax = WeightingFilter::new(weighting, 1000.0).unwrap();
            let err =
                |f: &WeightingFilter| f.response(80.0).norm() / weighting.magnitude(80.0) - 1.0;
            assert!(
                err(&corners) < -0.012,
                "{}: {}",
                weighting.name(),
                err(&corners)
            );
            assert!(
                err(&minimax).abs() < 0.006,
                "{}: {}",
                weighting.name(),
                err(&minimax)
            );
            assert!(minimax.max_magnitude_error() < corners.max_magnitude_error());
            assert_eq!(corners.prewarp_hz()[LOW_PASS], Some(100.0));
            assert_eq!(corners.prewarp_hz()[HIGH_PASS], Some(0.4));
        }
    }

    #[test]
    fn low_sample_rates_are_refused_with_the_minimum() {
        assert_eq!(Weighting::Wk.min_sample_rate_hz(), 200.0);
        assert_eq!(Weighting::Wf.min_sample_rate_hz(), 2.5);
        let e = WeightingFilter::new(Weighting::Wk, 199.0).unwrap_err();
        assert!(matches!(e, ComfortError::BadSampleRate { .. }));
        assert!(e.to_string().contains("at least 200 Hz"), "{e}");
        assert!(WeightingFilter::new(Weighting::Wk, 200.0).is_ok());
        for fs in [0.0, -1000.0, f64::NAN, f64::INFINITY] {
            assert!(matches!(
                WeightingFilter::new(Weighting::Wd, fs),
                Err(ComfortError::BadSampleRate { .. })
            ));
        }
    }

    #[test]
    fn weight_checks_its_input_and_keeps_the_state_across_slices() {
        assert!(matches!(
            weight(&[0.0, f64::NAN], 1000.0, Weighting::Wk),
            Err(ComfortError::NonFinite { index: 1, .. })
        ));
        let x: Vec<f64> = (0..3000).map(|i| (i as f64 * 0.05).sin()).collect();
        let whole = weight(&x, 1000.0, Weighting::Wk).unwrap();
        let mut f = WeightingFilter::new(Weighting::Wk, 1000.0).unwrap();
        let mut a = vec![0.0; 1000];
        let mut b = vec![0.0; 2000];
        f.process_slice(&x[..1000], &mut a).unwrap();
        f.process_slice(&x[1000..], &mut b).unwrap();
        a.extend_from_slice(&b);
        assert_eq!(a, whole);
        f.reset();
        assert_eq!(f.process(x[0]), whole[0]);
        assert!(matches!(
            f.process_slice(&x[..3], &mut [0.0; 2]),
            Err(ComfortError::LengthMismatch { a: 3, b: 2, .. })
        ));
    }

    #[test]
    fn psd_weighting_checks_its_input() {
        let f = [1.0, 2.0];
        assert!(matches!(
            weighted_rms_from_psd(&f, &[1.0], 1.0, Weighting::Wk),
            Err(ComfortError::LengthMismatch { .. })
        ));
        assert!(matches!(
            weighted_rms_from_psd(&f, &[1.0, 1.0], 0.0, Weighting::Wk),
            Err(ComfortError::BadParameter { .. })
        ));
        assert!(matches!(
            weighted_rms_from_psd(&f, &[1.0, f64::INFINITY], 1.0, Weighting::Wk),
            Err(ComfortError::NonFinite { index: 1, .. })
        ));
        // One bin of density G at f: a_w = |W(f)| √(G Δf).
        let a = weighted_rms_from_psd(&[5.0], &[2.0], 0.5, Weighting::Wk).unwrap();
        assert!(close(a, Weighting::Wk.magnitude(5.0), 1e-12));
    }
}
