//! One-sided FFT amplitude spectrum.
//!
//! For samples `x_0 … x_{n−1}` at `f_s` and window `w`, with
//! `X_k = Σ_i w_i x_i e^{−2πi·ik/n}` at `f_k = k·f_s/n`, `k = 0 … ⌊n/2⌋`:
//!
//! `A_k = c_k |X_k| / Σw`, with `c_k = 1` at DC and (for even `n`) Nyquist and
//! `c_k = 2` elsewhere (the negative-frequency twin folded in).
//!
//! So `x_i = A cos(2π f_k t_i + φ)` at a bin frequency `0 < f_k < f_s/2`
//! shows `A_k = A`: exactly with [`Window::Rectangular`], and with
//! [`Window::Hann`] too (for `k ≥ 2`, where the Hann leakage of the mirror
//! image `−f_k` does not reach bin `k`), the neighbours `k ± 1` then showing
//! `A/2`. A constant `c` shows `A_0 = |c|`, and `A(−1)^i` shows `A` at Nyquist
//! (a sampled Nyquist cosine shows `A|cos φ|`, its phase being unobservable).
//! Amplitudes are in the signal's units (peak, not RMS).

use super::error::{DspError, check_finite, check_sample_rate};
use super::fft::{RealDft, bin_frequencies, is_unpaired};
use super::window::{Window, WindowCoefficients};
use num_complex::Complex64;
use serde::Serialize;

/// The smallest signal an amplitude spectrum is taken of.
pub const MIN_SPECTRUM_LEN: usize = 2;

/// A one-sided amplitude spectrum.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Spectrum {
    /// Bin frequencies `f_k = k·f_s/n`, Hz, `k = 0 … ⌊n/2⌋`.
    pub freq_hz: Vec<f64>,
    /// Peak amplitude `A_k` in the signal's units.
    pub amplitude: Vec<f64>,
}

/// A reusable amplitude-spectrum transform for signals of one length, window and
/// sample rate: the FFT plan, the window and the scratch buffers are made once,
/// so [`SpectrumPlan::amplitude_into`] allocates nothing.
pub struct SpectrumPlan {
    window: WindowCoefficients,
    dft: RealDft,
    freq_hz: Vec<f64>,
    resolution_hz: f64,
    windowed: Vec<f64>,
    bins: Vec<Complex64>,
}

impl SpectrumPlan {
    /// Plans spectra of `n` samples at `fs_hz` with `window`.
    ///
    /// # Errors
    /// [`DspError::BadSampleRate`] unless `fs_hz` is finite and positive,
    /// [`DspError::TooShort`] if `n < MIN_SPECTRUM_LEN`.
    pub fn new(n: usize, fs_hz: f64, window: Window) -> Result<Self, DspError> {
        check_sample_rate(fs_hz)?;
        if n < MIN_SPECTRUM_LEN {
            return Err(DspError::TooShort {
                needed: MIN_SPECTRUM_LEN,
                got: n,
            });
        }
        let window = window.coefficients(n)?;
        let dft = RealDft::new(n);
        let n_bins = dft.n_bins();
        Ok(Self {
            window,
            dft,
            freq_hz: bin_frequencies(n, fs_hz),
            resolution_hz: fs_hz / n as f64,
            windowed: vec![0.0; n],
            bins: vec![Complex64::ZERO; n_bins],
        })
    }

    /// Signal length `n` the plan takes.
    pub fn len(&self) -> usize {
        self.windowed.len()
    }

    /// Always false (`n ≥ 2`).
    pub fn is_empty(&self) -> bool {
        self.windowed.is_empty()
    }

    /// Number of bins `⌊n/2⌋ + 1`.
    pub fn n_bins(&self) -> usize {
        self.bins.len()
    }

    /// Bin frequencies, Hz.
    pub fn freq_hz(&self) -> &[f64] {
        &self.freq_hz
    }

    /// Bin spacing `f_s / n`, Hz.
    pub fn resolution_hz(&self) -> f64 {
        self.resolution_hz
    }

    /// The window coefficients in use.
    pub fn window(&self) -> &WindowCoefficients {
        &self.window
    }

    /// Writes the amplitude spectrum of `x` into `amplitude` (see the
    /// [module docs](self) for the scaling).
    ///
    /// # Errors
    /// [`DspError::LengthMismatch`] if `x` is not `n` samples long (`a` = `n`)
    /// or `amplitude` is not `⌊n/2⌋ + 1` long (`a` = bins), and
    /// [`DspError::NonFinite`] at the first NaN or infinite sample.
    pub fn amplitude_into(&mut self, x: &[f64], amplitude: &mut [f64]) -> Result<(), DspError> {
        let n = self.windowed.len();
        if x.len() != n {
            return Err(DspError::LengthMismatch { a: n, b: x.len() });
        }
        if amplitude.len() != self.bins.len() {
            return Err(DspError::LengthMismatch {
                a: self.bins.len(),
                b: amplitude.len(),
            });
        }
        check_finite(x, "x")?;
        self.window.apply(x, &mut self.windowed);
        self.dft.forward(&mut self.windowed, &mut self.bins);
        let inv_sum = 1.0 / self.window.sum();
        for k in 0..self.bins.len() {
            let fold = if is_unpaired(k, n) { 1.0 } else { 2.0 };
            amplitude[k] = fold * self.bins[k].norm() * inv_sum;
        }
        Ok(())
    }

    /// The amplitude spectrum of `x` as a new [`Spectrum`].
    ///
    /// # Errors
    /// As [`SpectrumPlan::amplitude_into`].
    pub fn amplitude(&mut self, x: &[f64]) -> Result<Spectrum, DspError> {
        let mut amplitude = vec![0.0; self.bins.len()];
        self.amplitude_into(x, &mut amplitude)?;
        Ok(Spectrum {
            freq_hz: self.freq_hz.clone(),
            amplitude,
        })
    }
}

/// One-sided amplitude spectrum of `x` sampled at `fs_hz` (see the [module docs](self)).
///
/// For many signals of one length, make a [`SpectrumPlan`] once instead.
///
/// # Errors
/// [`DspError::BadSampleRate`] unless `fs_hz` is finite and positive,
/// [`DspError::TooShort`] for fewer than [`MIN_SPECTRUM_LEN`] samples,
/// [`DspError::NonFinite`] at the first NaN or infinite sample.
pub fn amplitude_spectrum(x: &[f64], fs_hz: f64, window: Window) -> Result<Spectrum, DspError> {
    SpectrumPlan::new(x.len(), fs_hz, window)?.amplitude(x)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::TAU;

    fn cosine(n: usize, k: f64, a: f64, phase: f64) -> Vec<f64> {
        (0..n)
            .map(|i| a * (TAU * k * i as f64 / n as f64 + phase).cos())
            .collect()
    }

    #[test]
    fn rectangular_shows_a_bin_sine_exactly() {
        let (n, fs_hz, a) = (256, 512.0, 1.7);
        let x = cosine(n, 20.0, a, 0.3);
        let s = amplitude_spectrum(&x, fs_hz, Window::Rectangular).unwrap();
        assert_eq!(s.freq_hz.len(), n / 2 + 1);
        assert_eq!(s.freq_hz[20], 40.0);
        for (k, &amp) in s.amplitude.iter().enumerate() {
            let expected = if k == 20 { a } else { 0.0 };
            assert!((amp - expected).abs() < 1e-12, "bin {k}: {amp}");
        }
    }

    #[test]
    fn hann_shows_a_bin_sine_at_the_centre() {
        let (n, a) = (200, 0.8);
        let x = cosine(n, 31.0, a, -1.1);
        let s = amplitude_spectrum(&x, 100.0, Window::Hann).unwrap();
        assert!((s.amplitude[31] - a).abs() < 1e-12);
        assert!((s.amplitude[30] - a / 2.0).abs() < 1e-12);
        assert!((s.amplitude[32] - a / 2.0).abs() < 1e-12);
        for k in (0..30).chain(33..=n / 2) {
            assert!(s.amplitude[k] < 1e-12, "bin {k}: {}", s.amplitude[k]);
        }
    }

    #[test]
    fn dc_and_nyquist_are_not_doubled() {
        let n = 64;
        let x: Vec<f64> = (0..n)
            .map(|i| 0.5 + if i % 2 == 0 { 2.0 } else { -2.0 })
            .collect();
        for window in [Window::Rectangular, Window::Hann] {
            let s = amplitude_spectrum(&x, 1.0, window).unwrap();
            assert!((s.amplitude[0] - 0.5).abs() < 1e-12, "{window:?} DC");
            assert!(
                (s.amplitude[n / 2] - 2.0).abs() < 1e-12,
                "{window:?} Nyquist"
            );
            assert!((s.freq_hz[n / 2] - 0.5).abs() < 1e-15);
        }
    }

    #[test]
    fn odd_length_has_no_nyquist_bin() {
        let n = 101;
        let x = cosine(n, 50.0, 1.0, 0.0);
        let s = amplitude_spectrum(&x, 101.0, Window::Rectangular).unwrap();
        assert_eq!(s.amplitude.len(), 51);
        // Bin 50 (49.5 Hz < Nyquist 50.5 Hz) is a paired bin: doubled, shows A.
        assert!((s.amplitude[50] - 1.0).abs() < 1e-12);
    }

    #[test]
    fn plan_is_reused_and_checks_lengths() {
        let mut plan = SpectrumPlan::new(32, 8.0, Window::Hann).unwrap();
        assert_eq!((plan.len(), plan.n_bins()), (32, 17));
        assert!(!plan.is_empty());
        assert_eq!(plan.resolution_hz(), 0.25);
        assert_eq!(plan.freq_hz()[16], 4.0);
        assert_eq!(plan.window().sum(), 16.0);
        let mut out = vec![0.0; 17];
        plan.amplitude_into(&cosine(32, 4.0, 3.0, 0.0), &mut out)
            .unwrap();
        assert!((out[4] - 3.0).abs() < 1e-12);
        plan.amplitude_into(&cosine(32, 9.0, 1.0, 0.0), &mut out)
            .unwrap();
        assert!(out[4].abs() < 1e-12 && (out[9] - 1.0).abs() < 1e-12);
        assert_eq!(
            plan.amplitude_into(&[0.0; 31], &mut out),
            Err(DspError::LengthMismatch { a: 32, b: 31 })
        );
        assert_eq!(
            plan.amplitude_into(&[0.0; 32], &mut [0.0; 16]),
            Err(DspError::LengthMismatch { a: 17, b: 16 })
        );
    }

    #[test]
    fn spectrum_errors() {
        assert_eq!(
            amplitude_spectrum(&[1.0], 1.0, Window::Rectangular),
            Err(DspError::TooShort { needed: 2, got: 1 })
        );
        assert!(matches!(
            amplitude_spectrum(&[1.0, 2.0], 0.0, Window::Hann),
            Err(DspError::BadSampleRate { .. })
        ));
        assert_eq!(
            amplitude_spectrum(&[1.0, f64::NAN, 0.0], 1.0, Window::Hann),
            Err(DspError::NonFinite {
                signal: "x",
                index: 1
            })
        );
    }
}
