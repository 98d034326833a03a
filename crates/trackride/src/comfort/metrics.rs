//! ISO 2631-1:1997 evaluation of a frequency-weighted acceleration `a_w(t)`
//! sampled at `f_s` (samples `x_0 … x_{n−1}`, duration `T = n / f_s`):
//!
//! - weighted RMS (basic method, Eq. 1): `a_w = √((1/T) ∫ a_w²(t) dt)`
//!   `= √((1/n) Σ x_i²)`, m/s²;
//! - crest factor (clause 6.2.1): `max |x_i| / a_w`; the basic method is
//!   normally sufficient for crest factors up to 9;
//! - running RMS with linear integration (clause 6.3.1, Eq. 2):
//!   `a_w(t₀) = √((1/τ) ∫_{t₀−τ}^{t₀} a_w²(t) dt)`, integration time
//!   `τ = 1 s`, evaluated at every sample `t₀` with a full window of
//!   `L = round(τ f_s)` samples; the maximum transient vibration value
//!   `MTVV = max a_w(t₀)` (Eq. 4);
//! - fourth-power vibration dose value (clause 6.3.2, Eq. 5):
//!   `VDV = (∫ a_w⁴(t) dt)^{1/4} = (Σ x_i⁴ / f_s)^{1/4}`, m/s^1.75;
//! - the additional evaluation is to be reported besides `a_w` (clause
//!   6.3.3) when the crest factor exceeds 9, or `MTVV / a_w > 1.5`, or
//!   `VDV / (a_w T^{1/4}) > 1.75`;
//! - the vector sum over axes `a_v = √(k_x² a_wx² + k_y² a_wy² + k_z² a_wz²)`
//!   with `k = (1, 1, 1)` for comfort (clause 8) and `(1.4, 1.4, 1)` for
//!   health (seated, clause 7);
//! - the likely comfort reaction of Annex C (C.2.3), whose ranges overlap.
//!
//! For a sine of amplitude `A` (of the weighted signal) over whole periods:
//! `a_w = A/√2`, crest factor `√2`, `MTVV = a_w` and
//! `VDV = A (3T/8)^{1/4}` (the mean of `sin⁴` is 3/8), so
//! `VDV / (a_w T^{1/4}) = √2 (3/8)^{1/4} ≈ 1.107`.

use serde::Serialize;
use std::ops::Range;

use super::error::{ComfortError, check_finite, check_sample_rate, check_signal_window};
use super::iso2631::{Weighting, WeightingFilter};

/// Integration time of the running RMS, s (clause 6.3.1: "1 s recommended").
pub const RUNNING_RMS_INTEGRATION_TIME_S: f64 = 1.0;

/// Crest factor above which the basic method may not be sufficient (clause 6.2.1).
pub const CREST_FACTOR_LIMIT: f64 = 9.0;

/// `MTVV / a_w` above which the additional evaluation is reported (clause 6.3.3).
pub const MTVV_RATIO_LIMIT: f64 = 1.5;

/// `VDV / (a_w T^{1/4})` above which the additional evaluation is reported (clause 6.3.3).
pub const VDV_RATIO_LIMIT: f64 = 1.75;

/// Root mean square `√((1/n) Σ x_i²)`, in the signal's unit.
///
/// # Errors
/// [`ComfortError::TooShort`] for an empty signal; [`ComfortError::NonFinite`].
pub fn rms(x: &[f64]) -> Result<f64, ComfortError> {
    check_nonempty(x, "RMS")?;
    check_finite(x)?;
    Ok(rms_unchecked(x))
}

fn rms_unchecked(x: &[f64]) -> f64 {
    let mut sum = 0.0;
    for &v in x {
        sum += v * v;
    }
    (sum / x.len() as f64).sqrt()
}

fn check_nonempty(x: &[f64], what: &str) -> Result<(), ComfortError> {
    if x.is_empty() {
        Err(ComfortError::TooShort {
            what: what.into(),
            needed: 1,
            got: 0,
        })
    } else {
        Ok(())
    }
}

/// Crest factor `max |x_i| / rms`; `None` for an all-zero signal.
///
/// # Errors
/// As [`rms`].
pub fn crest_factor(x: &[f64]) -> Result<Option<f64>, ComfortError> {
    let r = rms(x)?;
    let mut peak: f64 = 0.0;
    for &v in x {
        peak = peak.max(v.abs());
    }
    Ok((r > 0.0).then(|| peak / r))
}

/// Fourth-power vibration dose value `(Σ x_i⁴ / f_s)^{1/4}` (Eq. 5), m/s^1.75
/// for `x` in m/s².
///
/// # Errors
/// [`ComfortError::BadSampleRate`]; [`ComfortError::TooShort`] for an empty
/// signal; [`ComfortError::NonFinite`].
pub fn vdv(x: &[f64], fs_hz: f64) -> Result<f64, ComfortError> {
    check_sample_rate(fs_hz)?;
    check_nonempty(x, "VDV")?;
    check_finite(x)?;
    Ok(vdv_unchecked(x, fs_hz))
}

fn vdv_unchecked(x: &[f64], fs_hz: f64) -> f64 {
    let mut sum = 0.0;
    for &v in x {
        let v2 = v * v;
        sum += v2 * v2;
    }
    (sum / fs_hz).powf(0.25)
}

/// The running RMS of a signal (Eq. 2, linear integration).
#[derive(Clone, Debug, PartialEq)]
pub struct RunningRms {
    /// Integration time τ, s.
    pub integration_time_s: f64,
    /// Window length `L = round(τ f_s)`, samples.
    pub window_len: usize,
    /// Sample rate, Hz.
    pub fs_hz: f64,
    /// `a_w(t₀)` for `t₀` at samples `L − 1 … n − 1`: `values[j]` is the RMS of
    /// samples `j … j + L − 1`.
    pub values: Vec<f64>,
}

impl RunningRms {
    /// MTVV `= max a_w(t₀)` (Eq. 4) and the index into [`Self::values`] where it occurs (the first).
    pub fn max(&self) -> (f64, usize) {
        let mut best = (f64::NEG_INFINITY, 0);
        for (j, &v) in self.values.iter().enumerate() {
            if v > best.0 {
                best = (v, j);
            }
        }
        best
    }

    /// Time `t₀` (end of the window) of `values[j]`, s from the first sample,
    /// taking sample `i` at `i / f_s`.
    pub fn time_s(&self, j: usize) -> f64 {
        (j + self.window_len - 1) as f64 / self.fs_hz
    }
}

/// Running RMS of `x` at `fs_hz` with integration time `tau_s` (Eq. 2).
///
/// The windowed sum of squares slides by one sample at a time and is summed
/// afresh every `L` samples, so rounding does not accumulate over long records.
///
/// # Errors
/// [`ComfortError::BadSampleRate`]; [`ComfortError::BadParameter`] unless
/// `tau_s` is finite and gives a window of at least one sample;
/// [`ComfortError::TooShort`] if `x` is shorter than one window;
/// [`ComfortError::NonFinite`].
pub fn running_rms(x: &[f64], fs_hz: f64, tau_s: f64) -> Result<RunningRms, ComfortError> {
    check_sample_rate(fs_hz)?;
    let l = (tau_s * fs_hz).round();
    if !(tau_s.is_finite() && l >= 1.0) {
        return Err(ComfortError::BadParameter {
            name: "integration time",
            value: tau_s,
            reason: format!("must be finite and at least one sample (1/{fs_hz} s)"),
        });
    }
    let l = l as usize;
    if x.len() < l {
        return Err(ComfortError::TooShort {
            what: format!("a running RMS over {tau_s} s at {fs_hz} Hz"),
            needed: l,
            got: x.len(),
        });
    }
    check_finite(x)?;
    let mut values = Vec::with_capacity(x.len() - l + 1);
    let mut sum = 0.0;
    for &v in &x[..l] {
        sum += v * v;
    }
    values.push((sum / l as f64).sqrt());
    for j in 1..=x.len() - l {
        if j % l == 0 {
            sum = 0.0;
            for &v in &x[j..j + l] {
                sum += v * v;
            }
        } else {
            let (old, new) = (x[j - 1], x[j + l - 1]);
            sum += new * new - old * old;
        }
        values.push((sum.max(0.0) / l as f64).sqrt());
    }
    Ok(RunningRms {
        integration_time_s: tau_s,
        window_len: l,
        fs_hz,
        values,
    })
}

/// Whether the additional evaluation (running RMS / MTVV and VDV) is to be
/// reported besides `a_w` (clauses 6.2.1 and 6.3.3).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct AdditionalEvaluation {
    /// Crest factor of the weighted signal (`None` for an all-zero signal).
    pub crest_factor: Option<f64>,
    /// `MTVV / a_w` (`None` when `a_w = 0`).
    pub mtvv_ratio: Option<f64>,
    /// `VDV / (a_w T^{1/4})` (`None` when `a_w = 0`).
    pub vdv_ratio: Option<f64>,
}

impl AdditionalEvaluation {
    /// The crest factor exceeds [`CREST_FACTOR_LIMIT`].
    pub fn crest_factor_exceeded(&self) -> bool {
        self.crest_factor.is_some_and(|c| c > CREST_FACTOR_LIMIT)
    }

    /// `MTVV / a_w` exceeds [`MTVV_RATIO_LIMIT`].
    pub fn mtvv_ratio_exceeded(&self) -> bool {
        self.mtvv_ratio.is_some_and(|r| r > MTVV_RATIO_LIMIT)
    }

    /// `VDV / (a_w T^{1/4})` exceeds [`VDV_RATIO_LIMIT`].
    pub fn vdv_ratio_exceeded(&self) -> bool {
        self.vdv_ratio.is_some_and(|r| r > VDV_RATIO_LIMIT)
    }

    /// Any of the three: MTVV and VDV are to be reported besides `a_w`.
    pub fn required(&self) -> bool {
        self.crest_factor_exceeded() || self.mtvv_ratio_exceeded() || self.vdv_ratio_exceeded()
    }

    /// Why the additional evaluation is required (empty when it is not).
    pub fn reasons(&self) -> Vec<String> {
        let mut r = Vec::new();
        if let (true, Some(c)) = (self.crest_factor_exceeded(), self.crest_factor) {
            r.push(format!("crest factor {c:.2} > {CREST_FACTOR_LIMIT}"));
        }
        if let (true, Some(m)) = (self.mtvv_ratio_exceeded(), self.mtvv_ratio) {
            r.push(format!("MTVV/a_w = {m:.2} > {MTVV_RATIO_LIMIT}"));
        }
        if let (true, Some(v)) = (self.vdv_ratio_exceeded(), self.vdv_ratio) {
            r.push(format!("VDV/(a_w T^1/4) = {v:.2} > {VDV_RATIO_LIMIT}"));
        }
        r
    }
}

/// A likely reaction to vibration magnitudes in public transport (ISO 2631-1
/// Annex C, C.2.3), by the overall vibration total value in m/s².
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
pub enum ComfortClass {
    /// Less than 0.315 m/s².
    NotUncomfortable,
    /// 0.315 m/s² to 0.63 m/s².
    ALittleUncomfortable,
    /// 0.5 m/s² to 1 m/s².
    FairlyUncomfortable,
    /// 0.8 m/s² to 1.6 m/s².
    Uncomfortable,
    /// 1.25 m/s² to 2.5 m/s².
    VeryUncomfortable,
    /// Greater than 2 m/s².
    ExtremelyUncomfortable,
}

impl ComfortClass {
    /// The six classes, from the least to the most uncomfortable.
    pub const ALL: [ComfortClass; 6] = [
        ComfortClass::NotUncomfortable,
        ComfortClass::ALittleUncomfortable,
        ComfortClass::FairlyUncomfortable,
        ComfortClass::Uncomfortable,
        ComfortClass::VeryUncomfortable,
        ComfortClass::ExtremelyUncomfortable,
    ];

    /// The standard's wording, e.g. "a little uncomfortable".
    pub fn label(self) -> &'static str {
        match self {
            ComfortClass::NotUncomfortable => "not uncomfortable",
            ComfortClass::ALittleUncomfortable => "a little uncomfortable",
            ComfortClass::FairlyUncomfortable => "fairly uncomfortable",
            ComfortClass::Uncomfortable => "uncomfortable",
            ComfortClass::VeryUncomfortable => "very uncomfortable",
            ComfortClass::ExtremelyUncomfortable => "extremely uncomfortable",
        }
    }

    /// The range `(lo, hi)` in m/s²: `[0, 0.315)` for the first class,
    /// `(2, ∞)` for the last, closed `[lo, hi]` for the others.
    pub fn range_m_per_s2(self) -> (f64, f64) {
        match self {
            ComfortClass::NotUncomfortable => (0.0, 0.315),
            ComfortClass::ALittleUncomfortable => (0.315, 0.63),
            ComfortClass::FairlyUncomfortable => (0.5, 1.0),
            ComfortClass::Uncomfortable => (0.8, 1.6),
            ComfortClass::VeryUncomfortable => (1.25, 2.5),
            ComfortClass::ExtremelyUncomfortable => (2.0, f64::INFINITY),
        }
    }

    fn contains(self, a: f64) -> bool {
        let (lo, hi) = self.range_m_per_s2();
        match self {
            ComfortClass::NotUncomfortable => a < hi,
            ComfortClass::ExtremelyUncomfortable => a > lo,
            _ => (lo..=hi).contains(&a),
        }
    }
}

/// The comfort class(es) of a vibration total value: one, or two where the
/// standard's ranges overlap (0.5–0.63, 0.8–1, 1.25–1.6, 2–2.5 m/s²).
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct ComfortReaction {
    /// The classes whose range holds the value, least uncomfortable first.
    pub classes: Vec<ComfortClass>,
}

impl ComfortReaction {
    /// The labels joined by " / ", e.g. "a little uncomfortable / fairly uncomfortable".
    pub fn label(&self) -> String {
        let labels: Vec<&str> = self.classes.iter().map(|c| c.label()).collect();
        labels.join(" / ")
    }
}

/// The Annex C comfort reaction for the vibration total value `a_m_per_s2`.
///
/// # Errors
/// [`ComfortError::BadParameter`] unless the value is finite and non-negative.
pub fn comfort_reaction(a_m_per_s2: f64) -> Result<ComfortReaction, ComfortError> {
    if !(a_m_per_s2.is_finite() && a_m_per_s2 >= 0.0) {
        return Err(ComfortError::BadParameter {
            name: "vibration total value",
            value: a_m_per_s2,
            reason: "must be finite and non-negative".into(),
        });
    }
    let mut classes = Vec::with_capacity(2);
    for c in ComfortClass::ALL {
        if c.contains(a_m_per_s2) {
            classes.push(c);
        }
    }
    Ok(ComfortReaction { classes })
}

/// Multiplying factors of the vector sum over the x, y, z axes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AxisMultipliers {
    /// k_x.
    pub kx: f64,
    /// k_y.
    pub ky: f64,
    /// k_z.
    pub kz: f64,
}

impl AxisMultipliers {
    /// Comfort, seat surface, seated (clause 8): `(1, 1, 1)`.
    pub const COMFORT: Self = Self {
        kx: 1.0,
        ky: 1.0,
        kz: 1.0,
    };
    /// Health, seated (clause 7): `(1.4, 1.4, 1)`.
    pub const HEALTH: Self = Self {
        kx: 1.4,
        ky: 1.4,
        kz: 1.0,
    };
}

/// Vibration total value `a_v = √(k_x² a_wx² + k_y² a_wy² + k_z² a_wz²)`, in
/// the unit of the axis values.
///
/// # Errors
/// [`ComfortError::BadParameter`] for a negative or non-finite axis value or multiplier.
pub fn vector_sum(
    a_wx: f64,
    a_wy: f64,
    a_wz: f64,
    k: AxisMultipliers,
) -> Result<f64, ComfortError> {
    for (name, value) in [
        ("a_wx", a_wx),
        ("a_wy", a_wy),
        ("a_wz", a_wz),
        ("k_x", k.kx),
        ("k_y", k.ky),
        ("k_z", k.kz),
    ] {
        if !(value.is_finite() && value >= 0.0) {
            return Err(ComfortError::BadParameter {
                name,
                value,
                reason: "must be finite and non-negative".into(),
            });
        }
    }
    Ok(((k.kx * a_wx).powi(2) + (k.ky * a_wy).powi(2) + (k.kz * a_wz).powi(2)).sqrt())
}

/// The ISO 2631-1 evaluation of one weighted acceleration record.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ComfortMetrics {
    /// Weighting applied.
    pub weighting: Weighting,
    /// Sample rate, Hz.
    pub fs_hz: f64,
    /// Samples evaluated.
    pub n_samples: usize,
    /// Duration `T = n / f_s`, s.
    pub duration_s: f64,
    /// RMS of the unweighted acceleration over the same samples, m/s².
    pub unweighted_rms: f64,
    /// Frequency-weighted RMS `a_w`, m/s².
    pub a_w: f64,
    /// `max |a_w(t)|`, m/s².
    pub peak: f64,
    /// Maximum transient vibration value (1 s running RMS), m/s².
    pub mtvv: f64,
    /// End of the 1 s window of the MTVV, s from the first evaluated sample.
    pub mtvv_at_s: f64,
    /// Fourth-power vibration dose value, m/s^1.75.
    pub vdv: f64,
    /// Crest factor and ratios, and whether MTVV and VDV are to be reported.
    pub additional: AdditionalEvaluation,
    /// Annex C comfort reaction for `a_w`.
    pub comfort: ComfortReaction,
}

/// Weights `signal` (m/s², sampled at the filter's rate) by a copy of the
/// designed `filter` started at rest at sample 0, and evaluates the samples
/// in `window` (the filter runs over the whole signal before the window, so
/// its start-up transient can be skipped). `filter` itself is not changed,
/// so one design serves every record at its sample rate.
///
/// # Errors
/// [`ComfortError::BadParameter`] if `window` is empty or reaches past the
/// end; [`ComfortError::TooShort`] if the window holds less than one
/// running-RMS window (1 s); [`ComfortError::NonFinite`].
pub fn evaluate(
    signal: &[f64],
    filter: &WeightingFilter,
    window: Range<usize>,
) -> Result<ComfortMetrics, ComfortError> {
    check_signal_window(signal, &window)?;
    let (fs_hz, weighting) = (filter.fs_hz(), filter.weighting());
    let mut filter = filter.clone();
    filter.reset();
    let mut weighted = vec![0.0; window.end];
    filter.process_slice(&signal[..window.end], &mut weighted)?;
    let mut m = evaluate_weighted(&weighted[window.clone()], fs_hz, weighting)?;
    m.unweighted_rms = rms_unchecked(&signal[window]);
    Ok(m)
}

/// Evaluates an already weighted acceleration `a_w` (m/s²) sampled at
/// `fs_hz`; `weighting` only labels the result. `unweighted_rms` is set to NaN
/// (unknown here; [`evaluate`] fills it in).
///
/// # Errors
/// [`ComfortError::BadSampleRate`]; [`ComfortError::TooShort`] if `a_w` is
/// shorter than one running-RMS window; [`ComfortError::NonFinite`].
pub fn evaluate_weighted(
    a_w: &[f64],
    fs_hz: f64,
    weighting: Weighting,
) -> Result<ComfortMetrics, ComfortError> {
    let run = running_rms(a_w, fs_hz, RUNNING_RMS_INTEGRATION_TIME_S)?;
    let n = a_w.len();
    let duration_s = n as f64 / fs_hz;
    let aw = rms_unchecked(a_w);
    let mut peak: f64 = 0.0;
    for &v in a_w {
        peak = peak.max(v.abs());
    }
    let (mtvv, j) = run.max();
    let vdv = vdv_unchecked(a_w, fs_hz);
    let positive = aw > 0.0;
    let additional = AdditionalEvaluation {
        crest_factor: positive.then(|| peak / aw),
        mtvv_ratio: positive.then(|| mtvv / aw),
        vdv_ratio: positive.then(|| vdv / (aw * duration_s.powf(0.25))),
    };
    Ok(ComfortMetrics {
        weighting,
        fs_hz,
        n_samples: n,
        duration_s,
        unweighted_rms: f64::NAN,
        a_w: aw,
        peak,
        mtvv,
        mtvv_at_s: run.time_s(j),
        vdv,
        additional,
        comfort: comfort_reaction(aw)?,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::{SQRT_2, TAU};

    fn close(a: f64, b: f64, rel: f64) -> bool {
        (a - b).abs() <= rel * b.abs()
    }

    /// `A cos(2π f i / fs)`, i = 0 … n−1 (peaks sampled at i = 0).
    fn cosine(a: f64, f: f64, fs: f64, n: usize) -> Vec<f64> {
        (0..n)
            .map(|i| a * (TAU * f * i as f64 / fs).cos())
            .collect()
    }

    #[test]
    fn sine_has_the_textbook_metrics() {
        let (a, f, fs, t) = (1.7, 4.0, 1000.0, 10.0);
        let x = cosine(a, f, fs, (t * fs) as usize);
        let m = evaluate_weighted(&x, fs, Weighting::Wk).unwrap();
        assert!(close(m.a_w, a / SQRT_2, 1e-12), "a_w = {}", m.a_w);
        assert!(close(m.peak, a, 1e-12));
        assert!(close(m.additional.crest_factor.unwrap(), SQRT_2, 1e-12));
        // Every 1 s window holds four whole periods.
        assert!(close(m.mtvv, a / SQRT_2, 1e-10), "MTVV = {}", m.mtvv);
        assert!(close(m.additional.mtvv_ratio.unwrap(), 1.0, 1e-10));
        // VDV = A (3T/8)^¼.
        assert!(
            close(m.vdv, a * (3.0 * t / 8.0).powf(0.25), 1e-12),
            "VDV = {}",
            m.vdv
        );
        let vdv_ratio = SQRT_2 * (3.0f64 / 8.0).powf(0.25);
        assert!(close(m.additional.vdv_ratio.unwrap(), vdv_ratio, 1e-12));
        assert!(!m.additional.required());
        assert!(m.additional.reasons().is_empty());
        assert_eq!(m.duration_s, t);
        assert!(m.unweighted_rms.is_nan());
        // 1.2 m/s²: "uncomfortable".
        assert_eq!(m.comfort.classes, vec![ComfortClass::Uncomfortable]);
    }

    #[test]
    fn vdv_scales_with_the_fourth_root_of_time_and_linearly_with_amplitude() {
        let fs = 500.0;
        let x1 = cosine(1.0, 5.0, fs, 5000);
        let x2 = cosine(3.0, 5.0, fs, 80_000);
        let v1 = vdv(&x1, fs).unwrap();
        let v2 = vdv(&x2, fs).unwrap();
        // 16× the duration, 3× the amplitude: 3 · 16^¼ = 6.
        assert!(close(v2 / v1, 6.0, 1e-12), "{}", v2 / v1);
    }

    #[test]
    fn running_rms_and_mtvv_of_a_burst() {
        // 5 s of rest, a 0.5 s burst of amplitude B at 4 Hz, 5 s of rest.
        let (b, fs) = (2.0, 1000.0);
        let mut x = vec![0.0; 5000];
        x.extend(cosine(b, 4.0, fs, 500));
        x.extend(vec![0.0; 5000]);
        let run = running_rms(&x, fs, 1.0).unwrap();
        assert_eq!(run.window_len, 1000);
        assert_eq!(run.values.len(), x.len() - 999);
        // Before the burst the running RMS is zero; a window holding all of it
        // gives (B/√2)·√(0.5 s / 1 s) = B/2.
        assert_eq!(run.values[3000], 0.0);
        let (mtvv, j) = run.max();
        assert!(close(mtvv, b / 2.0, 1e-12), "MTVV = {mtvv}");
        let t = run.time_s(j);
        assert!((5.499..=5.9995).contains(&t), "MTVV at {t} s");
        // Window 4.25–5.249 s: the first quarter second (one period) of the burst.
        let quarter = run.values[4250];
        assert!(
            close(quarter, b / SQRT_2 * 0.25f64.sqrt(), 1e-12),
            "{quarter}"
        );
        let m = evaluate_weighted(&x, fs, Weighting::Wk).unwrap();
        // a_w = (B/√2)√(0.5/10.5): MTVV/a_w = √10.5 ≈ 3.24 > 1.5.
        let ratio = m.additional.mtvv_ratio.unwrap();
        assert!(close(ratio, 10.5f64.sqrt(), 1e-9), "{ratio}");
        assert!(m.additional.mtvv_ratio_exceeded() && m.additional.required());
        assert!(m.additional.reasons()[0].starts_with("MTVV/a_w = 3.24"));
    }

    #[test]
    fn running_rms_does_not_drift_over_a_long_record() {
        // Large then small: a sliding sum without resummation would keep the
        // rounding of the large part.
        let fs = 100.0;
        let mut x = cosine(1e4, 1.0, fs, 10_000);
        x.extend(cosine(1e-3, 1.0, fs, 10_000));
        let run = running_rms(&x, fs, 1.0).unwrap();
        let last = *run.values.last().unwrap();
        assert!(close(last, 1e-3 / SQRT_2, 1e-9), "{last}");
    }

    #[test]
    fn shocks_trigger_the_additional_evaluation() {
        // A quiet sine with one large spike: crest factor and VDV ratio high.
        let fs = 1000.0;
        let mut x = cosine(0.1, 3.0, fs, 20_000);
        x[10_000] = 10.0;
        let m = evaluate_weighted(&x, fs, Weighting::Wk).unwrap();
        assert!(m.additional.crest_factor_exceeded());
        assert!(m.additional.vdv_ratio_exceeded(), "{:?}", m.additional);
        assert!(m.additional.required());
        let reasons = m.additional.reasons();
        assert!(reasons.iter().any(|r| r.starts_with("crest factor")));
        assert!(reasons.iter().any(|r| r.starts_with("VDV/(a_w T^1/4)")));
    }

    #[test]
    fn thresholds_are_strict_inequalities() {
        let at = AdditionalEvaluation {
            crest_factor: Some(9.0),
            mtvv_ratio: Some(1.5),
            vdv_ratio: Some(1.75),
        };
        assert!(!at.required());
        let above = AdditionalEvaluation {
            crest_factor: Some(9.0 + 1e-9),
            ..at
        };
        assert!(above.crest_factor_exceeded() && above.required());
        let zero = AdditionalEvaluation {
            crest_factor: None,
            mtvv_ratio: None,
            vdv_ratio: None,
        };
        assert!(!zero.required());
    }

    #[test]
    fn a_silent_record_has_no_ratios() {
        let m = evaluate_weighted(&[0.0; 2000], 1000.0, Weighting::Wd).unwrap();
        assert_eq!(m.a_w, 0.0);
        assert_eq!(m.additional.crest_factor, None);
        assert!(!m.additional.required());
        assert_eq!(m.comfort.classes, vec![ComfortClass::NotUncomfortable]);
        assert_eq!(crest_factor(&[0.0; 4]).unwrap(), None);
    }

    #[test]
    fn comfort_classes_at_their_boundaries() {
        use ComfortClass::*;
        let cases: [(f64, &[ComfortClass]); 18] = [
            (0.0, &[NotUncomfortable]),
            (0.3149, &[NotUncomfortable]),
            (0.315, &[ALittleUncomfortable]),
            (0.4999, &[ALittleUncomfortable]),
            (0.5, &[ALittleUncomfortable, FairlyUncomfortable]),
            (0.63, &[ALittleUncomfortable, FairlyUncomfortable]),
            (0.6301, &[FairlyUncomfortable]),
            (0.8, &[FairlyUncomfortable, Uncomfortable]),
            (1.0, &[FairlyUncomfortable, Uncomfortable]),
            (1.0001, &[Uncomfortable]),
            (1.25, &[Uncomfortable, VeryUncomfortable]),
            (1.6, &[Uncomfortable, VeryUncomfortable]),
            (1.6001, &[VeryUncomfortable]),
            (2.0, &[VeryUncomfortable]),
            (2.0001, &[VeryUncomfortable, ExtremelyUncomfortable]),
            (2.5, &[VeryUncomfortable, ExtremelyUncomfortable]),
            (2.5001, &[ExtremelyUncomfortable]),
            (50.0, &[ExtremelyUncomfortable]),
        ];
        for (a, expected) in cases {
            let r = comfort_reaction(a).unwrap();
            assert_eq!(r.classes, expected, "a = {a}");
        }
        assert_eq!(
            comfort_reaction(0.55).unwrap().label(),
            "a little uncomfortable / fairly uncomfortable"
        );
        // No gaps, never more than two classes.
        for i in 0..=5000 {
            let n = comfort_reaction(i as f64 * 1e-3).unwrap().classes.len();
            assert!(
                (1..=2).contains(&n),
                "{} m/s²: {n} classes",
                i as f64 * 1e-3
            );
        }
        for bad in [-0.1, f64::NAN, f64::INFINITY] {
            assert!(matches!(
                comfort_reaction(bad),
                Err(ComfortError::BadParameter { .. })
            ));
        }
    }

    #[test]
    fn vector_sum_with_comfort_and_health_multipliers() {
        let c = vector_sum(0.3, 0.4, 1.2, AxisMultipliers::COMFORT).unwrap();
        assert!(close(c, 1.3, 1e-12), "{c}");
        let h = vector_sum(0.3, 0.4, 1.2, AxisMultipliers::HEALTH).unwrap();
        assert!(close(h, (1.96 * 0.25 + 1.44f64).sqrt(), 1e-12), "{h}");
        // A vertical-only record is unchanged by either.
        assert_eq!(
            vector_sum(0.0, 0.0, 0.7, AxisMultipliers::HEALTH).unwrap(),
            0.7
        );
        assert!(matches!(
            vector_sum(-0.1, 0.0, 0.0, AxisMultipliers::COMFORT),
            Err(ComfortError::BadParameter { name: "a_wx", .. })
        ));
        assert!(matches!(
            vector_sum(0.0, f64::NAN, 0.0, AxisMultipliers::COMFORT),
            Err(ComfortError::BadParameter { name: "a_wy", .. })
        ));
    }

    #[test]
    fn evaluate_filters_from_the_start_and_evaluates_the_window() {
        let fs = 1000.0;
        let x = cosine(1.0, 6.3, fs, 12_000);
        let wk = WeightingFilter::new(Weighting::Wk, fs).unwrap();
        let m = evaluate(&x, &wk, 2000..12_000).unwrap();
        // A filter with state gives the same: each evaluation starts at rest.
        let mut used = wk.clone();
        used.process(1.0);
        assert_eq!(evaluate(&x, &used, 2000..12_000).unwrap(), m);
        let w = super::super::iso2631::weight(&x, fs, Weighting::Wk).unwrap();
        let expected = evaluate_weighted(&w[2000..], fs, Weighting::Wk).unwrap();
        assert_eq!(m.a_w, expected.a_w);
        assert_eq!(m.vdv, expected.vdv);
        assert_eq!(m.n_samples, 10_000);
        assert!(close(m.unweighted_rms, 1.0 / SQRT_2, 1e-3));
        // After the transient, a_w = |W(6.3 Hz)|/√2 within the filter's accuracy.
        assert!(close(m.a_w, Weighting::Wk.magnitude(6.3) / SQRT_2, 0.005));
    }

    #[test]
    fn errors_name_the_problem() {
        let fs = 1000.0;
        let e = running_rms(&[0.0; 999], fs, 1.0).unwrap_err();
        assert_eq!(
            e,
            ComfortError::TooShort {
                what: "a running RMS over 1 s at 1000 Hz".into(),
                needed: 1000,
                got: 999
            }
        );
        assert!(matches!(
            evaluate_weighted(&[0.0; 500], fs, Weighting::Wk),
            Err(ComfortError::TooShort { needed: 1000, .. })
        ));
        for tau in [0.0, 1e-4, f64::NAN, -1.0] {
            assert!(matches!(
                running_rms(&[0.0; 10], fs, tau),
                Err(ComfortError::BadParameter { .. })
            ));
        }
        assert!(matches!(rms(&[]), Err(ComfortError::TooShort { .. })));
        assert!(matches!(
            vdv(&[1.0, f64::NAN], fs),
            Err(ComfortError::NonFinite { index: 1, .. })
        ));
        assert!(matches!(
            vdv(&[1.0], 0.0),
            Err(ComfortError::BadSampleRate { .. })
        ));
        let x = vec![0.0; 3000];
        let wk = WeightingFilter::new(Weighting::Wk, fs).unwrap();
        #[allow(clippy::reversed_empty_ranges)]
        let windows = [0..0, 10..5, 0..3001];
        for w in windows {
            assert!(matches!(
                evaluate(&x, &wk, w),
                Err(ComfortError::BadParameter { .. })
            ));
        }
        let mut y = x.clone();
        y[2500] = f64::NAN;
        assert!(matches!(
            evaluate(&y, &wk, 0..3000),
            Err(ComfortError::NonFinite { index: 2500, .. })
        ));
        // A sample rate the weighting cannot take is refused at the design.
        assert!(matches!(
            WeightingFilter::new(Weighting::Wk, 100.0),
            Err(ComfortError::BadSampleRate { .. })
        ));
    }
}
