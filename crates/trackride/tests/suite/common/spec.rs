//! Test vehicles written out as trackride TOML: one road-wheel station
//! [`St`], the track-tension model [`Track`] and the whole vehicle [`Spec`],
//! shared by the analytic and invariant tests.

// Each test crate that includes this module uses only part of it.
#![allow(dead_code)]

use std::fmt::Write as _;

use trackride::Vehicle;

#[derive(Clone, Debug)]
pub struct St {
    pub left: bool,
    pub x: f64,
    pub y: f64,
    pub wheel_mass: f64,
    pub k: f64,
    /// (compression, rebound) wheel rates, N·s/m.
    pub damper: Option<(f64, f64)>,
    /// Per-station pad (stiffness, damping) overriding the default.
    pub ground: Option<(f64, f64)>,
}

#[derive(Clone, Debug)]
pub enum Track {
    None,
    Parallel(f64),
    /// Tension, sprocket x, idler x.
    Belt(f64, f64, f64),
}

#[derive(Clone, Debug)]
pub struct Spec {
    pub gravity: f64,
    pub linear_damping: &'static str,
    /// (mass, pitch inertia, roll inertia).
    pub hull: (f64, f64, f64),
    /// (mass, stiffness, damping, x, y).
    pub seat: (f64, f64, f64, f64, f64),
    /// Default pad (stiffness, damping).
    pub ground: (f64, f64),
    pub track: Track,
    pub stations: Vec<St>,
}

impl Spec {
    pub fn toml(&self) -> String {
        let mut s = String::new();
        let w = &mut s;
        writeln!(w, "name = \"random test vehicle\"").unwrap();
        writeln!(w, "gravity_m_per_s2 = {:?}", self.gravity).unwrap();
        writeln!(w, "linear_damping = \"{}\"", self.linear_damping).unwrap();
        let (m, ip, ir) = self.hull;
        writeln!(
            w,
            "[hull]\nmass_kg = {m:?}\npitch_inertia_kg_m2 = {ip:?}\nroll_inertia_kg_m2 = {ir:?}"
        )
        .unwrap();
        let (ms, ks, cs, xs, ys) = self.seat;
        writeln!(
            w,
            "[seat]\nmass_kg = {ms:?}\nstiffness_n_per_m = {ks:?}\ndamping_n_s_per_m = {cs:?}\nx_m = {xs:?}\ny_m = {ys:?}"
        )
        .unwrap();
        writeln!(
            w,
            "[ground]\nstiffness_n_per_m = {:?}\ndamping_n_s_per_m = {:?}",
            self.ground.0, self.ground.1
        )
        .unwrap();
        match self.track {
            Track::None => writeln!(w, "[track_tension]\nmodel = \"none\"").unwrap(),
            Track::Parallel(k) => {
                writeln!(w, "[track_tension]\nmodel = \"parallel\"\nstiffness_n_per_m = {k:?}")
                    .unwrap()
            }
            Track::Belt(t, sp, id) => writeln!(
                w,
                "[track_tension]\nmodel = \"belt\"\ntension_n = {t:?}\nsprocket_x_m = {sp:?}\nidler_x_m = {id:?}"
            )
            .unwrap(),
        }
        for (i, st) in self.stations.iter().enumerate() {
            writeln!(
                w,
                "[suspensions.s{i}]\nspring.wheel_rate_n_per_m = {:?}",
                st.k
            )
            .unwrap();
            if let Some((c, r)) = st.damper {
                writeln!(
                    w,
                    "damper.compression_n_s_per_m = {c:?}\ndamper.rebound_n_s_per_m = {r:?}"
                )
                .unwrap();
            }
        }
        for (i, st) in self.stations.iter().enumerate() {
            writeln!(
                w,
                "[[stations]]\nside = \"{}\"\nx_m = {:?}\ny_m = {:?}\nwheel_mass_kg = {:?}\nsuspension = \"s{i}\"",
                if st.left { "left" } else { "right" },
                st.x,
                st.y,
                st.wheel_mass
            )
            .unwrap();
            if let Some((k, c)) = st.ground {
                writeln!(
                    w,
                    "ground = {{ stiffness_n_per_m = {k:?}, damping_n_s_per_m = {c:?} }}"
                )
                .unwrap();
            }
        }
        s
    }

    pub fn vehicle(&self) -> Vehicle {
        let text = self.toml();
        Vehicle::from_toml_str(&text, "random.toml")
            .unwrap_or_else(|e| panic!("generated vehicle is invalid: {e}\n{text}"))
    }

    /// Total mass from the parameters (not from the engine), kg.
    pub fn total_mass(&self) -> f64 {
        self.hull.0 + self.seat.0 + self.stations.iter().map(|s| s.wheel_mass).sum::<f64>()
    }

    /// The same vehicle with every damper, pad damping and seat damping removed.
    pub fn undamped(&self) -> Spec {
        let mut s = self.clone();
        s.seat.2 = 0.0;
        s.ground.1 = 0.0;
        for st in &mut s.stations {
            st.damper = None;
            if let Some(g) = &mut st.ground {
                g.1 = 0.0;
            }
        }
        s
    }

    /// Left/right mirror image of the left side; seat on the centre line.
    pub fn mirrored(&self) -> Spec {
        let mut s = self.clone();
        s.seat.4 = 0.0;
        let left: Vec<St> = s.stations.iter().filter(|t| t.left).cloned().collect();
        let right = left.iter().map(|t| St {
            left: false,
            y: -t.y,
            ..t.clone()
        });
        s.stations = left.iter().cloned().chain(right).collect();
        s
    }
}

/// `per_side` identical BMP-II-like stations a side, 0.1 m apart from
/// x = 2.45 m, under a hull of `hull` (mass kg, pitch and roll inertia
/// kg·m²) with a seat of `seat` (mass kg, stiffness N/m, damping N·s/m) at
/// (1.9 m, 0.45 m): large vehicles with clusters of equal wheel-hop modes.
#[allow(dead_code)] // not every test binary that includes `common` uses it
pub fn stations_a_side(per_side: usize, hull: (f64, f64, f64), seat: (f64, f64, f64)) -> Vehicle {
    let mut stations = Vec::new();
    for left in [true, false] {
        for i in 0..per_side {
            stations.push(St {
                left,
                x: 2.45 - 0.1 * i as f64,
                y: if left { 1.275 } else { -1.275 },
                wheel_mass: 145.0,
                k: 75_530.0,
                damper: Some((4_732.0, 690.93)),
                ground: None,
            });
        }
    }
    Spec {
        gravity: 9.80665,
        linear_damping: "compression",
        hull,
        seat: (seat.0, seat.1, seat.2, 1.9, 0.45),
        ground: (75_530.0, 1_000.0),
        track: Track::Parallel(65_672.0),
        stations,
    }
    .vehicle()
}

/// `per_side` stations a side from x = `x_front_m` every `spacing_m`, at
/// y = ±1.3 m, wheels of `wheel_mass_kg`, spring rates 80 kN/m plus 5 kN/m
/// per station back, a damper of `damper` (compression, rebound N·s/m) at
/// every other station from the front, track tension `track`, a 12 t hull,
/// a 90 kg seat and 600 kN/m pads: other state sizes than the BMP-II's
/// (2n = 4 per_side + 8) and, with a belt, elements of more than four
/// couplings.
#[allow(dead_code)] // not every test binary that includes `common` uses it
pub fn row_vehicle(
    per_side: usize,
    (x_front_m, spacing_m): (f64, f64),
    wheel_mass_kg: f64,
    damper: (f64, f64),
    track: Track,
) -> Vehicle {
    let mut stations = Vec::new();
    for left in [true, false] {
        for i in 0..per_side {
            stations.push(St {
                left,
                x: x_front_m - spacing_m * i as f64,
                y: if left { 1.3 } else { -1.3 },
                wheel_mass: wheel_mass_kg,
                k: 80_000.0 + 5_000.0 * i as f64,
                damper: (i % 2 == 0).then_some(damper),
                ground: None,
            });
        }
    }
    Spec {
        gravity: 9.80665,
        linear_damping: "compression",
        hull: (12_000.0, 25_000.0, 9_000.0),
        seat: (90.0, 9_000.0, 600.0, 1.2, 0.5),
        // Pad rate over wheel mass as the BMP-II's order: the linear
        // solver's first-order-hold error in the wheel accelerations
        // grows with it.
        ground: (6.0e5, 2_000.0),
        track,
        stations,
    }
    .vehicle()
}
