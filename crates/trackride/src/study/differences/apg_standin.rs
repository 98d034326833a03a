//! The APG course is a stand-in for the paper's lost track geometry: how
//! far its linear run is from Table 9.

use serde::Serialize;

use crate::paper::{self, Location};
use crate::terrain::Surface;

use super::super::paper_study::Study;
use super::super::run::RunKind;
use super::super::tracks::{TrackKey, location_channel, station_channel};
use super::gm_factor;

/// Station 1 against station 2, paper and model.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct StationRatio {
    /// Table 9 measured peak-to-peak at wheel stations 1 and 2.
    pub paper_pp: [f64; 2],
    /// The linear run's peak-to-peak at the hull over left stations 1 and 2, m/s².
    pub trackride_pp: [f64; 2],
}

/// The APG stand-in.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ApgStandIn {
    /// Course name.
    pub course: String,
    /// Course description.
    pub description: Option<String>,
    /// Number of bumps (0 for a course that is not a bump list).
    pub bumps: usize,
    /// Course length, m.
    pub length_m: f64,
    /// [`gm_factor`] of the linear run against Table 9 measured (read as m/s²).
    pub table9_factor: Option<f64>,
    /// Station 1 against station 2.
    pub station_ratio: Option<StationRatio>,
}

impl ApgStandIn {
    /// From the APG course and its linear run.
    pub fn of(s: &Study) -> Self {
        let apg = s.track(TrackKey::Apg);
        let lin = apg.run(RunKind::Linear);
        let mut pairs = Vec::new();
        for r in &paper::TABLE9_APG_ACCELERATIONS {
            if let Some(pp) = location_channel(s.vehicle, r.location).and_then(|c| lin.pp(&c)) {
                pairs.push((pp, r.experimental_pp));
            }
        }
        let ws = |k: usize| {
            paper::TABLE9_APG_ACCELERATIONS
                .iter()
                .find(|r| r.location == Location::WheelStation(k))
                .map(|r| r.experimental_pp)
        };
        let ours = |k: usize| station_channel(s.vehicle, k).and_then(|c| lin.pp(&c));
        let station_ratio = match (ws(1), ws(2), ours(1), ours(2)) {
            (Some(p1), Some(p2), Some(o1), Some(o2)) => Some(StationRatio {
                paper_pp: [p1, p2],
                trackride_pp: [o1, o2],
            }),
            _ => None,
        };
        Self {
            course: apg.course.name.clone(),
            description: apg.course.description.clone(),
            bumps: match &apg.course.surface {
                Surface::Bumps(b) => b.bumps().len(),
                _ => 0,
            },
            length_m: apg.course.length_m,
            table9_factor: gm_factor(&pairs),
            station_ratio,
        }
    }
}
