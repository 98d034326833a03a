//! Sensitivity indices of design studies against published closed forms:
//! Sobol' indices of the Ishigami function, of a linear model and of
//! Sobol's g function; rank-regression coefficients of linear and monotone
//! models; the rule for failed outputs; determinism by seed; errors.

use std::f64::consts::PI;

use trackride::study::design::sampling::{SamplingError, sobol};
use trackride::study::design::sensitivity::{
    MIN_BASE_ROWS, SaltelliDesign, SensitivityError, SobolIndices, srrc,
};
use trackride::terrain::rng::SplitMix64;

/// Evaluate `f` at every point of the design.
fn outputs(design: &SaltelliDesign, f: impl Fn(&[f64]) -> f64) -> Vec<f64> {
    design.points().iter().map(|p| f(p)).collect()
}

/// Assert that every estimate is within `tol` of the closed form and that
/// the closed form lies in the bootstrap interval, and that the intervals
/// are informative (narrower than `width`).
fn check(found: &SobolIndices, first: &[f64], total: &[f64], tol: f64, width: f64) {
    assert_eq!(found.indices.len(), first.len());
    for (i, (ix, (&s, &st))) in found
        .indices
        .iter()
        .zip(first.iter().zip(total))
        .enumerate()
    {
        let msg = format!("input {i}: {ix:?}, want S = {s:.4}, ST = {st:.4}");
        assert!((ix.first_order - s).abs() < tol, "{msg}");
        assert!((ix.total - st).abs() < tol, "{msg}");
        assert!(
            ix.first_order_ci[0] <= s && s <= ix.first_order_ci[1],
            "{msg}"
        );
        assert!(ix.total_ci[0] <= st && st <= ix.total_ci[1], "{msg}");
        assert!(ix.first_order_ci[0] <= ix.first_order && ix.first_order <= ix.first_order_ci[1]);
        assert!(ix.total_ci[0] <= ix.total && ix.total <= ix.total_ci[1]);
        assert!(ix.first_order_ci[1] - ix.first_order_ci[0] < width, "{msg}");
        assert!(ix.total_ci[1] - ix.total_ci[0] < width, "{msg}");
    }
}

/// Ishigami & Homma (1990): `f = sin x1 + a sin² x2 + b x3⁴ sin x1` on
/// `[−π, π]^3`.
fn ishigami(u: &[f64], a: f64, b: f64) -> f64 {
    let x: Vec<f64> = u.iter().map(|&u| -PI + 2.0 * PI * u).collect();
    x[0].sin() + a * x[1].sin().powi(2) + b * x[2].powi(4) * x[0].sin()
}

/// Closed-form first-order and total indices of the Ishigami function
/// (e.g. Saltelli et al., *Global Sensitivity Analysis: The Primer*, 2008):
/// `V = a²/8 + bπ⁴/5 + b²π⁸/18 + 1/2`, `V_1 = (1 + bπ⁴/5)²/2`,
/// `V_2 = a²/8`, `V_3 = 0`, `V_13 = 8 b² π⁸ / 225`.
fn ishigami_indices(a: f64, b: f64) -> ([f64; 3], [f64; 3]) {
    let pi4 = PI.powi(4);
    let pi8 = PI.powi(8);
    let v = a * a / 8.0 + b * pi4 / 5.0 + b * b * pi8 / 18.0 + 0.5;
    let v1 = (1.0 + b * pi4 / 5.0).powi(2) / 2.0;
    let v2 = a * a / 8.0;
    let v13 = 8.0 * b * b * pi8 / 225.0;
    ([v1 / v, v2 / v, 0.0], [(v1 + v13) / v, v2 / v, v13 / v])
}

#[test]
fn ishigami_indices_match_the_closed_form() {
    let (a, b) = (7.0, 0.1);
    let (first, total) = ishigami_indices(a, b);
    // The closed form as it is usually quoted to four digits.
    let quoted = ([0.3139, 0.4424, 0.0], [0.5576, 0.4424, 0.2437]);
    for (x, q) in first
        .iter()
        .chain(&total)
        .zip(quoted.0.iter().chain(&quoted.1))
    {
        assert!((x - q).abs() < 5e-5, "{x} vs {q}");
    }
    let design = SaltelliDesign::new(1 << 12, 3, 2024).unwrap();
    let f = outputs(&design, |u| ishigami(u, a, b));
    let found = design.indices(&f, 500, 0.95, 7).unwrap();
    assert_eq!(found.base_rows_used, 1 << 12);
    assert_eq!(found.base_rows_dropped, 0);
    assert_eq!(found.resamples, 500);
    let pi4 = PI.powi(4);
    let variance = a * a / 8.0 + b * pi4 / 5.0 + b * b * PI.powi(8) / 18.0 + 0.5;
    assert!(
        (found.variance / variance - 1.0).abs() < 0.02,
        "{}",
        found.variance
    );
    check(&found, &first, &total, 0.02, 0.15);
}

/// `f = Σ c_i x_i` with independent uniform inputs: `S_i = S_Ti = c_i² / Σ c²`
/// exactly.
#[test]
fn linear_model_indices_are_the_squared_coefficient_shares() {
    let c = [1.0, -2.0, 3.0, 0.5];
    let sum2: f64 = c.iter().map(|c| c * c).sum();
    let share: Vec<f64> = c.iter().map(|c| c * c / sum2).collect();
    let design = SaltelliDesign::new(1 << 10, c.len(), 5).unwrap();
    let f = outputs(&design, |x| x.iter().zip(&c).map(|(x, c)| x * c).sum());
    let found = design.indices(&f, 300, 0.95, 1).unwrap();
    check(&found, &share, &share, 0.01, 0.15);
    // An additive model: the indices add up to one.
    let s: f64 = found.indices.iter().map(|i| i.first_order).sum();
    assert!((s - 1.0).abs() < 0.02, "{s}");
}

/// Sobol's g function (Sobol' 1993) `g = Π (|4x_i − 2| + a_i)/(1 + a_i)`
/// on `[0, 1]^6`: `V_i = 1 / (3 (1 + a_i)²)`, `V = Π (1 + V_i) − 1`,
/// `S_i = V_i / V`, `S_Ti = V_i Π_{j≠i} (1 + V_j) / V`.
#[test]
fn sobol_g_function_indices_match_the_closed_form() {
    let a = [0.0, 1.0, 4.5, 9.0, 99.0, 99.0];
    let vi: Vec<f64> = a
        .iter()
        .map(|a| 1.0 / (3.0 * (1.0 + a) * (1.0 + a)))
        .collect();
    let v = vi.iter().map(|v| 1.0 + v).product::<f64>() - 1.0;
    let first: Vec<f64> = vi.iter().map(|x| x / v).collect();
    let total: Vec<f64> = (0..a.len())
        .map(|i| {
            let others: f64 = (0..a.len())
                .filter(|&j| j != i)
                .map(|j| 1.0 + vi[j])
                .product();
            vi[i] * others / v
        })
        .collect();
    let design = SaltelliDesign::new(1 << 12, a.len(), 3).unwrap();
    let f = outputs(&design, |x| {
        x.iter()
            .zip(&a)
            .map(|(x, a)| ((4.0 * x - 2.0).abs() + a) / (1.0 + a))
            .product()
    });
    let found = design.indices(&f, 500, 0.95, 2).unwrap();
    check(&found, &first, &total, 0.03, 0.2);
}

/// Point order: A rows, B rows, then AB_1 … AB_d; A and B are the two
/// halves of one Sobol' sequence in 2d dimensions.
#[test]
fn saltelli_points_are_a_b_and_the_ab_matrices_in_order() {
    let (n, d) = (16, 3);
    let design = SaltelliDesign::new(n, d, 9).unwrap();
    let p = design.points();
    assert_eq!(p.len(), n * (d + 2));
    assert_eq!(design.point_count(), p.len());
    let joint = sobol(n, 2 * d, 9).unwrap();
    for j in 0..n {
        assert_eq!(p[j][..], joint[j][..d]);
        assert_eq!(p[n + j][..], joint[j][d..]);
        for i in 0..d {
            let ab = &p[(2 + i) * n + j];
            for k in 0..d {
                let want = if k == i { joint[j][d + k] } else { joint[j][k] };
                assert_eq!(ab[k], want, "AB_{i} row {j} column {k}");
            }
        }
    }
    assert_eq!(
        SaltelliDesign::new(0, 3, 1).unwrap_err(),
        SensitivityError::Sampling(SamplingError::Empty)
    );
    assert!(matches!(
        SaltelliDesign::new(5_000_000, 3, 1),
        Err(SensitivityError::Sampling(SamplingError::TooMany {
            points: 25_000_000
        }))
    ));
}

/// A base row with any non-finite output is dropped whole: which of its
/// outputs failed, and what its other outputs are, does not matter.
#[test]
fn failed_outputs_drop_their_base_row() {
    let n = 256;
    let design = SaltelliDesign::new(n, 3, 4).unwrap();
    let f = outputs(&design, |u| ishigami(u, 7.0, 0.1));
    let clean = design.indices(&f, 200, 0.9, 3).unwrap();

    // Row 5 fails in A; row 40 in AB_2 (and B). Then the same rows fail
    // elsewhere, with garbage in their other outputs. `ab(i, j)`: row j of
    // AB_(i+1).
    let ab = |i: usize, j: usize| (2 + i) * n + j;
    let mut one = f.clone();
    one[5] = f64::NAN;
    one[ab(1, 40)] = f64::INFINITY;
    one[n + 40] = f64::NAN;
    let mut two = f.clone();
    two[ab(2, 5)] = f64::NEG_INFINITY;
    two[5] = 1e9;
    two[n + 5] = -3e7;
    two[40] = f64::NAN;
    two[ab(0, 40)] = 123.0;
    let a = design.indices(&one, 200, 0.9, 3).unwrap();
    let b = design.indices(&two, 200, 0.9, 3).unwrap();
    assert_eq!(a, b);
    assert_eq!(a.base_rows_dropped, 2);
    assert_eq!(a.base_rows_used, n - 2);
    assert_ne!(a.indices, clean.indices);
    // Still close to the full-sample estimate.
    for (x, y) in a.indices.iter().zip(&clean.indices) {
        assert!((x.first_order - y.first_order).abs() < 0.05);
        assert!((x.total - y.total).abs() < 0.05);
    }

    // A random tenth of the outputs fails: about a third of the rows go
    // (1 − 0.9⁵), and the indices stay near the closed form.
    let big = 1 << 12;
    let design = SaltelliDesign::new(big, 3, 8).unwrap();
    let mut f = outputs(&design, |u| ishigami(u, 7.0, 0.1));
    let mut rng = SplitMix64::new(77);
    for v in f.iter_mut() {
        if rng.next_f64() < 0.1 {
            *v = f64::NAN;
        }
    }
    let found = design.indices(&f, 300, 0.95, 5).unwrap();
    let dropped = found.base_rows_dropped as f64 / big as f64;
    assert!(
        (dropped - (1.0 - 0.9_f64.powi(5))).abs() < 0.03,
        "{dropped}"
    );
    let (first, total) = ishigami_indices(7.0, 0.1);
    check(&found, &first, &total, 0.03, 0.2);

    // Too few rows left.
    let design = SaltelliDesign::new(MIN_BASE_ROWS + 1, 2, 1).unwrap();
    let mut f = outputs(&design, |x| x[0] + x[1]);
    f[0] = f64::NAN;
    f[1] = f64::NAN;
    assert_eq!(
        design.indices(&f, 10, 0.9, 1),
        Err(SensitivityError::TooFewBaseRows {
            usable: MIN_BASE_ROWS - 1,
            base: MIN_BASE_ROWS + 1,
            min: MIN_BASE_ROWS
        })
    );
}

#[test]
fn same_seeds_same_indices() {
    let run = |design_seed, boot_seed| {
        let design = SaltelliDesign::new(512, 3, design_seed).unwrap();
        let f = outputs(&design, |u| ishigami(u, 7.0, 0.1));
        design.indices(&f, 100, 0.95, boot_seed).unwrap()
    };
    let base = run(1, 1);
    assert_eq!(base, run(1, 1));
    // Another bootstrap seed: the same estimates, other intervals.
    let other = run(1, 2);
    for (x, y) in base.indices.iter().zip(&other.indices) {
        assert_eq!(x.first_order, y.first_order);
        assert_eq!(x.total, y.total);
    }
    assert_ne!(base.indices, other.indices);
    // Another design seed: other points, other estimates.
    let shifted = run(2, 1);
    assert_ne!(base.indices[0].first_order, shifted.indices[0].first_order);
}

#[test]
fn sobol_index_errors() {
    let design = SaltelliDesign::new(32, 2, 1).unwrap();
    let f = outputs(&design, |x| x[0] - x[1]);
    assert_eq!(
        design.indices(&f[1..], 10, 0.9, 1),
        Err(SensitivityError::OutputCount {
            expected: 128,
            got: 127
        })
    );
    for c in [0.0, 1.0, -0.5, f64::NAN] {
        assert!(matches!(
            design.indices(&f, 10, c, 1),
            Err(SensitivityError::BadConfidence { .. })
        ));
    }
    assert_eq!(
        design.indices(&f, 0, 0.9, 1),
        Err(SensitivityError::NoResamples)
    );
    let constant = vec![2.5; f.len()];
    assert_eq!(
        design.indices(&constant, 10, 0.9, 1),
        Err(SensitivityError::ZeroVariance)
    );
    // Round-off around a large constant is still no variance.
    let nearly: Vec<f64> = (0..f.len())
        .map(|i| 1e6 + if i % 2 == 0 { 1e-10 } else { 0.0 })
        .collect();
    assert_eq!(
        design.indices(&nearly, 10, 0.9, 1),
        Err(SensitivityError::ZeroVariance)
    );
    // A variance that is small but real is fine.
    let small: Vec<f64> = f.iter().map(|v| 1e6 + 1e-3 * v).collect();
    let found = design.indices(&small, 50, 0.9, 1).unwrap();
    assert!((found.indices[0].first_order - 0.5).abs() < 0.05);
}

fn lhs_points(n: usize, d: usize, seed: u64) -> Vec<Vec<f64>> {
    trackride::study::design::sampling::latin_hypercube(n, d, seed).unwrap()
}

/// For `f = Σ c_i x_i` with uniform inputs, the standardised (linear)
/// regression coefficients are `c_i / √Σc²`; the rank transform of the
/// output bends it only slightly, so the SRRC are close to those and the
/// rank regression explains nearly all the rank variance.
#[test]
fn srrc_of_a_linear_model_are_the_normalised_coefficients() {
    let c = [1.0, -2.0, 3.0, 0.0];
    let norm = c.iter().map(|c| c * c).sum::<f64>().sqrt();
    let points = lhs_points(2000, c.len(), 12);
    let f: Vec<f64> = points
        .iter()
        .map(|x| x.iter().zip(&c).map(|(x, c)| x * c).sum())
        .collect();
    let s = srrc(&points, &f).unwrap();
    assert_eq!(s.rows_used, 2000);
    assert_eq!(s.rows_dropped, 0);
    for (b, c) in s.coefficients.iter().zip(&c) {
        assert!((b - c / norm).abs() < 0.03, "{:?}", s.coefficients);
    }
    assert!(s.r_squared > 0.97 && s.r_squared <= 1.0, "{}", s.r_squared);
}

/// A monotone nonlinear function: the ranks see through it.
#[test]
fn srrc_of_monotone_nonlinear_functions() {
    let points = lhs_points(500, 3, 4);
    // One input, through a steep monotone map: exactly its rank.
    let f: Vec<f64> = points.iter().map(|x| (8.0 * x[1]).exp()).collect();
    let s = srrc(&points, &f).unwrap();
    assert!(
        (s.coefficients[1] - 1.0).abs() < 1e-9,
        "{:?}",
        s.coefficients
    );
    assert!(s.coefficients[0].abs() < 1e-9 && s.coefficients[2].abs() < 1e-9);
    assert!((s.r_squared - 1.0).abs() < 1e-9);
    // Any monotone map of the output gives identical coefficients, and a
    // decreasing one flips their sign.
    let g: Vec<f64> = f.iter().map(|v| v.ln().powi(3)).collect();
    assert_eq!(srrc(&points, &g).unwrap(), s);
    let h: Vec<f64> = f.iter().map(|v| -v).collect();
    let flipped = srrc(&points, &h).unwrap();
    for (a, b) in flipped.coefficients.iter().zip(&s.coefficients) {
        assert!((a + b).abs() < 1e-12);
    }
    // Several inputs: signs and order of influence, high R².
    let f: Vec<f64> = points
        .iter()
        .map(|x| (3.0 * x[0]).exp() + 2.0 * (3.0 * x[1]).exp() - 2.0 * x[2])
        .collect();
    let s = srrc(&points, &f).unwrap();
    let b = &s.coefficients;
    assert!(b[0] > 0.0 && b[1] > 0.0 && b[2] < 0.0, "{b:?}");
    assert!(b[1] > b[0] && b[0] > -b[2], "{b:?}");
    assert!(s.r_squared > 0.9, "{}", s.r_squared);
}

#[test]
fn srrc_drops_failed_outputs_and_refuses_bad_samples() {
    let points = lhs_points(100, 2, 3);
    let f: Vec<f64> = points.iter().map(|x| x[0] + 0.5 * x[1]).collect();
    let mut failed = f.clone();
    failed[3] = f64::NAN;
    failed[50] = f64::INFINITY;
    let s = srrc(&points, &failed).unwrap();
    assert_eq!((s.rows_used, s.rows_dropped), (98, 2));
    // The same as a sample without those rows.
    let keep: Vec<usize> = (0..100).filter(|&j| j != 3 && j != 50).collect();
    let p2: Vec<Vec<f64>> = keep.iter().map(|&j| points[j].clone()).collect();
    let f2: Vec<f64> = keep.iter().map(|&j| f[j]).collect();
    let s2 = srrc(&p2, &f2).unwrap();
    assert_eq!(s.coefficients, s2.coefficients);
    assert_eq!(s.r_squared, s2.r_squared);

    assert_eq!(
        srrc(&points, &f[1..]),
        Err(SensitivityError::LengthMismatch {
            points: 100,
            outputs: 99
        })
    );
    let mut ragged = points.clone();
    ragged[7].push(0.5);
    assert_eq!(
        srrc(&ragged, &f),
        Err(SensitivityError::Ragged {
            row: 7,
            expected: 2,
            got: 3
        })
    );
    assert_eq!(
        srrc(&[vec![], vec![]], &[1.0, 2.0]),
        Err(SensitivityError::NoInputs)
    );
    let mut bad = points.clone();
    bad[9][1] = f64::NAN;
    assert!(matches!(
        srrc(&bad, &f),
        Err(SensitivityError::NonFiniteInput {
            row: 9,
            column: 1,
            ..
        })
    ));
    assert_eq!(
        srrc(&points[..3], &f[..3]),
        Err(SensitivityError::TooFewRows {
            usable: 3,
            dims: 2,
            min: 4
        })
    );
    let mut nan_heavy = f.clone();
    for v in nan_heavy.iter_mut().skip(2) {
        *v = f64::NAN;
    }
    assert!(matches!(
        srrc(&points, &nan_heavy),
        Err(SensitivityError::TooFewRows { usable: 2, .. })
    ));
    let constant_input: Vec<Vec<f64>> = points.iter().map(|x| vec![x[0], 0.25]).collect();
    assert_eq!(
        srrc(&constant_input, &f),
        Err(SensitivityError::ConstantInput { column: 1 })
    );
    assert_eq!(
        srrc(&points, &vec![1.0; 100]),
        Err(SensitivityError::ConstantOutput)
    );
    // The second input a monotone function of the first: identical ranks.
    let collinear: Vec<Vec<f64>> = points.iter().map(|x| vec![x[0], x[0].powi(3)]).collect();
    assert_eq!(srrc(&collinear, &f), Err(SensitivityError::Collinear));
}
