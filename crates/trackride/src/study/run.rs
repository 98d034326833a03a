//! One simulated run of the study and its metrics over the analysis window.

use std::time::Instant;

use serde::Serialize;

use crate::metrics::{self, ChannelMetrics, Window};
use crate::sim::{
    self, ChannelKind, NonlinearOptions, Response, RoadInput, RunSettings, Simulator, Solver,
    Tolerances, WheelbaseDelay,
};
use crate::terrain::Course;
use crate::transmissibility::{self, PeakRatio};
use crate::{Model, Vehicle};

use super::StudyError;

/// Simulated time of every run of the paper study, s (as the paper's records).
pub const DURATION_S: f64 = 60.0;

/// Which model a run uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum RunKind {
    /// The linear model with the wheelbase delay (exact discretisation).
    Linear,
    /// The nonlinear model: asymmetric dampers, lift-off, bump stops.
    Nonlinear,
    /// The linear model with every station on one undelayed input (a
    /// diagnostic of what the paper's model may have done).
    Undelayed,
}

impl RunKind {
    /// The kinds simulated over every track, in this order.
    pub const ALL: [RunKind; 3] = [RunKind::Linear, RunKind::Nonlinear, RunKind::Undelayed];

    /// `linear`, `nonlinear` or `undelayed`.
    pub fn name(self) -> &'static str {
        match self {
            RunKind::Linear => "linear",
            RunKind::Nonlinear => "nonlinear",
            RunKind::Undelayed => "undelayed",
        }
    }

    /// The engine settings of a run of this kind: [`DURATION_S`], the
    /// nonlinear solver with every nonlinearity and the default tolerances
    /// for [`RunKind::Nonlinear`], the linear solver otherwise.
    pub fn settings(self, speed_mps: f64, dt_s: f64) -> RunSettings {
        RunSettings {
            speed_mps,
            duration_s: DURATION_S,
            dt_s,
            solver: match self {
                RunKind::Nonlinear => Solver::Nonlinear {
                    method: crate::sim::NonlinearMethod::default(),
                    options: NonlinearOptions::ALL,
                    tolerances: Tolerances::default(),
                },
                RunKind::Linear | RunKind::Undelayed => Solver::Linear,
            },
        }
    }

    /// The road input's wheelbase delay of this kind.
    pub fn delay(self) -> WheelbaseDelay {
        match self {
            RunKind::Undelayed => WheelbaseDelay::Undelayed,
            RunKind::Linear | RunKind::Nonlinear => WheelbaseDelay::Delayed,
        }
    }
}

/// One simulated run and its metrics over the analysis window.
#[derive(Clone, Debug, Serialize)]
pub struct Run {
    /// Which model.
    pub kind: RunKind,
    /// The response.
    pub response: Response,
    /// Analysis window ([`Window::default_for`]: skips the run-in).
    pub window: Window,
    /// Metrics of every channel over the window.
    pub metrics: Vec<ChannelMetrics>,
    /// Wall time of the simulation, s.
    pub elapsed_s: f64,
}

impl Run {
    /// Simulate `kind` over `course` at `speed_mps` with output step `dt_s`
    /// for [`DURATION_S`], recording the channels named in `channels`
    /// (every channel when `None`), and take the metrics over the default
    /// window. `progress` receives the fraction done, 0–1.
    ///
    /// # Errors
    /// [`StudyError::Run`] when the simulation or its metrics fail, or a
    /// channel name is unknown.
    #[allow(clippy::too_many_arguments)]
    pub fn simulate(
        vehicle: &Vehicle,
        model: &Model,
        course: &Course,
        speed_mps: f64,
        dt_s: f64,
        kind: RunKind,
        channels: Option<&[&str]>,
        progress: &mut dyn FnMut(f64),
    ) -> Result<Self, StudyError> {
        let t0 = Instant::now();
        let road = RoadInput::with_delay(vehicle, course, speed_mps, kind.delay());
        let run_error = |source: StudyError| StudyError::Run {
            kind,
            course: course.name.clone(),
            source: Box::new(source),
        };
        let settings = kind.settings(speed_mps, dt_s);
        let response = sim::check_settings(model, &settings)
            .and_then(|()| Simulator::new(vehicle, model, dt_s, settings.solver, channels))
            .and_then(|s| s.run(&road, speed_mps, DURATION_S, progress))
            .map_err(|e| run_error(e.into()))?;
        let window = Window::default_for(&response);
        let metrics =
            metrics::channel_metrics(&response, window).map_err(|e| run_error(e.into()))?;
        Ok(Self {
            kind,
            response,
            window,
            metrics,
            elapsed_s: t0.elapsed().as_secs_f64(),
        })
    }

    /// Metrics of a channel.
    pub fn m(&self, name: &str) -> Option<&ChannelMetrics> {
        self.metrics.iter().find(|c| c.name == name)
    }

    /// Peak-to-peak over the window, channel units.
    pub fn pp(&self, name: &str) -> Option<f64> {
        self.m(name).map(|c| c.stats.peak_to_peak)
    }

    /// RMS over the window, channel units.
    pub fn rms(&self, name: &str) -> Option<f64> {
        self.m(name).map(|c| c.stats.rms)
    }

    /// Largest value over the window, channel units.
    pub fn max(&self, name: &str) -> Option<f64> {
        self.m(name).map(|c| c.stats.max)
    }

    /// The paper's peak-to-peak transmissibility `output / input` over the
    /// window (Tables 11–12), or `None` when a channel is missing or the
    /// input is still.
    pub fn ratio(&self, output: &str, input: &str) -> Option<PeakRatio> {
        let (i0, i1) = self.indices();
        transmissibility::peak_to_peak_ratio(&self.response, output, input, i0, i1).ok()
    }

    /// Sample index range `[i0, i1)` of the window.
    pub fn indices(&self) -> (usize, usize) {
        self.window.indices(&self.response.time_s)
    }

    /// Share of the window's samples, 0–1, in which at least one wheel has
    /// no ground contact (a `lift_off_*` state channel above 0.5); 0 when
    /// the run records no lift-off channel or the window is empty.
    pub fn lift_off_share(&self) -> f64 {
        let (i0, i1) = self.indices();
        let chans: Vec<&[f64]> = self
            .response
            .channels
            .iter()
            .filter(|c| c.name.starts_with("lift_off_") && c.kind == ChannelKind::State)
            .map(|c| &c.data[..])
            .collect();
        if i1 <= i0 || chans.is_empty() {
            return 0.0;
        }
        let mut n = 0usize;
        for k in i0..i1 {
            if chans.iter().any(|c| c[k] > 0.5) {
                n += 1;
            }
        }
        n as f64 / (i1 - i0) as f64
    }
}
