//! Sinusoidal course (docs/model.md §5): `h(s) = Y sin(2π s / λ + ϕ_side)`.

use std::f64::consts::TAU;

/// A sinusoid on both tracks, the right track shifted by a phase.
#[derive(Clone, Debug, PartialEq)]
pub struct Sine {
    /// Wavelength λ, m.
    pub wavelength_m: f64,
    /// Amplitude Y (half the peak-to-peak height), m.
    pub amplitude_m: f64,
    /// Phase of the right track relative to the left, rad (0 = in phase, π = anti-phase).
    pub right_phase_rad: f64,
    /// Length of the raised-cosine amplitude fade-in at the start and
    /// fade-out at the end, m (0: the wave starts and stops abruptly).
    pub fade_m: f64,
    /// Course length, m (for the fade-out).
    pub length_m: f64,
}

impl Sine {
    fn phase(&self, right: bool) -> f64 {
        if right { self.right_phase_rad } else { 0.0 }
    }

    /// Height `Y sin(2π s/λ + ϕ)`, m, at distance `s_m` from the course start.
    pub fn height(&self, right: bool, s_m: f64) -> f64 {
        self.amplitude_m * (TAU * s_m / self.wavelength_m + self.phase(right)).sin()
    }

    /// Height and slope together (one `sin_cos`), including the fades:
    /// `h = w(s) Y sin(k s + ϕ)`, `w = (1 − cos(π d / L_f)) / 2` within `L_f`
    /// of either end (d the distance to that end), so the profile leaves and
    /// rejoins flat ground with zero slope and curvature.
    pub fn eval(&self, right: bool, s_m: f64) -> (f64, f64) {
        let k = TAU / self.wavelength_m;
        let (sn, cs) = (k * s_m + self.phase(right)).sin_cos();
        let (h, dh) = (self.amplitude_m * sn, self.amplitude_m * k * cs);
        let (w, dw) = self.fade(s_m);
        (w * h, w * dh + dw * h)
    }

    /// Fade weight and its derivative at `s_m`.
    fn fade(&self, s_m: f64) -> (f64, f64) {
        if self.fade_m <= 0.0 {
            return (1.0, 0.0);
        }
        let a = std::f64::consts::PI / self.fade_m;
        if s_m < self.fade_m {
            (0.5 * (1.0 - (a * s_m).cos()), 0.5 * a * (a * s_m).sin())
        } else if s_m > self.length_m - self.fade_m {
            let d = self.length_m - s_m;
            (0.5 * (1.0 - (a * d).cos()), -0.5 * a * (a * d).sin())
        } else {
            (1.0, 0.0)
        }
    }

    /// Slope `dh/ds = Y (2π/λ) cos(2π s/λ + ϕ)`.
    pub fn slope(&self, right: bool, s_m: f64) -> f64 {
        let k = TAU / self.wavelength_m;
        self.amplitude_m * k * (k * s_m + self.phase(right)).cos()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fades_are_smooth_and_slopes_match_finite_differences() {
        let s = Sine {
            wavelength_m: 7.0,
            amplitude_m: 0.1,
            right_phase_rad: 0.3,
            fade_m: 14.0,
            length_m: 70.0,
        };
        assert_eq!(s.eval(false, 0.0), (0.0, 0.0));
        for &x in &[0.5, 3.0, 13.9, 20.0, 57.0, 69.5] {
            for right in [false, true] {
                let e = 1e-6;
                let fd = (s.eval(right, x + e).0 - s.eval(right, x - e).0) / (2.0 * e);
                assert!((fd - s.eval(right, x).1).abs() < 1e-7, "at {x}");
            }
        }
        // Full amplitude between the fades.
        assert!((s.eval(false, 7.0 * 3.25).0 - 0.1).abs() < 1e-12);
    }
}
