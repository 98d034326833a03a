//! Welch's averaged-periodogram estimates: power and cross-spectral density,
//! coherence and the H1 frequency-response estimate.
//!
//! The signal is cut into `K` segments of `L` samples that start `D = L − ⌊αL⌋`
//! samples apart (`α` the overlap fraction; samples after the last whole
//! segment are not used). Each segment `s` is detrended (none, mean or least-squares
//! line), multiplied by the periodic Hann window `w`, and transformed:
//! `X_k^{(s)} = Σ_i w_i d_i^{(s)} e^{−2πi·ik/L}`, `f_k = k·f_s/L`, `k = 0 … ⌊L/2⌋`.
//!
//! **Density scaling** (one-sided, units²/Hz):
//!
//! `S_xy(f_k) = c_k / (f_s Σw² K) · Σ_s X_k^{(s)*} Y_k^{(s)}`,
//!
//! with `c_k = 1` at DC and (even `L`) Nyquist, `c_k = 2` elsewhere. The PSD is
//! `S_xx` (real, ≥ 0). Parseval per segment gives
//! `Σ_k S_xx(f_k) Δf = (1/K) Σ_s Σ_i w_i² d_i^{(s)2} / Σ_i w_i²`, `Δf = f_s/L`:
//! the integral of the PSD is the window-weighted mean square of the detrended
//! signal, which for a stationary signal estimates its variance.
//!
//! **Cross-spectrum convention**: `S_xy = E[X* Y]` (conjugate on the *first*
//! signal, as in Bendat & Piersol and `scipy.signal.csd`). Then for `y = h ∗ x`
//! the H1 estimate `H_1 = S_xy / S_xx` is the system's frequency response
//! `H(f) = Σ_m h_m e^{−2πi f m / f_s}`: a delay of `k` samples has phase
//! `−2π f k / f_s`. The ordinary coherence is
//! `γ²_xy = |S_xy|² / (S_xx S_yy)`, in `[0, 1]`.
//!
//! Complex values are `num_complex::Complex64`.

use super::error::{DspError, check_finite, check_sample_rate};
use super::fft::{RealDft, bin_frequencies, is_unpaired};
use super::stats::Detrend;
use super::window::{Window, WindowCoefficients};
use num_complex::Complex64;
use serde::Serialize;

/// The default segment length is never below this (and the signal must be at least this long).
pub const MIN_DEFAULT_SEGMENT_LEN: usize = 16;

/// An explicit segment length must be at least this.
pub const MIN_SEGMENT_LEN: usize = 2;

/// Settings of a Welch estimate. The window is always the periodic Hann window.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WelchConfig {
    /// Segment length `L` in samples; `None` for the default: the largest power
    /// of two `≤ n/4`, but at least [`MIN_DEFAULT_SEGMENT_LEN`].
    pub segment_len: Option<usize>,
    /// Overlap fraction `α ∈ [0, 1)` of consecutive segments (default 0.5).
    pub overlap: f64,
    /// Trend removed from each segment before windowing (default linear).
    pub detrend: Detrend,
}

impl Default for WelchConfig {
    fn default() -> Self {
        Self {
            segment_len: None,
            overlap: 0.5,
            detrend: Detrend::Linear,
        }
    }
}

/// How a signal is cut into segments.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Segmentation {
    /// Segment length `L`, samples.
    pub segment_len: usize,
    /// Start-to-start distance `D = L − ⌊αL⌋`, samples.
    pub step: usize,
    /// Number of whole segments `K = ⌊(n − L)/D⌋ + 1`.
    pub n_segments: usize,
}

impl WelchConfig {
    /// The segmentation of a signal of `signal_len` samples under this configuration.
    ///
    /// # Errors
    /// [`DspError::TooShort`] if the default segment length is asked for and the
    /// signal has fewer than [`MIN_DEFAULT_SEGMENT_LEN`] samples;
    /// [`DspError::BadSegment`] if an explicit length is below [`MIN_SEGMENT_LEN`]
    /// or above `signal_len`; [`DspError::BadOverlap`] unless `0 ≤ α < 1`.
    pub fn segmentation(&self, signal_len: usize) -> Result<Segmentation, DspError> {
        let segment_len = match self.segment_len {
            None => default_segment_len(signal_len)?,
            Some(l) if (MIN_SEGMENT_LEN..=signal_len).contains(&l) => l,
            Some(l) => {
                return Err(DspError::BadSegment {
                    segment_len: l,
                    signal_len,
                    min: MIN_SEGMENT_LEN,
                });
            }
        };
        if !(self.overlap.is_finite() && (0.0..1.0).contains(&self.overlap)) {
            return Err(DspError::BadOverlap {
                overlap: self.overlap,
            });
        }
        // α < 1 makes ⌊αL⌋ ≤ L − 1, so the step is at least one sample.
        let overlap_samples = (self.overlap * segment_len as f64).floor() as usize;
        let step = segment_len - overlap_samples.min(segment_len - 1);
        Ok(Segmentation {
            segment_len,
            step,
            n_segments: (signal_len - segment_len) / step + 1,
        })
    }
}

/// The largest power of two `≤ n/4`, at least [`MIN_DEFAULT_SEGMENT_LEN`].
///
/// # Errors
/// [`DspError::TooShort`] if `n < MIN_DEFAULT_SEGMENT_LEN`.
pub fn default_segment_len(n: usize) -> Result<usize, DspError> {
    if n < MIN_DEFAULT_SEGMENT_LEN {
        return Err(DspError::TooShort {
            needed: MIN_DEFAULT_SEGMENT_LEN,
            got: n,
        });
    }
    let quarter = n / 4;
    if quarter < MIN_DEFAULT_SEGMENT_LEN {
        return Ok(MIN_DEFAULT_SEGMENT_LEN);
    }
    // Largest power of two ≤ quarter.
    Ok(1usize << (usize::BITS - 1 - quarter.leading_zeros()))
}

/// One-sided power spectral density of one signal.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Psd {
    /// Bin frequencies `f_k = k·f_s/L`, Hz.
    pub freq_hz: Vec<f64>,
    /// `S_xx(f_k)`, signal units² / Hz.
    pub density: Vec<f64>,
    /// Number of averaged segments `K`.
    pub n_segments: usize,
    /// Segment length `L`, samples.
    pub segment_len: usize,
    /// Bin spacing `Δf = f_s / L`, Hz.
    pub resolution_hz: f64,
}

impl Psd {
    /// `Σ_k S_xx(f_k) Δf`, signal units²: the window-weighted mean square of the
    /// detrended signal (its variance estimate; see the [module docs](self)).
    pub fn mean_square(&self) -> f64 {
        let mut sum = 0.0;
        for &g in &self.density {
            sum += g;
        }
        sum * self.resolution_hz
    }

    /// `Σ S_xx(f_k) Δf` over the bins with `f_lo_hz ≤ f_k ≤ f_hi_hz`, signal units²:
    /// the mean square in that band (for a sinusoid of amplitude `A` inside the
    /// band, with a margin of a few bins for the window's main lobe, `A²/2`).
    pub fn band_mean_square(&self, f_lo_hz: f64, f_hi_hz: f64) -> f64 {
        let mut sum = 0.0;
        for k in 0..self.density.len() {
            if self.freq_hz[k] >= f_lo_hz && self.freq_hz[k] <= f_hi_hz {
                sum += self.density[k];
            }
        }
        sum * self.resolution_hz
    }
}

/// One-sided cross-spectral density `S_xy = E[X* Y]` (see the [module docs](self)).
#[derive(Clone, Debug, PartialEq)]
pub struct Csd {
    /// Bin frequencies, Hz.
    pub freq_hz: Vec<f64>,
    /// `S_xy(f_k)`, (x units)(y units) / Hz.
    pub density: Vec<Complex64>,
    /// Number of averaged segments `K`.
    pub n_segments: usize,
    /// Segment length `L`, samples.
    pub segment_len: usize,
    /// Bin spacing `Δf = f_s / L`, Hz.
    pub resolution_hz: f64,
}

/// `S_xx`, `S_yy` and `S_xy` of a pair of signals from one pass over the segments.
#[derive(Clone, Debug, PartialEq)]
pub struct CrossSpectra {
    /// Bin frequencies, Hz.
    pub freq_hz: Vec<f64>,
    /// `S_xx(f_k)`, (x units)² / Hz.
    pub sxx: Vec<f64>,
    /// `S_yy(f_k)`, (y units)² / Hz.
    pub syy: Vec<f64>,
    /// `S_xy(f_k) = E[X* Y]` scaled as the PSD, (x units)(y units) / Hz.
    pub sxy: Vec<Complex64>,
    /// Number of averaged segments `K`.
    pub n_segments: usize,
    /// Segment length `L`, samples.
    pub segment_len: usize,
    /// Bin spacing `Δf = f_s / L`, Hz.
    pub resolution_hz: f64,
}

impl CrossSpectra {
    /// Ordinary coherence `γ²_k = |S_xy|² / (S_xx S_yy)`, dimensionless, in `[0, 1]`;
    /// NaN where `S_xx S_yy = 0` (undefined: a signal has no power in that bin).
    pub fn coherence(&self) -> Vec<f64> {
        let mut g = Vec::with_capacity(self.sxy.len());
        for k in 0..self.sxy.len() {
            let denom = self.sxx[k] * self.syy[k];
            g.push(if denom > 0.0 {
                (self.sxy[k].norm_sqr() / denom).min(1.0)
            } else {
                f64::NAN
            });
        }
        g
    }

    /// H1 frequency-response estimate `H_1 = S_xy / S_xx`, (y units)/(x units);
    /// NaN where `S_xx = 0` (undefined: no input power in that bin).
    pub fn h1(&self) -> Vec<Complex64> {
        let mut h = Vec::with_capacity(self.sxy.len());
        for k in 0..self.sxy.len() {
            h.push(if self.sxx[k] > 0.0 {
                self.sxy[k] / self.sxx[k]
            } else {
                Complex64::new(f64::NAN, f64::NAN)
            });
        }
        h
    }
}

/// Ordinary coherence of a pair of signals.
#[derive(Clone, Debug, PartialEq)]
pub struct Coherence {
    /// Bin frequencies, Hz.
    pub freq_hz: Vec<f64>,
    /// `γ²_xy(f_k)`, dimensionless, in `[0, 1]` (NaN where a signal has no power).
    pub coherence: Vec<f64>,
    /// Number of averaged segments `K` (the estimate of γ² from `K` segments
    /// of unrelated signals is about `1/K`, not 0).
    pub n_segments: usize,
    /// Segment length `L`, samples.
    pub segment_len: usize,
    /// Bin spacing `Δf = f_s / L`, Hz.
    pub resolution_hz: f64,
}

/// A frequency-response estimate `H(f_k)`, output over input.
#[derive(Clone, Debug, PartialEq)]
pub struct Frf {
    /// Bin frequencies, Hz.
    pub freq_hz: Vec<f64>,
    /// `H(f_k)`, (y units)/(x units) (NaN where the input has no power).
    pub h: Vec<Complex64>,
    /// Number of averaged segments `K`.
    pub n_segments: usize,
    /// Segment length `L`, samples.
    pub segment_len: usize,
    /// Bin spacing `Δf = f_s / L`, Hz.
    pub resolution_hz: f64,
}

impl Frf {
    /// Gain `|H(f_k)|`, (y units)/(x units).
    pub fn magnitude(&self) -> Vec<f64> {
        let mut m = Vec::with_capacity(self.h.len());
        for z in &self.h {
            m.push(z.norm());
        }
        m
    }

    /// Phase `arg H(f_k)` in `(−π, π]`, rad (wrapped; positive = output leads).
    pub fn phase_rad(&self) -> Vec<f64> {
        let mut p = Vec::with_capacity(self.h.len());
        for z in &self.h {
            p.push(z.arg());
        }
        p
    }
}

/// Detrend, window and transform one segment at a time, reusing every buffer.
struct SegmentTransform {
    window: WindowCoefficients,
    detrend: Detrend,
    dft: RealDft,
    buffer: Vec<f64>,
}

impl SegmentTransform {
    fn new(segment_len: usize, detrend: Detrend) -> Result<Self, DspError> {
        Ok(Self {
            window: Window::Hann.coefficients(segment_len)?,
            detrend,
            dft: RealDft::new(segment_len),
            buffer: vec![0.0; segment_len],
        })
    }

    fn n_bins(&self) -> usize {
        self.dft.n_bins()
    }

    /// `bins ← DFT(w · detrend(segment))`.
    fn transform(&mut self, segment: &[f64], bins: &mut [Complex64]) {
        self.buffer.copy_from_slice(segment);
        self.detrend.apply_unchecked(&mut self.buffer);
        self.window.apply_in_place(&mut self.buffer);
        self.dft.forward(&mut self.buffer, bins);
    }

    /// The density factor `c_k / (f_s Σw² K)` of bin `k`.
    fn density_factor(&self, k: usize, fs_hz: f64, n_segments: usize) -> f64 {
        let fold = if is_unpaired(k, self.buffer.len()) {
            1.0
        } else {
            2.0
        };
        fold / (fs_hz * self.window.sum_of_squares() * n_segments as f64)
    }
}

/// Checks the sample rate, the segmentation and the samples of one signal.
fn validate_one(x: &[f64], fs_hz: f64, config: &WelchConfig) -> Result<Segmentation, DspError> {
    check_sample_rate(fs_hz)?;
    let seg = config.segmentation(x.len())?;
    check_finite(x, "x")?;
    Ok(seg)
}

/// Checks a pair of signals as [`validate_one`] does, and that their lengths agree.
fn validate_pair(
    x: &[f64],
    y: &[f64],
    fs_hz: f64,
    config: &WelchConfig,
) -> Result<Segmentation, DspError> {
    check_sample_rate(fs_hz)?;
    if x.len() != y.len() {
        return Err(DspError::LengthMismatch {
            a: x.len(),
            b: y.len(),
        });
    }
    let seg = config.segmentation(x.len())?;
    check_finite(x, "x")?;
    check_finite(y, "y")?;
    Ok(seg)
}

/// Welch power spectral density `S_xx` of `x` sampled at `fs_hz` (see the [module docs](self)).
///
/// # Errors
/// [`DspError::BadSampleRate`] unless `fs_hz` is finite and positive;
/// [`DspError::TooShort`], [`DspError::BadSegment`], [`DspError::BadOverlap`]
/// as [`WelchConfig::segmentation`]; [`DspError::NonFinite`] at the first NaN
/// or infinite sample.
pub fn psd(x: &[f64], fs_hz: f64, config: &WelchConfig) -> Result<Psd, DspError> {
    let seg = validate_one(x, fs_hz, config)?;
    let mut transform = SegmentTransform::new(seg.segment_len, config.detrend)?;
    let n_bins = transform.n_bins();
    let mut bins = vec![Complex64::ZERO; n_bins];
    let mut density = vec![0.0; n_bins];
    for s in 0..seg.n_segments {
        let start = s * seg.step;
        transform.transform(&x[start..start + seg.segment_len], &mut bins);
        for k in 0..n_bins {
            density[k] += bins[k].norm_sqr();
        }
    }
    for k in 0..n_bins {
        density[k] *= transform.density_factor(k, fs_hz, seg.n_segments);
    }
    Ok(Psd {
        freq_hz: bin_frequencies(seg.segment_len, fs_hz),
        density,
        n_segments: seg.n_segments,
        segment_len: seg.segment_len,
        resolution_hz: fs_hz / seg.segment_len as f64,
    })
}

/// [`psd`] of a signal of known length that arrives piece by piece (a long
/// run streamed block by block): each segment is transformed as soon as its
/// last sample arrives, with the same arithmetic in the same order as
/// [`psd`], so the estimate is the same, bit for bit. Memory is one segment
/// of samples and one of bins, whatever the signal's length.
pub struct WelchAccumulator {
    fs_hz: f64,
    signal_len: usize,
    seg: Segmentation,
    transform: SegmentTransform,
    bins: Vec<Complex64>,
    density: Vec<f64>,
    /// Samples from the start of the next segment on (at most `L`).
    held: Vec<f64>,
    /// Samples taken.
    taken: usize,
    /// Segments accumulated.
    done: usize,
    /// Index of the first NaN or infinite sample.
    non_finite: Option<usize>,
}

impl WelchAccumulator {
    /// Prepare the estimate of a signal of `signal_len` samples at `fs_hz`.
    ///
    /// # Errors
    /// As [`psd`] for the sample rate and the segmentation.
    pub fn new(signal_len: usize, fs_hz: f64, config: &WelchConfig) -> Result<Self, DspError> {
        check_sample_rate(fs_hz)?;
        let seg = config.segmentation(signal_len)?;
        let transform = SegmentTransform::new(seg.segment_len, config.detrend)?;
        let n_bins = transform.n_bins();
        Ok(Self {
            fs_hz,
            signal_len,
            seg,
            transform,
            bins: vec![Complex64::ZERO; n_bins],
            density: vec![0.0; n_bins],
            held: Vec::with_capacity(seg.segment_len),
            taken: 0,
            done: 0,
            non_finite: None,
        })
    }

    /// Take the next samples, in order (samples past the signal's length are
    /// counted, and refused by [`WelchAccumulator::finish`]).
    ///
    /// Per sample: held until its segment is whole, then the segment is
    /// detrended, windowed and transformed, `Σ_s |X_k^{(s)}|²` accumulated,
    /// and the `D` samples before the next segment's start dropped.
    pub fn extend(&mut self, x: &[f64]) {
        let l = self.seg.segment_len;
        for &v in x {
            if self.non_finite.is_none() && !v.is_finite() {
                self.non_finite = Some(self.taken);
            }
            self.taken += 1;
            if self.done == self.seg.n_segments || self.non_finite.is_some() {
                continue;
            }
            self.held.push(v);
            if self.held.len() == l {
                self.transform.transform(&self.held, &mut self.bins);
                for k in 0..self.bins.len() {
                    self.density[k] += self.bins[k].norm_sqr();
                }
                self.done += 1;
                self.held.drain(..self.seg.step.min(l));
            }
        }
    }

    /// The estimate.
    ///
    /// # Errors
    /// [`DspError::NonFinite`] at the first NaN or infinite sample;
    /// [`DspError::LengthMismatch`] when the samples taken (`b`) are not the
    /// signal's length (`a`).
    pub fn finish(mut self) -> Result<Psd, DspError> {
        if let Some(index) = self.non_finite {
            return Err(DspError::NonFinite { signal: "x", index });
        }
        if self.taken != self.signal_len {
            return Err(DspError::LengthMismatch {
                a: self.signal_len,
                b: self.taken,
            });
        }
        for k in 0..self.density.len() {
            self.density[k] *= self
                .transform
                .density_factor(k, self.fs_hz, self.seg.n_segments);
        }
        Ok(Psd {
            freq_hz: bin_frequencies(self.seg.segment_len, self.fs_hz),
            density: self.density,
            n_segments: self.seg.n_segments,
            segment_len: self.seg.segment_len,
            resolution_hz: self.fs_hz / self.seg.segment_len as f64,
        })
    }
}

/// Welch `S_xx`, `S_yy` and `S_xy = E[X* Y]` of `x` and `y`, both sampled at
/// `fs_hz`, in one pass (see the [module docs](self)).
///
/// # Errors
/// [`DspError::BadSampleRate`] unless `fs_hz` is finite and positive;
/// [`DspError::LengthMismatch`] if `x` and `y` differ in length;
/// [`DspError::TooShort`], [`DspError::BadSegment`], [`DspError::BadOverlap`]
/// as [`WelchConfig::segmentation`]; [`DspError::NonFinite`] at the first NaN
/// or infinite sample (of `x`, then of `y`).
pub fn cross_spectra(
    x: &[f64],
    y: &[f64],
    fs_hz: f64,
    config: &WelchConfig,
) -> Result<CrossSpectra, DspError> {
    let seg = validate_pair(x, y, fs_hz, config)?;
    let mut transform = SegmentTransform::new(seg.segment_len, config.detrend)?;
    let n_bins = transform.n_bins();
    let mut bx = vec![Complex64::ZERO; n_bins];
    let mut by = vec![Complex64::ZERO; n_bins];
    let mut sxx = vec![0.0; n_bins];
    let mut syy = vec![0.0; n_bins];
    let mut sxy = vec![Complex64::ZERO; n_bins];
    for s in 0..seg.n_segments {
        let start = s * seg.step;
        let end = start + seg.segment_len;
        transform.transform(&x[start..end], &mut bx);
        transform.transform(&y[start..end], &mut by);
        for k in 0..n_bins {
            sxx[k] += bx[k].norm_sqr();
            syy[k] += by[k].norm_sqr();
            sxy[k] += bx[k].conj() * by[k];
        }
    }
    for k in 0..n_bins {
        let c = transform.density_factor(k, fs_hz, seg.n_segments);
        sxx[k] *= c;
        syy[k] *= c;
        sxy[k] = sxy[k].scale(c);
    }
    Ok(CrossSpectra {
        freq_hz: bin_frequencies(seg.segment_len, fs_hz),
        sxx,
        syy,
        sxy,
        n_segments: seg.n_segments,
        segment_len: seg.segment_len,
        resolution_hz: fs_hz / seg.segment_len as f64,
    })
}

/// Welch cross-spectral density `S_xy = E[X* Y]`, scaled as the PSD
/// (see the [module docs](self)); `csd(x, x)` is the PSD of `x`.
///
/// # Errors
/// As [`cross_spectra`].
pub fn csd(x: &[f64], y: &[f64], fs_hz: f64, config: &WelchConfig) -> Result<Csd, DspError> {
    let cs = cross_spectra(x, y, fs_hz, config)?;
    Ok(Csd {
        freq_hz: cs.freq_hz,
        density: cs.sxy,
        n_segments: cs.n_segments,
        segment_len: cs.segment_len,
        resolution_hz: cs.resolution_hz,
    })
}

/// Ordinary coherence `γ²_xy = |S_xy|² / (S_xx S_yy)` of `x` and `y`
/// (see [`CrossSpectra::coherence`]).
///
/// # Errors
/// As [`cross_spectra`].
pub fn coherence(
    x: &[f64],
    y: &[f64],
    fs_hz: f64,
    config: &WelchConfig,
) -> Result<Coherence, DspError> {
    let cs = cross_spectra(x, y, fs_hz, config)?;
    Ok(Coherence {
        coherence: cs.coherence(),
        freq_hz: cs.freq_hz,
        n_segments: cs.n_segments,
        segment_len: cs.segment_len,
        resolution_hz: cs.resolution_hz,
    })
}

/// H1 frequency-response estimate `H_1 = S_xy / S_xx` from input `x` to output `y`
/// (see [`CrossSpectra::h1`]); unbiased by noise on the output.
///
/// # Errors
/// As [`cross_spectra`].
pub fn h1(x: &[f64], y: &[f64], fs_hz: f64, config: &WelchConfig) -> Result<Frf, DspError> {
    let cs = cross_spectra(x, y, fs_hz, config)?;
    Ok(Frf {
        h: cs.h1(),
        freq_hz: cs.freq_hz,
        n_segments: cs.n_segments,
        segment_len: cs.segment_len,
        resolution_hz: cs.resolution_hz,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::TAU;

    /// xorshift64 mapped to uniform `[−1, 1)`.
    fn noise(n: usize, mut state: u64) -> Vec<f64> {
        let mut x = Vec::with_capacity(n);
        for _ in 0..n {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            x.push((state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0);
        }
        x
    }

    #[test]
    fn default_segment_length() {
        assert_eq!(default_segment_len(16), Ok(16));
        assert_eq!(default_segment_len(63), Ok(16));
        assert_eq!(default_segment_len(64), Ok(16));
        assert_eq!(default_segment_len(127), Ok(16));
        assert_eq!(default_segment_len(128), Ok(32));
        assert_eq!(default_segment_len(1000), Ok(128));
        assert_eq!(default_segment_len(1 << 18), Ok(1 << 16));
        assert_eq!(
            default_segment_len(15),
            Err(DspError::TooShort {
                needed: 16,
                got: 15
            })
        );
    }

    #[test]
    fn segmentation_counts_whole_segments() {
        let c = WelchConfig::default();
        // n = 1000 → L = 128, D = 64, K = ⌊872/64⌋ + 1 = 14.
        assert_eq!(
            c.segmentation(1000),
            Ok(Segmentation {
                segment_len: 128,
                step: 64,
                n_segments: 14
            })
        );
        let c = WelchConfig {
            segment_len: Some(100),
            overlap: 0.0,
            ..WelchConfig::default()
        };
        assert_eq!(c.segmentation(1000).unwrap().n_segments, 10);
        let c = WelchConfig {
            segment_len: Some(10),
            overlap: 0.99,
            ..WelchConfig::default()
        };
        // ⌊9.9⌋ = 9 overlapping samples: step 1.
        assert_eq!(c.segmentation(20).unwrap().step, 1);
        assert_eq!(c.segmentation(20).unwrap().n_segments, 11);
        let c = WelchConfig {
            segment_len: Some(20),
            ..WelchConfig::default()
        };
        assert_eq!(c.segmentation(20).unwrap().n_segments, 1);
    }

    #[test]
    fn bad_segments_and_overlaps_are_refused() {
        for l in [0usize, 1, 101] {
            let c = WelchConfig {
                segment_len: Some(l),
                ..WelchConfig::default()
            };
            assert_eq!(
                c.segmentation(100),
                Err(DspError::BadSegment {
                    segment_len: l,
                    signal_len: 100,
                    min: MIN_SEGMENT_LEN
                })
            );
        }
        for overlap in [-0.1, 1.0, 1.5, f64::NAN] {
            let c = WelchConfig {
                overlap,
                ..WelchConfig::default()
            };
            assert!(matches!(
                c.segmentation(100),
                Err(DspError::BadOverlap { .. })
            ));
        }
    }

    #[test]
    fn parseval_holds_segment_by_segment() {
        // Σ S_xx Δf = (1/K) Σ_s Σ w² d² / Σ w², computed here from the definitions.
        let x = noise(1000, 7);
        for detrend in [Detrend::None, Detrend::Mean, Detrend::Linear] {
            for l in [64usize, 65] {
                let config = WelchConfig {
                    segment_len: Some(l),
                    overlap: 0.5,
                    detrend,
                };
                let p = psd(&x, 50.0, &config).unwrap();
                let seg = config.segmentation(x.len()).unwrap();
                let mut expected = 0.0;
                let mut sum_w2 = 0.0;
                for i in 0..l {
                    let w = (std::f64::consts::PI * i as f64 / l as f64).sin().powi(2);
                    sum_w2 += w * w;
                }
                for s in 0..seg.n_segments {
                    let mut d = x[s * seg.step..s * seg.step + l].to_vec();
                    detrend.apply(&mut d).unwrap();
                    for (i, &di) in d.iter().enumerate() {
                        let w = (std::f64::consts::PI * i as f64 / l as f64).sin().powi(2);
                        expected += w * w * di * di;
                    }
                }
                expected /= sum_w2 * seg.n_segments as f64;
                let got = p.mean_square();
                assert!(
                    (got - expected).abs() < 1e-12 * expected,
                    "{detrend:?}, L = {l}: {got} vs {expected}"
                );
            }
        }
    }

    #[test]
    fn psd_shape_and_frequencies() {
        let x = noise(4096, 3);
        let p = psd(&x, 200.0, &WelchConfig::default()).unwrap();
        assert_eq!(p.segment_len, 1024);
        assert_eq!(p.n_segments, 7);
        assert_eq!(p.density.len(), 513);
        assert_eq!(p.freq_hz[512], 100.0);
        assert!((p.resolution_hz - 200.0 / 1024.0).abs() < 1e-15);
        assert!(p.density.iter().all(|&g| g >= 0.0));
    }

    #[test]
    fn csd_of_a_signal_with_itself_is_its_psd() {
        let x = noise(3000, 11);
        let config = WelchConfig::default();
        let p = psd(&x, 10.0, &config).unwrap();
        let c = csd(&x, &x, 10.0, &config).unwrap();
        assert_eq!(c.freq_hz, p.freq_hz);
        assert_eq!(c.n_segments, p.n_segments);
        for k in 0..p.density.len() {
            assert!((c.density[k].re - p.density[k]).abs() <= 1e-14 * p.density[k]);
            assert_eq!(c.density[k].im, 0.0);
        }
    }

    #[test]
    fn csd_is_hermitian_in_its_arguments() {
        let x = noise(2048, 5);
        let y = noise(2048, 99);
        let config = WelchConfig::default();
        let a = csd(&x, &y, 1.0, &config).unwrap();
        let b = csd(&y, &x, 1.0, &config).unwrap();
        for k in 0..a.density.len() {
            assert!((a.density[k] - b.density[k].conj()).norm() < 1e-15);
        }
    }

    #[test]
    fn coherence_of_a_signal_with_a_scaled_copy_is_one() {
        let x = noise(4096, 17);
        let y: Vec<f64> = x.iter().map(|v| -3.0 * v).collect();
        let g = coherence(&x, &y, 1.0, &WelchConfig::default()).unwrap();
        for &c in &g.coherence {
            assert!((c - 1.0).abs() < 1e-12);
        }
        let h = h1(&x, &y, 1.0, &WelchConfig::default()).unwrap();
        for (m, p) in h.magnitude().iter().zip(h.phase_rad()) {
            assert!((m - 3.0).abs() < 1e-12 && (p.abs() - std::f64::consts::PI).abs() < 1e-12);
        }
    }

    #[test]
    fn csd_phase_lags_for_a_delayed_output() {
        // y_i = x_{i−1}: S_xy = E[X* Y] = S_xx e^{−iω}, so its phase is −2π f / f_s.
        let raw = noise(4097, 23);
        let x = &raw[1..];
        let y = &raw[..4096];
        let c = csd(x, y, 8.0, &WelchConfig::default()).unwrap();
        for k in [8usize, 32, 64, 100] {
            let expected = -TAU * c.freq_hz[k] / 8.0;
            let err = (c.density[k] * Complex64::from_polar(1.0, -expected)).arg();
            assert!(err.abs() < 0.05, "bin {k}: phase error {err}");
        }
    }

    #[test]
    fn zero_input_power_is_reported_as_nan() {
        let x = vec![0.0; 64];
        let y = noise(64, 1);
        let cs = cross_spectra(&x, &y, 1.0, &WelchConfig::default()).unwrap();
        assert!(cs.coherence().iter().all(|c| c.is_nan()));
        assert!(cs.h1().iter().all(|h| h.re.is_nan() && h.im.is_nan()));
    }

    #[test]
    fn sine_power_sits_at_its_frequency() {
        let fs_hz = 1000.0;
        let (a, f0) = (0.3, 123.4);
        let x: Vec<f64> = (0..20_000)
            .map(|i| a * (TAU * f0 * i as f64 / fs_hz).sin())
            .collect();
        let p = psd(&x, fs_hz, &WelchConfig::default()).unwrap();
        let band = 8.0 * p.resolution_hz;
        let in_band = p.band_mean_square(f0 - band, f0 + band);
        assert!(
            (in_band - a * a / 2.0).abs() < 1e-3 * a * a / 2.0,
            "{in_band}"
        );
        assert!((p.mean_square() - in_band).abs() < 1e-4 * in_band);
    }

    #[test]
    fn pair_errors() {
        let c = WelchConfig::default();
        let x = noise(64, 2);
        assert_eq!(
            csd(&x, &x[..63], 1.0, &c),
            Err(DspError::LengthMismatch { a: 64, b: 63 })
        );
        let mut y = x.clone();
        y[5] = f64::NAN;
        assert_eq!(
            h1(&x, &y, 1.0, &c),
            Err(DspError::NonFinite {
                signal: "y",
                index: 5
            })
        );
        assert_eq!(
            coherence(&y, &x, 1.0, &c),
            Err(DspError::NonFinite {
                signal: "x",
                index: 5
            })
        );
        assert!(matches!(
            psd(&x, -1.0, &c),
            Err(DspError::BadSampleRate { .. })
        ));
        assert_eq!(
            psd(&x[..10], 1.0, &c),
            Err(DspError::TooShort {
                needed: 16,
                got: 10
            })
        );
    }
}
