//! The strain-gauge force is one station's load, Eq. 10 the dynamic force
//! of all stations together: the paper's agreement of the two is a
//! coincidence.

use serde::Serialize;

use crate::paper;
use crate::vehicle::{Side, Vehicle};

use super::super::StudyError;
use super::super::paper_study::Study;
use super::super::run::RunKind;
use super::super::tracks::TrackKey;
use super::eq10::SineEq10;

/// Name of the paper's strain-gauge station (the 4th left station), if any.
pub fn strain_station(v: &Vehicle) -> Option<String> {
    v.side_stations(Side::Left).nth(3).map(|x| x.name.clone())
}

/// The strain calibration against Eq. 10.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct StrainVsEq10 {
    /// The strain-gauge station.
    pub station: String,
    /// Its static suspension force in the linear sine run (first sample), N.
    pub model_static_n: f64,
    /// Its largest suspension force over the window, N.
    pub model_peak_n: f64,
    /// Peak |dynamic force into the hull| of all stations, N.
    pub model_total_dynamic_peak_n: f64,
    /// The paper's peak strain, µm/m.
    pub paper_peak_ue: f64,
    /// The paper's force for it, N.
    pub paper_peak_n: f64,
    /// The paper's static load in it, N.
    pub paper_static_n: f64,
    /// The paper's dynamic part, N.
    pub paper_dynamic_n: f64,
    /// Eq. 10 as the paper prints its result, N.
    pub paper_eq10_n: f64,
    /// The corrected Eq. 10, N.
    pub eq10_corrected_n: f64,
}

impl StrainVsEq10 {
    /// `None` without a fourth left station.
    ///
    /// # Errors
    /// As [`SineEq10::of`].
    pub fn of(s: &Study) -> Result<Option<Self>, StudyError> {
        let Some(n4) = strain_station(s.vehicle) else {
            return Ok(None);
        };
        let e = SineEq10::of(s)?;
        let lin = s.track(TrackKey::Sine).run(RunKind::Linear);
        let ch = format!("susp_force_{n4}");
        let (peak_ue, peak_n) = paper::STRAIN_EXAMPLE;
        Ok(Some(Self {
            model_static_n: lin.response.channel(&ch).map_or(0.0, |c| c.data[0]),
            model_peak_n: lin.max(&ch).unwrap_or(0.0),
            model_total_dynamic_peak_n: lin.m("hull_force_dyn").map_or(0.0, |m| m.stats.max_abs),
            station: n4,
            paper_peak_ue: peak_ue,
            paper_peak_n: peak_n,
            paper_static_n: paper::STRAIN_CALIBRATION.0,
            paper_dynamic_n: peak_n - paper::STRAIN_CALIBRATION.0,
            paper_eq10_n: paper::EQ10_PRINTED_N,
            eq10_corrected_n: e.eq10.corrected_n(),
        }))
    }
}
