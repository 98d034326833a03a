//! Zero-phase Butterworth band-pass: a second-order high-pass and a
//! second-order low-pass section, run forward and then backward.
//!
//! The analogue sections are `H_hp(s) = s² / (s² + √2 ω_l s + ω_l²)` and
//! `H_lp(s) = ω_h² / (s² + √2 ω_h s + ω_h²)` (Butterworth, `Q = 1/√2`,
//! `ω = 2π f`), made digital by the bilinear transform pre-warped at their
//! own corner ([`super::biquad`]), so each one-way section is
//! exactly 3 dB down at its corner. Running the cascade forward and then
//! backward over the record squares the magnitude and cancels the phase:
//!
//! `G(f) = |H_hp(f) H_lp(f)|²`, phase 0 at every frequency,
//!
//! so the pass is 6 dB down (G = ½, less the other section's small
//! attenuation) at each corner and rolls off at 80 dB/decade beyond. Before
//! filtering, the record is extended at each end by its odd reflection
//! (`2x₀ − x_k`), three periods of the low corner long (at most the record
//! length minus one), which keeps the start-up transients out of the record.

use super::biquad::{AnalogSection, Biquad};
use super::error::{DspError, check_finite, check_len, check_sample_rate};
use std::f64::consts::{SQRT_2, TAU};

/// Highest corner accepted, as a fraction of the sample rate (below Nyquist
/// with room for the bilinear pre-warp).
pub const MAX_CORNER_FRACTION: f64 = 0.45;

/// The zero-phase band-pass of the [module docs](self).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BandPass {
    /// Low (high-pass) corner, Hz.
    pub low_hz: f64,
    /// High (low-pass) corner, Hz.
    pub high_hz: f64,
    /// Sample rate, Hz.
    pub fs_hz: f64,
    high_pass: Biquad,
    low_pass: Biquad,
}

impl BandPass {
    /// The band-pass with corners `low_hz < high_hz` at sample rate `fs_hz`.
    ///
    /// # Errors
    /// [`DspError::BadSampleRate`] for a bad sample rate; [`DspError::BadFilter`]
    /// unless `0 < low_hz < high_hz ≤ 0.45 f_s`.
    pub fn butterworth(low_hz: f64, high_hz: f64, fs_hz: f64) -> Result<Self, DspError> {
        check_sample_rate(fs_hz)?;
        let top = MAX_CORNER_FRACTION * fs_hz;
        if !(low_hz.is_finite() && high_hz.is_finite() && low_hz > 0.0 && low_hz < high_hz)
            || high_hz > top
        {
            return Err(DspError::BadFilter {
                reason: format!(
                    "band-pass corners {low_hz} Hz and {high_hz} Hz must satisfy 0 < low < high ≤ {top} Hz (0.45 × the {fs_hz} Hz sample rate)"
                ),
            });
        }
        let (wl, wh) = (TAU * low_hz, TAU * high_hz);
        let hp = AnalogSection {
            num: [1.0, 0.0, 0.0],
            den: [1.0, SQRT_2 * wl, wl * wl],
        };
        let lp = AnalogSection {
            num: [0.0, 0.0, wh * wh],
            den: [1.0, SQRT_2 * wh, wh * wh],
        };
        Ok(Self {
            low_hz,
            high_hz,
            fs_hz,
            high_pass: hp.bilinear(fs_hz, Some(low_hz)),
            low_pass: lp.bilinear(fs_hz, Some(high_hz)),
        })
    }

    /// Gain `G(f) = |H_hp H_lp|²` of the forward–backward pass at `f_hz` (dimensionless).
    pub fn gain(&self, f_hz: f64) -> f64 {
        let h =
            self.high_pass.response(f_hz, self.fs_hz) * self.low_pass.response(f_hz, self.fs_hz);
        h.norm_sqr()
    }

    /// Samples of padding at each end for a record of `n` samples.
    fn pad_len(&self, n: usize) -> usize {
        let three_periods = (3.0 * self.fs_hz / self.low_hz).ceil() as usize;
        three_periods.min(n.saturating_sub(1))
    }

    /// `x` filtered forward and backward (zero phase), same length.
    ///
    /// # Errors
    /// [`DspError::TooShort`] for fewer than 2 samples, [`DspError::NonFinite`]
    /// at the first non-finite sample.
    pub fn filtfilt(&self, x: &[f64]) -> Result<Vec<f64>, DspError> {
        check_len(x, 2)?;
        check_finite(x, "x")?;
        let n = x.len();
        let p = self.pad_len(n);
        let mut ext = Vec::with_capacity(n + 2 * p);
        for k in (1..=p).rev() {
            ext.push(2.0 * x[0] - x[k]);
        }
        ext.extend_from_slice(x);
        for k in 1..=p {
            ext.push(2.0 * x[n - 1] - x[n - 1 - k]);
        }
        self.run(&mut ext);
        ext.reverse();
        self.run(&mut ext);
        ext.reverse();
        Ok(ext[p..p + n].to_vec())
    }

    /// One forward pass of both sections from rest, in place.
    fn run(&self, x: &mut [f64]) {
        let (mut hp, mut lp) = (self.high_pass, self.low_pass);
        hp.reset();
        lp.reset();
        for v in x.iter_mut() {
            *v = lp.process(hp.process(*v));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dsp::cross_correlation;

    #[test]
    fn corners_and_pass_band_gain() {
        let bp = BandPass::butterworth(0.5, 20.0, 1000.0).unwrap();
        // The analogue Butterworth pair, squared: G = 1 / ((1 + (f_l/f)⁴)(1 + (f/f_h)⁴)).
        for f in [0.7f64, 1.5, 3.162, 8.0, 15.0] {
            let want = 1.0 / ((1.0 + (0.5 / f).powi(4)) * (1.0 + (f / 20.0).powi(4)));
            assert!(
                (bp.gain(f) - want).abs() < 2e-3,
                "{f} Hz: {} vs {want}",
                bp.gain(f)
            );
        }
        // Geometric centre: flat within 0.2 %.
        let fc = (0.5f64 * 20.0).sqrt();
        assert!((bp.gain(fc) - 1.0).abs() < 2e-3, "{}", bp.gain(fc));
        // About 6 dB down at each corner.
        for f in [0.5, 20.0] {
            assert!((bp.gain(f) - 0.5).abs() < 0.01, "{f} Hz: {}", bp.gain(f));
        }
        // 80 dB/decade: a decade outside, G ≈ 1e-4.
        assert!(bp.gain(200.0) < 1.1e-4 && bp.gain(0.05) < 1.1e-4);
        assert!(BandPass::butterworth(5.0, 1.0, 100.0).is_err());
        assert!(BandPass::butterworth(1.0, 46.0, 100.0).is_err());
        assert!(BandPass::butterworth(0.0, 10.0, 100.0).is_err());
    }

    #[test]
    fn a_sine_comes_out_with_the_predicted_gain_and_no_phase_shift() {
        let fs = 200.0;
        let bp = BandPass::butterworth(0.5, 20.0, fs).unwrap();
        for f in [1.0, 3.0, 12.0, 20.0] {
            let n = 8000;
            let x: Vec<f64> = (0..n).map(|i| (TAU * f * i as f64 / fs).sin()).collect();
            let y = bp.filtfilt(&x).unwrap();
            // Away from the ends, y = G(f) x sample by sample: no delay.
            let g = bp.gain(f);
            for i in 2000..6000 {
                assert!(
                    (y[i] - g * x[i]).abs() < 2e-3,
                    "{f} Hz, sample {i}: {} vs {}",
                    y[i],
                    g * x[i]
                );
            }
            let c = cross_correlation(&y[2000..6000], &x[2000..6000], -20, 20).unwrap();
            assert_eq!(c.peak().lag, 0, "{f} Hz");
        }
    }

    #[test]
    fn impulse_response_is_symmetric() {
        let bp = BandPass::butterworth(1.0, 30.0, 500.0).unwrap();
        let mut x = vec![0.0; 4001];
        x[2000] = 1.0;
        let y = bp.filtfilt(&x).unwrap();
        for k in 1..1500 {
            assert!((y[2000 + k] - y[2000 - k]).abs() < 1e-9, "k = {k}");
        }
    }
}
