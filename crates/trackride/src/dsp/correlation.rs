//! Cross-correlation of two finite records by the FFT, and its peak.
//!
//! For `x_0 … x_{n−1}` and `y_0 … y_{m−1}` (zero outside), the
//! cross-correlation at lag `k` (samples) is
//!
//! `r_xy[k] = Σ_n x[n + k] y[n]`,
//!
//! so if `x[n] = g y[n − d]` the peak is at `k = d`: `x` is `y` delayed by
//! `d` samples. Both records are zero-padded to a power of two
//! `N ≥ n + m − 1`, so the circular correlation
//! `r = IDFT(X · Y*) / N` equals the linear one for every lag
//! `−(m − 1) … n − 1`; the cost is `O(N log N)` instead of `O(n m)`.
//!
//! The normalised value `ρ[k] = r_xy[k] / √(Σx² Σy²)` lies in `[−1, 1]`.

use super::error::{DspError, check_finite, check_len};
use super::fft::{RealDft, RealInverseDft};
use num_complex::Complex64;

/// `r_xy[k]` over a range of lags.
#[derive(Clone, Debug, PartialEq)]
pub struct CrossCorrelation {
    /// The first lag held, samples.
    pub first_lag: isize,
    /// `r_xy[first_lag + i]`, in (x units)(y units).
    pub values: Vec<f64>,
    /// `√(Σx² Σy²)`, the normalisation of [`CorrelationPeak::coefficient`].
    pub norm: f64,
}

/// The largest `r_xy[k]` of a [`CrossCorrelation`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CorrelationPeak {
    /// Lag of the largest value, whole samples.
    pub lag: isize,
    /// The lag refined by the parabola through the peak and its two
    /// neighbours, `k + ½ (r₋ − r₊) / (r₋ − 2 r₀ + r₊)`, samples (equal to
    /// `lag` at the ends of the range).
    pub lag_refined: f64,
    /// `r_xy[lag] / √(Σx² Σy²)`, in `[−1, 1]`.
    pub coefficient: f64,
}

impl CrossCorrelation {
    /// The lag of value `i`, samples.
    pub fn lag(&self, i: usize) -> isize {
        self.first_lag + i as isize
    }

    /// The largest value (first of equals) and its parabolic refinement.
    pub fn peak(&self) -> CorrelationPeak {
        let mut best = 0;
        for i in 1..self.values.len() {
            if self.values[i] > self.values[best] {
                best = i;
            }
        }
        let mut frac = 0.0;
        if best > 0 && best + 1 < self.values.len() {
            let (a, b, c) = (
                self.values[best - 1],
                self.values[best],
                self.values[best + 1],
            );
            let den = a - 2.0 * b + c;
            if den < 0.0 {
                frac = (0.5 * (a - c) / den).clamp(-0.5, 0.5);
            }
        }
        let coefficient = if self.norm > 0.0 {
            self.values[best] / self.norm
        } else {
            0.0
        };
        CorrelationPeak {
            lag: self.lag(best),
            lag_refined: self.lag(best) as f64 + frac,
            coefficient,
        }
    }
}

/// `r_xy[k] = Σ_n x[n + k] y[n]` for `k ∈ [min_lag, max_lag]` (samples), by the FFT.
///
/// # Errors
/// [`DspError::TooShort`] for an empty record, [`DspError::NonFinite`] at the
/// first NaN or infinite sample, [`DspError::BadRange`] when
/// `min_lag > max_lag` or the range lies wholly outside `−(m−1) … n−1`,
/// where the records do not overlap.
pub fn cross_correlation(
    x: &[f64],
    y: &[f64],
    min_lag: isize,
    max_lag: isize,
) -> Result<CrossCorrelation, DspError> {
    check_len(x, 1)?;
    check_len(y, 1)?;
    check_finite(x, "x")?;
    check_finite(y, "y")?;
    let (n, m) = (x.len() as isize, y.len() as isize);
    let lo = min_lag.max(-(m - 1));
    let hi = max_lag.min(n - 1);
    if min_lag > max_lag || lo > hi {
        return Err(DspError::BadRange {
            reason: format!(
                "lags {min_lag} … {max_lag} samples leave no overlap of records of {n} and {m} samples"
            ),
        });
    }
    let n_fft = (x.len() + y.len() - 1).next_power_of_two();
    let mut fwd = RealDft::new(n_fft);
    let mut bx = vec![Complex64::ZERO; fwd.n_bins()];
    let mut by = vec![Complex64::ZERO; fwd.n_bins()];
    let mut buf = vec![0.0; n_fft];
    buf[..x.len()].copy_from_slice(x);
    fwd.forward(&mut buf, &mut bx);
    buf.fill(0.0);
    buf[..y.len()].copy_from_slice(y);
    fwd.forward(&mut buf, &mut by);
    for k in 0..bx.len() {
        bx[k] *= by[k].conj();
    }
    let mut r = vec![0.0; n_fft];
    RealInverseDft::new(n_fft).inverse(&bx, &mut r);
    let mut values = Vec::with_capacity((max_lag - min_lag + 1) as usize);
    for k in min_lag..=max_lag {
        let v = if k < lo || k > hi {
            0.0
        } else {
            // Negative lags wrap to the end of the circular result.
            r[k.rem_euclid(n_fft as isize) as usize] / n_fft as f64
        };
        values.push(v);
    }
    let sx: f64 = x.iter().map(|v| v * v).sum();
    let sy: f64 = y.iter().map(|v| v * v).sum();
    Ok(CrossCorrelation {
        first_lag: min_lag,
        values,
        norm: (sx * sy).sqrt(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The definition, O(n·lags).
    fn direct(x: &[f64], y: &[f64], k: isize) -> f64 {
        let mut acc = 0.0;
        for (j, &yj) in y.iter().enumerate() {
            let i = j as isize + k;
            if i >= 0 && (i as usize) < x.len() {
                acc += x[i as usize] * yj;
            }
        }
        acc
    }

    #[test]
    fn matches_the_definition_at_every_lag() {
        let x: Vec<f64> = (0..37).map(|i| ((i * 7919) % 13) as f64 - 6.0).collect();
        let y: Vec<f64> = (0..23).map(|i| ((i * 104_729) % 11) as f64 - 5.0).collect();
        let c = cross_correlation(&x, &y, -30, 45).unwrap();
        for (i, v) in c.values.iter().enumerate() {
            let k = c.lag(i);
            assert!((v - direct(&x, &y, k)).abs() < 1e-9, "lag {k}");
        }
    }

    #[test]
    fn finds_a_known_delay_and_refines_a_fractional_one() {
        // x = 2 y delayed by 17 samples.
        let y: Vec<f64> = (0..400)
            .map(|i| (i as f64 * 0.13).sin() * (-(i as f64 - 200.0).powi(2) / 2000.0).exp())
            .collect();
        let mut x = vec![0.0; 400];
        for i in 17..400 {
            x[i] = 2.0 * y[i - 17];
        }
        let p = cross_correlation(&x, &y, -50, 50).unwrap().peak();
        assert_eq!(p.lag, 17);
        assert!((p.lag_refined - 17.0).abs() < 0.05, "{}", p.lag_refined);
        assert!(p.coefficient > 0.99, "{}", p.coefficient);
        // A smooth pulse delayed by 10.3 samples: the parabola finds the fraction.
        let pulse = |t: f64| (-(t - 150.0).powi(2) / 200.0).exp();
        let y: Vec<f64> = (0..300).map(|i| pulse(i as f64)).collect();
        let x: Vec<f64> = (0..300).map(|i| pulse(i as f64 - 10.3)).collect();
        let p = cross_correlation(&x, &y, -20, 20).unwrap().peak();
        assert_eq!(p.lag, 10);
        assert!((p.lag_refined - 10.3).abs() < 0.05, "{}", p.lag_refined);
    }

    #[test]
    fn refuses_bad_ranges_and_samples() {
        assert!(cross_correlation(&[1.0], &[1.0], 5, 1).is_err());
        assert!(cross_correlation(&[1.0, 2.0], &[1.0], 3, 9).is_err());
        assert!(cross_correlation(&[1.0, f64::NAN], &[1.0], 0, 0).is_err());
        assert!(cross_correlation(&[], &[1.0], 0, 0).is_err());
    }
}
