//! Vertical absorbed power at the seat by the US Army TACOM method
//! (Pradko & Lee), W.
//!
//! The method treats the seated body as a damped mechanical system and rates
//! a ride by the mean power the body dissipates. For vertical seat
//! acceleration `a(t)` the absorbed power is the mean square of `a` passed
//! through a linear filter `H_p(s)`:
//!
//! `P = ⟨y²(t)⟩`, `Y(s) = H_p(s) A(s)`, with, for `a` in ft/s² and `y` in √W,
//!
//! `H_p(s) = 14.5 s (s + 44) / ((s + 63)(s² + 24 s + 750))` (s in rad/s).
//!
//! In the frequency domain this is `P = Σ_k K(f_k) G_a(f_k) Δf` for the
//! one-sided acceleration PSD `G_a` (m²/s⁴/Hz), with the absorbed-power
//! coefficient `K(f) = |H_p(i2πf)|² · (ft/m)²` in W per (m/s²)²: a sine of
//! amplitude `A` at `f` absorbs `K(f) A²/2`. `K` rises as `f²` at low
//! frequency, peaks at 4.46 Hz at 2.24 W/(m/s²)² (216 W per g² of mean
//! square) and falls as `f⁻²` above about 20 Hz, so 6 W is absorbed from
//! 1.64 m/s² RMS (0.17 g) at the peak frequency. Ride-limiting speed studies take 6 W at
//! the driver's seat as the limit of tolerance ([`DEFAULT_LIMIT_W`]).
//!
//! # Source
//!
//! The transfer function is the one implemented by Project Chrono
//! (`src/chrono/utils/ChFilters.cpp`, class `ChAbsorbed_Power_Vertical`,
//! BSD-3-Clause), which publishes it as a third-order digital filter whose
//! coefficients are written out in the sample step `T` as the bilinear
//! transform `s = (2/T)(z − 1)/(z + 1)` of the function above, for input
//! converted from m/s² to ft/s² (trackride undid the transform; the tests
//! check the result against those coefficients). The method goes back to
//! F. Pradko, R. A. Lee and V. Kaluza, *Theory of human vibration
//! response*, ASME 66-WA/BHF-15 (1966), R. A. Lee and F. Pradko,
//! *Analytical analysis of human vibration*, SAE 680091 (1968) (as cited in
//! the ride-dynamics literature); those reports were not available here, so
//! the coefficients are checked against Chrono's published filter only.
//!
//! # Digital filter
//!
//! [`AbsorbedPowerFilter`] realises `H_p` as two sections by the bilinear
//! transform, each pre-warped at its corner (the quadratic at √750 rad/s =
//! 4.36 Hz, the first-order pole at 63 rad/s = 10.0 Hz); at 1 kHz its
//! magnitude is within 0.5 % of `H_p` up to 30 Hz.

use std::ops::Range;

use num_complex::Complex64;

use super::error::{ComfortError, check_finite, check_psd, check_sample_rate, check_signal_window};
use crate::dsp::biquad::{AnalogSection, Biquad};
use crate::dsp::{self, WelchConfig};

/// The tolerance limit of absorbed power at the driver's seat, W.
pub const DEFAULT_LIMIT_W: f64 = 6.0;

/// Feet per metre (the filter is defined for acceleration in ft/s²).
pub const FT_PER_M: f64 = 1.0 / 0.3048;

/// Smallest sample rate [`AbsorbedPowerFilter`] accepts, Hz (the corners at
/// 4.4 and 10 Hz stay below f_s/10).
pub const MIN_SAMPLE_RATE_HZ: f64 = 100.0;

/// Gain of `H_p`, √W per ft/s² · s (the 14.5 of the numerator).
const GAIN: f64 = 14.5;

/// `H_p` for input in m/s²: `[s(s + 44)/(s² + 24s + 750), 14.5 (ft/m)/(s + 63)]`.
pub fn sections() -> [AnalogSection; 2] {
    [
        AnalogSection {
            num: [1.0, 44.0, 0.0],
            den: [1.0, 24.0, 750.0],
        },
        AnalogSection {
            num: [0.0, 0.0, GAIN * FT_PER_M],
            den: [0.0, 1.0, 63.0],
        },
    ]
}

/// `H_p(i2πf)` for input in m/s², √W per m/s².
pub fn transfer(f_hz: f64) -> Complex64 {
    let [a, b] = sections();
    a.response(f_hz) * b.response(f_hz)
}

/// Absorbed-power coefficient `K(f) = |H_p(i2πf)|²`, W per (m/s²)² of mean
/// square acceleration at `f`.
pub fn coefficient(f_hz: f64) -> f64 {
    transfer(f_hz).norm_sqr()
}

/// `P = Σ_k K(f_k) G_a(f_k) Δf`, W, from a one-sided acceleration PSD
/// (m²/s⁴/Hz) on bins `df_hz` apart.
///
/// # Errors
/// [`ComfortError::LengthMismatch`] if the slices differ in length;
/// [`ComfortError::BadParameter`] unless `df_hz` is finite and positive;
/// [`ComfortError::NonFinite`] for a non-finite density.
pub fn from_psd(freq_hz: &[f64], density: &[f64], df_hz: f64) -> Result<f64, ComfortError> {
    check_psd(freq_hz, density, df_hz)?;
    let mut p = 0.0;
    for k in 0..density.len() {
        p += coefficient(freq_hz[k]) * density[k];
    }
    Ok(p * df_hz)
}

/// Absorbed power from the Welch PSD of `signal` (m/s²) at `fs_hz` with the
/// given Welch settings, W.
///
/// # Errors
/// [`ComfortError::BadSampleRate`], [`ComfortError::NonFinite`];
/// [`ComfortError::TooShort`] or [`ComfortError::BadParameter`] when the
/// Welch segmentation does not fit the signal.
pub fn from_signal_psd(
    signal: &[f64],
    fs_hz: f64,
    config: &WelchConfig,
) -> Result<f64, ComfortError> {
    check_sample_rate(fs_hz)?;
    check_finite(signal)?;
    let psd = dsp::psd(signal, fs_hz, config).map_err(|e| match e {
        dsp::DspError::TooShort { needed, got } => ComfortError::TooShort {
            what: "a Welch PSD for the absorbed power".into(),
            needed,
            got,
        },
        other => ComfortError::BadParameter {
            name: "Welch settings",
            value: signal.len() as f64,
            reason: other.to_string(),
        },
    })?;
    from_psd(&psd.freq_hz, &psd.density, psd.resolution_hz)
}

/// The absorbed-power filter `H_p` at one sample rate, with its state;
/// input m/s², output √W (its mean square is the absorbed power).
#[derive(Clone, Debug, PartialEq)]
pub struct AbsorbedPowerFilter {
    fs_hz: f64,
    sections: [Biquad; 2],
}

impl AbsorbedPowerFilter {
    /// The filter at `fs_hz`, each section pre-warped at its corner.
    ///
    /// # Errors
    /// [`ComfortError::BadSampleRate`] unless `fs_hz` is finite and at least
    /// [`MIN_SAMPLE_RATE_HZ`].
    pub fn new(fs_hz: f64) -> Result<Self, ComfortError> {
        check_sample_rate(fs_hz)?;
        if fs_hz < MIN_SAMPLE_RATE_HZ {
            return Err(ComfortError::BadSampleRate {
                fs_hz,
                reason: format!("the absorbed-power filter needs at least {MIN_SAMPLE_RATE_HZ} Hz"),
            });
        }
        let [quad, first] = sections();
        let corner_quad_hz = 750f64.sqrt() / std::f64::consts::TAU;
        let corner_first_hz = 63.0 / std::f64::consts::TAU;
        Ok(Self {
            fs_hz,
            sections: [
                quad.bilinear(fs_hz, Some(corner_quad_hz)),
                first.bilinear(fs_hz, Some(corner_first_hz)),
            ],
        })
    }

    /// The filter with the plain bilinear transform (`c = 2 f_s`, no pre-warping).
    #[cfg(test)]
    pub(crate) fn plain(fs_hz: f64) -> Self {
        let [quad, first] = sections();
        Self {
            fs_hz,
            sections: [quad.bilinear(fs_hz, None), first.bilinear(fs_hz, None)],
        }
    }

    /// Sample rate, Hz.
    pub fn fs_hz(&self) -> f64 {
        self.fs_hz
    }

    /// One output sample (√W) for acceleration sample `x` (m/s²).
    #[inline]
    pub fn process(&mut self, x: f64) -> f64 {
        let y = self.sections[0].process(x);
        self.sections[1].process(y)
    }

    /// Puts the filter at rest.
    pub fn reset(&mut self) {
        for s in &mut self.sections {
            s.reset();
        }
    }

    /// Absorbed power in the time domain, W: `signal` (m/s², sampled at the
    /// filter's rate) through a copy of this filter from rest at sample 0,
    /// the mean of the squared output over the samples in `window`. The
    /// filter itself is not changed, so one design serves every record.
    ///
    /// # Errors
    /// [`ComfortError::BadParameter`] for an empty window or one past the
    /// end; [`ComfortError::NonFinite`].
    pub fn mean_square(&self, signal: &[f64], window: Range<usize>) -> Result<f64, ComfortError> {
        check_signal_window(signal, &window)?;
        let mut filter = self.clone();
        filter.reset();
        let mut sum = 0.0;
        for (i, &x) in signal[..window.end].iter().enumerate() {
            let y = filter.process(x);
            if i >= window.start {
                sum += y * y;
            }
        }
        Ok(sum / window.len() as f64)
    }

    /// The digital frequency response, √W per m/s².
    pub fn response(&self, f_hz: f64) -> Complex64 {
        self.sections[0].response(f_hz, self.fs_hz) * self.sections[1].response(f_hz, self.fs_hz)
    }
}

/// Absorbed power in the time domain, W: `signal` (m/s²) through
/// [`AbsorbedPowerFilter`] from rest at sample 0, the mean of the squared
/// output over the samples in `window` ([`AbsorbedPowerFilter::mean_square`]
/// with a filter designed for this call).
///
/// # Errors
/// As [`AbsorbedPowerFilter::new`]; [`ComfortError::BadParameter`] for an
/// empty window or one past the end; [`ComfortError::NonFinite`].
pub fn from_signal(signal: &[f64], fs_hz: f64, window: Range<usize>) -> Result<f64, ComfortError> {
    AbsorbedPowerFilter::new(fs_hz)?.mean_square(signal, window)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::TAU;

    fn close(a: f64, b: f64, rel: f64) -> bool {
        (a - b).abs() <= rel * b.abs()
    }

    /// Chrono's published filter for sample step `T`, input ft/s², output √W,
    /// in factored form: numerator `29T (z² − 1)((22T + 1)z + (22T − 1))`,
    /// denominator `((63T + 2)z + (63T − 2))((375T² + 24T + 2)z² +
    /// (750T² − 4)z + (375T² − 24T + 2))`, at `z = e^{i2πfT}`.
    fn published(f_hz: f64, t: f64) -> Complex64 {
        let z = Complex64::from_polar(1.0, TAU * f_hz * t);
        let one = Complex64::new(1.0, 0.0);
        let c = |v: f64| Complex64::new(v, 0.0);
        let num = c(29.0 * t) * (z * z - one) * (c(22.0 * t + 1.0) * z + c(22.0 * t - 1.0));
        let den = (c(63.0 * t + 2.0) * z + c(63.0 * t - 2.0))
            * (c(375.0 * t * t + 24.0 * t + 2.0) * z * z
                + c(750.0 * t * t - 4.0) * z
                + c(375.0 * t * t - 24.0 * t + 2.0));
        num / den
    }

    #[test]
    fn the_analogue_form_reproduces_the_published_filter() {
        // The plain bilinear transform of H_p is the published filter, exactly.
        for fs in [200.0, 1000.0, 4096.0] {
            let mine = AbsorbedPowerFilter::plain(fs);
            for f in [0.3, 1.0, 4.4, 10.0, 31.5, 80.0] {
                let theirs = published(f, 1.0 / fs).scale(FT_PER_M);
                let err = (mine.response(f) - theirs).norm() / theirs.norm();
                assert!(err < 1e-9, "fs = {fs}, f = {f}: {err}");
            }
        }
        // As T → 0 the published filter tends to the analogue coefficient curve.
        for f in [0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 40.0] {
            let k_pub = published(f, 1e-5).scale(FT_PER_M).norm_sqr();
            assert!(
                close(k_pub, coefficient(f), 1e-4),
                "f = {f}: {k_pub} vs {}",
                coefficient(f)
            );
        }
    }

    #[test]
    fn coefficient_curve_has_its_peak_and_asymptotes() {
        // Peak of K(f) at 4.46 Hz, 2.24 W/(m/s²)².
        let mut best = (0.0, 0.0);
        for i in 0..=2000 {
            let f = 1.0 + i as f64 * 0.01;
            let k = coefficient(f);
            if k > best.1 {
                best = (f, k);
            }
        }
        assert!((best.0 - 4.46).abs() < 0.02, "peak at {} Hz", best.0);
        assert!(close(best.1, 2.243, 0.001), "peak {}", best.1);
        // K ∝ f² well below the corners and ∝ f⁻² well above.
        assert!(close(coefficient(0.02) / coefficient(0.01), 4.0, 1e-3));
        assert!(close(coefficient(2000.0) / coefficient(1000.0), 0.25, 1e-2));
        // In g: 216 W per g² of mean square at the peak; 6 W from 1.64 m/s² RMS.
        let g = crate::units::STANDARD_GRAVITY_M_PER_S2;
        assert!(close(best.1 * g * g, 215.7, 0.001), "{}", best.1 * g * g);
        assert!(close((DEFAULT_LIMIT_W / best.1).sqrt(), 1.636, 0.001));
        assert_eq!(DEFAULT_LIMIT_W, 6.0);
    }

    #[test]
    fn digital_filter_follows_the_analogue_up_to_30_hz_at_1_khz() {
        let fs = 1000.0;
        let h = AbsorbedPowerFilter::new(fs).unwrap();
        for i in 0..200 {
            let f = 0.1 * (300.0f64).powf(i as f64 / 199.0);
            let r = h.response(f).norm() / transfer(f).norm();
            assert!((r - 1.0).abs() < 0.005, "f = {f}: {r}");
        }
    }

    #[test]
    fn sine_absorbs_k_a_squared_over_two_in_both_methods() {
        let fs = 1000.0;
        for f in [1.0, 2.0, 5.0, 8.0, 16.0, 25.0] {
            for a in [0.5, 2.0] {
                let n = 40_000;
                let x: Vec<f64> = (0..n)
                    .map(|i| a * (TAU * f * i as f64 / fs).sin())
                    .collect();
                let expected = coefficient(f) * a * a / 2.0;
                // Time domain, skipping 10 s of start-up.
                let p_t = from_signal(&x, fs, 10_000..n).unwrap();
                assert!(
                    close(p_t, expected, 0.01),
                    "f = {f}, A = {a}: {p_t} vs {expected}"
                );
                // Frequency domain, Welch with 8 s segments (0.125 Hz bins).
                let cfg = WelchConfig {
                    segment_len: Some(8192),
                    ..WelchConfig::default()
                };
                let p_f = from_signal_psd(&x, fs, &cfg).unwrap();
                assert!(
                    close(p_f, expected, 0.01),
                    "f = {f}, A = {a}: {p_f} vs {expected}"
                );
            }
        }
    }

    #[test]
    fn power_scales_with_the_square_of_the_amplitude() {
        let fs = 500.0;
        let base: Vec<f64> = (0..20_000)
            .map(|i| {
                let t = i as f64 / fs;
                (TAU * 3.0 * t).sin() + 0.4 * (TAU * 11.0 * t).cos()
            })
            .collect();
        let p1 = from_signal(&base, fs, 0..base.len()).unwrap();
        let scaled: Vec<f64> = base.iter().map(|v| 2.5 * v).collect();
        let p2 = from_signal(&scaled, fs, 0..base.len()).unwrap();
        assert!(close(p2 / p1, 6.25, 1e-12), "{}", p2 / p1);
    }

    #[test]
    fn psd_sum_of_one_bin() {
        let p = from_psd(&[5.0], &[0.8], 0.25).unwrap();
        assert!(close(p, coefficient(5.0) * 0.2, 1e-12));
        assert!(matches!(
            from_psd(&[1.0], &[1.0, 2.0], 0.25),
            Err(ComfortError::LengthMismatch { .. })
        ));
        assert!(matches!(
            from_psd(&[1.0], &[f64::NAN], 0.25),
            Err(ComfortError::NonFinite { .. })
        ));
        assert!(matches!(
            from_psd(&[1.0], &[1.0], -1.0),
            Err(ComfortError::BadParameter { .. })
        ));
    }

    #[test]
    fn inputs_are_checked() {
        assert!(matches!(
            AbsorbedPowerFilter::new(99.0),
            Err(ComfortError::BadSampleRate { .. })
        ));
        assert!(matches!(
            AbsorbedPowerFilter::new(f64::NAN),
            Err(ComfortError::BadSampleRate { .. })
        ));
        let x = vec![0.0; 100];
        assert!(matches!(
            from_signal(&x, 1000.0, 50..50),
            Err(ComfortError::BadParameter { .. })
        ));
        assert!(matches!(
            from_signal(&[0.0, f64::INFINITY], 1000.0, 0..2),
            Err(ComfortError::NonFinite { index: 1, .. })
        ));
        assert!(matches!(
            from_signal_psd(&[0.0; 8], 1000.0, &WelchConfig::default()),
            Err(ComfortError::TooShort { .. })
        ));
        let mut f = AbsorbedPowerFilter::new(1000.0).unwrap();
        let y0 = f.process(1.0);
        f.process(0.5);
        f.reset();
        assert_eq!(f.process(1.0), y0);
        assert_eq!(f.fs_hz(), 1000.0);
    }
}
