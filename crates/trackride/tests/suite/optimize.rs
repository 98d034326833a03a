//! The design-study optimisers against published test problems with
//! analytic answers: NSGA-II on ZDT1–3 (Zitzler, Deb & Thiele 2000), DTLZ2
//! (Deb, Thiele, Laumanns & Zitzler 2002) and Tanaka's constrained TNK
//! (Tanaka et al. 1995); CMA-ES on Rosenbrock's function and a quadratic
//! whose minimum lies on the bounds.
//!
//! Distances are in objective space; the thresholds are explained where
//! they are set.

use std::f64::consts::PI;

use rayon::prelude::*;
use trackride::study::design::optimize::cmaes::{Cmaes, CmaesSettings, minimize};
use trackride::study::design::optimize::nsga2::{FrontPoint, Nsga2, Nsga2Settings};
use trackride::study::design::optimize::{Evaluation, OptimizeError};

// ---------------------------------------------------------------- problems

/// ZDT1–3 (Zitzler, Deb & Thiele 2000, eqs. T1–T3) on `[0, 1]^30`:
/// `f1 = x1`, `g = 1 + 9 Σ_{i≥2} x_i / 29`, `f2 = g h(f1, g)`.
fn zdt(x: &[f64], h: fn(f64, f64) -> f64) -> Evaluation {
    let g = 1.0 + 9.0 * x[1..].iter().sum::<f64>() / (x.len() - 1) as f64;
    Evaluation::feasible(vec![x[0], g * h(x[0], g)])
}
fn zdt1_h(f1: f64, g: f64) -> f64 {
    1.0 - (f1 / g).sqrt()
}
fn zdt2_h(f1: f64, g: f64) -> f64 {
    1.0 - (f1 / g).powi(2)
}
fn zdt3_h(f1: f64, g: f64) -> f64 {
    1.0 - (f1 / g).sqrt() - f1 / g * (10.0 * PI * f1).sin()
}

/// The non-dominated points of a curve sorted by increasing f1: those
/// whose f2 is below that of every point before them.
fn lower_envelope(curve: Vec<Vec<f64>>) -> Vec<Vec<f64>> {
    let mut best = f64::INFINITY;
    curve
        .into_iter()
        .filter(|f| {
            let keep = f[1] < best;
            best = best.min(f[1]);
            keep
        })
        .collect()
}

/// The analytic front of a ZDT problem: `g = 1`, `f1` on a grid of 10 001
/// points, kept where non-dominated (for ZDT3 this leaves the five
/// disconnected pieces of the published front).
fn zdt_front(h: fn(f64, f64) -> f64) -> Vec<Vec<f64>> {
    let curve: Vec<Vec<f64>> = (0..=10_000)
        .map(|i| {
            let f1 = i as f64 / 10_000.0;
            vec![f1, h(f1, 1.0)]
        })
        .collect();
    lower_envelope(curve)
}

/// DTLZ2 with 3 objectives and k = 10 (12 variables; Deb et al. 2002,
/// eq. 8): `g = Σ_{i≥3} (x_i − ½)²`, objectives `(1 + g)` times the
/// spherical coordinates of `(x1, x2) π/2`. The front is the octant of the
/// unit sphere.
fn dtlz2(x: &[f64]) -> Evaluation {
    let g: f64 = x[2..].iter().map(|v| (v - 0.5).powi(2)).sum();
    let (a, b) = (x[0] * PI / 2.0, x[1] * PI / 2.0);
    Evaluation::feasible(vec![
        (1.0 + g) * a.cos() * b.cos(),
        (1.0 + g) * a.cos() * b.sin(),
        (1.0 + g) * a.sin(),
    ])
}

/// The sphere octant, densely: the simplex lattice of 40 divisions (861
/// points, Das & Dennis 1998) projected onto the unit sphere.
fn dtlz2_front() -> Vec<Vec<f64>> {
    let h = 40;
    let mut out = Vec::new();
    for i in 0..=h {
        for j in 0..=h - i {
            let v = [i as f64, j as f64, (h - i - j) as f64];
            let r = v.iter().map(|c| c * c).sum::<f64>().sqrt();
            out.push(v.iter().map(|c| c / r).collect());
        }
    }
    out
}

/// TNK (Tanaka et al. 1995; Deb 2001, §14.1): `x ∈ [0, π]²`, `f = x`,
/// `c1 = x1² + x2² − 1 − 0.1 cos(16 atan(x1/x2)) ≥ 0`,
/// `c2 = (x1 − ½)² + (x2 − ½)² ≤ ½`. Without the constraints the front is
/// the single point (0, 0); with them it is the part of c1's boundary that
/// no feasible point dominates.
fn tnk_constraints(x1: f64, x2: f64) -> (f64, f64) {
    let angle = if x2 == 0.0 {
        PI / 2.0
    } else {
        (x1 / x2).atan()
    };
    let c1 = x1 * x1 + x2 * x2 - 1.0 - 0.1 * (16.0 * angle).cos();
    let c2 = (x1 - 0.5).powi(2) + (x2 - 0.5).powi(2) - 0.5;
    (c1, c2)
}
fn tnk(u: &[f64]) -> Evaluation {
    let (x1, x2) = (PI * u[0], PI * u[1]);
    let (c1, c2) = tnk_constraints(x1, x2);
    Evaluation {
        objectives: vec![x1, x2],
        violation: (-c1).max(0.0) + c2.max(0.0),
    }
}

// ---------------------------------------------------------------- measures

/// Inverted generational distance (Coello & Reyes Sierra 2004): the mean,
/// over the reference front, of the distance to the nearest point found.
fn igd(found: &[FrontPoint], reference: &[Vec<f64>]) -> f64 {
    let nearest = |r: &Vec<f64>| {
        found
            .iter()
            .map(|p| {
                p.objectives
                    .iter()
                    .zip(r)
                    .map(|(a, b)| (a - b).powi(2))
                    .sum::<f64>()
            })
            .fold(f64::INFINITY, f64::min)
            .sqrt()
    };
    reference.iter().map(nearest).sum::<f64>() / reference.len() as f64
}

/// Hypervolume of a two-objective set with respect to `reference`: the
/// area dominated by the set and bounded by the reference point (sum of
/// the rectangles under the staircase, points beyond the reference
/// ignored).
fn hypervolume_2d(found: &[FrontPoint], reference: [f64; 2]) -> f64 {
    let mut pts: Vec<[f64; 2]> = found
        .iter()
        .map(|p| [p.objectives[0], p.objectives[1]])
        .filter(|p| p[0] < reference[0] && p[1] < reference[1])
        .collect();
    pts.sort_by(|a, b| a[0].total_cmp(&b[0]));
    let mut area = 0.0;
    let mut best_f2 = reference[1];
    for (i, p) in pts.iter().enumerate() {
        if p[1] >= best_f2 {
            continue;
        }
        best_f2 = p[1];
        let next_f1 = pts[i + 1..]
            .iter()
            .find(|q| q[1] < best_f2)
            .map_or(reference[0], |q| q[0]);
        area += (next_f1 - p[0]) * (reference[1] - best_f2);
    }
    area
}

/// Runs NSGA-II to its budget, evaluating each batch on rayon's pool; all
/// asked points in order.
fn run_nsga2(
    dims: usize,
    objectives: usize,
    settings: Nsga2Settings,
    f: impl Fn(&[f64]) -> Evaluation + Sync,
) -> (Nsga2, Vec<Vec<f64>>) {
    let mut search = Nsga2::new(dims, objectives, settings).unwrap();
    let mut asked = Vec::new();
    while let Some(batch) = search.ask() {
        let results: Vec<Evaluation> = batch.par_iter().map(|x| f(x)).collect();
        search.tell(&results).unwrap();
        asked.extend(batch);
    }
    (search, asked)
}

fn settings(population: usize, budget: usize, seed: u64) -> Nsga2Settings {
    Nsga2Settings {
        population,
        budget,
        seed,
        ..Nsga2Settings::default()
    }
}

// ------------------------------------------------------------------ NSGA-II

/// 100 points that lay exactly on the ZDT fronts, spaced evenly in f1,
/// have an IGD to the dense front of about a quarter of their spacing
/// along the curve (ZDT1: arc length ≈ 1.48, so ≈ 0.004). 25 000
/// evaluations (250 generations of 100, as in Deb 2002) bring NSGA-II to
/// within a few thousandths of the front; 0.01 leaves room for the uneven
/// spacing crowding gives, and is far below the IGD of a population still
/// converging (the initial one is above 1). Seeds 1–8 give 0.0047–0.0056
/// on both problems.
#[test]
fn nsga2_finds_the_zdt1_and_zdt2_fronts() {
    for (name, h) in [("ZDT1", zdt1_h as fn(f64, f64) -> f64), ("ZDT2", zdt2_h)] {
        let (search, asked) = run_nsga2(30, 2, settings(100, 25_000, 1), |x| zdt(x, h));
        assert_eq!(asked.len(), 25_000);
        let front = search.front();
        let d = igd(&front, &zdt_front(h));
        assert!(front.len() >= 90, "{name}: {} points", front.len());
        assert!(d < 0.01, "{name}: IGD {d}");
        assert!(
            front
                .iter()
                .all(|p| p.point.iter().all(|x| (0.0..=1.0).contains(x)))
        );
    }
}

/// The hypervolume of ZDT1's front with reference (1, 1) is
/// `∫₀¹ √f1 df1 = 2/3`. 100 points on the exact front, evenly spaced in
/// f1, miss `Σ Δf1 Δf2 / 2 ≈ 0.005` of it (the staircase), so a front
/// within the IGD bound above reaches about 0.660; 0.655 allows for
/// crowding's uneven spacing and small residual distances (seeds 1–8 give
/// 0.6589–0.6595).
#[test]
fn nsga2_zdt1_hypervolume_approaches_two_thirds() {
    let (search, _) = run_nsga2(30, 2, settings(100, 25_000, 7), |x| zdt(x, zdt1_h));
    let hv = hypervolume_2d(&search.front(), [1.0, 1.0]);
    assert!(hv < 2.0 / 3.0, "{hv}");
    assert!(hv > 0.655, "HV {hv}");
}

/// ZDT3's front is five disconnected pieces; the same budget must reach
/// each of them (IGD, averaged over all of them, below 0.01 as for ZDT1)
/// and place points on every piece. Seeds 1–7 give IGD 0.005–0.006; with
/// seed 8 a piece is lost (IGD 0.035), the known weakness of a
/// crowding-only spread on disconnected fronts, so this checks one seed
/// and not a guarantee.
#[test]
fn nsga2_finds_every_piece_of_the_zdt3_front() {
    let (search, _) = run_nsga2(30, 2, settings(100, 25_000, 3), |x| zdt(x, zdt3_h));
    let front = search.front();
    let reference = zdt_front(zdt3_h);
    let d = igd(&front, &reference);
    assert!(d < 0.01, "ZDT3: IGD {d}");
    // The pieces: runs of the reference front with no gap in f1 above
    // twice the grid step.
    let mut pieces: Vec<(f64, f64)> = Vec::new();
    for r in &reference {
        match pieces.last_mut() {
            Some(p) if r[0] - p.1 < 2.5e-4 => p.1 = r[0],
            _ => pieces.push((r[0], r[0])),
        }
    }
    assert_eq!(pieces.len(), 5, "{pieces:?}");
    for (lo, hi) in pieces {
        assert!(
            front
                .iter()
                .any(|p| p.objectives[0] >= lo - 1e-3 && p.objectives[0] <= hi + 1e-3),
            "no point on [{lo}, {hi}]"
        );
    }
}

/// DTLZ2 with three objectives: the points found lie close to the unit
/// sphere and cover the octant. 100 points spread over the octant's area
/// π/2 are about 0.13 apart, so even a perfect set has an IGD near 0.05
/// to the dense sample; NSGA-II's crowding spreads less evenly in three
/// objectives (IGD ≈ 0.06–0.07 at this size in the literature), hence the
/// bound 0.08. The mean distance to the sphere (generational distance)
/// be below 0.015 (seeds 1–8 give 0.006–0.011); single points lag
/// further behind, because in three objectives crowding keeps the extremes
/// of each objective (infinite distance) even when their g is not yet
/// small, hence only 0.1 for the worst one (seeds 1–8: 0.025–0.076).
#[test]
fn nsga2_finds_the_dtlz2_sphere() {
    let (search, _) = run_nsga2(12, 3, settings(100, 30_000, 5), dtlz2);
    let front = search.front();
    let d = igd(&front, &dtlz2_front());
    let radius: Vec<f64> = front
        .iter()
        .map(|p| p.objectives.iter().map(|f| f * f).sum::<f64>().sqrt())
        .collect();
    let gd = radius.iter().map(|r| r - 1.0).sum::<f64>() / radius.len() as f64;
    let worst = radius.iter().copied().fold(0.0, f64::max) - 1.0;
    assert!(front.len() >= 90, "{} points", front.len());
    assert!(d < 0.08, "DTLZ2: IGD {d}");
    assert!(radius.iter().all(|&r| r >= 1.0 - 1e-12));
    assert!(gd < 0.015, "DTLZ2: mean distance to the sphere {gd}");
    assert!(worst < 0.1, "DTLZ2: worst distance to the sphere {worst}");
}

/// The TNK front by brute force: for 2 001 values of x1 on [0, π], the
/// least feasible x2 (a scan in steps of 10⁻³, then 40 bisections), kept
/// where non-dominated.
fn tnk_front() -> Vec<Vec<f64>> {
    let feasible = |x1: f64, x2: f64| {
        let (c1, c2) = tnk_constraints(x1, x2);
        c1 >= 0.0 && c2 <= 0.0
    };
    let mut curve = Vec::new();
    for i in 0..=2000 {
        let x1 = PI * i as f64 / 2000.0;
        let Some(k) = (0..=3142).find(|&k| feasible(x1, k as f64 * 1e-3)) else {
            continue;
        };
        let (mut lo, mut hi) = ((k as f64 - 1.0).max(0.0) * 1e-3, k as f64 * 1e-3);
        if k > 0 {
            for _ in 0..40 {
                let mid = 0.5 * (lo + hi);
                if feasible(x1, mid) {
                    hi = mid
                } else {
                    lo = mid
                }
            }
        }
        curve.push(vec![x1, hi]);
    }
    lower_envelope(curve)
}

/// TNK: every point of the front satisfies both constraints, and the set
/// is close to the brute-force front (IGD below 0.01: 100 points along
/// its ≈ 1.6 of length are ≈ 0.016 apart, a quarter of which is 0.004),
/// spanning it from f1 ≈ 0.04 to f1 ≈ 1.04 (seeds 1–8: IGD 0.0048–0.0059).
/// Unconstrained, the front
/// would be the single point (0, 0), at an IGD near 1.
#[test]
fn nsga2_respects_the_tnk_constraints() {
    let (search, _) = run_nsga2(2, 2, settings(100, 20_000, 11), tnk);
    let front = search.front();
    assert!(front.len() >= 50, "{} points", front.len());
    for p in &front {
        let (x1, x2) = (p.objectives[0], p.objectives[1]);
        let (c1, c2) = tnk_constraints(x1, x2);
        assert!(c1 >= 0.0 && c2 <= 0.0, "({x1}, {x2}): c1 {c1}, c2 {c2}");
    }
    let reference = tnk_front();
    let d = igd(&front, &reference);
    assert!(d < 0.01, "TNK: IGD {d}");
    let lo = front
        .iter()
        .map(|p| p.objectives[0])
        .fold(f64::INFINITY, f64::min);
    let hi = front.iter().map(|p| p.objectives[0]).fold(0.0, f64::max);
    assert!(lo < 0.1 && hi > 1.0, "front spans f1 in [{lo}, {hi}]");
}

/// A tenth of the evaluations fail (a region of the cube and a scatter
/// of single points): the search goes on, the failed points never reach
/// the front, and ZDT1 is still found.
#[test]
fn nsga2_tolerates_failed_evaluations() {
    let fails = |x: &[f64]| x[1] > 0.95 || (x[0] * 1e6) as u64 % 20 == 0;
    let (search, asked) = run_nsga2(30, 2, settings(100, 25_000, 2), |x| {
        if fails(x) {
            Evaluation::failed(2)
        } else {
            zdt(x, zdt1_h)
        }
    });
    let failed = asked.iter().filter(|x| fails(x)).count();
    assert!(failed > 250, "only {failed} failures");
    let front = search.front();
    assert!(
        front
            .iter()
            .all(|p| !fails(&p.point) && p.objectives.iter().all(|f| f.is_finite()))
    );
    let d = igd(&front, &zdt_front(zdt1_h));
    assert!(d < 0.01, "IGD {d}");
}

/// The asked sequence depends on the seed and the told values only: the
/// same seed gives bit-identical points whether batches are evaluated in
/// parallel or in sequence, another seed gives other points, and a search
/// that is told recorded values (a resumed study) is asked the same
/// points and continues as the original did.
#[test]
fn nsga2_is_deterministic_and_replays() {
    let bits = |p: &[Vec<f64>]| -> Vec<u64> { p.iter().flatten().map(|x| x.to_bits()).collect() };
    let s = settings(20, 400, 42);
    let (_, parallel) = run_nsga2(30, 2, s.clone(), |x| zdt(x, zdt3_h));
    let mut serial = Vec::new();
    let mut search = Nsga2::new(30, 2, s.clone()).unwrap();
    while let Some(batch) = search.ask() {
        let results: Vec<Evaluation> = batch.iter().map(|x| zdt(x, zdt3_h)).collect();
        search.tell(&results).unwrap();
        serial.extend(batch);
    }
    assert_eq!(bits(&parallel), bits(&serial));
    let (_, other) = run_nsga2(30, 2, settings(20, 400, 43), |x| zdt(x, zdt3_h));
    assert_ne!(bits(&parallel), bits(&other));

    // Resume: replay the first 200 evaluations from the record, then go on.
    let record: Vec<Evaluation> = parallel.iter().map(|x| zdt(x, zdt3_h)).collect();
    let mut resumed = Nsga2::new(30, 2, s).unwrap();
    let mut asked = Vec::new();
    while let Some(batch) = resumed.ask() {
        let start = asked.len();
        let results: Vec<Evaluation> = if start < 200 {
            record[start..start + batch.len()].to_vec()
        } else {
            batch.iter().map(|x| zdt(x, zdt3_h)).collect()
        };
        resumed.tell(&results).unwrap();
        asked.extend(batch);
    }
    assert_eq!(bits(&asked), bits(&parallel));
}

/// The last batch is cut to the budget, asking again before telling gives
/// the same batch, and the settings are checked.
#[test]
fn nsga2_budget_batches_and_errors() {
    let mut search = Nsga2::new(3, 2, settings(10, 25, 1)).unwrap();
    let mut sizes = Vec::new();
    while let Some(batch) = search.ask() {
        assert_eq!(search.ask().unwrap(), batch);
        let results: Vec<Evaluation> = batch
            .iter()
            .map(|x| Evaluation::feasible(vec![x[0], 1.0 - x[0]]))
            .collect();
        sizes.push(batch.len());
        search.tell(&results).unwrap();
    }
    assert_eq!(sizes, vec![10, 10, 5]);
    assert_eq!(search.evaluations(), 25);
    assert_eq!(search.tell(&[]), Err(OptimizeError::NoBatch));

    let new = |d, m, s: Nsga2Settings| Nsga2::new(d, m, s).map(|_| ());
    assert_eq!(
        new(0, 2, settings(10, 100, 1)),
        Err(OptimizeError::NoDimensions)
    );
    assert_eq!(
        new(2, 0, settings(10, 100, 1)),
        Err(OptimizeError::NoObjectives)
    );
    for population in [0, 2, 5, 11] {
        assert_eq!(
            new(2, 2, settings(population, 100, 1)),
            Err(OptimizeError::Population { population })
        );
    }
    assert_eq!(
        new(2, 2, settings(10, 9, 1)),
        Err(OptimizeError::Budget {
            budget: 9,
            batch: 10
        })
    );
    for bad in [
        Nsga2Settings {
            crossover_eta: -1.0,
            ..Nsga2Settings::default()
        },
        Nsga2Settings {
            mutation_eta: f64::NAN,
            ..Nsga2Settings::default()
        },
        Nsga2Settings {
            crossover_probability: 1.5,
            ..Nsga2Settings::default()
        },
        Nsga2Settings {
            mutation_probability: Some(-0.1),
            ..Nsga2Settings::default()
        },
    ] {
        assert!(matches!(new(2, 2, bad), Err(OptimizeError::Setting { .. })));
    }

    let mut search = Nsga2::new(2, 2, settings(4, 8, 1)).unwrap();
    let batch = search.ask().unwrap();
    let good = Evaluation::feasible(vec![0.0, 0.0]);
    assert_eq!(
        search.tell(&vec![good.clone(); 3]),
        Err(OptimizeError::BatchLength {
            expected: 4,
            got: 3
        })
    );
    let mut wrong = vec![good.clone(); 4];
    wrong[2] = Evaluation::feasible(vec![1.0]);
    assert_eq!(
        search.tell(&wrong),
        Err(OptimizeError::ObjectiveCount {
            index: 2,
            expected: 2,
            got: 1
        })
    );
    wrong[2] = Evaluation {
        objectives: vec![0.0, 0.0],
        violation: -1.0,
    };
    assert_eq!(
        search.tell(&wrong),
        Err(OptimizeError::Violation {
            index: 2,
            value: -1.0
        })
    );
    // The batch is still waiting after the errors; a failed result may
    // have any objective count.
    assert_eq!(search.ask().unwrap(), batch);
    wrong[2] = Evaluation {
        objectives: vec![],
        violation: f64::INFINITY,
    };
    search.tell(&wrong).unwrap();
    assert!(
        search
            .front()
            .iter()
            .all(|p| p.objectives == vec![0.0, 0.0])
    );
    assert_eq!(Nsga2Settings::for_dims(20).population, 80);
    assert_eq!(Nsga2Settings::for_dims(2).population, 40);
}

// ------------------------------------------------------------------- CMA-ES

/// Rosenbrock's function on [−2, 2]² (x = 4u − 2), minimum 0 at (1, 1),
/// a curved valley that needs the covariance to turn and stretch.
fn rosenbrock(u: &[f64]) -> f64 {
    let (x, y) = (4.0 * u[0] - 2.0, 4.0 * u[1] - 2.0);
    (1.0 - x).powi(2) + 100.0 * (y - x * x).powi(2)
}

/// From the centre (0, 0) with σ₀ = 0.3 (1.2 in x), CMA-ES with λ = 6
/// goes down the valley and converges linearly at its end: with seed 1 it
/// reaches f ≈ 10⁻²⁰ and stops on the tolerance after about 1 300
/// evaluations. A budget of 3 000 leaves room; the tolerance must stop it
/// before the budget.
#[test]
fn cmaes_finds_the_rosenbrock_minimum() {
    let m = minimize(
        2,
        CmaesSettings {
            budget: 3000,
            ..CmaesSettings::default()
        },
        |u| Ok(rosenbrock(u)),
    )
    .unwrap();
    let x = [4.0 * m.point[0] - 2.0, 4.0 * m.point[1] - 2.0];
    assert!(m.value < 1e-10, "f = {}", m.value);
    assert!(
        (x[0] - 1.0).abs() < 1e-4 && (x[1] - 1.0).abs() < 1e-4,
        "{x:?}"
    );
    assert!(m.evaluations < 3000, "{} evaluations", m.evaluations);
    assert_eq!(m.failed, 0);
}

/// A 4-D quadratic, condition number 10⁴, whose unconstrained minimum
/// (−0.2, 0.3, 1.4, 0.6) lies outside the cube in two coordinates: the
/// bounded minimum is (0, 0.3, 1, 0.6), on two faces.
#[test]
fn cmaes_finds_a_minimum_on_the_bounds() {
    let centre = [-0.2, 0.3, 1.4, 0.6];
    let scale = [1.0, 10.0, 100.0, 1e4];
    let f = |u: &[f64]| -> f64 { (0..4).map(|i| scale[i] * (u[i] - centre[i]).powi(2)).sum() };
    let m = minimize(
        4,
        CmaesSettings {
            budget: 4000,
            ..CmaesSettings::default()
        },
        |u| Ok(f(u)),
    )
    .unwrap();
    let want = [0.0, 0.3, 1.0, 0.6];
    for (x, w) in m.point.iter().zip(want) {
        assert!((x - w).abs() < 1e-6, "{:?}", m.point);
    }
    assert!((m.value - f(&want)).abs() < 1e-9, "{}", m.value);
}

/// Errors from the evaluation (a failed region covering the start and
/// one evaluation in five anywhere) are counted and do not stop the
/// search, which still finds Rosenbrock's minimum.
#[test]
fn cmaes_tolerates_failed_evaluations() {
    let mut calls = 0;
    let m = minimize(
        2,
        CmaesSettings {
            budget: 6000,
            seed: 3,
            ..CmaesSettings::default()
        },
        |u| {
            calls += 1;
            if calls % 5 == 0 || (u[0] < 0.55 && u[1] < 0.55) {
                Err("unstable".to_string())
            } else if calls % 7 == 0 {
                Ok(f64::NAN)
            } else {
                Ok(rosenbrock(u))
            }
        },
    )
    .unwrap();
    assert!(
        m.failed > m.evaluations / 5,
        "{} of {}",
        m.failed,
        m.evaluations
    );
    let x = [4.0 * m.point[0] - 2.0, 4.0 * m.point[1] - 2.0];
    assert!(
        (x[0] - 1.0).abs() < 1e-3 && (x[1] - 1.0).abs() < 1e-3,
        "{x:?}"
    );

    let all_fail = minimize(
        3,
        CmaesSettings {
            budget: 50,
            ..CmaesSettings::default()
        },
        |_| Err("refused".to_string()),
    )
    .unwrap();
    assert_eq!((all_fail.evaluations, all_fail.failed), (50, 50));
    assert_eq!(all_fail.value, f64::INFINITY);
    assert_eq!(all_fail.point, vec![0.5; 3]);
}

/// The squared distance to (0.2, 0.2), which lies inside the excluded
/// disc `u1² + u2² < ½`: the constrained minimum is the disc's nearest
/// boundary point (½, ½), found under Deb's feasibility rules.
#[test]
fn cmaes_respects_a_constraint() {
    let mut search = Cmaes::new(
        2,
        CmaesSettings {
            budget: 4000,
            ..CmaesSettings::default()
        },
    )
    .unwrap();
    while let Some(batch) = search.ask() {
        let results: Vec<Evaluation> = batch
            .iter()
            .map(|u| Evaluation {
                objectives: vec![(u[0] - 0.2).powi(2) + (u[1] - 0.2).powi(2)],
                violation: (0.5 - u[0] * u[0] - u[1] * u[1]).max(0.0),
            })
            .collect();
        search.tell(&results).unwrap();
    }
    let (u, e) = search.best().unwrap();
    assert_eq!(e.violation, 0.0);
    assert!(
        (u[0] - 0.5).abs() < 1e-3 && (u[1] - 0.5).abs() < 1e-3,
        "{u:?}"
    );
}

/// Batches of λ = 4 + ⌊3 ln d⌋, the last cut to the budget, the same
/// points for the same seed and others for another, and the errors.
#[test]
fn cmaes_batches_determinism_and_errors() {
    let run = |seed: u64| -> Vec<u64> {
        let mut s = Cmaes::new(
            5,
            CmaesSettings {
                budget: 100,
                seed,
                tolerance: 0.0,
                ..CmaesSettings::default()
            },
        )
        .unwrap();
        let mut out = Vec::new();
        let mut sizes = Vec::new();
        while let Some(batch) = s.ask() {
            assert_eq!(s.ask().unwrap(), batch);
            let r: Vec<Evaluation> = batch
                .iter()
                .map(|u| Evaluation::feasible(vec![u.iter().map(|x| (x - 0.3).powi(2)).sum()]))
                .collect();
            s.tell(&r).unwrap();
            sizes.push(batch.len());
            out.extend(batch.iter().flatten().map(|x| x.to_bits()));
        }
        // λ = 4 + ⌊3 ln 5⌋ = 8: twelve generations and a cut one of 4.
        assert_eq!(sizes.len(), 13);
        assert!(
            sizes[..12].iter().all(|&n| n == 8) && sizes[12] == 4,
            "{sizes:?}"
        );
        out
    };
    assert_eq!(run(9), run(9));
    assert_ne!(run(9), run(10));

    let new = |d, s: CmaesSettings| Cmaes::new(d, s).map(|_| ());
    assert_eq!(
        new(0, CmaesSettings::default()),
        Err(OptimizeError::NoDimensions)
    );
    assert_eq!(
        new(
            2,
            CmaesSettings {
                population: Some(1),
                ..CmaesSettings::default()
            }
        ),
        Err(OptimizeError::Population { population: 1 })
    );
    assert_eq!(
        new(
            2,
            CmaesSettings {
                budget: 5,
                ..CmaesSettings::default()
            }
        ),
        Err(OptimizeError::Budget {
            budget: 5,
            batch: 6
        })
    );
    assert!(matches!(
        new(
            2,
            CmaesSettings {
                sigma: 0.0,
                ..CmaesSettings::default()
            }
        ),
        Err(OptimizeError::Setting { name: "sigma", .. })
    ));
    assert!(matches!(
        new(
            2,
            CmaesSettings {
                tolerance: f64::NAN,
                ..CmaesSettings::default()
            }
        ),
        Err(OptimizeError::Setting {
            name: "tolerance",
            ..
        })
    ));
    for start in [vec![0.5], vec![0.5, 1.5]] {
        assert_eq!(
            new(
                2,
                CmaesSettings {
                    start: Some(start),
                    ..CmaesSettings::default()
                }
            ),
            Err(OptimizeError::StartPoint { dims: 2 })
        );
    }
    let mut s = Cmaes::new(2, CmaesSettings::default()).unwrap();
    assert_eq!(s.tell(&[]), Err(OptimizeError::NoBatch));
    let batch = s.ask().unwrap();
    assert_eq!(
        s.tell(&[Evaluation::feasible(vec![1.0, 2.0])]),
        Err(OptimizeError::BatchLength {
            expected: batch.len(),
            got: 1
        })
    );
    let mut r = vec![Evaluation::feasible(vec![1.0]); batch.len()];
    r[1] = Evaluation::feasible(vec![1.0, 2.0]);
    assert_eq!(
        s.tell(&r),
        Err(OptimizeError::ObjectiveCount {
            index: 1,
            expected: 1,
            got: 2
        })
    );
}
