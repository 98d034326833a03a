//! Canonical models with exact answers, in one place: the closed-form
//! polynomial roots; the single DOF ([`Sdof`]: natural frequency, damping
//! ratio, free decay, step, base transmissibility), seen in trackride as the
//! seat on its floor ([`fixed_base_seat`]); the quarter car ([`quarter_car`]:
//! roll block = the two-DOF quarter car, bounce cubic, pitch mechanism,
//! road → body transmissibility at any frequency); and bounce–pitch
//! ([`BouncePitch`]: coupled 2×2 closed form, uncoupled when k_f a = k_r b).
//! Each is built as a trackride vehicle from its own parameters. Every exact value is computed here by a formula from the
//! model's parameters, never read from the code under test.

// Each test crate that includes this module uses only part of it.
#![allow(dead_code)]

use std::f64::consts::TAU;

use num_complex::Complex64;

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

/// The quarter car's damper (compression, rebound), N·s/m.
pub const QC_DAMPER: (f64, f64) = (3000.0, 1000.0);
/// Pad damping, N·s/m.
pub const QC_PAD_DAMPING: f64 = 500.0;
/// Seat damping, N·s/m.
pub const QC_SEAT_DAMPING: f64 = 300.0;

pub fn quarter_car() -> Spec {
    quarter_car_with_damper(QC_DAMPER)
}

/// The quarter car with another damper (compression, rebound).
pub fn quarter_car_with_damper(damper: (f64, f64)) -> Spec {
    let st = |left: bool| St {
        left,
        x: 0.0,
        y: if left { QC.b } else { -QC.b },
        wheel_mass: QC.m_w,
        k: QC.k,
        damper: Some(damper),
        ground: None,
    };
    Spec {
        gravity: QC.g,
        hull: (QC.m_h, QC.i_p, QC.i_r),
        seat: (QC.m_s, QC.k_s, QC_SEAT_DAMPING, 0.0, 0.0),
        ground: (QC.k_g, QC_PAD_DAMPING),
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

/// Road → hull-point transmissibility of the roll block, the classical
/// two-DOF quarter car: with `u = b φ` the block is, per side, a body of mass
/// `M = I_r / (2 b²)` on the suspension (k, c) over a wheel m_w on the
/// ground contact (k_w = k_g + k_tt, c_g). For an anti-phase road
/// `r_L = −r_R = R e^{iωt}`:
/// `U/R = S G / (D_b D_w − S²)`, `S = k + iωc`, `G = k_w + iωc_g`,
/// `D_b = S − ω² M`, `D_w = S + G − ω² m_w`. `c` is the damper rate the
/// linear model uses (`linear_damping = "compression"`: the compression rate).
pub fn quarter_roll_transmissibility(omega: f64) -> Complex64 {
    let (c, c_g) = (QC_DAMPER.0, QC_PAD_DAMPING);
    let body = QC.i_r / (2.0 * QC.b * QC.b);
    let s = Complex64::new(QC.k, omega * c);
    let g = Complex64::new(QC.k_g + QC.k_tt, omega * c_g);
    let d_b = s - omega * omega * body;
    let d_w = s + g - omega * omega * QC.m_w;
    s * g / (d_b * d_w - s * s)
}

/// Road → hull-bounce transmissibility `Z_h / R` of the bounce block (seat on
/// hull on the wheel pair) for an in-phase road under both stations. With the
/// seat `T_s = S_s / (S_s − ω² m_s)`, `S_s = k_s + iωc_s`, hull
/// `B = 2S − ω² M_h + S_s (1 − T_s)` and wheels `W = 2S + 2G − 2ω² m_w`:
/// `Z_h / R = 4 S G / (B W − 4 S²)` (S, G as in
/// [`quarter_roll_transmissibility`]).
pub fn quarter_bounce_transmissibility(omega: f64) -> Complex64 {
    let (c, c_g) = (QC_DAMPER.0, QC_PAD_DAMPING);
    let s = Complex64::new(QC.k, omega * c);
    let g = Complex64::new(QC.k_g + QC.k_tt, omega * c_g);
    let s_s = Complex64::new(QC.k_s, omega * QC_SEAT_DAMPING);
    let t_s = s_s / (s_s - omega * omega * QC.m_s);
    let b = 2.0 * s - omega * omega * QC.m_h + s_s * (1.0 - t_s);
    let w = 2.0 * s + 2.0 * g - 2.0 * omega * omega * QC.m_w;
    4.0 * s * g / (b * w - 4.0 * s * s)
}

/// The quarter car's seat as a single DOF on the hull floor (its base).
pub fn quarter_seat() -> Sdof {
    Sdof {
        m: QC.m_s,
        k: QC.k_s,
        c: QC_SEAT_DAMPING,
    }
}

// ------------------------------------------------------------ single DOF --

/// The single-DOF oscillator `m ẍ + c (ẋ − ẏ) + k (x − y) = f`, base `y`.
/// In trackride it is the seat on the hull floor: the seat's equation of
/// motion is exactly this with `y` the floor under the seat, whatever the
/// rest of the vehicle does, so seat over floor is [`Sdof::base_transmissibility`]
/// exactly; on a huge, stiffly supported hull ([`fixed_base_seat`]) the floor
/// barely moves and the seat modes are this oscillator's to a stated bound.
#[derive(Clone, Copy, Debug)]
pub struct Sdof {
    pub m: f64,
    pub k: f64,
    pub c: f64,
}

impl Sdof {
    /// The oscillator with damping ratio `zeta`: `c = 2 ζ √(k m)`.
    pub fn with_damping_ratio(m: f64, k: f64, zeta: f64) -> Self {
        Self {
            m,
            k,
            c: 2.0 * zeta * (k * m).sqrt(),
        }
    }

    /// Natural frequency `ω_n = √(k/m)`, rad/s.
    pub fn omega_n(&self) -> f64 {
        (self.k / self.m).sqrt()
    }

    /// `ω_n / 2π`, Hz.
    pub fn frequency_hz(&self) -> f64 {
        self.omega_n() / TAU
    }

    /// Damping ratio `ζ = c / (2 √(k m))`.
    pub fn zeta(&self) -> f64 {
        self.c / (2.0 * (self.k * self.m).sqrt())
    }

    /// Damped frequency `ω_d = ω_n √(1 − ζ²)`, rad/s (underdamped only).
    pub fn omega_d(&self) -> f64 {
        let z = self.zeta();
        assert!(z < 1.0, "underdamped oscillator expected");
        self.omega_n() * (1.0 - z * z).sqrt()
    }

    /// The eigenvalue of positive imaginary part, `−ζ ω_n + i ω_d`, 1/s.
    pub fn eigenvalue(&self) -> Complex64 {
        Complex64::new(-self.zeta() * self.omega_n(), self.omega_d())
    }

    /// Free decay from `x(0) = x0`, `ẋ(0) = v0` (fixed base, no force):
    /// `x = e^{−ζω_n t} (x0 cos ω_d t + (v0 + ζω_n x0)/ω_d sin ω_d t)`.
    pub fn free_decay(&self, x0: f64, v0: f64, t: f64) -> f64 {
        let (s, wd) = (self.zeta() * self.omega_n(), self.omega_d());
        (-s * t).exp() * (x0 * (wd * t).cos() + (v0 + s * x0) / wd * (wd * t).sin())
    }

    /// Response from rest to the force step `f = k H(t)` (unit static
    /// deflection), fixed base:
    /// `x = 1 − e^{−ζω_n t} (cos ω_d t + ζω_n/ω_d sin ω_d t)`.
    pub fn step(&self, t: f64) -> f64 {
        1.0 - self.free_decay(1.0, 0.0, t)
    }

    /// Base transmissibility `X/Y = (k + icω)/(k − mω² + icω)`.
    pub fn base_transmissibility(&self, omega: f64) -> Complex64 {
        Complex64::new(self.k, self.c * omega)
            / Complex64::new(self.k - self.m * omega * omega, self.c * omega)
    }

    /// `|X/Y| = √(k² + (cω)²) / √((k − mω²)² + (cω)²)`.
    pub fn base_magnitude(&self, omega: f64) -> f64 {
        let (k, c, m) = (self.k, self.c, self.m);
        (k * k + (c * omega).powi(2)).sqrt()
            / ((k - m * omega * omega).powi(2) + (c * omega).powi(2)).sqrt()
    }

    /// `∠(X/Y) = atan2(cω, k) − atan2(cω, k − mω²)`, rad.
    pub fn base_phase(&self, omega: f64) -> f64 {
        (self.c * omega).atan2(self.k) - (self.c * omega).atan2(self.k - self.m * omega * omega)
    }
}

/// A seat on an enormous, stiffly supported hull: the seat base is almost
/// fixed. Parameters `(m_h, i_p, i_r)` of the hull, seat `(m_s, f_s, x_s, y_s)`.
pub struct FixedBaseSeat {
    pub m_h: f64,
    pub i_p: f64,
    pub i_r: f64,
    pub m_s: f64,
    pub f_s: f64,
    pub x_s: f64,
    pub y_s: f64,
}

pub const FIXED_BASE_SEAT: FixedBaseSeat = FixedBaseSeat {
    m_h: 1.0e6,
    i_p: 1.0e6,
    i_r: 1.0e6,
    m_s: 1.0,
    f_s: 2.0,
    x_s: 0.7,
    y_s: 0.3,
};

impl FixedBaseSeat {
    /// The seat oscillator with seat damping `c_s`.
    pub fn seat(&self, c_s: f64) -> Sdof {
        Sdof {
            m: self.m_s,
            k: self.m_s * omega2(self.f_s),
            c: c_s,
        }
    }

    /// The effective hull mass at the seat point,
    /// `1/M_eff = 1/M_h + x_s²/I_p + y_s²/I_r`.
    pub fn m_eff(&self) -> f64 {
        1.0 / (1.0 / self.m_h + self.x_s * self.x_s / self.i_p + self.y_s * self.y_s / self.i_r)
    }
}

/// [`FIXED_BASE_SEAT`] as a vehicle with seat damping `c_s`: four stations
/// on 1e11 N/m suspensions and pads, no track tension.
pub fn fixed_base_seat(c_s: f64) -> Spec {
    let p = &FIXED_BASE_SEAT;
    let st = |left: bool, x: f64| St {
        left,
        x,
        y: if left { 1.2 } else { -1.2 },
        wheel_mass: 50.0,
        k: 1.0e11,
        damper: None,
        ground: None,
    };
    Spec {
        gravity: 9.80665,
        hull: (p.m_h, p.i_p, p.i_r),
        seat: (p.m_s, p.seat(c_s).k, c_s, p.x_s, p.y_s),
        ground: (1.0e11, 0.0),
        track: Track::None,
        linear_damping: "compression",
        stations: vec![
            st(true, 1.5),
            st(true, -1.5),
            st(false, 1.5),
            st(false, -1.5),
        ],
    }
}

// ---------------------------------------------------------- bounce–pitch --

/// The classical two-DOF bounce–pitch model: a hull (mass m_h, pitch radius
/// of gyration r_p) on axle rates `K_f = 2 k_f` at x = a and `K_r = 2 k_r` at
/// x = −b. As a trackride vehicle ([`bounce_pitch`]) it stands on nearly
/// rigid ground with a light, stiff seat; [`BouncePitch::tolerance`] bounds
/// what that adds.
#[derive(Clone, Copy, Debug)]
pub struct BouncePitch {
    pub m_h: f64,
    pub r_p: f64,
    pub i_r: f64,
    pub a: f64,
    pub b: f64,
    pub k_f: f64,
    pub k_r: f64,
    pub k_g: f64,
    pub m_s: f64,
    pub f_s: f64,
}

/// Coupled: `k_f a ≠ k_r b`.
pub const BP: BouncePitch = BouncePitch {
    m_h: 8000.0,
    r_p: 1.4,
    i_r: 6480.0,
    a: 1.3,
    b: 1.7,
    k_f: 90_000.0,
    k_r: 50_000.0,
    k_g: 1.0e10,
    m_s: 0.5,
    f_s: 30.0,
};

/// Uncoupled: the same hull with `k_r = k_f a / b`, so `k_f a = k_r b`.
pub const BP_UNCOUPLED: BouncePitch = BouncePitch {
    k_r: 90_000.0 * 1.3 / 1.7,
    ..BP
};

impl BouncePitch {
    /// Pitch inertia `I_p = m_h r_p²`.
    pub fn i_p(&self) -> f64 {
        self.m_h * self.r_p * self.r_p
    }

    /// Stiffness matrix entries `(k11, k12, k22)` of (Z_h, θ):
    /// `K_f + K_r`, `K_f a − K_r b`, `K_f a² + K_r b²`.
    pub fn stiffness(&self) -> (f64, f64, f64) {
        let (kf, kr) = (2.0 * self.k_f, 2.0 * self.k_r);
        (
            kf + kr,
            kf * self.a - kr * self.b,
            kf * self.a * self.a + kr * self.b * self.b,
        )
    }

    /// ω² of the two modes, ascending: roots of
    /// `m I_p λ² − (k11 I_p + k22 m) λ + k11 k22 − k12² = 0`.
    pub fn roots(&self) -> [f64; 2] {
        let (k11, k12, k22) = self.stiffness();
        let i_p = self.i_p();
        quadratic_roots(
            self.m_h * i_p,
            -(k11 * i_p + k22 * self.m_h),
            k11 * k22 - k12 * k12,
        )
    }

    /// Uncoupled (k12 = 0) bounce and pitch frequencies `(√(k11/m), √(k22/I_p)) / 2π`, Hz.
    pub fn uncoupled_hz(&self) -> (f64, f64) {
        let (k11, _, k22) = self.stiffness();
        (
            (k11 / self.m_h).sqrt() / TAU,
            (k22 / self.i_p()).sqrt() / TAU,
        )
    }

    /// Relative frequency tolerance of the vehicle against the two-DOF model:
    /// * ground compliance: the suspension acts in series with the pad, rate
    ///   `k k_g/(k + k_g)`, a relative stiffness change ≤ k_max/k_g (frequency
    ///   ≤ half of it): 9e-6 for [`BP`];
    /// * the seat: far above the hull modes it rides with the hull, adding at
    ///   most `m_s/(M_h (1 − (f/f_s)²))` of modal mass (frequency ≤ half of it):
    ///   ≈ 6.3e-5 for [`BP`];
    /// * wheel inertia: the wheels barely move (their hop is at ~1.6 kHz):
    ///   their contribution is O((k/k_g)²), negligible.
    ///
    /// `k_max/k_g + 1.01 m_s/M_h`: the sum, each term twice its bound.
    pub fn tolerance(&self) -> f64 {
        self.k_f.max(self.k_r) / self.k_g + 1.01 * self.m_s / self.m_h
    }
}

/// The bounce–pitch model as a vehicle: two stations per side on nearly
/// rigid ground (k_g) with a seat of mass m_s tuned to f_s, far above the
/// ~1–2 Hz hull modes; dampers and pad damping do not enter the undamped modes.
pub fn bounce_pitch(p: &BouncePitch) -> Spec {
    let st = |left: bool, front: bool| St {
        left,
        x: if front { p.a } else { -p.b },
        y: if left { 1.1 } else { -1.1 },
        wheel_mass: 100.0,
        k: if front { p.k_f } else { p.k_r },
        damper: Some((2000.0, 800.0)),
        ground: None,
    };
    Spec {
        gravity: 9.80665,
        hull: (p.m_h, p.i_p(), p.i_r),
        seat: (p.m_s, p.m_s * omega2(p.f_s), 5.0, 0.0, 0.0),
        ground: (p.k_g, 100.0),
        track: Track::None,
        linear_damping: "compression",
        stations: vec![
            st(true, true),
            st(true, false),
            st(false, true),
            st(false, false),
        ],
    }
}
