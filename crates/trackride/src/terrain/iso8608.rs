//! ISO 8608 random road profiles (docs/model.md §5): displacement PSD
//! `G_d(n) = G_d(n₀) (n / n₀)^(−w)`, n₀ = 0.1 cycle/m, generated as a sum of
//! harmonics with seeded random phases by inverse FFT.

use num_complex::Complex64;
use serde::Serialize;
use std::f64::consts::TAU;

use super::profile::Tabulated;
use super::rng::SplitMix64;
use crate::dsp::fft::RealInverseDft;

/// Reference spatial frequency n₀ of ISO 8608, cycle/m.
pub const N0_CYCLES_PER_M: f64 = 0.1;

/// Geometric-mean G_d(n₀) of the ISO 8608 classes A–H, m³ (= m²/(cycle/m)).
pub const CLASS_GD_N0_M3: [(char, f64); 8] = [
    ('A', 16e-6),
    ('B', 64e-6),
    ('C', 256e-6),
    ('D', 1024e-6),
    ('E', 4096e-6),
    ('F', 16384e-6),
    ('G', 65536e-6),
    ('H', 262144e-6),
];

/// G_d(n₀) of an ISO 8608 class letter (case-insensitive), m³.
pub fn class_gd_n0_m3(class: char) -> Option<f64> {
    let c = class.to_ascii_uppercase();
    CLASS_GD_N0_M3
        .iter()
        .find(|(k, _)| *k == c)
        .map(|(_, g)| *g)
}

/// How the right track relates to the left.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub enum LeftRight {
    /// Independent random phases.
    Independent,
    /// The same profile on both tracks.
    Identical,
    /// Coherence `γ²(n) = exp(−2 n L_c)`: equal at long wavelengths,
    /// independent at short ones (a simple model; `L_c` in m).
    Coherent {
        /// Coherence length L_c, m.
        coherence_length_m: f64,
    },
}

/// A random road specification.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Iso8608 {
    /// G_d(n₀), m³.
    pub gd_n0_m3: f64,
    /// Waviness w (ISO 8608: 2).
    pub waviness: f64,
    /// Spatial band [n_min, n_max], cycle/m.
    pub band_cycles_per_m: [f64; 2],
    /// Seed of the phase generator.
    pub seed: u64,
    /// Left/right relation.
    pub left_right: LeftRight,
    /// Grid spacing, m.
    pub spacing_m: f64,
    /// Raised-cosine fade-in/out length at both ends, m.
    pub taper_m: f64,
}

impl Iso8608 {
    /// Displacement PSD `G_d(n)`, m³, at spatial frequency `n` cycle/m.
    pub fn gd(&self, n_cycles_per_m: f64) -> f64 {
        self.gd_n0_m3 * (n_cycles_per_m / N0_CYCLES_PER_M).powf(-self.waviness)
    }

    /// Variance of the band-limited profile `∫ G_d(n) dn` over the band, m² (analytic).
    pub fn band_variance_m2(&self) -> f64 {
        let [a, b] = self.band_cycles_per_m;
        let w = self.waviness;
        let c = self.gd_n0_m3 * N0_CYCLES_PER_M.powf(w);
        if (w - 1.0).abs() < 1e-12 {
            c * (b / a).ln()
        } else {
            c * (b.powf(1.0 - w) - a.powf(1.0 - w)) / (1.0 - w)
        }
    }

    /// Generate a course of at least `length_m` on a grid of `spacing_m`:
    /// `h(s) = Σ_k A_k cos(2π n_k s + φ_k)`, `A_k = sqrt(2 G_d(n_k) Δn)`,
    /// `Δn = 1 / (N Δs)`, harmonics outside the band zero, faded in and out.
    pub fn generate(&self, length_m: f64) -> Tabulated {
        let n_raw = (length_m / self.spacing_m).ceil() as usize + 1;
        let n = n_raw.next_power_of_two().max(16);
        let dn = 1.0 / (n as f64 * self.spacing_m);
        let mut rng = SplitMix64::new(self.seed);
        let n_bins = n / 2 + 1;
        let mut amp = vec![0.0; n_bins];
        for k in 1..n / 2 {
            let nk = k as f64 * dn;
            if nk >= self.band_cycles_per_m[0] && nk <= self.band_cycles_per_m[1] {
                amp[k] = (2.0 * self.gd(nk) * dn).sqrt();
            }
        }
        // Phases: left, then right's independent part, drawn per bin in order.
        let mut spec_l = vec![Complex64::ZERO; n_bins];
        let mut spec_r = vec![Complex64::ZERO; n_bins];
        for k in 1..n / 2 {
            let phi = TAU * rng.next_f64();
            let psi = TAU * rng.next_f64();
            if amp[k] == 0.0 {
                continue;
            }
            let nk = k as f64 * dn;
            let rho = match self.left_right {
                LeftRight::Independent => 0.0,
                LeftRight::Identical => 1.0,
                LeftRight::Coherent { coherence_length_m } => (-nk * coherence_length_m).exp(),
            };
            let half = 0.5 * amp[k];
            spec_l[k] = Complex64::from_polar(half, phi);
            spec_r[k] = Complex64::from_polar(half * rho, phi)
                + Complex64::from_polar(half * (1.0 - rho * rho).max(0.0).sqrt(), psi);
        }
        // h_i = Σ_k A_k cos(2π ik/N + φ_k) = Σ over ±k of (A_k/2) e^{±i(…)}:
        // the unnormalised inverse DFT of the half-amplitude bins.
        let mut ifft = RealInverseDft::new(n);
        let mut left = vec![0.0; n];
        let mut right = vec![0.0; n];
        ifft.inverse(&spec_l, &mut left);
        ifft.inverse(&spec_r, &mut right);
        left.truncate(n_raw);
        right.truncate(n_raw);
        let distance_m: Vec<f64> = (0..n_raw).map(|i| i as f64 * self.spacing_m).collect();
        let total = distance_m[n_raw - 1];
        for i in 0..n_raw {
            let w = taper_weight(distance_m[i], total, self.taper_m);
            left[i] *= w;
            right[i] *= w;
        }
        Tabulated {
            distance_m,
            left_m: left,
            right_m: right,
        }
    }
}

/// Raised-cosine fade: 0 at both ends, 1 beyond `taper` from either end.
fn taper_weight(s: f64, total: f64, taper: f64) -> f64 {
    if taper <= 0.0 {
        return 1.0;
    }
    let d = s.min(total - s);
    if d >= taper {
        1.0
    } else {
        0.5 * (1.0 - (std::f64::consts::PI * d / taper).cos())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn road(left_right: LeftRight) -> Iso8608 {
        Iso8608 {
            gd_n0_m3: class_gd_n0_m3('C').unwrap(),
            waviness: 2.0,
            band_cycles_per_m: [0.05, 5.0],
            seed: 3,
            left_right,
            spacing_m: 0.05,
            taper_m: 0.0,
        }
    }

    #[test]
    fn class_values_quadruple() {
        for w in CLASS_GD_N0_M3.windows(2) {
            assert!((w[1].1 / w[0].1 - 4.0).abs() < 1e-12);
        }
        assert_eq!(class_gd_n0_m3('d'), Some(1024e-6));
        assert_eq!(class_gd_n0_m3('Z'), None);
    }

    #[test]
    fn variance_matches_the_integral_of_the_psd() {
        // Over a long road the sample variance converges on ∫ G_d dn (the
        // harmonic amplitudes are deterministic, so only the grid matters).
        let r = road(LeftRight::Independent);
        let p = r.generate(20_000.0);
        let n = p.left_m.len() as f64;
        let var: f64 = p.left_m.iter().map(|h| h * h).sum::<f64>() / n;
        let want = r.band_variance_m2();
        assert!((var / want - 1.0).abs() < 0.02, "var {var} want {want}");
    }

    #[test]
    fn same_seed_same_road_and_identical_tracks() {
        let a = road(LeftRight::Independent).generate(500.0);
        let b = road(LeftRight::Independent).generate(500.0);
        assert_eq!(a, b);
        let c = Iso8608 {
            seed: 4,
            ..road(LeftRight::Independent)
        }
        .generate(500.0);
        assert_ne!(a.left_m, c.left_m);
        let i = road(LeftRight::Identical).generate(500.0);
        assert_eq!(i.left_m, i.right_m);
        assert_eq!(i.left_m, a.left_m);
    }

    #[test]
    fn taper_starts_and_ends_at_zero() {
        let p = Iso8608 {
            taper_m: 5.0,
            ..road(LeftRight::Independent)
        }
        .generate(300.0);
        assert_eq!(p.left_m[0], 0.0);
        assert!(p.left_m.last().unwrap().abs() < 1e-12);
    }
}
