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
//!
//! [`irregular_step`] is the one check of uniform sampling shared by every
//! reader of a record with a time column (`trackride compare` records and
//! `trackride comfort --signal`).

use super::error::{DspError, check_finite};

/// The step `t[i] → t[i+1]` (its index `i`) that breaks uniform sampling, or
/// `None` when the times are uniform: the mean step
/// `Δt = (t_{n−1} − t_0)/(n − 1)` is positive and every step lies within
/// `±tolerance · Δt` of it (`tolerance` is a fraction, e.g. 0.01).
///
/// When they are not uniform, the step named is the first that differs by
/// more than `tolerance` from the **median** step (the typical one), so a gap
/// is named where it is even when it moves the mean so far that every step
/// differs from the mean; when no step differs from the median that much
/// (or the median step is not positive), the first step outside the
/// tolerance of the mean. A step that does not increase, a non-finite time
/// and a record whose times all coincide are never uniform. Fewer than two
/// times are uniform (there is no step).
pub fn irregular_step(time_s: &[f64], tolerance: f64) -> Option<usize> {
    let n = time_s.len();
    if n < 2 {
        return None;
    }
    let mean = (time_s[n - 1] - time_s[0]) / (n - 1) as f64;
    // Written so that a NaN or non-positive mean fails every step.
    let near = |step: f64, reference: f64| {
        reference > 0.0 && (step - reference).abs() <= tolerance * reference
    };
    let first_off_mean = (0..n - 1).find(|&i| !near(time_s[i + 1] - time_s[i], mean))?;
    let mut steps: Vec<f64> = time_s.windows(2).map(|w| w[1] - w[0]).collect();
    let mid = steps.len() / 2;
    let median = *steps.select_nth_unstable_by(mid, f64::total_cmp).1;
    let first_off_median = (0..n - 1).find(|&i| !near(time_s[i + 1] - time_s[i], median));
    Some(first_off_median.unwrap_or(first_off_mean))
}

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
    fn a_gap_is_named_where_it_is() {
        // 1 kHz with 30 samples missing after sample 500: the gap moves the
        // mean step by 1.5 %, so every step differs from the mean by more than
        // 1 %, but only the gap differs from the median.
        let mut t: Vec<f64> = (0..2000).map(|i| i as f64 * 1e-3).collect();
        t.drain(501..531);
        assert_eq!(irregular_step(&t, 0.01), Some(500));
        // Uniform, jittered within the tolerance, and too short to judge.
        let u: Vec<f64> = (0..100)
            .map(|i| i as f64 * 0.005 + if i % 2 == 0 { 1e-5 } else { 0.0 })
            .collect();
        assert_eq!(irregular_step(&u, 0.01), None);
        assert_eq!(irregular_step(&[1.0], 0.01), None);
        // One late sample: the step to it and the one after are off.
        let mut v: Vec<f64> = (0..50).map(|i| i as f64).collect();
        v[20] += 0.5;
        assert_eq!(irregular_step(&v, 0.01), Some(19));
        // Coinciding, decreasing and non-finite times.
        assert_eq!(irregular_step(&[2.0, 2.0, 2.0], 0.01), Some(0));
        assert_eq!(irregular_step(&[3.0, 2.0, 1.0], 0.01), Some(0));
        assert_eq!(irregular_step(&[0.0, 1.0, 1.0, 3.0], 0.01), Some(1));
        assert_eq!(irregular_step(&[0.0, f64::NAN, 2.0], 0.01), Some(0));
    }

    #[test]
    fn refuses_unordered_time() {
        assert!(resample_linear(&[0.0, 1.0, 1.0], &[0.0; 3], 0.0, 0.1, 3).is_err());
        assert!(resample_linear(&[0.0, 1.0], &[0.0; 3], 0.0, 0.1, 3).is_err());
        assert!(resample_linear(&[0.0, 1.0], &[0.0; 2], 0.0, 0.0, 3).is_err());
    }
}
