//! Natural frequencies against Table 4: the hull modes, the order of roll
//! and pitch that the inertias and positions allow, and the wheel hop.

use std::f64::consts::TAU;

use serde::Serialize;

use crate::model::Dof;
use crate::vehicle::TrackTension;

use super::super::paper_study::Study;
use super::super::table4::match_table4;

/// A hull mode against its Table 4 row.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct HullFrequency {
    /// `bounce`, `pitch` or `roll`.
    pub motion: &'static str,
    /// The model's undamped frequency, Hz.
    pub trackride_hz: f64,
    /// Table 4, Hz.
    pub paper_hz: f64,
}

/// Why roll must lie above pitch: uncoupled stiffnesses with the wheel path
/// in series (suspension `k_s` with the ground `k_g` plus the parallel
/// track tension), `k_e = k_s k_g / (k_s + k_g)`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RollVsPitch {
    /// Σ k_e y² / Σ k_e x².
    pub stiffness_ratio: f64,
    /// Σ y², m².
    pub sum_y2_m2: f64,
    /// Σ x², m².
    pub sum_x2_m2: f64,
    /// Roll inertia I_r, kg·m².
    pub roll_inertia_kg_m2: f64,
    /// Pitch inertia I_p, kg·m².
    pub pitch_inertia_kg_m2: f64,
    /// Uncoupled bounce `√(Σk_e / m) / 2π`, Hz.
    pub bounce_uncoupled_hz: f64,
    /// Uncoupled pitch `√(Σk_e x² / I_p) / 2π`, Hz.
    pub pitch_uncoupled_hz: f64,
    /// Uncoupled roll `√(Σk_e y² / I_r) / 2π`, Hz.
    pub roll_uncoupled_hz: f64,
    /// The stiffness ratio Table 4's roll (0.82 Hz) below pitch (1.42 Hz) needs.
    pub stiffness_ratio_for_table4: f64,
}

/// The wheel-hop band against Table 4's.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct WheelHop {
    /// The model's lowest and highest wheel mode, Hz.
    pub trackride_hz: [f64; 2],
    /// Table 4's lowest and highest wheel row, Hz.
    pub paper_hz: [f64; 2],
    /// The lightest wheel, kg.
    pub lightest_wheel_kg: f64,
    /// Suspension, pad and track-tension rates of the first station together, N/m.
    pub wheel_rate_n_per_m: f64,
    /// `√(k / m) / 2π` of the lightest wheel on that rate, Hz.
    pub hop_hz: f64,
    /// The rate the highest Table 4 wheel row needs on the lightest wheel, N/m.
    pub rate_for_table4_n_per_m: f64,
    /// The wheel mass the highest Table 4 row needs on that rate, kg.
    pub mass_for_table4_kg: f64,
}

/// Natural frequencies against Table 4.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ModalFrequencies {
    /// Hull bounce, pitch and roll (those Table 4 has).
    pub hull: Vec<HullFrequency>,
    /// Roll against pitch.
    pub roll_vs_pitch: RollVsPitch,
    /// Wheel hop, when both bands are defined.
    pub wheel_hop: Option<WheelHop>,
}

impl ModalFrequencies {
    /// From the study's undamped modes, matched by [`match_table4`].
    pub fn of(s: &Study) -> Self {
        let v = s.vehicle;
        let matches = match_table4(&s.model, &s.undamped, &s.damped);
        let f_of = |d: Dof| {
            matches
                .iter()
                .find(|m| m.dof == d)
                .and_then(|m| m.undamped.map(|i| (s.undamped[i].frequency_hz, m.paper_hz)))
        };
        let k_tt = match &v.track_tension {
            TrackTension::Parallel { stiffness_n_per_m } => stiffness_n_per_m.value,
            _ => 0.0,
        };
        let (mut kb, mut kp, mut kr) = (0.0, 0.0, 0.0);
        let (mut sum_x2, mut sum_y2) = (0.0, 0.0);
        for st in &v.stations {
            let ks = st.spring.wheel_rate_n_per_m.value;
            let kg = st.ground.stiffness_n_per_m.value + k_tt;
            let ke = ks * kg / (ks + kg);
            let (x, y) = (st.x_m.value, st.y_m.value);
            kb += ke;
            kp += ke * x * x;
            kr += ke * y * y;
            sum_x2 += x * x;
            sum_y2 += y * y;
        }
        let hull = [
            (Dof::HULL_BOUNCE, "bounce"),
            (Dof::HULL_PITCH, "pitch"),
            (Dof::HULL_ROLL, "roll"),
        ]
        .into_iter()
        .filter_map(|(d, motion)| {
            f_of(d).map(|(f, p)| HullFrequency {
                motion,
                trackride_hz: f,
                paper_hz: p,
            })
        })
        .collect();
        let roll_vs_pitch = RollVsPitch {
            stiffness_ratio: kr / kp,
            sum_y2_m2: sum_y2,
            sum_x2_m2: sum_x2,
            roll_inertia_kg_m2: v.hull.roll_inertia_kg_m2.value,
            pitch_inertia_kg_m2: v.hull.pitch_inertia_kg_m2.value,
            bounce_uncoupled_hz: (kb / v.hull.mass_kg.value).sqrt() / TAU,
            pitch_uncoupled_hz: (kp / v.hull.pitch_inertia_kg_m2.value).sqrt() / TAU,
            roll_uncoupled_hz: (kr / v.hull.roll_inertia_kg_m2.value).sqrt() / TAU,
            stiffness_ratio_for_table4: (0.82f64 / 1.42).powi(2) * v.hull.roll_inertia_kg_m2.value
                / v.hull.pitch_inertia_kg_m2.value,
        };
        let wheel_modes: Vec<f64> = s
            .undamped
            .iter()
            .filter(|m| m.dominant_dof.is_wheel())
            .map(|m| m.frequency_hz)
            .collect();
        let paper_wheels: Vec<f64> = matches
            .iter()
            .filter(|m| m.dof.is_wheel())
            .map(|m| m.paper_hz)
            .collect();
        let range = |x: &[f64]| {
            x.iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
                    (a.min(v), b.max(v))
                })
        };
        let (w0, w1) = range(&wheel_modes);
        let (p0, p1) = range(&paper_wheels);
        let light = v
            .stations
            .iter()
            .map(|x| x.wheel_mass_kg.value)
            .fold(f64::INFINITY, f64::min);
        let st0 = &v.stations[0];
        let k_wheel =
            st0.spring.wheel_rate_n_per_m.value + st0.ground.stiffness_n_per_m.value + k_tt;
        let wheel_hop = (w0.is_finite() && p0.is_finite()).then(|| WheelHop {
            trackride_hz: [w0, w1],
            paper_hz: [p0, p1],
            lightest_wheel_kg: light,
            wheel_rate_n_per_m: k_wheel,
            hop_hz: (k_wheel / light).sqrt() / TAU,
            rate_for_table4_n_per_m: (TAU * p1).powi(2) * light,
            mass_for_table4_kg: k_wheel / (TAU * p1).powi(2),
        });
        Self {
            hull,
            roll_vs_pitch,
            wheel_hop,
        }
    }
}
