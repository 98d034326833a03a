//! The paper's tables disagree with each other: the same quantity on the
//! same track takes different values in Tables 7/9, 11 and 12.

use serde::Serialize;

use crate::paper::{self, AccelerationRow, Location, Track};

/// One track and source: the same quantities as three tables print them.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PaperInternalRow {
    /// Which track.
    pub track: Track,
    /// Measured (`true`) or simulated.
    pub experimental: bool,
    /// The acceleration table (7 or 9).
    pub table: u8,
    /// Hull CG peak-to-peak: Table 7/9, Table 11, Table 12.
    pub hull_cg: [f64; 3],
    /// Wheel station 1: Table 7/9, Table 11.
    pub station1: [f64; 2],
    /// Driver seat: Table 7/9, Table 12.
    pub seat: [f64; 2],
}

/// The paper's tables against each other.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PaperInternal {
    /// Every track and source with all three tables.
    pub rows: Vec<PaperInternalRow>,
}

impl PaperInternal {
    /// From [`crate::paper`] alone.
    pub fn of() -> Self {
        let mut rows = Vec::new();
        for (track, accel, num) in [
            (Track::Sinusoidal, &paper::TABLE7_SINE_ACCELERATIONS, 7),
            (Track::Apg, &paper::TABLE9_APG_ACCELERATIONS, 9),
        ] {
            let get = |loc: Location| accel.iter().find(|r| r.location == loc).copied();
            let (Some(cg), Some(ws1), Some(seat)) = (
                get(Location::HullCg),
                get(Location::WheelStation(1)),
                get(Location::DriverSeat),
            ) else {
                continue;
            };
            for is_exp in [true, false] {
                let find = |table: &[paper::TransmissibilityRow]| {
                    table
                        .iter()
                        .find(|r| {
                            r.track == track && (r.source == paper::Source::Experimental) == is_exp
                        })
                        .copied()
                };
                let pick = |r: &AccelerationRow| {
                    if is_exp {
                        r.experimental_pp
                    } else {
                        r.simulated_pp
                    }
                };
                if let (Some(a), Some(b)) = (
                    find(&paper::TABLE11_WHEEL_TO_HULL),
                    find(&paper::TABLE12_HULL_TO_SEAT),
                ) {
                    rows.push(PaperInternalRow {
                        track,
                        experimental: is_exp,
                        table: num,
                        hull_cg: [pick(&cg), a.output_pp, b.input_pp],
                        station1: [pick(&ws1), a.input_pp],
                        seat: [pick(&seat), b.output_pp],
                    });
                }
            }
        }
        Self { rows }
    }
}
