//! Errors of the comfort functions.

use thiserror::Error;

/// Why a comfort function refused its input.
///
/// Every public function of [`crate::comfort`] checks its input before it
/// computes, so no metric is ever derived from a NaN, an infinity, a
/// meaningless sample rate or an unevenly sampled record.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum ComfortError {
    /// The signal has fewer samples than the method needs.
    #[error("{what}: {got} samples given, at least {needed} needed")]
    TooShort {
        /// What needs the samples, e.g. "running RMS over 1 s at 1000 Hz".
        what: String,
        /// Minimum number of samples.
        needed: usize,
        /// Number of samples given.
        got: usize,
    },
    /// A sample is NaN or infinite.
    #[error("sample {index} is not finite ({value})")]
    NonFinite {
        /// 0-based index of the first non-finite sample.
        index: usize,
        /// Its value.
        value: f64,
    },
    /// The sample rate is not finite and positive, or too low for the method.
    #[error("sample rate {fs_hz} Hz: {reason}")]
    BadSampleRate {
        /// The sample rate given, Hz.
        fs_hz: f64,
        /// Why it is refused.
        reason: String,
    },
    /// A time vector does not increase in equal steps (within
    /// [`TIME_STEP_TOLERANCE`](super::signal::TIME_STEP_TOLERANCE) of the mean step).
    #[error(
        "time is not uniformly sampled: step {index} → {} ({t0_s} s → {t1_s} s) is {} s, \
         the mean step is {} s (allowed ±{} %)",
        index + 1,
        significant(*step_s),
        significant(*mean_step_s),
        tolerance * 100.0
    )]
    NonUniformTime {
        /// 0-based index of the first sample of the offending step.
        index: usize,
        /// Time of sample `index`, s.
        t0_s: f64,
        /// Time of sample `index + 1`, s.
        t1_s: f64,
        /// The step `t1 − t0`, s.
        step_s: f64,
        /// Mean step `(t_last − t_first)/(n − 1)`, s.
        mean_step_s: f64,
        /// Allowed relative deviation of a step from the mean step.
        tolerance: f64,
    },
    /// Two inputs that belong together differ in length.
    #[error("{what}: lengths differ ({a} and {b})")]
    LengthMismatch {
        /// Which inputs.
        what: &'static str,
        /// First length.
        a: usize,
        /// Second length.
        b: usize,
    },
    /// A parameter is out of range.
    #[error("{name} = {value}: {reason}")]
    BadParameter {
        /// Parameter name.
        name: &'static str,
        /// Its value.
        value: f64,
        /// Why it is refused.
        reason: String,
    },
}

/// `x` rounded to six significant digits, for messages (no float noise).
fn significant(x: f64) -> f64 {
    format!("{x:.5e}").parse().unwrap_or(x)
}

/// [`ComfortError::BadSampleRate`] unless `fs_hz` is finite and positive.
pub(crate) fn check_sample_rate(fs_hz: f64) -> Result<(), ComfortError> {
    if fs_hz.is_finite() && fs_hz > 0.0 {
        Ok(())
    } else {
        Err(ComfortError::BadSampleRate {
            fs_hz,
            reason: "must be finite and positive".into(),
        })
    }
}

/// [`ComfortError::NonFinite`] at the first NaN or infinite sample.
pub(crate) fn check_finite(x: &[f64]) -> Result<(), ComfortError> {
    for (index, &value) in x.iter().enumerate() {
        if !value.is_finite() {
            return Err(ComfortError::NonFinite { index, value });
        }
    }
    Ok(())
}

/// `signal` checked for a non-empty `window` inside it and finite samples.
///
/// # Errors
/// [`ComfortError::BadParameter`] (`window end`) for an empty window or one
/// past the end; [`ComfortError::NonFinite`].
pub(crate) fn check_signal_window(
    signal: &[f64],
    window: &std::ops::Range<usize>,
) -> Result<(), ComfortError> {
    if window.start >= window.end || window.end > signal.len() {
        return Err(ComfortError::BadParameter {
            name: "window end",
            value: window.end as f64,
            reason: format!(
                "window {}..{} is empty or longer than the {} samples",
                window.start,
                window.end,
                signal.len()
            ),
        });
    }
    check_finite(signal)
}

/// A one-sided PSD checked: as many densities as frequencies, a finite
/// positive resolution `df_hz`, finite densities.
///
/// # Errors
/// [`ComfortError::LengthMismatch`], [`ComfortError::BadParameter`]
/// (`df_hz`), [`ComfortError::NonFinite`].
pub(crate) fn check_psd(freq_hz: &[f64], density: &[f64], df_hz: f64) -> Result<(), ComfortError> {
    if freq_hz.len() != density.len() {
        return Err(ComfortError::LengthMismatch {
            what: "PSD frequencies and densities",
            a: freq_hz.len(),
            b: density.len(),
        });
    }
    if !(df_hz.is_finite() && df_hz > 0.0) {
        return Err(ComfortError::BadParameter {
            name: "df_hz",
            value: df_hz,
            reason: "must be finite and positive".into(),
        });
    }
    check_finite(density)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sample_rate_must_be_finite_and_positive() {
        assert!(check_sample_rate(1000.0).is_ok());
        for fs_hz in [0.0, -1.0, f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            assert!(matches!(
                check_sample_rate(fs_hz),
                Err(ComfortError::BadSampleRate { .. })
            ));
        }
    }

    #[test]
    fn first_non_finite_sample_is_named() {
        let x = [0.0, 1.0, f64::NEG_INFINITY, f64::NAN];
        assert_eq!(
            check_finite(&x),
            Err(ComfortError::NonFinite {
                index: 2,
                value: f64::NEG_INFINITY
            })
        );
        assert!(check_finite(&x[..2]).is_ok());
        let e = check_finite(&[f64::NAN]).unwrap_err();
        assert_eq!(e.to_string(), "sample 0 is not finite (NaN)");
    }

    #[test]
    fn non_uniform_time_message_carries_the_numbers() {
        let e = ComfortError::NonUniformTime {
            index: 4,
            t0_s: 0.004,
            t1_s: 0.006,
            step_s: 0.002,
            mean_step_s: 0.001,
            tolerance: 0.01,
        };
        assert_eq!(
            e.to_string(),
            "time is not uniformly sampled: step 4 → 5 (0.004 s → 0.006 s) is 0.002 s, \
             the mean step is 0.001 s (allowed ±1 %)"
        );
        assert_eq!(significant(0.0010003334444814939), 0.00100033);
        assert_eq!(significant(-2.5e-7), -2.5e-7);
    }
}
