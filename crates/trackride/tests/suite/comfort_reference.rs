//! ISO 2631-1 reference tests: the weighting factors against the standard's
//! one-third-octave table, and time-domain weighting against the
//! frequency-domain definition for sines, a multi-tone and a random signal.

use std::f64::consts::{SQRT_2, TAU};

use trackride::comfort::iso2631::{UpwardStep, WeightingParams};
use trackride::comfort::{Weighting, WeightingFilter, weight, weighted_rms_from_psd};
use trackride::dsp::{self, WelchConfig};
use trackride::terrain::rng::SplitMix64;

/// ISO 2631-1:1997, Table 3 (principal frequency weightings in one-third
/// octaves): nominal band centre (Hz) and the weighting factor × 1000 as
/// printed. The number of decimals printed sets the tolerance.
///
/// Wd at 10 Hz is printed as 212; the standard's own definition (Annex A)
/// gives 201.7, and every other entry of the three columns agrees with the
/// definition to within one unit of its last digit, so 212 is taken as a
/// misprint and the definition's value 202 is used.
const WK: [(f64, &str); 37] = [
    (0.1, "31.2"),
    (0.125, "48.6"),
    (0.16, "79.0"),
    (0.2, "121"),
    (0.25, "182"),
    (0.315, "263"),
    (0.4, "352"),
    (0.5, "418"),
    (0.63, "459"),
    (0.8, "477"),
    (1.0, "482"),
    (1.25, "484"),
    (1.6, "494"),
    (2.0, "531"),
    (2.5, "631"),
    (3.15, "804"),
    (4.0, "967"),
    (5.0, "1039"),
    (6.3, "1054"),
    (8.0, "1036"),
    (10.0, "988"),
    (12.5, "902"),
    (16.0, "768"),
    (20.0, "636"),
    (25.0, "513"),
    (31.5, "405"),
    (40.0, "314"),
    (50.0, "246"),
    (63.0, "186"),
    (80.0, "132"),
    (100.0, "88.7"),
    (125.0, "54.0"),
    (160.0, "28.5"),
    (200.0, "15.2"),
    (250.0, "7.90"),
    (315.0, "3.98"),
    (400.0, "1.95"),
];

const WD: [(f64, &str); 37] = [
    (0.1, "62.4"),
    (0.125, "97.3"),
    (0.16, "158"),
    (0.2, "243"),
    (0.25, "365"),
    (0.315, "530"),
    (0.4, "713"),
    (0.5, "853"),
    (0.63, "944"),
    (0.8, "992"),
    (1.0, "1011"),
    (1.25, "1008"),
    (1.6, "968"),
    (2.0, "890"),
    (2.5, "776"),
    (3.15, "642"),
    (4.0, "512"),
    (5.0, "409"),
    (6.3, "323"),
    (8.0, "253"),
    (10.0, "202"), // printed 212, see above
    (12.5, "161"),
    (16.0, "125"),
    (20.0, "100"),
    (25.0, "80.0"),
    (31.5, "63.2"),
    (40.0, "49.4"),
    (50.0, "38.8"),
    (63.0, "29.5"),
    (80.0, "21.1"),
    (100.0, "14.1"),
    (125.0, "8.63"),
    (160.0, "4.55"),
    (200.0, "2.43"),
    (250.0, "1.26"),
    (315.0, "0.64"),
    (400.0, "0.31"),
];

const WF: [(f64, &str); 24] = [
    (0.02, "24.2"),
    (0.025, "37.7"),
    (0.0315, "59.7"),
    (0.04, "97.1"),
    (0.05, "157"),
    (0.063, "267"),
    (0.08, "461"),
    (0.1, "695"),
    (0.125, "895"),
    (0.16, "1006"),
    (0.2, "992"),
    (0.25, "854"),
    (0.315, "619"),
    (0.4, "384"),
    (0.5, "224"),
    (0.63, "116"),
    (0.8, "53.0"),
    (1.0, "23.5"),
    (1.25, "9.98"),
    (1.6, "3.77"),
    (2.0, "1.55"),
    (2.5, "0.64"),
    (3.15, "0.25"),
    (4.0, "0.097"),
];

/// The printed value and one unit of its last digit.
fn printed(s: &str) -> (f64, f64) {
    let decimals = s.split_once('.').map_or(0, |(_, d)| d.len());
    (s.parse().unwrap(), 10f64.powi(-(decimals as i32)))
}

/// Bands where `|W(f)|·1000` differs from the print by more than one unit
/// of the last digit (the print rounds to ±½ unit; two entries, Wk at 1.25
/// and 16 Hz, sit 0.5–0.7 unit away, so one unit is allowed).
fn table_misses(params: &WeightingParams, table: &[(f64, &str)]) -> Vec<String> {
    let mut misses = Vec::new();
    for &(f, text) in table {
        let (value, unit) = printed(text);
        let computed = 1000.0 * params.response(f).norm();
        if (computed - value).abs() > unit {
            misses.push(format!("{f} Hz: {computed:.4} vs {text}"));
        }
    }
    misses
}

#[test]
fn weighting_factors_match_the_standards_table() {
    for (w, table) in [
        (Weighting::Wk, &WK[..]),
        (Weighting::Wd, &WD[..]),
        (Weighting::Wf, &WF[..]),
    ] {
        let misses = table_misses(&w.params(), table);
        assert!(misses.is_empty(), "{}: {misses:?}", w.name());
    }
    // The misprint: the definition is 5 % below the printed 212.
    let wd10 = 1000.0 * Weighting::Wd.magnitude(10.0);
    assert!((wd10 - 201.7).abs() < 0.05, "{wd10}");
}

#[test]
fn the_table_check_catches_a_wrong_parameter() {
    // Each Annex A parameter moved by 2 % (Q₁, Q₂ to 0.71 as some texts
    // round them) makes some band miss the table.
    let wk = Weighting::Wk.params();
    let step = wk.step.unwrap();
    let variants: Vec<(&str, WeightingParams)> = vec![
        ("f1", WeightingParams { f1_hz: 0.408, ..wk }),
        ("f2", WeightingParams { f2_hz: 102.0, ..wk }),
        (
            "f3",
            WeightingParams {
                f3_hz: Some(12.75),
                ..wk
            },
        ),
        ("f4", WeightingParams { f4_hz: 12.75, ..wk }),
        ("Q4", WeightingParams { q4: 0.6426, ..wk }),
        (
            "f5",
            WeightingParams {
                step: Some(UpwardStep {
                    f5_hz: 2.4174,
                    ..step
                }),
                ..wk
            },
        ),
        (
            "Q6",
            WeightingParams {
                step: Some(UpwardStep { q6: 0.9282, ..step }),
                ..wk
            },
        ),
        ("Q1 = 0.71", WeightingParams { q1: 0.71, ..wk }),
        (
            "step normalised to 1 at DC",
            WeightingParams {
                step: Some(UpwardStep {
                    f5_hz: 3.35,
                    f6_hz: 2.37,
                    ..step
                }),
                ..wk
            },
        ),
    ];
    for (name, p) in variants {
        assert!(!table_misses(&p, &WK).is_empty(), "{name} went unnoticed");
    }
}

/// `A sin(2π f i/fs)`.
fn sine(a: f64, f: f64, fs: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| a * (TAU * f * i as f64 / fs).sin())
        .collect()
}

fn rms(x: &[f64]) -> f64 {
    (x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64).sqrt()
}

/// Nominal one-third-octave centres from `lo` to `hi` (from the tables).
fn bands(lo: f64, hi: f64) -> Vec<f64> {
    let mut f: Vec<f64> = WK
        .iter()
        .chain(WF.iter())
        .map(|(f, _)| *f)
        .filter(|f| (lo..=hi).contains(f))
        .collect();
    f.sort_by(f64::total_cmp);
    f.dedup();
    f
}

#[test]
fn sine_rms_in_time_equals_a_w_over_root_two() {
    // Time domain: the digital filter from rest, the RMS over a whole number
    // of periods after the start-up transient. Frequency domain: A|W(f)|/√2.
    let fs = 1000.0;
    for (w, lo, hi, settle_s) in [
        (Weighting::Wk, 0.5, 80.0, 20.0),
        (Weighting::Wd, 0.5, 80.0, 20.0),
        (Weighting::Wf, 0.1, 0.5, 120.0),
    ] {
        let mut worst: f64 = 0.0;
        for f in bands(lo, hi) {
            let a = 1.3;
            let periods = (10.0 * f).ceil().max(10.0);
            let len = (periods / f * fs).round() as usize;
            let skip = (settle_s * fs) as usize;
            let x = sine(a, f, fs, skip + len);
            let y = weight(&x, fs, w).unwrap();
            let time_rms = rms(&y[skip..]);
            let freq_rms = a * w.magnitude(f) / SQRT_2;
            let err = time_rms / freq_rms - 1.0;
            assert!(
                err.abs() < 0.01,
                "{} at {f} Hz: {time_rms} vs {freq_rms}",
                w.name()
            );
            worst = worst.max(err.abs());
        }
        // The filter does much better than the 1 % asked for.
        assert!(worst < 0.007, "{}: worst {worst}", w.name());
    }
}

#[test]
fn multitone_rms_equals_the_sum_over_its_tones() {
    // Σ A_k sin(2π f_k t + φ_k): a_w² = Σ A_k² |W(f_k)|² / 2.
    let fs = 1000.0;
    let tones = [
        (0.5, 0.8),
        (1.0, 0.5),
        (2.5, 1.0),
        (4.0, 1.2),
        (6.3, 0.9),
        (12.5, 0.6),
        (25.0, 0.4),
        (50.0, 0.3),
        (80.0, 0.2),
    ];
    let n = 120_000;
    let skip = 20_000;
    let mut x = vec![0.0; n];
    for (k, &(f, a)) in tones.iter().enumerate() {
        let phase = 0.7 * k as f64;
        for (i, v) in x.iter_mut().enumerate() {
            *v += a * (TAU * f * i as f64 / fs + phase).sin();
        }
    }
    for w in [Weighting::Wk, Weighting::Wd] {
        let y = weight(&x, fs, w).unwrap();
        let time_rms = rms(&y[skip..]);
        let mut sum = 0.0;
        for &(f, a) in &tones {
            sum += a * a * w.magnitude(f).powi(2) / 2.0;
        }
        let freq_rms = sum.sqrt();
        assert!(
            (time_rms / freq_rms - 1.0).abs() < 0.01,
            "{}: {time_rms} vs {freq_rms}",
            w.name()
        );
    }
}

/// White Gaussian noise (Box–Muller on SplitMix64), unit variance.
fn white_noise(n: usize, seed: u64) -> Vec<f64> {
    let mut rng = SplitMix64::new(seed);
    let mut x = Vec::with_capacity(n);
    while x.len() < n {
        let u1 = 1.0 - rng.next_f64(); // (0, 1]
        let u2 = rng.next_f64();
        let r = (-2.0 * u1.ln()).sqrt();
        x.push(r * (TAU * u2).cos());
        x.push(r * (TAU * u2).sin());
    }
    x.truncate(n);
    x
}

#[test]
fn random_signal_rms_in_time_equals_the_weighted_psd_integral() {
    // a_w from the filtered record against √(Σ |W(f_k)|² G(f_k) Δf) from the
    // Welch PSD of the unfiltered record (8.192 s Hann segments, 50 % overlap).
    let fs = 1000.0;
    let n = 400_000;
    let skip = 20_000;
    let x = white_noise(n, 2631);
    let cfg = WelchConfig {
        segment_len: Some(8192),
        ..WelchConfig::default()
    };
    let psd = dsp::psd(&x[skip..], fs, &cfg).unwrap();
    for w in [Weighting::Wk, Weighting::Wd] {
        let y = weight(&x, fs, w).unwrap();
        let time_rms = rms(&y[skip..]);
        let freq_rms =
            weighted_rms_from_psd(&psd.freq_hz, &psd.density, psd.resolution_hz, w).unwrap();
        assert!(
            (time_rms / freq_rms - 1.0).abs() < 0.01,
            "{}: {time_rms} vs {freq_rms}",
            w.name()
        );
    }
}

#[test]
fn filter_accuracy_is_reported_for_the_band_it_covers() {
    let f = WeightingFilter::new(Weighting::Wk, 1000.0).unwrap();
    assert_eq!(f.accuracy_band_hz(), (0.5, 80.0));
    assert!(
        f.max_magnitude_error() < 0.006,
        "{}",
        f.max_magnitude_error()
    );
    assert!(f.max_phase_error_deg() < 2.0, "{}", f.max_phase_error_deg());
    // At 400 Hz sampling the accuracy band stops at 32 Hz.
    let g = WeightingFilter::new(Weighting::Wk, 400.0).unwrap();
    assert_eq!(g.accuracy_band_hz(), (0.5, 32.0));
}
