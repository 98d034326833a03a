//! Time-domain statistics of a sampled signal and trend removal.
//!
//! For samples `x_0 … x_{n−1}`:
//! - mean `x̄ = (1/n) Σ x_i`,
//! - RMS about zero `√((1/n) Σ x_i²)`,
//! - standard deviation about the mean `σ = √((1/n) Σ (x_i − x̄)²)` (population
//!   form, divisor `n`, so that `rms² = x̄² + σ²` holds exactly),
//! - peak-to-peak `max x − min x`, peak `max |x_i|`, crest factor `max |x_i| / rms`.
//!
//! All are in the signal's own units (the crest factor is dimensionless).

use super::error::{DspError, check_finite, check_len};
use serde::Serialize;

/// Summary statistics of one signal; see the [module docs](self) for the definitions.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct SignalStats {
    /// Number of samples.
    pub n: usize,
    /// Mean `x̄`.
    pub mean: f64,
    /// Root mean square about zero.
    pub rms: f64,
    /// Standard deviation about the mean (divisor `n`).
    pub std_dev: f64,
    /// Smallest sample.
    pub min: f64,
    /// Largest sample.
    pub max: f64,
    /// `max − min`.
    pub peak_to_peak: f64,
    /// `max |x_i|`.
    pub max_abs: f64,
    /// `max |x_i| / rms`; `None` for an all-zero signal, where it is undefined.
    pub crest_factor: Option<f64>,
}

impl SignalStats {
    /// The statistics of `s x` for a factor `s > 0` (a change of unit, e.g.
    /// rad/s → deg/s): every value times `s`, the crest factor unchanged.
    pub fn scaled(self, s: f64) -> Self {
        Self {
            n: self.n,
            mean: s * self.mean,
            rms: s * self.rms,
            std_dev: s * self.std_dev,
            min: s * self.min,
            max: s * self.max,
            peak_to_peak: s * self.peak_to_peak,
            max_abs: s * self.max_abs,
            crest_factor: self.crest_factor,
        }
    }
}

/// Statistics of `x` in one pass (a [`StatsAccumulator`] fed every sample).
///
/// The mean and standard deviation come from sums shifted by the first
/// sample `K = x_0`: with `d_i = x_i − K`, `S₁ = Σ d_i` and `S₂ = Σ d_i²`,
/// `x̄ = K + S₁/n` and `σ² = (S₂ − S₁²/n)/n`. The shift keeps the variance of
/// a signal with a large offset (a static load, a static deflection), which
/// `Σx²/n − x̄²` would lose to cancellation: the relative error of `σ²` is
/// about `ε (x̄ − K)²/σ²`, and `|x̄ − K|` is at most the signal's range. The
/// RMS is `√(Σ x_i² / n)` with `Σ x_i² = S₂ + 2K S₁ + n K²` (exact
/// algebra; at worst a digit lost when the first sample is far out in a
/// signal of zero mean). Each sum is kept in [`LANES`] interleaved partial
/// sums (sample `i` in lane `i mod LANES`), so that the loop vectorises and
/// runs at memory speed instead of the latency of one dependent addition per
/// sample.
///
/// # Errors
/// [`DspError::TooShort`] for an empty signal, [`DspError::NonFinite`] at the
/// first NaN or infinite sample.
pub fn stats(x: &[f64]) -> Result<SignalStats, DspError> {
    check_len(x, 1)?;
    let mut acc = StatsAccumulator::new();
    acc.extend(x);
    acc.finish()
}

/// Partial sums a [`StatsAccumulator`] keeps per quantity: sample `i` goes
/// to lane `i mod LANES`, whatever the blocks it arrives in.
pub const LANES: usize = 4;

const _: () = assert!(LANES == 4, "StatsAccumulator::finish adds four lanes");

/// Samples checked for NaN and infinity at a time before they are summed.
const FINITE_BLOCK: usize = 256;

crate::sim::targets::multiversioned! {
    /// Add whole lane groups `x` (`x.len()` a multiple of [`LANES`], its
    /// first sample in lane 0) to `sums` = `[Σ(x − k), Σ(x − k)², min,
    /// max]`, each per lane. The same operations in the same order on every
    /// instruction set (no fused multiply-add: Rust does not contract), so
    /// the result is the same bits wherever it runs.
    fn sum_groups(x: &[f64], k: f64, sums: &mut [[f64; LANES]; 4]) {
        let mut lanes = *sums;
        for g in x.chunks_exact(LANES) {
            for (l, &v) in g.iter().enumerate() {
                add_to_lane(&mut lanes, l, v, k);
            }
        }
        *sums = lanes;
    }
}

/// Add sample `v` to lane `l` of `[Σ(x − k), Σ(x − k)², min, max]`.
#[inline(always)]
fn add_to_lane(sums: &mut [[f64; LANES]; 4], l: usize, v: f64, k: f64) {
    let [s1, s2, lo, hi] = sums;
    let d = v - k;
    s1[l] += d;
    s2[l] += d * d;
    lo[l] = if v < lo[l] { v } else { lo[l] };
    hi[l] = if v > hi[l] { v } else { hi[l] };
}

/// [`stats`] of a signal that arrives piece by piece (a long run streamed
/// block by block): the same sums in the same order (each lane's samples in
/// order, the lanes combined in a fixed order at the end), so the result is
/// the same, bit for bit, as [`stats`] of the whole signal, however it is
/// cut. Memory is constant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StatsAccumulator {
    n: usize,
    /// `K`, the first sample (0 until there is one).
    shift: f64,
    /// Per lane: `Σ (x − K)`, `Σ (x − K)²`, the smallest and the largest
    /// sample.
    lanes: [[f64; LANES]; 4],
    /// Index of the first NaN or infinite sample (later samples are ignored).
    non_finite: Option<usize>,
}

impl Default for StatsAccumulator {
    fn default() -> Self {
        Self::new()
    }
}

impl StatsAccumulator {
    /// No samples yet.
    pub fn new() -> Self {
        Self {
            n: 0,
            shift: 0.0,
            lanes: [
                [0.0; LANES],
                [0.0; LANES],
                [f64::INFINITY; LANES],
                [f64::NEG_INFINITY; LANES],
            ],
            non_finite: None,
        }
    }

    /// Samples taken so far (up to the first non-finite one).
    pub fn len(&self) -> usize {
        self.n
    }

    /// Whether no sample was taken.
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    /// Take the next samples, in order.
    pub fn extend(&mut self, x: &[f64]) {
        if self.non_finite.is_some() {
            return;
        }
        for block in x.chunks(FINITE_BLOCK) {
            // A whole-block test the compiler vectorises; the first bad
            // sample is searched for only when there is one.
            let all_finite = block.iter().fold(true, |ok, v| ok & v.is_finite());
            let good = if all_finite {
                block
            } else {
                &block[..block.iter().position(|v| !v.is_finite()).unwrap_or(0)]
            };
            self.add_finite(good);
            if !all_finite {
                self.non_finite = Some(self.n);
                return;
            }
        }
    }

    /// Sum finite samples `x` into the lanes.
    fn add_finite(&mut self, x: &[f64]) {
        if x.is_empty() {
            return;
        }
        if self.n == 0 {
            self.shift = x[0];
        }
        // One sample at a time up to a lane boundary, whole lane groups, the
        // rest one at a time: sample i always lands in lane i mod LANES.
        let head = ((LANES - self.n % LANES) % LANES).min(x.len());
        let (head, rest) = x.split_at(head);
        let tail = rest.chunks_exact(LANES).remainder();
        let whole = &rest[..rest.len() - tail.len()];
        let k = self.shift;
        for &v in head {
            add_to_lane(&mut self.lanes, self.n % LANES, v, k);
            self.n += 1;
        }
        sum_groups(whole, k, &mut self.lanes);
        self.n += whole.len();
        for &v in tail {
            add_to_lane(&mut self.lanes, self.n % LANES, v, k);
            self.n += 1;
        }
    }

    /// The statistics of the samples taken.
    ///
    /// # Errors
    /// [`DspError::TooShort`] when none was taken, [`DspError::NonFinite`]
    /// naming the first NaN or infinite sample.
    pub fn finish(&self) -> Result<SignalStats, DspError> {
        if let Some(index) = self.non_finite {
            return Err(DspError::NonFinite { signal: "x", index });
        }
        if self.n == 0 {
            return Err(DspError::TooShort { needed: 1, got: 0 });
        }
        let total = |a: &[f64; LANES]| (a[0] + a[1]) + (a[2] + a[3]);
        let n = self.n as f64;
        let [s1, s2, lo, hi] = &self.lanes;
        let (s1, s2) = (total(s1), total(s2));
        let min = lo.iter().copied().fold(f64::INFINITY, f64::min);
        let max = hi.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let k = self.shift;
        // Σx² = Σ(d + K)² = S₂ + 2K S₁ + n K², never below 0 in exact
        // arithmetic.
        let rms = ((s2 + 2.0 * k * s1 + n * k * k).max(0.0) / n).sqrt();
        let variance = ((s2 - s1 * s1 / n) / n).max(0.0);
        let max_abs = min.abs().max(max.abs());
        let crest_factor = if rms > 0.0 { Some(max_abs / rms) } else { None };
        Ok(SignalStats {
            n: self.n,
            mean: self.shift + s1 / n,
            rms,
            std_dev: variance.sqrt(),
            min,
            max,
            peak_to_peak: max - min,
            max_abs,
            crest_factor,
        })
    }
}

/// Which trend to remove from a signal or a Welch segment before its spectrum is taken.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Detrend {
    /// Leave the samples as they are.
    None,
    /// Subtract the mean ([`detrend_mean`]).
    Mean,
    /// Subtract the least-squares straight line ([`detrend_linear`]).
    #[default]
    Linear,
}

impl Detrend {
    /// Removes the trend from `x` in place (see [`detrend_mean`], [`detrend_linear`]).
    ///
    /// # Errors
    /// [`DspError::TooShort`] for an empty signal, [`DspError::NonFinite`] at
    /// the first NaN or infinite sample (`x` is then left unchanged).
    pub fn apply(self, x: &mut [f64]) -> Result<(), DspError> {
        check_len(x, 1)?;
        check_finite(x, "x")?;
        self.apply_unchecked(x);
        Ok(())
    }

    /// [`Detrend::apply`] for input already known to be finite; an empty slice is left alone.
    pub(crate) fn apply_unchecked(self, x: &mut [f64]) {
        match self {
            Detrend::None => {}
            Detrend::Mean => remove_mean(x),
            Detrend::Linear => remove_line(x),
        }
    }
}

/// Subtracts the mean: `x_i ← x_i − x̄`.
///
/// # Errors
/// [`DspError::TooShort`] for an empty signal, [`DspError::NonFinite`] at the
/// first NaN or infinite sample (`x` is then left unchanged).
pub fn detrend_mean(x: &mut [f64]) -> Result<(), DspError> {
    Detrend::Mean.apply(x)
}

/// Subtracts the least-squares line: `x_i ← x_i − (a + b·t_i)`.
///
/// With the centred sample index `t_i = i − (n−1)/2` (so `Σ t_i = 0`), the normal
/// equations decouple: `a = x̄` and `b = Σ t_i (x_i − x̄) / Σ t_i²`, with
/// `Σ t_i² = n(n² − 1)/12`. The slope `b` is per sample (signal units / sample).
/// Afterwards `Σ x_i = 0` and `Σ t_i x_i = 0`. A single sample becomes 0.
///
/// # Errors
/// [`DspError::TooShort`] for an empty signal, [`DspError::NonFinite`] at the
/// first NaN or infinite sample (`x` is then left unchanged).
pub fn detrend_linear(x: &mut [f64]) -> Result<(), DspError> {
    Detrend::Linear.apply(x)
}

fn mean_of(x: &[f64]) -> f64 {
    let mut sum = 0.0;
    for &v in x {
        sum += v;
    }
    sum / x.len() as f64
}

fn remove_mean(x: &mut [f64]) {
    if x.is_empty() {
        return;
    }
    let mean = mean_of(x);
    for v in x.iter_mut() {
        *v -= mean;
    }
}

fn remove_line(x: &mut [f64]) {
    let n = x.len();
    if n < 2 {
        remove_mean(x);
        return;
    }
    let mean = mean_of(x);
    let t_mid = 0.5 * (n - 1) as f64;
    let mut s_tx = 0.0;
    for (i, &v) in x.iter().enumerate() {
        s_tx += (i as f64 - t_mid) * (v - mean);
    }
    let nf = n as f64;
    let s_tt = nf * (nf * nf - 1.0) / 12.0;
    let slope = s_tx / s_tt;
    for (i, v) in x.iter_mut().enumerate() {
        *v -= mean + slope * (i as f64 - t_mid);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::{SQRT_2, TAU};

    fn close(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() <= tol * (1.0 + b.abs())
    }

    #[test]
    fn known_vector() {
        let s = stats(&[1.0, 2.0, 3.0, 4.0]).unwrap();
        assert_eq!(s.n, 4);
        assert!(close(s.mean, 2.5, 1e-15));
        assert!(close(s.rms, 7.5f64.sqrt(), 1e-15));
        assert!(close(s.std_dev, 1.25f64.sqrt(), 1e-15));
        assert_eq!(
            (s.min, s.max, s.peak_to_peak, s.max_abs),
            (1.0, 4.0, 3.0, 4.0)
        );
        assert!(close(s.crest_factor.unwrap(), 4.0 / 7.5f64.sqrt(), 1e-15));
    }

    #[test]
    fn negative_peak_and_offset() {
        let s = stats(&[-3.0, 1.0]).unwrap();
        assert_eq!(s.max_abs, 3.0);
        assert_eq!(s.peak_to_peak, 4.0);
        assert!(close(s.mean, -1.0, 1e-15));
        assert!(close(s.std_dev, 2.0, 1e-15));
        assert!(close(s.rms, 5.0f64.sqrt(), 1e-15));
        // rms² = mean² + σ²
        assert!(close(
            s.rms * s.rms,
            s.mean * s.mean + s.std_dev * s.std_dev,
            1e-15
        ));
    }

    #[test]
    fn large_offset_keeps_the_variance() {
        // Σx²/n − x̄² would lose every digit here; the shifted sums keep them.
        let x: Vec<f64> = (0..1000).map(|i| 1e9 + (i % 2) as f64).collect();
        let s = stats(&x).unwrap();
        assert!(close(s.std_dev, 0.5, 1e-9), "σ = {}", s.std_dev);
        assert!(close(s.mean, 1e9 + 0.5, 1e-15));
    }

    #[test]
    fn sine_has_the_textbook_values() {
        let a = 2.5;
        let n = 4000; // 10 whole cycles, 400 samples each: the peaks are sampled
        let x: Vec<f64> = (0..n)
            .map(|i| a * (TAU * 10.0 * i as f64 / n as f64).sin())
            .collect();
        let s = stats(&x).unwrap();
        assert!(s.mean.abs() < 1e-12);
        assert!(close(s.rms, a / SQRT_2, 1e-12));
        assert!(close(s.std_dev, a / SQRT_2, 1e-12));
        assert!(close(s.peak_to_peak, 2.0 * a, 1e-12));
        assert!(close(s.max_abs, a, 1e-12));
        assert!(close(s.crest_factor.unwrap(), SQRT_2, 1e-12));
    }

    #[test]
    fn constant_and_zero_signals() {
        let s = stats(&[3.0; 7]).unwrap();
        assert_eq!(s.std_dev, 0.0);
        assert!(close(s.crest_factor.unwrap(), 1.0, 1e-15));
        let z = stats(&[0.0; 3]).unwrap();
        assert_eq!(z.rms, 0.0);
        assert_eq!(z.crest_factor, None);
    }

    /// The plain two-pass reference: the mean first, then the squared
    /// deviations from it, every sum in one sequential loop.
    fn two_pass(x: &[f64]) -> (f64, f64, f64, f64, f64) {
        let n = x.len() as f64;
        let mean = x.iter().sum::<f64>() / n;
        let var = x.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / n;
        let rms = (x.iter().map(|v| v * v).sum::<f64>() / n).sqrt();
        let min = x.iter().copied().fold(f64::INFINITY, f64::min);
        let max = x.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        (mean, rms, var.sqrt(), min, max)
    }

    /// A deterministic wiggly signal with an offset, `n` samples.
    fn wiggle(n: usize, offset: f64) -> Vec<f64> {
        (0..n)
            .map(|i| {
                let t = i as f64 * 1e-3;
                offset + (7.0 * t).sin() + 0.3 * (31.0 * t + 1.0).cos() + 0.01 * (i % 7) as f64
            })
            .collect()
    }

    #[test]
    fn lanes_agree_with_the_two_pass_reference() {
        for (n, offset) in [(1, 0.0), (3, 2.0), (5, -1.0), (1001, 0.0), (60_001, 5.0e4)] {
            let x = wiggle(n, offset);
            let s = stats(&x).unwrap();
            let (mean, rms, std_dev, min, max) = two_pass(&x);
            assert!(
                close(s.mean, mean, 1e-14),
                "n {n}: mean {} vs {mean}",
                s.mean
            );
            assert!(close(s.rms, rms, 1e-14), "n {n}: rms {} vs {rms}", s.rms);
            // σ relative to itself, not to 1 + σ: the offset must not eat it.
            assert!(
                (s.std_dev - std_dev).abs() <= 1e-9 * std_dev.max(1e-300) || n == 1,
                "n {n}: σ {} vs {std_dev}",
                s.std_dev
            );
            assert_eq!((s.min, s.max), (min, max), "n {n}");
        }
    }

    #[test]
    fn any_cut_gives_the_same_bits() {
        let x = wiggle(1500, 3.0);
        let whole = stats(&x).unwrap();
        for cut in [0, 1, 2, 3, 4, 5, 255, 256, 257, 700, 1499, 1500] {
            for second in [1, 3, 4, 300] {
                let mut acc = StatsAccumulator::new();
                acc.extend(&x[..cut]);
                for piece in x[cut..].chunks(second) {
                    acc.extend(piece);
                }
                assert_eq!(acc.finish().unwrap(), whole, "cut {cut}, pieces {second}");
            }
        }
    }

    #[test]
    fn a_bad_sample_in_a_later_block_is_named() {
        let mut x = wiggle(1000, 0.0);
        x[613] = f64::NAN;
        assert_eq!(
            stats(&x),
            Err(DspError::NonFinite {
                signal: "x",
                index: 613
            })
        );
        let mut acc = StatsAccumulator::new();
        acc.extend(&x[..600]);
        acc.extend(&x[600..]);
        acc.extend(&[1.0]);
        assert_eq!(acc.len(), 613);
        assert!(matches!(
            acc.finish(),
            Err(DspError::NonFinite { index: 613, .. })
        ));
    }

    #[test]
    fn stats_errors() {
        assert_eq!(stats(&[]), Err(DspError::TooShort { needed: 1, got: 0 }));
        assert_eq!(
            stats(&[1.0, f64::NAN]),
            Err(DspError::NonFinite {
                signal: "x",
                index: 1
            })
        );
        assert!(matches!(
            stats(&[f64::NEG_INFINITY]),
            Err(DspError::NonFinite { index: 0, .. })
        ));
    }

    #[test]
    fn detrend_linear_removes_an_exact_line() {
        for n in [2usize, 3, 10, 1001, 4096] {
            let mut x: Vec<f64> = (0..n).map(|i| 1234.5 - 0.75 * i as f64).collect();
            detrend_linear(&mut x).unwrap();
            let scale = 1234.5 + 0.75 * n as f64;
            for &v in &x {
                assert!(v.abs() < 1e-13 * scale, "n = {n}: residual {v}");
            }
        }
    }

    #[test]
    fn detrend_linear_leaves_a_residual_orthogonal_to_the_line() {
        let n = 257;
        let mut x: Vec<f64> = (0..n)
            .map(|i| {
                let t = i as f64;
                3.0 + 0.01 * t + (0.37 * t).sin() + 0.1 * ((i * 31) % 7) as f64
            })
            .collect();
        let original = x.clone();
        detrend_linear(&mut x).unwrap();
        let t_mid = 0.5 * (n - 1) as f64;
        let mut s0 = 0.0;
        let mut s1 = 0.0;
        for (i, &v) in x.iter().enumerate() {
            s0 += v;
            s1 += (i as f64 - t_mid) * v;
        }
        assert!(s0.abs() < 1e-11 && s1.abs() < 1e-9, "Σx = {s0}, Σtx = {s1}");
        // What was removed is a straight line: its second differences vanish.
        for i in 1..n - 1 {
            let line = |j: usize| original[j] - x[j];
            assert!((line(i - 1) - 2.0 * line(i) + line(i + 1)).abs() < 1e-12);
        }
    }

    #[test]
    fn detrend_mean_and_none() {
        let mut x = [1.0, 2.0, 6.0];
        detrend_mean(&mut x).unwrap();
        assert_eq!(x, [-2.0, -1.0, 3.0]);
        let mut y = [1.0, 2.0];
        Detrend::None.apply(&mut y).unwrap();
        assert_eq!(y, [1.0, 2.0]);
        let mut one = [5.0];
        detrend_linear(&mut one).unwrap();
        assert_eq!(one, [0.0]);
        assert_eq!(Detrend::default(), Detrend::Linear);
    }

    #[test]
    fn detrend_errors_leave_the_input_alone() {
        let mut x = [1.0, f64::NAN, 2.0];
        assert_eq!(
            detrend_linear(&mut x),
            Err(DspError::NonFinite {
                signal: "x",
                index: 1
            })
        );
        assert_eq!(x[0], 1.0);
        assert_eq!(x[2], 2.0);
        let mut empty: [f64; 0] = [];
        assert_eq!(
            detrend_mean(&mut empty),
            Err(DspError::TooShort { needed: 1, got: 0 })
        );
    }
}
