//! Errors of the signal-processing functions.

use thiserror::Error;

/// Why a signal-processing function refused its input.
///
/// Every function of [`crate::dsp`] checks its input before it computes, so a
/// result never holds a value derived from a NaN, an infinity or a meaningless
/// sample rate.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum DspError {
    /// The signal (or window, or segment) has fewer samples than the method needs.
    #[error("signal too short: {needed} samples needed, {got} given")]
    TooShort {
        /// Minimum number of samples.
        needed: usize,
        /// Number of samples given.
        got: usize,
    },
    /// A sample is NaN or infinite.
    #[error("sample {index} of signal `{signal}` is not finite")]
    NonFinite {
        /// Which input: `"x"` for the first (or only) signal, `"y"` for the second.
        signal: &'static str,
        /// Index of the first non-finite sample.
        index: usize,
    },
    /// The sample rate is not a finite positive number.
    #[error("sample rate {fs_hz} Hz is not finite and positive")]
    BadSampleRate {
        /// The sample rate given, Hz.
        fs_hz: f64,
    },
    /// Two signals that must be sampled together have different lengths.
    #[error("signals differ in length: {a} and {b} samples")]
    LengthMismatch {
        /// Length of the first signal.
        a: usize,
        /// Length of the second signal.
        b: usize,
    },
    /// The requested Welch segment length does not fit the signal.
    #[error(
        "segment length {segment_len} is not usable for a signal of {signal_len} samples \
         (must be at least {min} and at most the signal length)"
    )]
    BadSegment {
        /// The segment length asked for.
        segment_len: usize,
        /// The signal length.
        signal_len: usize,
        /// The smallest segment length accepted.
        min: usize,
    },
    /// The Welch overlap fraction is not in `[0, 1)`, or leaves no step between segments.
    #[error(
        "overlap {overlap} is not a fraction in [0, 1) that leaves a step of at least one sample"
    )]
    BadOverlap {
        /// The overlap fraction given.
        overlap: f64,
    },
    /// A filter cannot be built as asked (corner frequencies out of order or
    /// not below the Nyquist frequency).
    #[error("filter: {reason}")]
    BadFilter {
        /// What is wrong, with the numbers.
        reason: String,
    },
    /// A lag range or time grid that cannot be used.
    #[error("{reason}")]
    BadRange {
        /// What is wrong, with the numbers.
        reason: String,
    },
}

/// [`DspError::BadSampleRate`] unless `fs_hz` is finite and positive.
pub(crate) fn check_sample_rate(fs_hz: f64) -> Result<(), DspError> {
    if fs_hz.is_finite() && fs_hz > 0.0 {
        Ok(())
    } else {
        Err(DspError::BadSampleRate { fs_hz })
    }
}

/// [`DspError::NonFinite`] at the first NaN or infinite sample of `x`.
pub(crate) fn check_finite(x: &[f64], signal: &'static str) -> Result<(), DspError> {
    for (index, v) in x.iter().enumerate() {
        if !v.is_finite() {
            return Err(DspError::NonFinite { signal, index });
        }
    }
    Ok(())
}

/// [`DspError::TooShort`] if `x` has fewer than `needed` samples.
pub(crate) fn check_len(x: &[f64], needed: usize) -> Result<(), DspError> {
    if x.len() < needed {
        Err(DspError::TooShort {
            needed,
            got: x.len(),
        })
    } else {
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sample_rate_must_be_finite_and_positive() {
        assert!(check_sample_rate(1.0).is_ok());
        for fs_hz in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            assert!(matches!(
                check_sample_rate(fs_hz),
                Err(DspError::BadSampleRate { .. })
            ));
        }
    }

    #[test]
    fn first_non_finite_sample_is_named() {
        let x = [0.0, 1.0, f64::INFINITY, f64::NAN];
        assert_eq!(
            check_finite(&x, "y"),
            Err(DspError::NonFinite {
                signal: "y",
                index: 2
            })
        );
        assert!(check_finite(&x[..2], "x").is_ok());
    }

    #[test]
    fn messages_carry_the_numbers() {
        let e = DspError::TooShort { needed: 16, got: 3 };
        assert_eq!(
            e.to_string(),
            "signal too short: 16 samples needed, 3 given"
        );
        let e = DspError::LengthMismatch { a: 4, b: 5 };
        assert!(e.to_string().contains("4 and 5"));
    }
}
