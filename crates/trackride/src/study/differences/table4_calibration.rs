//! The paper reconciled: the BMP-II calibrated to Table 4's frequencies.
//!
//! Table 4 does not follow from Tables 2–3 ([`super::ModalFrequencies`]).
//! Which parameter values would give it? Five physically motivated
//! parameters are fitted to all sixteen Table 4 rows (each row's motion
//! tracked by shape, [`crate::study::calibrate`]) twice:
//!
//! - within **plausible** bounds ([`PLAUSIBLE`]): the torsion-bar wheel rate
//!   between 2/3 of the stated value and 1.5 times the Eq. 2 value, a track
//!   pad of 50 kN/m to 2 MN/m, hull inertias within ±50 % of Table 2 (a
//!   uniform 6.5 × 3 × 2 m box of the hull mass gives I_p ≈ 39,000 and
//!   I_r ≈ 11,100 kg·m²), road-wheel masses from a quarter of Table 2's to
//!   1.5 times;
//! - within **wide** bounds ([`WIDE`]): what it would take, plausible or
//!   not.
//!
//! Computed only for the paper's own vehicle (the embedded BMP-II): Table 4
//! belongs to it.

use serde::Serialize;

use crate::model::Model;
use crate::paper;
use crate::study::StudyError;
use crate::study::calibrate::{self, Calibration, Problem, Target, targets::ModeTarget};
use crate::study::design::parameters::{Domain, Parameter};
use crate::vehicle::{Vehicle, VehicleDocument};

use super::super::paper_study::Study;

/// A free parameter of the reconciliation: path, domain and why.
type Free = (&'static str, Domain, &'static str);

/// The plausible bounds.
pub const PLAUSIBLE: [Free; 5] = [
    (
        "suspensions.*.spring.wheel_rate_n_per_m",
        Domain::Range {
            lo: 50_000.0,
            hi: 160_000.0,
        },
        "2/3 of the stated 75,530 N/m to 1.5 × Eq. 2's 104,600 N/m",
    ),
    (
        "ground.stiffness_n_per_m",
        Domain::Range {
            lo: 50_000.0,
            hi: 2.0e6,
        },
        "rubber track pad under a road wheel",
    ),
    (
        "hull.pitch_inertia_kg_m2",
        Domain::Scale { lo: 0.5, hi: 1.5 },
        "±50 % of Table 2",
    ),
    (
        "hull.roll_inertia_kg_m2",
        Domain::Scale { lo: 0.5, hi: 1.5 },
        "±50 % of Table 2",
    ),
    (
        "stations.*.wheel_mass_kg",
        Domain::Scale { lo: 0.25, hi: 1.5 },
        "a quarter of Table 2's (a bare road wheel) to 1.5 ×",
    ),
];

/// The wide bounds.
pub const WIDE: [Free; 5] = [
    (
        "suspensions.*.spring.wheel_rate_n_per_m",
        Domain::Range {
            lo: 10_000.0,
            hi: 2.0e6,
        },
        "wide",
    ),
    (
        "ground.stiffness_n_per_m",
        Domain::Range {
            lo: 10_000.0,
            hi: 2.0e7,
        },
        "wide",
    ),
    (
        "hull.pitch_inertia_kg_m2",
        Domain::Scale { lo: 0.05, hi: 20.0 },
        "wide",
    ),
    (
        "hull.roll_inertia_kg_m2",
        Domain::Scale { lo: 0.05, hi: 20.0 },
        "wide",
    ),
    (
        "stations.*.wheel_mass_kg",
        Domain::Scale { lo: 0.01, hi: 5.0 },
        "wide",
    ),
];

/// One fit of the reconciliation.
#[derive(Clone, Debug, Serialize)]
pub struct Table4Fit {
    /// Why each parameter's bounds are what they are (parameter order).
    pub bounds_reason: Vec<&'static str>,
    /// The calibration.
    pub calibration: Calibration,
    /// The Table 4 row left furthest off after the fit, and its relative
    /// error `(fitted − paper) / paper`.
    pub worst: (String, f64),
    /// RMS of the rows' relative errors after the fit.
    pub rms_error: f64,
}

/// The BMP-II calibrated to Table 4.
#[derive(Clone, Debug, Serialize)]
pub struct Table4Calibration {
    /// Within plausible bounds.
    pub plausible: Table4Fit,
    /// Within wide bounds.
    pub wide: Table4Fit,
}

/// The sixteen Table 4 rows as mode targets of `model`.
fn table4_targets(model: &Model) -> Vec<Target> {
    paper::TABLE4_NATURAL_FREQUENCIES
        .iter()
        .filter_map(|(_, target, hz)| {
            target.dof(model.n_stations()).map(|dof| {
                Target::Mode(ModeTarget {
                    mode: dof.motion_name(&model.station_names),
                    dof,
                    frequency_hz: *hz,
                    damping_ratio: None,
                    weight: 1.0,
                })
            })
        })
        .collect()
}

/// One fit with the parameters `free`.
fn fit(doc: &VehicleDocument, targets: &[Target], free: &[Free]) -> Result<Table4Fit, StudyError> {
    let parameters: Vec<Parameter> = free
        .iter()
        .map(|(path, domain, _)| {
            Parameter::resolve(doc, path, domain.clone()).expect("the BMP-II has these fields")
        })
        .collect();
    let problem = Problem {
        document: doc,
        parameters: &parameters,
        targets,
        max_iterations: 100,
        provenance: format!(
            "calibrated to the paper's Table 4: {}",
            calibrate::describe_targets(targets)
        ),
    };
    let calibration = calibrate::fit(&problem).map_err(|e| StudyError::Calibration(Box::new(e)))?;
    let errors: Vec<(String, f64)> = calibration
        .targets
        .iter()
        .map(|t| (t.name.clone(), (t.fitted - t.target) / t.target))
        .collect();
    let worst = errors
        .iter()
        .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))
        .cloned()
        .unwrap_or_default();
    let rms_error =
        (errors.iter().map(|e| e.1 * e.1).sum::<f64>() / errors.len().max(1) as f64).sqrt();
    Ok(Table4Fit {
        bounds_reason: free.iter().map(|f| f.2).collect(),
        calibration,
        worst,
        rms_error,
    })
}

impl Table4Calibration {
    /// Both fits, for the embedded BMP-II only (`None` for another vehicle).
    ///
    /// # Errors
    /// [`StudyError::Calibration`] when a fit fails.
    pub fn of(s: &Study) -> Result<Option<Self>, StudyError> {
        if *s.vehicle != Vehicle::bmp2() {
            return Ok(None);
        }
        let doc = VehicleDocument::bmp2();
        let targets = table4_targets(&s.model);
        Ok(Some(Self {
            plausible: fit(&doc, &targets, &PLAUSIBLE)?,
            wide: fit(&doc, &targets, &WIDE)?,
        }))
    }
}
