//! Value parsers for numeric options: clap calls them while it reads the
//! command line, so a bad value is refused with the option's name as the
//! user typed it, exit code 2, before any file is read or folder made.
//! Every numeric option also takes negative numbers as values
//! (`allow_negative_numbers`), so `--speed-kmh -15` says "must be positive"
//! instead of "unexpected argument".

use trackride::study::StepError;

use crate::usage::UsageError;

/// Most points of a frequency-response sweep (`frf --points`).
pub const MAX_FRF_POINTS: usize = 100_000;

fn number(s: &str) -> Result<f64, String> {
    let v: f64 = s
        .trim()
        .parse()
        .map_err(|_| format!("`{s}` is not a number"))?;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(format!("`{s}`: must be a finite number"))
    }
}

/// A finite number > 0, refused as "must be positive, got S" (or "`S`
/// is not a number", "`S`: must be a finite number").
pub fn positive(s: &str) -> Result<f64, String> {
    let v = number(s)?;
    if v > 0.0 {
        Ok(v)
    } else {
        Err(format!("must be positive, got {}", s.trim()))
    }
}

/// A time window `START,END` in seconds: two finite numbers, `0 ≤ START <
/// END` (where the window falls on the record is checked by the command).
pub fn time_window_s(s: &str) -> Result<(f64, f64), String> {
    let Some((a, b)) = s.split_once(',') else {
        return Err(format!("`{s}`: give START,END in seconds, e.g. 5,60"));
    };
    let (start, end) = (number(a)?, number(b)?);
    if start < 0.0 {
        return Err(format!("`{s}`: the start must not be negative"));
    }
    if end <= start {
        return Err(format!("`{s}`: the end must come after the start"));
    }
    Ok((start, end))
}

/// Slowest vehicle speed accepted, km/h (a course at 0.1 km/h already
/// takes minutes of simulated time per metre of wheelbase).
pub const MIN_SPEED_KMH: f64 = 0.1;

/// Fastest vehicle speed accepted, km/h.
pub const MAX_SPEED_KMH: f64 = 500.0;

/// A vehicle speed, km/h: [`MIN_SPEED_KMH`] to [`MAX_SPEED_KMH`].
pub fn speed_kmh(s: &str) -> Result<f64, String> {
    let v = positive(s)?;
    if (MIN_SPEED_KMH..=MAX_SPEED_KMH).contains(&v) {
        Ok(v)
    } else {
        Err(format!(
            "must be {MIN_SPEED_KMH} to {MAX_SPEED_KMH} km/h, got {}",
            s.trim()
        ))
    }
}

/// A frequency, Hz: 0.001 to 10,000.
pub fn frequency_hz(s: &str) -> Result<f64, String> {
    let v = positive(s)?;
    if (1e-3..=1e4).contains(&v) {
        Ok(v)
    } else {
        Err(format!("must be 0.001 to 10000 Hz, got {}", s.trim()))
    }
}

/// A step the engine refuses ([`trackride::study::check_step`]), as the
/// `--dt-s` usage error; a failed modal analysis stays the engine's error.
pub fn dt_error(e: StepError) -> anyhow::Error {
    let message = match &e {
        StepError::FilterRate {
            dt_s,
            min_rate_hz,
            max_dt_s,
        } => format!(
            "--dt-s {dt_s}: the absorbed-power filter needs a sample rate of at least {min_rate_hz} Hz: use --dt-s ≤ {max_dt_s} s"
        ),
        StepError::TooCoarse { dt_s, limit } => format!(
            "--dt-s {dt_s}: too coarse for the vehicle's highest mode at {:.2} Hz: {} samples per period need --dt-s ≤ {:.3e} s (or leave --dt-s out to choose it)",
            limit.f_max_hz,
            trackride::sim::MIN_SAMPLES_PER_PERIOD,
            limit.dt_max_s
        ),
        StepError::Modal(m) => return m.clone().into(),
    };
    UsageError(message).into()
}

/// Points of a frequency sweep: 2 to [`MAX_FRF_POINTS`].
pub fn sweep_points(s: &str) -> Result<usize, String> {
    let n: usize = s
        .trim()
        .parse()
        .map_err(|_| format!("`{s}` is not a whole number"))?;
    if (2..=MAX_FRF_POINTS).contains(&n) {
        Ok(n)
    } else {
        Err(format!("must be 2 to {MAX_FRF_POINTS}, got {n}"))
    }
}

/// A memory budget in GiB: positive, at most 1024.
pub fn memory_gib(s: &str) -> Result<f64, String> {
    let v = positive(s)?;
    if v <= 1024.0 {
        Ok(v)
    } else {
        Err(format!("must be at most 1024 GiB, got {}", s.trim()))
    }
}

/// The names of a comma-separated list option (`--channels`, `--outputs`)
/// as given: each trimmed, empty items dropped, repeats kept once, in order.
/// An option not given is an empty list; one given with no name in it
/// (`--channels ,`) is refused rather than read as "not given".
///
/// # Errors
/// [`UsageError`] `"{flag} {value}: no name in the list"` for a list of
/// empty items.
pub fn name_list<'a>(flag: &str, given: &'a [String]) -> Result<Vec<&'a str>, UsageError> {
    let mut names: Vec<&str> = Vec::with_capacity(given.len());
    for n in given.iter().map(|s| s.trim()).filter(|s| !s.is_empty()) {
        if !names.contains(&n) {
            names.push(n);
        }
    }
    if names.is_empty() && !given.is_empty() {
        return Err(UsageError(format!(
            "{flag} {:?}: no name in the list; give NAME,... (`trackride channels` lists them)",
            given.join(",")
        )));
    }
    Ok(names)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parsers_accept_and_refuse() {
        assert_eq!(positive("15"), Ok(15.0));
        assert_eq!(positive(" 1e-3 "), Ok(1e-3));
        for bad in [
            "0", "-15", "nan", "inf", "-inf", "", "abc", "1e999", "-1", "w",
        ] {
            assert!(positive(bad).is_err(), "{bad}");
        }
        assert_eq!(positive("-6").unwrap_err(), "must be positive, got -6");
        assert_eq!(sweep_points("300"), Ok(300));
        for bad in ["0", "1", "-3", "100000000", "2.5"] {
            assert!(sweep_points(bad).is_err(), "{bad}");
        }
        assert_eq!(memory_gib("4"), Ok(4.0));
        assert_eq!(speed_kmh("15"), Ok(15.0));
        for bad in ["1e-320", "0.0001", "1e6", "-inf"] {
            assert!(speed_kmh(bad).is_err(), "{bad}");
        }
        assert!(frequency_hz("1e-300").unwrap_err().contains("got 1e-300"));
        assert!(memory_gib("2048").is_err());
    }

    #[test]
    fn name_lists_trim_drop_empties_and_refuse_a_list_of_nothing() {
        let given = |v: &[&str]| v.iter().map(|s| s.to_string()).collect::<Vec<_>>();
        assert!(name_list("--channels", &[]).unwrap().is_empty());
        let g = given(&[" accel_seat", "", "pitch_rate", "accel_seat"]);
        assert_eq!(
            name_list("--channels", &g).unwrap(),
            ["accel_seat", "pitch_rate"]
        );
        let e = name_list("--outputs", &given(&["", " "])).unwrap_err();
        assert!(
            e.0.starts_with("--outputs \", \": no name in the list"),
            "{}",
            e.0
        );
    }
}
