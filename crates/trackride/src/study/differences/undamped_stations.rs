//! Stations without a damper: the least-damped wheel mode they dominate,
//! with and without the assumed track-pad damping.

use std::f64::consts::TAU;

use serde::Serialize;

use crate::modal::{self, DampedMode};
use crate::model::Model;

use super::super::StudyError;
use super::super::paper_study::Study;

/// The least-damped mode of an undamped station's wheel.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct UndampedStations {
    /// The stations without a damper.
    pub stations: Vec<String>,
    /// The pad damping of the first of them, N·s/m.
    pub pad_damping_n_s_per_m: f64,
    /// Damping ratio of the least-damped such mode with the pad damping
    /// (NaN when there is none).
    pub min_zeta_with_pad: f64,
    /// Its natural frequency, Hz.
    pub frequency_with_pad_hz: f64,
    /// Time for its transient to decay by a factor e, `1 / (ζ ω)`, s.
    pub decay_with_pad_s: f64,
    /// The same without the pad damping.
    pub min_zeta_without_pad: f64,
    /// Its natural frequency, Hz.
    pub frequency_without_pad_hz: f64,
    /// Its decay time, s.
    pub decay_without_pad_s: f64,
}

impl UndampedStations {
    /// `None` when every station has a damper.
    ///
    /// # Errors
    /// [`StudyError::Modal`] when a damped modal analysis fails.
    pub fn of(s: &Study) -> Result<Option<Self>, StudyError> {
        let v = s.vehicle;
        let stations: Vec<String> = v
            .stations
            .iter()
            .filter(|x| x.damper.is_none())
            .map(|x| x.name.clone())
            .collect();
        if stations.is_empty() {
            return Ok(None);
        }
        // The same vehicle without pad damping, assembled anew (M, C, K,
        // K_r, C_r and the elements consistent with each other).
        let no_pad = Model::from_vehicle(&v.without_ground_damping());
        let with = modal::damped(&s.model)?;
        let without = modal::damped(&no_pad)?;
        let is_undamped_wheel = |m: &DampedMode| {
            m.dominant_dof
                .station()
                .is_some_and(|i| v.stations[i].damper.is_none())
        };
        let least = |ms: &[DampedMode]| {
            ms.iter()
                .filter(|m| m.oscillatory && is_undamped_wheel(m))
                .min_by(|a, b| a.damping_ratio.total_cmp(&b.damping_ratio))
                .map(|m| (m.damping_ratio, m.natural_frequency_hz))
        };
        let (z_with, f_with) = least(&with).unwrap_or((f64::NAN, 0.0));
        let (z_without, f_without) = least(&without).unwrap_or((f64::NAN, 0.0));
        let pad = v
            .stations
            .iter()
            .find(|x| x.damper.is_none())
            .map(|x| x.ground.damping_n_s_per_m.value)
            .unwrap_or(0.0);
        Ok(Some(Self {
            stations,
            pad_damping_n_s_per_m: pad,
            min_zeta_with_pad: z_with,
            frequency_with_pad_hz: f_with,
            decay_with_pad_s: 1.0 / (z_with * TAU * f_with),
            min_zeta_without_pad: z_without,
            frequency_without_pad_hz: f_without,
            decay_without_pad_s: 1.0 / (z_without * TAU * f_without),
        }))
    }
}

#[cfg(test)]
mod tests {
    use crate::model::{Element, Model};
    use crate::vehicle::Vehicle;

    /// The reassembled variant has the damping matrix the old in-place edit
    /// of C gave (`C −= c_pad a aᵀ` per contact), and, unlike that edit, no
    /// pad damping left in C_r.
    #[test]
    fn the_variant_without_pad_damping_matches_the_old_edit_of_c() {
        let v = Vehicle::bmp2();
        let m = Model::from_vehicle(&v);
        let mut edited = m.C.clone();
        for e in &m.elements {
            if let Element::Ground(g) = e {
                for &(i, a) in g.couplings.as_slice() {
                    for &(j, b) in g.couplings.as_slice() {
                        edited[(i.index(), j.index())] -= g.pad_c_n_s_per_m * a * b;
                    }
                }
            }
        }
        let no_pad = Model::from_vehicle(&v.without_ground_damping());
        for i in 0..m.n_dofs() {
            for j in 0..m.n_dofs() {
                assert_eq!(no_pad.C[(i, j)], edited[(i, j)], "C[{i}, {j}]");
                assert_eq!(no_pad.K[(i, j)], m.K[(i, j)]);
            }
            for s in 0..m.n_stations() {
                assert_eq!(no_pad.C_r[(i, s)], 0.0);
            }
        }
    }
}
