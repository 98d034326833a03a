//! The driver seat is assumed: its parameters, and what its position does
//! to the seat-to-CG ratio of Table 12.

use serde::Serialize;

use crate::paper::{self, Track};

use super::super::paper_study::Study;
use super::super::run::RunKind;
use super::super::tracks::TrackKey;

/// The seat at the sine's excitation frequency.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SeatAtExcitation {
    /// Excitation frequency, Hz.
    pub frequency_hz: f64,
    /// Base-excitation transmissibility of the seat alone there,
    /// `√((1 + (2ζr)²) / ((1 − r²)² + (2ζr)²))`, r = f / f_seat.
    pub transmissibility: f64,
    /// Hull CG peak-to-peak acceleration, linear run, m/s².
    pub hull_cg_pp: f64,
    /// Seat-floor peak-to-peak acceleration, linear run, m/s².
    pub floor_pp: f64,
    /// Seat peak-to-peak acceleration, linear run, m/s².
    pub seat_pp: f64,
    /// seat ÷ hull CG.
    pub seat_over_cg: f64,
    /// Table 12's sinusoidal, measured ratio (0.82 if the row is missing).
    pub paper_ratio: f64,
    /// The floor ÷ CG ratio that Table 12's ratio would need.
    pub floor_over_cg_needed: f64,
}

/// The assumed seat.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SeatAssumed {
    /// Mass, kg.
    pub mass_kg: f64,
    /// Stiffness, N/m.
    pub stiffness_n_per_m: f64,
    /// Damping, N·s/m.
    pub damping_n_s_per_m: f64,
    /// Position x, m.
    pub x_m: f64,
    /// Position y, m.
    pub y_m: f64,
    /// Damping ratio `c / (2√(k m))`.
    pub zeta: f64,
    /// Uncoupled frequency, Hz.
    pub uncoupled_hz: f64,
    /// How many of the five values the file marks "assumed".
    pub assumed_values: usize,
    /// On the sine, when it has an excitation frequency and the channels are there.
    pub at_excitation: Option<SeatAtExcitation>,
}

impl SeatAssumed {
    /// From the vehicle's seat and the sine's linear run.
    pub fn of(s: &Study) -> Self {
        let seat = &s.vehicle.seat;
        let sine = s.track(TrackKey::Sine);
        let lin = sine.run(RunKind::Linear);
        let (m, k, c) = (
            seat.mass_kg.value,
            seat.stiffness_n_per_m.value,
            seat.damping_n_s_per_m.value,
        );
        let zeta = c / (2.0 * (k * m).sqrt());
        let fs = seat.uncoupled_frequency_hz();
        let assumed_values = [
            &seat.mass_kg,
            &seat.stiffness_n_per_m,
            &seat.damping_n_s_per_m,
            &seat.x_m,
            &seat.y_m,
        ]
        .iter()
        .filter(|q| {
            q.source
                .as_deref()
                .is_some_and(|x| x.trim_start().to_lowercase().starts_with("assumed"))
        })
        .count();
        let at_excitation = sine.excitation.and_then(|e| {
            let f = e.frequency_hz;
            let r = f / fs;
            let t = ((1.0 + (2.0 * zeta * r).powi(2))
                / ((1.0 - r * r).powi(2) + (2.0 * zeta * r).powi(2)))
            .sqrt();
            let cg = lin.pp("accel_hull_cg")?;
            let floor = lin.pp("accel_seat_floor")?;
            let st = lin.pp("accel_seat")?;
            let paper12 = paper::TABLE12_HULL_TO_SEAT
                .iter()
                .find(|x| x.track == Track::Sinusoidal && x.source == paper::Source::Experimental)
                .map_or(0.82, |x| x.ratio);
            Some(SeatAtExcitation {
                frequency_hz: f,
                transmissibility: t,
                hull_cg_pp: cg,
                floor_pp: floor,
                seat_pp: st,
                seat_over_cg: st / cg,
                paper_ratio: paper12,
                floor_over_cg_needed: paper12 / t,
            })
        });
        Self {
            mass_kg: m,
            stiffness_n_per_m: k,
            damping_n_s_per_m: c,
            x_m: seat.x_m.value,
            y_m: seat.y_m.value,
            zeta,
            uncoupled_hz: fs,
            assumed_values,
            at_excitation,
        }
    }
}
