//! Static loads against the weighbridge Table 6: the sum for one side
//! against half the weight, and where Table 6 puts the centre of the load.

use serde::Serialize;

use crate::paper;
use crate::vehicle::Side;

use super::super::paper_study::Study;

/// Where Table 6's loads put their centre, placed at the left stations' x.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LoadLayout {
    /// The model's lightest and heaviest left station load, N.
    pub model_n: [f64; 2],
    /// Table 6's lightest and heaviest load, N.
    pub paper_n: [f64; 2],
    /// Centre of Table 6's loads `Σ x_i F_i / Σ F_i`, m (positive ahead of the CG).
    pub paper_load_centre_x_m: f64,
}

/// Static loads against Table 6.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct StaticLoads {
    /// Σ of Table 6 (one side), N.
    pub paper_one_side_n: f64,
    /// Half the weight of the parameters given, N.
    pub half_weight_n: f64,
    /// Σ of the model's left-side wheel loads, N.
    pub model_left_n: f64,
    /// The layout, when the left side has as many stations as Table 6.
    pub layout: Option<LoadLayout>,
}

impl StaticLoads {
    /// From the study's static solution.
    pub fn of(s: &Study) -> Self {
        let v = s.vehicle;
        let sol = &s.statics;
        let paper_side: f64 = paper::TABLE6_STATIC_WHEEL_LOADS_N.iter().sum();
        let left: Vec<(f64, f64)> = v
            .stations
            .iter()
            .zip(&sol.stations)
            .filter(|(st, _)| st.side == Side::Left)
            .map(|(st, x)| (st.x_m.value, x.wheel_load_n))
            .collect();
        let layout = (left.len() == paper::TABLE6_STATIC_WHEEL_LOADS_N.len()).then(|| {
            let moment: f64 = left
                .iter()
                .zip(&paper::TABLE6_STATIC_WHEEL_LOADS_N)
                .map(|((x, _), f)| x * f)
                .sum();
            let table = &paper::TABLE6_STATIC_WHEEL_LOADS_N;
            LoadLayout {
                model_n: [
                    left.iter().map(|x| x.1).fold(f64::INFINITY, f64::min),
                    left.iter().map(|x| x.1).fold(f64::NEG_INFINITY, f64::max),
                ],
                paper_n: [
                    table.iter().copied().fold(f64::INFINITY, f64::min),
                    table.iter().copied().fold(f64::NEG_INFINITY, f64::max),
                ],
                paper_load_centre_x_m: moment / paper_side,
            }
        });
        Self {
            paper_one_side_n: paper_side,
            half_weight_n: 0.5 * sol.total_weight_n,
            model_left_n: left.iter().map(|x| x.1).sum(),
            layout,
        }
    }
}
