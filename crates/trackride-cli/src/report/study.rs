//! Everything the report shows, computed once: static and modal analyses,
//! the runs over both tracks (linear, nonlinear and the undelayed-input
//! diagnostic), and the frequency responses.

use std::time::Instant;

use anyhow::{Context, Result, anyhow};
use trackride::complex::Complex;
use trackride::metrics::{self, ChannelMetrics, Window};
use trackride::modal::{self, DampedMode, UndampedMode};
use trackride::paper;
use trackride::sim::{
    self, NonlinearOptions, Response, RoadInput, RunSettings, Solver, Tolerances, WheelbaseDelay,
};
use trackride::statics::{self, StaticSolution};
use trackride::terrain::{Course, Surface};
use trackride::transmissibility::{self, FrfInput, LinearOutput, PeakRatio};
use trackride::vehicle::Side;
use trackride::{Model, Vehicle, units};

use super::Progress;
use super::plots::Source;

/// Simulated time of every run, s (as the paper's records).
pub const DURATION_S: f64 = 60.0;
/// Output step of the runs over the tracks, s, when the vehicle's highest
/// mode allows it (see [`Steps`]).
pub const DT_S: f64 = 1e-3;

/// The output steps of the report's simulations.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Steps {
    /// Runs over the tracks, s.
    pub tracks_s: f64,
    /// Runs of the ride-limit curve, s.
    pub ride_limit_s: f64,
}

impl Steps {
    /// `--dt` for every simulation when given (checked against the highest
    /// mode and the absorbed-power filter), else [`DT_S`] and the ride-limit
    /// default, each made finer when the highest mode needs it.
    ///
    /// # Errors
    /// [`crate::commands::UsageError`] naming `--dt` when it is refused.
    pub fn choose(model: &Model, dt_s: Option<f64>) -> Result<Self> {
        let limit = modal::StepLimit::of(model)?;
        Ok(match dt_s {
            Some(dt) => {
                crate::commands::ride_limit::check_dt(dt, &limit)?;
                Self {
                    tracks_s: dt,
                    ride_limit_s: dt,
                }
            }
            None => Self {
                tracks_s: limit.step(DT_S),
                ride_limit_s: limit.step(trackride::mobility::ride_limit::DEFAULT_DT_S),
            },
        })
    }
}

/// One simulated run and its metrics over the analysis window.
pub struct Run {
    /// Which model (linear, nonlinear, undelayed diagnostic).
    pub source: Source,
    /// The response.
    pub response: Response,
    /// Analysis window (skips the run-in).
    pub window: Window,
    /// Metrics of every channel over the window.
    pub metrics: Vec<ChannelMetrics>,
    /// Wall time of the simulation, s.
    pub elapsed_s: f64,
}

impl Run {
    /// Metrics of a channel.
    pub fn m(&self, name: &str) -> Option<&ChannelMetrics> {
        self.metrics.iter().find(|c| c.name == name)
    }

    /// Peak-to-peak over the window.
    pub fn pp(&self, name: &str) -> Option<f64> {
        self.m(name).map(|c| c.stats.peak_to_peak)
    }

    /// RMS over the window.
    pub fn rms(&self, name: &str) -> Option<f64> {
        self.m(name).map(|c| c.stats.rms)
    }

    /// Largest value over the window.
    pub fn max(&self, name: &str) -> Option<f64> {
        self.m(name).map(|c| c.stats.max)
    }

    /// The paper's peak-to-peak transmissibility `output / input` over the window.
    pub fn ratio(&self, output: &str, input: &str) -> Option<PeakRatio> {
        let (i0, i1) = self.window.indices(&self.response.time_s);
        transmissibility::peak_to_peak_ratio(&self.response, output, input, i0, i1).ok()
    }

    /// Sample index range of the window.
    pub fn indices(&self) -> (usize, usize) {
        self.window.indices(&self.response.time_s)
    }
}

/// Which of the paper's tracks a course stands for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TrackKey {
    /// `sine-7m`: Tables 7, 8 and the sinusoidal rows of 11, 12.
    Sine,
    /// `apg-bumps`: Tables 9, 10 and the APG rows of 11, 12.
    Apg,
}

impl TrackKey {
    /// Embedded course name.
    pub fn course_name(self) -> &'static str {
        match self {
            TrackKey::Sine => "sine-7m",
            TrackKey::Apg => "apg-bumps",
        }
    }

    /// Short id for anchors and file names.
    pub fn id(self) -> &'static str {
        match self {
            TrackKey::Sine => "sine",
            TrackKey::Apg => "apg",
        }
    }

    /// The paper's name of the track.
    pub fn paper_name(self) -> &'static str {
        match self {
            TrackKey::Sine => "sinusoidal track",
            TrackKey::Apg => "APG track",
        }
    }

    /// The paper's track in its transmissibility tables.
    pub fn paper_track(self) -> paper::Track {
        match self {
            TrackKey::Sine => paper::Track::Sinusoidal,
            TrackKey::Apg => paper::Track::Apg,
        }
    }

    /// The paper's acceleration table (7 or 9) and its number.
    pub fn acceleration_table(self) -> (u8, &'static [paper::AccelerationRow]) {
        match self {
            TrackKey::Sine => (7, &paper::TABLE7_SINE_ACCELERATIONS),
            TrackKey::Apg => (9, &paper::TABLE9_APG_ACCELERATIONS),
        }
    }

    /// The paper's rate table (8 or 10) and its number.
    pub fn rate_table(self) -> (u8, &'static [paper::RateRow]) {
        match self {
            TrackKey::Sine => (8, &paper::TABLE8_SINE_RATES),
            TrackKey::Apg => (10, &paper::TABLE10_APG_RATES),
        }
    }
}

/// A course and the runs over it.
pub struct TrackStudy {
    /// Which paper track.
    pub key: TrackKey,
    /// The course.
    pub course: Course,
    /// Linear, nonlinear and undelayed runs, in that order.
    pub runs: Vec<Run>,
    /// Excitation frequency and how it was found.
    pub excitation: Option<(f64, String)>,
}

impl TrackStudy {
    /// The run of a source.
    pub fn run(&self, s: Source) -> &Run {
        self.runs
            .iter()
            .find(|r| r.source == s)
            .expect("every source was run")
    }
}

/// One frequency-response curve with and without the wheelbase delay.
pub struct FrfCurve {
    /// Id (plot and table).
    pub id: &'static str,
    /// What it is.
    pub title: String,
    /// y-axis label.
    pub y_label: String,
    /// |H| with the wheelbase delays (in-phase tracks): (f Hz, |H|).
    pub delayed: Vec<(f64, f64)>,
    /// |H| with every station on one undelayed input.
    pub undelayed: Vec<(f64, f64)>,
    /// Which paper table compares (11 or 12), if any.
    pub paper_table: Option<u8>,
}

impl FrfCurve {
    /// |H| (delayed, undelayed) at the grid point nearest `f_hz`.
    pub fn at(&self, f_hz: f64) -> (f64, f64) {
        let mut best = 0;
        for (k, p) in self.delayed.iter().enumerate() {
            if (p.0 - f_hz).abs() < (self.delayed[best].0 - f_hz).abs() {
                best = k;
            }
        }
        (self.delayed[best].1, self.undelayed[best].1)
    }

    /// Peak of the delayed curve: (f, |H|).
    pub fn peak(&self) -> (f64, f64) {
        self.delayed.iter().copied().fold(
            (0.0, f64::NEG_INFINITY),
            |b, p| if p.1 > b.1 { p } else { b },
        )
    }
}

/// The whole study.
pub struct Study<'v> {
    /// Vehicle.
    pub vehicle: &'v Vehicle,
    /// Assembled model.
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
    /// Both tracks.
    pub tracks: Vec<TrackStudy>,
    /// Frequency responses.
    pub frf: Vec<FrfCurve>,
    /// Wall time of each stage, s.
    pub timings: Vec<(String, f64)>,
}

/// The hull-point channel of the k-th left station (1-based), where the
/// paper's "wheel station k" accelerometer sat.
pub fn station_channel(v: &Vehicle, k: usize) -> Option<String> {
    v.side_stations(Side::Left)
        .nth(k.checked_sub(1)?)
        .map(|s| format!("accel_hull_{}", s.name))
}

/// The channel of a row of Tables 7 and 9.
pub fn location_channel(v: &Vehicle, loc: paper::Location) -> Option<String> {
    match loc {
        paper::Location::WheelStation(k) => station_channel(v, k),
        paper::Location::DriverSeat => Some("accel_seat".into()),
        paper::Location::HullCg => Some("accel_hull_cg".into()),
    }
}

/// Excitation frequency of a course at a speed: v/λ for a sine, v over the
/// mean distance between bump starts for a bump course.
pub fn excitation(course: &Course, speed_mps: f64) -> Option<(f64, String)> {
    match &course.surface {
        Surface::Sine(s) => Some((
            speed_mps / s.wavelength_m,
            format!("v/λ = {:.3} m/s / {} m", speed_mps, s.wavelength_m),
        )),
        Surface::Bumps(list) => {
            let b = list.bumps();
            if b.len() < 2 {
                return None;
            }
            let span = b[b.len() - 1].position_m - b[0].position_m;
            let mean = span / (b.len() - 1) as f64;
            Some((
                speed_mps / mean,
                format!(
                    "v over the mean bump spacing {:.2} m ({} bumps)",
                    mean,
                    b.len()
                ),
            ))
        }
        Surface::Tabulated(_) => None,
    }
}

fn settings(speed_mps: f64, dt_s: f64, source: Source) -> RunSettings {
    RunSettings {
        speed_mps,
        duration_s: DURATION_S,
        dt_s,
        solver: match source {
            Source::Nonlinear => Solver::Nonlinear {
                options: NonlinearOptions::ALL,
                tolerances: Tolerances::default(),
            },
            _ => Solver::Linear,
        },
    }
}

fn one_run(
    vehicle: &Vehicle,
    model: &Model,
    course: &Course,
    speed_mps: f64,
    dt_s: f64,
    source: Source,
    progress: &mut dyn FnMut(f64),
) -> Result<Run> {
    let t0 = Instant::now();
    let delay = if source == Source::Undelayed {
        WheelbaseDelay::Undelayed
    } else {
        WheelbaseDelay::Delayed
    };
    let road = RoadInput::with_delay(vehicle, course, speed_mps, delay);
    let response = sim::simulate_on(
        vehicle,
        model,
        &road,
        &settings(speed_mps, dt_s, source),
        progress,
    )
    .with_context(|| format!("{} over {}", source.label(), course.name))?;
    let window = Window::default_for(&response);
    let metrics = metrics::channel_metrics(&response, window)
        .with_context(|| format!("metrics of {} over {}", source.label(), course.name))?;
    Ok(Run {
        source,
        response,
        window,
        metrics,
        elapsed_s: t0.elapsed().as_secs_f64(),
    })
}

/// The sources simulated over every track.
pub const RUN_SOURCES: [Source; 3] = [Source::Linear, Source::Nonlinear, Source::Undelayed];

impl<'v> Study<'v> {
    /// Compute everything.
    ///
    /// # Errors
    /// When an analysis fails (no static equilibrium, a singular system, a
    /// speed that is not positive).
    pub fn compute(
        vehicle: &'v Vehicle,
        speed_kmh: f64,
        steps: Steps,
        progress: &Progress,
    ) -> Result<Self> {
        let speed_mps = units::kmh_to_mps(speed_kmh);
        if !(speed_mps.is_finite() && speed_mps > 0.0) {
            usage_bail!("--speed-kmh {speed_kmh}: must be positive");
        }
        let mut timings = Vec::new();
        let t0 = Instant::now();
        progress.stage("static and modal analyses");
        let model = Model::from_vehicle(vehicle);
        let statics = statics::solve(vehicle, &model)?;
        let undamped = modal::undamped(&model)?;
        let damped = modal::damped(&model)?;
        timings.push((
            "static and modal analyses".into(),
            t0.elapsed().as_secs_f64(),
        ));
        progress.inc(10);

        let t0 = Instant::now();
        progress.stage("simulating both tracks (linear, nonlinear, undelayed)");
        let courses: Vec<(TrackKey, Course)> = [TrackKey::Sine, TrackKey::Apg]
            .iter()
            .map(|k| {
                Course::builtin(k.course_name())
                    .map(|c| (*k, c))
                    .ok_or_else(|| anyhow!("embedded course {} is missing", k.course_name()))
            })
            .collect::<Result<_>>()?;
        // The runs are independent: one thread each, results in a fixed order.
        let results: Vec<Result<Run>> = std::thread::scope(|scope| {
            let mut handles = Vec::new();
            for (_, course) in &courses {
                for source in RUN_SOURCES {
                    let model = &model;
                    let mut cb = progress.sim_callback();
                    handles.push(scope.spawn(move || {
                        one_run(
                            vehicle,
                            model,
                            course,
                            speed_mps,
                            steps.tracks_s,
                            source,
                            &mut cb,
                        )
                    }));
                }
            }
            handles
                .into_iter()
                .map(|h| {
                    h.join()
                        .unwrap_or_else(|_| Err(anyhow!("a simulation thread panicked")))
                })
                .collect()
        });
        let mut results = results.into_iter();
        let mut tracks = Vec::new();
        for (key, course) in courses {
            let mut runs = Vec::new();
            for _ in RUN_SOURCES {
                runs.push(results.next().expect("one result per run")?);
            }
            let excitation = excitation(&course, speed_mps);
            tracks.push(TrackStudy {
                key,
                course,
                runs,
                excitation,
            });
        }
        timings.push((
            "six 60 s runs (one thread each)".into(),
            t0.elapsed().as_secs_f64(),
        ));

        let t0 = Instant::now();
        progress.stage("frequency responses");
        let exc: Vec<f64> = tracks
            .iter()
            .filter_map(|t| t.excitation.as_ref().map(|e| e.0))
            .collect();
        let frf = frequency_responses(vehicle, &model, speed_mps, &exc)?;
        timings.push(("frequency responses".into(), t0.elapsed().as_secs_f64()));
        progress.inc(20);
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

/// Complex responses of several outputs at one frequency, for the delayed
/// road input and for every station on one undelayed input (the sum of the
/// single-station responses).
fn frequency_responses(
    v: &Vehicle,
    model: &Model,
    speed_mps: f64,
    extra_hz: &[f64],
) -> Result<Vec<FrfCurve>> {
    let mut freqs = transmissibility::log_frequencies(0.1, 30.0, 400)?;
    for &f in extra_hz {
        if f > 0.1 && f < 30.0 {
            freqs.push(f);
        }
    }
    freqs.sort_by(f64::total_cmp);
    let names = match station_channel(v, 1) {
        Some(l1) => vec!["accel_hull_cg".to_string(), "accel_seat".into(), l1],
        None => vec!["accel_hull_cg".to_string(), "accel_seat".into()],
    };
    let outputs: Vec<LinearOutput> = names
        .iter()
        .map(|n| LinearOutput::by_name(v, model, n))
        .collect::<Result<_, _>>()?;
    let road = FrfInput::Road {
        speed_mps,
        right_phase_rad: 0.0,
    };
    // The road, then every station alone: h[input][output][frequency], one
    // factorisation per frequency for all of them.
    let inputs: Vec<FrfInput> = std::iter::once(road)
        .chain((0..v.stations.len()).map(FrfInput::Station))
        .collect();
    let output_refs: Vec<&LinearOutput> = outputs.iter().collect();
    let h = transmissibility::frequency_responses(v, model, &output_refs, &inputs, &freqs)?;
    // h[output][frequency]
    let mut delayed: Vec<Vec<Complex>> = Vec::new();
    let mut undelayed: Vec<Vec<Complex>> = Vec::new();
    for k in 0..outputs.len() {
        delayed.push(h[0][k].iter().map(|p| p.h).collect());
        let mut sum = vec![Complex { re: 0.0, im: 0.0 }; freqs.len()];
        for per_station in &h[1..] {
            for (acc, q) in sum.iter_mut().zip(&per_station[k]) {
                *acc += q.h;
            }
        }
        undelayed.push(sum);
    }
    let w2 = |f: f64| (std::f64::consts::TAU * f).powi(2);
    let ratio = |a: Complex, b: Complex| a.abs() / b.abs();
    let curve = |k: usize, h: &[Vec<Complex>]| -> Vec<(f64, f64)> {
        freqs
            .iter()
            .zip(&h[k])
            .map(|(&f, z)| (f, z.abs() / w2(f)))
            .collect()
    };
    let quotient = |a: usize, b: usize, h: &[Vec<Complex>]| -> Vec<(f64, f64)> {
        freqs
            .iter()
            .enumerate()
            .map(|(i, &f)| (f, ratio(h[a][i], h[b][i])))
            .collect()
    };
    let mut out = vec![
        FrfCurve {
            id: "frf_road_to_hull_cg",
            title: "Road → hull CG: vertical acceleration transmissibility".into(),
            y_label: "|a_hull CG| / |a_road| [-]".into(),
            delayed: curve(0, &delayed),
            undelayed: curve(0, &undelayed),
            paper_table: None,
        },
        FrfCurve {
            id: "frf_hull_cg_to_seat",
            title: "Hull CG → driver seat: acceleration ratio".into(),
            y_label: "|a_seat| / |a_hull CG| [-]".into(),
            delayed: quotient(1, 0, &delayed),
            undelayed: quotient(1, 0, &undelayed),
            paper_table: Some(12),
        },
        FrfCurve {
            id: "frf_road_to_seat",
            title: "Road → driver seat: vertical acceleration transmissibility".into(),
            y_label: "|a_seat| / |a_road| [-]".into(),
            delayed: curve(1, &delayed),
            undelayed: curve(1, &undelayed),
            paper_table: None,
        },
    ];
    if outputs.len() == 3 {
        out.push(FrfCurve {
            id: "frf_station1_to_hull_cg",
            title: "Hull at station 1 → hull CG: acceleration ratio".into(),
            y_label: "|a_hull CG| / |a_hull at station 1| [-]".into(),
            delayed: quotient(0, 2, &delayed),
            undelayed: quotient(0, 2, &undelayed),
            paper_table: Some(11),
        });
    }
    Ok(out)
}
