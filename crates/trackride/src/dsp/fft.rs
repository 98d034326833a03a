//! The real-input discrete Fourier transform: the one place that talks to the
//! FFT crate (`realfft`, over `rustfft`).
//!
//! `X_k = Σ_{i=0}^{n−1} x_i e^{−2πi·ik/n}` for the one-sided bins
//! `k = 0 … ⌊n/2⌋`, at frequencies `f_k = k·f_s / n`. The negative-frequency
//! bins of a real signal are the conjugates `X_{n−k} = X_k*` and are not stored.

use std::sync::Arc;

use num_complex::Complex64;
use realfft::{ComplexToReal, RealFftPlanner, RealToComplex};

/// A planned forward real DFT of fixed length with its own scratch buffers,
/// so repeated transforms allocate nothing.
pub(crate) struct RealDft {
    fft: Arc<dyn RealToComplex<f64>>,
    scratch: Vec<Complex64>,
    output: Vec<Complex64>,
}

impl RealDft {
    /// Plans a transform of `n ≥ 1` samples (any length; powers of two are fastest).
    pub(crate) fn new(n: usize) -> Self {
        let mut planner = RealFftPlanner::<f64>::new();
        let fft = planner.plan_fft_forward(n);
        let scratch = fft.make_scratch_vec();
        let output = fft.make_output_vec();
        Self {
            fft,
            scratch,
            output,
        }
    }

    /// Number of one-sided bins, `⌊n/2⌋ + 1`.
    pub(crate) fn n_bins(&self) -> usize {
        self.output.len()
    }

    /// Writes `X_0 … X_{⌊n/2⌋}` of `input` into `bins`.
    ///
    /// `input` is used as scratch and holds garbage afterwards.
    ///
    /// # Panics
    /// If `input.len() ≠ n` or `bins.len() ≠ ⌊n/2⌋ + 1`: the callers own both
    /// buffers and size them from the plan, so a mismatch is a programming error.
    pub(crate) fn forward(&mut self, input: &mut [f64], bins: &mut [Complex64]) {
        assert_eq!(bins.len(), self.output.len(), "bin buffer length");
        self.fft
            .process_with_scratch(input, &mut self.output, &mut self.scratch)
            .expect("input length is the planned length");
        bins.copy_from_slice(&self.output);
    }
}

/// A planned inverse real DFT of fixed length `n`, unnormalised:
/// `x_i = Σ_{k=0}^{n−1} X_k e^{+2πi·ik/n}` from the one-sided bins
/// `X_0 … X_{⌊n/2⌋}` (the others are their conjugates), so
/// `inverse(forward(x)) = n·x`.
pub(crate) struct RealInverseDft {
    fft: Arc<dyn ComplexToReal<f64>>,
    scratch: Vec<Complex64>,
    input: Vec<Complex64>,
}

impl RealInverseDft {
    /// Plans an inverse transform producing `n ≥ 1` samples.
    pub(crate) fn new(n: usize) -> Self {
        let mut planner = RealFftPlanner::<f64>::new();
        let fft = planner.plan_fft_inverse(n);
        let scratch = fft.make_scratch_vec();
        let input = fft.make_input_vec();
        Self {
            fft,
            scratch,
            input,
        }
    }

    /// Writes the `n` samples whose one-sided spectrum is `bins` into `out`.
    /// The imaginary parts of the DC bin and (even `n`) the Nyquist bin are
    /// taken as zero, as they are for the spectrum of any real signal.
    ///
    /// # Panics
    /// If `bins.len() ≠ ⌊n/2⌋ + 1` or `out.len() ≠ n` (programming errors,
    /// as for [`RealDft::forward`]).
    pub(crate) fn inverse(&mut self, bins: &[Complex64], out: &mut [f64]) {
        assert_eq!(bins.len(), self.input.len(), "bin buffer length");
        let n = out.len();
        for k in 0..bins.len() {
            let im = if is_unpaired(k, n) { 0.0 } else { bins[k].im };
            self.input[k] = Complex64::new(bins[k].re, im);
        }
        self.fft
            .process_with_scratch(&mut self.input, out, &mut self.scratch)
            .expect("lengths are the planned lengths");
    }
}

/// Bin frequencies `f_k = k·f_s / n`, Hz, for `k = 0 … ⌊n/2⌋`.
pub(crate) fn bin_frequencies(n: usize, fs_hz: f64) -> Vec<f64> {
    let df = fs_hz / n as f64;
    let mut f = Vec::with_capacity(n / 2 + 1);
    for k in 0..=n / 2 {
        f.push(k as f64 * df);
    }
    f
}

/// Whether bin `k` of an `n`-point one-sided spectrum has no negative-frequency
/// twin: DC (`k = 0`) and, for even `n`, Nyquist (`k = n/2`). Every other bin
/// stands for the pair `±f_k` and is doubled in one-sided scalings.
pub(crate) fn is_unpaired(k: usize, n: usize) -> bool {
    k == 0 || (n % 2 == 0 && k == n / 2)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::TAU;

    /// The definition, O(n²).
    fn direct_dft(x: &[f64]) -> Vec<Complex64> {
        let n = x.len();
        let mut out = Vec::with_capacity(n / 2 + 1);
        for k in 0..=n / 2 {
            let mut acc = Complex64::ZERO;
            for (i, &xi) in x.iter().enumerate() {
                // Reduce i·k mod n first so the angle stays small and exact.
                let angle = -TAU * ((i * k) % n) as f64 / n as f64;
                acc += Complex64::from_polar(xi, angle);
            }
            out.push(acc);
        }
        out
    }

    #[test]
    fn matches_the_definition_for_even_and_odd_lengths() {
        for n in [1usize, 2, 3, 8, 15, 64, 100, 127] {
            let x: Vec<f64> = (0..n)
                .map(|i| ((i * 7919) % 13) as f64 - 6.0 + 0.25 * i as f64)
                .collect();
            let mut input = x.clone();
            let mut plan = RealDft::new(n);
            let mut bins = vec![Complex64::ZERO; plan.n_bins()];
            plan.forward(&mut input, &mut bins);
            let reference = direct_dft(&x);
            assert_eq!(bins.len(), n / 2 + 1);
            for (k, (a, b)) in bins.iter().zip(&reference).enumerate() {
                assert!(
                    (*a - *b).norm() < 1e-10,
                    "n = {n}, bin {k}: fft {a:?}, dft {b:?}"
                );
            }
        }
    }

    #[test]
    fn plan_is_reusable() {
        let mut plan = RealDft::new(16);
        let mut bins = vec![Complex64::ZERO; plan.n_bins()];
        let mut ones = vec![1.0; 16];
        plan.forward(&mut ones, &mut bins);
        assert!((bins[0].re - 16.0).abs() < 1e-12);
        let mut impulse = vec![0.0; 16];
        impulse[0] = 1.0;
        plan.forward(&mut impulse, &mut bins);
        for b in &bins {
            assert!((*b - Complex64::new(1.0, 0.0)).norm() < 1e-14);
        }
    }

    #[test]
    fn inverse_undoes_forward_times_n() {
        for n in [1usize, 2, 7, 16, 33] {
            let x: Vec<f64> = (0..n)
                .map(|i| (i as f64 * 0.7).sin() + 0.1 * i as f64)
                .collect();
            let mut fwd = RealDft::new(n);
            let mut bins = vec![Complex64::ZERO; fwd.n_bins()];
            fwd.forward(&mut x.clone(), &mut bins);
            let mut back = vec![0.0; n];
            RealInverseDft::new(n).inverse(&bins, &mut back);
            for i in 0..n {
                assert!(
                    (back[i] / n as f64 - x[i]).abs() < 1e-12,
                    "n = {n}, i = {i}"
                );
            }
        }
    }

    #[test]
    fn frequencies_and_pairing() {
        assert_eq!(bin_frequencies(4, 8.0), vec![0.0, 2.0, 4.0]);
        assert_eq!(bin_frequencies(5, 10.0), vec![0.0, 2.0, 4.0]);
        assert!(is_unpaired(0, 4) && !is_unpaired(1, 4) && is_unpaired(2, 4));
        assert!(is_unpaired(0, 5) && !is_unpaired(1, 5) && !is_unpaired(2, 5));
    }
}
