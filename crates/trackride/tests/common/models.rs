//! Canonical models with exact answers, in one place: the closed-form
//! roots the analytic tests compare the engine with, and the quarter car
//! (roll quadratic, bounce cubic, pitch mechanism) built from its own
//! parameters. Every exact value is computed here by a formula from the
//! model's parameters, never read from the code under test.

// Each test crate that includes this module uses only part of it.
#![allow(dead_code)]

use std::f64::consts::TAU;

use super::spec::{Spec, St, Track};

/// Roots of `a λ² + b λ + c = 0` (real, distinct), ascending, without cancellation.
pub fn quadratic_roots(a: f64, b: f64, c: f64) -> [f64; 2] {
    let disc = b * b - 4.0 * a * c;
    assert!(disc > 0.0, "distinct real roots expected");
    let q = -0.5 * (b + b.signum() * disc.sqrt());
    let (r1, r2) = (q / a, c / q);
    if r1 < r2 { [r1, r2] } else { [r2, r1] }
}

/// Polynomials as coefficient vectors, lowest degree first.
pub fn poly_mul(p: &[f64], q: &[f64]) -> Vec<f64> {
    let mut out = vec![0.0; p.len() + q.len() - 1];
    for (i, a) in p.iter().enumerate() {
        for (j, b) in q.iter().enumerate() {
            out[i + j] += a * b;
        }
    }
    out
}

pub fn poly_sub(p: &[f64], q: &[f64]) -> Vec<f64> {
    let n = p.len().max(q.len());
    (0..n)
        .map(|i| p.get(i).copied().unwrap_or(0.0) - q.get(i).copied().unwrap_or(0.0))
        .collect()
}

/// The three real roots of `c3 λ³ + c2 λ² + c1 λ + c0`, ascending, by the
/// trigonometric form of Cardano's formula.
pub fn cubic_roots_trig(c: &[f64]) -> [f64; 3] {
    assert_eq!(c.len(), 4);
    let (b, cc, d) = (c[2] / c[3], c[1] / c[3], c[0] / c[3]);
    // λ = t - b/3: t³ + p t + q = 0.
    let p = cc - b * b / 3.0;
    let q = 2.0 * b * b * b / 27.0 - b * cc / 3.0 + d;
    assert!(p < 0.0, "three real roots need p < 0");
    let r = 2.0 * (-p / 3.0).sqrt();
    let arg = (3.0 * q / (2.0 * p) * (-3.0 / p).sqrt()).clamp(-1.0, 1.0);
    let theta = arg.acos() / 3.0;
    let mut roots = [0.0; 3];
    for (k, root) in roots.iter_mut().enumerate() {
        *root = r * (theta - TAU * k as f64 / 3.0).cos() - b / 3.0;
    }
    roots.sort_by(f64::total_cmp);
    roots
}

pub fn omega2(f_hz: f64) -> f64 {
    (TAU * f_hz).powi(2)
}

// -------------------------------------------------------- quarter car --

/// The quarter car: one station a side at x = 0 (pitch is a mechanism).
pub struct Quarter {
    pub m_h: f64,
    pub i_p: f64,
    pub i_r: f64,
    pub m_s: f64,
    pub k_s: f64,
    pub m_w: f64,
    pub k: f64,
    pub k_g: f64,
    pub k_tt: f64,
    pub b: f64,
    pub g: f64,
}

pub const QC: Quarter = Quarter {
    m_h: 5000.0,
    i_p: 11_250.0,
    i_r: 5000.0,
    m_s: 80.0,
    k_s: 28_424.5,
    m_w: 200.0,
    k: 60_000.0,
    k_g: 300_000.0,
    k_tt: 50_000.0,
    b: 1.2,
    g: 9.81,
};

pub fn quarter_car() -> Spec {
    let st = |left: bool| St {
        left,
        x: 0.0,
        y: if left { QC.b } else { -QC.b },
        wheel_mass: QC.m_w,
        k: QC.k,
        damper: Some((3000.0, 1000.0)),
        ground: None,
    };
    Spec {
        gravity: QC.g,
        hull: (QC.m_h, QC.i_p, QC.i_r),
        seat: (QC.m_s, QC.k_s, 300.0, 0.0, 0.0),
        ground: (QC.k_g, 500.0),
        track: Track::Parallel(QC.k_tt),
        linear_damping: "compression",
        stations: vec![st(true), st(false)],
    }
}

/// Roll block: coordinates (φ, a) with z_L = a, z_R = -a. Kinetic energy
/// `½(I_r φ̇² + 2 m_w ȧ²)`, potential `k (bφ - a)² + k_w a²`, k_w = k_g + k_tt:
/// `det = 2 m_w I_r λ² - (4 k b² m_w + 2 (k + k_w) I_r) λ + 4 k b² k_w`.
pub fn quarter_roll_roots() -> [f64; 2] {
    let kw = QC.k_g + QC.k_tt;
    quadratic_roots(
        2.0 * QC.m_w * QC.i_r,
        -(4.0 * QC.k * QC.b * QC.b * QC.m_w + 2.0 * (QC.k + kw) * QC.i_r),
        4.0 * QC.k * QC.b * QC.b * kw,
    )
}

/// Bounce block: coordinates (Z_s, Z_h, s) with z_L = z_R = s. Masses
/// (m_s, M_h, 2 m_w); potential `½ k_s (Z_s - Z_h)² + k (Z_h - s)² + k_w s²`.
pub fn quarter_bounce_roots() -> [f64; 3] {
    let kw = QC.k_g + QC.k_tt;
    let (a11, a12, a22, a23, a33) = (
        QC.k_s,
        -QC.k_s,
        QC.k_s + 2.0 * QC.k,
        -2.0 * QC.k,
        2.0 * QC.k + 2.0 * kw,
    );
    let (m1, m2, m3) = (QC.m_s, QC.m_h, 2.0 * QC.m_w);
    // det(K - λM) = (a11 - m1λ)[(a22 - m2λ)(a33 - m3λ) - a23²] - a12² (a33 - m3λ)
    let minor = poly_sub(&poly_mul(&[a22, -m2], &[a33, -m3]), &[a23 * a23]);
    let det = poly_sub(
        &poly_mul(&[a11, -m1], &minor),
        &poly_mul(&[a12 * a12], &[a33, -m3]),
    );
    cubic_roots_trig(&det)
}
