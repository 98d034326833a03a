//! Resampling by linear interpolation onto a uniform grid.
//!
//! For samples `(t_i, x_i)` with strictly increasing `t_i`, the value at a
//! time `t ∈ [t_i, t_{i+1}]` is
//!
//! `x(t) = x_i + (x_{i+1} − x_i) (t − t_i) / (t_{i+1} − t_i)`.
//!
//! Linear interpolation is exact for piecewise-linear signals; a sine of
//! frequency `f` sampled at `f_s` comes out scaled by between
//! `cos(π f / f_s)` (half-way between samples) and 1 (on a sample): at
//! `f = f_s/20` by at worst 1.2 %. Records should be sampled well above the
//! frequencies compared.

use super::error::{DspError, check_finite};

/// `x(t_0 + j Δt)` for `j = 0 … n−1`, by linear interpolation of `(time_s, x)`;
/// `None` where the grid time lies outside `[t_first, t_last]`.
///
/// # Errors
/// [`DspError::LengthMismatch`] when `time_s` and `x` differ in length,
/// [`DspError::TooShort`] for fewer than 2 samples, [`DspError::NonFinite`]
/// for a non-finite sample or time, [`DspError::BadRange`] when the times are
/// not strictly increasing or `dt_s` is not positive and finite.
pub fn resample_linear(
    time_s: &[f64],
    x: &[f64],
    t0_s: f64,
    dt_s: f64,
    n: usize,
) -> Result<Vec<Option<f64>>, DspError> {
    if time_s.len() != x.len() {
        return Err(DspError::LengthMismatch {
            a: time_s.len(),
            b: x.len(),
        });
    }
    if x.len() < 2 {
        return Err(DspError::TooShort {
            needed: 2,
            got: x.len(),
        });
    }
    check_finite(x, "x")?;
    check_finite(time_s, "time")?;
    if !(dt_s.is_finite() && dt_s > 0.0 && t0_s.is_finite()) {
        return Err(DspError::BadRange {
            reason: format!(
                "grid start {t0_s} s and step {dt_s} s must be finite, the step positive"
            ),
        });
    }
    for i in 1..time_s.len() {
        if time_s[i] <= time_s[i - 1] {
            return Err(DspError::BadRange {
                reason: format!(
                    "time is not strictly increasing at sample {i}: {} s after {} s",
                    time_s[i],
                    time_s[i - 1]
                ),
            });
        }
    }
    let (first, last) = (time_s[0], time_s[time_s.len() - 1]);
    // Grid times within this of the ends count as on them (rounding of t₀ + jΔt).
    let eps = 1e-9 * dt_s;
    let mut out = Vec::with_capacity(n);
    let mut i = 0;
    for j in 0..n {
        let t = t0_s + j as f64 * dt_s;
        if t < first - eps || t > last + eps {
            out.push(None);
            continue;
        }
        let t = t.clamp(first, last);
        while i + 2 < time_s.len() && time_s[i + 1] < t {
            i += 1;
        }
        let (ta, tb) = (time_s[i], time_s[i + 1]);
        let a = ((t - ta) / (tb - ta)).clamp(0.0, 1.0);
        out.push(Some(x[i] + (x[i + 1] - x[i]) * a));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_for_a_line_and_none_outside() {
        let t = [0.0, 0.3, 1.0, 2.5];
        let x: Vec<f64> = t.iter().map(|t| 2.0 * t - 1.0).collect();
        let r = resample_linear(&t, &x, -0.5, 0.25, 14).unwrap();
        for (j, v) in r.iter().enumerate() {
            let tj = -0.5 + j as f64 * 0.25;
            match v {
                Some(v) => assert!((v - (2.0 * tj - 1.0)).abs() < 1e-12, "t = {tj}"),
                None => assert!(!(0.0..=2.5).contains(&tj), "t = {tj}"),
            }
        }
        assert_eq!(r.iter().filter(|v| v.is_some()).count(), 11);
    }

    #[test]
    fn refuses_unordered_time() {
        assert!(resample_linear(&[0.0, 1.0, 1.0], &[0.0; 3], 0.0, 0.1, 3).is_err());
        assert!(resample_linear(&[0.0, 1.0], &[0.0; 3], 0.0, 0.1, 3).is_err());
        assert!(resample_linear(&[0.0, 1.0], &[0.0; 2], 0.0, 0.0, 3).is_err());
    }
}
