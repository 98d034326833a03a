//! The paper's study, computed once: static and modal analyses, the runs
//! over both tracks (linear, nonlinear and the undelayed-input diagnostic),
//! and the frequency responses.

use std::time::Instant;

use serde::Serialize;

use crate::modal::{self, DampedMode, UndampedMode};
use crate::statics::{self, StaticSolution};
use crate::terrain::Course;
use crate::{Model, Vehicle, units};

use super::StudyError;
use super::frf::{self, FrfCurve};
use super::run::{Run, RunKind};
use super::steps::Steps;
use super::tracks::{Excitation, TrackKey, TrackStudy};

/// A stage of [`Study::compute`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Stage {
    /// Static equilibrium, undamped and damped modes.
    Analyses,
    /// The runs over both tracks, one thread each.
    Runs,
    /// The frequency responses.
    FrequencyResponses,
}

impl Stage {
    /// What the stage does, as its wall time is labelled.
    pub fn label(self) -> &'static str {
        match self {
            Stage::Analyses => "static and modal analyses",
            Stage::Runs => "six 60 s runs (one thread each)",
            Stage::FrequencyResponses => "frequency responses",
        }
    }
}

/// How far [`Study::compute`] has come.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Progress {
    /// A stage starts.
    Stage(Stage),
    /// Run `index` (of `2 × RunKind::ALL.len()`, tracks in the order of
    /// [`TrackKey::ALL`], kinds in the order of [`RunKind::ALL`]) has done
    /// `fraction` (0–1) of its simulated time.
    Run {
        /// Which run.
        index: usize,
        /// Fraction done, 0–1.
        fraction: f64,
    },
}

/// The wall time of one stage.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Timing {
    /// [`Stage::label`].
    pub stage: &'static str,
    /// Wall time, s.
    pub seconds: f64,
}

/// The whole paper study of one vehicle at one speed.
#[derive(Clone, Debug, Serialize)]
pub struct Study<'v> {
    /// Vehicle (not serialised: it is the input).
    #[serde(skip)]
    pub vehicle: &'v Vehicle,
    /// Assembled model (not serialised: `trackride matrices` writes it).
    #[serde(skip)]
    pub model: Model,
    /// Static equilibrium.
    pub statics: StaticSolution,
    /// Undamped modes.
    pub undamped: Vec<UndampedMode>,
    /// Damped modes.
    pub damped: Vec<DampedMode>,
    /// Speed, km/h.
    pub speed_kmh: f64,
    /// Speed, m/s.
    pub speed_mps: f64,
    /// Output steps of the simulations.
    pub steps: Steps,
    /// Both tracks, in the order of [`TrackKey::ALL`].
    pub tracks: Vec<TrackStudy>,
    /// Frequency responses.
    pub frf: Vec<FrfCurve>,
    /// Wall time of each stage.
    pub timings: Vec<Timing>,
}

impl<'v> Study<'v> {
    /// Compute everything: the static equilibrium and modes of the model,
    /// a run of every [`RunKind`] over both embedded courses of
    /// [`TrackKey::ALL`] at `speed_kmh` (one thread per run, results in a
    /// fixed order, so the numbers do not depend on scheduling) with the
    /// output step `steps.tracks_s`, and the frequency responses
    /// ([`frf::frequency_responses`], the courses' excitation frequencies
    /// added to the grid). `progress` is called from the run threads.
    ///
    /// # Errors
    /// [`StudyError::Speed`] for a speed that is not positive; otherwise
    /// when an analysis fails (no static equilibrium, a failed run, a
    /// singular frequency response).
    pub fn compute(
        vehicle: &'v Vehicle,
        speed_kmh: f64,
        steps: Steps,
        progress: &(dyn Fn(Progress) + Sync),
    ) -> Result<Self, StudyError> {
        let speed_mps = units::kmh_to_mps(speed_kmh);
        if !(speed_mps.is_finite() && speed_mps > 0.0) {
            return Err(StudyError::Speed { speed_kmh });
        }
        let mut timings = Vec::new();
        let t0 = Instant::now();
        progress(Progress::Stage(Stage::Analyses));
        let model = Model::from_vehicle(vehicle);
        let statics = statics::solve(vehicle, &model)?;
        let undamped = modal::undamped(&model)?;
        let damped = modal::damped(&model)?;
        timings.push(Timing {
            stage: Stage::Analyses.label(),
            seconds: t0.elapsed().as_secs_f64(),
        });

        let t0 = Instant::now();
        progress(Progress::Stage(Stage::Runs));
        let tracks = run_tracks(vehicle, &model, speed_mps, steps.tracks_s, progress)?;
        timings.push(Timing {
            stage: Stage::Runs.label(),
            seconds: t0.elapsed().as_secs_f64(),
        });

        let t0 = Instant::now();
        progress(Progress::Stage(Stage::FrequencyResponses));
        let exc: Vec<f64> = tracks
            .iter()
            .filter_map(|t| t.excitation.map(|e| e.frequency_hz))
            .collect();
        let frf = frf::frequency_responses(vehicle, &model, speed_mps, &exc)?;
        timings.push(Timing {
            stage: Stage::FrequencyResponses.label(),
            seconds: t0.elapsed().as_secs_f64(),
        });
        Ok(Self {
            vehicle,
            model,
            statics,
            undamped,
            damped,
            speed_kmh,
            speed_mps,
            steps,
            tracks,
            frf,
            timings,
        })
    }

    /// A track's study.
    pub fn track(&self, key: TrackKey) -> &TrackStudy {
        self.tracks
            .iter()
            .find(|t| t.key == key)
            .expect("both tracks are studied")
    }
}

/// Every [`RunKind`] over both tracks, one thread per run.
fn run_tracks(
    vehicle: &Vehicle,
    model: &Model,
    speed_mps: f64,
    dt_s: f64,
    progress: &(dyn Fn(Progress) + Sync),
) -> Result<Vec<TrackStudy>, StudyError> {
    let courses: Vec<(TrackKey, Course)> = TrackKey::ALL
        .iter()
        .map(|k| {
            Course::builtin(k.course_name())
                .map(|c| (*k, c))
                .ok_or(StudyError::MissingCourse(k.course_name()))
        })
        .collect::<Result<_, _>>()?;
    // Only the channels the study reads (2 a station, not 7).
    let names = super::budget::recorded_channels(vehicle);
    let names: Vec<&str> = names.iter().map(String::as_str).collect();
    let names = &names[..];
    // The runs are independent: one thread each, results in a fixed order.
    let results: Vec<Result<Run, StudyError>> = std::thread::scope(|scope| {
        let mut handles = Vec::new();
        for (_, course) in &courses {
            for kind in RunKind::ALL {
                let index = handles.len();
                handles.push(scope.spawn(move || {
                    let mut cb = |fraction: f64| progress(Progress::Run { index, fraction });
                    Run::simulate(
                        vehicle,
                        model,
                        course,
                        speed_mps,
                        dt_s,
                        kind,
                        Some(names),
                        &mut cb,
                    )
                }));
            }
        }
        handles
            .into_iter()
            .map(|h| h.join().unwrap_or(Err(StudyError::Panicked)))
            .collect()
    });
    let mut results = results.into_iter();
    let mut tracks = Vec::new();
    for (key, course) in courses {
        let mut runs = Vec::new();
        for _ in RunKind::ALL {
            runs.push(results.next().expect("one result per run")?);
        }
        let excitation = Excitation::of(&course, speed_mps);
        tracks.push(TrackStudy {
            key,
            course,
            runs,
            excitation,
        });
    }
    Ok(tracks)
}
