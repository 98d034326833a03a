//! Signal processing for response channels: time-domain statistics and
//! detrending ([`stats`](mod@stats)), data windows ([`window`]), the FFT amplitude
//! spectrum ([`spectrum`]), Welch estimates of power and cross-spectral
//! density, coherence and H1 frequency response ([`welch`]), FFT
//! cross-correlation ([`correlation`]), analogue second-order sections and
//! their bilinear-transform biquads ([`biquad`]), the zero-phase Butterworth
//! band-pass ([`filter`]) and linear-interpolation resampling ([`resample`]).
//!
//! Conventions: samples are `f64` in SI units, uniformly spaced at the sample
//! rate `fs_hz` (Hz); spectra are one-sided over `0 … f_s/2`; densities are in
//! units²/Hz. Every function checks its input (length, finiteness, sample
//! rate, segmentation) and returns a [`DspError`] instead of a NaN-laden result.
//!
//! The FFT is `realfft`/`rustfft`, used in the `fft` module only (crate-private;
//! the random road generator of [`crate::terrain`] uses its inverse too); the
//! API's complex numbers are `num_complex::Complex64`, the ecosystem's type
//! (the same type the FFT crate uses, so no conversion is needed).

pub mod biquad;
pub mod correlation;
mod error;
pub(crate) mod fft;
pub mod filter;
pub mod resample;
pub mod spectrum;
pub mod stats;
pub mod welch;
pub mod window;

pub use correlation::{CorrelationPeak, CrossCorrelation, cross_correlation};
pub use error::DspError;
pub use filter::BandPass;
pub use resample::{irregular_step, resample_linear};
pub use spectrum::{Spectrum, SpectrumPlan, amplitude_spectrum};
pub use stats::{Detrend, SignalStats, StatsAccumulator, detrend_linear, detrend_mean, stats};
pub use welch::{
    Coherence, CrossSpectra, Csd, Frf, Psd, Segmentation, WelchAccumulator, WelchConfig, coherence,
    cross_spectra, csd, h1, psd,
};
pub use window::{Window, WindowCoefficients};
