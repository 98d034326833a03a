//! The study's frequency responses: road → hull CG, hull CG → seat, road →
//! seat and hull at station 1 → hull CG, each with the wheelbase delay (tracks
//! in phase) and with every station on one undelayed input (the sum of the
//! single-station responses).

use num_complex::Complex64 as Complex;
use serde::Serialize;

use crate::transmissibility::{self, FrfInput, LinearOutput, TransmissibilityError};
use crate::{Model, Vehicle};

use super::tracks::station_channel;

/// Lowest frequency of the grid, Hz.
pub const F_MIN_HZ: f64 = 0.1;
/// Highest frequency of the grid, Hz.
pub const F_MAX_HZ: f64 = 30.0;
/// Log-spaced points of the grid (before the excitation frequencies are added).
pub const POINTS: usize = 400;

/// Which path a curve follows.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum FrfPath {
    /// Road → hull CG: `|a_hull CG| / |a_road|`.
    RoadToHullCg,
    /// Hull CG → driver seat: `|a_seat| / |a_hull CG|` (Table 12).
    HullCgToSeat,
    /// Road → driver seat: `|a_seat| / |a_road|`.
    RoadToSeat,
    /// Hull at station 1 → hull CG: `|a_hull CG| / |a_hull at station 1|` (Table 11).
    Station1ToHullCg,
}

impl FrfPath {
    /// Stable id (plot and table): `frf_road_to_hull_cg`, ….
    pub fn id(self) -> &'static str {
        match self {
            FrfPath::RoadToHullCg => "frf_road_to_hull_cg",
            FrfPath::HullCgToSeat => "frf_hull_cg_to_seat",
            FrfPath::RoadToSeat => "frf_road_to_seat",
            FrfPath::Station1ToHullCg => "frf_station1_to_hull_cg",
        }
    }

    /// Which paper table compares (11 or 12), if any.
    pub fn paper_table(self) -> Option<u8> {
        match self {
            FrfPath::HullCgToSeat => Some(12),
            FrfPath::Station1ToHullCg => Some(11),
            FrfPath::RoadToHullCg | FrfPath::RoadToSeat => None,
        }
    }
}

/// One frequency-response curve with and without the wheelbase delay.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FrfCurve {
    /// The path.
    pub path: FrfPath,
    /// |H| with the wheelbase delays (in-phase tracks): (f Hz, |H| -).
    pub delayed: Vec<(f64, f64)>,
    /// |H| with every station on one undelayed input: (f Hz, |H| -).
    pub undelayed: Vec<(f64, f64)>,
    /// Phase of the delayed response, deg in (−180, 180], at the
    /// frequencies of `delayed`: `arg(a_out / a_in)`, the road's acceleration
    /// `−ω² Y` as the input of a road response.
    pub delayed_phase_deg: Vec<f64>,
    /// Phase of the undelayed response, deg in (−180, 180].
    pub undelayed_phase_deg: Vec<f64>,
}

impl FrfCurve {
    /// |H| (delayed, undelayed) at the grid point nearest `f_hz`.
    pub fn at(&self, f_hz: f64) -> (f64, f64) {
        let mut best = 0;
        for (k, p) in self.delayed.iter().enumerate() {
            if (p.0 - f_hz).abs() < (self.delayed[best].0 - f_hz).abs() {
                best = k;
            }
        }
        (self.delayed[best].1, self.undelayed[best].1)
    }

    /// Peak of the delayed curve: (f Hz, |H|).
    pub fn peak(&self) -> (f64, f64) {
        self.delayed.iter().copied().fold(
            (0.0, f64::NEG_INFINITY),
            |b, p| if p.1 > b.1 { p } else { b },
        )
    }
}

/// The curves of [`FrfPath`] on [`POINTS`] log-spaced frequencies from
/// [`F_MIN_HZ`] to [`F_MAX_HZ`] plus `extra_hz` (the courses' excitation
/// frequencies) inside that range. Responses to the road are acceleration
/// transmissibilities `|H_accel| / ω²` (ω = 2πf); ratios are `|H_a| / |H_b|`.
/// [`FrfPath::Station1ToHullCg`] is left out when the vehicle has no left
/// station.
///
/// # Errors
/// [`TransmissibilityError`] when an output is unknown or the dynamic
/// stiffness is singular at some frequency.
pub fn frequency_responses(
    v: &Vehicle,
    model: &Model,
    speed_mps: f64,
    extra_hz: &[f64],
) -> Result<Vec<FrfCurve>, TransmissibilityError> {
    let mut freqs = transmissibility::log_frequencies(F_MIN_HZ, F_MAX_HZ, POINTS)?;
    for &f in extra_hz {
        if f > F_MIN_HZ && f < F_MAX_HZ {
            freqs.push(f);
        }
    }
    freqs.sort_by(f64::total_cmp);
    let names = match station_channel(v, 1) {
        Some(l1) => vec!["accel_hull_cg".to_string(), "accel_seat".into(), l1],
        None => vec!["accel_hull_cg".to_string(), "accel_seat".into()],
    };
    let outputs: Vec<LinearOutput> = names
        .iter()
        .map(|n| LinearOutput::by_name(v, model, n))
        .collect::<Result<_, _>>()?;
    let road = FrfInput::Road {
        speed_mps,
        right_phase_rad: 0.0,
    };
    // The road, then every station alone: h[input][output][frequency], one
    // factorisation per frequency for all of them.
    let inputs: Vec<FrfInput> = std::iter::once(road)
        .chain((0..v.stations.len()).map(FrfInput::Station))
        .collect();
    let output_refs: Vec<&LinearOutput> = outputs.iter().collect();
    let h = transmissibility::frequency_responses(v, model, &output_refs, &inputs, &freqs)?;
    // h[output][frequency]
    let mut delayed: Vec<Vec<Complex>> = Vec::new();
    let mut undelayed: Vec<Vec<Complex>> = Vec::new();
    for k in 0..outputs.len() {
        delayed.push(h[0][k].iter().map(|p| p.h).collect());
        let mut sum = vec![Complex { re: 0.0, im: 0.0 }; freqs.len()];
        for per_station in &h[1..] {
            for (acc, q) in sum.iter_mut().zip(&per_station[k]) {
                *acc += q.h;
            }
        }
        undelayed.push(sum);
    }
    let w2 = |f: f64| (std::f64::consts::TAU * f).powi(2);
    let ratio = |a: Complex, b: Complex| a.norm() / b.norm();
    let curve = |k: usize, h: &[Vec<Complex>]| -> Vec<(f64, f64)> {
        freqs
            .iter()
            .zip(&h[k])
            .map(|(&f, z)| (f, z.norm() / w2(f)))
            .collect()
    };
    let quotient = |a: usize, b: usize, h: &[Vec<Complex>]| -> Vec<(f64, f64)> {
        freqs
            .iter()
            .enumerate()
            .map(|(i, &f)| (f, ratio(h[a][i], h[b][i])))
            .collect()
    };
    // Phases: a road response's input is the road acceleration −ω² Y, so
    // arg(a_out / a_road) = arg(H_accel) − π; a ratio's is arg a − arg b.
    let road_phase = |k: usize, h: &[Vec<Complex>]| -> Vec<f64> {
        h[k].iter()
            .map(|z| wrap_deg((z.arg() - std::f64::consts::PI).to_degrees()))
            .collect()
    };
    let ratio_phase = |a: usize, b: usize, h: &[Vec<Complex>]| -> Vec<f64> {
        h[a].iter()
            .zip(&h[b])
            .map(|(x, y)| wrap_deg((x.arg() - y.arg()).to_degrees()))
            .collect()
    };
    let mut out = vec![
        FrfCurve {
            path: FrfPath::RoadToHullCg,
            delayed: curve(0, &delayed),
            undelayed: curve(0, &undelayed),
            delayed_phase_deg: road_phase(0, &delayed),
            undelayed_phase_deg: road_phase(0, &undelayed),
        },
        FrfCurve {
            path: FrfPath::HullCgToSeat,
            delayed: quotient(1, 0, &delayed),
            undelayed: quotient(1, 0, &undelayed),
            delayed_phase_deg: ratio_phase(1, 0, &delayed),
            undelayed_phase_deg: ratio_phase(1, 0, &undelayed),
        },
        FrfCurve {
            path: FrfPath::RoadToSeat,
            delayed: curve(1, &delayed),
            undelayed: curve(1, &undelayed),
            delayed_phase_deg: road_phase(1, &delayed),
            undelayed_phase_deg: road_phase(1, &undelayed),
        },
    ];
    if outputs.len() == 3 {
        out.push(FrfCurve {
            path: FrfPath::Station1ToHullCg,
            delayed: quotient(0, 2, &delayed),
            undelayed: quotient(0, 2, &undelayed),
            delayed_phase_deg: ratio_phase(0, 2, &delayed),
            undelayed_phase_deg: ratio_phase(0, 2, &undelayed),
        });
    }
    Ok(out)
}

/// An angle in degrees wrapped into (−180, 180].
fn wrap_deg(d: f64) -> f64 {
    let w = d.rem_euclid(360.0);
    if w > 180.0 { w - 360.0 } else { w }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn phases_wrap_into_a_half_open_turn() {
        assert_eq!(wrap_deg(0.0), 0.0);
        assert_eq!(wrap_deg(180.0), 180.0);
        assert_eq!(wrap_deg(-180.0), 180.0);
        assert!((wrap_deg(190.0) + 170.0).abs() < 1e-12);
        assert!((wrap_deg(-725.0) + 5.0).abs() < 1e-12);
    }

    #[test]
    fn a_soft_suspension_passes_the_road_in_phase_at_low_frequency() {
        // Far below the hull modes the hull follows the road: |H| → 1, phase → 0
        // (undelayed input: every station on the same road).
        let v = Vehicle::bmp2();
        let model = Model::from_vehicle(&v);
        let c = frequency_responses(&v, &model, 15.0 / 3.6, &[]).unwrap();
        let hull = c.iter().find(|c| c.path == FrfPath::RoadToHullCg).unwrap();
        assert_eq!(hull.delayed_phase_deg.len(), hull.delayed.len());
        assert!(
            (hull.undelayed[0].1 - 1.0).abs() < 0.05,
            "{:?}",
            hull.undelayed[0]
        );
        assert!(
            hull.undelayed_phase_deg[0].abs() < 10.0,
            "{}",
            hull.undelayed_phase_deg[0]
        );
        // A ratio's phase is the difference of its parts' phases.
        let seat = c.iter().find(|c| c.path == FrfPath::RoadToSeat).unwrap();
        let ratio = c.iter().find(|c| c.path == FrfPath::HullCgToSeat).unwrap();
        for i in [0, 100, 250, 399] {
            let d = wrap_deg(seat.delayed_phase_deg[i] - hull.delayed_phase_deg[i]);
            assert!((wrap_deg(d - ratio.delayed_phase_deg[i])).abs() < 1e-6);
        }
    }
}
