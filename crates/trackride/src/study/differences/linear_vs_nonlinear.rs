//! The paper's model is linear; the tracks drive the vehicle beyond it:
//! wheel lift-off and the hull CG, linear against nonlinear.

use serde::Serialize;

use crate::paper;

use super::super::paper_study::Study;
use super::super::run::RunKind;

/// One track, linear against nonlinear.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TrackLiftOff {
    /// Course name.
    pub course: String,
    /// [`super::super::Run::lift_off_share`] of the nonlinear run.
    pub lift_off_share_nonlinear: f64,
    /// The same of the linear run (the linear model pulls the wheel down).
    pub lift_off_share_linear: f64,
    /// Hull CG peak-to-peak, linear, m/s².
    pub hull_cg_pp_linear: f64,
    /// Hull CG peak-to-peak, nonlinear, m/s².
    pub hull_cg_pp_nonlinear: f64,
}

/// Linear against nonlinear.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LinearVsNonlinear {
    /// Every track with both hull CG channels.
    pub tracks: Vec<TrackLiftOff>,
    /// Compression ÷ rebound of every row of Table 1.
    pub table1_compression_over_rebound: Vec<f64>,
}

impl LinearVsNonlinear {
    /// From the linear and nonlinear runs.
    pub fn of(s: &Study) -> Self {
        let tracks = s
            .tracks
            .iter()
            .filter_map(|t| {
                let lin = t.run(RunKind::Linear);
                let nl = t.run(RunKind::Nonlinear);
                Some(TrackLiftOff {
                    course: t.course.name.clone(),
                    lift_off_share_nonlinear: nl.lift_off_share(),
                    lift_off_share_linear: lin.lift_off_share(),
                    hull_cg_pp_linear: lin.pp("accel_hull_cg")?,
                    hull_cg_pp_nonlinear: nl.pp("accel_hull_cg")?,
                })
            })
            .collect();
        Self {
            tracks,
            table1_compression_over_rebound: paper::TABLE1_DAMPER_RATES_N_S_PER_M
                .iter()
                .map(|(_, c, t)| c / t)
                .collect(),
        }
    }
}
