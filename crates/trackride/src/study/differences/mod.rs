//! The evidence for every difference between the paper and this model, one
//! file per difference, each returning the numbers it rests on (computed
//! from the vehicle, the courses and the study's runs). The words that
//! explain them are the report's.
//!
//! Paper values come from [`crate::paper`] as published.

mod acceleration_units;
mod apg_standin;
mod damper_rates;
mod eq10;
mod linear_vs_nonlinear;
mod modal_frequencies;
mod paper_internal;
mod pitch_rates;
mod seat;
mod static_loads;
mod strain;
mod table4_calibration;
mod undamped_stations;
mod wheel_rate;

use serde::Serialize;

use super::StudyError;
use super::paper_study::Study;

pub use acceleration_units::{AccelerationUnits, CgBound, RoadBound, TableFactors};
pub use apg_standin::{ApgStandIn, StationRatio};
pub use damper_rates::DamperRate;
pub use eq10::{Eq10Difference, SineEq10};
pub use linear_vs_nonlinear::{LinearVsNonlinear, TrackLiftOff};
pub use modal_frequencies::{HullFrequency, ModalFrequencies, RollVsPitch, WheelHop};
pub use paper_internal::{PaperInternal, PaperInternalRow};
pub use pitch_rates::{
    AccelerationRow, PitchRates, PitchRow, RateReading, RateRow, RateUnit, pitch_readings,
};
pub use seat::{SeatAssumed, SeatAtExcitation};
pub use static_loads::{LoadLayout, StaticLoads};
pub use strain::{StrainVsEq10, strain_station};
pub use table4_calibration::{Table4Calibration, Table4Fit};
pub use undamped_stations::UndampedStations;
pub use wheel_rate::WheelRate;

/// Every difference from the paper, in the report's order.
#[derive(Clone, Debug, Serialize)]
pub struct Differences {
    /// The torsion-bar wheel rate from Eqs. 1–2 against the stated one
    /// (the first suspension type with a bar geometry).
    pub wheel_rate: Option<WheelRate>,
    /// Damper wheel rates from the geometry against the rounded ratios.
    pub damper_rates: Vec<DamperRate>,
    /// Natural frequencies against Table 4.
    pub modal_frequencies: ModalFrequencies,
    /// Static loads against Table 6.
    pub static_loads: StaticLoads,
    /// The unit of the acceleration tables.
    pub acceleration_units: AccelerationUnits,
    /// Eq. 10 as printed and corrected.
    pub eq10: Eq10Difference,
    /// Stations without a damper, when there are any.
    pub undamped_stations: Option<UndampedStations>,
    /// The APG course is a stand-in.
    pub apg_standin: ApgStandIn,
    /// Pitch rates on the sine: the wheelbase delay and the rate unit.
    pub pitch_rates: PitchRates,
    /// The assumed seat and Table 12.
    pub seat: SeatAssumed,
    /// The paper's tables against each other.
    pub paper_internal: PaperInternal,
    /// Linear against nonlinear runs.
    pub linear_vs_nonlinear: LinearVsNonlinear,
    /// The strain calibration against Eq. 10, when there is a fourth left station.
    pub strain: Option<StrainVsEq10>,
    /// The paper's vehicle calibrated to Table 4 (the embedded BMP-II only).
    pub table4_calibration: Option<Table4Calibration>,
}

impl Differences {
    /// Compute every difference from a finished study.
    ///
    /// # Errors
    /// [`StudyError`] when a damped modal analysis, Eq. 10 or the Table 4
    /// calibration fails.
    pub fn of(s: &Study) -> Result<Self, StudyError> {
        Ok(Self {
            wheel_rate: WheelRate::of(s.vehicle),
            damper_rates: DamperRate::all(s.vehicle),
            modal_frequencies: ModalFrequencies::of(s),
            static_loads: StaticLoads::of(s),
            acceleration_units: AccelerationUnits::of(s),
            eq10: Eq10Difference::of(s)?,
            undamped_stations: UndampedStations::of(s)?,
            apg_standin: ApgStandIn::of(s),
            pitch_rates: PitchRates::of(s),
            seat: SeatAssumed::of(s),
            paper_internal: PaperInternal::of(),
            linear_vs_nonlinear: LinearVsNonlinear::of(s),
            strain: StrainVsEq10::of(s)?,
            table4_calibration: Table4Calibration::of(s)?,
        })
    }
}

/// Geometric-mean factor between two sets, `exp(mean |ln(a_i / b_i)|)`
/// (1 = equal, 2 = typically a factor of two off either way), over the
/// pairs where both are positive; `None` when there is none.
pub fn gm_factor(pairs: &[(f64, f64)]) -> Option<f64> {
    let logs: Vec<f64> = pairs
        .iter()
        .filter(|(a, b)| *a > 0.0 && *b > 0.0)
        .map(|(a, b)| (a / b).ln().abs())
        .collect();
    if logs.is_empty() {
        None
    } else {
        Some((logs.iter().sum::<f64>() / logs.len() as f64).exp())
    }
}
