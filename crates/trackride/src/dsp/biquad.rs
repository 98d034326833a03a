//! Analogue second-order sections and their digital counterparts by the
//! bilinear transform with pre-warping.
//!
//! An analogue section is `H(s) = (n₂ s² + n₁ s + n₀) / (d₂ s² + d₁ s + d₀)`
//! (a first-order section has `n₂ = d₂ = 0`). The bilinear transform
//! substitutes
//!
//! `s = c (1 − z⁻¹) / (1 + z⁻¹)`, with `c = ω_p / tan(ω_p / (2 f_s))`
//!
//! for a pre-warp frequency `ω_p = 2π f_p` (or `c = 2 f_s`, the plain
//! transform, without pre-warping). It maps the whole analogue frequency
//! axis onto `0 … f_s/2`: the digital response at `f` equals the analogue
//! response at `Ω(f) = (c/2π)·tan(π f / f_s)`, so `Ω(f_p) = f_p` exactly, and
//! the section is stable whenever the analogue one is. Multiplying through
//! by `(1 + z⁻¹)²`:
//!
//! `b₀ = n₂c² + n₁c + n₀`, `b₁ = 2(n₀ − n₂c²)`, `b₂ = n₂c² − n₁c + n₀`
//!
//! and the same for `a₀, a₁, a₂` from `d`; all are divided by `a₀` (a
//! first-order section is multiplied by `(1 + z⁻¹)` only). The
//! section then runs in transposed direct form II:
//!
//! `y = b₀x + s₁`, `s₁ ← b₁x − a₁y + s₂`, `s₂ ← b₂x − a₂y`,
//!
//! two numbers of state and five multiplications per sample.

use std::f64::consts::TAU;

use num_complex::Complex64;

/// `H(s) = (n₂ s² + n₁ s + n₀) / (d₂ s² + d₁ s + d₀)`, s in rad/s.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AnalogSection {
    /// Numerator coefficients `[n₂, n₁, n₀]` of `s², s, 1`.
    pub num: [f64; 3],
    /// Denominator coefficients `[d₂, d₁, d₀]` of `s², s, 1`.
    pub den: [f64; 3],
}

impl AnalogSection {
    /// `H(s) = 1`.
    pub const IDENTITY: Self = Self {
        num: [0.0, 0.0, 1.0],
        den: [0.0, 0.0, 1.0],
    };

    /// `H(s)` at `s = i 2π f`.
    pub fn response(&self, f_hz: f64) -> Complex64 {
        let w = TAU * f_hz;
        // n(iω) = n₀ − n₂ω² + i n₁ω
        let n = Complex64::new(self.num[2] - self.num[0] * w * w, self.num[1] * w);
        let d = Complex64::new(self.den[2] - self.den[0] * w * w, self.den[1] * w);
        n / d
    }

    /// The digital section by the bilinear transform at `fs_hz`, pre-warped
    /// at `prewarp_hz` (`None`: the plain transform, `c = 2 f_s`).
    ///
    /// `prewarp_hz` must lie in `(0, f_s/2)`; the callers in this module
    /// keep it below `0.45 f_s`.
    pub fn bilinear(&self, fs_hz: f64, prewarp_hz: Option<f64>) -> Biquad {
        self.bilinear_with_constant(bilinear_constant(fs_hz, prewarp_hz))
    }

    /// The digital section for the substitution `s = c (1 − z⁻¹)/(1 + z⁻¹)`.
    ///
    /// A first-order section (`n₂ = d₂ = 0`) is multiplied through by
    /// `(1 + z⁻¹)` only, giving `b₂ = a₂ = 0`, and a constant one stays a
    /// constant, so no pole–zero pair at `z = −1` is introduced.
    pub fn bilinear_with_constant(&self, c: f64) -> Biquad {
        let c2 = c * c;
        let second = self.num[0] != 0.0 || self.den[0] != 0.0;
        let first = self.num[1] != 0.0 || self.den[1] != 0.0;
        let map = |p: &[f64; 3]| {
            if second {
                [
                    p[0] * c2 + p[1] * c + p[2],
                    2.0 * (p[2] - p[0] * c2),
                    p[0] * c2 - p[1] * c + p[2],
                ]
            } else if first {
                [p[1] * c + p[2], p[2] - p[1] * c, 0.0]
            } else {
                [p[2], 0.0, 0.0]
            }
        };
        let b = map(&self.num);
        let a = map(&self.den);
        Biquad::new(
            [b[0] / a[0], b[1] / a[0], b[2] / a[0]],
            [a[1] / a[0], a[2] / a[0]],
        )
    }
}

/// The bilinear constant `c = ω_p / tan(ω_p/(2 f_s))`, or `2 f_s` without pre-warping.
pub fn bilinear_constant(fs_hz: f64, prewarp_hz: Option<f64>) -> f64 {
    match prewarp_hz {
        Some(fp) => {
            let wp = TAU * fp;
            wp / (wp / (2.0 * fs_hz)).tan()
        }
        None => 2.0 * fs_hz,
    }
}

/// The pre-warp frequency (Hz) whose bilinear constant is `c`, the inverse of
/// [`bilinear_constant`] on `0 < f_p < f_s/2`: `None` for `c ≥ 2 f_s` (no
/// pre-warping). Bisection on `x/tan x = c/(2 f_s)`, `x = π f_p / f_s`.
pub fn prewarp_for_constant(fs_hz: f64, c: f64) -> Option<f64> {
    let u = c / (2.0 * fs_hz);
    if u >= 1.0 {
        return None;
    }
    // x/tan x falls from 1 at x = 0 to 0 at x = π/2.
    let (mut lo, mut hi) = (0.0, std::f64::consts::FRAC_PI_2);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid / mid.tan() > u {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Some(0.5 * (lo + hi) * fs_hz / std::f64::consts::PI)
}

/// A digital second-order section `(b₀ + b₁z⁻¹ + b₂z⁻²)/(1 + a₁z⁻¹ + a₂z⁻²)`
/// with its state (transposed direct form II).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Biquad {
    /// `[b₀, b₁, b₂]`.
    pub b: [f64; 3],
    /// `[a₁, a₂]` (`a₀ = 1`).
    pub a: [f64; 2],
    s1: f64,
    s2: f64,
}

impl Biquad {
    /// A section with coefficients `b` and `a` and zero state.
    pub fn new(b: [f64; 3], a: [f64; 2]) -> Self {
        Self {
            b,
            a,
            s1: 0.0,
            s2: 0.0,
        }
    }

    /// One output sample for input sample `x`.
    #[inline]
    pub fn process(&mut self, x: f64) -> f64 {
        let y = self.b[0] * x + self.s1;
        self.s1 = self.b[1] * x - self.a[0] * y + self.s2;
        self.s2 = self.b[2] * x - self.a[1] * y;
        y
    }

    /// Clears the state (the section at rest).
    pub fn reset(&mut self) {
        self.s1 = 0.0;
        self.s2 = 0.0;
    }

    /// `H(e^{iωT})` at `f_hz` for sample rate `fs_hz`.
    pub fn response(&self, f_hz: f64, fs_hz: f64) -> Complex64 {
        let z1 = Complex64::from_polar(1.0, -TAU * f_hz / fs_hz); // z⁻¹
        let z2 = z1 * z1;
        let num = Complex64::new(self.b[0], 0.0) + z1.scale(self.b[1]) + z2.scale(self.b[2]);
        let den = Complex64::new(1.0, 0.0) + z1.scale(self.a[0]) + z2.scale(self.a[1]);
        num / den
    }

    /// Both poles inside the unit circle (`|a₂| < 1` and `|a₁| < 1 + a₂`).
    pub fn is_stable(&self) -> bool {
        self.a[1].abs() < 1.0 && self.a[0].abs() < 1.0 + self.a[1]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::{FRAC_1_SQRT_2, PI};

    fn lowpass(f0: f64, q: f64) -> AnalogSection {
        let w = TAU * f0;
        AnalogSection {
            num: [0.0, 0.0, w * w],
            den: [1.0, w / q, w * w],
        }
    }

    #[test]
    fn analog_butterworth_is_3_db_down_at_its_corner() {
        let h = lowpass(10.0, FRAC_1_SQRT_2);
        assert!((h.response(10.0).norm() - FRAC_1_SQRT_2).abs() < 1e-14);
        assert!((h.response(0.0).norm() - 1.0).abs() < 1e-15);
        // −40 dB/decade: |H(100 f0)| ≈ 1e-4.
        assert!((h.response(1000.0).norm() / 1e-4 - 1.0).abs() < 1e-3);
        assert_eq!(
            AnalogSection::IDENTITY.response(3.0),
            Complex64::new(1.0, 0.0)
        );
    }

    #[test]
    fn prewarped_section_is_exact_at_the_prewarp_frequency() {
        let fs = 1000.0;
        let h = lowpass(100.0, 0.63);
        for fp in [5.0, 100.0, 300.0] {
            let d = h.bilinear(fs, Some(fp));
            // Digital at f equals analogue at Ω(f) = (c/2π) tan(πf/fs).
            let c = bilinear_constant(fs, Some(fp));
            for f in [1.0, 37.0, fp, 420.0] {
                let omega_hz = c / TAU * (PI * f / fs).tan();
                let err = (d.response(f, fs) - h.response(omega_hz)).norm();
                assert!(err < 1e-12, "fp = {fp}, f = {f}: {err}");
            }
            let at_fp = (d.response(fp, fs) - h.response(fp)).norm();
            assert!(at_fp < 1e-12, "fp = {fp}: {at_fp}");
            assert!(d.is_stable());
        }
        // Without pre-warping the corner moves down (the axis is compressed).
        let plain = h.bilinear(fs, None);
        assert!(plain.response(100.0, fs).norm() < h.response(100.0).norm() - 0.01);
    }

    #[test]
    fn prewarp_and_bilinear_constant_are_inverse() {
        let fs = 1000.0;
        for fp in [0.1, 4.0, 80.0, 300.0, 449.0] {
            let c = bilinear_constant(fs, Some(fp));
            let back = prewarp_for_constant(fs, c).unwrap();
            assert!((back - fp).abs() < 1e-9 * fp.max(1.0), "{fp} → {back}");
        }
        assert_eq!(prewarp_for_constant(fs, 2.0 * fs), None);
        assert_eq!(bilinear_constant(fs, None), 2.0 * fs);
    }

    #[test]
    fn dc_and_nyquist_gains_follow_the_analogue_limits() {
        let fs = 500.0;
        let h = lowpass(20.0, FRAC_1_SQRT_2);
        let d = h.bilinear(fs, Some(20.0));
        // z = 1 ↔ s = 0; z = −1 ↔ s = ∞.
        assert!((d.b.iter().sum::<f64>() / (1.0 + d.a[0] + d.a[1]) - 1.0).abs() < 1e-12);
        assert!(d.response(fs / 2.0, fs).norm() < 1e-12);
    }

    #[test]
    fn time_domain_steady_state_matches_the_response() {
        // A sine through the section: after the transient, amplitude |H| and
        // phase arg H.
        let fs = 1000.0;
        let f = 23.0;
        let mut d = lowpass(30.0, 0.9).bilinear(fs, Some(30.0));
        let h = d.response(f, fs);
        let n = 4000;
        let mut last = 0.0;
        let mut max_err: f64 = 0.0;
        for i in 0..n {
            let t = i as f64 / fs;
            let y = d.process((TAU * f * t).sin());
            if i > 2000 {
                let expected = h.norm() * (TAU * f * t + h.arg()).sin();
                max_err = max_err.max((y - expected).abs());
            }
            last = y;
        }
        assert!(max_err < 1e-9, "max error {max_err}");
        d.reset();
        assert_eq!(d.process(0.0), 0.0);
        assert!(last.is_finite());
    }

    #[test]
    fn first_order_and_constant_sections_keep_their_order() {
        let fs = 1000.0;
        // 63/(s + 63): b₂ = a₂ = 0, and exact at the pre-warp frequency.
        let h = AnalogSection {
            num: [0.0, 0.0, 63.0],
            den: [0.0, 1.0, 63.0],
        };
        let fp = 63.0 / TAU;
        let d = h.bilinear(fs, Some(fp));
        assert_eq!((d.b[2], d.a[1]), (0.0, 0.0));
        assert!((d.response(fp, fs) - h.response(fp)).norm() < 1e-12);
        assert!(d.is_stable());
        let one = AnalogSection::IDENTITY.bilinear(fs, None);
        assert_eq!((one.b, one.a), ([1.0, 0.0, 0.0], [0.0, 0.0]));
        assert!(one.is_stable());
    }

    #[test]
    fn stability_test_flags_a_pole_outside_the_unit_circle() {
        assert!(Biquad::new([1.0, 0.0, 0.0], [-1.8, 0.81]).is_stable()); // double pole at 0.9
        assert!(!Biquad::new([1.0, 0.0, 0.0], [-2.2, 1.21]).is_stable()); // at 1.1
    }
}
