//! The sample rate of a record given by its time column.
//!
//! The ISO 2631-1 metrics, the digital weighting filters and the Welch
//! spectra all assume equally spaced samples. A measured record that carries
//! a time column is accepted when every step `t_{i+1} − t_i` lies within
//! ±[`TIME_STEP_TOLERANCE`] of the mean step `Δt = (t_{n−1} − t_0)/(n − 1)`;
//! its sample rate is then `f_s = 1/Δt`. One percent admits times printed
//! with a few significant digits (a 1024 Hz record written with six decimals
//! has steps within ±0.05 % of the mean) and rejects a dropped sample (a
//! step of 2Δt) or a logger that changed its rate.

use super::error::ComfortError;

/// Allowed relative deviation of one time step from the mean step (1 %).
pub const TIME_STEP_TOLERANCE: f64 = 0.01;

/// Sample rate `1/Δt` (Hz) of the uniformly spaced times `time_s` (s).
///
/// # Errors
/// [`ComfortError::TooShort`] for fewer than 2 times;
/// [`ComfortError::NonFinite`] at the first non-finite time;
/// [`ComfortError::NonUniformTime`] when a step is not within
/// ±[`TIME_STEP_TOLERANCE`] of the mean step (this includes steps that do not
/// increase, and a record whose times all coincide), naming the step as
/// [`crate::dsp::irregular_step`] does: the first off the median step, so a
/// gap is named where it is.
pub fn sample_rate_from_time(time_s: &[f64]) -> Result<f64, ComfortError> {
    if time_s.len() < 2 {
        return Err(ComfortError::TooShort {
            what: "a time column".into(),
            needed: 2,
            got: time_s.len(),
        });
    }
    super::error::check_finite(time_s)?;
    let n = time_s.len();
    let mean_step_s = (time_s[n - 1] - time_s[0]) / (n - 1) as f64;
    // The check shared with measured records: the step named is the first
    // off the typical (median) step, so a gap is named where it is.
    if let Some(i) = crate::dsp::irregular_step(time_s, TIME_STEP_TOLERANCE) {
        return Err(ComfortError::NonUniformTime {
            index: i,
            t0_s: time_s[i],
            t1_s: time_s[i + 1],
            step_s: time_s[i + 1] - time_s[i],
            mean_step_s,
            tolerance: TIME_STEP_TOLERANCE,
        });
    }
    Ok(1.0 / mean_step_s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uniform_times_give_the_rate() {
        let t: Vec<f64> = (0..1001).map(|i| 2.5 + i as f64 * 1e-3).collect();
        let fs = sample_rate_from_time(&t).unwrap();
        assert!((fs - 1000.0).abs() < 1e-6, "fs = {fs}");
    }

    #[test]
    fn rounded_times_within_the_tolerance_are_accepted() {
        // 1024 Hz written with six decimals: steps of 0.000976 or 0.000977 s.
        let t: Vec<f64> = (0..5000)
            .map(|i| (i as f64 / 1024.0 * 1e6).round() / 1e6)
            .collect();
        let fs = sample_rate_from_time(&t).unwrap();
        assert!((fs - 1024.0).abs() < 1e-3, "fs = {fs}");
    }

    #[test]
    fn a_dropped_sample_is_found() {
        let mut t: Vec<f64> = (0..1000).map(|i| i as f64 * 0.01).collect();
        t.remove(40); // step 39 → 40 is now 0.02 s
        match sample_rate_from_time(&t).unwrap_err() {
            ComfortError::NonUniformTime { index, step_s, .. } => {
                assert_eq!(index, 39);
                assert!((step_s - 0.02).abs() < 1e-12);
            }
            e => panic!("unexpected {e:?}"),
        }
    }

    #[test]
    fn a_long_gap_is_named_where_it_is_not_at_the_first_row() {
        // 3 s at 1 kHz with 100 samples missing after sample 1500: the mean
        // step is 3.4 % long, so every step is off the mean; the gap is step 1500.
        let mut t: Vec<f64> = (0..3001).map(|i| i as f64 * 1e-3).collect();
        t.drain(1501..1601);
        match sample_rate_from_time(&t).unwrap_err() {
            ComfortError::NonUniformTime { index, step_s, .. } => {
                assert_eq!(index, 1500);
                assert!((step_s - 0.101).abs() < 1e-9, "{step_s}");
            }
            e => panic!("unexpected {e:?}"),
        }
    }

    #[test]
    fn a_step_just_outside_the_tolerance_fails_and_just_inside_passes() {
        // 11 samples; one step deviates by ±δ from 1 ms, the next compensates,
        // so the mean step stays 1 ms.
        let with = |delta: f64| {
            let mut t: Vec<f64> = (0..11).map(|i| i as f64 * 1e-3).collect();
            t[5] += delta * 1e-3;
            sample_rate_from_time(&t)
        };
        assert!(with(0.009).is_ok());
        assert!(matches!(
            with(0.011),
            Err(ComfortError::NonUniformTime { index: 4, .. })
        ));
    }

    #[test]
    fn decreasing_constant_and_short_times_fail() {
        assert!(matches!(
            sample_rate_from_time(&[0.0, 0.001, 0.0005, 0.003]),
            Err(ComfortError::NonUniformTime { .. })
        ));
        assert!(matches!(
            sample_rate_from_time(&[3.0, 2.0, 1.0]),
            Err(ComfortError::NonUniformTime { index: 0, .. })
        ));
        assert!(matches!(
            sample_rate_from_time(&[1.0, 1.0, 1.0]),
            Err(ComfortError::NonUniformTime { index: 0, .. })
        ));
        assert!(matches!(
            sample_rate_from_time(&[1.0]),
            Err(ComfortError::TooShort {
                needed: 2,
                got: 1,
                ..
            })
        ));
        assert!(matches!(
            sample_rate_from_time(&[0.0, f64::NAN, 2.0]),
            Err(ComfortError::NonFinite { index: 1, .. })
        ));
    }
}
