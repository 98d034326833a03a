//! The unit of the acceleration tables (labelled g): the physical bound of
//! the road's own acceleration on the sine, and which reading of the
//! paper's numbers the model's hull CG agrees with.

use std::f64::consts::TAU;

use serde::Serialize;

use crate::paper::{self, Location};
use crate::terrain::Surface;
use crate::units::STANDARD_GRAVITY_M_PER_S2;

use super::super::paper_study::Study;
use super::super::run::RunKind;
use super::super::tracks::{TrackKey, location_channel};
use super::gm_factor;

/// Table 7's hull CG (and the whole table) against the road's acceleration.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CgBound {
    /// Table 7 hull CG peak-to-peak, measured.
    pub experimental_pp: f64,
    /// Table 7 hull CG peak-to-peak, simulated.
    pub simulated_pp: f64,
    /// The smaller and larger of the two, each as g over the road's
    /// peak-to-peak acceleration `2ω²Y`.
    pub hull_cg_over_road_as_g: [f64; 2],
    /// The same read as m/s².
    pub hull_cg_over_road_as_m_s2: [f64; 2],
    /// Table 7's smallest and largest entry.
    pub table_range: [f64; 2],
    /// The range as g over the road's peak-to-peak acceleration.
    pub table_over_road_as_g: [f64; 2],
    /// The range as m/s² over the road's peak-to-peak acceleration.
    pub table_over_road_as_m_s2: [f64; 2],
    /// Read as g the hull CG exceeds twice the road's acceleration, read as
    /// m/s² it does not.
    pub bound_says_m_s2: bool,
}

/// The sine road's own vertical acceleration.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RoadBound {
    /// Wavelength λ, m.
    pub wavelength_m: f64,
    /// Amplitude Y, m.
    pub amplitude_m: f64,
    /// `ω²Y`, ω = 2π v / λ, m/s².
    pub road_accel_amplitude_m_s2: f64,
    /// Table 7's hull CG against it, when Table 7 has the row.
    pub hull_cg: Option<CgBound>,
}

/// The linear run against one acceleration table read as m/s² and as g.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TableFactors {
    /// Table 7 or 9.
    pub table: u8,
    /// Which track.
    pub track: TrackKey,
    /// The linear run's hull CG peak-to-peak, m/s².
    pub trackride_hull_cg_pp: f64,
    /// The paper's simulated hull CG peak-to-peak, as printed.
    pub paper_hull_cg_pp: f64,
    /// [`gm_factor`] over every row, the paper read as m/s².
    pub all_rows_read_as_m_s2: f64,
    /// [`gm_factor`] over every row, the paper read as g.
    pub all_rows_read_as_g: f64,
    /// [`gm_factor`] of the hull CG, the paper read as m/s².
    pub hull_cg_read_as_m_s2: f64,
    /// [`gm_factor`] of the hull CG, the paper read as g.
    pub hull_cg_read_as_g: f64,
}

/// The unit of the acceleration tables.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct AccelerationUnits {
    /// The sine's bound, when the sine course is a sine.
    pub road: Option<RoadBound>,
    /// The factors of Tables 7 and 9 (those with every number defined).
    pub tables: Vec<TableFactors>,
    /// The bound and the sine's hull CG both say the numbers are m/s².
    pub read_as_m_s2: bool,
}

fn cg_bound(a: f64) -> Option<CgBound> {
    let g = STANDARD_GRAVITY_M_PER_S2;
    let rows = &paper::TABLE7_SINE_ACCELERATIONS;
    let cg = rows.iter().find(|r| r.location == Location::HullCg)?;
    let lo = rows
        .iter()
        .map(|r| r.experimental_pp.min(r.simulated_pp))
        .fold(f64::INFINITY, f64::min);
    let hi = rows
        .iter()
        .map(|r| r.experimental_pp.max(r.simulated_pp))
        .fold(f64::NEG_INFINITY, f64::max);
    let cg_lo = cg.experimental_pp.min(cg.simulated_pp);
    let cg_hi = cg.experimental_pp.max(cg.simulated_pp);
    Some(CgBound {
        experimental_pp: cg.experimental_pp,
        simulated_pp: cg.simulated_pp,
        hull_cg_over_road_as_g: [cg_lo * g / (2.0 * a), cg_hi * g / (2.0 * a)],
        hull_cg_over_road_as_m_s2: [cg_lo / (2.0 * a), cg_hi / (2.0 * a)],
        table_range: [lo, hi],
        table_over_road_as_g: [lo * g / (2.0 * a), hi * g / (2.0 * a)],
        table_over_road_as_m_s2: [lo / (2.0 * a), hi / (2.0 * a)],
        bound_says_m_s2: cg_lo * g / (2.0 * a) > 2.0 && cg_hi / (2.0 * a) < 2.0,
    })
}

fn table_factors(s: &Study, key: TrackKey) -> Option<TableFactors> {
    let g = STANDARD_GRAVITY_M_PER_S2;
    let t = s.track(key);
    let (num, rows) = key.acceleration_table();
    let lin = t.run(RunKind::Linear);
    let mut as_ms2 = Vec::new();
    let mut as_g = Vec::new();
    let mut cg_pair = None;
    for r in rows {
        if let Some(pp) = location_channel(s.vehicle, r.location).and_then(|c| lin.pp(&c)) {
            as_ms2.push((pp, r.simulated_pp));
            as_g.push((pp, r.simulated_pp * g));
            if r.location == Location::HullCg {
                cg_pair = Some((pp, r.simulated_pp));
            }
        }
    }
    let (fm, fg, (pp, paper_pp)) = (gm_factor(&as_ms2)?, gm_factor(&as_g)?, cg_pair?);
    Some(TableFactors {
        table: num,
        track: key,
        trackride_hull_cg_pp: pp,
        paper_hull_cg_pp: paper_pp,
        all_rows_read_as_m_s2: fm,
        all_rows_read_as_g: fg,
        hull_cg_read_as_m_s2: gm_factor(&[(pp, paper_pp)]).unwrap_or(f64::NAN),
        hull_cg_read_as_g: gm_factor(&[(pp, paper_pp * g)]).unwrap_or(f64::NAN),
    })
}

impl AccelerationUnits {
    /// From the sine course and the linear runs.
    pub fn of(s: &Study) -> Self {
        let sine = s.track(TrackKey::Sine);
        let road = match &sine.course.surface {
            Surface::Sine(sn) => {
                let w = TAU * s.speed_mps / sn.wavelength_m;
                let a = w * w * sn.amplitude_m;
                Some(RoadBound {
                    wavelength_m: sn.wavelength_m,
                    amplitude_m: sn.amplitude_m,
                    road_accel_amplitude_m_s2: a,
                    hull_cg: cg_bound(a),
                })
            }
            _ => None,
        };
        let bound_says_ms2 = road
            .as_ref()
            .and_then(|r| r.hull_cg.as_ref())
            .is_some_and(|c| c.bound_says_m_s2);
        let tables: Vec<TableFactors> = s
            .tracks
            .iter()
            .filter_map(|t| table_factors(s, t.key))
            .collect();
        // The APG course is a stand-in: only the sine decides.
        let cg_fits_ms2 = tables
            .iter()
            .filter(|t| t.track == TrackKey::Sine)
            .all(|t| t.hull_cg_read_as_m_s2 < t.hull_cg_read_as_g);
        Self {
            road,
            tables,
            read_as_m_s2: bound_says_ms2 && cg_fits_ms2,
        }
    }
}
