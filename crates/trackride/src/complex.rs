//! A plain complex number for spectra and frequency-response estimates.
//!
//! The FFT crate brings its own complex type (`num_complex::Complex64`, via
//! `realfft`). The public API of [`crate::dsp`] uses this small struct instead,
//! so that no FFT-crate type leaks out of the module and a version bump of
//! `realfft` touches the `dsp::fft` module only (the same choice as
//! [`crate::linalg::Complex`], plus the arithmetic that spectra need).

use serde::Serialize;
use std::ops::{Add, AddAssign, Div, Mul, Sub};

/// A complex number `re + i·im`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct Complex {
    /// Real part.
    pub re: f64,
    /// Imaginary part.
    pub im: f64,
}

impl Complex {
    /// Zero.
    pub const ZERO: Self = Self { re: 0.0, im: 0.0 };

    /// `re + i·im`.
    pub const fn new(re: f64, im: f64) -> Self {
        Self { re, im }
    }

    /// `r·e^{iθ}` from modulus `r` and argument `θ` (rad).
    pub fn from_polar(r: f64, theta_rad: f64) -> Self {
        let (s, c) = theta_rad.sin_cos();
        Self {
            re: r * c,
            im: r * s,
        }
    }

    /// Complex conjugate `re − i·im`.
    pub fn conj(self) -> Self {
        Self {
            re: self.re,
            im: -self.im,
        }
    }

    /// Squared modulus `|z|² = re² + im²`.
    pub fn norm_sqr(self) -> f64 {
        self.re * self.re + self.im * self.im
    }

    /// Modulus `|z|`.
    pub fn abs(self) -> f64 {
        self.re.hypot(self.im)
    }

    /// Argument `atan2(im, re)` in `(−π, π]`, rad.
    pub fn arg(self) -> f64 {
        self.im.atan2(self.re)
    }

    /// `s·z` for real `s`.
    pub fn scale(self, s: f64) -> Self {
        Self {
            re: s * self.re,
            im: s * self.im,
        }
    }
}

impl Add for Complex {
    type Output = Self;
    fn add(self, rhs: Self) -> Self {
        Self {
            re: self.re + rhs.re,
            im: self.im + rhs.im,
        }
    }
}

impl AddAssign for Complex {
    fn add_assign(&mut self, rhs: Self) {
        self.re += rhs.re;
        self.im += rhs.im;
    }
}

impl Sub for Complex {
    type Output = Self;
    fn sub(self, rhs: Self) -> Self {
        Self {
            re: self.re - rhs.re,
            im: self.im - rhs.im,
        }
    }
}

impl Mul for Complex {
    type Output = Self;
    fn mul(self, rhs: Self) -> Self {
        Self {
            re: self.re * rhs.re - self.im * rhs.im,
            im: self.re * rhs.im + self.im * rhs.re,
        }
    }
}

impl Div for Complex {
    type Output = Self;
    /// `a / b = a b* / |b|²` (NaN parts when `b = 0`).
    fn div(self, rhs: Self) -> Self {
        (self * rhs.conj()) / rhs.norm_sqr()
    }
}

impl Div<f64> for Complex {
    type Output = Self;
    fn div(self, rhs: f64) -> Self {
        Self {
            re: self.re / rhs,
            im: self.im / rhs,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::FRAC_PI_2;

    #[test]
    fn arithmetic_follows_the_field_rules() {
        let a = Complex::new(1.0, 2.0);
        let b = Complex::new(-3.0, 0.5);
        assert_eq!(a + b, Complex::new(-2.0, 2.5));
        assert_eq!(a - b, Complex::new(4.0, 1.5));
        // (1 + 2i)(−3 + 0.5i) = −3 + 0.5i − 6i + i² = −4 − 5.5i
        assert_eq!(a * b, Complex::new(-4.0, -5.5));
        assert_eq!(a.conj() * a, Complex::new(5.0, 0.0));
        assert_eq!(a.norm_sqr(), 5.0);
        assert_eq!(a / 2.0, Complex::new(0.5, 1.0));
        // (1 + 2i)/(−3 + 0.5i) · (−3 + 0.5i) = 1 + 2i
        let q = a / b;
        let back = q * b;
        assert!((back.re - 1.0).abs() < 1e-15 && (back.im - 2.0).abs() < 1e-15);
        assert_eq!(
            Complex::new(0.0, 2.0) / Complex::new(0.0, 1.0),
            Complex::new(2.0, 0.0)
        );
        assert_eq!(a.scale(-1.0), Complex::new(-1.0, -2.0));
        let mut c = a;
        c += b;
        assert_eq!(c, a + b);
    }

    #[test]
    fn polar_form_round_trips() {
        let z = Complex::from_polar(2.0, FRAC_PI_2);
        assert!(z.re.abs() < 1e-15 && (z.im - 2.0).abs() < 1e-15);
        assert!((z.abs() - 2.0).abs() < 1e-15);
        assert!((z.arg() - FRAC_PI_2).abs() < 1e-15);
        assert!((Complex::new(-1.0, 0.0).arg() - std::f64::consts::PI).abs() < 1e-15);
    }
}
